"""The held-out random layouts: does what the paper world shows on scene 1 carry to layouts the
fitted T never saw?

Five ``Scene.random`` layouts (:data:`~.settings.HELD_OUT_LAYOUTS`, declared before the T fit
ran), every curve of both of the paper's scene-1 experiments on each, in the paper world's
pipeline mode, :data:`~.settings.HELD_OUT_SEEDS` seeds a curve (the experiments
``held_out_SEED`` of :data:`~.our_runs.EXPERIMENTS`). Per layout and seed, two ratios of the
distance to find everything, with the convention of :mod:`.stats` for never (``inf`` where only
the numerator never finishes, 0 where only the denominator never does):

* active / lawnmower (the paper: 27 / 110 = 0.25 on scene 1);
* fused / best single sensor on the 3 m grid, the better of sonar alone and camera alone on the
  same seed (the paper: about 0.5).

Nothing here is fitted: these are predictions of the T chosen on scene 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..world.worlds import DEFAULT_WORLD
from .caches import Caches
from .our_runs import held_out_name
from .settings import HELD_OUT_LAYOUTS
from .stats import never_as_inf, quartiles, ratio


@dataclass(frozen=True)
class LayoutRatios:
    """One held-out layout's runs: the distance to find everything per curve and seed (``inf``:
    never), and the two ratios of the module docstring, one entry per seed."""

    layout: int
    n_objects: int
    distances: dict[str, np.ndarray]

    @property
    def best_single(self) -> np.ndarray:
        """Per seed, the better of sonar alone and camera alone."""
        return np.minimum(self.distances["sonar"], self.distances["camera"])

    @property
    def active_over_lawnmower(self) -> np.ndarray:
        d = self.distances
        return np.array([ratio(a, b) for a, b in zip(d["active"], d["lawnmower"], strict=True)])

    @property
    def fused_over_best_single(self) -> np.ndarray:
        return np.array([ratio(f, b) for f, b in zip(self.distances["fused"], self.best_single, strict=True)])

    @property
    def all_found(self) -> dict[str, int]:
        """Seeds in which each curve found everything."""
        return {lab: int(np.isfinite(x).sum()) for lab, x in self.distances.items()}


def layout_ratios(caches: Caches, layout: int) -> LayoutRatios:
    """The runs of held-out layout ``layout`` (a ``Scene.random`` seed) from its cache."""
    res = caches.experiment(held_out_name(layout))
    d = {lab: never_as_inf(e.distance_all_found for e in eps) for lab, eps in res.episodes.items()}
    return LayoutRatios(layout, len(res.episodes["active"][0].found_at), d)


def held_out_ratios(caches: Caches | None = None, layouts=HELD_OUT_LAYOUTS) -> list[LayoutRatios]:
    """Every held-out layout's ratios (the paper world's caches unless ``caches`` is given)."""
    caches = caches or Caches(world=DEFAULT_WORLD)
    return [layout_ratios(caches, k) for k in layouts]


def pooled(rows: list[LayoutRatios], what: str) -> tuple[float, float, float]:
    """``(q1, median, q3)`` of ratio ``what`` (a :class:`LayoutRatios` field) over every layout
    and seed (quartiles as :func:`~.stats.quartiles`: each one a ratio some run had)."""
    return quartiles(np.concatenate([getattr(r, what) for r in rows]))
