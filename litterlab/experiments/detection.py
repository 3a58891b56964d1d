"""The detectors' test-split evaluation behind the paper's Figs. 2-4, cached as JSON, and
:func:`object_view_scores`: every object of a scene through the camera's detector from the same
views (:func:`view_poses`)."""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from .._util.io import atomic_write_text
from ..world import worlds
from ..world.sensors import Camera, Pose
from ..world.worlds import DEFAULT_WORLD


def _cached(path: Path) -> dict | None:
    """A cached JSON result, or None when missing or corrupt (with a note: it is recomputed)."""
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as e:
        print(f"litterlab: {path} is corrupt ({e}); recomputing", file=sys.stderr)
        return None


def detection_results(sensor: str, recompute: bool = False, progress: bool = True, world: str = DEFAULT_WORLD) -> dict:
    """Test-split evaluation of ``world``'s shipped detector
    (``data/worlds/WORLD/results/detection_SENSOR.json``, written by ``litterlab train``);
    recomputed from the shipped weights when asked or missing."""
    path = worlds.get(world).evaluation_path(sensor)
    cached = None if recompute else _cached(path)
    if cached is not None:
        return cached
    from ..detect import load_detector
    from ..detect.train import DEFAULT_SIZES, evaluate, get_dataset

    det = load_detector(sensor, world=world)
    seed = det.card.get("dataset", {}).get("seed", 0)
    test = get_dataset(sensor, "test", DEFAULT_SIZES["test"], seed=seed, progress=progress, world=world)
    ev = evaluate(det, test, tuple(dict.fromkeys((1.0, det.temperature))))
    atomic_write_text(path, json.dumps(ev))
    return ev


#: Share of a detection's pixels on natural clutter above which a false alarm counts as one *on*
#: clutter (rather than on the bare floor).
ON_CLUTTER = 0.5


def rules_path(sensor: str, world: str = DEFAULT_WORLD) -> Path:
    return worlds.get(world).results / f"detection_rules_{sensor}.json"


#: Temperatures the rule report is computed at besides the detector's own: T = 1, where the
#: network's raw confidences pass 0.8 (at its shipped T = 8 the sonar passes nowhere).
REPORT_TEMPERATURES = (1.0,)


def _detector_key(sensor: str, world: str) -> str:
    """What a rule report depends on besides its frames: the detector's weights (their digest),
    its T and the validated threshold shipped for that T; a cached report made with another is
    recomputed (a retrained detector left the old report in place before)."""
    from ..detect.thresholds import threshold_at
    from .episodes import weights_digest

    t = float(worlds.get(world).temperature[sensor])
    return f"{weights_digest((sensor,), world)}:T={t:g}:validated={threshold_at(sensor, world, t)}"


def rule_report(
    sensor: str, recompute: bool = False, progress: bool = True, n: int | None = None, world: str = DEFAULT_WORLD
) -> dict:
    """``world``'s test split under the detection rules
    (``data/worlds/WORLD/results/detection_rules_SENSOR.json``).

    The test frames are rendered again from their seeds (the same frames the card's metrics come
    from, now with their clutter masks). Per temperature (the detector's own, ``"temperature"``,
    and :data:`REPORT_TEMPERATURES`) and rule, ``by_temperature[T][rule]`` holds, for the two
    fixed rules at every T and, at the detector's own T, for ``validated`` when the world has a
    validated threshold (:func:`~litterlab.detect.thresholds.choose_threshold`, chosen at that T;
    ``"validated_threshold"`` says which):

    * ``ap50``: AP at IoU 0.5 per class, detections ranked by the rule's confidence (class score
      for ``paper``, litter confidence otherwise) — the paper's rule is the card's ranking;
    * ``kept_per_frame``: detections that pass the rule (>= 0.8, or the validated threshold) per
      frame;
    * ``false_alarms_per_frame``: kept detections that match no object (IoU >= 0.5; of their own
      class under ``paper``, of any class otherwise), split into those on clutter (at
      least :data:`ON_CLUTTER` of their pixels on a clutter item) and those on the bare floor,
      over all frames and over the frames with clutter in view.
    """
    path = rules_path(sensor, world)
    key = _detector_key(sensor, world)
    cached = None if recompute else _cached(path)
    if cached is not None and cached.get("detector") == key:
        return cached
    from ..detect import load_detector
    from ..detect.evaluate import ground_truth
    from ..detect.rules import FIXED_RULES
    from ..detect.thresholds import threshold_at
    from ..detect.train import DEFAULT_SIZES
    from ..sim import render_camera, render_sonar
    from ..sim.datasets import sample

    det = load_detector(sensor, world=world)
    tau = threshold_at(sensor, world, det.temperature)  # None: none, or chosen for another T
    seed = det.card.get("dataset", {}).get("seed", 0)
    n = n or DEFAULT_SIZES["test"]
    temps = tuple(dict.fromkeys((det.temperature, *REPORT_TEMPERATURES)))
    it = range(n)
    if progress:
        from tqdm.auto import tqdm

        it = tqdm(it, desc=f"rules {sensor}", unit="frame", file=sys.stderr)
    gts: list = []
    clutter: list = []
    dets: dict[float, list] = {t: [] for t in temps}
    for i in it:
        scene, pose, st = sample(sensor, "test", seed, i, world)
        f: Any = (
            render_camera(scene, pose, seed=st["seed"], turbidity=st["turbidity"], world=world)
            if sensor == "camera"
            else render_sonar(scene, pose, seed=st["seed"], world=world)
        )
        gts.append(ground_truth(f.instance, f.label, i, det.classes))
        logits = det.logits(f.image)[0]
        for t in temps:
            dets[t].append(det.instances(logits, t))
        clutter.append(np.asarray(f.clutter) >= 0)
    with_clutter = np.array([c.any() for c in clutter])
    out: dict = {
        "sensor": sensor,
        "temperature": det.temperature,
        "n_frames": n,
        "n_frames_with_clutter": int(with_clutter.sum()),
        "detector": key,
        "by_temperature": {},
    }
    if tau is not None:
        out["validated_threshold"] = tau
    for t in temps:
        rules: dict[str, float | None] = dict.fromkeys(FIXED_RULES)
        if tau is not None and t == det.temperature:
            rules["validated"] = tau
        per_rule = {
            rule: _rule_stats(gts, dets[t], clutter, with_clutter, rule, det.classes, threshold)
            for rule, threshold in rules.items()
        }
        out["by_temperature"][f"{t:g}"] = per_rule
        if t == det.temperature:
            out.update(per_rule)
    atomic_write_text(path, json.dumps(out, indent=1))
    return out


def _rule_stats(
    gts, dets, clutter, with_clutter, rule: str, classes: tuple[str, ...], threshold: float | None = None
) -> dict:
    from ..detect.evaluate import average_precision, class_ids, iou, match, pr_curve
    from ..detect.rules import confidence, is_detection

    n = len(gts)
    ap = {}
    ranked = [[dataclasses.replace(x, score=confidence(x, rule)) for x in d] for d in dets]
    for c, name in class_ids(classes).items():
        s, tp, n_gt = match(gts, ranked, c)
        p, r, _ = pr_curve(s, tp, n_gt)
        ap[name] = average_precision(p, r)
    fa_clutter, fa_floor, kept = np.zeros(n), np.zeros(n), np.zeros(n)
    for k, (g, d) in enumerate(zip(gts, dets, strict=True)):
        for x in d:
            if not is_detection(x, rule, threshold=threshold):
                continue
            kept[k] += 1
            same = [m.mask for m in g if rule != "paper" or m.class_id == x.class_id]
            if any(iou(x.mask, m) >= 0.5 for m in same):
                continue
            on = clutter[k][x.mask].mean() >= ON_CLUTTER
            (fa_clutter if on else fa_floor)[k] += 1
    w = with_clutter
    return {
        "ap50": ap,
        "kept_per_frame": float(kept.mean()),
        "false_alarms_per_frame": {"on_clutter": float(fa_clutter.mean()), "on_floor": float(fa_floor.mean())},
        "false_alarms_per_frame_with_clutter": {
            "on_clutter": float(fa_clutter[w].mean()) if w.any() else 0.0,
            "on_floor": float(fa_floor[w].mean()) if w.any() else 0.0,
        },
    }


#: Headings (degrees from +x) of :func:`object_view_scores`' views: the camera west, south, east
#: and north of the object, looking at it.
VIEW_SIDES = (0.0, 90.0, 180.0, 270.0)


def view_poses(scene, j: int, distances) -> list[tuple[float, float, Pose]]:
    """The fixed views of object ``j`` of ``scene``: for each ``d`` in ``distances`` and each side
    of :data:`VIEW_SIDES` (degrees), ``(d, side, pose)`` with the camera at the scene's depth ``d`` m
    from the object's centre on that side, heading at it."""
    cx, cy = scene.objects[j].center[:2]
    out = []
    for d in distances:
        for side in VIEW_SIDES:
            a = math.radians(side)
            out.append((d, side, Pose(cx - d * math.cos(a), cy - d * math.sin(a), scene.depth, a)))
    return out


def best_on(instances, px: np.ndarray):
    """The instance of ``instances`` with the largest score among those overlapping the pixels
    ``px`` (bool, image-shaped), or None where none does."""
    return max((i for i in instances if (i.mask & px).any()), key=lambda i: i.score, default=None)


def object_view_scores(
    scene, detector, distances=(3.0, 4.0, 5.0, 6.0), world: str = DEFAULT_WORLD, seed: int = 0, objects=None
) -> list[dict]:
    """Every object of ``scene`` (or the indices ``objects``, each rendered among the others)
    through the camera ``detector`` from the same views: the camera
    at the scene's depth ``d`` m from the object's centre on each of :data:`VIEW_SIDES`, heading
    at it, for each ``d`` in ``distances``; one rendered frame per view (noise ``seed``).

    A search shows each object from the views its path happens to take; fixed views tell what
    belongs to the object. Returns per object its index, class, albedo (the simulator's colour,
    picked from the index), the views (``distance``, ``side``, ``pixels`` of the object, ``score``:
    the largest instance score over its pixels, NaN where nothing is segmented) and ``passed``,
    how many views reach the paper's 0.8.
    """
    from .. import sim
    from ..detect.rules import DETECTION_THRESHOLD
    from ..sim.camera import object_albedo

    camera = Camera.paper()  # the paper's camera, as make_sensor("camera") builds it
    albedo = object_albedo(scene)
    out = []
    for j in range(len(scene.objects)) if objects is None else objects:
        obj = scene.objects[j]
        views = []
        for d, side, pose in view_poses(scene, j, distances):
            frame = sim.render_camera(scene, pose, seed=seed, camera=camera, world=world)
            px = frame.instance == j
            best = best_on(detector(frame.image), px)
            score = math.nan if best is None else best.score
            views.append({"distance": d, "side": side, "pixels": int(px.sum()), "score": score})
        passed = sum(v["score"] >= DETECTION_THRESHOLD for v in views)
        out.append({"object": j, "cls": obj.cls, "albedo": albedo[j].tolist(), "views": views, "passed": passed})
    return out
