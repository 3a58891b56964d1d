"""A 3D view of a map, rendered headless with open3d's ray caster (no window, no GPU).

The voxels with ``b`` above a threshold become cubes (open3d ``VoxelGrid`` geometry), the
seafloor is the scene's own mesh, and one ray per pixel from a perspective eye gives depth,
which surface it hit and its normal; colour is the voxel's occupancy (viridis) or sand for the
floor, shaded by a head light. The result is an RGB array that any notebook shows inline.
"""

from __future__ import annotations

import numpy as np

from .._util.o3d import open3d as o3d
from ..mapping.voxelmap import VoxelMap
from ..world.scene import Scene

_SAND = np.array([0.78, 0.72, 0.58])
_WATER = np.array([0.06, 0.16, 0.24])


def _cube_mesh(centers: np.ndarray, size: float) -> tuple[np.ndarray, np.ndarray]:
    """One axis-aligned cube per centre: (8n, 3) vertices and (12n, 3) triangles."""
    unit = o3d.geometry.TriangleMesh.create_box(1.0, 1.0, 1.0)
    v0 = (np.asarray(unit.vertices) - 0.5) * size
    t0 = np.asarray(unit.triangles)
    verts = (centers[:, None, :] + v0[None]).reshape(-1, 3)
    tris = (t0[None] + 8 * np.arange(len(centers))[:, None, None]).reshape(-1, 3)
    return verts.astype(np.float32), tris.astype(np.uint32)


def render_map(
    vmap: VoxelMap,
    scene: Scene,
    threshold: float = 0.5,
    eye=(21.0, -12.0, 14.0),
    look_at=None,
    fov_deg: float = 55.0,
    size=(640, 400),
) -> np.ndarray:
    """RGB image (H, W, 3) in [0, 1] of the voxels with ``b > threshold`` over the seafloor,
    seen from ``eye`` (x, y in m, height above the floor in m) towards ``look_at`` (default: the
    centre of the area on the floor)."""
    from matplotlib import colormaps

    from ..sim.raycast import _floor_mesh

    b = vmap.b
    keep = np.flatnonzero(b > threshold)
    rc = o3d.t.geometry.RaycastingScene()
    rc.add_triangles(*_floor_mesh(scene))
    if keep.size:
        rc.add_triangles(*_cube_mesh(vmap.centers[keep], vmap.res))
    (x0, x1), (y0, y1) = scene.bounds
    floor = float(np.median(scene.height(np.array([(x0 + x1) / 2]), np.array([(y0 + y1) / 2]))))
    if look_at is None:
        look_at = ((x0 + x1) / 2, (y0 + y1) / 2, floor)
    eye = np.array([eye[0], eye[1], floor + eye[2]])
    w, h = size
    rays = o3d.t.geometry.RaycastingScene.create_rays_pinhole(
        fov_deg=fov_deg, center=list(look_at), eye=list(eye), up=[0, 0, 1], width_px=w, height_px=h
    )
    ans = rc.cast_rays(rays)
    t = ans["t_hit"].numpy()
    gid = ans["geometry_ids"].numpy()
    prim = ans["primitive_ids"].numpy()
    n = ans["primitive_normals"].numpy()
    d = rays.numpy()[..., 3:]
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    shade = np.clip(np.abs((n * d).sum(-1)), 0.0, 1.0)[..., None] * 0.7 + 0.3
    img = np.broadcast_to(_WATER, (h, w, 3)).copy()
    hit = np.isfinite(t)
    is_floor = hit & (gid == 0)
    img[is_floor] = _SAND * shade[is_floor]
    is_vox = hit & (gid == 1)
    if is_vox.any():
        colors = colormaps["viridis"](b[keep])[:, :3]
        img[is_vox] = colors[prim[is_vox] // 12] * shade[is_vox]
    # Distance fades to water, as the camera simulator does.
    fade = np.exp(-np.where(hit, t, 0.0) / 150.0)[..., None]
    img = np.where(hit[..., None], img * fade + _WATER * (1 - fade), img)
    return np.ascontiguousarray(img[::-1, ::-1])  # the pinhole rays come out rotated by 180 degrees
