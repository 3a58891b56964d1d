"""Scenes: a search area, a known seafloor height field and litter objects resting on it.

A scene is plain data. It is read from the JSON format fixed in DESIGN.md, built from a dict,
generated at random for robustness runs, or taken from the two paper layouts in
``data/scenes/``. Every constructor validates its input and raises ``ValueError`` naming the
offending field (DESIGN.md, "Bad input").
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _validate as v
from .paths import data_dir

CLASSES = ("cube", "sphere")
#: Allowed litter size (edge or diameter, metres). The paper's litter is 0.4-0.6 m.
SIZE_RANGE = (0.2, 2.0)
#: Largest search area accepted (m^2); keeps the voxel band under ~3 M voxels.
MAX_AREA = 40_000.0
#: Largest number of objects accepted in one scene.
MAX_OBJECTS = 1000
_SCENE_KEYS = {"name", "bounds", "depth", "seafloor", "objects"}
_OBJECT_KEYS = {"class", "center", "size"}
_FLOOR_KEYS = {"z", "relief", "seed", "points"}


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
    ):
        self.z = v.finite("seafloor.z", z, -11_000.0, 0.0)
        self.relief = v.finite("seafloor.relief", relief, 0.0, 5.0)
        self.seed = v.positive_int("seafloor.seed", seed, 0, 2**32 - 1)
        self.source = source
        self.points = None
        self._interp = None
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
        """Seafloor height at ``(x, y)`` (broadcast arrays, metres)."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        if self.points is not None:
            return self._interpolate(x, y)
        if self._amp == 0.0:
            return np.full(x.shape, self.z)
        arg = x[..., None] * self._k[:, 0] + y[..., None] * self._k[:, 1] + self._phase
        return self.z + self._amp * np.cos(arg).sum(axis=-1)

    def _interpolate(self, x, y):
        if self._interp is None:
            from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator

            xy, zz = self.points[:, :2], self.points[:, 2]
            self._interp = (LinearNDInterpolator(xy, zz), NearestNDInterpolator(xy, zz))
        lin, near = self._interp
        out = lin(x, y)
        bad = ~np.isfinite(out)
        if bad.any():
            out[bad] = near(x[bad], y[bad])
        return out

    def to_dict(self) -> dict:
        if self.points is not None:
            return {"points": self.source or "<in-memory points>"}
        return {"z": self.z, "relief": self.relief, "seed": self.seed}

    @classmethod
    def from_dict(cls, d, base_dir: Path | None = None) -> Seafloor:
        if not isinstance(d, dict):
            raise ValueError(f"seafloor must be an object, got {type(d).__name__}")
        _check_keys("seafloor", d, _FLOOR_KEYS, ())
        if "points" in d:
            if not isinstance(d["points"], str):
                raise ValueError("seafloor.points must be a file name (.xyz or .ply)")
            path = Path(d["points"])
            if not path.is_absolute() and base_dir is not None:
                path = base_dir / path
            return cls(points=load_points(path), source=d["points"])
        return cls(z=d.get("z", -21.0), relief=d.get("relief", 0.0), seed=d.get("seed", 0))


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
        from ._o3d import open3d as o3d  # lazily: only point-cloud scenes pay for it

        pts = np.asarray(o3d.io.read_point_cloud(str(path)).points, dtype=float)
        if len(pts) == 0:
            raise ValueError(f"{path} holds no points (or is not a valid PLY file)")
    else:
        raise ValueError(f"seafloor point file must be .xyz or .ply, got {path.name}")
    return pts


@dataclass(frozen=True)
class LitterObject:
    """One litter object: a cube (axis-aligned, edge ``size``) or a sphere (diameter ``size``)."""

    cls: str
    center: tuple[float, float, float]
    size: float

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Which of ``points`` (N, 3) lie inside the object's true volume (boundary included)."""
        d = np.asarray(points, float) - np.asarray(self.center)
        half = self.size / 2
        if self.cls == "cube":
            return (np.abs(d) <= half + 1e-9).all(axis=-1)
        return (d * d).sum(axis=-1) <= half * half + 1e-9

    def to_dict(self) -> dict:
        return {"class": self.cls, "center": list(self.center), "size": self.size}


@dataclass
class Scene:
    """Search area, operating depth, known seafloor and litter objects.

    Use the constructors :meth:`paper`, :meth:`from_json`, :meth:`from_dict` and :meth:`random`
    rather than building one by hand: they validate every field.
    """

    name: str
    bounds: tuple[tuple[float, float], tuple[float, float]]
    depth: float
    seafloor: Seafloor
    objects: list[LitterObject] = field(default_factory=list)

    # ----------------------------------------------------------------- constructors
    @classmethod
    def paper(cls, name: str = "scene1") -> Scene:
        """One of the paper's layouts: ``"scene1"`` (three clusters) or ``"scene2"`` (along the top)."""
        names = ("scene1", "scene2")
        if name not in names:
            raise ValueError(f"paper scene must be one of {names}, got {name!r}")
        return cls.from_json(data_dir() / "scenes" / f"{name}.json")

    @classmethod
    def from_json(cls, path) -> Scene:
        """Read a scene JSON file (format in DESIGN.md)."""
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"scene file not found: {path}")
        try:
            d = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise ValueError(f"{path} is not valid JSON: {e}") from None
        return cls.from_dict(d, base_dir=path.parent)

    @classmethod
    def from_dict(cls, d, base_dir: Path | None = None) -> Scene:
        """Build and validate a scene from a dict in the JSON format."""
        if not isinstance(d, dict):
            raise ValueError(f"a scene must be a JSON object, got {type(d).__name__}")
        _check_keys("scene", d, _SCENE_KEYS, ("bounds", "objects"))
        name = d.get("name", "unnamed")
        if not isinstance(name, str):
            raise ValueError(f"name must be a string, got {name!r}")
        bounds = _parse_bounds(d["bounds"])
        floor = Seafloor.from_dict(d.get("seafloor", {"z": -21.0}), base_dir)
        depth = v.finite("depth", d.get("depth", -18.0), -11_000.0, 0.0)
        objs = d["objects"]
        if not isinstance(objs, list):
            raise ValueError(f"objects must be a list, got {type(objs).__name__}")
        if len(objs) > MAX_OBJECTS:
            raise ValueError(f"objects: at most {MAX_OBJECTS} objects, got {len(objs)}")
        objects = [_parse_object(i, o, floor) for i, o in enumerate(objs)]
        scene = cls(name=name, bounds=bounds, depth=depth, seafloor=floor, objects=objects)
        scene._check()
        return scene

    @classmethod
    def random(
        cls,
        seed: int = 0,
        n_clusters: int = 3,
        per_cluster: tuple[int, int] = (3, 4),
        bounds=((5.0, 38.0), (0.0, 24.0)),
        cluster_radius: float = 2.0,
        size: float = 0.5,
        depth: float = -18.0,
        floor_z: float = -21.0,
        relief: float = 0.3,
        margin: float = 1.0,
    ) -> Scene:
        """A random layout of litter clusters, for robustness runs.

        Each cluster has one class and ``per_cluster`` objects (inclusive range) scattered
        within ``cluster_radius`` of its centre; clusters and objects never overlap.
        """
        seed = v.positive_int("seed", seed, 0, 2**32 - 1)
        n_clusters = v.positive_int("n_clusters", n_clusters, 0, 200)
        lo_n, hi_n = (v.positive_int("per_cluster", k, 1, 50) for k in per_cluster)
        if lo_n > hi_n:
            raise ValueError(f"per_cluster must be (min, max) with min <= max, got {per_cluster}")
        (x0, x1), (y0, y1) = _parse_bounds(bounds)
        rng = np.random.default_rng(seed)
        pad = margin + cluster_radius
        if x1 - x0 <= 2 * pad or y1 - y0 <= 2 * pad:
            raise ValueError("bounds are too small for the requested cluster radius and margin")
        centres: list[np.ndarray] = []
        objects: list[dict] = []
        for _ in range(n_clusters):
            for _try in range(1000):
                c = rng.uniform([x0 + pad, y0 + pad], [x1 - pad, y1 - pad])
                if all(np.linalg.norm(c - o) > 2 * cluster_radius + 1.0 for o in centres):
                    break
            else:
                raise ValueError(f"cannot place {n_clusters} non-overlapping clusters in these bounds")
            centres.append(c)
            klass = CLASSES[int(rng.integers(len(CLASSES)))]
            placed: list[np.ndarray] = []
            for _k in range(int(rng.integers(lo_n, hi_n + 1))):
                for _try in range(1000):
                    r, a = cluster_radius * math.sqrt(rng.uniform()), rng.uniform(0, 2 * math.pi)
                    p = c + r * np.array([math.cos(a), math.sin(a)])
                    if all(np.linalg.norm(p - q) > 1.5 * size for q in placed):
                        break
                else:
                    raise ValueError("cannot place the requested objects without overlap; lower per_cluster")
                placed.append(p)
                objects.append({"class": klass, "center": [round(float(p[0]), 3), round(float(p[1]), 3)], "size": size})
        return cls.from_dict(
            {
                "name": f"random-{seed}",
                "bounds": [[x0, x1], [y0, y1]],
                "depth": depth,
                "seafloor": {"z": floor_z, "relief": relief, "seed": seed},
                "objects": objects,
            }
        )

    # ----------------------------------------------------------------- queries
    def height(self, x, y) -> np.ndarray:
        """Known seafloor height at ``(x, y)``."""
        return self.seafloor.height(x, y)

    @property
    def area(self) -> float:
        (x0, x1), (y0, y1) = self.bounds
        return (x1 - x0) * (y1 - y0)

    def object_centers(self) -> np.ndarray:
        """(n_objects, 3) array of object centres."""
        return np.array([o.center for o in self.objects], dtype=float).reshape(-1, 3)

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "bounds": [list(self.bounds[0]), list(self.bounds[1])],
            "depth": self.depth,
            "seafloor": self.seafloor.to_dict(),
            "objects": [o.to_dict() for o in self.objects],
        }

    def to_json(self, path) -> None:
        from ._io import atomic_write_text

        atomic_write_text(Path(path), json.dumps(self.to_dict(), indent=1))

    def __repr__(self) -> str:
        counts = {c: sum(o.cls == c for o in self.objects) for c in CLASSES}
        return f"Scene({self.name!r}, bounds={self.bounds}, depth={self.depth}, objects={len(self.objects)} {counts})"

    # ----------------------------------------------------------------- validation
    def _check(self) -> None:
        (x0, x1), (y0, y1) = self.bounds
        floor_top = float(self.height(np.linspace(x0, x1, 34)[:, None], np.linspace(y0, y1, 25)[None, :]).max())
        if self.depth < floor_top + 0.5:
            raise ValueError(
                f"depth {self.depth:g} m must be at least 0.5 m above the seafloor (top at {floor_top:.2f} m)"
            )
        for i, o in enumerate(self.objects):
            r = o.size / 2
            if not (x0 + r <= o.center[0] <= x1 - r and y0 + r <= o.center[1] <= y1 - r):
                raise ValueError(
                    f"objects[{i}] at ({o.center[0]:g}, {o.center[1]:g}) lies outside the area "
                    f"x in [{x0:g}, {x1:g}], y in [{y0:g}, {y1:g}] (with its size)"
                )
        pair = _overlapping_pair(self.objects)
        if pair is not None:
            raise ValueError(f"objects[{pair[0]}] and objects[{pair[1]}] overlap")


def _check_keys(where: str, d: dict, allowed: set, required: tuple) -> None:
    unknown = set(d) - allowed
    if unknown:
        raise ValueError(f"{where} has unknown keys {sorted(unknown)}; allowed: {sorted(allowed)}")
    for key in required:
        if key not in d:
            raise ValueError(f"{where} lacks the required key {key!r}")


def _parse_bounds(b) -> tuple[tuple[float, float], tuple[float, float]]:
    try:
        (x0, x1), (y0, y1) = b
    except (TypeError, ValueError):
        raise ValueError(f"bounds must be [[x_min, x_max], [y_min, y_max]], got {b!r}") from None
    x0, x1 = v.finite("bounds x_min", x0, -1e6, 1e6), v.finite("bounds x_max", x1, -1e6, 1e6)
    y0, y1 = v.finite("bounds y_min", y0, -1e6, 1e6), v.finite("bounds y_max", y1, -1e6, 1e6)
    if not (x1 - x0 >= 2.0 and y1 - y0 >= 2.0):
        raise ValueError(f"bounds must span at least 2 m each way with min < max, got {b!r}")
    if (x1 - x0) * (y1 - y0) > MAX_AREA:
        raise ValueError(f"bounds cover {(x1 - x0) * (y1 - y0):.0f} m^2; at most {MAX_AREA:.0f} m^2 is supported")
    return (x0, x1), (y0, y1)


def _parse_object(i: int, o, floor: Seafloor) -> LitterObject:
    where = f"objects[{i}]"
    if not isinstance(o, dict):
        raise ValueError(f"{where} must be an object, got {type(o).__name__}")
    _check_keys(where, o, _OBJECT_KEYS, ("class", "center"))
    klass = o["class"]
    if klass not in CLASSES:
        raise ValueError(f"{where}.class must be one of {CLASSES}, got {klass!r}")
    size = v.finite(f"{where}.size", o.get("size", 0.5), *SIZE_RANGE)
    c = o["center"]
    if not isinstance(c, list | tuple) or len(c) not in (2, 3):
        raise ValueError(f"{where}.center must be [x, y] or [x, y, z], got {c!r}")
    x = v.finite(f"{where}.center x", c[0], -1e6, 1e6)
    y = v.finite(f"{where}.center y", c[1], -1e6, 1e6)
    floor_z = float(floor.height(x, y))
    if len(c) == 3:
        z = v.finite(f"{where}.center z", c[2], -11_000.0, 0.0)
        if z - size / 2 < floor_z - size / 2 or z - size / 2 > floor_z + 0.4:
            raise ValueError(
                f"{where}.center z = {z:g} puts it outside the mapped band: its bottom must lie "
                f"between {floor_z - size / 2:.2f} and {floor_z + 0.4:.2f} m"
            )
    else:
        z = floor_z + size / 2  # resting on the seafloor
    return LitterObject(cls=klass, center=(x, y, z), size=size)


def _overlapping_pair(objects: list[LitterObject]) -> tuple[int, int] | None:
    """First overlapping pair (i > j), vectorised: bounding boxes, exact for two spheres."""
    if len(objects) < 2:
        return None
    c = np.array([o.center for o in objects])
    s = np.array([o.size for o in objects])
    sphere = np.array([o.cls == "sphere" for o in objects])
    reach = (s[:, None] + s[None, :]) / 2
    d = np.abs(c[:, None, :] - c[None, :, :])
    hit = (d < reach[..., None]).all(axis=-1)
    both = sphere[:, None] & sphere[None, :]
    hit &= ~both | (np.sqrt((d * d).sum(axis=-1)) < reach)
    hit &= np.tri(len(objects), k=-1, dtype=bool)
    if not hit.any():
        return None
    i, j = np.argwhere(hit)[0]
    return int(i), int(j)
