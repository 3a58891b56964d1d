"""Sensor models learned from sweeps (paper §III-B).

Target-present runs put one object at a fixed known spot on a cluttered seafloor (natural
clutter at :data:`~litterlab.world.clutter.DEFAULT_DENSITY`, never on the target) and move the
UUV so that range and bearing to it are sampled widely: yaw rotations at a series of stand-off
distances along a forward-backward line, and circular orbits at several radii with the heading
offset from the target swept across the fan. The same motion is replayed in the empty scene:
the same floor and the same clutter with the target removed, so ``f_hat`` measures what rocks,
shell and sand make the detector say. At every pose the sensor frame is rendered and segmented
by the trained detector; the measurement is 1 if the target's centre projects inside the mask of
a detection that passes the rule (:data:`~litterlab.mapping.sensor_models.RULES`): under
``"paper"`` the target's class with class score >= 0.8, as the paper words it, under ``"litter"``
any instance with litter confidence >= 0.8. That is how the pipeline sets ``z_i`` for a voxel,
so the tables are the per-voxel ``P(z_i = 1 | m_i)`` that eq. (1) needs; counting a detection
anywhere in the frame (the paper's words read literally, and this module until the floors had
clutter) would charge a false alarm on a rock 20 m away to the target's bin. Both rules, and
every temperature of :data:`SWEEP_TEMPERATURES`, are scored from one rendering and one network
pass per frame.

``f_hat`` is read at the removed target's spot and at :data:`N_BACKGROUND` background points per
empty frame (:func:`background_points`): the target's spot alone is always bare sand, since
clutter keeps clear of litter, and would say nothing of the rocks.

Only poses with the target inside the sensor's view (its horizontal *and* vertical aperture, out
to its range) are kept, in both runs: the map only ever updates voxels in view, so a table is
``P(z | m, target in view)``; frames where the target sat below the vertical aperture would
otherwise count as misses and pull ``t_hat`` down near the sonar's blind zone.

Binned over the target's range and bearing from the sensor, the detection frequency gives
``t_hat`` (present runs) and ``f_hat`` (empty runs).

Bins with fewer than :data:`MIN_SAMPLES` samples, and bins where the target is not detected
significantly more often than the background (:func:`distinguishable`), carry no information
(``t_hat = f_hat``).
Frequencies are smoothed as ``(k + 1/2) / (n + 1)`` (the Jeffreys estimate): a bin that saw no
false alarm in 40 frames is not proof that false alarms are impossible.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._util import validate as v
from .._util.io import atomic_savez, read_npz
from .._util.paths import data_dir
from ..world.clutter import DEFAULT_DENSITY
from ..world.scene import Scene
from ..world.sensors import Pose, make_sensor
from .sensor_models import DEFAULT_RULE, DETECTION_THRESHOLD, RULES, SensorModel, check_rule, default_path

MIN_SAMPLES = 8
#: Table bins: range edges (m) and bearing edges (deg) per sensor.
BINS = {
    "sonar": (np.arange(0.0, 30.0 + 1e-9, 2.0), np.arange(-60.0, 60.0 + 1e-9, 15.0)),
    "camera": (np.arange(0.0, 8.0 + 1e-9, 0.5), np.arange(-40.0, 40.0 + 1e-9, 10.0)),
}


def table_extent(sensor: str) -> tuple[float, float]:
    """The largest range (m) and bearing (rad, either side) that ``sensor``'s table bins cover."""
    return float(BINS[sensor][0][-1]), math.radians(BINS[sensor][1][-1])


#: Horizontal stand-off distances (m) of the sweeps, per sensor.
STANDOFF = {"sonar": np.arange(1.0, 29.5, 1.0), "camera": np.arange(0.5, 8.01, 0.25)}
TARGET_XY = (0.0, 0.0)
DEPTH, FLOOR = -18.0, -21.0


@dataclass
class Sweep:
    """Recorded sweep samples: per frame the target's range and bearing from the sensor, whether
    a target was present, and whether it was detected under ``rule`` at ``temperature``
    (``detected``); ``detected_at[(rule, T)]`` holds every recorded rule and temperature."""

    sensor: str
    ranges: np.ndarray
    bearings: np.ndarray
    present: np.ndarray
    detected: np.ndarray
    seeds: list[int]
    temperature: float | None = None
    detected_at: dict = field(default_factory=dict)
    rule: str = DEFAULT_RULE

    def at(self, temperature: float | None = None, rule: str | None = None) -> Sweep:
        """The same sweep as measured at another temperature and/or rule (recorded ones only)."""
        rule = check_rule(self.rule if rule is None else rule)
        t = self.temperature if temperature is None else temperature
        temps = self.temperatures(rule)
        key = min(temps, key=lambda tt: abs(tt - t)) if temps and t is not None else None
        if key is None or t is None or abs(key - t) > 1e-9:
            raise ValueError(f"temperature {t} under rule {rule!r} was not recorded; have {temps}")
        return dataclasses.replace(self, detected=self.detected_at[rule, key], temperature=key, rule=rule)

    def temperatures(self, rule: str | None = None) -> list[float]:
        """The temperatures recorded under ``rule`` (default: the sweep's own)."""
        rule = check_rule(self.rule if rule is None else rule)
        return sorted(t for r, t in self.detected_at if r == rule)

    def save(self, path) -> Path:
        arrays = {
            "ranges": self.ranges,
            "bearings": self.bearings,
            "present": self.present,
            "detected": self.detected,
            "seeds": np.array(self.seeds),
            "sensor": np.array(self.sensor),
            "rule": np.array(self.rule),
            "temperature": np.array(np.nan if self.temperature is None else self.temperature),
        }
        for rule, t in sorted(self.detected_at):
            arrays[f"detected_{rule}_T{t:g}"] = self.detected_at[rule, t]
        return atomic_savez(Path(path), **arrays)

    @classmethod
    def load(cls, path) -> Sweep:
        z = read_npz(path, "sweep record", "run `litterlab calibrate`")
        try:
            t = float(z["temperature"])
            at = {}
            for k in z:
                if k.startswith("detected_") and "_T" in k:
                    rule, temp = k[len("detected_") :].rsplit("_T", 1)
                    at[check_rule(rule), float(temp)] = z[k]
            return cls(
                str(z["sensor"]),
                z["ranges"],
                z["bearings"],
                z["present"],
                z["detected"],
                [int(x) for x in z["seeds"]],
                None if np.isnan(t) else t,
                at,
                check_rule(str(z["rule"])),
            )
        except (KeyError, ValueError) as e:
            raise ValueError(f"{path} is not a valid sweep record: {e}") from None


def sweep_path(sensor: str) -> Path:
    return data_dir() / "results" / f"sweep_{sensor}.npz"


def sweep_poses(
    sensor: str, rng: np.random.Generator, n_yaw: int = 12, n_orbit: int = 16, stride: int = 1
) -> list[Pose]:
    """UUV poses of one sweep around a target at :data:`TARGET_XY`.

    * yaw rotations: at each stand-off distance along a line through the target (forward and
      backward translation), a full turn in ``n_yaw`` steps;
    * orbits: at each stand-off radius, ``n_orbit`` points around the target, heading offset from
      the target's direction by a bearing swept across the sensor's fan.

    ``stride`` keeps every stride-th stand-off distance (for quick checks).
    """
    tx, ty = TARGET_XY
    half_fan = math.radians(64 if sensor == "sonar" else 42)
    line = rng.uniform(0, 2 * math.pi)
    poses = []
    for d in STANDOFF[sensor][::stride]:
        for k in range(n_yaw):  # yaw rotation at this point of the line
            x, y = tx - d * math.cos(line), ty - d * math.sin(line)
            poses.append(Pose(x, y, DEPTH, line + 2 * math.pi * (k + rng.uniform()) / n_yaw))
        for k in range(n_orbit):  # orbit at radius d
            a = 2 * math.pi * (k + rng.uniform()) / n_orbit
            x, y = tx + d * math.cos(a), ty + d * math.sin(a)
            to_target = a + math.pi
            offset = half_fan * (2 * (k + 0.5) / n_orbit - 1)
            poses.append(Pose(x, y, DEPTH, to_target - offset))
    return poses


#: Temperatures at which every sweep frame is also scored (the frames are rendered and the
#: network run once; only eq. (3) is re-applied), for the notebook on what T does to the tables.
SWEEP_TEMPERATURES = (1.0, 2.0, 3.0, 5.0)


def run_sweeps(
    sensor: str,
    seeds=(0, 1, 2, 3),
    detector=None,
    progress: bool = True,
    stride: int = 1,
    clutter_density: float = DEFAULT_DENSITY,
) -> Sweep:
    """Target-present and empty sweeps for both classes, one per seed and class, on floors with
    natural clutter at ``clutter_density`` (items per m²; 0 for a bare floor)."""
    from ..detect import instances_from_logits, load_detector
    from ..episode.measurement import kept_mask, mask_measurements
    from ..sim import render_camera, render_sonar

    if sensor not in ("camera", "sonar"):
        raise ValueError(f"sensor must be 'camera' or 'sonar', got {sensor!r}")
    clutter_density = v.finite("clutter_density", clutter_density, 0.0, 0.5)
    det = detector or load_detector(sensor)
    s = make_sensor(sensor)
    render = render_camera if sensor == "camera" else render_sonar
    jobs = []
    for seed in seeds:
        for klass in ("cube", "sphere"):
            rng = np.random.default_rng([v.positive_int("seed", seed, 0, 2**32 - 1), 0 if klass == "cube" else 1])
            floor: dict = {"z": FLOOR, "relief": float(rng.uniform(0.0, 0.3)), "seed": int(rng.integers(2**31))}
            clutter_seed = int(rng.integers(2**31))
            if clutter_density > 0:
                floor["clutter"] = {"density": clutter_density, "seed": clutter_seed}
            present = Scene.from_dict(
                {
                    "bounds": [[-34, 34], [-34, 34]],
                    "depth": DEPTH,
                    "seafloor": floor,
                    "objects": [{"class": klass, "center": list(TARGET_XY), "size": float(rng.uniform(0.4, 0.6))}],
                }
            )
            empty = dataclasses.replace(present, objects=[])  # same floor, same clutter, no target
            for pose in sweep_poses(sensor, rng, stride=stride):
                frame_seed = int(rng.integers(2**31))
                jobs.append((present, empty, klass, pose, frame_seed))
    it = jobs
    if progress:
        from tqdm.auto import tqdm

        it = tqdm(jobs, desc=f"sweeps {sensor}", unit="pose", file=sys.stderr)
    r_max, b_max = table_extent(sensor)
    temps = tuple(sorted({*SWEEP_TEMPERATURES, det.temperature}))
    keys = [(rule, t) for rule in RULES for t in temps]
    rows, hits = [], []
    for present, empty, klass, pose, frame_seed in it:
        target = present.object_centers()
        r, th = s.range_bearing(pose, target)
        if r[0] > r_max or abs(th[0]) > b_max or not s.in_view(pose, target)[0]:
            continue  # outside the tables or outside the view: such a frame informs no voxel there
        for scene, is_present in ((present, True), (empty, False)):
            logits = det.logits(render(scene, pose, seed=frame_seed).image)[0]
            inst = {t: instances_from_logits(logits, t) for t in temps}
            # Where z is read: the target's centre; in the empty run also background points.
            points = target if is_present else np.vstack([target, background_points(s, empty, pose, frame_seed)])
            pr, pth = s.range_bearing(pose, points)
            z = [mask_measurements(s, pose, points, kept_mask(inst[t], rule, klass)) for rule, t in keys]
            hits.append(np.column_stack(z))
            rows.append(np.column_stack([pr, pth, np.full(len(points), is_present)]))
    a = np.concatenate(rows).astype(float).reshape(-1, 3) if rows else np.zeros((0, 3))
    h = np.concatenate(hits).reshape(-1, len(keys)) if hits else np.zeros((0, len(keys)), bool)
    at = {key: h[:, k] for k, key in enumerate(keys)}
    t0 = det.temperature
    return Sweep(sensor, a[:, 0], a[:, 1], a[:, 2].astype(bool), at[DEFAULT_RULE, t0], list(seeds), t0, at)


#: Background points at which each empty frame's ``z`` is also read (besides the removed target's
#: spot), uniform over the tables' range and bearing, so ``f_hat`` measures every kind of
#: background in proportion: bare sand, shell patches and the rocks that fool the detector.
N_BACKGROUND = 48


def background_points(sensor, scene: Scene, pose: Pose, seed: int, n: int = N_BACKGROUND) -> np.ndarray:
    """Up to ``n`` points at object-centre height (0.25 m) above the floor, spread uniformly in
    range and bearing over the tables' domain, that lie inside the sensor's view from ``pose``."""
    rng = np.random.default_rng([seed, 7])
    r_max, b_max = table_extent(sensor.name)
    r = rng.uniform(0.0, r_max, n)
    b = pose.yaw + rng.uniform(-b_max, b_max, n)
    x, y = pose.x + r * np.cos(b), pose.y + r * np.sin(b)
    pts = np.column_stack([x, y, scene.height(x, y) + 0.25])
    return pts[sensor.in_view(pose, pts)]


def tables_from_sweep(sweep: Sweep, temperature: float | None = None) -> SensorModel:
    """Bin a sweep (as measured under its ``rule``) into a calibrated :class:`SensorModel`."""
    r_edges, b_deg = BINS[sweep.sensor]
    b_edges = np.radians(b_deg)
    k_tp, n_tp = bin_counts(
        sweep.ranges[sweep.present], sweep.bearings[sweep.present], sweep.detected[sweep.present], r_edges, b_edges
    )
    k_fp, n_fp = bin_counts(
        sweep.ranges[~sweep.present], sweep.bearings[~sweep.present], sweep.detected[~sweep.present], r_edges, b_edges
    )
    tp, fp = estimate(k_tp, n_tp), estimate(k_fp, n_fp)
    # No information where either table is too thin, outside the sensor's own field of view, or
    # where the counts cannot tell the target from the background (below).
    s = make_sensor(sweep.sensor)
    rc = (r_edges[:-1] + r_edges[1:]) / 2
    bc = (b_edges[:-1] + b_edges[1:]) / 2
    outside = (rc[:, None] > s.max_range) | (np.abs(bc)[None, :] > s.hfov / 2)
    thin = (n_tp < MIN_SAMPLES) | (n_fp < MIN_SAMPLES) | outside
    tp = np.where(thin | ~distinguishable(k_tp, n_tp, k_fp, n_fp), fp, tp)
    meta = {
        "seeds": sweep.seeds,
        "threshold": DETECTION_THRESHOLD,
        "rule": sweep.rule,
        "conditioned_on": "target inside the sensor's view",
        "min_samples": MIN_SAMPLES,
        "significance": SIGNIFICANCE,
        "estimate": "(k + 1/2) / (n + 1)",
        "temperature": temperature,
        "n_frames": int(sweep.present.size),
        "command": f"litterlab calibrate --sensor {sweep.sensor}",
    }
    return SensorModel(
        sweep.sensor, r_edges, b_edges, tp, fp, counts_tp=n_tp, counts_fp=n_fp, source="calibrated", meta=meta
    )


#: One-sided significance level at which a bin's target-present detection frequency must exceed
#: its background one to carry information.
SIGNIFICANCE = 0.01


def distinguishable(k_tp, n_tp, k_fp, n_fp, level: float = SIGNIFICANCE) -> np.ndarray:
    """Per bin: is the target detected more often than the background, by a one-sided Fisher
    exact test at ``level``? Where it is not, the bin carries no information (``t_hat = f_hat``).

    Without this, smoothing alone would invent information: a detector that never fires gives
    ``(0 + 1/2) / (30 + 1) = 0.016`` over 30 target frames and ``0.0004`` over 1400 background
    samples, a 40-fold likelihood ratio from the prior's weight, not from the data.
    """
    from scipy.stats import fisher_exact

    k_tp, n_tp, k_fp, n_fp = (np.asarray(a, dtype=np.int64) for a in (k_tp, n_tp, k_fp, n_fp))
    out = np.zeros(k_tp.shape, dtype=bool)
    for idx in zip(*np.nonzero((n_tp > 0) & (n_fp > 0)), strict=True):
        a, n, b, m = int(k_tp[idx]), int(n_tp[idx]), int(k_fp[idx]), int(n_fp[idx])
        if a * m <= b * n:
            continue  # not even more frequent
        out[idx] = fisher_exact([[a, n - a], [b, m - b]], alternative="greater").pvalue < level
    return out


def bin_counts(r, th, hit, r_edges, b_edges) -> tuple[np.ndarray, np.ndarray]:
    """Detections and samples per (range, bearing) bin."""
    n, _, _ = np.histogram2d(r, th, bins=(r_edges, b_edges))
    k, _, _ = np.histogram2d(r[hit], th[hit], bins=(r_edges, b_edges))
    return k.astype(np.int64), n.astype(np.int64)


def estimate(k: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Jeffreys estimate of a detection frequency, 0.5 where there are no samples."""
    return (k + 0.5) / (n + 1.0)


def tables_at(sensor: str, temperature: float, rule: str = DEFAULT_RULE) -> SensorModel:
    """``sensor``'s tables rebuilt from its shipped sweep record as measured at another of the
    recorded temperatures (:data:`SWEEP_TEMPERATURES` and the detector's own) under ``rule``:
    what the sensor would report with a cooler or hotter detector, without rendering anything."""
    return tables_from_sweep(Sweep.load(sweep_path(sensor)).at(temperature, rule), temperature)


def calibrate(
    sensor: str, seeds=(0, 1, 2, 3), progress: bool = True, save: bool = True, stride: int = 1
) -> dict[str, SensorModel]:
    """Sweeps and the tables under every detection rule, ``{rule: SensorModel}``; with ``save``,
    the sweep record and ``data/sensor_models/SENSOR[_RULE].npz``
    (:func:`~litterlab.mapping.sensor_models.default_path`)."""
    from ..detect import load_detector

    det = load_detector(sensor)
    sweep = run_sweeps(sensor, seeds, det, progress, stride=stride)
    models = {rule: tables_from_sweep(sweep.at(rule=rule), det.temperature) for rule in RULES}
    if save:
        sweep.save(sweep_path(sensor))
        for rule, model in models.items():
            model.save(default_path(sensor, rule))
    return models
