"""A map's voxels out of litterlab: an open3d point cloud, and an OctoMap file (pyoctomap).

:meth:`VoxelMap.to_pointcloud <litterlab.mapping.voxelmap.VoxelMap.to_pointcloud>`,
``to_voxelgrid`` and ``to_octomap`` are the entry points; these are their bodies, which import
open3d, matplotlib or pyoctomap only when called.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def pointcloud(centers: np.ndarray, b: np.ndarray, threshold: float) -> Any:
    """The voxels with ``b > threshold`` as an open3d point cloud coloured by occupancy (viridis).

    Parameters
    ----------
    centers : (N, 3) float
        Voxel centres (m).
    b : (N,) float
        Occupancy probabilities.
    threshold : float
        Voxels with ``b`` above this are kept.
    """
    from matplotlib import colormaps

    from .._util.o3d import open3d as o3d

    keep = b > threshold
    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(centers[keep]))
    pc.colors = o3d.utility.Vector3dVector(colormaps["viridis"](b[keep])[:, :3])
    return pc


def check_octomap_path(path: str | Path) -> Path:
    """``path`` if it names an OctoMap file (``.ot`` or ``.bt``), else one ``ValueError``."""
    path = Path(path)
    if path.suffix not in (".ot", ".bt"):
        raise ValueError(f"OctoMap files end in .ot (probabilities) or .bt (binary), got {path.name}")
    return path


def octomap(path: Path, centers: np.ndarray, logodds: np.ndarray, res: float, clamp: tuple[float, float]) -> Path:
    """Write the voxels' log-odds as an OctoMap tree: ``.ot`` (probabilities) or ``.bt`` (binary).

    Parameters
    ----------
    path : Path
        The file (``.ot`` or ``.bt``).
    centers : (N, 3) float
        Voxel centres (m), on OctoMap's lattice of edge ``res``.
    logodds : (N,) float
        Each voxel's log-odds.
    res : float
        Voxel edge (m).
    clamp : (float, float)
        The map's probability clamp, kept in the file (OctoMap's own default is [0.12, 0.97]).
    """
    import pyoctomap

    from .._util.io import atomic_write

    check_octomap_path(path)
    tree = pyoctomap.OcTree(res)
    tree.setClampingThresMin(clamp[0])
    tree.setClampingThresMax(clamp[1])
    for point, value in zip(centers.tolist(), logodds.tolist(), strict=True):
        tree.updateNode(point, float(value), True)
    tree.updateInnerOccupancy()
    if path.suffix == ".ot":
        return atomic_write(path, lambda p: tree.write(str(p)))
    return atomic_write(path, lambda p: tree.writeBinary(str(p)))
