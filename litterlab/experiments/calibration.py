"""The paper's §III-B calibration sweeps, the experiment behind ``litterlab calibrate``: sensor
models learned from sweeps.

Sweeps run in a world (:mod:`litterlab.world.worlds`): its detector, water and echo chain, and
its floor — bare in the paper's world, with natural clutter at
:data:`~litterlab.world.clutter.DEFAULT_DENSITY` (never on the target) on the seabed.
Target-present runs put one object at a fixed known spot and move the UUV so that range and
bearing to it are sampled widely: yaw rotations at a series of stand-off distances along a
forward-backward line, and circular orbits at several radii with the heading offset from the
target swept across the fan. The same motion is replayed in the empty scene: the same floor and
the same clutter with the target removed, so ``f_hat`` measures what rocks, shell and sand make
the detector say. At every pose the sensor frame is rendered and segmented by the world's
detector. A target-present frame counts as a detection when a kept instance (one that passes
the rule, :data:`~litterlab.detect.rules.RULES`: under ``"paper"`` the target's class with class
score >= 0.8, as the paper words it, under ``"litter"`` any instance with litter confidence >=
0.8) overlaps the target's ground-truth pixels or cells: a sphere's sonar echo comes from its
front surface, ahead of its centre, and a test at the centre cell alone would miss it from
16 m on. In the empty frames ``z`` is read where the pipeline reads it for a voxel (its centre
inside a kept mask), so ``f_hat`` is the per-voxel false-alarm rate eq. (1) needs; counting a
detection anywhere in the frame would charge a false alarm on a rock 20 m away to the target's
bin. Both rules, and every temperature of :data:`SWEEP_TEMPERATURES`, are scored from one
rendering and one network pass per frame.

``f_hat`` is read at the removed target's spot and at :data:`N_BACKGROUND` background points per
empty frame (:func:`background_points`): the target's spot alone is always bare sand, since
clutter keeps clear of litter, and would say nothing of the rocks.

Only poses with the target inside the sensor's view (its horizontal *and* vertical aperture, out
to its range) are kept, in both runs: the map only ever updates voxels in view, so a table is
``P(z | m, target in view)``; frames where the target sat below the vertical aperture would
otherwise count as misses and pull ``t_hat`` down near the sonar's blind zone.

The frames become tables in :mod:`litterlab.mapping.calibrate` (:func:`tables_from_sweep`).
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

from .._util import validate as v
from .._util.io import atomic_write_text, ensure_folder
from ..detect.rules import FIXED_RULES, RULES, kept_mask, recorded_rule
from ..detect.thresholds import choose_threshold, confidence_image, threshold_at, threshold_path
from ..mapping.calibrate import SWEEP_TEMPERATURES, Sweep, sweep_path, table_extent, tables_from_sweep
from ..mapping.observe import mask_lookup, mask_measurements
from ..mapping.sensor_models import SensorModel, default_path, tables_file
from ..world import worlds
from ..world.clutter import DEFAULT_DENSITY
from ..world.scene import N_COLOURS, Scene
from ..world.sensors import Pose, check_sensor, make_sensor
from ..world.worlds import DEFAULT_WORLD, World

#: Horizontal stand-off distances (m) of the sweeps, per sensor.
STANDOFF = {"sonar": np.arange(1.0, 29.5, 1.0), "camera": np.arange(0.5, 8.01, 0.25)}
TARGET_XY = (0.0, 0.0)
#: The sweeps' seeds behind the shipped tables: one target-present and one empty sweep each.
CALIBRATION_SEEDS = (0, 1, 2, 3)
DEPTH, FLOOR = -18.0, -21.0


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


#: How a sweep paints its target (what the camera sees of it; the sonar's echo has no colour):
#: ``"index"`` as the simulator picks object 0's colour, the first of its class (the shipped
#: sweeps), or ``"cycle"``, the k-th seed's target in its class's colour k mod
#: :data:`~litterlab.world.scene.N_COLOURS`, so four seeds sweep every colour once (a what-if,
#: README "Why a search sees its objects less often than the tables say"); an int paints every
#: target in that colour.
PAINTS = ("index", "cycle")


def check_paint(paint: object) -> str | int:
    """``paint`` if it names a way to paint a sweep's target (:data:`PAINTS`, or a colour index),
    else one clear ``ValueError``."""
    if isinstance(paint, str) and paint in PAINTS:
        return paint
    if isinstance(paint, str) and paint.isdigit():
        paint = int(paint)
    if isinstance(paint, int) and not isinstance(paint, bool) and 0 <= paint < N_COLOURS:
        return paint
    raise ValueError(f"paint must be one of {PAINTS} or a colour index 0-{N_COLOURS - 1}, got {paint!r}")


def target_colour(paint: str | int, k: int) -> int | None:
    """The colour of the ``k``-th seed's target under ``paint`` (None: the simulator's pick)."""
    if paint == "index":
        return None
    return k % N_COLOURS if paint == "cycle" else int(paint)


def run_sweeps(
    sensor: str,
    seeds=CALIBRATION_SEEDS,
    detector=None,
    progress: bool = True,
    stride: int = 1,
    clutter_density: float | None = None,
    world: str | World = DEFAULT_WORLD,
    paint: str | int = "index",
) -> Sweep:
    """Target-present and empty sweeps for both classes, one per seed and class, in ``world``
    (its detector, water and echo chain), on floors with natural clutter at ``clutter_density``
    (items per m²; default the world's: none in the paper's, the default density on the seabed),
    the target painted as ``paint`` says (:data:`PAINTS`).

    A target-present frame is a hit when a kept instance overlaps the target's ground-truth
    pixels or cells (a sphere's sonar echo lies ahead of its centre); an empty frame's ``z`` is
    read, as the pipeline reads it, at the removed target's spot and at background points."""
    from ..detect import load_detector
    from ..sim import render_camera, render_sonar

    check_sensor(sensor)
    paint = check_paint(paint)
    wld = worlds.get(world)
    if clutter_density is None:
        clutter_density = DEFAULT_DENSITY if wld.clutter else 0.0
    clutter_density = v.finite("clutter_density", clutter_density, 0.0, 0.5)
    det = detector or load_detector(sensor, world=wld)
    s = make_sensor(sensor)
    render = render_camera if sensor == "camera" else render_sonar
    jobs = []
    for k, seed in enumerate(seeds):
        colour = target_colour(paint, k)
        paint_as: dict = {} if colour is None else {"colour": colour}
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
                    "objects": [
                        {"class": klass, "center": list(TARGET_XY), "size": float(rng.uniform(0.4, 0.6)), **paint_as}
                    ],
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
    keys = [(rule, t) for rule in FIXED_RULES for t in temps]
    rows, hits, confs = [], [], []
    for present, empty, klass, pose, frame_seed in it:
        target = present.object_centers()
        r, th = s.range_bearing(pose, target)
        if r[0] > r_max or abs(th[0]) > b_max or not s.in_view(pose, target)[0]:
            continue  # outside the tables or outside the view: such a frame informs no voxel there
        for scene, is_present in ((present, True), (empty, False)):
            frame = render(scene, pose, seed=frame_seed, world=wld)
            logits = det.logits(frame.image)[0]
            inst = {t: det.instances(logits, t) for t in temps}
            # The validated rule's reading, at every T: the largest litter confidence covering a cell.
            cimg = {t: confidence_image(inst[t], frame.instance.shape) for t in temps}
            if is_present:  # a hit: a kept instance overlaps the target's ground truth
                points, truth = target, frame.instance == 0
                z = [np.array([_overlaps(kept_mask(inst[t], rule, klass), truth)]) for rule, t in keys]
                c = [np.array([cimg[t][truth].max() if truth.any() else 0.0]) for t in temps]
            else:  # z where the pipeline reads it: the removed target's spot and background points
                points = np.vstack([target, background_points(s, empty, pose, frame_seed)])
                z = [mask_measurements(s, pose, points, kept_mask(inst[t], rule, klass)) for rule, t in keys]
                c = [mask_lookup(s, pose, points, cimg[t]) for t in temps]
            pr, pth = s.range_bearing(pose, points)
            hits.append(np.column_stack(z))
            confs.append(np.column_stack(c).astype(np.float32))
            rows.append(np.column_stack([pr, pth, np.full(len(points), is_present)]))
    a = np.concatenate(rows).astype(float).reshape(-1, 3) if rows else np.zeros((0, 3))
    h = np.concatenate(hits).reshape(-1, len(keys)) if hits else np.zeros((0, len(keys)), bool)
    cc = np.concatenate(confs).reshape(-1, len(temps)) if confs else np.zeros((0, len(temps)), np.float32)
    at = {key: h[:, k] for k, key in enumerate(keys)}
    conf = {t: cc[:, k] for k, t in enumerate(temps)}
    t0 = det.temperature
    own = recorded_rule(wld.rule)  # the validated rule is recorded as confidences, not detections
    return Sweep(sensor, a[:, 0], a[:, 1], a[:, 2].astype(bool), at[own, t0], list(seeds), t0, at, own, conf)


def _overlaps(mask: np.ndarray | None, truth: np.ndarray) -> bool:
    """Does a kept mask (None: nothing kept) share a pixel or cell with ``truth``?"""
    return bool(mask is not None and (mask & truth).any())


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


def output_paths(sensor: str, world: str | World = DEFAULT_WORLD, out: str | Path | None = None) -> dict:
    """Where :func:`calibrate` writes ``sensor``'s files in ``world``: ``{"sweep": path,
    "threshold": path, "tables": {rule: path}}``, the shipped ones
    (:func:`~litterlab.mapping.calibrate.sweep_path`,
    :func:`~litterlab.detect.thresholds.threshold_path`,
    :func:`~litterlab.mapping.sensor_models.default_path`) or, with ``out``, the same names in
    that folder."""
    wld = worlds.get(world)
    tables = {r: default_path(sensor, r, wld) if out is None else tables_file(out, sensor, r, wld) for r in RULES}
    return {"sweep": sweep_path(sensor, wld, out), "threshold": threshold_path(sensor, wld, out), "tables": tables}


def calibrate(
    sensor: str,
    seeds=CALIBRATION_SEEDS,
    progress: bool = True,
    save: bool = True,
    stride: int = 1,
    world: str | World = DEFAULT_WORLD,
    from_sweep: bool = False,
    val_frames: int | None = None,
    weights: str | Path | None = None,
    out: str | Path | None = None,
    paint: str | int = "index",
) -> dict[str, SensorModel]:
    """``world``'s sweeps and the tables under every detection rule, ``{rule: SensorModel}``;
    with ``save``, the sweep record and ``data/worlds/WORLD/sensor_models/SENSOR_RULE.npz``
    (:func:`~litterlab.mapping.sensor_models.default_path`). Before the sweeps, the
    ``"validated"`` rule's threshold is chosen on the first ``val_frames`` frames of the
    validation split (default all; :func:`~litterlab.detect.thresholds.choose_threshold`), and
    its tables are built beside the fixed rules' from the sweeps' recorded confidences.
    ``from_sweep`` renders no sweep: the tables are rebinned from the shipped sweep record at the
    world's T (after the T fit), the validated ones at the shipped threshold if it was chosen at
    that T (else it is chosen again, on the validation split).

    ``weights`` calibrates a what-if detector (``litterlab train --out PATH.pt``) in the world's
    detector's place, and ``out`` names a folder that takes every file written (the names of
    :func:`output_paths`) in place of the shipped ones; a what-if's files must go there, so the
    shipped tables stay the shipped detector's. Tables written there name their world in
    ``meta["world"]`` and a what-if's weights in ``meta["weights"]``
    (:func:`~litterlab.mapping.sensor_models.tables_in` reads them back).

    ``paint`` other than ``"index"`` (:data:`PAINTS`) sweeps the targets in other colours than
    the shipped sweeps' (a what-if: it needs ``out`` too, and its tables say so in
    ``meta["paint"]``).
    """
    paint = check_paint(paint)
    wld = worlds.get(world)
    t = float(wld.temperature[check_sensor(sensor)])
    seeds = tuple(v.positive_int("seeds", s, 0, 2**32 - 1) for s in seeds)  # checked before any frame
    val_frames = None if val_frames is None else v.positive_int("val_frames", val_frames, 1, 100_000)
    if weights is not None and from_sweep:
        raise ValueError(
            "from_sweep rebins the shipped detector's sweep record; weights (a what-if) needs sweeps of its own"
        )
    if paint != "index" and from_sweep:
        raise ValueError("from_sweep rebins the shipped sweep record; paint (a what-if) needs sweeps of its own")
    if paint != "index" and save and out is None:
        raise ValueError(
            f"paint={paint!r} is a what-if: give out, a folder for its tables (the shipped ones stay the shipped "
            "sweeps')"
        )
    if weights is not None and save and out is None:
        raise ValueError(
            "weights is a what-if detector: give out, a folder for its tables (the shipped ones stay the "
            "shipped detector's)"
        )
    files = output_paths(sensor, wld, out)
    if not from_sweep:  # a bad weights file: one line, before any frame or folder
        from ..detect import load_detector

        det = load_detector(sensor, path=weights, world=wld)
    if save and out is not None:
        ensure_folder(files["sweep"])  # a folder that cannot be made: one line, before any frame
    if from_sweep:
        sweep = Sweep.load(sweep_path(sensor, wld))
        sweep = dataclasses.replace(sweep.at(t, recorded_rule(wld.rule)), seeds=list(sweep.seeds))
        tau = threshold_at(sensor, wld, t)
        shipped_tau = tau is not None
        if tau is None and sweep.confidence_at:  # none yet, or chosen at another T: choose it again
            tau = choose_threshold(sensor, wld, val_frames, save, progress, path=files["threshold"])["threshold"]
    else:
        shipped_tau = False
        tau = choose_threshold(sensor, wld, val_frames, save, progress, weights, files["threshold"])["threshold"]
        sweep = run_sweeps(sensor, seeds, det, progress, stride=stride, world=wld, paint=paint)
    models = {rule: tables_from_sweep(sweep.at(t, rule), t) for rule in FIXED_RULES}
    if tau is not None and sweep.confidence_at:
        models["validated"] = tables_from_sweep(sweep.at(t, "validated", tau), t)
    elif progress:
        print(
            f"litterlab: no validated tables for the {sensor} in the {wld.name} world (its sweep record "
            "predates the recorded confidences, or no threshold was chosen); run `litterlab calibrate` without "
            "--from-sweep",
            file=sys.stderr,
        )
    if out is not None or weights is not None:  # tables away from their world's folder say whose they are
        for model in models.values():
            model.meta["world"] = wld.name
            if weights is not None:
                model.meta["weights"] = str(weights)
            if paint != "index":
                model.meta["paint"] = paint
    if save:
        sweep.save(files["sweep"])
        for rule, model in models.items():
            model.save(files["tables"][rule])
        if shipped_tau and out is not None:  # the threshold the validated tables were rebinned at, beside them
            atomic_write_text(files["threshold"], threshold_path(sensor, wld).read_text())
    return models
