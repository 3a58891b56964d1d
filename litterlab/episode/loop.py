"""The episode loop: plan a waypoint, fly there sampling each sensor at its own rate, update the
map after every sample, and record when each object is first found.

Motion is :mod:`.motion`'s; measurements are :mod:`.measurement`'s. When both sensors fire on
one clock tick the sonar updates first and its posterior is the camera's prior (paper §III-C).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .._util import validate as v
from ..mapping.lattice import LatticeView
from ..mapping.sensor_models import DEFAULT_RULE, SensorModel, check_rule
from ..mapping.voxelmap import VoxelMap
from ..planning.base import PAPER_BOUNDS, Planner
from ..world.scene import Scene
from ..world.sensors import Pose, Sensor, make_sensor, sensor_names
from .measurement import Measurement, ModelMeasurement, PipelineMeasurement
from .motion import CLOCK_HZ, START, fly, ticks
from .result import EpisodeResult

MEASUREMENTS = ("model", "pipeline")
#: Why an episode ends: the loop's own reasons, and the built-in planners' (``Planner.end_reason``).
END_REASONS = ("all_found", "max_distance", "plan_complete", "no_gain", "stalled", "max_legs")


def run_episode(
    scene: Scene,
    planner: Planner,
    sensors: str | Sequence[str] = ("camera", "sonar"),
    measurement: str = "model",
    seed: int = 0,
    max_distance: float = 300.0,
    models: dict[str, SensorModel] | None = None,
    found_threshold: float | None = None,
    start: tuple[float, float, float] = START,
    max_legs: int = 400,
    stall_legs: int = 8,
    stall_tol: float = 0.002,
    keep_map: bool = True,
    snapshot_every: int = 0,
    detectors: dict | None = None,
    record: str | Path | None = None,
    progress: bool = False,
    rule: str = DEFAULT_RULE,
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
    measurement : {"model", "pipeline"}
        How measurements ``z_i`` are made (module docstring).
    seed : int
        Seeds every random draw: same seed, same episode.
    max_distance : float
        Stop after translating this far (m).
    models : dict, optional
        ``{sensor: SensorModel}``; default ``SensorModel.load(sensor, rule)``.
    found_threshold : float, optional
        An object is found once a voxel inside it has ``b >`` this. Default: the paper's rule,
        ``b_hi`` of the planner's exploitation interval (its ``bounds``), or 0.95 (the paper's
        ``b_hi``) for a planner without one, such as the lawnmower.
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
        ``{sensor: Detector}`` for pipeline mode; default ``ll.detect.load_detector(sensor)``.
    progress : bool
        A progress bar over the distance cap (for long, survey-sized episodes).
    record : path, optional
        Write the episode as it runs to this ``.mcap`` file (Foxglove's schemas; the topics are
        :mod:`litterlab.record.topics`'); ``res.timing["record"]`` says what writing cost.
    rule : {"paper", "litter"}
        What counts as a detection ``z = 1`` (:data:`~litterlab.mapping.sensor_models.RULES`):
        which tables are loaded by default, and which instances the pipeline keeps.
    """
    t_wall = time.perf_counter()
    if measurement not in MEASUREMENTS:
        raise ValueError(f"measurement must be one of {MEASUREMENTS}, got {measurement!r}")
    names = sensor_names(sensors)
    rule = check_rule(rule)
    seed = v.positive_int("seed", seed, 0, 2**63 - 1)
    max_distance = v.finite("max_distance", max_distance, 0.0, 1e6)
    max_legs = v.positive_int("max_legs", max_legs, 1, 10**6)
    if not isinstance(planner, Planner):
        raise ValueError(
            f"planner must follow the Planner protocol (name, end_reason, reset, next_waypoint, describe), "
            f"got {type(planner).__name__}"
        )
    sensor_objs: dict[str, Sensor] = {n: make_sensor(n) for n in names}
    models = {n: (models or {}).get(n) or SensorModel.load(n, rule) for n in names}
    sx, sy, syaw = (v.finite(f"start[{i}]", c) for i, c in enumerate(start))
    pose = Pose(sx, sy, scene.depth, syaw)

    vmap = VoxelMap.from_scene(scene)
    view = LatticeView(vmap)
    timing: dict[str, float] = {}
    measure: dict[str, Measurement]
    if measurement == "model":
        measure = {n: ModelMeasurement(sensor_objs[n], models[n], view, vmap) for n in names}
    else:
        from ..detect import load_detector

        measure = {
            n: PipelineMeasurement(
                sensor_objs[n],
                models[n],
                view,
                vmap,
                scene,
                (detectors or {}).get(n) or load_detector(n),
                timing,
                rule,
            )
            for n in names
        }
    # Sonar first in every cycle (paper §III-C).
    order = [n for n in ("sonar", "camera") if n in names]
    period = {n: ticks(sensor_objs[n].rate) for n in order}
    rng = np.random.default_rng(seed)
    planner.reset(scene, vmap, sensor_objs, models)
    rec = None
    if record is not None:
        from ..record.writer import Recorder

        rec = Recorder(record, CLOCK_HZ, rule)
        rec.start(
            scene,
            {n: sensor_objs[n] for n in order},
            {n: models[n] for n in order},
            {
                "measurement": measurement,
                "rule": rule,
                "seed": seed,
                "planner": planner.describe(),
                "clock_hz": CLOCK_HZ,
            },
        )

    obj_idx = np.concatenate(vmap.object_voxels) if vmap.object_voxels else np.zeros(0, dtype=np.int64)
    obj_start = np.cumsum([0] + [len(ix) for ix in vmap.object_voxels[:-1]], dtype=np.int64)
    if found_threshold is None:
        found_threshold = tuple(getattr(planner, "bounds", PAPER_BOUNDS))[1]
    found_threshold = v.finite("found_threshold", found_threshold, 0.0, 1.0, lo_open=True, hi_open=True)
    l_found = math.log(found_threshold / (1 - found_threshold))
    found_at = np.full(len(scene.objects), np.nan)
    found_at_time = np.full(len(scene.objects), np.nan)
    n_samples = dict.fromkeys(order, 0)
    path: list[tuple[float, float, float]] = []
    waypoints: list[tuple[float, float, float]] = []
    leg_distance, leg_entropy, leg_samples, snapshots = [], [], [], []
    tick, distance = 0, 0.0

    def sense(p: Pose, tick: int, dist: float) -> None:
        fired = False
        for n in order:
            if tick % period[n] == 0:
                measure[n](p, rng)
                n_samples[n] += 1
                fired = True
                if rec is not None:
                    rec.sample(n, sensor_objs[n], tick, p, measure[n].last)
        if fired:
            path.append((p.x, p.y, p.yaw))
            if obj_idx.size:
                newly = np.isnan(found_at) & (np.maximum.reduceat(vmap.logodds[obj_idx], obj_start) > l_found)
                found_at[newly] = dist
                found_at_time[newly] = tick / CLOCK_HZ
                if rec is not None and newly.any():
                    rec.found(tick, np.flatnonzero(newly), dist, int(np.isfinite(found_at).sum()))
        if rec is not None and tick % CLOCK_HZ == 0:
            rec.map(tick, vmap)

    def all_found() -> bool:
        # Evaluation's stopping rule (ground truth); a scene without litter is searched to the end.
        return found_at.size > 0 and bool(np.isfinite(found_at).all())

    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=round(max_distance, 1), unit="m", desc=f"{planner.name} on {scene.name}", file=sys.stderr)
    sense(pose, tick, distance)
    h0 = float(vmap.entropy().sum())
    end = "all_found" if all_found() else None
    while end is None:
        if len(waypoints) >= max_legs:
            end = "max_legs"
            break
        wp = planner.next_waypoint(vmap, pose)
        if wp is None:
            end = planner.end_reason
            break
        if rec is not None:
            rec.decision(tick, wp, _chosen_score(planner))
        waypoints.append((wp.x, wp.y, wp.yaw))
        pose, tick, distance, end = fly(pose, wp, tick, distance, max_distance, sense, all_found)
        leg_distance.append(distance)
        leg_samples.append(len(path))
        if bar is not None:
            bar.update(round(distance, 1) - bar.n)
            bar.set_postfix(found=f"{int(np.isfinite(found_at).sum())}/{found_at.size}")
        leg_entropy.append(float(vmap.entropy().sum()))
        if snapshot_every and len(waypoints) % snapshot_every == 0:
            snapshots.append(vmap.b.astype(np.float32))
        if end is None and _stalled(leg_entropy, leg_distance, found_at, h0, stall_legs, stall_tol):
            end = "stalled"
    if bar is not None:
        bar.close()
    if rec is not None:
        rec.close(tick, vmap)
        timing["record"] = rec.seconds
    return EpisodeResult(
        found_at=found_at,
        path=np.array(path, dtype=float).reshape(-1, 3),
        distance=distance,
        end_reason=end,
        waypoints=np.array(waypoints, dtype=float).reshape(-1, 3),
        planner=planner.describe(),
        sensors=tuple(names),
        measurement=measurement,
        seed=seed,
        n_samples=n_samples,
        wall_time_s=time.perf_counter() - t_wall,
        leg_distance=np.array(leg_distance),
        leg_entropy=np.array(leg_entropy),
        final_map=vmap if keep_map else None,
        snapshots=snapshots,
        timing=timing,
        found_at_time=found_at_time,
        time=tick / CLOCK_HZ,
        leg_samples=np.array(leg_samples, dtype=np.int64),
    )


def _chosen_score(planner: Planner) -> float | None:
    """The eq. (6) score of the waypoint a planner just chose, where it keeps one."""
    scores = getattr(planner, "last_scores", None)
    if scores is None or not np.isfinite(scores).any():
        return None
    return float(np.max(scores[np.isfinite(scores)]))


def _stalled(leg_entropy, leg_distance, found_at, h0, n, tol) -> bool:
    if len(leg_entropy) <= n:
        return False
    drop = leg_entropy[-n - 1] - leg_entropy[-1]
    found_recently = bool(np.any(found_at > leg_distance[-n - 1]))
    return drop < tol * h0 and not found_recently
