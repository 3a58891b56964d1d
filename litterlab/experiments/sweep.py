"""Parameter sweeps: a grid of settings expanded into episodes, run in parallel, one tidy row each.

A :class:`SweepSpec` lists values per setting — alpha, (b_lo, b_hi), grid spacing, yaws, sensor
set, planner, scene (``scene1``, ``scene2``, a JSON path, ``random:N`` or ``random-SEED``), measurement mode,
detection rule (``paper``, ``litter``, ``validated``, or ``world``: each world's own), world
(``paper``, ``seabed``),
sonar reach (its calibrated tables cut to that range, :meth:`SensorModel.truncated`), each
sensor's sampling rate (``camera_rate``, ``sonar_rate``: a what-if beyond the paper), how eq. (1)
counts frames (``evidence``: ``frame``, the paper's, or ``look``, beyond it) and seeds.
:func:`expand` takes the product (lawnmowers ignore the active planner's settings, so they are
not repeated per alpha). :func:`sweep` runs every episode not already in the output CSV and
appends each row as soon as it finishes, so a killed sweep loses nothing and resumes where it
stopped. Episodes run through the one runner (:mod:`.runner`): in local processes or on a Dask
cluster (``dask.distributed``: an address, or ``"local"`` for a ``LocalCluster``).

Each episode depends only on its settings and seed, so rows are identical whatever ran them.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

from .._util import validate as v
from .._util.io import ensure_folder
from ..detect.rules import DEFAULT_RULE, check_rule
from ..episode.loop import checked_rate, run_episode
from ..episode.measurement import MEASUREMENTS
from ..mapping.observe import DEFAULT_EVIDENCE, check_evidence
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import PAPER_BOUNDS
from ..planning.base import PAPER_ALPHA, PAPER_N_YAW
from ..planning.factory import make_planner, planner_kwargs
from ..world import worlds
from ..world.scene import PAPER_SCENES, Scene
from ..world.sensors import PAPER_RATES, SENSOR_SETS, SENSORS, SONAR_RANGE
from ..world.specs import SCENE_SPECS, names_a_file, resolve_scene
from ..world.worlds import DEFAULT_WORLD
from .episodes import detector_digest
from .runner import WHEN_SET, check_workers, job_key, run_jobs
from .settings import MAX_DISTANCE
from .sweep_table import COLUMNS, LATE_COLUMNS, RATE_COLUMNS, CsvRows, keep_only, read_rows

__all__ = [
    "COLUMNS",
    "LATE_COLUMNS",
    "RATE_COLUMNS",
    "WORLD_RULE",
    "CsvRows",
    "Job",
    "SweepSpec",
    "expand",
    "expand_dict",
    "inputs_digest",
    "keep_only",
    "read_rows",
    "run_job",
    "sweep",
    "sweep_jobs",
]

#: The sweep's rule token for "each world's own detection rule".
WORLD_RULE = "world"


@dataclass(frozen=True)
class Job:
    """One episode of a sweep."""

    scene: str
    planner: str = "active"
    alpha: float = PAPER_ALPHA
    b_lo: float = PAPER_BOUNDS[0]
    b_hi: float = PAPER_BOUNDS[1]
    spacing: float | None = None  # None: the planner's (PAPER_SPACING grid, LANE_SPACING lanes)
    n_yaw: int = PAPER_N_YAW
    sensors: str = "camera+sonar"
    measurement: str = "model"
    rule: str = DEFAULT_RULE
    world: str = DEFAULT_WORLD
    sonar_reach: float = SONAR_RANGE
    seed: int = 0
    max_distance: float = MAX_DISTANCE
    #: Digest of what the episode reads besides its settings: the scene's content and the sensor
    #: tables (:func:`inputs_digest`), so a changed scene or recalibrated table is not resumed.
    inputs: str = ""
    #: Sampling rates (Hz), beyond the paper; keyed only where set (:data:`~.runner.WHEN_SET`), so
    #: a job at the paper's rates keys as it did before the rate axis existed.
    camera_rate: float = field(default=PAPER_RATES["camera"], metadata={"key": WHEN_SET})
    sonar_rate: float = field(default=PAPER_RATES["sonar"], metadata={"key": WHEN_SET})
    #: How eq. (1) counts frames (:data:`~litterlab.mapping.observe.EVIDENCE`), keyed only where set.
    evidence: str = field(default=DEFAULT_EVIDENCE, metadata={"key": WHEN_SET})

    @property
    def id(self) -> str:
        """Stable key of the episode (settings and inputs): what resume matches on."""
        return job_key(self)

    def rates(self) -> dict[str, float]:
        """``{sensor: Hz}`` for each of the job's sensors sampled at another rate than the paper's."""
        at = {"camera": self.camera_rate, "sonar": self.sonar_rate}
        return {n: at[n] for n in SENSOR_SETS[self.sensors] if at[n] != PAPER_RATES[n]}


@dataclass
class SweepSpec:
    """Values to sweep per setting; every combination is run once per seed."""

    scene: list = field(default_factory=lambda: ["scene1"])
    planner: list = field(default_factory=lambda: ["active"])
    alpha: list = field(default_factory=lambda: [PAPER_ALPHA])
    bounds: list = field(default_factory=lambda: [PAPER_BOUNDS])
    spacing: list = field(default_factory=lambda: [None])
    n_yaw: list = field(default_factory=lambda: [PAPER_N_YAW])
    sensors: list = field(default_factory=lambda: ["camera+sonar"])
    measurement: list = field(default_factory=lambda: ["model"])
    #: Detection rules; :data:`WORLD_RULE` (the default) is each world's own
    #: (:attr:`~litterlab.world.worlds.World.rule`: ``paper`` there, ``litter`` on the seabed).
    rule: list = field(default_factory=lambda: [WORLD_RULE])
    world: list = field(default_factory=lambda: [DEFAULT_WORLD])
    sonar_reach: list = field(default_factory=lambda: [SONAR_RANGE])
    #: Sampling rates (Hz); each divides the 60 Hz episode clock (``loop.checked_rate``).
    camera_rate: list = field(default_factory=lambda: [PAPER_RATES["camera"]])
    sonar_rate: list = field(default_factory=lambda: [PAPER_RATES["sonar"]])
    #: How eq. (1) counts frames: ``frame`` (the paper's) or ``look`` (:data:`~litterlab.mapping.observe.EVIDENCE`).
    evidence: list = field(default_factory=lambda: [DEFAULT_EVIDENCE])
    seeds: int | list = 3
    max_distance: float = MAX_DISTANCE

    @classmethod
    def from_dict(cls, d: dict, base_dir: Path | None = None) -> SweepSpec:
        """A spec from plain data (a JSON file's content), every value checked (:func:`expand`);
        unknown keys are an error. :func:`expand_dict` gives its episodes, expanding once.

        Parameters
        ----------
        d : dict
            The settings, each a value or a list of values.
        base_dir : Path, optional
            The spec file's folder: a relative scene file is read from there (and named by its
            full path), as a scene's ``seafloor.points`` is read beside the scene.
        """
        spec = cls._parse(d, base_dir)
        expand(spec)  # validates
        return spec

    @classmethod
    def _parse(cls, d: dict, base_dir: Path | None) -> SweepSpec:
        """:meth:`from_dict` before its values are checked."""
        if not isinstance(d, dict):
            raise ValueError(f"a sweep spec is a JSON object, got {type(d).__name__}")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"unknown sweep setting(s) {unknown}; known: {sorted(known)}")
        scalar = ("seeds", "max_distance")
        kw: dict[str, Any] = {k: (val if k in scalar or isinstance(val, list) else [val]) for k, val in d.items()}
        if base_dir is not None and "scene" in kw:
            kw["scene"] = [_beside(s, base_dir) for s in kw["scene"]]
        return cls(**kw)


def expand_dict(d: dict, base_dir: Path | None = None) -> list[Job]:
    """Every episode of a spec's plain data, ``expand(SweepSpec.from_dict(d, base_dir))`` with
    the expansion (and its checks) done once, not twice.

    Parameters
    ----------
    d : dict
        The settings, each a value or a list of values.
    base_dir : Path, optional
        The spec file's folder (:meth:`SweepSpec.from_dict`).
    """
    return expand(SweepSpec._parse(d, base_dir))


def _beside(scene: Any, base_dir: Path) -> Any:
    """A scene spec with a relative file path made absolute from ``base_dir``; any other as given."""
    if not isinstance(scene, str) or not names_a_file(scene):
        return scene
    return scene if Path(scene).is_absolute() else str((base_dir / scene).resolve())


def _seeds(seeds) -> list[int]:
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        return list(range(v.positive_int("seeds", seeds, 1, 100_000)))
    if not isinstance(seeds, list | tuple) or not seeds:
        raise ValueError(f"seeds must be a count or a non-empty list of seeds, got {seeds!r}")
    return [v.positive_int("seed", s, 0, 2**63 - 1) for s in seeds]


def _nonempty(name: str, values) -> list:
    if not isinstance(values, list | tuple) or not values:
        raise ValueError(f"{name} must be a non-empty list, got {values!r}")
    return list(values)


def expand(spec: SweepSpec) -> list[Job]:
    """Every episode of ``spec``, validated (one clear ``ValueError`` for a bad value)."""
    scenes = []
    for s in _nonempty("scene", spec.scene):
        if not isinstance(s, str):
            raise ValueError(f"scene must be {SCENE_SPECS}, got {s!r}")
        names = [s] if not s.startswith("random:") else [f"random:{k}" for k in range(len(resolve_scene(s)))]
        if s in PAPER_SCENES or s.startswith("random:"):
            scenes += names
        else:
            resolve_scene(s)  # a JSON path: load it once now so a bad file fails before any episode
            scenes.append(s)
    for p in _nonempty("planner", spec.planner):
        if not isinstance(p, str):
            raise ValueError(f"planner names are strings, got {p!r}")
        if p != "lawnmower":
            planner_kwargs(p)
    alphas = [v.finite("alpha", a, 0.0, 1e6) for a in _nonempty("alpha", spec.alpha)]
    bounds = [v.bounds_pair("bounds", b) for b in _nonempty("bounds", spec.bounds)]
    spacings = [None if s is None else v.finite("spacing", s, 0.2, 1000.0) for s in _nonempty("spacing", spec.spacing)]
    yaws = [v.positive_int("n_yaw", n, 1, 360) for n in _nonempty("n_yaw", spec.n_yaw)]
    for s in _nonempty("sensors", spec.sensors):
        if s not in SENSOR_SETS:
            raise ValueError(f"sensors must be one of {list(SENSOR_SETS)}, got {s!r}")
    for m in _nonempty("measurement", spec.measurement):
        if m not in MEASUREMENTS:
            raise ValueError(f"measurement must be one of {MEASUREMENTS}, got {m!r}")
    rules = [r if r == WORLD_RULE else check_rule(r) for r in _nonempty("rule", spec.rule)]
    wlds = [worlds.get(w).name for w in _nonempty("world", spec.world)]
    reaches = [v.finite("sonar_reach", r, 0.0, 1000.0) for r in _nonempty("sonar_reach", spec.sonar_reach)]
    cam_rates = [checked_rate(r, "camera_rate") for r in _nonempty("camera_rate", spec.camera_rate)]
    son_rates = [checked_rate(r, "sonar_rate") for r in _nonempty("sonar_rate", spec.sonar_rate)]
    evidences = [check_evidence(e) for e in _nonempty("evidence", spec.evidence)]
    max_d = v.finite("max_distance", spec.max_distance, 0.0, 1e6)
    seeds = _seeds(spec.seeds)
    jobs: dict[str, Job] = {}
    digests: dict[tuple[str, str, str, float, str], str] = {}
    for scene, planner, sensors, meas, rule_, wld, reach in itertools.product(
        scenes, spec.planner, spec.sensors, spec.measurement, rules, wlds, reaches
    ):
        rule = worlds.get(wld).rule if rule_ == WORLD_RULE else rule_
        # The lawnmower has no alpha, bounds or yaws: one set of its episodes, not one per value.
        active = planner != "lawnmower"
        # A sensor the set leaves out has no rate: one set of episodes, not one per value.
        used = SENSOR_SETS[sensors]
        for alpha, (lo, hi), spacing, n_yaw, cam_hz, son_hz, evidence in itertools.product(
            alphas if active else [PAPER_ALPHA],
            bounds if active else [PAPER_BOUNDS],
            spacings,
            yaws if active else [PAPER_N_YAW],
            cam_rates if "camera" in used else [PAPER_RATES["camera"]],
            son_rates if "sonar" in used else [PAPER_RATES["sonar"]],
            evidences,
        ):
            for seed in seeds:
                at = (scene, rule, wld, reach, meas)
                if at not in digests:
                    digests[at] = inputs_digest(scene, reach, rule, wld, meas)
                digest = digests[at]
                job = Job(
                    scene,
                    planner,
                    alpha,
                    lo,
                    hi,
                    spacing,
                    n_yaw,
                    sensors,
                    meas,
                    rule,
                    wld,
                    reach,
                    seed,
                    max_d,
                    digest,
                    camera_rate=cam_hz,
                    sonar_rate=son_hz,
                    evidence=evidence,
                )
                jobs.setdefault(job.id, job)
    return list(jobs.values())


def _models(sonar_reach: float, rule: str, world: str = DEFAULT_WORLD) -> dict[str, SensorModel]:
    """The tables a job runs with: ``world``'s under ``rule``, the sonar's cut at its reach."""
    return {
        "camera": SensorModel.load("camera", rule, world),
        "sonar": SensorModel.load("sonar", rule, world).truncated(sonar_reach),
    }


def inputs_digest(
    scene: str, sonar_reach: float, rule: str = DEFAULT_RULE, world: str = DEFAULT_WORLD, measurement: str = "model"
) -> str:
    """Digest of a job's inputs: the named scene's content, the tables it runs with and, in
    pipeline mode, the detectors (their weights and T: :func:`~.episodes.detector_digest`)."""
    h = hashlib.sha1(json.dumps(_scene(scene).to_dict(inline_points=True), sort_keys=True).encode())
    for m in _models(sonar_reach, rule, world).values():
        h.update(m.flat_tp.tobytes() + m.flat_fp.tobytes())
    if measurement == "pipeline":
        h.update(detector_digest(tuple(SENSORS), world).encode())
    return h.hexdigest()[:16]


def _scene(name: str) -> Scene:
    """The one scene a job names: ``random:K`` is the random layout with seed K."""
    if name.startswith("random:"):
        return Scene.random(seed=int(name.split(":", 1)[1]))
    return resolve_scene(name)[0]


def run_job(job: Job) -> dict:
    """Run one episode; its row of the result table."""
    if job.planner == "lawnmower":
        planner = make_planner("lawnmower", spacing=job.spacing)
    else:
        planner = make_planner(
            job.planner, alpha=job.alpha, bounds=(job.b_lo, job.b_hi), spacing=job.spacing, n_yaw=job.n_yaw
        )
    res = run_episode(
        _scene(job.scene),
        planner,
        sensors=SENSOR_SETS[job.sensors],
        measurement=job.measurement,
        seed=job.seed,
        max_distance=job.max_distance,
        models=_models(job.sonar_reach, job.rule, job.world),
        rule=job.rule,
        world=job.world,
        rates=job.rates() or None,
        evidence=job.evidence,
        keep_map=False,
    )
    row = {k: val for k, val in asdict(job).items() if k in COLUMNS}
    row.update(
        job=job.id,
        n_objects=res.n_objects,
        n_found=res.n_found,
        distance_all_found=res.distance_all_found,
        distance=round(res.distance, 4),
        end_reason=res.end_reason,
        found_at=json.dumps([None if not math.isfinite(x) else round(float(x), 4) for x in res.found_at]),
        false_finds=res.false_finds,
        wall_time_s=round(res.wall_time_s, 4),
    )
    return row


def sweep(
    spec: SweepSpec,
    out,
    workers: int | None = None,
    dask: str | None = None,
    progress: bool = True,
    job_fn: Callable[[Job], dict] = run_job,
) -> list[dict]:
    """Run every episode of ``spec`` not yet in ``out`` (CSV, appended row by row) through the
    runner (:func:`~.runner.run_jobs`).

    ``workers``: local processes (default: all cores; 1 runs in this process). ``dask``: a
    scheduler address, or ``"local"`` to start a ``LocalCluster`` with ``workers`` workers.
    Returns all rows of the sweep (finished before and now), in the spec's order, typed as they
    read back.
    """
    return sweep_jobs(expand(spec), out, workers, dask, progress, job_fn)


def sweep_jobs(
    jobs: list[Job],
    out,
    workers: int | None = None,
    dask: str | None = None,
    progress: bool = True,
    job_fn: Callable[[Job], dict] = run_job,
) -> list[dict]:
    """:func:`sweep` of a spec already expanded (:func:`expand`), for a caller that checked it."""
    workers = check_workers((os.cpu_count() or 1) if workers is None else workers)
    store = CsvRows(ensure_folder(out))  # before any episode runs
    run_jobs(jobs, job_fn, key=_job_id, store=store, workers=workers, dask=dask, progress=progress, desc="sweep")
    return [store.rows[j.id] for j in jobs]


def _job_id(job: Job) -> str:
    return job.id
