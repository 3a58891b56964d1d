"""Small input checks shared by every user-facing constructor.

Each raises ``ValueError`` with one sentence naming the field and the allowed range, so the
CLI can print it as-is (docs/design.md, "Bad input").
"""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np


def finite(
    name: str, value: object, lo: float = -math.inf, hi: float = math.inf, *, lo_open=False, hi_open=False
) -> float:
    """Return ``value`` as a float, or raise if it is not a finite number inside [lo, hi]."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    below = v <= lo if lo_open else v < lo
    above = v >= hi if hi_open else v > hi
    if below or above:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        raise ValueError(f"{name} must be in {left}{lo:g}, {hi:g}{right}, got {v:g}")
    return v


def positive_int(name: str, value: object, lo: int = 1, hi: int = 10**9) -> int:
    """Return ``value`` as an int in [lo, hi], or raise. Integers of any kind (numpy's too) are
    taken exactly; a float is accepted only when it is a whole number."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if isinstance(value, Integral):
        v = int(value)
    elif float(value).is_integer():
        v = int(float(value))
    else:
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if not lo <= v <= hi:
        raise ValueError(f"{name} must be in [{lo}, {hi}], got {v}")
    return v


def bounds_pair(name: str, value) -> tuple[float, float]:
    """Exploitation interval: two numbers with 0 < lo < hi < 1."""
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be two numbers (b_lo, b_hi), got {value!r}") from None
    lo = finite(f"{name} b_lo", lo, 0.0, 1.0, lo_open=True, hi_open=True)
    hi = finite(f"{name} b_hi", hi, 0.0, 1.0, lo_open=True, hi_open=True)
    if not lo < hi:
        raise ValueError(f"{name} must satisfy 0 < b_lo < b_hi < 1, got ({lo:g}, {hi:g})")
    return lo, hi


def indices(name: str, value: object, size: int) -> np.ndarray:
    """``value`` as an integer index array into ``size`` elements; negative or past-the-end
    indices (which numpy would wrap or refuse with its own words) are one ValueError."""
    ix = np.asarray(value)
    if ix.size and not np.issubdtype(ix.dtype, np.integer):
        raise ValueError(f"{name} must be integer indices, got dtype {ix.dtype}")
    if ix.size and (ix.min() < 0 or ix.max() >= size):
        raise ValueError(f"{name} must lie in [0, {size - 1}], got {int(ix.min())}..{int(ix.max())}")
    return ix.astype(np.int64, copy=False)


def probabilities(name: str, value: object) -> np.ndarray:
    """``value`` as a float array of probabilities in [0, 1]; NaN or a value outside is one ValueError."""
    p = np.asarray(value, dtype=float)
    outside = ~((p >= 0.0) & (p <= 1.0))  # NaN compares False: outside
    if outside.any():
        raise ValueError(f"{name} must be probabilities in [0, 1], got {float(p[outside].flat[0])!r}")
    return p
