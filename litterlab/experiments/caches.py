"""One run's view of the cached results: each experiment, detection evaluation and preset sweep
is loaded (or, with ``recompute``, recomputed) at most once per :class:`Caches`.

``litterlab figures`` makes one for the whole set of figures, so figures that share an
experiment rerun it once; the workers (or the Dask cluster) of a recompute travel with it, not in a module global.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..world.worlds import DEFAULT_WORLD
from .claims import load_claims
from .detection import detection_results, rule_report
from .our_runs import Results, load_results
from .presets import preset_rows
from .runner import check_workers


@dataclass(kw_only=True)
class Caches:
    """Cached results for one drawing run.

    Parameters
    ----------
    recompute : bool
        Rerun what is drawn instead of reading the world's cached results (once per name).
    progress : bool
        Progress bars on anything recomputed.
    workers : int
        Processes for recomputed experiments and sweeps (or Dask workers, with ``dask="local"``).
    dask : str, optional
        Recompute on a Dask cluster: a scheduler address, or ``"local"`` for a ``LocalCluster``.
    world : str
        Whose results (:mod:`litterlab.world.worlds`).
    """

    recompute: bool = False
    progress: bool = True
    workers: int = 1
    dask: str | None = None
    world: str = DEFAULT_WORLD
    _memo: dict[tuple[str, str], Any] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        # Keywords only, and a real bool: a positional ``Caches("seabed")`` would mean
        # ``recompute="seabed"``, rerunning everything it draws and rewriting the shipped caches.
        if not isinstance(self.recompute, bool):
            raise TypeError(f"recompute must be True or False, got {self.recompute!r} (the world is world=...)")
        self.workers = check_workers(self.workers)

    def _once(self, kind: str, name: str, load: Callable[[], Any]) -> Any:
        if (kind, name) not in self._memo:
            self._memo[kind, name] = load()
        return self._memo[kind, name]

    def experiment(self, name: str) -> Results:
        """:func:`~.our_runs.load_results` of experiment ``name``."""
        return self._once(
            "experiment",
            name,
            lambda: load_results(name, self.recompute, self.progress, self.workers, self.dask, self.world),
        )

    def detection(self, sensor: str) -> dict:
        """:func:`~.detection.detection_results` of ``sensor``."""
        return self._once(
            "detection", sensor, lambda: detection_results(sensor, self.recompute, self.progress, self.world)
        )

    def rules(self, sensor: str) -> dict:
        """:func:`~.detection.rule_report` of ``sensor``: the cluttered test split under both rules."""
        return self._once("rules", sensor, lambda: rule_report(sensor, self.recompute, self.progress, world=self.world))

    def claims(self) -> dict:
        """:func:`~.claims.load_claims`: the findings over clutter density x temperature."""
        return self._once("claims", "map", lambda: load_claims(self.recompute, self.progress, self.workers, self.dask))

    def preset(self, name: str) -> list[dict]:
        """:func:`~.presets.preset_rows` of preset sweep ``name``."""
        return self._once(
            "preset",
            name,
            lambda: preset_rows(
                name, self.recompute, workers=self.workers, progress=self.progress, dask=self.dask, world=self.world
            ),
        )
