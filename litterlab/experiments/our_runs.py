"""Our runs of the paper's experiments (§IV): their definitions, resumable runs and cached results
(the paper's own numbers are :mod:`.paper_numbers`').

Each experiment is a set of curves (a planner and a sensor set) on one paper scene, run for
:data:`~.settings.N_SEEDS` seeds in pipeline mode (render, segment, threshold at 0.8, project
masks into ``z_i``, update with the calibrated tables; the paper's detection rule unless an
experiment names another), each episode capped at
:data:`~.settings.MAX_DISTANCE`. Results are cached per world as JSON under ``data/worlds/WORLD/results/`` (written
atomically, keyed by everything they depend on), so figures redraw in seconds; a cache that is
missing, corrupt or computed under other settings is recomputed, with a note (a stale one only
in the episodes whose jobs changed: the cache keeps each episode's job key). Recomputing all
of them takes about 64 minutes on 2 cores, the paper's three 36 (``litterlab figures --recompute
--workers 2``).
"""

from __future__ import annotations

import hashlib
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

from .._util.io import atomic_write_text
from .._version import __version__
from ..detect.rules import DEFAULT_RULE, RULES
from ..episode.result import EpisodeResult
from ..mapping.observe import DEFAULT_EVIDENCE
from ..mapping.sensor_models import SensorModel
from ..planning.base import Planner
from ..planning.factory import make_planner
from ..world import worlds
from ..world.scene import Scene
from ..world.specs import one_scene
from ..world.worlds import DEFAULT_WORLD
from .episodes import EpisodeJob, episode_record, sensor_models
from .runner import JsonLines, check_workers, job_key, run_jobs
from .settings import HELD_OUT_LAYOUTS, HELD_OUT_SEEDS, MAX_DISTANCE, N_SEEDS


@dataclass(frozen=True)
class Run:
    """One curve of an experiment: a planner and a sensor set."""

    label: str
    #: A :data:`~litterlab.planning.PLANNERS` name; ``"active"`` here means the world's active
    #: planner (:attr:`~litterlab.world.worlds.World.planner`: eq. 6 as the paper writes it).
    planner: str  # "active" or "lawnmower"
    sensors: tuple[str, ...] = ("camera", "sonar")
    spacing: float | None = None

    def planner_name(self, world: str = DEFAULT_WORLD) -> str:
        """The planner this curve runs in ``world``."""
        return worlds.get(world).planner_for(self.planner)

    def make_planner(self, world: str = DEFAULT_WORLD) -> Planner:
        """The curve's planner (spacing ``None``: the planner's default, 6 m grid or 12 m lanes)."""
        return make_planner(self.planner_name(world), spacing=self.spacing)


def experiment_scene(name: str) -> Scene:
    """The scene an experiment runs on: ``"scene1"``, ``"scene2"`` (the paper's) or
    ``"random-SEED"`` (:meth:`~litterlab.world.scene.Scene.random`, as the held-out layouts): the
    spec as ``--scene`` reads it (:func:`~litterlab.world.specs.one_scene`)."""
    return one_scene(name)


@dataclass(frozen=True)
class Experiment:
    """One experiment: curves on a scene, over seeds, in a measurement mode and rule."""

    name: str
    #: ``"scene1"``, ``"scene2"`` (the paper's) or ``"random-SEED"`` (:meth:`~litterlab.world.scene.Scene.random`).
    scene: str
    runs: tuple[Run, ...]
    seeds: tuple[int, ...] = tuple(range(N_SEEDS))
    #: The paper's own loop (render, segment, the 0.8 rule, masks into ``z_i``), as every shipped
    #: experiment runs: about a minute an episode here (a sensor whose tables carry no
    #: information, as the shipped sonar's, is neither rendered nor segmented). ``"model"`` draws
    #: ``z_i`` from the same tables instead, about 50x faster.
    measurement: str = "pipeline"
    max_distance: float = MAX_DISTANCE
    #: What counts as a detection (:data:`~litterlab.detect.rules.RULES`).
    rule: str = DEFAULT_RULE
    #: The world it runs in (:mod:`litterlab.world.worlds`).
    world: str = DEFAULT_WORLD
    #: ``((sensor, T), ...)``: sensors whose detector runs at another temperature than its
    #: shipped one, with the tables calibrated at that T (:func:`~litterlab.mapping.calibrate.tables_at`).
    temperatures: tuple[tuple[str, float], ...] = ()
    #: How eq. (1) counts a sensor's frames (``run_episode``'s ``evidence``): ``"frame"``, the
    #: paper's, or ``"look"`` (beyond the paper, :data:`EVIDENCE_EXPERIMENTS`).
    evidence: str = DEFAULT_EVIDENCE

    def make_scene(self) -> Scene:
        """The scene :attr:`scene` names (:func:`experiment_scene`)."""
        return experiment_scene(self.scene)

    def models(self) -> dict[str, SensorModel]:
        """The tables every curve uses: shipped under :attr:`rule`, or at :attr:`temperatures`."""
        return sensor_models(self.rule, self.temperatures, world=self.world)

    def jobs(self) -> list[tuple[Run, int, EpisodeJob]]:
        """Every episode: ``(curve, seed, job)``, the path kept for the first seed. The tables are
        loaded once for all of them (the same ones each episode would load)."""
        scene, models = self.make_scene(), self.models()
        return [
            (
                run,
                seed,
                EpisodeJob.make(
                    scene,
                    run.planner_name(self.world),
                    models,
                    planner_kw=(("spacing", run.spacing),) if run.spacing is not None else (),
                    sensors=run.sensors,
                    measurement=self.measurement,
                    rule=self.rule,
                    world=self.world,
                    seed=seed,
                    max_distance=self.max_distance,
                    temperatures=self.temperatures,
                    evidence=self.evidence,
                    keep_path=seed == self.seeds[0],
                ),
            )
            for run in self.runs
            for seed in self.seeds
        ]


#: The curves of the paper's Figs. 7, 8 and 10: both sensors, active (6 m grid) and lawnmower.
ACTIVE_VS_LAWNMOWER = (Run("active", "active"), Run("lawnmower", "lawnmower"))
#: The curves of its Fig. 9: active search on a 3 m grid with both sensors and with each alone.
SENSOR_SET_RUNS = (
    Run("fused", "active", ("camera", "sonar"), 3.0),
    Run("sonar", "active", ("sonar",), 3.0),
    Run("camera", "active", ("camera",), 3.0),
)

#: The paper's three experiments, by name.
PAPER_EXPERIMENTS = {
    "scene1_active_vs_lawnmower": ("scene1", ACTIVE_VS_LAWNMOWER),
    "scene1_sensor_sets": ("scene1", SENSOR_SET_RUNS),
    "scene2_active_vs_lawnmower": ("scene2", ACTIVE_VS_LAWNMOWER),
}
#: The measurement mode each world's experiments are cached in: the paper's loop (render, detect,
#: update the map from the detections) in both worlds.
MEASUREMENT = {"paper": "pipeline", "seabed": "pipeline"}
#: The curves run on each held-out random layout: both of the paper's experiments at once.
HELD_OUT_RUNS = ACTIVE_VS_LAWNMOWER + SENSOR_SET_RUNS


def held_out_name(layout: int) -> str:
    """The experiment of held-out layout ``layout`` (a ``Scene.random`` seed): ``held_out_SEED``."""
    return f"held_out_{layout}"


def _held_out(world: str) -> dict[str, Experiment]:
    """The paper world's held-out layouts (:data:`~.settings.HELD_OUT_LAYOUTS`), every curve of
    both experiments, :data:`~.settings.HELD_OUT_SEEDS` seeds each; predictions of the fitted T."""
    if world != DEFAULT_WORLD:
        return {}
    w = worlds.get(world)
    return {
        held_out_name(k): Experiment(
            held_out_name(k), f"random-{k}", HELD_OUT_RUNS, HELD_OUT_SEEDS, MEASUREMENT[world], rule=w.rule, world=world
        )
        for k in HELD_OUT_LAYOUTS
    }


#: Beyond the paper, in both worlds: scene 1's experiments again under the world's other rule
#: (:attr:`~litterlab.world.worlds.World.twin_rule`: the ``"validated"`` threshold per sensor
#: chosen on validation, :mod:`litterlab.detect.thresholds`, beside a fixed 0.8), named
#: ``NAME_RULE``, beside the world's own rule: name -> seeds (the 3 m grid on 5, its camera alone
#: running the full 150 m in most seeds on the seabed: the time box of the session that added it).
RULE_TWINS = {"scene1_active_vs_lawnmower": tuple(range(N_SEEDS)), "scene1_sensor_sets": tuple(range(5))}


def twin_name(name: str, variant: str) -> str:
    """The twin of experiment ``name`` that differs from it by ``variant`` alone: a detection rule
    (``NAME_RULE``), a utility of eq. (6) (``NAME_UTILITY``) or a way of counting frames
    (``NAME_EVIDENCE``)."""
    return f"{name}_{variant}"


def _rule_twins(world: str) -> dict[str, Experiment]:
    rule = worlds.get(world).twin_rule
    return {
        twin_name(name, rule): Experiment(
            twin_name(name, rule),
            *PAPER_EXPERIMENTS[name],
            seeds,
            measurement=MEASUREMENT[world],
            rule=rule,
            world=world,
        )
        for name, seeds in RULE_TWINS.items()
    }


#: Beyond the paper (issue 27 item 9), in both worlds: scene 1's two experiments (active against
#: the lawnmower, and the fusion experiment on the 3 m grid) again with another utility of eq. (6)
#: in place of the world's own, named ``NAME_UTILITY``: utility -> seeds (3: about 12 min in the
#: paper world and 60 in the seabed's on one core).
UTILITY_EXPERIMENTS = {"gain": (0, 1, 2)}
#: The experiments that get a twin per utility.
UTILITY_TWINS = ("scene1_active_vs_lawnmower", "scene1_sensor_sets")


#: Beyond the paper, in both worlds: scene 1's two experiments again with each voxel's frames
#: from one table cell counted as one look (``run_episode(evidence="look")``, README "Counting
#: looks, not frames"), named ``NAME_EVIDENCE``: evidence -> {experiment: seeds}, the rule twins'
#: (the 3 m grid on 5 seeds; 30 min in the paper world and 20 on the seabed, 2 cores).
EVIDENCE_EXPERIMENTS = {"look": RULE_TWINS}


def twin_of(name: str) -> str:
    """The paper experiment that experiment ``name`` is a twin of (``NAME_RULE``,
    ``NAME_UTILITY``, ``NAME_EVIDENCE``: the same scene and curves), or ``name`` itself."""
    for base in PAPER_EXPERIMENTS:
        twins = (
            *(twin_name(base, r) for r in RULES),
            *(twin_name(base, u) for u in UTILITY_EXPERIMENTS),
            *(twin_name(base, e) for e in EVIDENCE_EXPERIMENTS),
        )
        if name in twins:
            return base
    return name


def _utility(world: str) -> dict[str, Experiment]:
    w = worlds.get(world)
    out = {}
    for utility, seeds in UTILITY_EXPERIMENTS.items():
        for twin in UTILITY_TWINS:
            name, (scene, runs) = twin_name(twin, utility), PAPER_EXPERIMENTS[twin]
            runs = tuple(
                Run(r.label, f"active-{utility}", r.sensors, r.spacing) if r.planner == "active" else r for r in runs
            )
            out[name] = Experiment(name, scene, runs, seeds, MEASUREMENT[world], rule=w.rule, world=world)
    return out


def _evidence(world: str) -> dict[str, Experiment]:
    w = worlds.get(world)
    return {
        twin_name(name, evidence): Experiment(
            twin_name(name, evidence),
            *PAPER_EXPERIMENTS[name],
            seeds,
            MEASUREMENT[world],
            rule=w.rule,
            world=world,
            evidence=evidence,
        )
        for evidence, twins in EVIDENCE_EXPERIMENTS.items()
        for name, seeds in twins.items()
    }


#: Every experiment in every world: ``EXPERIMENTS[world][name]`` (the paper's three in both, the
#: held-out random layouts in the paper's, the rule, utility and evidence twins in both).
EXPERIMENTS: dict[str, dict[str, Experiment]] = {
    w: {
        **{
            name: Experiment(name, scene, runs, world=w, measurement=MEASUREMENT[w], rule=worlds.get(w).rule)
            for name, (scene, runs) in PAPER_EXPERIMENTS.items()
        },
        **_held_out(w),
        **_rule_twins(w),
        **_utility(w),
        **_evidence(w),
    }
    for w in worlds.names()
}


@dataclass
class Results:
    """Cached episodes of one experiment: ``episodes[label][k]`` for ``seeds[k]``."""

    experiment: Experiment
    episodes: dict[str, list[EpisodeResult]]
    tables: dict[str, str] = field(default_factory=dict)  # sensor -> table source
    job_keys: dict[str, list[str]] = field(default_factory=dict)  # label -> each seed's job key (when run)


def _key(exp: Experiment) -> str:
    """The cache key of ``exp``: its name, curves and seeds, and every episode's job key (which
    covers the scene, the planners' full settings, the tables, the detector weights and the
    package version)."""
    h = hashlib.sha1(repr((exp.name, [r.label for r in exp.runs], exp.seeds)).encode())
    for _run, _seed, job in exp.jobs():
        h.update(job_key(job).encode())
    return h.hexdigest()


def cache_path(name: str, world: str = DEFAULT_WORLD) -> Path:
    """``data/worlds/WORLD/results/NAME.json``."""
    return worlds.get(world).results / f"{name}.json"


def partial_path(name: str, world: str = DEFAULT_WORLD) -> Path:
    """Episodes of an unfinished recompute, one JSON line each, so an interrupted run resumes."""
    return worlds.get(world).results / f"{name}.partial.jsonl"


def run_experiment(
    exp: Experiment,
    progress: bool = True,
    workers: int = 1,
    resume: bool = False,
    dask: str | None = None,
    reuse: dict[str, dict] | None = None,
) -> Results:
    """Run every curve of ``exp`` for every seed (paths kept for the first seed) through the
    runner (:func:`~.runner.run_jobs`).

    With ``resume``, each finished episode is appended to :func:`partial_path` and episodes
    already there under the same job key are not run again: an interrupted recompute resumes
    where it stopped; ``reuse`` (job key -> episode record, from a stale cache) adds the records
    of jobs that did not change to that log first. ``workers > 1`` runs episodes in that many
    processes, ``dask`` on a Dask cluster; each episode depends only on its job, so the results
    are the same either way.
    """
    items = exp.jobs()
    store = JsonLines(partial_path(exp.name, exp.world)) if resume else None
    if store is not None and reuse:
        have = store.done()
        for k in dict.fromkeys(job_key(job) for _, _, job in items):
            if k in reuse and k not in have:
                store.add(k, reuse[k])
    recs = run_jobs(
        [job for _, _, job in items],
        episode_record,
        store=store,
        workers=workers,
        dask=dask,
        progress=progress,
        desc=exp.name,
    )
    done = {(run.label, seed): rec for (run, seed, _), rec in zip(items, recs, strict=True)}
    episodes = {r.label: [EpisodeResult.from_record(done[(r.label, s)]) for s in exp.seeds] for r in exp.runs}
    keys: dict[str, list[str]] = {}
    for run, _seed, job in items:
        keys.setdefault(run.label, []).append(job_key(job))
    return Results(exp, episodes, {n: m.source for n, m in exp.models().items()}, keys)


def cache_payload(res: Results, key: str) -> dict:
    """What :func:`load_results` caches of ``res`` (run by :func:`run_experiment`) under ``key``
    (:func:`_key`): the tables' sources, each curve's episode records and their job keys (so that
    a cache made stale by a change keeps the episodes whose jobs it left unchanged:
    :func:`reusable_episodes`)."""
    exp = res.experiment
    return {
        "key": key,
        "experiment": exp.name,
        "world": exp.world,
        "version": __version__,
        "tables": res.tables,
        "episodes": {lab: [r.to_record(path=len(r.path) > 0) for r in eps] for lab, eps in res.episodes.items()},
        "job_keys": res.job_keys,
    }


def reusable_episodes(cache: dict) -> dict[str, dict]:
    """Job key -> episode record of a cache's episodes (none for a cache without job keys)."""
    keys = cache.get("job_keys", {})
    return {
        k: rec for lab, recs in cache["episodes"].items() for k, rec in zip(keys.get(lab, ()), recs, strict=lab in keys)
    }


def _if_current(exp: Experiment, cache: dict, key: str) -> Results | None:
    """The results a cache holds if it carries ``key`` (its experiment's :func:`_key`), else None."""
    if cache.get("key") != key:
        return None
    eps = {lab: [EpisodeResult.from_record(r) for r in recs] for lab, recs in cache["episodes"].items()}
    return Results(exp, eps, cache.get("tables", {}))


def current_results(name: str, world: str = DEFAULT_WORLD) -> Results | None:
    """The cached results of experiment ``name`` in ``world`` if the cache is current (read,
    never recomputed), else None: missing or computed under other settings."""
    exp = EXPERIMENTS[worlds.get(world).name][name]
    path = cache_path(name, world)
    return _if_current(exp, json.loads(path.read_text()), _key(exp)) if path.is_file() else None


def load_results(
    name: str,
    recompute: bool = False,
    progress: bool = True,
    workers: int = 1,
    dask: str | None = None,
    world: str = DEFAULT_WORLD,
) -> Results:
    """Cached results of experiment ``name`` in ``world``; (re)computed when asked, missing,
    stale or corrupt.

    The cache is replaced atomically only once every episode has finished, so an interrupted
    recompute leaves the previous cache usable (and the next recompute resumes the partial log).
    Figures that share an experiment go through one :class:`~.caches.Caches`, which loads (or
    recomputes) it once.
    """
    world = worlds.get(world).name
    if name not in EXPERIMENTS[world]:
        raise ValueError(f"unknown experiment {name!r}; experiments: {list(EXPERIMENTS[world])}")
    exp = EXPERIMENTS[world][name]
    workers = check_workers(workers)
    path, key = cache_path(name, world), _key(exp)
    reuse: dict[str, dict] = {}
    if not recompute and path.is_file():
        try:
            d = json.loads(path.read_text())
            if (res := _if_current(exp, d, key)) is not None:
                return res
            reuse = reusable_episodes(d)
            print(
                f"litterlab: {path.name} was computed under other settings; recomputing the episodes whose jobs "
                f"changed ({len(reuse)} of its episodes are there to keep where their job is unchanged)",
                file=sys.stderr,
            )
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as e:
            print(f"litterlab: {path} is corrupt ({e}); recomputing", file=sys.stderr)
    res = run_experiment(exp, progress=progress, workers=workers, resume=True, dask=dask, reuse=reuse)
    payload = cache_payload(res, key)
    atomic_write_text(path, json.dumps(payload, separators=(",", ":")))
    JsonLines(partial_path(name, world)).remove()
    return res
