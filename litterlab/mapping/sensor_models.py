"""Sensor models: the paper's range- and bearing-dependent tables
``t_hat(r, theta) = P(z=1 | m=1)`` and ``f_hat(r, theta) = P(z=1 | m=0)`` (paper §III-B).

Tables are binned over range x bearing. Outside the binned domain the sensor carries no
information, so there ``t_hat = f_hat`` (both 0.5) and eq. (1) leaves a voxel unchanged.

Two sources:

* ``"calibrated"``: learned from detection sweeps by ``litterlab calibrate`` and stored in
  ``data/sensor_models/{camera,sonar}.npz``; :meth:`SensorModel.load` prefers these.
* ``"analytic"``: hand-set tables shipped in code until calibrated ones exist: a sonar that
  out-reaches the camera but fades with range and bearing to no information by about 20 m
  (small litter is hard to pick out of far, noisy sonar), and a camera that is sharp but short
  (about 6 m).

Table entries must lie in [0, 1]; entries closer than ``PROB_MIN`` to 0 or 1 are clamped to
``[PROB_MIN, 1 - PROB_MIN]`` (a frequency of 0 from a finite sweep is not a proof of
impossibility, and an exact 0 or 1 would make eq. (1) jump to certainty).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from .._util import validate as v
from .._util.io import atomic_savez, read_npz
from ..detect.rules import FIXED_RULES, check_rule
from ..world import worlds
from ..world.sensors import CAMERA_RANGE, SONAR_RANGE, check_sensor, sensor_names
from ..world.worlds import DEFAULT_WORLD, World

PROB_MIN = 1e-3
SOURCES = ("analytic", "calibrated")
_NO_INFO = 0.5


class SensorModel:
    """Binned true- and false-positive tables of one sensor.

    Parameters
    ----------
    sensor : str
        ``"camera"`` or ``"sonar"``.
    range_edges : (R+1,) float
        Increasing range bin edges (m).
    bearing_edges : (B+1,) float
        Increasing bearing bin edges (rad).
    tp, fp : (R, B) float
        ``t_hat`` and ``f_hat`` per bin.
    counts_tp, counts_fp : (R, B) int, optional
        Samples behind each bin (calibrated tables).
    source : str
        ``"analytic"`` or ``"calibrated"``.
    meta : dict, optional
        Provenance (sweep seeds, temperature, ...), stored with the tables.
    """

    def __init__(
        self,
        sensor: str,
        range_edges: ArrayLike,
        bearing_edges: ArrayLike,
        tp: ArrayLike,
        fp: ArrayLike,
        counts_tp: ArrayLike | None = None,
        counts_fp: ArrayLike | None = None,
        source: str = "analytic",
        meta: dict | None = None,
    ):
        check_sensor(sensor)
        if source not in SOURCES:
            raise ValueError(f"source must be one of {SOURCES}, got {source!r}")
        self.sensor, self.source, self.meta = sensor, source, dict(meta or {})
        self.range_edges = _edges("range_edges", range_edges)
        self.bearing_edges = _edges("bearing_edges", bearing_edges)
        shape = (len(self.range_edges) - 1, len(self.bearing_edges) - 1)
        self.tp_table = _table("tp", tp, shape)
        self.fp_table = _table("fp", fp, shape)
        self.counts_tp = None if counts_tp is None else np.asarray(counts_tp, dtype=np.int64).reshape(shape)
        self.counts_fp = None if counts_fp is None else np.asarray(counts_fp, dtype=np.int64).reshape(shape)
        self.shape = shape
        # Per-bin values with a trailing "outside" bin that carries no information; the episode
        # loop and the planner index these flat arrays directly.
        tpf = np.append(self.tp_table.ravel(), _NO_INFO)
        fpf = np.append(self.fp_table.ravel(), _NO_INFO)
        self.flat_tp, self.flat_fp = tpf, fpf
        self.flat_lr_hit = (np.log(tpf) - np.log(fpf)).astype(np.float32)
        self.flat_lr_miss = (np.log1p(-tpf) - np.log1p(-fpf)).astype(np.float32)
        self._uniform = _uniform(self.range_edges) and _uniform(self.bearing_edges)
        # Stacked [m=0 | m=1] and [z=0 | z=1] tables: one gather per voxel on the hot path,
        # indexed by ``bin + n_flat * flag``.
        self.n_flat = tpf.size
        self.p_detect = np.concatenate([fpf, tpf]).astype(np.float32)
        self.log_ratio = np.concatenate([self.flat_lr_miss, self.flat_lr_hit])

    # ------------------------------------------------------------------ lookup
    def bin_index(self, r: ArrayLike, theta: ArrayLike) -> np.ndarray:
        """Flat bin index of each ``(r, theta)``; ``R * B`` (the no-information bin) outside.

        Parameters
        ----------
        r, theta : float or array
            Range (m) and bearing (rad) from the sensor, broadcast together.
        """
        r, theta = np.broadcast_arrays(np.asarray(r, float), np.asarray(theta, float))
        if self._uniform:
            bad = ~(np.isfinite(r) & np.isfinite(theta))
            out = self.bins_finite(np.where(bad, -1.0, r), np.where(bad, 0.0, theta))
            out[bad] = self.flat_tp.size - 1
            return out
        nr, nb = self.shape
        i = np.searchsorted(self.range_edges, r, side="right") - 1
        j = np.searchsorted(self.bearing_edges, theta, side="right") - 1
        out = (i < 0) | (i >= nr) | (j < 0) | (j >= nb) | ~np.isfinite(r) | ~np.isfinite(theta)
        return np.where(out, nr * nb, i * nb + j)

    def bins_finite(self, r: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """:meth:`bin_index` for finite inputs, on the hot path of the episode loop.

        Parameters
        ----------
        r, theta : array
            Finite ranges (m) and bearings (rad).
        """
        if not self._uniform:
            return self.bin_index(r, theta)
        nr, nb = self.shape
        fi = (r - self.range_edges[0]) * (nr / (self.range_edges[-1] - self.range_edges[0]))
        fj = (theta - self.bearing_edges[0]) * (nb / (self.bearing_edges[-1] - self.bearing_edges[0]))
        out = (fi < 0) | (fi >= nr) | (fj < 0) | (fj >= nb)
        idx = np.asarray(fi).astype(np.int32) * nb + np.asarray(fj).astype(np.int32)
        return np.where(out, nr * nb, idx)

    def tp(self, r: ArrayLike, theta: ArrayLike) -> np.ndarray:
        """``t_hat(r, theta)``, vectorised.

        Parameters
        ----------
        r, theta : float or array
            Range (m) and bearing (rad) from the sensor, broadcast together.
        """
        return self.flat_tp[self.bin_index(r, theta)]

    def fp(self, r: ArrayLike, theta: ArrayLike) -> np.ndarray:
        """``f_hat(r, theta)``, vectorised.

        Parameters
        ----------
        r, theta : float or array
            Range (m) and bearing (rad) from the sensor, broadcast together.
        """
        return self.flat_fp[self.bin_index(r, theta)]

    def informative(self, threshold: float = 0.05) -> np.ndarray:
        """Per flat bin (outside bin included): does ``t_hat - f_hat`` exceed ``threshold``?

        Parameters
        ----------
        threshold : float
            Smallest ``t_hat - f_hat`` that counts as informative.
        """
        return (self.flat_tp - self.flat_fp) > threshold

    def reach(self, threshold: float = 0.05) -> float:
        """Largest range (m) at which some bearing bin is informative.

        Parameters
        ----------
        threshold : float
            Smallest ``t_hat - f_hat`` that counts as informative.
        """
        info = (self.tp_table - self.fp_table) > threshold
        rows = np.flatnonzero(info.any(axis=1))
        return float(self.range_edges[rows[-1] + 1]) if rows.size else 0.0

    def truncated(self, reach: float) -> SensorModel:
        """The same sensor resolving litter only out to ``reach`` m: bins that start at or
        beyond it carry no information (``t_hat = f_hat``). For experiments over sensor reach.

        Parameters
        ----------
        reach : float
            Range (m) from which the tables carry no information.
        """
        reach = v.finite("reach", reach, 0.0, 1e4)
        tp = self.tp_table.copy()
        far = self.range_edges[:-1] >= reach
        tp[far] = self.fp_table[far]
        meta = {**self.meta, "truncated_at_m": reach}
        return SensorModel(
            self.sensor,
            self.range_edges,
            self.bearing_edges,
            tp,
            self.fp_table,
            self.counts_tp,
            self.counts_fp,
            self.source,
            meta,
        )

    def reach_ahead(self, level: float = 0.5) -> float:
        """Largest range (m) straight ahead at which ``t_hat >= level`` in an informative bin
        (``t_hat > f_hat``): the "calibrated reach".

        Parameters
        ----------
        level : float
            The ``t_hat`` a bin must reach.
        """
        j = int(np.clip(np.searchsorted(self.bearing_edges, 0.0, side="right") - 1, 0, self.shape[1] - 1))
        rows = np.flatnonzero((self.tp_table[:, j] >= level) & (self.tp_table[:, j] > self.fp_table[:, j]))
        return float(self.range_edges[rows[-1] + 1]) if rows.size else 0.0

    # ------------------------------------------------------------------ files
    def save(self, path: str | Path) -> Path:
        """Write the tables to ``path`` (.npz), atomically.

        Parameters
        ----------
        path : str or Path
            Where to write (``.npz``).
        """
        arrays = {
            "range_edges": self.range_edges,
            "bearing_edges": self.bearing_edges,
            "tp": self.tp_table,
            "fp": self.fp_table,
            "sensor": np.array(self.sensor),
            "source": np.array(self.source),
            "meta": np.array(json.dumps(self.meta)),
        }
        if self.counts_tp is not None:
            arrays["counts_tp"] = self.counts_tp
        if self.counts_fp is not None:
            arrays["counts_fp"] = self.counts_fp
        return atomic_savez(Path(path), **arrays)

    @classmethod
    def load(cls, name_or_path: str | Path, rule: str | None = None, world: str | World = DEFAULT_WORLD) -> SensorModel:
        """``world``'s shipped tables for ``"camera"``/``"sonar"`` under detection ``rule``
        (calibrated if present, else analytic), or a file.

        Parameters
        ----------
        name_or_path : str or Path
            ``"camera"``, ``"sonar"``, or a tables file (``.npz``).
        rule : {"paper", "litter", "validated"}, optional
            Which detection rule's shipped tables (:data:`~litterlab.detect.rules.RULES`);
            default the world's for that sensor. Hand-set tables stand in for missing ones of the
            fixed rules; missing ``"validated"`` ones are a ``ValueError``.
        world : str or World
            Whose tables (:mod:`litterlab.world.worlds`).
        """
        if name_or_path in ("camera", "sonar"):
            path = default_path(str(name_or_path), rule, world)
            if not path.is_file() and rule is not None and rule not in FIXED_RULES:
                raise ValueError(
                    f"no {rule} tables for the {name_or_path} ({path}); run `litterlab calibrate "
                    f"--sensor {name_or_path} --world {worlds.get(world).name}`"
                )
            return cls.from_file(path) if path.is_file() else cls.analytic(str(name_or_path))
        if not isinstance(name_or_path, str | Path) or not (Path(name_or_path).suffix or Path(name_or_path).exists()):
            raise ValueError(f"name_or_path must be 'camera', 'sonar' or a tables .npz file, got {name_or_path!r}")
        return cls.from_file(name_or_path)

    @classmethod
    def from_file(cls, path: str | Path) -> SensorModel:
        d = read_npz(path, "sensor model")
        try:
            return cls(
                str(d["sensor"]),
                d["range_edges"],
                d["bearing_edges"],
                d["tp"],
                d["fp"],
                d.get("counts_tp"),
                d.get("counts_fp"),
                source=str(d["source"]),
                meta=json.loads(str(d.get("meta", "{}"))),
            )
        except ValueError as e:
            raise ValueError(f"{path} is not a valid sensor model: {e}") from None
        except (KeyError, json.JSONDecodeError) as e:
            raise ValueError(f"{path} is not a valid sensor model (missing or bad field: {e})") from None

    # ------------------------------------------------------------------ analytic tables
    @classmethod
    def analytic(cls, sensor: str) -> SensorModel:
        """Hand-set tables (``source == "analytic"``), see the module docstring.

        Parameters
        ----------
        sensor : {"camera", "sonar"}
            Whose hand-set tables.
        """
        if check_sensor(sensor) == "sonar":
            re = np.arange(0.0, SONAR_RANGE + 1e-9, 1.0)
            be = np.radians(np.arange(-60.0, 60.0 + 1e-9, 5.0))
            tp_max, fp, full, none, edge_loss = 0.85, 0.02, 6.0, 20.0, 0.5
        else:
            re = np.arange(0.0, CAMERA_RANGE + 1e-9, 0.5)
            be = np.radians(np.arange(-40.0, 40.0 + 1e-9, 5.0))
            tp_max, fp, full, none, edge_loss = 0.95, 0.01, 3.0, 6.0, 0.3
        rc, bc = (re[:-1] + re[1:]) / 2, (be[:-1] + be[1:]) / 2
        fade = np.clip((none - rc) / (none - full), 0.0, 1.0)
        fade = fade * fade * (3 - 2 * fade)  # smoothstep: no kink at either end
        side = 1.0 - edge_loss * (bc / be[-1]) ** 2
        tp = fp + (tp_max - fp) * fade[:, None] * side[None, :]
        meta = {
            "tp_max": tp_max,
            "fp": fp,
            "full_until_m": full,
            "no_info_from_m": none,
            "bearing_edge_loss": edge_loss,
        }
        return cls(sensor, re, be, tp, np.full_like(tp, fp), source="analytic", meta=meta)

    def __repr__(self) -> str:
        return (
            f"SensorModel({self.sensor!r}, source={self.source!r}, {self.shape[0]} range x {self.shape[1]} "
            f"bearing bins, reach {self.reach():.1f} m)"
        )


def default_path(sensor: str, rule: str | None = None, world: str | World = DEFAULT_WORLD) -> Path:
    """Where ``world``'s calibrated tables of ``sensor`` under ``rule`` (default the world's) are
    shipped: ``data/worlds/WORLD/sensor_models/SENSOR_RULE.npz``."""
    return worlds.get(world).tables_path(sensor, None if rule is None else check_rule(rule))


def tables_file(folder: str | Path, sensor: str, rule: str | None = None, world: str | World = DEFAULT_WORLD) -> Path:
    """Where a calibration's output folder keeps ``sensor``'s tables under ``rule`` (default the
    world's): ``FOLDER/SENSOR_RULE.npz``, the shipped file's name (:func:`default_path`)."""
    return Path(folder) / default_path(sensor, rule, world).name


def checked_models(models: dict | None) -> dict[str, SensorModel]:
    """``models`` (``{sensor: SensorModel}``, or None) with each entry checked: a
    :class:`SensorModel` of the sensor it is filed under, or one ``ValueError`` naming the entry.
    Entries of ``None`` (the default tables) are dropped.

    Parameters
    ----------
    models : dict, optional
        Tables given by a caller, some sensors' or all.
    """
    if models is not None and not isinstance(models, dict):
        raise ValueError(f"models must be a dict {{sensor: SensorModel}}, got {type(models).__name__}")
    for n, m in (models or {}).items():
        if m is not None and not isinstance(m, SensorModel):
            raise ValueError(f"models[{n!r}] must be a SensorModel (SensorModel.load({n!r}), ...), got {m!r}")
        if m is not None and m.sensor != n:
            raise ValueError(f"models[{n!r}] holds the {m.sensor}'s tables")
    return {n: m for n, m in (models or {}).items() if m is not None}


def models_for(
    names, models: dict | None = None, rule: str | None = None, world: str | World = DEFAULT_WORLD
) -> dict[str, SensorModel]:
    """The tables an episode of the sensors ``names`` runs with: ``models``' where it holds one
    (:func:`checked_models`), else ``world``'s shipped ones under ``rule`` (:meth:`SensorModel.load`).

    Parameters
    ----------
    names : sequence of str
        The episode's sensors.
    models : dict, optional
        ``{sensor: SensorModel}``, some or all of them (``None``: the shipped ones).
    rule : str, optional
        The detection rule whose shipped tables fill the rest; default the world's.
    world : str or World
        Whose shipped tables.
    """
    given = checked_models(models)
    return {n: given[n] if n in given else SensorModel.load(n, rule, world) for n in names}


def tables_in(
    folder: str | Path, names, rule: str | None = None, world: str | World = DEFAULT_WORLD
) -> dict[str, SensorModel]:
    """The tables of the sensors ``names`` that ``folder`` holds under ``rule`` (default the
    world's), ``{sensor: SensorModel}``: what ``litterlab calibrate --out FOLDER`` wrote there, by
    the shipped names (``SENSOR_RULE.npz``). A sensor without a file there is left out, so
    :func:`models_for` fills it with the shipped tables; a folder holding none of them, or tables
    calibrated in another world, is one ``ValueError``.

    Parameters
    ----------
    folder : str or Path
        A calibration's output folder.
    names : sequence of str, or a comma-separated str
        The sensors wanted.
    rule : str, optional
        Whose tables; default the world's rule.
    world : str or World
        The world the episode runs in, which the tables must have been calibrated in.
    """
    folder, wld, names = Path(folder), worlds.get(world), sensor_names(names)
    if not folder.is_dir():
        raise ValueError(f"tables folder not found: {folder}")
    found = {}
    for n in names:
        path = tables_file(folder, n, rule, wld)
        if path.is_file():
            found[n] = m = SensorModel.from_file(path)
            if m.sensor != n:
                raise ValueError(f"{path} holds the {m.sensor}'s tables")
            if m.meta.get("world", wld.name) != wld.name:
                raise ValueError(f"{path} was calibrated in the {m.meta['world']} world, not the {wld.name} one")
    if not found:
        wanted = ", ".join(tables_file(folder, n, rule, wld).name for n in names)
        raise ValueError(
            f"{folder} holds none of {wanted}; `litterlab calibrate --sensor SENSOR --world {wld.name} "
            f"--out {folder}` writes them"
        )
    return found


def _edges(name, e) -> np.ndarray:
    e = np.asarray(e, dtype=float)
    if e.ndim != 1 or e.size < 2 or not np.isfinite(e).all() or not (np.diff(e) > 0).all():
        raise ValueError(f"{name} must be at least two finite, strictly increasing numbers")
    return e


def _table(name, t, shape) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    if t.shape != shape:
        raise ValueError(f"{name} table must have shape {shape} (range x bearing bins), got {t.shape}")
    if not np.isfinite(t).all() or (t < 0).any() or (t > 1).any():
        raise ValueError(f"{name} table entries must be probabilities in [0, 1]")
    return np.clip(t, PROB_MIN, 1 - PROB_MIN)


def _uniform(e: np.ndarray) -> bool:
    d = np.diff(e)
    return bool(np.allclose(d, d[0], rtol=1e-9, atol=1e-12))
