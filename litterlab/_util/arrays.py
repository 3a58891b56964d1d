"""Array helpers numpy has, but slowly, for the shapes litterlab feeds them."""

from __future__ import annotations

import numpy as np


def argmax_rows(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a.argmax(axis=0)`` and ``a.max(axis=0)`` of a few rows (classes, materials, owners) by
    many cells: the first row holding the largest value, found row by row. The same indices as
    ``argmax`` (ties keep the first row), several times faster than ``argmax`` across the short,
    strided leading axis of a frame's worth of cells."""
    best = np.zeros(a.shape[1:], dtype=np.intp)
    top = a[0].copy()
    for r in range(1, a.shape[0]):
        more = a[r] > top  # strictly: ties keep the first row
        best[more] = r
        top[more] = a[r][more]
    return best, top
