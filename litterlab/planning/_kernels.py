"""The planner's precompute compiled with numba: the union of the sensors' voxels in view and
its runs along x in one pass (:func:`.fov.candidate_fov`); the same runs as
:func:`.fov.runs_of` of :func:`.fov._sorted_union`, its readable numpy reference
(``tests/test_planners.py`` compares them)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def union_runs(a, b, nx):
    """Runs ``[start, end)`` (prefix-sum indices, rows of ``nx + 1``) of the union of two sorted,
    each-unique voxel index arrays ``a`` and ``b`` of a map ``nx`` voxels wide."""
    start = np.empty(a.size + b.size, dtype=np.int64)
    end = np.empty(a.size + b.size, dtype=np.int64)
    n, i, j = 0, 0, 0
    last = -2  # the previous voxel of the union
    while i < a.size or j < b.size:
        if j >= b.size or (i < a.size and a[i] <= b[j]):
            v = a[i]
            i += 1
            if j < b.size and b[j] == v:
                j += 1
        else:
            v = b[j]
            j += 1
        row, col = v // nx, v % nx
        if v == last + 1 and col != 0:  # the next voxel of the same row: the run goes on
            end[n - 1] += 1
        else:
            start[n] = row * (nx + 1) + col
            end[n] = start[n] + 1
            n += 1
        last = v
    return start[:n], end[:n]
