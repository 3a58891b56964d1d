"""Every candidate's field of view ``phi(w)`` of eq. (6), run-length encoded and cached.

``phi(w)`` depends on the map's geometry only, never on its beliefs, so it is computed once per
map. Stored as a dense candidate x voxel matrix it would be huge (the sonar sees most of the
map from everywhere), so each candidate's ``phi(w)`` is run-length encoded along x: within one
row of one layer the voxels in view form a few contiguous runs. The score of every candidate is
then a gather from the row-wise prefix sums of the voxel values, ``P[end] - P[start]``, summed
per candidate: exact, and one pass over a few hundred thousand runs instead of tens of millions
of matrix entries.

Cached fields of view are shared by every planner on the same map, so their arrays are
read-only; :func:`clear_fov_cache` empties the cache.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from ..mapping.lattice import LatticeView
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import VoxelMap
from ..world.sensors import Pose, Sensor


@dataclass
class RunLengthFOV:
    """Every candidate's field of view as runs ``[start, end)`` along x, in prefix-sum indices."""

    start: np.ndarray  # flat index into the (layers, ny, nx + 1) prefix-sum array
    end: np.ndarray
    owner: np.ndarray  # candidate of each run
    n_candidates: int
    shape: tuple[int, int, int]

    @classmethod
    def empty(cls) -> RunLengthFOV:
        """No candidates (a planner before its first :meth:`reset`)."""
        z = np.zeros(0, dtype=np.int64)
        return cls(z, z, z, 0, (0, 0, 0))

    @property
    def counts(self) -> np.ndarray:
        """Voxels in each candidate's field of view."""
        return np.bincount(self.owner, weights=(self.end - self.start).astype(float), minlength=self.n_candidates)

    def scores(self, values: np.ndarray) -> np.ndarray:
        """``sum_{i in phi(w)} values[i]`` for every candidate ``w``."""
        layers, ny, nx = self.shape
        prefix = np.zeros((layers, ny, nx + 1))
        np.cumsum(values.reshape(self.shape), axis=-1, out=prefix[..., 1:])
        flat = prefix.ravel()
        out = np.bincount(self.owner, weights=flat[self.end] - flat[self.start], minlength=self.n_candidates)
        return out.astype(float)  # bincount of no runs at all is integer

    def members(self, candidate: int) -> np.ndarray:
        """Map-storage indices of the voxels in one candidate's field of view."""
        _layers, _ny, nx = self.shape
        sel = self.owner == candidate
        out = []
        for s, e in zip(self.start[sel], self.end[sel], strict=True):
            row, col = divmod(int(s), nx + 1)
            out.append(row * nx + np.arange(col, col + int(e - s)))
        return np.concatenate(out) if out else np.zeros(0, dtype=np.int64)


def _sorted_union(parts: list[np.ndarray]) -> np.ndarray:
    """Sorted unique union of index arrays that are each sorted (a query's are): a stable sort
    of the concatenation merges the sorted runs in linear time."""
    if len(parts) == 1:
        return parts[0]
    u = np.concatenate(parts)
    u.sort(kind="stable")
    keep = np.ones(u.size, dtype=bool)
    keep[1:] = u[1:] != u[:-1]
    return u[keep]


def runs_of(idx: np.ndarray, nx: int) -> tuple[np.ndarray, np.ndarray]:
    """Runs ``[start, end)`` (prefix-sum indices, rows of ``nx + 1``) of sorted unique voxel indices
    ``idx`` of a ``(layers, ny, nx)`` map: maximal stretches of consecutive voxels along x in one
    row. The same runs :func:`encode_runs` finds in a mask of those voxels, in the same order, at
    a cost in proportion to the voxels rather than to the map."""
    if idx.size == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    row, col = np.divmod(idx.astype(np.int64), nx)
    new = np.ones(idx.size, dtype=bool)
    new[1:] = (np.diff(idx) != 1) | (row[1:] != row[:-1])
    first = np.flatnonzero(new)
    last = np.append(first[1:], idx.size) - 1
    base = row[first] * (nx + 1)
    return base + col[first], base + col[last] + 1


def encode_runs(masks: np.ndarray, first: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run-length encode ``masks`` (C, layers, ny, nx) along x; returns ``(start, end, owner)``."""
    c, layers, ny, nx = masks.shape
    padded = np.zeros((c, layers, ny, nx + 2), dtype=np.int8)
    padded[..., 1:-1] = masks
    d = np.diff(padded, axis=-1)  # +1 where a run starts, -1 one past where it ends
    cs, ks, ys, xs = np.nonzero(d == 1)
    _, ke, ye, xe = np.nonzero(d == -1)
    row_s = (ks * ny + ys) * (nx + 1)
    row_e = (ke * ny + ye) * (nx + 1)
    return row_s + xs, row_e + xe, cs + first


_FOV_CACHE: OrderedDict[str, RunLengthFOV] = OrderedDict()
_FOV_CACHE_SIZE = 8


def candidate_fov(
    vmap: VoxelMap,
    candidates: np.ndarray,
    depth: float,
    sensors: dict[str, Sensor],
    models: dict[str, SensorModel],
    utility: str = "paper",
    threshold: float = 0.05,
) -> RunLengthFOV:
    """``phi(w)`` of every candidate: union over ``sensors``, run-length encoded, cached per map.

    With ``utility="informative"`` a voxel counts only where that sensor's table is informative.
    """
    key = _fov_key(vmap, candidates, depth, sensors, models, utility, threshold)
    if key in _FOV_CACHE:
        _FOV_CACHE.move_to_end(key)
        return _FOV_CACHE[key]
    view = LatticeView(vmap)
    nx = vmap.shape[2]
    # int32 where the indices fit (any map under 2^31 prefix-sum entries): half the memory, and
    # cast per candidate, so the concatenation never holds the int64 runs of the whole map
    kind = np.int32 if vmap.size + vmap.n_layers * vmap.ny < 2**31 else np.int64
    starts, ends, owners = [], [], []
    for j, (x, y, yaw) in enumerate(candidates):
        pose = Pose(float(x), float(y), depth, float(yaw))
        parts = []
        for name, sensor in sensors.items():
            model = models[name] if utility == "informative" else None
            info = model.informative(threshold) if model is not None else None
            reach = model.reach(threshold) if model is not None else None
            parts.append(view.query(sensor, pose, reach, model, info)[0])
        s, e = runs_of(_sorted_union(parts), nx)
        starts.append(s.astype(kind))
        ends.append(e.astype(kind))
        owners.append(np.full(s.size, j, dtype=np.int32))
    start, end, owner = (np.concatenate(a).astype(kind, copy=False) for a in (starts, ends, owners))
    for a in (start, end, owner):
        a.flags.writeable = False  # shared through the cache: nobody may edit it in place
    fov = RunLengthFOV(start, end, owner, len(candidates), vmap.shape)
    _FOV_CACHE[key] = fov
    while len(_FOV_CACHE) > _FOV_CACHE_SIZE:
        _FOV_CACHE.popitem(last=False)
    return fov


def _fov_key(vmap, candidates, depth, sensors, models, utility, threshold) -> str:
    h = hashlib.sha1()
    h.update(repr((vmap.ix0, vmap.iy0, vmap.nx, vmap.ny, vmap.n_layers, vmap.res, depth, utility, threshold)).encode())
    h.update(vmap.kz0.tobytes())
    h.update(np.ascontiguousarray(candidates).tobytes())
    for name in sorted(sensors):
        h.update(repr(sensors[name].describe()).encode())
        if utility == "informative":
            h.update(models[name].flat_tp.tobytes())
            h.update(models[name].flat_fp.tobytes())
    return h.hexdigest()


def clear_fov_cache() -> None:
    """Forget every cached field of view (they are recomputed on next use)."""
    _FOV_CACHE.clear()
