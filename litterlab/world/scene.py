"""Scenes: a search area, a known seafloor height field and litter objects resting on it.

A scene is plain data: read from the scene JSON format (``docs/design.md``), built from a dict,
drawn at random, or one of the paper's two layouts (``data/scenes/``). Every constructor checks
its input and raises ``ValueError`` naming the offending field (``docs/design.md``, "Bad input").

An object must hold at least one voxel centre of the map's band (:func:`band_cells_inside`):
the "found" rule and model-mode measurements are defined on those voxels. That one function
decides it, for the scene's validation and for :meth:`VoxelMap.from_scene` alike.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._util import validate as v
from .._util.io import atomic_write_text
from .._util.paths import data_dir
from ._keys import check_keys, overlapping_pair, parse_bounds
from .clutter import ClutterItem
from .seafloor import Seafloor

CLASSES = ("cube", "sphere")
#: The paper's two layouts, shipped as ``data/scenes/NAME.json``.
PAPER_SCENES = ("scene1", "scene2")
#: Allowed litter size (edge or diameter, metres). The paper's litter is 0.4-0.6 m. A size at the
#: low end is accepted only where the object holds a voxel centre (:func:`band_cells_inside`).
SIZE_RANGE = (0.2, 2.0)
#: The paper's voxel edge (m): the map's lattice, against which object sizes are checked.
VOXEL_SIZE = 0.2
#: Voxel layers of the map's band above the known floor (ours: 0.6 m at 0.2 m voxels).
BAND_LAYERS = 3
#: The paper's search area, the unit of the survey-sized scenes (``survey:AREA``).
PAPER_BOUNDS_XY = ((5.0, 38.0), (0.0, 24.0))
#: Largest number of objects accepted in one scene.
MAX_OBJECTS = 1000
_SCENE_KEYS = {"name", "bounds", "depth", "seafloor", "objects"}
_OBJECT_KEYS = {"class", "center", "size", "colour"}
#: Colours per litter class in the camera's palette (:data:`~litterlab.sim.camera.CUBE_COLOURS`,
#: :data:`~litterlab.sim.camera.SPHERE_COLOURS`): an object's optional ``colour`` indexes them.
N_COLOURS = 4


@dataclass(frozen=True)
class LitterObject:
    """One litter object: a cube (axis-aligned, edge ``size``) or a sphere (diameter ``size``);
    ``cls`` (the first field) is ``"cube"`` or ``"sphere"``.

    Parameters
    ----------
    center : (x, y, z) float
        Centre of the object (m); it rests on the seafloor unless placed otherwise.
    size : float
        Edge (cube) or diameter (sphere), m.
    colour : int, optional
        Its colour in the camera's palette of its class, 0 to :data:`N_COLOURS` - 1; default
        (None) the simulator's pick by the object's index in its scene, ``index % N_COLOURS``.
    """

    cls: str
    center: tuple[float, float, float]
    size: float
    colour: int | None = None

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Which of ``points`` (N, 3) lie inside the object's true volume (boundary included).

        Parameters
        ----------
        points : (N, 3) float
            World points (m).
        """
        d = np.asarray(points, float) - np.asarray(self.center)
        half = self.size / 2
        if self.cls == "cube":
            return (np.abs(d) <= half + 1e-9).all(axis=-1)
        return (d * d).sum(axis=-1) <= half * half + 1e-9

    def to_dict(self) -> dict:
        d = {"class": self.cls, "center": list(self.center), "size": self.size}
        if self.colour is not None:
            d["colour"] = self.colour
        return d


@dataclass
class Scene:
    """Search area, operating depth, known seafloor and litter objects.

    Use the constructors :meth:`paper`, :meth:`from_json`, :meth:`from_dict` and :meth:`random`
    rather than building one by hand: they validate every field.

    Parameters
    ----------
    name : str
        What the scene is called (results and figures name it).
    bounds : ((x0, x1), (y0, y1))
        The search area (m).
    depth : float
        Operating depth ``z_op`` (m, negative down).
    seafloor : Seafloor
        The known seafloor.
    objects : list of LitterObject
        The litter.
    clutter : list of ClutterItem
        Natural clutter placed from ``seafloor.clutter`` (never litter, never found).
    """

    name: str
    bounds: tuple[tuple[float, float], tuple[float, float]]
    depth: float
    seafloor: Seafloor
    objects: list[LitterObject] = field(default_factory=list)
    #: Natural clutter placed from ``seafloor.clutter`` (never litter, never found).
    clutter: list[ClutterItem] = field(default_factory=list)

    # ----------------------------------------------------------------- constructors
    @classmethod
    def paper(cls, name: str = "scene1", clutter: bool = True) -> Scene:
        """One of the paper's layouts: ``"scene1"`` (three clusters) or ``"scene2"`` (along the top);
        ``clutter=False`` gives the same layout on a floor without natural clutter.

        Parameters
        ----------
        name : {"scene1", "scene2"}
            Which layout.
        clutter : bool
            Keep the natural clutter of the scene's floor.
        """
        if name not in PAPER_SCENES:
            raise ValueError(f"paper scene must be one of {PAPER_SCENES}, got {name!r}")
        scene = cls.from_json(data_dir() / "scenes" / f"{name}.json")
        return scene if clutter else scene.without_clutter()

    def without_clutter(self) -> Scene:
        """The same scene on a floor without natural clutter (itself where it has none)."""
        if not self.clutter and self.seafloor.clutter is None:
            return self
        floor = copy.copy(self.seafloor)
        floor.clutter = None
        return dataclasses.replace(self, clutter=[], seafloor=floor)

    @classmethod
    def from_json(cls, path: str | Path) -> Scene:
        """Read a scene JSON file (format in ``docs/design.md``).

        Parameters
        ----------
        path : str or Path
            A scene JSON file.
        """
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"scene file not found: {path}")
        try:
            d = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise ValueError(f"{path} is not valid JSON: {e}") from None
        try:
            return cls.from_dict(d, base_dir=path.parent)
        except ValueError as e:  # which file: a CLI may take several, beside options of like names
            raise ValueError(f"{path}: {e}") from None

    @classmethod
    def from_dict(cls, d: Any, base_dir: Path | None = None) -> Scene:
        """Build and validate a scene from a dict in the JSON format.

        Parameters
        ----------
        d : dict
            The scene's JSON content (``docs/design.md``, "Scene JSON").
        base_dir : Path, optional
            Where a ``seafloor.points`` file name is relative to.
        """
        if not isinstance(d, dict):
            raise ValueError(f"a scene must be a JSON object, got {type(d).__name__}")
        check_keys("scene", d, _SCENE_KEYS, ("bounds", "objects"))
        name = d.get("name", "unnamed")
        if not isinstance(name, str):
            raise ValueError(f"name must be a string, got {name!r}")
        bounds = parse_bounds(d["bounds"])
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
        if floor.clutter is not None:
            scene.clutter = floor.clutter.place(bounds, floor, objects)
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
        clutter: dict | None = None,
    ) -> Scene:
        """A random layout of litter clusters, for robustness runs.

        Each cluster has one class and ``per_cluster`` objects (inclusive range) scattered
        within ``cluster_radius`` of its centre; clusters and objects never overlap.

        Parameters
        ----------
        seed : int
            Seeds the layout (and names the scene ``random-SEED``).
        n_clusters : int
            Number of clusters.
        per_cluster : (int, int)
            Fewest and most objects per cluster.
        bounds : ((x0, x1), (y0, y1))
            The search area (m).
        cluster_radius : float
            Objects lie within this distance of their cluster's centre (m).
        size : float
            Every object's edge or diameter (m).
        depth : float
            Operating depth (m).
        floor_z : float
            Mean seafloor height (m).
        relief : float
            Peak amplitude of the seafloor's relief (m).
        margin : float
            Clusters keep this far inside the area's edges (m).
        clutter : dict, optional
            A ``seafloor.clutter`` spec (``{"density": 0.02, "seed": 1}``), or none.
        """
        seed = v.positive_int("seed", seed, 0, 2**32 - 1)
        n_clusters = v.positive_int("n_clusters", n_clusters, 0, 200)
        if not (isinstance(per_cluster, tuple | list) and len(per_cluster) == 2):
            raise ValueError(f"per_cluster must be (min, max), got {per_cluster!r}")
        lo_n, hi_n = (v.positive_int("per_cluster", k, 1, 50) for k in per_cluster)
        if lo_n > hi_n:
            raise ValueError(f"per_cluster must be (min, max) with min <= max, got {per_cluster}")
        cluster_radius, margin = v.finite("cluster_radius", cluster_radius, 0, 100), v.finite("margin", margin, 0, 100)
        size = v.finite("size", size, *SIZE_RANGE)
        (x0, x1), (y0, y1) = parse_bounds(bounds)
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
                "seafloor": {
                    "z": floor_z,
                    "relief": relief,
                    "seed": seed,
                    **({"clutter": clutter} if clutter is not None else {}),
                },
                "objects": objects,
            }
        )

    # ----------------------------------------------------------------- queries
    def height(self, x: ArrayLike, y: ArrayLike) -> np.ndarray:
        """Known seafloor height at ``(x, y)``.

        Parameters
        ----------
        x, y : float or array
            Horizontal position (m), broadcast together.
        """
        return self.seafloor.height(x, y)

    @property
    def area(self) -> float:
        (x0, x1), (y0, y1) = self.bounds
        return (x1 - x0) * (y1 - y0)

    def object_centers(self) -> np.ndarray:
        """(n_objects, 3) array of object centres."""
        return np.array([o.center for o in self.objects], dtype=float).reshape(-1, 3)

    def to_dict(self, inline_points: bool = False, base_dir: str | Path | None = None) -> dict:
        """The scene's JSON content.

        Parameters
        ----------
        inline_points, base_dir
            A point floor's points rather than its file name, and the folder of the JSON being
            written, which names that file from there (:meth:`Seafloor.to_dict`).
        """
        return {
            "name": self.name,
            "bounds": [list(self.bounds[0]), list(self.bounds[1])],
            "depth": self.depth,
            "seafloor": self.seafloor.to_dict(inline_points, base_dir),
            "objects": [o.to_dict() for o in self.objects],
        }

    def to_json(self, path: str | Path) -> None:
        atomic_write_text(Path(path), json.dumps(self.to_dict(base_dir=Path(path).parent), indent=1))

    def __repr__(self) -> str:
        counts = {c: sum(o.cls == c for o in self.objects) for c in CLASSES}
        rocks = f", clutter={len(self.clutter)}" if self.clutter else ""
        return (
            f"Scene({self.name!r}, bounds={self.bounds}, depth={self.depth}, "
            f"objects={len(self.objects)} {counts}{rocks})"
        )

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
        for i, o in enumerate(self.objects):
            if band_cells_inside(o, self.seafloor)[0].size == 0:
                raise ValueError(
                    f"objects[{i}] ({o.cls}, size {o.size:g} m) holds no voxel centre of the "
                    f"{VOXEL_SIZE:g} m map; make it larger (a sphere needs about {VOXEL_SIZE * math.sqrt(3):.2f} m)"
                )
        pair = overlapping_pair(self.objects)
        if pair is not None:
            raise ValueError(f"objects[{pair[0]}] and objects[{pair[1]}] overlap")


def band_cells_inside(
    obj: LitterObject, seafloor: Seafloor, res: float = VOXEL_SIZE, n_layers: int = BAND_LAYERS
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lattice cells of the map's band whose centres lie inside ``obj``: ``(ix, iy, layer)``.

    The lattice is global (cell ``(ix, iy, kz)`` has its centre at ``((ix + .5) r, (iy + .5) r,
    (kz + .5) r)``); in each column the band holds the ``n_layers`` cells above the first centre
    strictly above the known floor. Empty arrays where the object holds no such centre.
    """
    cx, cy, _ = obj.center
    half = obj.size / 2

    def axis(c: float) -> np.ndarray:
        k = np.arange(math.floor((c - half) / res) - 1, math.ceil((c + half) / res) + 1)
        return k[np.abs((k + 0.5) * res - c) <= half + 1e-9]

    ix, iy = axis(cx), axis(cy)
    xs, ys = (ix + 0.5) * res, (iy + 0.5) * res
    kz0 = np.floor(seafloor.height(xs[None, :], ys[:, None]) / res - 0.5 + 1e-9).astype(np.int64) + 1
    k, r, c = np.meshgrid(np.arange(n_layers), np.arange(iy.size), np.arange(ix.size), indexing="ij")
    zs = (kz0[r, c] + k + 0.5) * res
    pts = np.stack([xs[c], ys[r], zs], axis=-1).reshape(-1, 3)
    inside = obj.contains(pts)
    return ix[c.ravel()[inside]], iy[r.ravel()[inside]], k.ravel()[inside]


def _parse_object(i: int, o, floor: Seafloor) -> LitterObject:
    where = f"objects[{i}]"
    if not isinstance(o, dict):
        raise ValueError(f"{where} must be an object, got {type(o).__name__}")
    check_keys(where, o, _OBJECT_KEYS, ("class", "center"))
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
    colour = o.get("colour")
    if colour is not None:
        colour = v.positive_int(f"{where}.colour", colour, 0, N_COLOURS - 1)
    return LitterObject(cls=klass, center=(x, y, z), size=size, colour=colour)
