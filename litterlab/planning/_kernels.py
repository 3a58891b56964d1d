"""The planner's two loops compiled with numba, each beside a readable numpy reference that
``tests/test_planners.py`` compares it with:

- :func:`union_of_runs`, the precompute: the union of the sensors' fields of view, each given as
  runs along x (:meth:`~litterlab.mapping.LatticeView.query_runs`), merged into maximal runs
  (:func:`.fov.candidate_fov`); the same runs as :func:`~litterlab.mapping.lattice.runs_of` of
  :func:`.fov._sorted_union` of the voxels;
- :func:`run_sums`, every step: each candidate's eq. (6) score as the sum over its runs of
  prefix-sum differences (:meth:`.fov.RunLengthFOV.sums`; its reference
  :meth:`~.fov.RunLengthFOV.sums_numpy`), the same additions in the same order.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def union_of_runs(s1, e1, s2, e2):
    """The maximal runs of the union of two ordered lists of disjoint runs ``[s, e)``."""
    start = np.empty(s1.size + s2.size, dtype=np.int64)
    end = np.empty(s1.size + s2.size, dtype=np.int64)
    i, j, m = 0, 0, 0
    while i < s1.size or j < s2.size:
        if j >= s2.size or (i < s1.size and s1[i] <= s2[j]):
            s, e = s1[i], e1[i]
            i += 1
        else:
            s, e = s2[j], e2[j]
            j += 1
        if m > 0 and s <= end[m - 1]:  # overlaps or touches the last run: one run
            end[m - 1] = max(end[m - 1], e)
        else:
            start[m], end[m] = s, e
            m += 1
    return start[:m], end[:m]


@njit(cache=True, nogil=True)
def run_sums(flat_prefix, start, length, ptr, cands):
    """For each candidate ``c`` of ``cands``, ``sum_k P[start[k] + length[k]] - P[start[k]]`` over
    its runs ``k`` in ``[ptr[c], ptr[c + 1])``, added in run order."""
    out = np.zeros(cands.size)
    for i in range(cands.size):
        c = cands[i]
        acc = 0.0
        for k in range(ptr[c], ptr[c + 1]):
            s = start[k]
            acc += flat_prefix[s + length[k]] - flat_prefix[s]
        out[i] = acc
    return out
