"""Sensor tables estimated from sweep records (paper §III-B): the binning and the statistics.

A :class:`Sweep` holds, per recorded frame, the target's range and bearing from the sensor,
whether a target was present, and whether it was detected under each recorded rule and
temperature. :func:`tables_from_sweep` bins those frames over range and bearing: the detection
frequency gives ``t_hat`` (target-present frames) and ``f_hat`` (empty frames). The sweeps
themselves — poses, rendering, segmentation — are an experiment:
:mod:`litterlab.experiments.calibration` (``litterlab calibrate``).

Bins with fewer than :data:`MIN_SAMPLES` samples, and bins where the target is not detected
significantly more often than the background (:func:`distinguishable`), carry no information
(``t_hat = f_hat``).
Frequencies are smoothed as ``(k + 1/2) / (n + 1)`` (the Jeffreys estimate): a bin that saw no
false alarm in 40 frames is not proof that false alarms are impossible.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._util.io import atomic_savez, read_npz
from ..detect.rules import DEFAULT_RULE, DETECTION_THRESHOLD, FIXED_RULES, check_rule, rule_threshold
from ..world import worlds
from ..world.sensors import CAMERA_RANGE, SONAR_RANGE, make_sensor
from ..world.worlds import DEFAULT_WORLD, World
from .sensor_models import SensorModel

MIN_SAMPLES = 8
#: Table bins: range edges (m) and bearing edges (deg) per sensor.
BINS = {
    "sonar": (np.arange(0.0, SONAR_RANGE + 1e-9, 2.0), np.arange(-60.0, 60.0 + 1e-9, 15.0)),
    "camera": (np.arange(0.0, CAMERA_RANGE + 1e-9, 0.5), np.arange(-40.0, 40.0 + 1e-9, 10.0)),
}


def table_extent(sensor: str) -> tuple[float, float]:
    """The largest range (m) and bearing (rad, either side) that ``sensor``'s table bins cover."""
    return float(BINS[sensor][0][-1]), math.radians(BINS[sensor][1][-1])


@dataclass
class Sweep:
    """Recorded sweep samples: per frame the target's range and bearing from the sensor, whether
    a target was present, and whether it was detected under ``rule`` at ``temperature``
    (``detected``); ``detected_at[(rule, T)]`` holds every recorded fixed-threshold rule and
    temperature, ``confidence_at[T]`` (where recorded) the largest litter confidence of an
    instance on the target (present frames) or on the point (empty ones), from which the
    ``"validated"`` rule's detections follow at any threshold."""

    sensor: str
    ranges: np.ndarray
    bearings: np.ndarray
    present: np.ndarray
    detected: np.ndarray
    seeds: list[int]
    temperature: float | None = None
    detected_at: dict = field(default_factory=dict)
    rule: str = DEFAULT_RULE
    confidence_at: dict = field(default_factory=dict)
    #: The threshold ``detected`` was taken at (:func:`~litterlab.detect.rules.rule_threshold`).
    threshold: float = DETECTION_THRESHOLD

    def at(self, temperature: float | None = None, rule: str | None = None, threshold: float | None = None) -> Sweep:
        """The same sweep as measured at another temperature and/or rule (recorded ones only;
        ``"validated"`` at ``threshold``)."""
        rule = check_rule(self.rule if rule is None else rule)
        tau = rule_threshold(rule, threshold)
        t = self.temperature if temperature is None else temperature
        temps = self.temperatures(rule)
        key = min(temps, key=lambda tt: abs(tt - t)) if temps and t is not None else None
        if key is None or t is None or abs(key - t) > 1e-9:
            raise ValueError(f"temperature {t} under rule {rule!r} was not recorded; have {temps}")
        hit = self.detected_at[rule, key] if rule in FIXED_RULES else self.confidence_at[key] >= np.float32(tau)
        return dataclasses.replace(self, detected=hit, temperature=key, rule=rule, threshold=tau)

    def temperatures(self, rule: str | None = None) -> list[float]:
        """The temperatures recorded under ``rule`` (default: the sweep's own)."""
        rule = check_rule(self.rule if rule is None else rule)
        if rule not in FIXED_RULES:
            return sorted(self.confidence_at)
        return sorted(t for r, t in self.detected_at if r == rule)

    def save(self, path) -> Path:
        arrays = {
            "ranges": self.ranges,
            "bearings": self.bearings,
            "present": self.present,
            "detected": self.detected,
            "seeds": np.array(self.seeds),
            "sensor": np.array(self.sensor),
            "rule": np.array(self.rule),
            "temperature": np.array(np.nan if self.temperature is None else self.temperature),
        }
        for rule, t in sorted(self.detected_at):
            arrays[f"detected_{rule}_T{t:g}"] = self.detected_at[rule, t]
        for t in sorted(self.confidence_at):
            arrays[f"confidence_litter_T{t:g}"] = self.confidence_at[t].astype(np.float32)
        return atomic_savez(Path(path), **arrays)

    @classmethod
    def load(cls, path) -> Sweep:
        z = read_npz(path, "sweep record", "run `litterlab calibrate`")
        try:
            t = float(z["temperature"])
            at, conf = {}, {}
            for k in z:
                if k.startswith("detected_") and "_T" in k:
                    rule, temp = k[len("detected_") :].rsplit("_T", 1)
                    at[check_rule(rule), float(temp)] = z[k]
                elif k.startswith("confidence_litter_T"):
                    conf[float(k.removeprefix("confidence_litter_T"))] = z[k]
            return cls(
                str(z["sensor"]),
                z["ranges"],
                z["bearings"],
                z["present"],
                z["detected"],
                [int(x) for x in z["seeds"]],
                None if np.isnan(t) else t,
                at,
                check_rule(str(z["rule"])),
                conf,
            )
        except (KeyError, ValueError) as e:
            raise ValueError(f"{path} is not a valid sweep record: {e}") from None


def sweep_path(sensor: str, world: str | World = DEFAULT_WORLD, folder: str | Path | None = None) -> Path:
    """``data/worlds/WORLD/results/sweep_SENSOR.npz``: the sweep record behind the tables; or the
    same name in ``folder``, a what-if's (``litterlab calibrate --weights PATH.pt --out DIR``)."""
    name = f"sweep_{sensor}.npz"
    return Path(folder) / name if folder is not None else worlds.get(world).results / name


def what_if_sweep(sensor: str, world: str | World, folder: str | Path) -> Path:
    """The what-if ``folder``'s sweep record of ``sensor`` (:func:`sweep_path`), or one
    ``ValueError`` naming the command that writes it."""
    path = sweep_path(sensor, world, folder)
    if not path.is_file():
        raise ValueError(
            f"no {sensor} sweep record in {folder} ({path.name}); write one with `litterlab calibrate --sensor "
            f"{sensor} --weights PATH.pt --out {folder}`"
        )
    return path


#: Temperatures at which every sweep frame is scored (the frames are rendered and the network
#: run once; only eq. (3) is re-applied): the grids the paper's T is inferred on (README "The
#: paper's T") and what the notebook on T shows. They run to 24 because the paper world's sonar
#: only starts to degrade near T = 9: its litter margins are 12-19 nats and keeping at 0.8 needs
#: T ln 4 (25 nats at T = 18).
SWEEP_TEMPERATURES = (
    *(1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0),
    *(9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0),
)


def tables_from_sweep(sweep: Sweep, temperature: float | None = None) -> SensorModel:
    """Bin a sweep (as measured under its ``rule``) into a calibrated :class:`SensorModel`."""
    r_edges, b_deg = BINS[sweep.sensor]
    b_edges = np.radians(b_deg)
    k_tp, n_tp = bin_counts(
        sweep.ranges[sweep.present], sweep.bearings[sweep.present], sweep.detected[sweep.present], r_edges, b_edges
    )
    k_fp, n_fp = bin_counts(
        sweep.ranges[~sweep.present], sweep.bearings[~sweep.present], sweep.detected[~sweep.present], r_edges, b_edges
    )
    tp, fp = estimate(k_tp, n_tp), estimate(k_fp, n_fp)
    # No information where either table is too thin, outside the sensor's own field of view, or
    # where the counts cannot tell the target from the background (below).
    s = make_sensor(sweep.sensor)
    rc = (r_edges[:-1] + r_edges[1:]) / 2
    bc = (b_edges[:-1] + b_edges[1:]) / 2
    outside = (rc[:, None] > s.max_range) | (np.abs(bc)[None, :] > s.hfov / 2)
    thin = (n_tp < MIN_SAMPLES) | (n_fp < MIN_SAMPLES) | outside
    tp = np.where(thin | ~distinguishable(k_tp, n_tp, k_fp, n_fp), fp, tp)
    meta = {
        "seeds": sweep.seeds,
        "threshold": sweep.threshold,
        "rule": sweep.rule,
        "conditioned_on": "target inside the sensor's view",
        "min_samples": MIN_SAMPLES,
        "significance": SIGNIFICANCE,
        "estimate": "(k + 1/2) / (n + 1)",
        "temperature": temperature,
        "n_frames": int(sweep.present.size),
        "command": f"litterlab calibrate --sensor {sweep.sensor}",
    }
    return SensorModel(
        sweep.sensor, r_edges, b_edges, tp, fp, counts_tp=n_tp, counts_fp=n_fp, source="calibrated", meta=meta
    )


#: One-sided significance level at which a bin's target-present detection frequency must exceed
#: its background one to carry information.
SIGNIFICANCE = 0.01


def distinguishable(k_tp, n_tp, k_fp, n_fp, level: float = SIGNIFICANCE) -> np.ndarray:
    """Per bin: is the target detected more often than the background, by a one-sided Fisher
    exact test at ``level``? Where it is not, the bin carries no information (``t_hat = f_hat``).

    Without this, smoothing alone would invent information: a detector that never fires gives
    ``(0 + 1/2) / (30 + 1) = 0.016`` over 30 target frames and ``0.0004`` over 1400 background
    samples, a 40-fold likelihood ratio from the prior's weight, not from the data.
    """
    from scipy.stats import fisher_exact

    k_tp, n_tp, k_fp, n_fp = (np.asarray(a, dtype=np.int64) for a in (k_tp, n_tp, k_fp, n_fp))
    out = np.zeros(k_tp.shape, dtype=bool)
    for idx in zip(*np.nonzero((n_tp > 0) & (n_fp > 0)), strict=True):
        a, n, b, m = int(k_tp[idx]), int(n_tp[idx]), int(k_fp[idx]), int(n_fp[idx])
        if a * m <= b * n:
            continue  # not even more frequent
        out[idx] = fisher_exact([[a, n - a], [b, m - b]], alternative="greater").pvalue < level
    return out


def bin_counts(r, th, hit, r_edges, b_edges) -> tuple[np.ndarray, np.ndarray]:
    """Detections and samples per (range, bearing) bin."""
    n, _, _ = np.histogram2d(r, th, bins=(r_edges, b_edges))
    k, _, _ = np.histogram2d(r[hit], th[hit], bins=(r_edges, b_edges))
    return k.astype(np.int64), n.astype(np.int64)


def estimate(k: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Jeffreys estimate of a detection frequency, 0.5 where there are no samples."""
    return (k + 0.5) / (n + 1.0)


def tables_at(
    sensor: str,
    temperature: float,
    rule: str | None = None,
    world: str | World = DEFAULT_WORLD,
    folder: str | Path | None = None,
) -> SensorModel:
    """``world``'s ``sensor`` tables rebuilt from its shipped sweep record as measured at another
    of the recorded temperatures (:data:`SWEEP_TEMPERATURES` and the world's own) under ``rule``
    (default the world's): what the sensor would report with a cooler or hotter detector,
    without rendering anything (the ``"validated"`` rule at the threshold chosen at the world's T).
    ``folder``: from a what-if detector's sweep record and threshold there instead
    (``litterlab calibrate --weights PATH.pt --out DIR``)."""
    from ..detect.thresholds import load_threshold

    w = worlds.get(world)
    rule = check_rule(rule or w.rule)
    tau = load_threshold(sensor, w, folder) if rule not in FIXED_RULES else None
    path = sweep_path(sensor, w) if folder is None else what_if_sweep(sensor, w, folder)
    model = tables_from_sweep(Sweep.load(path).at(temperature, rule, tau), temperature)
    if folder is not None:
        model.meta["world"] = w.name
    return model
