"""The episode loop: plan a waypoint, fly there sampling each sensor at its own rate, update the
map after every sample, and record when each object is first found.

Motion (ours; the paper leaves it to MARUS): the UUV translates at a constant 0.7 m/s along
the straight line to the waypoint while yawing towards the waypoint's yaw at a bounded rate;
a turn that outlasts the translation finishes in place. Sensors keep sampling while turning.
"Distance" is distance translated. Time runs on a 60 Hz clock so that the 20 Hz sonar and the
15 Hz camera fire on exact ticks; when both fire on one tick the sonar updates first and its
posterior is the camera's prior (paper §III-C).

Measurement modes:

* ``"model"``: a voxel in view gets ``z ~ Bernoulli(t_hat)`` if its centre lies inside a true
  object, else ``z ~ Bernoulli(f_hat)``, at that voxel's range and bearing.
* ``"pipeline"``: the paper's loop: render the frame with the simulator, segment it with the
  trained detector, and set ``z_i = 1`` for voxels whose centres project inside a kept mask
  (:class:`_PipelineMeasurement`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from . import _validate as v
from .fov import LatticeView
from .planners import Planner
from .scene import Scene
from .sensor_models import DETECTION_THRESHOLD, SensorModel
from .sensors import Pose, Sensor, make_sensor
from .voxelmap import VoxelMap

SPEED = 0.7  # m/s, the paper's nominal velocity
YAW_RATE = math.radians(30)  # rad/s, ours
CLOCK_HZ = 60
START = (5.0, 0.0, 0.0)  # x, y, yaw: DESIGN.md's start for every strategy
MEASUREMENTS = ("model", "pipeline")
END_REASONS = ("all_found", "max_distance", "plan_complete", "no_gain", "stalled", "max_legs")


@dataclass
class EpisodeResult:
    """What an episode did. ``found_at[j]`` is the distance (m) at which object ``j`` was first
    found, NaN if never; ``path`` is (K, 3) ``x, y, yaw`` at every sensor sample."""

    found_at: np.ndarray
    path: np.ndarray
    distance: float
    end_reason: str
    waypoints: np.ndarray
    planner: dict
    sensors: tuple[str, ...]
    measurement: str
    seed: int
    n_samples: dict
    wall_time_s: float
    leg_distance: np.ndarray = field(default_factory=lambda: np.zeros(0))
    leg_entropy: np.ndarray = field(default_factory=lambda: np.zeros(0))
    final_map: VoxelMap | None = None
    snapshots: list = field(default_factory=list)
    timing: dict = field(default_factory=dict)  # pipeline mode: seconds in render/segment/project/update

    @property
    def n_objects(self) -> int:
        return int(self.found_at.size)

    @property
    def n_found(self) -> int:
        return int(np.isfinite(self.found_at).sum())

    @property
    def distance_all_found(self) -> float:
        """Distance at which the last object was found; NaN unless all were."""
        if self.n_objects == 0 or self.n_found < self.n_objects:
            return math.nan
        return float(np.max(self.found_at))

    def found_curve(self) -> tuple[np.ndarray, np.ndarray]:
        """Step curve ``(distance, objects found)`` from 0 to the episode's end."""
        f = np.sort(self.found_at[np.isfinite(self.found_at)])
        d = np.concatenate([[0.0], np.repeat(f, 2), [self.distance]])
        n = np.concatenate([[0], np.repeat(np.arange(len(f) + 1), 2)[1:]])
        return d, n

    def to_dict(self) -> dict:
        """The CLI's JSON (DESIGN.md) plus a few diagnostics."""

        def num(x):
            return None if not math.isfinite(x) else round(float(x), 3)

        return {
            "found_at": [num(x) for x in self.found_at],
            "n_found": self.n_found,
            "n_objects": self.n_objects,
            "distance_all_found": num(self.distance_all_found),
            "distance": round(float(self.distance), 3),
            "end_reason": self.end_reason,
            "planner": self.planner,
            "sensors": list(self.sensors),
            "measurement": self.measurement,
            "seed": self.seed,
            "n_waypoints": len(self.waypoints),
            "n_samples": self.n_samples,
            "wall_time_s": round(self.wall_time_s, 3),
        }

    def to_record(self, path: bool = False) -> dict:
        """Plain-data record for caches; with ``path``, the trajectory too (rounded to 1 mm)."""
        rec = {
            **self.to_dict(),
            "found_at": [None if not math.isfinite(x) else float(x) for x in self.found_at],
            "distance": float(self.distance),
        }
        if path:
            rec["path"] = np.round(self.path, 3).tolist()
            rec["waypoints"] = np.round(self.waypoints, 3).tolist()
        return rec

    @classmethod
    def from_record(cls, rec: dict) -> EpisodeResult:
        """Inverse of :meth:`to_record` (without the map)."""
        return cls(
            found_at=np.array([np.nan if x is None else x for x in rec["found_at"]], dtype=float),
            path=np.array(rec.get("path", []), dtype=float).reshape(-1, 3),
            distance=float(rec["distance"]),
            end_reason=rec["end_reason"],
            waypoints=np.array(rec.get("waypoints", []), dtype=float).reshape(-1, 3),
            planner=rec["planner"],
            sensors=tuple(rec["sensors"]),
            measurement=rec["measurement"],
            seed=int(rec["seed"]),
            n_samples=rec["n_samples"],
            wall_time_s=float(rec["wall_time_s"]),
        )


class _Measurement:
    """What both measurement modes share: the voxels a sensor sample can inform, and eq. (1)."""

    def __init__(self, sensor: Sensor, model: SensorModel, view: LatticeView, vmap: VoxelMap):
        self.sensor, self.model, self.view, self.vmap = sensor, model, view, vmap
        # Beyond this range every bin has t_hat == f_hat: eq. (1) would add exactly zero.
        self.reach = min(sensor.max_range, model.reach(threshold=0.0))
        self.no_info = model.flat_tp.size - 1

    def in_view(self, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """Voxels in view from ``pose`` whose table bin carries information, and those bins."""
        idx, bins = self.view.query(self.sensor, pose, self.reach, self.model)
        keep = bins != self.no_info
        return idx[keep], bins[keep]

    def update(self, idx: np.ndarray, bins: np.ndarray, z: np.ndarray) -> None:
        """Eq. (1) with the tables at each voxel's bin: add log(P(z | m=1) / P(z | m=0))."""
        self.vmap.add_logodds(idx, self.model.log_ratio[bins + self.model.n_flat * z])


class _ModelMeasurement(_Measurement):
    """Model mode: ``z ~ Bernoulli(t_hat)`` inside true objects, ``Bernoulli(f_hat)`` elsewhere."""

    def __call__(self, pose: Pose, rng: np.random.Generator) -> int:
        idx, bins = self.in_view(pose)
        p = self.model.p_detect[bins + self.model.n_flat * self.vmap.occupied[idx]]
        self.update(idx, bins, rng.random(idx.size, dtype=np.float32) < p)
        return idx.size


class _PipelineMeasurement(_Measurement):
    """The paper's loop for one sensor: render the frame at the sensor's pose, segment it, keep
    instances with confidence >= 0.8, and for each voxel in view set ``z = 1`` iff its centre
    projects inside a kept mask (camera: its pixel; sonar: its range/bearing cell); then eq. (1)
    with the sensor's tables at the voxel's range and bearing."""

    def __init__(
        self,
        sensor: Sensor,
        model: SensorModel,
        view: LatticeView,
        vmap: VoxelMap,
        scene: Scene,
        detector,
        timing: dict,
    ):
        from . import sim

        super().__init__(sensor, model, view, vmap)
        self.scene, self.detector, self.timing = scene, detector, timing
        self.render = sim.render_camera if sensor.name == "camera" else sim.render_sonar
        self.centers = vmap.centers
        for k in ("render", "segment", "project", "update"):
            timing.setdefault(k, 0.0)

    def __call__(self, pose: Pose, rng: np.random.Generator) -> int:
        tick = time.perf_counter
        t0 = tick()
        kw = {"camera": self.sensor} if self.sensor.name == "camera" else {"sonar": self.sensor}
        frame = self.render(self.scene, pose, seed=int(rng.integers(2**31)), **kw)
        t1 = tick()
        kept = [i.mask for i in self.detector(frame.image) if i.litter >= DETECTION_THRESHOLD]
        t2 = tick()
        idx, bins = self.in_view(pose)
        z = np.zeros(idx.size, dtype=bool)
        if kept:
            z = _mask_lookup(self.sensor, pose, self.centers[idx], np.logical_or.reduce(kept))
        t3 = tick()
        self.update(idx, bins, z)
        t4 = tick()
        for k, dt in (("render", t1 - t0), ("segment", t2 - t1), ("project", t3 - t2), ("update", t4 - t3)):
            self.timing[k] += dt
        return idx.size


def _mask_lookup(sensor: Sensor, pose: Pose, points: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Does each point project inside ``mask`` (camera pixel or sonar range/bearing cell)?"""
    if sensor.name == "camera":
        u, v = sensor.project(pose, points)
        i = np.floor(np.nan_to_num(v, nan=-1.0)).astype(np.int64)
        j = np.floor(np.nan_to_num(u, nan=-1.0)).astype(np.int64)
    else:
        i, j = sensor.project(pose, points)
    h, w = mask.shape
    ok = (i >= 0) & (i < h) & (j >= 0) & (j < w)
    out = np.zeros(points.shape[0], dtype=bool)
    out[ok] = mask[i[ok], j[ok]]
    return out


def run_episode(
    scene: Scene,
    planner: Planner,
    sensors=("camera", "sonar"),
    measurement: str = "model",
    seed: int = 0,
    max_distance: float = 300.0,
    models: dict | None = None,
    found_threshold: float = 0.95,
    start=START,
    max_legs: int = 400,
    stall_legs: int = 8,
    stall_tol: float = 0.002,
    keep_map: bool = True,
    snapshot_every: int = 0,
    detectors: dict | None = None,
) -> EpisodeResult:
    """Run one search episode.

    Parameters
    ----------
    scene : Scene
    planner : Planner
        :class:`ActivePlanner`, :class:`Lawnmower`, or anything with the same protocol.
    sensors : sequence of {"camera", "sonar"}
        The sensors used (their paper geometry).
    measurement : {"model", "pipeline"}
        How measurements ``z_i`` are made (module docstring).
    seed : int
        Seeds every random draw: same seed, same episode.
    max_distance : float
        Stop after translating this far (m).
    models : dict, optional
        ``{sensor: SensorModel}``; default ``SensorModel.load(sensor)``.
    found_threshold : float
        An object is found once a voxel inside it has ``b >`` this (the paper's ``b_hi``, 0.95).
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
    """
    t_wall = time.perf_counter()
    if measurement not in MEASUREMENTS:
        raise ValueError(f"measurement must be one of {MEASUREMENTS}, got {measurement!r}")
    names = _sensor_names(sensors)
    seed = v.positive_int("seed", seed, 0, 2**63 - 1)
    max_distance = v.finite("max_distance", max_distance, 0.0, 1e6)
    max_legs = v.positive_int("max_legs", max_legs, 1, 10**6)
    if not isinstance(planner, Planner):
        raise ValueError(f"planner must be an ActivePlanner, Lawnmower or other Planner, got {type(planner).__name__}")
    sensor_objs = {n: make_sensor(n) for n in names}
    models = {n: (models or {}).get(n) or SensorModel.load(n) for n in names}
    sx, sy, syaw = (v.finite(f"start[{i}]", c) for i, c in enumerate(start))
    pose = Pose(sx, sy, scene.depth, syaw)

    vmap = VoxelMap.from_scene(scene)
    view = LatticeView(vmap)
    timing: dict[str, float] = {}
    if measurement == "model":
        measure = {n: _ModelMeasurement(sensor_objs[n], models[n], view, vmap) for n in names}
    else:
        from .detect import load_detector

        measure = {
            n: _PipelineMeasurement(
                sensor_objs[n], models[n], view, vmap, scene, (detectors or {}).get(n) or load_detector(n), timing
            )
            for n in names
        }
    # Sonar first in every cycle (paper §III-C).
    order = [n for n in ("sonar", "camera") if n in names]
    period = {n: _ticks(sensor_objs[n].rate) for n in order}
    rng = np.random.default_rng(seed)
    planner.reset(scene, vmap, sensor_objs, models)

    obj_idx = np.concatenate(vmap.object_voxels) if vmap.object_voxels else np.zeros(0, dtype=np.int64)
    obj_start = np.cumsum([0] + [len(ix) for ix in vmap.object_voxels[:-1]]) if vmap.object_voxels else []
    l_found = math.log(found_threshold / (1 - found_threshold))
    found_at = np.full(len(scene.objects), np.nan)
    n_samples = dict.fromkeys(order, 0)
    path: list[tuple[float, float, float]] = []
    waypoints: list[tuple[float, float, float]] = []
    leg_distance, leg_entropy, snapshots = [], [], []
    tick, distance = 0, 0.0

    def sense(p: Pose, tick: int, dist: float) -> None:
        fired = False
        for n in order:
            if tick % period[n] == 0:
                measure[n](p, rng)
                n_samples[n] += 1
                fired = True
        if fired:
            path.append((p.x, p.y, p.yaw))
            if obj_idx.size:
                newly = np.isnan(found_at) & (np.maximum.reduceat(vmap.logodds[obj_idx], obj_start) > l_found)
                found_at[newly] = dist

    def all_found() -> bool:
        # Evaluation's stopping rule (ground truth); a scene without litter is searched to the end.
        return found_at.size > 0 and bool(np.isfinite(found_at).all())

    sense(pose, tick, distance)
    h0 = float(vmap.entropy().sum())
    end = "all_found" if all_found() else None
    while end is None:
        if len(waypoints) >= max_legs:
            end = "max_legs"
            break
        wp = planner.next_waypoint(vmap, pose)
        if wp is None:
            end = "no_gain" if planner.name == "active" else "plan_complete"
            break
        waypoints.append((wp.x, wp.y, wp.yaw))
        pose, tick, distance, end = _fly(pose, wp, tick, distance, max_distance, sense, all_found)
        leg_distance.append(distance)
        leg_entropy.append(float(vmap.entropy().sum()))
        if snapshot_every and len(waypoints) % snapshot_every == 0:
            snapshots.append(vmap.b.astype(np.float32))
        if end is None and _stalled(leg_entropy, leg_distance, found_at, h0, stall_legs, stall_tol):
            end = "stalled"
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
    )


def _leg(pose: Pose, wp: Pose) -> list[tuple[float, float, float, float, float]]:
    """Motion primitives of one leg as ``(duration, x0, y0, yaw0, kind)`` pieces: turn in place
    to face the waypoint, go straight, turn to the waypoint's yaw (turns the short way round)."""
    length = math.hypot(wp.x - pose.x, wp.y - pose.y)
    pieces = []
    yaw = pose.yaw
    if length > 1e-9:
        heading = math.atan2(wp.y - pose.y, wp.x - pose.x)
        pieces.append(("turn", yaw, _wrap(heading - yaw)))
        pieces.append(("go", heading, length))
        yaw = yaw + _wrap(heading - yaw)
    pieces.append(("turn", yaw, _wrap(wp.yaw - yaw)))
    return [p for p in pieces if abs(p[2]) > 1e-12]


def _fly(pose: Pose, wp: Pose, tick: int, distance: float, max_distance: float, sense, all_found):
    """Move from ``pose`` to ``wp`` (see :func:`_leg`), sensing on every clock tick.

    Returns ``(pose, tick, distance, end_reason or None)``.
    """
    x, y, yaw, dist = pose.x, pose.y, pose.yaw, distance
    t_clock = 0.0  # time already spent in this leg, on the clock grid
    for kind, a, amount in _leg(pose, wp):
        duration = abs(amount) / (YAW_RATE if kind == "turn" else SPEED)
        k_end = math.ceil((t_clock + duration) * CLOCK_HZ - 1e-9)
        t0 = t_clock
        for k in range(math.floor(t_clock * CLOCK_HZ + 1e-9) + 1, k_end + 1):
            tau = min(k / CLOCK_HZ - t0, duration)
            if kind == "turn":
                p = Pose(x, y, pose.z, a + math.copysign(YAW_RATE * tau, amount))
                d = dist
            else:
                s = SPEED * tau
                d = dist + s
                if d > max_distance:
                    s = max_distance - dist
                    p = Pose(x + math.cos(a) * s, y + math.sin(a) * s, pose.z, a)
                    return p, tick + k, max_distance, "max_distance"
                p = Pose(x + math.cos(a) * s, y + math.sin(a) * s, pose.z, a)
            sense(p, tick + k, d)
            if all_found():
                return p, tick + k, d, "all_found"
        t_clock = k_end / CLOCK_HZ  # the next piece starts on the clock grid
        if kind == "turn":
            yaw = a + amount
        else:
            x, y, dist = x + math.cos(a) * amount, y + math.sin(a) * amount, dist + amount
    end = Pose(wp.x, wp.y, wp.z, yaw)
    return end, tick + max(1, math.ceil(t_clock * CLOCK_HZ - 1e-9)), dist, None


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _stalled(leg_entropy, leg_distance, found_at, h0, n, tol) -> bool:
    if len(leg_entropy) <= n:
        return False
    drop = leg_entropy[-n - 1] - leg_entropy[-1]
    found_recently = bool(np.any(found_at > leg_distance[-n - 1]))
    return drop < tol * h0 and not found_recently


def _ticks(rate: float) -> int:
    k = CLOCK_HZ / rate
    if abs(k - round(k)) > 1e-9:
        raise ValueError(f"sensor rate {rate:g} Hz must divide the {CLOCK_HZ} Hz episode clock")
    return round(k)


def _sensor_names(sensors) -> list[str]:
    if isinstance(sensors, str):
        sensors = [s for s in sensors.split(",") if s]
    names = list(dict.fromkeys(sensors))
    if not names:
        raise ValueError("sensors must name at least one of 'camera', 'sonar'")
    for n in names:
        if n not in ("camera", "sonar"):
            raise ValueError(f"sensors must be 'camera' and/or 'sonar', got {n!r}")
    return names
