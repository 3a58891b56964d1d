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

from .._util.parallel import local_threads
from ..mapping.lattice import LatticeView
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import VoxelMap
from ..world.sensors import Pose, Sensor

#: Runs per chunk when candidates are scored: the temporaries stay a few MiB on any map (each
#: candidate's runs are summed in order within one chunk, so the sums are those of one pass).
RUN_BLOCK = 1 << 18


@dataclass
class RunLengthFOV:
    """Every candidate's field of view as runs along x: run ``k`` covers the prefix-sum indices
    ``[start[k], start[k] + length[k])``, and candidate ``j`` owns runs ``ptr[j]:ptr[j + 1]``
    (a CSR layout: 6 bytes a run, where a start, an end and an owner per run took 12).

    Parameters
    ----------
    start : (K,) int
        Each run's first index into the flat ``(layers, ny, nx + 1)`` prefix-sum array.
    length : (K,) int
        Voxels in each run.
    ptr : (n_candidates + 1,) int
        Each candidate's first run, and the total.
    n_candidates : int
        Number of candidates.
    shape : (int, int, int)
        The map's ``(layers, ny, nx)``.
    """

    start: np.ndarray  # flat index into the (layers, ny, nx + 1) prefix-sum array
    length: np.ndarray  # voxels in the run (uint16 where rows are shorter than 65536 voxels)
    ptr: np.ndarray  # (n_candidates + 1,) first run of each candidate, and the total
    n_candidates: int
    shape: tuple[int, int, int]

    @classmethod
    def empty(cls) -> RunLengthFOV:
        """No candidates (a planner before its first :meth:`reset`)."""
        z = np.zeros(0, dtype=np.int64)
        return cls(z, z.astype(np.uint16), np.zeros(1, dtype=np.int64), 0, (0, 0, 0))

    @classmethod
    def from_runs(cls, start, end, owner, n_candidates: int, shape: tuple[int, int, int]) -> RunLengthFOV:
        """From runs ``[start, end)`` listed candidate by candidate (as :func:`encode_runs` emits them).

        Parameters
        ----------
        start, end : (K,) int
            Each run's first and one-past-last prefix-sum index.
        owner : (K,) int
            Each run's candidate, non-decreasing.
        n_candidates : int
            Number of candidates.
        shape : (int, int, int)
            The map's ``(layers, ny, nx)``.
        """
        start, end, owner = (np.asarray(a) for a in (start, end, owner))
        if owner.size and not (np.diff(owner) >= 0).all():
            raise ValueError("runs must be ordered by candidate (as encode_runs emits them)")
        ptr = np.searchsorted(owner, np.arange(n_candidates + 1))
        return cls(start, (end - start).astype(_length_dtype(shape)), ptr, n_candidates, shape)

    @property
    def end(self) -> np.ndarray:
        """One past each run's last prefix-sum index (computed)."""
        return self.start + self.length

    @property
    def owner(self) -> np.ndarray:
        """Candidate of each run (computed)."""
        return np.repeat(np.arange(self.n_candidates, dtype=np.int32), np.diff(self.ptr))

    @property
    def counts(self) -> np.ndarray:
        """Voxels in each candidate's field of view."""
        total = np.concatenate([[0], np.cumsum(self.length, dtype=np.int64)])
        return (total[self.ptr[1:]] - total[self.ptr[:-1]]).astype(float)

    def scores(self, values: np.ndarray) -> np.ndarray:
        """``sum_{i in phi(w)} values[i]`` for every candidate ``w``.

        Parameters
        ----------
        values : (N,) float
            Per-voxel values, in map storage order.
        """
        layers, ny, nx = self.shape
        prefix = np.zeros((layers, ny, nx + 1))
        np.cumsum(values.reshape(self.shape), axis=-1, out=prefix[..., 1:])
        return self.sums(prefix.ravel(), np.arange(self.n_candidates))

    def sums(self, flat_prefix: np.ndarray, cands: np.ndarray) -> np.ndarray:
        """For each of ``cands``, the sum over its runs, in order, of ``P[end] - P[start]`` on the
        flat prefix sums ``P`` (compiled: :func:`._kernels.run_sums`; :meth:`sums_numpy` is the
        same sums in numpy).

        Parameters
        ----------
        flat_prefix : (layers * ny * (nx + 1),) float
            Row-wise prefix sums of the values, flattened.
        cands : (C,) int
            Candidate indices.
        """
        from ._kernels import run_sums

        cands = np.asarray(cands, dtype=np.int64)
        return run_sums(np.ascontiguousarray(flat_prefix, dtype=float), self.start, self.length, self.ptr, cands)

    def sums_numpy(self, flat_prefix: np.ndarray, cands: np.ndarray) -> np.ndarray:
        """:meth:`sums` in numpy, a chunk of whole candidates at a time (the reference the tests
        compare the compiled loop with).

        Parameters
        ----------
        flat_prefix : (layers * ny * (nx + 1),) float
            Row-wise prefix sums of the values, flattened.
        cands : (C,) int
            Sorted candidate indices.
        """
        out = np.zeros(cands.size)
        if cands.size == 0:
            return out
        ptr = self.ptr
        ends = np.cumsum(ptr[cands + 1] - ptr[cands])
        cuts = np.searchsorted(ends, np.arange(RUN_BLOCK, ends[-1], RUN_BLOCK), side="left")
        lo = 0
        for c in np.split(cands, np.unique(cuts[(cuts > 0) & (cuts < cands.size)])):
            n = ptr[c + 1] - ptr[c]
            runs = _ranges(ptr[c], ptr[c + 1])
            s = self.start[runs]
            d = flat_prefix[s + self.length[runs]] - flat_prefix[s]
            out[lo : lo + c.size] = np.bincount(np.repeat(np.arange(c.size), n), weights=d, minlength=c.size)
            lo += c.size
        return out

    def members(self, candidate: int) -> np.ndarray:
        """Map-storage indices of the voxels in one candidate's field of view.

        Parameters
        ----------
        candidate : int
            The candidate's index.
        """
        _layers, _ny, nx = self.shape
        k0, k1 = int(self.ptr[candidate]), int(self.ptr[candidate + 1])
        row, col = np.divmod(self.start[k0:k1].astype(np.int64), nx + 1)
        length = self.length[k0:k1].astype(np.int64)
        # run k covers row * nx + col + [0, length): its first voxel, then one per position
        first = row * nx + col - (np.cumsum(length) - length)
        return np.repeat(first, length) + np.arange(int(length.sum()), dtype=np.int64)


def _length_dtype(shape: tuple[int, int, int]) -> type:
    return np.uint16 if shape[2] < 2**16 else np.uint32


def _ranges(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Concatenation of ``arange(lo[k], hi[k])`` for every k, vectorised."""
    n = hi - lo
    keep = n > 0
    lo, n = lo[keep], n[keep]
    if n.size == 0:
        return np.zeros(0, dtype=np.int64)
    starts = np.repeat(lo - np.concatenate([[0], np.cumsum(n)[:-1]]), n)
    return starts + np.arange(int(n.sum()))


def _sorted_union(parts: list[np.ndarray]) -> np.ndarray:
    """Sorted unique union of index arrays that are each sorted (a query's are): a stable sort
    of the concatenation merges the sorted runs in linear time. With
    :func:`~litterlab.mapping.lattice.runs_of`, the numpy reference of the compiled
    :func:`._kernels.union_of_runs` (``tests/test_planners.py``)."""
    if len(parts) == 1:
        return parts[0]
    u = np.concatenate(parts)
    u.sort(kind="stable")
    keep = np.ones(u.size, dtype=bool)
    keep[1:] = u[1:] != u[:-1]
    return u[keep]


def encode_runs(masks: np.ndarray, first: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run-length encode ``masks`` (C, layers, ny, nx) along x; returns ``(start, end, owner)``.

    Parameters
    ----------
    masks : (C, layers, ny, nx) bool
        Per candidate, the voxels in view.
    first : int
        Index of the first candidate (for chunks).
    """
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

    Parameters
    ----------
    vmap : VoxelMap
        The map (its geometry only).
    candidates : (C, 3) float
        Candidate waypoints ``(x, y, yaw)``.
    depth : float
        The operating depth (m).
    sensors : dict
        ``{name: Sensor}`` whose views are united.
    models : dict
        ``{name: SensorModel}``, for ``utility="informative"``.
    utility : {"paper", "informative"}
        Every voxel in the frustum, or only informative ones.
    threshold : float
        Smallest ``t_hat - f_hat`` that counts as informative.
    """
    key = _fov_key(vmap, candidates, depth, sensors, models, utility, threshold)
    if key in _FOV_CACHE:
        _FOV_CACHE.move_to_end(key)
        return _FOV_CACHE[key]
    from ._kernels import union_of_runs

    view = LatticeView(vmap)
    # int32 where the indices fit (any map under 2^31 prefix-sum entries): half the memory, and
    # cast per candidate, so the concatenation never holds the int64 runs of the whole map
    kind = np.int32 if vmap.size + vmap.n_layers * vmap.ny < 2**31 else np.int64
    span = _length_dtype(vmap.shape)
    looks: list[tuple] = []  # per sensor: (sensor, reach, tables, informative bins)
    for name, sensor in sensors.items():
        model = models[name] if utility == "informative" else None
        if model is None:
            looks.append((sensor, None, None, None))
        else:
            looks.append((sensor, model.reach(threshold), model, model.informative(threshold)))

    def runs(j: int) -> tuple[np.ndarray, np.ndarray]:
        x, y, yaw = candidates[j]
        pose = Pose(float(x), float(y), depth, float(yaw))
        (s, e), *others = [view.query_runs(sensor, pose, reach, model, info) for sensor, reach, model, info in looks]
        for other in others:  # the union of the sensors' fields of view
            s, e = union_of_runs(s, e, *other)
        return s.astype(kind), (e - s).astype(span)

    # Candidates are independent and the compiled queries release the GIL: threads share them
    # (the same runs in the same order whatever their number; one in a pool's worker).
    threads = min(local_threads(), max(1, len(candidates) // 64))
    if threads > 1:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(threads) as pool:
            per = list(pool.map(runs, range(len(candidates))))
    else:
        per = [runs(j) for j in range(len(candidates))]
    starts, lengths = [s for s, _ in per], [n for _, n in per]
    ptr = np.zeros(len(candidates) + 1, dtype=np.int64)
    np.cumsum([s.size for s in starts], out=ptr[1:])
    start = np.concatenate(starts).astype(kind, copy=False) if starts else np.zeros(0, dtype=kind)
    length: np.ndarray = np.concatenate(lengths).astype(span, copy=False) if lengths else np.zeros(0, dtype=span)
    for a in (start, length, ptr):
        a.flags.writeable = False  # shared through the cache: nobody may edit it in place
    fov = RunLengthFOV(start, length, ptr, len(candidates), vmap.shape)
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
