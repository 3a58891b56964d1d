"""Repeated episodes: several planners over several scenes and seeds, summarised by medians.

Used by ``litterlab compare`` and the notebooks; computation only, no plotting. Planners are
named as :func:`~litterlab.planning.make_planner` names them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from numbers import Integral
from pathlib import Path
from typing import Any

from .._util import validate as v
from ..detect.rules import check_rule
from ..planning.factory import make_planner
from ..world import worlds
from ..world.scene import Scene
from ..world.sensors import sensor_names
from ..world.specs import check_scene, resolve_scene
from ..world.worlds import DEFAULT_WORLD
from .episodes import EpisodeJob, sensor_models
from .runner import run_jobs
from .stats import false_find_quartiles, quartiles, ratio

#: The strategies compared by default: eq. (6) as written, eq. (6) on informative voxels, and
#: the paper's lawnmower.
STRATEGIES = ("active-paper", "active-informative", "lawnmower")


@dataclass
class Row:
    scene: str
    strategy: str
    seed: int
    distance_all_found: float
    n_found: int
    n_objects: int
    distance: float
    end_reason: str
    wall_time_s: float
    #: Places past the found threshold that hold no litter at the end
    #: (:attr:`~litterlab.episode.result.EpisodeResult.false_finds`; a pipeline-mode quantity:
    #: the model modes draw every floor voxel's false alarms from the tables).
    false_finds: int | None = None


def compare(
    scenes: Scene | str | Sequence[Scene | str],
    strategies: str | Sequence[str] = STRATEGIES,
    seeds: int | Sequence[int] = range(10),
    sensors: str | Sequence[str] = ("camera", "sonar"),
    progress: bool = True,
    workers: int = 1,
    dask: str | None = None,
    weights: Mapping[str, str | Path] | None = None,
    **settings: Any,
) -> list[Row]:
    """Run every strategy (a planner name) on every scene with every seed through the runner
    (:func:`~.runner.run_jobs`; model mode unless ``settings`` say otherwise: they are
    :class:`~.episodes.EpisodeJob` fields such as ``measurement``, ``rule``, ``world``,
    ``max_distance``). Without a ``rule`` each episode follows its world's own, as
    ``run_episode`` and a sweep's ``--rule world`` do (the seabed's validated threshold).

    As ``litterlab compare`` reads them, ``scenes`` may be one scene or scene spec
    (``"scene1,random:3"``, :data:`~litterlab.world.specs.SCENE_SPECS`) or a list of either,
    ``strategies`` and ``sensors`` comma-separated names, and ``seeds`` a count N (seeds 0..N-1).

    ``weights`` (``{sensor: path}``, pipeline mode only) segments with what-if networks
    (``litterlab train --out``) in place of the world's; pair them with the tables calibrated
    from them (``models``, e.g. :func:`~litterlab.mapping.tables_in`). Each file is loaded once
    here, so a bad one fails before any episode."""
    scenes, strategies, seeds, sensors = _read(scenes, strategies, seeds, sensors)
    for name in strategies:
        make_planner(name)  # a bad name fails before any episode
    if weights:
        settings["weight_files"] = tuple((n, str(p)) for n, p in weights.items())
    items = [(s, name, seed) for s in scenes for name in strategies for seed in seeds]
    world = worlds.get(settings.get("world", DEFAULT_WORLD)).name
    settings = {**settings, "world": world, "rule": check_rule(settings.get("rule") or worlds.get(world).rule)}
    # The tables once for every episode: those given, and for the other sensors the ones each
    # episode would load under its rule and temperatures (as run_episode fills them in).
    given = dict(settings.pop("models", None) or {})
    missing = tuple(n for n in sensors if n not in given)
    rule, temperatures = settings["rule"], settings.get("temperatures", ())
    models = {**sensor_models(rule, temperatures, missing, world), **given} if missing else given
    jobs = [EpisodeJob.make(s, name, models, sensors=tuple(sensors), seed=seed, **settings) for s, name, seed in items]
    if weights:  # the jobs have checked the mode and the sensors; now each file, once
        from ..detect import load_detector

        for n, path in weights.items():
            load_detector(n, path=path, world=world)
    results = run_jobs(jobs, _row, workers=workers, dask=dask, progress=progress)
    return [Row(scene.name, name, seed, **res) for (scene, name, seed), res in zip(items, results, strict=True)]


def _read(scenes, strategies, seeds, sensors) -> tuple[list[Scene], list[str], list[int], tuple[str, ...]]:
    """:func:`compare`'s arguments in the forms it runs: scenes, planner names, seeds, sensors."""
    given = [scenes] if isinstance(scenes, Scene | str) else list(scenes)
    out: list[Scene] = []
    for sc in given:
        out += [s for spec in sc.split(",") for s in resolve_scene(spec)] if isinstance(sc, str) else [check_scene(sc)]
    names = [n for n in strategies.split(",") if n] if isinstance(strategies, str) else list(strategies)
    if isinstance(seeds, Integral) and not isinstance(seeds, bool):
        seeds = range(v.positive_int("seeds", seeds, 1, 10_000))
    return out, names, [v.positive_int("seed", k, 0, 2**63 - 1) for k in seeds], tuple(sensor_names(sensors))


def _row(job: EpisodeJob) -> dict:
    res = job.run()
    return {
        "distance_all_found": res.distance_all_found,
        "n_found": res.n_found,
        "n_objects": res.n_objects,
        "distance": res.distance,
        "end_reason": res.end_reason,
        "wall_time_s": res.wall_time_s,
        "false_finds": res.false_finds,
    }


def summarise(rows: Sequence[Row]) -> list[dict]:
    """Per scene and strategy: median distance to find all and IQR (never counted as +inf,
    :mod:`.stats`), how many episodes found everything, and the false finds at the end as
    ``false_finds``, ``{"median", "q1", "q3"}`` (:func:`.stats.false_find_quartiles`; None where no
    episode counted them)."""
    out = []
    for scene, strategy in dict.fromkeys((r.scene, r.strategy) for r in rows):
        mine = [r for r in rows if r.scene == scene and r.strategy == strategy]
        d = [r.distance_all_found for r in mine]
        q1, med, q3 = quartiles(d)
        ff = false_find_quartiles(r.false_finds for r in mine)
        out.append(
            {
                "scene": scene,
                "strategy": strategy,
                "n": len(d),
                "all_found": sum(math.isfinite(x) for x in d),
                "median": med,
                "q1": q1,
                "q3": q3,
                "false_finds": None if ff is None else dict(zip(("q1", "median", "q3"), ff, strict=True)),
            }
        )
    return out


def ratio_table(summary: Sequence[dict], baseline: str = "lawnmower") -> list[dict]:
    """Each strategy's median over the baseline's on the same scene (:func:`.stats.ratio`)."""
    base = {s["scene"]: s["median"] for s in summary if s["strategy"] == baseline}
    return [
        {**s, "ratio": ratio(s["median"], base[s["scene"]])}
        for s in summary
        if s["strategy"] != baseline and s["scene"] in base
    ]
