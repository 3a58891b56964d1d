"""The known seafloor: a height field ``z(x, y)``, procedural relief or interpolated bathymetry."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from .._util import validate as v
from ._keys import check_keys
from .clutter import Clutter

_FLOOR_KEYS = {"z", "relief", "seed", "points", "clutter"}


class Seafloor:
    """Known seafloor height ``z(x, y)``: flat plus smooth procedural relief, or a point cloud.

    Parameters
    ----------
    z : float
        Mean seafloor height (m, z up).
    relief : float
        Peak amplitude of the procedural relief (m); 0 gives a flat floor.
    seed : int
        Seed of the relief's random phases.
    points : (N, 3) array, optional
        Bathymetry samples; when given, heights are interpolated linearly between them (nearest
        sample outside their convex hull) and ``z``/``relief`` are ignored.
    source : str, optional
        Where the points came from (a file name, kept for the scene's JSON).
    clutter : Clutter, optional
        The natural clutter to scatter over this floor (``seafloor.clutter`` in scene JSON).
    """

    # Relief is a sum of a few long-wavelength cosines: gentle, smooth and cheap to query.
    _N_WAVES = 6
    _WAVELENGTH = (6.0, 20.0)

    def __init__(
        self,
        z: float = -21.0,
        relief: float = 0.0,
        seed: int = 0,
        points: np.ndarray | None = None,
        source: str | None = None,
        clutter: Clutter | None = None,
    ):
        self.z = v.finite("seafloor.z", z, -11_000.0, 0.0)
        self.relief = v.finite("seafloor.relief", relief, 0.0, 5.0)
        self.seed = v.positive_int("seafloor.seed", seed, 0, 2**32 - 1)
        self.source = source
        #: The points' file, resolved, where they came from one (a scene written elsewhere names it from there).
        self.path: Path | None = None
        self.clutter = clutter
        self.points: np.ndarray | None = None
        self._interp: tuple[Any, Any] | None = None
        if points is not None:
            pts = np.asarray(points, dtype=float)
            if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 3:
                raise ValueError(f"seafloor.points must be an (N, 3) array with N >= 3, got shape {pts.shape}")
            if not np.isfinite(pts).all():
                raise ValueError("seafloor.points contains NaN or inf")
            self.points = pts
            self.z = float(pts[:, 2].mean())
            self.relief = float(np.abs(pts[:, 2] - self.z).max())
        rng = np.random.default_rng(self.seed)
        wl = rng.uniform(*self._WAVELENGTH, self._N_WAVES)
        ang = rng.uniform(0, np.pi, self._N_WAVES)
        self._k = np.stack([np.cos(ang), np.sin(ang)], axis=1) * (2 * np.pi / wl)[:, None]
        self._phase = rng.uniform(0, 2 * np.pi, self._N_WAVES)
        # Normalise so the relief never exceeds its stated amplitude.
        self._amp = self.relief / self._N_WAVES

    def height(self, x, y) -> np.ndarray:
        """Seafloor height at ``(x, y)`` (broadcast arrays, metres).

        Parameters
        ----------
        x, y : float or array
            Horizontal position (m), broadcast together.
        """
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        if self.points is not None:
            return self._interpolate(x, y)
        if self._amp == 0.0:
            return np.full(x.shape, self.z)
        arg = x[..., None] * self._k[:, 0] + y[..., None] * self._k[:, 1] + self._phase
        return self.z + self._amp * np.cos(arg).sum(axis=-1)

    def _interpolate(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        if self._interp is None:
            from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator

            assert self.points is not None
            xy, zz = self.points[:, :2], self.points[:, 2]
            self._interp = (LinearNDInterpolator(xy, zz), NearestNDInterpolator(xy, zz))
        lin, near = self._interp
        out = lin(x, y)
        bad = ~np.isfinite(out)
        if bad.any():
            out[bad] = near(x[bad], y[bad])
        return out

    def to_dict(self, inline_points: bool = False, base_dir: str | Path | None = None) -> dict:
        """The ``seafloor`` object of the scene's JSON.

        Parameters
        ----------
        inline_points : bool
            A point floor's points themselves rather than its file name (points that came from
            no file are always inline), so that it rebuilds where the file is not: in a
            recording, on a Dask worker, in an experiment's job.
        base_dir : str or Path, optional
            The folder of the JSON being written: the points' file is named relative to it
            (default: as the scene it came from named it).
        """
        d: dict
        if self.points is None:
            d = {"z": self.z, "relief": self.relief, "seed": self.seed}
        elif inline_points or self.source is None:
            d = {"points": self.points.tolist()}
        elif base_dir is not None and self.path is not None:
            d = {"points": os.path.relpath(self.path, Path(base_dir).resolve())}
        else:
            d = {"points": self.source}
        if self.clutter is not None:
            d["clutter"] = self.clutter.to_dict()
        return d

    @classmethod
    def from_dict(cls, d, base_dir: Path | None = None) -> Seafloor:
        if not isinstance(d, dict):
            raise ValueError(f"seafloor must be an object, got {type(d).__name__}")
        check_keys("seafloor", d, _FLOOR_KEYS, ())
        clutter = Clutter.from_dict(d["clutter"]) if "clutter" in d else None
        if "points" in d:
            if isinstance(d["points"], list):  # the points themselves (to_dict(inline_points=True))
                return cls(points=_points_of(d["points"]), clutter=clutter)
            if not isinstance(d["points"], str):
                raise ValueError("seafloor.points must be a file name (.xyz or .ply) or a list of [x, y, z]")
            path = Path(d["points"])
            if not path.is_absolute() and base_dir is not None:
                path = base_dir / path
            floor = cls(points=load_points(path), source=d["points"], clutter=clutter)
            floor.path = path.resolve()
            return floor
        return cls(z=d.get("z", -21.0), relief=d.get("relief", 0.0), seed=d.get("seed", 0), clutter=clutter)


def _points_of(rows: list) -> np.ndarray:
    """An inline ``seafloor.points`` list as an (N, 3) array (the constructor checks N and values)."""
    if not all(isinstance(r, list) and len(r) == 3 for r in rows):
        raise ValueError("seafloor.points as a list must hold [x, y, z] triples")
    try:
        return np.array(rows, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("seafloor.points as a list must hold numbers") from None


def load_points(path: Path) -> np.ndarray:
    """Read bathymetry points from an ``.xyz`` (text: x y z per line) or ``.ply`` file."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"seafloor point file not found: {path}")
    suffix = path.suffix.lower()
    if suffix == ".xyz":
        try:
            pts = np.loadtxt(path, dtype=float, ndmin=2, usecols=(0, 1, 2))
        except (ValueError, IndexError) as e:
            raise ValueError(f"cannot read {path} as x y z text: {e}") from None
    elif suffix == ".ply":
        from .._util.o3d import open3d as o3d  # lazily: only point-cloud scenes pay for it

        pts = np.asarray(o3d.io.read_point_cloud(str(path)).points, dtype=float)
        if len(pts) == 0:
            raise ValueError(f"{path} holds no points (or is not a valid PLY file)")
    else:
        raise ValueError(f"seafloor point file must be .xyz or .ply, got {path.name}")
    return pts
