"""The episode job: one search episode as a runner job (:mod:`.runner`), every setting that
changes its result a field of it.

:class:`EpisodeJob` is what the paper's experiments (:mod:`.our_runs`), the claims grid
(:mod:`.claims`) and ``litterlab compare`` (:mod:`.compare`) hand the runner. It carries the
scene itself (its JSON), the planner by name and overrides, the sensors, the measurement mode,
the detection rule, the world, the seed and the cap, the detectors' temperatures where they
differ from the shipped ones, what-if detector weights in their place (pipeline mode), sensor
rates other than the paper's, how eq. (1) counts frames where not the paper's way, and
digests of what it reads besides its settings — the sensor tables and, in pipeline mode, the
detector weights' content — so its :func:`~.runner.job_key` changes with any of them.
"""

from __future__ import annotations

import functools
import hashlib
import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._util.paths import weights_path
from .._version import __version__
from ..detect.rules import DEFAULT_RULE
from ..episode.loop import MAX_DISTANCE, checked_max_distance, checked_rates, run_episode
from ..episode.result import EpisodeResult
from ..mapping.observe import DEFAULT_EVIDENCE, check_evidence
from ..mapping.sensor_models import SensorModel
from ..planning.base import Planner
from ..planning.factory import make_planner
from ..world import worlds
from ..world.scene import Scene
from ..world.sensors import PAPER_RATES, SENSORS
from ..world.worlds import DEFAULT_WORLD
from .runner import WHEN_SET


@dataclass(frozen=True)
class EpisodeJob:
    """One episode, as the runner keys and runs it (module docstring). Build one with
    :meth:`make`, which fills the digests."""

    scene: str  # the scene's JSON (Scene.to_dict, in its own key order; a point floor's points inline)
    planner: str  # a make_planner name
    planner_kw: tuple[tuple[str, Any], ...] = ()  # its overrides (alpha, bounds, spacing, ...)
    sensors: tuple[str, ...] = ("camera", "sonar")
    measurement: str = "model"
    rule: str = DEFAULT_RULE
    world: str = DEFAULT_WORLD
    seed: int = 0
    max_distance: float = MAX_DISTANCE
    #: ``((sensor, T), ...)``: detectors run at another temperature than their shipped one, with
    #: the tables calibrated at that T.
    temperatures: tuple[tuple[str, float], ...] = ()
    keep_path: bool = False
    planner_settings: str = ""  # the planner's full settings (describe(), defaults included)
    tables: str = ""  # digest of the tables the episode runs with
    weights: str = ""  # digest of the detectors: their weights and the T each runs at (pipeline mode)
    version: str = __version__
    #: Tables given explicitly (the claims grid's, learned per cell); their digest is ``tables``.
    models: dict[str, SensorModel] | None = field(default=None, compare=False, repr=False, metadata={"key": False})
    #: ``((sensor, path), ...)``: what-if weights (``litterlab train --out``) a pipeline episode
    #: segments with in place of the world's; their content's digest is in ``weights``.
    weight_files: tuple[tuple[str, str], ...] = field(default=(), metadata={"key": False})
    #: ``((sensor, Hz), ...)``: sensors sampled at another rate than the paper's (``run_episode``'s
    #: ``rates``), beyond the paper; keyed only where set (:data:`~.runner.WHEN_SET`).
    rates: tuple[tuple[str, float], ...] = field(default=(), metadata={"key": WHEN_SET})
    #: How eq. (1) counts frames (``run_episode``'s ``evidence``): ``"frame"``, the paper's, or
    #: ``"look"`` beyond it; keyed only where set.
    evidence: str = field(default=DEFAULT_EVIDENCE, metadata={"key": WHEN_SET})

    @classmethod
    def make(
        cls, scene: Scene, planner: str, models: dict[str, SensorModel] | None = None, **settings: Any
    ) -> EpisodeJob:
        """The job of ``scene`` and ``planner`` with ``settings`` (the fields), digests filled:
        ``models`` are explicit tables, else the job's own (:meth:`sensor_models`). Without a
        ``rule`` (or with ``None``) the job follows its world's own, as ``run_episode`` does."""
        checked_max_distance(settings.get("max_distance", MAX_DISTANCE))  # fail before any episode runs
        mode, sensors = settings.get("measurement", cls.measurement), settings.get("sensors", cls.sensors)
        settings["weight_files"] = checked_weight_files(settings.get("weight_files"), mode, sensors)
        # a sensor at its paper rate is no change: left out, so the job keys as the paper's
        rates = checked_rates(list(sensors), dict(settings.get("rates") or ()))
        settings["rates"] = tuple(sorted((n, hz) for n, hz in rates.items() if hz != PAPER_RATES[n]))
        settings["evidence"] = check_evidence(settings.get("evidence", DEFAULT_EVIDENCE))
        if settings.get("rule") is None:
            settings["rule"] = worlds.get(settings.get("world", DEFAULT_WORLD)).rule
        job = cls(json.dumps(scene.to_dict(inline_points=True)), planner, models=models, **settings)
        tables = job.sensor_models()
        h = hashlib.sha1()
        for n in sorted(tables):
            h.update(n.encode() + tables[n].flat_tp.tobytes() + tables[n].flat_fp.tobytes())
        weights = (
            detector_digest(job.sensors, job.world, job.temperatures, dict(job.weight_files))
            if job.measurement == "pipeline"
            else ""
        )
        planner_settings = json.dumps(job.make_planner().describe(), sort_keys=True)
        return cls(
            **{**job.__dict__, "planner_settings": planner_settings, "tables": h.hexdigest()[:16], "weights": weights}
        )

    def sensor_models(self) -> dict[str, SensorModel]:
        """The tables of every sensor the episode uses: explicit, or :attr:`world`'s shipped under
        :attr:`rule`, or calibrated at the sensor's T in :attr:`temperatures`."""
        if self.models is not None:
            return {n: self.models[n] for n in self.sensors}
        return sensor_models(self.rule, self.temperatures, self.sensors, self.world)

    def make_planner(self) -> Planner:
        return make_planner(self.planner, **dict(self.planner_kw))

    def run(self) -> EpisodeResult:
        """Run the episode."""
        detectors = None
        if (self.temperatures or self.weight_files) and self.measurement == "pipeline":
            from ..detect import load_detectors

            detectors = load_detectors(dict(self.temperatures), dict(self.weight_files), self.world)
        return run_episode(
            Scene.from_dict(json.loads(self.scene)),
            self.make_planner(),
            sensors=self.sensors,
            measurement=self.measurement,
            seed=self.seed,
            keep_map=False,
            max_distance=self.max_distance,
            rule=self.rule,
            models=self.sensor_models() if self.models is not None or self.temperatures else None,
            detectors=detectors,
            world=self.world,
            rates=dict(self.rates) or None,
            evidence=self.evidence,
        )


def checked_weight_files(
    files: Mapping[str, str | Path] | Iterable[tuple[str, str | Path]] | None,
    measurement: str,
    sensors: Iterable[str],
) -> tuple[tuple[str, str], ...]:
    """What-if weights (``{sensor: PATH.pt}`` or its pairs) for an episode in ``measurement``
    mode of ``sensors``, as ``((sensor, path), ...)`` in sensor order; one ``ValueError`` where
    the mode is not the pipeline (the model modes draw from tables, not a network) or a sensor is
    not the episode's."""
    given = dict(files or ())
    if given and measurement != "pipeline":
        raise ValueError(
            "weights runs in pipeline mode only (the model modes draw from the tables: give a what-if's tables)"
        )
    unused = sorted(set(given) - set(sensors))
    if unused:
        raise ValueError(f"weights names {', '.join(unused)}, which the episode does not use")
    return tuple(sorted((n, str(p)) for n, p in given.items()))


def sensor_models(
    rule: str,
    temperatures: tuple[tuple[str, float], ...] = (),
    sensors: tuple[str, ...] = tuple(SENSORS),
    world: str = DEFAULT_WORLD,
) -> dict[str, SensorModel]:
    """``world``'s tables of the sensors under ``rule``: the shipped ones, or for a sensor in
    ``temperatures`` those calibrated at its T (:func:`~litterlab.mapping.calibrate.tables_at`)."""
    from ..mapping.calibrate import tables_at

    t = dict(temperatures)
    return {n: tables_at(n, t[n], rule, world) if n in t else SensorModel.load(n, rule, world) for n in sensors}


def weights_digest(sensors: tuple[str, ...], world: str = DEFAULT_WORLD, files: dict[str, str] | None = None) -> str:
    """Digest of the detector weights of ``sensors`` a pipeline episode segments with:
    ``world``'s shipped files, or the what-if ``files`` given per sensor (their content, not
    their path, so the shipped weights copied elsewhere digest the same); each file is read once
    per process while it is unchanged."""
    given = files or {}
    out = []
    for n in sorted(sensors):
        path = Path(given[n]) if n in given else weights_path(n, world)
        stat = path.stat() if path.is_file() else None
        out.append((n, str(path), (stat.st_size, stat.st_mtime_ns) if stat else None))
    return _weights_digest(tuple(out))


def detector_digest(
    sensors: tuple[str, ...],
    world: str = DEFAULT_WORLD,
    temperatures: tuple[tuple[str, float], ...] = (),
    files: dict[str, str] | None = None,
) -> str:
    """Digest of what a pipeline episode segments with: the weights of ``sensors``
    (:func:`weights_digest`: ``world``'s shipped, or the what-if ``files``) and the T each
    detector runs at, the job's ``temperatures`` or else the world's (two Ts can give the same
    tables and different frames)."""
    t, wt = dict(temperatures), worlds.get(world).temperature
    h = hashlib.sha1(weights_digest(sensors, world, files).encode())
    for n in sorted(sensors):
        h.update(f"{n}:T={float(t.get(n, wt[n]))!r}".encode())
    return h.hexdigest()[:16]


@functools.lru_cache(maxsize=16)
def _weights_digest(files: tuple[tuple[str, str, tuple[int, int] | None], ...]) -> str:
    """:func:`weights_digest` of ``(sensor, path, (size, mtime) or None)``: cached while the
    files are unchanged."""
    h = hashlib.sha1()
    for n, path, stat in files:
        h.update(n.encode() + (Path(path).read_bytes() if stat is not None else b"missing"))
    return h.hexdigest()[:16]


def episode_record(job: EpisodeJob) -> dict:
    """Run ``job``; its :meth:`~litterlab.episode.EpisodeResult.to_record` (the path kept when
    the job asks)."""
    return job.run().to_record(path=job.keep_path)
