"""The episode loop: plan a waypoint, fly there sampling each sensor at its own rate, update the
map after every sample, and record when each object is first found.

Motion is :mod:`.motion`'s; measurements are :mod:`.measurement`'s. When both sensors fire on
one clock tick the sonar updates first and its posterior is the camera's prior (paper §III-C).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .._util import validate as v
from ..detect.rules import check_rule
from ..mapping.lattice import LatticeView
from ..mapping.observe import DEFAULT_EVIDENCE, check_evidence
from ..mapping.sensor_models import SensorModel, models_for
from ..mapping.voxelmap import PAPER_BOUNDS, VoxelMap
from ..planning.base import Planner
from ..world import worlds
from ..world.scene import Scene
from ..world.sensors import Pose, Sensor, make_sensor, sensor_names
from ..world.worlds import DEFAULT_WORLD, World
from .measurement import MEASUREMENTS, Measurement, make_measurements
from .motion import CLOCK_HZ, START, fly, ticks
from .observer import EpisodeObserver
from .result import EpisodeResult

#: The rates (Hz) a sensor can be sampled at: those that divide the episode clock.
CLOCK_DIVISORS = ", ".join(str(k) for k in range(1, CLOCK_HZ + 1) if CLOCK_HZ % k == 0)
#: The default cap (m) of an episode, and the one every experiment, sweep, comparison, the
#: explorer and the CLI use: past the lawnmower's whole 123 m plan of the paper's area.
MAX_DISTANCE = 150.0


def checked_max_distance(max_distance: object) -> float:
    """``max_distance`` as a float in [0, 1e6] m, or one ``ValueError`` naming it."""
    return v.finite("max_distance", max_distance, 0.0, 1e6)


#: Why an episode ends: the loop's own reasons, and the built-in planners' (``Planner.end_reason``).
END_REASONS = ("all_found", "max_distance", "plan_complete", "no_gain", "stalled", "max_legs")


def run_episode(
    scene: Scene,
    planner: Planner,
    sensors: str | Sequence[str] = ("camera", "sonar"),
    measurement: str = "model",
    seed: int = 0,
    max_distance: float = MAX_DISTANCE,
    models: dict[str, SensorModel] | None = None,
    found_threshold: float | None = None,
    start: tuple[float, float, float] = START,
    max_legs: int = 400,
    stall_legs: int = 8,
    stall_tol: float = 0.002,
    keep_map: bool = True,
    snapshot_every: int = 0,
    detectors: dict[str, Any] | None = None,
    observer: EpisodeObserver | None = None,
    progress: bool = False,
    rule: str | None = None,
    world: str | World = DEFAULT_WORLD,
    rates: dict[str, float] | None = None,
    evidence: str = DEFAULT_EVIDENCE,
) -> EpisodeResult:
    """Run one search episode.

    Parameters
    ----------
    scene : Scene
    planner : Planner
        :class:`ActivePlanner`, :class:`Lawnmower`, or anything that follows the
        :class:`~litterlab.planning.Planner` protocol; its ``end_reason`` names the end when it
        runs out of waypoints.
    sensors : sequence of {"camera", "sonar"}
        The sensors used (their paper geometry).
    measurement : {"model", "pipeline", "model-persistent"}
        How measurements ``z_i`` are made (:mod:`.measurement`): drawn from the tables every
        frame, by the paper's render-segment-project loop, or drawn from the tables once per
        object (or seafloor voxel) and table cell, as a detector's errors persist.
    seed : int
        Seeds every random draw: same seed, same episode.
    max_distance : float
        Stop after translating this far (m); default :data:`MAX_DISTANCE`.
    models : dict, optional
        ``{sensor: SensorModel}``; default the world's tables, ``SensorModel.load(sensor, rule, world)``.
    found_threshold : float, optional
        An object is found once a voxel inside it has ``b >`` this. Default: the paper's rule,
        ``b_hi`` of the planner's exploitation interval (its ``bounds``), or the paper's ``b_hi``
        (:data:`~litterlab.mapping.voxelmap.FOUND_THRESHOLD`) for a planner without one, such as
        the lawnmower. The rule itself is :meth:`VoxelMap.found`'s.
    start : (x, y, yaw)
        Start pose at the scene's depth.
    max_legs : int
        Stop after this many waypoints.
    stall_legs, stall_tol : int, float
        The episode ends as ``"stalled"`` when ``stall_legs`` legs in a row found nothing and
        lowered the map's total entropy by less than ``stall_tol`` of its initial value.
    keep_map : bool
        Keep the final map on the result (``final_map``).
    snapshot_every : int
        If > 0, keep a copy of the occupancy ``b`` every that many legs (``snapshots``).
    detectors : dict, optional
        ``{sensor: Detector}`` for pipeline mode; default the world's,
        ``ll.detect.load_detector(sensor, world=world)``.
    progress : bool
        A progress bar over the distance cap (for long, survey-sized episodes).
    observer : EpisodeObserver, optional
        Told of every sample, decision, find and once a second of the map (:mod:`.observer`);
        :class:`litterlab.record.Recorder` writes the episode to an ``.mcap`` file this way
        (:func:`litterlab.record.record_episode`). ``res.timing["record"]`` says what it cost.
    rule : {"paper", "litter"}, optional
        What counts as a detection ``z = 1`` (:data:`~litterlab.detect.rules.RULES`): which
        tables are loaded by default, and which instances the pipeline keeps; default the world's.
    world : str or World
        What the sensors meet (:mod:`litterlab.world.worlds`): the scene's natural clutter or
        none, the water, the detectors and tables. Default the paper's world.
    rates : dict, optional
        ``{sensor: Hz}``: sample a sensor at another rate than the paper's (camera 15 Hz, sonar
        20 Hz; beyond the paper, a what-if: the map counts every frame as independent evidence,
        README "Results"). A rate must divide the 60 Hz clock (:data:`CLOCK_DIVISORS`). The
        result, and a recording's settings, record the rates (``rates``).
    evidence : {"frame", "look"}
        How eq. (1) counts a sensor's frames (:data:`~litterlab.mapping.observe.EVIDENCE`): each
        as independent evidence (the paper's), or, beyond the paper, a voxel's frames from one
        table cell in a row as one look whose outcome is the fraction that detected
        (:meth:`~litterlab.mapping.observe.SensorUpdate.update`). The result, and a recording's
        settings, say which (``evidence``).
    """
    t_wall = time.perf_counter()
    if measurement not in MEASUREMENTS:
        raise ValueError(f"measurement must be one of {MEASUREMENTS}, got {measurement!r}")
    if not isinstance(planner, Planner):
        hint = f" (ll.make_planner({planner!r}) builds one from a name)" if isinstance(planner, str) else ""
        raise ValueError(
            f"planner must follow the Planner protocol (name, end_reason, reset, next_waypoint, describe), "
            f"got {type(planner).__name__}{hint}"
        )
    names = sensor_names(sensors)
    evidence = check_evidence(evidence)
    wld = worlds.get(world)
    rule = check_rule(wld.rule if rule is None else rule)
    seed = v.positive_int("seed", seed, 0, 2**63 - 1)
    if isinstance(start, str) or not hasattr(start, "__len__") or len(start) != 3:
        raise ValueError(f"start must be (x, y, yaw), got {start!r}")
    sx, sy, syaw = (v.finite(f"start[{i}]", c) for i, c in enumerate(start))
    scene = wld.scene(scene)
    ep = _Episode(
        scene,
        planner,
        names,
        models_for(names, models, rule, wld),
        seed,
        max_distance=checked_max_distance(max_distance),
        max_legs=v.positive_int("max_legs", max_legs, 1, 10**6),
        found_threshold=found_threshold,
        observer=observer,
        rates=rates,
    )
    ep.measure = make_measurements(
        measurement, ep.sensors, ep.models, ep.view, ep.vmap, scene, detectors, rule, ep.timing, wld, evidence
    )
    rates_hz = {n: ep.sensors[n].rate for n in ep.names} if rates else None  # the result and recording say them
    planner.reset(scene, ep.vmap, ep.sensors, ep.models)
    if observer is not None:
        settings = {
            "measurement": measurement,
            "rule": rule,
            "world": wld.name,
            "seed": seed,
            "planner": planner.describe(),
            **({"rates_hz": rates_hz} if rates_hz else {}),
            **({"evidence": evidence} if evidence != DEFAULT_EVIDENCE else {}),
        }
        in_order: dict[str, Sensor] = {n: ep.sensors[n] for n in ep.order}
        observer.start(scene, in_order, {n: ep.models[n] for n in ep.order}, {**settings, "clock_hz": CLOCK_HZ})
    end = ep.search(Pose(sx, sy, scene.depth, syaw), stall_legs, stall_tol, snapshot_every, progress)
    if observer is not None:
        observer.close(ep.tick, ep.vmap)
        ep.timing["record"] = observer.seconds
    res = ep.result(end, measurement, keep_map, time.perf_counter() - t_wall)
    res.world, res.rule = wld.name, rule
    res.rates, res.evidence = rates_hz, evidence
    return res


def checked_rates(names: Sequence[str], rates: dict[str, float] | None) -> dict[str, float]:
    """``rates`` (``{sensor: Hz}``) for an episode of the sensors ``names``, each checked: a
    rate that divides the episode clock, for a sensor the episode uses; else one ``ValueError``."""
    if rates is not None and not isinstance(rates, dict):
        raise ValueError(f"rates must be a dict {{sensor: Hz}}, got {type(rates).__name__}")
    rates = dict(rates or {})
    stray = [n for n in rates if n not in names]
    if stray:
        raise ValueError(f"rates names {', '.join(map(str, stray))}, not a sensor of this episode ({', '.join(names)})")
    return {n: checked_rate(hz, f"rates[{n!r}]") for n, hz in rates.items()}


def checked_rate(hz: object, name: str) -> float:
    """``hz`` as a sampling rate (Hz) that divides the episode clock, or one ``ValueError``
    calling it ``name``."""
    rate = v.finite(name, hz, 0.0, CLOCK_HZ, lo_open=True)
    try:
        ticks(rate)  # a whole number of clock ticks between samples
    except ValueError:
        raise ValueError(f"{name} = {rate:g} Hz must divide the {CLOCK_HZ} Hz clock ({CLOCK_DIVISORS})") from None
    return rate


def _sensors_at(names: Sequence[str], rates: dict[str, float] | None = None) -> dict[str, Sensor]:
    """The paper's sensors called ``names``, each sampled at ``rates[name]`` Hz where given
    (:func:`checked_rates`)."""
    rates = checked_rates(names, rates)
    sensors: dict[str, Sensor] = {}
    for n in names:
        sensors[n] = s = make_sensor(n)
        if n in rates:
            s.rate = rates[n]
    return sensors


class _Episode:
    """One episode's state: the map, the sensors in their firing order, the found record and the
    path, with the two steps of the loop: :meth:`sense` (every clock tick) and :meth:`search`
    (every leg)."""

    def __init__(
        self,
        scene: Scene,
        planner: Planner,
        names: Sequence[str],
        models: dict[str, SensorModel],
        seed: int,
        max_distance: float,
        max_legs: int,
        found_threshold: float | None,
        observer: EpisodeObserver | None,
        rates: dict[str, float] | None = None,
    ):
        self.scene, self.planner, self.names, self.seed = scene, planner, tuple(names), seed
        self.max_distance, self.max_legs, self.observer = max_distance, max_legs, observer
        self.sensors: dict[str, Sensor] = _sensors_at(self.names, rates)
        self.models = {n: models[n] for n in self.names}
        # Sonar first in every cycle (paper §III-C): its posterior is the camera's prior.
        self.order = [n for n in ("sonar", "camera") if n in self.names]
        self.period = {n: ticks(self.sensors[n].rate) for n in self.order}
        self.vmap = VoxelMap.from_scene(scene)
        self.view = LatticeView(self.vmap)
        self.measure: dict[str, Measurement] = {}
        self.timing: dict[str, float] = {}
        self.rng = np.random.default_rng(seed)
        if found_threshold is None:
            found_threshold = tuple(getattr(planner, "bounds", PAPER_BOUNDS))[1]
        self.found_threshold = v.finite("found_threshold", found_threshold, 0.0, 1.0, lo_open=True, hi_open=True)
        # Which sensor's sample first lifted some voxel of each object past b_lo (a candidate) and
        # past the found threshold (beyond the paper: why fusion helps, or does not).
        b_lo, _ = getattr(planner, "bounds", PAPER_BOUNDS)
        b_lo = min(float(b_lo), self.found_threshold)
        self.levels = {"b_lo": b_lo, "b_hi": self.found_threshold}
        self.lifted_by: dict[str, list[str | None]] = {k: [None] * len(scene.objects) for k in self.levels}
        self.found_at = np.full(len(scene.objects), np.nan)
        self.found_at_time = np.full(len(scene.objects), np.nan)
        self.n_samples = dict.fromkeys(self.order, 0)
        self.path: list[tuple[float, float, float]] = []
        self.waypoints: list[tuple[float, float, float]] = []
        self.leg_distance: list[float] = []
        self.leg_entropy: list[float] = []
        self.leg_samples: list[int] = []
        self.snapshots: list[np.ndarray] = []
        self.tick, self.distance = 0, 0.0

    def sense(self, p: Pose, tick: int, dist: float) -> None:
        """Sample every sensor due on this tick, update the map, and apply the found rule."""
        fired = False
        found = np.zeros(0, dtype=bool)  # after the tick's last sample: per object, found now?
        for n in self.order:
            if tick % self.period[n] == 0:
                self.measure[n](p, self.rng)
                self.n_samples[n] += 1
                fired = True
                if self.found_at.size:
                    found = self._attribute(n)
                if self.observer is not None:
                    self.observer.sample(n, self.sensors[n], tick, p, self.measure[n].last)
        if fired:
            self.path.append((p.x, p.y, p.yaw))
            if self.found_at.size:
                newly = np.isnan(self.found_at) & found
                self.found_at[newly] = dist
                self.found_at_time[newly] = tick / CLOCK_HZ
                if self.observer is not None and newly.any():
                    n_found = int(np.isfinite(self.found_at).sum())
                    self.observer.found(tick, np.flatnonzero(newly), dist, n_found)
        if self.observer is not None and tick % CLOCK_HZ == 0:
            self.observer.map(tick, self.vmap)

    def _attribute(self, sensor: str) -> np.ndarray:
        """Credit ``sensor`` for every object it just lifted past a level for the first time;
        returns which objects are past the found threshold (the last level) now."""
        past = {level: self.vmap.found(threshold) for level, threshold in self.levels.items()}
        for level, mask in past.items():
            credited = self.lifted_by[level]
            for j in np.flatnonzero(mask):
                if credited[j] is None:
                    credited[j] = sensor
        return past["b_hi"]

    def all_found(self) -> bool:
        """Evaluation's stopping rule (ground truth); a scene without litter is searched to the end."""
        return self.found_at.size > 0 and bool(np.isfinite(self.found_at).all())

    def search(self, pose: Pose, stall_legs: int, stall_tol: float, snapshot_every: int, progress: bool) -> str:
        """Sense at the start, then plan and fly leg after leg until an end reason; returns it."""
        bar = None
        if progress:
            from tqdm.auto import tqdm

            desc = f"{self.planner.name} on {self.scene.name}"
            bar = tqdm(total=round(self.max_distance, 1), unit="m", desc=desc, file=sys.stderr)
        sense = self.sense if bar is None else _with_bar(self.sense, bar, self.found_at)
        sense(pose, self.tick, self.distance)
        h0 = float(self.vmap.entropy().sum())
        end = "all_found" if self.all_found() else None
        while end is None:
            if len(self.waypoints) >= self.max_legs:
                end = "max_legs"
                break
            wp = self.planner.next_waypoint(self.vmap, pose)
            if wp is None:
                end = self.planner.end_reason
                break
            if self.observer is not None:
                self.observer.decision(self.tick, wp, _chosen_score(self.planner))
            self.waypoints.append((wp.x, wp.y, wp.yaw))
            pose, self.tick, self.distance, end = fly(
                pose, wp, self.tick, self.distance, self.max_distance, sense, self.all_found
            )
            self.leg_distance.append(self.distance)
            self.leg_samples.append(len(self.path))
            self.leg_entropy.append(float(self.vmap.entropy().sum()))
            if snapshot_every and len(self.waypoints) % snapshot_every == 0:
                self.snapshots.append(self.vmap.b.astype(np.float32))
            if end is None and _stalled(self.leg_entropy, self.leg_distance, self.found_at, h0, stall_legs, stall_tol):
                end = "stalled"
        if bar is not None:
            if end != "max_distance":  # ended before its cap: the bar ends full, at the distance flown
                bar.total = bar.n
            bar.close()
        return end

    def result(self, end: str, measurement: str, keep_map: bool, wall_time_s: float) -> EpisodeResult:
        """The episode's record."""
        return EpisodeResult(
            found_at=self.found_at,
            path=np.array(self.path, dtype=float).reshape(-1, 3),
            distance=self.distance,
            end_reason=end,
            waypoints=np.array(self.waypoints, dtype=float).reshape(-1, 3),
            planner=self.planner.describe(),
            sensors=self.names,
            measurement=measurement,
            seed=self.seed,
            n_samples=self.n_samples,
            wall_time_s=wall_time_s,
            leg_distance=np.array(self.leg_distance),
            leg_entropy=np.array(self.leg_entropy),
            final_map=self.vmap if keep_map else None,
            snapshots=self.snapshots,
            timing=self.timing,
            found_at_time=self.found_at_time,
            time=self.tick / CLOCK_HZ,
            leg_samples=np.array(self.leg_samples, dtype=np.int64),
            false_finds=self.vmap.false_finds(self.found_threshold, self.scene.clutter),
            lifted_by={k: list(v) for k, v in self.lifted_by.items()},
        )


def _with_bar(sense: Callable[[Pose, int, float], None], bar: Any, found_at: np.ndarray) -> Callable:
    """``sense``, moving ``bar`` to each sample's distance and counting the objects found: a
    pipeline leg takes tens of seconds, so the bar follows the flight, not only the legs' ends
    (tqdm redraws at most ten times a second)."""

    def sensed(p: Pose, tick: int, dist: float) -> None:
        sense(p, tick, dist)
        step = round(dist, 1) - bar.n
        if step > 0:
            bar.set_postfix(found=f"{int(np.isfinite(found_at).sum())}/{found_at.size}", refresh=False)
            bar.update(step)

    return sensed


def _chosen_score(planner: Planner) -> float | None:
    """The eq. (6) score of the waypoint a planner just chose, where it keeps one."""
    scores = getattr(planner, "last_scores", None)
    if scores is None or not np.isfinite(scores).any():
        return None
    return float(np.max(scores[np.isfinite(scores)]))


def _stalled(
    leg_entropy: list[float], leg_distance: list[float], found_at: np.ndarray, h0: float, n: int, tol: float
) -> bool:
    """No find in the last ``n`` legs, and the map's entropy fell by less than ``tol`` of ``h0``."""
    if len(leg_entropy) <= n:
        return False
    drop = leg_entropy[-n - 1] - leg_entropy[-1]
    found_recently = bool(np.any(found_at > leg_distance[-n - 1]))
    return drop < tol * h0 and not found_recently
