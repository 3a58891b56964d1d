"""Statistics over episodes: one convention for "never", quartiles and ratios.

* A distance to find all that never happened (NaN in an :class:`EpisodeResult`) counts as
  ``+inf``: it sorts after every finite distance, so a median is "never" exactly when at
  least half the episodes never found everything.
* Quartiles are ``numpy.quantile(..., method="inverted_cdf")``: every quartile is a distance
  some episode actually had (no interpolation between a finite distance and ``inf``).
* Quartiles of counts (objects found by a distance) are the duals of the distance quartiles,
  ``Q_count(q) = -Q(-counts, 1 - q)``: where ``n q`` is a whole number ``inverted_cdf`` takes
  the lower of two order statistics, so counts need the upper one for the median found curve to
  reach every object exactly at the median distance to find all (with 10 seeds, at the 5th
  episode to finish, not the 6th).
* Ratios ``x / base`` (:func:`ratio`): 1 for a tie (equal, including both 0 m or both never),
  0 where only the baseline never found everything, ``inf`` where only ``x`` never did or the
  baseline is 0 m and ``x`` is not.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Protocol

import numpy as np

QUARTILES = (0.25, 0.5, 0.75)


class HasFoundAt(Protocol):
    found_at: np.ndarray


def never_as_inf(values: Iterable[float]) -> np.ndarray:
    """Distances as floats, NaN ("never") as ``+inf``."""
    d = np.asarray(list(values), dtype=float)
    return np.where(np.isnan(d), np.inf, d)


def quartiles(values: Iterable[float]) -> tuple[float, float, float]:
    """``(q1, median, q3)`` of distances, never counted as ``+inf`` (module docstring)."""
    q1, med, q3 = np.quantile(never_as_inf(values), QUARTILES, method="inverted_cdf")
    return float(q1), float(med), float(q3)


def _count_quantiles(counts: np.ndarray, q: Sequence[float], axis: int | None = None) -> np.ndarray:
    """Quantiles of counts over ``axis``, the duals of the distance quantiles (module docstring),
    ``Q_count(q) = -Q(-counts, 1 - q)``."""
    return -np.quantile(-counts, 1.0 - np.asarray(q, dtype=float), axis=axis, method="inverted_cdf")


def count_quartiles(counts: Iterable[int]) -> tuple[float, float, float]:
    """``(q1, median, q3)`` of counts (objects found by some distance), the duals of
    :func:`quartiles` (module docstring)."""
    q1, med, q3 = _count_quantiles(np.asarray(list(counts), dtype=float), QUARTILES)
    return float(q1), float(med), float(q3)


def count_text(q: Sequence[float]) -> str:
    """Count quartiles ``(q1, median, q3)`` (:func:`count_quartiles`) for a table: ``median [q1, q3]``."""
    return f"{q[1]:g} [{q[0]:g}, {q[2]:g}]"


def false_find_quartiles(counts: Iterable[int | None]) -> tuple[float, float, float] | None:
    """``(q1, median, q3)`` of episodes' false finds at the end (:func:`count_quartiles`), over
    those that counted them (None: not counted); None where none did."""
    k = [c for c in counts if c is not None]
    return count_quartiles(k) if k else None


def ratio(x: float, base: float) -> float:
    """``x / base`` with the module's convention for ties, 0 m and never."""
    if x == base:
        return 1.0
    if not np.isfinite(base):
        return 0.0
    return x / base if base > 0 else np.inf


def distance_text(x: float) -> str:
    """A distance for a table: ``12.3 m``, or ``never`` where it never happened (NaN or ``inf``)."""
    return f"{x:.1f} m" if np.isfinite(x) else "never"


def quartiles_text(q: tuple[float, float, float]) -> str:
    """Distance quartiles ``(q1, median, q3)`` for a table: ``median [q1, q3]``."""
    return f"{distance_text(q[1])} [{distance_text(q[0])}, {distance_text(q[2])}]"


def found_by(episodes: Sequence[HasFoundAt], distance: float) -> np.ndarray:
    """Objects found by ``distance`` (m) in each episode."""
    return np.array([int((e.found_at <= distance).sum()) for e in episodes])


def found_quantiles(
    episodes: Sequence[HasFoundAt], grid: np.ndarray, q: Sequence[float] = QUARTILES, axis: str = "distance"
) -> np.ndarray:
    """Quantiles over episodes of objects found at each distance (``axis="distance"``, m) or time
    (``"time"``, s, from ``found_at_time``) of ``grid``: (len(q), len(grid)), the duals of the
    distance quantiles (module docstring), so the median curve reaches every object at the
    median distance to find all."""
    if axis not in ("distance", "time"):
        raise ValueError(f"axis must be 'distance' or 'time', got {axis!r}")
    at = [r.found_at if axis == "distance" else r.found_at_time for r in episodes]  # type: ignore[attr-defined]
    counts = np.array([(np.sort(a[np.isfinite(a)])[None, :] <= grid[:, None]).sum(axis=1) for a in at])
    return _count_quantiles(counts, q, axis=0)


class HasDistances(HasFoundAt, Protocol):
    @property
    def distance_all_found(self) -> float: ...


def found_stats(episodes: Mapping[str, Sequence[HasDistances]]) -> dict[str, dict]:
    """Per curve: the first episode's distance to find all, and the median and IQR over all
    episodes (never counted as ``+inf``), with how many found everything."""
    out = {}
    for label, eps in episodes.items():
        d = never_as_inf(e.distance_all_found for e in eps)
        q1, med, q3 = quartiles(d)
        out[label] = {
            "single": float(eps[0].distance_all_found),
            "median": med,
            "q1": q1,
            "q3": q3,
            "all_found": int(np.isfinite(d).sum()),
            "n": int(d.size),
        }
    return out
