"""A scene as an open3d ray-casting scene (:class:`RaycastScene`; not a :class:`litterlab.worlds.World`,
which says what the sensors meet): the seafloor mesh from the known height field and one
mesh per litter object, built once per scene and cached.
"""

from __future__ import annotations

import hashlib
import json
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from .._util.o3d import open3d as o3d
from ..world.scene import Scene

#: How far the seafloor mesh extends beyond the search area (m): the sensors look past its edge.
FLOOR_MARGIN = 32.0
#: Seafloor mesh spacing inside the area and in the margin (m).
FLOOR_STEP = (0.5, 1.5)
SPHERE_RESOLUTION = 16
_CACHE: OrderedDict[str, RaycastScene] = OrderedDict()
_CACHE_SIZE = 4


class Hits(NamedTuple):
    """First hits of a bundle of rays (arrays of the bundle's shape)."""

    t: np.ndarray  #: distance (inf on a miss)
    obj: np.ndarray  #: litter object index, -1 for floor, clutter or a miss
    normals: np.ndarray  #: unit surface normal at the hit (zeros on a miss)
    clutter: np.ndarray  #: clutter item index, -1 for anything else


@dataclass
class RaycastScene:
    """Ray-casting scene of one :class:`Scene` and the geometry-id lookups the renderers need."""

    scene: Scene
    raycaster: Any
    object_of_geometry: np.ndarray  # geometry id -> object index (-1: seafloor); last entry for INVALID_ID
    label_of_object: np.ndarray  # object index -> class label (1 cube, 2 sphere); last entry 0
    clutter_of_geometry: np.ndarray  # geometry id -> clutter item index (-1: not clutter); same layout

    def cast(self, origins: np.ndarray, dirs: np.ndarray) -> Hits:
        """First hits of rays from ``origins`` along unit ``dirs`` (..., 3)."""
        shape = dirs.shape[:-1]
        rays = np.empty((*shape, 6), dtype=np.float32)
        rays[..., :3] = origins
        rays[..., 3:] = dirs
        ans = self.raycaster.cast_rays(o3d.core.Tensor(rays))
        t = ans["t_hit"].numpy()
        gid = ans["geometry_ids"].numpy().astype(np.int64)
        gid = np.where(gid == o3d.t.geometry.RaycastingScene.INVALID_ID, len(self.object_of_geometry) - 1, gid)
        normals = ans["primitive_normals"].numpy()
        return Hits(t, self.object_of_geometry[gid], normals, self.clutter_of_geometry[gid])


def raycast_scene(scene: Scene) -> RaycastScene:
    """The cached :class:`RaycastScene` of ``scene`` (keyed by the scene's content, not its identity)."""
    # The placed clutter too: a scene copied with its objects removed keeps the clutter that was
    # placed around them, which its spec alone would not reproduce.
    items = [(c.kind, list(c.center), c.size, c.yaw, c.shape_seed) for c in scene.clutter]
    key = hashlib.sha1(json.dumps([scene.to_dict(), items], sort_keys=True).encode()).hexdigest()
    if scene.seafloor.points is not None:
        key += hashlib.sha1(scene.seafloor.points.tobytes()).hexdigest()
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    w = build_raycast_scene(scene)
    _CACHE[key] = w
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return w


def build_raycast_scene(scene: Scene) -> RaycastScene:
    rc = o3d.t.geometry.RaycastingScene()
    ids = [rc.add_triangles(*_floor_mesh(scene))]
    owner = {ids[0]: -1}
    clutter_owner: dict[int, int] = {}
    for k, item in enumerate(scene.clutter):
        clutter_owner[rc.add_triangles(*item.mesh())] = k
    for j, o in enumerate(scene.objects):
        if o.cls == "cube":
            m = o3d.geometry.TriangleMesh.create_box(o.size, o.size, o.size)
            m.translate(np.asarray(o.center) - o.size / 2)
        else:
            m = o3d.geometry.TriangleMesh.create_sphere(o.size / 2, resolution=SPHERE_RESOLUTION)
            m.translate(np.asarray(o.center))
        gid = rc.add_triangles(np.asarray(m.vertices, np.float32), np.asarray(m.triangles, np.uint32))
        owner[gid] = j
    size = max([*owner, *clutter_owner]) + 2  # the last entry stands for INVALID_ID (a miss)
    lut = np.full(size, -1, dtype=np.int64)
    for gid, j in owner.items():
        lut[gid] = j
    clutter_lut = np.full(size, -1, dtype=np.int64)
    for gid, k in clutter_owner.items():
        clutter_lut[gid] = k
    labels = np.array([1 if o.cls == "cube" else 2 for o in scene.objects] + [0], dtype=np.int64)
    return RaycastScene(scene, rc, lut, labels, clutter_lut)


def _floor_mesh(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """Triangulated height field: fine over the area, coarse in the margin around it."""
    (x0, x1), (y0, y1) = scene.bounds
    fine, coarse = FLOOR_STEP
    xs = _axis(x0, x1, fine, coarse)
    ys = _axis(y0, y1, fine, coarse)
    X, Y = np.meshgrid(xs, ys)
    Z = scene.height(X, Y)
    verts = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1).astype(np.float32)
    ny, nx = X.shape
    i = (np.arange(ny - 1)[:, None] * nx + np.arange(nx - 1)[None, :]).ravel()
    quads = np.stack([i, i + 1, i + nx + 1, i + nx], axis=1)
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]).astype(np.uint32)
    return verts, tris


def _axis(lo: float, hi: float, fine: float, coarse: float) -> np.ndarray:
    inner = np.arange(lo, hi + fine / 2, fine)
    left = np.arange(lo - FLOOR_MARGIN, lo, coarse)
    right = np.arange(hi + coarse, hi + FLOOR_MARGIN + coarse / 2, coarse)
    return np.concatenate([left, inner, right])
