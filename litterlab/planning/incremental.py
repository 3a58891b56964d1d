"""Eq. (6) kept up to date between decisions instead of recomputed over the whole map.

A full rescoring computes every voxel's value ``h_i + alpha I(b_i in [b_lo, b_hi])``, the
row-wise prefix sums ``P`` of those values, and for every candidate the sum over its runs of
``P[end] - P[start]`` (:meth:`~.fov.RunLengthFOV.scores`). Between two decisions only the voxels
the sensors saw on the leg change. :class:`IncrementalScores` keeps the values, the prefix sums
and the scores, and after a leg

1. recomputes the values of the voxels whose log-odds changed,
2. rebuilds the prefix sums of the rows (one layer, one y) that hold such a voxel,
3. rescores the candidates that have a run in one of those rows, from all of their runs.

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

#: Runs per chunk when candidates are rescored, and voxels or rows per chunk when values and
#: prefix sums are refreshed: the temporaries stay a few MiB on any map (the sums are the same
#: as in one pass: each candidate's runs are summed in order within one chunk).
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
        run_row = fov.start // self._row_len
        # runs grouped by row (CSR), to find the candidates a changed row touches
        self._by_row = np.argsort(run_row, kind="stable").astype(fov.start.dtype, copy=False)
        self._row_ptr = np.searchsorted(run_row[self._by_row], np.arange(layers * ny + 1))
        # runs grouped by candidate: encode_runs emits them candidate by candidate
        if fov.owner.size and not (np.diff(fov.owner) >= 0).all():
            raise ValueError("runs must be ordered by candidate (as encode_runs emits them)")
        self._cand_ptr = np.searchsorted(fov.owner, np.arange(fov.n_candidates + 1))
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
        self.scores = np.zeros(self.fov.n_candidates)
        self._rescore(np.arange(self.fov.n_candidates))
        self._logodds = vmap.logodds.copy()
        return self.scores

    def update(self, vmap: VoxelMap) -> np.ndarray:
        """The scores after whatever changed in ``vmap`` since the last call (first call: all)."""
        if self._logodds is None or self._logodds.shape != vmap.logodds.shape:
            return self.full(vmap)
        changed = np.flatnonzero(vmap.logodds != self._logodds)
        if changed.size == 0:
            return self.scores
        nx = self.fov.shape[2]
        rows = []
        for s in range(0, changed.size, RUN_BLOCK):
            c = changed[s : s + RUN_BLOCK]
            lo = self._logodds[c] = vmap.logodds[c]
            self.values[c] = self.value_fn(probability(lo))  # VoxelMap.b on the subset
            r = c // nx  # sorted, as c is
            rows.append(r[np.r_[True, r[1:] != r[:-1]]])
        rows_all = _sorted_unique(rows)
        values = self.values.reshape(-1, nx)
        touched = np.zeros(self.fov.n_candidates, dtype=bool)
        step = max(1, RUN_BLOCK // (nx + 1))
        for s in range(0, rows_all.size, step):
            r = rows_all[s : s + step]
            self.prefix[r, 1:] = np.cumsum(values[r], axis=-1)
            # candidates with a run in a changed row
            touched[self.fov.owner[self._by_row[_ranges(self._row_ptr[r], self._row_ptr[r + 1])]]] = True
        self._rescore(np.flatnonzero(touched))
        return self.scores

    def _rescore(self, cands: np.ndarray) -> None:
        """Scores of ``cands`` (sorted) from all of their runs, in their original order: the full
        computation's sum, a chunk of whole candidates at a time."""
        if cands.size == 0:
            return
        f, ptr, flat = self.fov, self._cand_ptr, self.prefix.ravel()
        ends = np.cumsum(ptr[cands + 1] - ptr[cands])
        cuts = np.searchsorted(ends, np.arange(RUN_BLOCK, ends[-1], RUN_BLOCK), side="left")
        for c in np.split(cands, np.unique(cuts[(cuts > 0) & (cuts < cands.size)])):
            runs = _ranges(ptr[c], ptr[c + 1])
            part = np.bincount(
                f.owner[runs], weights=flat[f.end[runs]] - flat[f.start[runs]], minlength=f.n_candidates
            ).astype(float)
            self.scores[c] = part[c]


def _sorted_unique(parts: list[np.ndarray]) -> np.ndarray:
    """Unique values of sorted, each-unique arrays that follow one another in order (only the
    seams can repeat)."""
    u = np.concatenate(parts)
    return u[np.r_[True, u[1:] != u[:-1]]] if u.size else u


def _ranges(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Concatenation of ``arange(lo[k], hi[k])`` for every k, vectorised."""
    n = hi - lo
    keep = n > 0
    lo, n = lo[keep], n[keep]
    if n.size == 0:
        return np.zeros(0, dtype=np.int64)
    starts = np.repeat(lo - np.concatenate([[0], np.cumsum(n)[:-1]]), n)
    return starts + np.arange(int(n.sum()))
