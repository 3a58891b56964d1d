"""The preset sweeps behind the sensitivity figures (model mode): ``litterlab sweep --preset``.

Each writes ``data/worlds/WORLD/results/sensitivity_NAME.csv``, one table per world; the
figures read the committed tables and complete (or, asked to, rerun) them.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ..planning.factory import PLANNERS
from ..world import worlds
from ..world.sensors import SONAR_RANGE
from ..world.worlds import DEFAULT_WORLD
from .sweep import SweepSpec, keep_only, sweep

#: The sweeps behind the sensitivity figures (model mode; the paper's planner, eq. 6 as written,
#: except where a preset compares planners; the sonar's own reach, which the paper's T sets,
#: except in ``reach``), written per world to
#: ``data/worlds/WORLD/results/sensitivity_NAME.csv`` by ``litterlab sweep --preset NAME --world WORLD``.
PRESETS: dict[str, SweepSpec] = {
    "alpha": SweepSpec(
        scene=["scene1", "scene2", "random:3"],
        planner=["active-paper"],
        alpha=[0.0, 2.0, 5.0, 20.0, 50.0, 200.0, 500.0, 2000.0, 10000.0],
        sensors=["camera+sonar", "sonar"],
        sonar_reach=[SONAR_RANGE],
        seeds=3,
    ),
    "bounds": SweepSpec(
        scene=["scene1"],
        planner=["active-paper"],
        alpha=[5.0, 500.0],
        bounds=[(lo, hi) for lo in (0.55, 0.6, 0.7, 0.8, 0.9) for hi in (0.9, 0.95, 0.99) if lo < hi],
        sonar_reach=[SONAR_RANGE],
        seeds=3,
    ),
    "layouts": SweepSpec(
        scene=["random:20"], planner=["active-paper", "lawnmower"], sonar_reach=[SONAR_RANGE], seeds=3
    ),
    "planners": SweepSpec(
        scene=["scene1", "scene2", "random:10"],
        planner=list(PLANNERS),
        sonar_reach=[SONAR_RANGE],
        seeds=3,
    ),
    # Issue 27 item 9: does fusion beat the better single sensor under each utility? Scene 1 on
    # the paper's 3 m grid (its Fig. 9), every sensor set, the three utilities of eq. (6).
    "fusion": SweepSpec(
        scene=["scene1"],
        planner=["active-paper", "active", "active-gain"],
        spacing=[3.0],
        sensors=["camera+sonar", "sonar", "camera"],
        sonar_reach=[SONAR_RANGE],
        seeds=10,
    ),
    "reach": SweepSpec(
        scene=["scene1", "scene2", "random:5"],
        planner=["active-paper", "lawnmower"],
        sonar_reach=[6.0, 8.0, 12.0, 16.0, 20.0, 24.0, SONAR_RANGE],
        seeds=3,
    ),
}


def preset_path(name: str, world: str = DEFAULT_WORLD) -> Path:
    """Where preset ``name``'s table for ``world`` is committed."""
    return worlds.get(world).results / f"sensitivity_{name}.csv"


def preset_spec(name: str, world: str = DEFAULT_WORLD) -> SweepSpec:
    """Preset sweep ``name`` as run in ``world``."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; presets: {list(PRESETS)}")
    return dataclasses.replace(PRESETS[name], world=[worlds.get(world).name])


def preset_rows(
    name: str,
    recompute: bool = False,
    workers: int | None = None,
    progress: bool = True,
    dask: str | None = None,
    world: str = DEFAULT_WORLD,
) -> list[dict]:
    """Rows of preset sweep ``name`` in ``world``: the committed table, completed (or rerun)
    where needed."""
    spec = preset_spec(name, world)
    path = preset_path(name, world)
    if recompute and path.is_file():
        path.unlink()
    rows = sweep(spec, path, workers=workers, progress=progress, dask=dask)
    # The committed table holds this preset's rows and no others: a recompute after the tables
    # changed (new job ids) appends, and would otherwise leave the stale rows beside the new.
    keep_only(path, (r["job"] for r in rows))
    return rows
