"""Does the camera see some objects worse than others? Every object from the same views: its
detector's score on frames rendered from a few distances on four sides, with the object's colour.

    .venv/bin/python scripts/object_views.py [--world paper|seabed] [--scene scene1|scene2|random-SEED]
        [--distances 3,4,5,6] [--objects 0,2] [--t-camera T] [--seed 0]

A search shows each object from the views its path happens to take (``scripts/object_evidence.py``
counts them). This fixes the views instead: the camera at the scene's depth, ``d`` m from the
object's centre to the west, south, east and north, heading at it, for each ``--distances`` d. Per
view it renders one frame (noise ``--seed``), runs the camera's detector (at the world's T, or at
``--t-camera``) and takes the largest score of an instance over the object's pixels. Per object it
prints its class and albedo colour (picked per object from its index,
:data:`~litterlab.sim.camera.CUBE_COLOURS` and :data:`~litterlab.sim.camera.SPHERE_COLOURS`), its
pixels in the first view, the scores' median and largest, and in how many views the score reaches
the paper's 0.8. A diagnosis: it writes nothing.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from _search import scene_name

from litterlab import sim
from litterlab.detect import load_detector
from litterlab.detect.rules import DETECTION_THRESHOLD
from litterlab.experiments.our_runs import experiment_scene
from litterlab.sim.camera import object_albedo
from litterlab.world import worlds
from litterlab.world.sensors import Pose, make_sensor

SIDES = (0.0, 90.0, 180.0, 270.0)  # headings (deg from +x): the camera west, south, east, north of it


def view_scores(scene, j: int, distances, detector, world: str, seed: int = 0) -> list[dict]:
    """Object ``j`` of ``scene`` from ``d`` m on each side (heading at it), for each ``d``: its
    pixels and the largest instance score over them (NaN where nothing is segmented there)."""
    camera = make_sensor("camera")
    cx, cy = scene.objects[j].center[:2]
    out = []
    for d in distances:
        for side in SIDES:
            a = math.radians(side)
            pose = Pose(cx - d * math.cos(a), cy - d * math.sin(a), scene.depth, a)
            frame = sim.render_camera(scene, pose, seed=seed, camera=camera, world=world)
            px = frame.instance == j
            scores = [inst.score for inst in detector(frame.image) if (inst.mask & px).any()]
            out.append({"distance": d, "side": side, "pixels": int(px.sum()), "score": max(scores, default=math.nan)})
    return out


def _floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="paper", choices=worlds.names())
    ap.add_argument("--scene", type=scene_name, default="scene1", help="scene1, scene2 or random-SEED")
    ap.add_argument("--distances", default="3,4,5,6", help="comma-separated, m (default 3,4,5,6)")
    ap.add_argument("--objects", default=None, help="comma-separated indices (default: all)")
    ap.add_argument("--t-camera", type=float, default=None, help="the detector at this T (default: the world's)")
    ap.add_argument("--seed", type=int, default=0, help="the frames' noise")
    a = ap.parse_args(argv)
    scene = experiment_scene(a.scene)
    try:
        distances = _floats(a.distances)
        chosen = [int(x) for x in a.objects.split(",")] if a.objects else list(range(len(scene.objects)))
    except ValueError:
        ap.error("--distances and --objects are comma-separated numbers")
    if not distances or min(distances) <= 0:
        ap.error("--distances must be positive")
    if not all(0 <= j < len(scene.objects) for j in chosen):
        ap.error(f"--objects: the scene has objects 0-{len(scene.objects) - 1}")
    detector = load_detector("camera", temperature=a.t_camera, world=a.world)
    albedo = object_albedo(scene)
    rows = []
    for j in chosen:
        views = view_scores(scene, j, distances, detector, a.world, a.seed)
        s = np.array([v["score"] for v in views])
        kept = int(np.sum(s >= DETECTION_THRESHOLD))
        row = {"object": j, "cls": scene.objects[j].cls, "albedo": albedo[j].tolist(), "views": views, "kept": kept}
        rows.append(row)
        colour = "(" + ", ".join(f"{c:.2f}" for c in albedo[j]) + ")"
        med, top = (f"{np.nanmedian(s):.2f}", f"{np.nanmax(s):.2f}") if np.isfinite(s).any() else ("-", "-")
        print(
            f"object {j} ({row['cls']}, albedo {colour}): {views[0]['pixels']} px at {distances[0]:g} m; "
            f"score median {med}, largest {top}; >= {DETECTION_THRESHOLD:g} in {kept} of {len(views)} views"
        )
    return rows


if __name__ == "__main__":
    main()
