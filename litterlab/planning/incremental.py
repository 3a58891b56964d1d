"""Eq. (6) kept up to date between decisions instead of recomputed over the whole map.

A full rescoring computes every voxel's value ``h_i + alpha I(b_i in [b_lo, b_hi])``, the
row-wise prefix sums ``P`` of those values, and for every candidate the sum over its runs of
``P[end] - P[start]`` (:meth:`~.fov.RunLengthFOV.scores`). Between two decisions only the voxels
the sensors saw on the leg change. :class:`IncrementalScores` keeps the values, the prefix sums
and the scores, and after a leg

1. recomputes the values of the voxels whose log-odds changed,
2. rebuilds the prefix sums of the rows (one layer, one y) that hold such a voxel,
3. rescores the candidates that have a run in one of those rows (a bit per candidate and row
   says which), from all of their runs.

Each step repeats the full computation's own arithmetic on a subset (elementwise values, a
cumulative sum along each row, and a per-candidate sum of its runs in the same order), so the
scores are bit for bit those of a full rescoring; only candidates that cannot see a changed
voxel keep their score. A decision then costs in proportion to what changed, not to the map.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..mapping.voxelmap import VoxelMap, probability
from .fov import RunLengthFOV

#: Voxels or rows per chunk when values and prefix sums are refreshed, and runs per chunk when
#: the candidates' row sets are built: the temporaries stay a few MiB on any map.
RUN_BLOCK = 1 << 18


class IncrementalScores:
    """Eq. (6) scores of every candidate of ``fov``, updated from what changed in the map.

    Parameters
    ----------
    fov : RunLengthFOV
        The candidates' fields of view.
    value_fn : callable
        Per-voxel value of eq. (6) from beliefs ``b`` (elementwise).
    """

    def __init__(self, fov: RunLengthFOV, value_fn: Callable[[np.ndarray], np.ndarray]):
        self.fov, self.value_fn = fov, value_fn
        layers, ny, nx = fov.shape
        self._row_len = nx + 1
        # which rows (one layer, one y) each candidate has a run in, one bit a row: the
        # candidates a changed row touches are those whose bit for it is set
        self._rows = _row_bits(fov, layers * ny)
        self._logodds: np.ndarray | None = None
        self.values = np.zeros(0)
        self.prefix = np.zeros((0, self._row_len))  # allocated by the first full()
        self.scores = np.zeros(fov.n_candidates)

    def full(self, vmap: VoxelMap) -> np.ndarray:
        """Score every candidate from scratch (the first decision of an episode)."""
        layers, ny, nx = self.fov.shape
        self.values = vmap.blockwise(self.value_fn)
        if self.prefix.shape != (layers * ny, nx + 1):
            self.prefix = np.zeros((layers * ny, nx + 1))  # its first column stays 0
        np.cumsum(self.values.reshape(layers * ny, nx), axis=-1, out=self.prefix[:, 1:])
        self.scores = self.fov.sums(self.prefix.ravel(), np.arange(self.fov.n_candidates))
        self._logodds = vmap.logodds.copy()
        return self.scores

    def update(self, vmap: VoxelMap) -> np.ndarray:
        """The scores after whatever changed in ``vmap`` since the last call (first call: all)."""
        if self._logodds is None or self._logodds.shape != vmap.logodds.shape:
            return self.full(vmap)
        changed = np.flatnonzero(vmap.logodds != self._logodds)
        if changed.size == 0:
            return self.scores
        layers, ny, nx = self.fov.shape
        rows = []
        for s in range(0, changed.size, RUN_BLOCK):
            c = changed[s : s + RUN_BLOCK]
            lo = self._logodds[c] = vmap.logodds[c]
            self.values[c] = self.value_fn(probability(lo))  # VoxelMap.b on the subset
            r = c // nx  # sorted, as c is
            rows.append(r[np.r_[True, r[1:] != r[:-1]]])
        rows_all = _sorted_unique(rows)
        values = self.values.reshape(-1, nx)
        step = max(1, RUN_BLOCK // (nx + 1))
        for s in range(0, rows_all.size, step):
            r = rows_all[s : s + step]
            self.prefix[r, 1:] = np.cumsum(values[r], axis=-1)
        # candidates with a run in a changed row
        hit = np.zeros(layers * ny, dtype=bool)
        hit[rows_all] = True
        packed = np.packbits(hit)
        nz = np.flatnonzero(packed)
        touched = np.flatnonzero((self._rows[:, nz] & packed[nz]).any(axis=1))
        self.scores[touched] = self.fov.sums(self.prefix.ravel(), touched)
        return self.scores


def _row_bits(fov: RunLengthFOV, n_rows: int) -> np.ndarray:
    """(candidates, ceil(n_rows / 8)) packed bits: candidate ``j`` has a run in row ``r``."""
    out = np.zeros((fov.n_candidates, (n_rows + 7) // 8), dtype=np.uint8)
    ptr, row_len = fov.ptr, fov.shape[2] + 1
    cap = max(1, RUN_BLOCK // max(n_rows, 1))  # candidates a block, so that it stays RUN_BLOCK bools
    first = 0
    while first < fov.n_candidates:
        # whole candidates, about RUN_BLOCK runs (at least one candidate)
        last = int(np.searchsorted(ptr, ptr[first] + RUN_BLOCK, side="right")) - 1
        last = min(max(last, first + 1), first + cap, fov.n_candidates)
        block = np.zeros((last - first, n_rows), dtype=bool)
        own = np.repeat(np.arange(last - first), np.diff(ptr[first : last + 1]))
        block[own, fov.start[ptr[first] : ptr[last]] // row_len] = True
        out[first:last] = np.packbits(block, axis=1)
        first = last
    return out


def _sorted_unique(parts: list[np.ndarray]) -> np.ndarray:
    """Unique values of sorted, each-unique arrays that follow one another in order (only the
    seams can repeat)."""
    u = np.concatenate(parts)
    return u[np.r_[True, u[1:] != u[:-1]]] if u.size else u
