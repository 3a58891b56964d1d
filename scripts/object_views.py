"""Does the camera see some objects worse than others? Every object from the same views: its
detector's score on frames rendered from a few distances on four sides, with the object's colour.

    .venv/bin/python scripts/object_views.py [--world paper|seabed] [--scene scene1|scene2|random-SEED]
        [--distances 3,4,5,6] [--objects 0,2] [--t-camera T] [--seed 0]

A search shows each object from the views its path happens to take (``scripts/object_evidence.py``
counts them). This fixes the views instead
(:func:`~litterlab.experiments.detection.object_view_scores`): the camera at the scene's depth,
``d`` m from the object's centre to the west, south, east and north, heading at it, for each
``--distances`` d, one frame per view (noise ``--seed``), the camera's detector at the world's T
or at ``--t-camera``. Per object it prints its class and albedo colour (picked per object from its
index, :data:`~litterlab.sim.camera.CUBE_COLOURS` and :data:`~litterlab.sim.camera.SPHERE_COLOURS`),
its pixels in the first view, the scores' median and largest, and in how many views the score
reaches the paper's 0.8. A diagnosis: it writes nothing.
"""

from __future__ import annotations

import argparse

import numpy as np
from _search import scene_name

from litterlab.cli._common import csv_list
from litterlab.detect import load_detector
from litterlab.detect.rules import DETECTION_THRESHOLD
from litterlab.experiments.detection import object_view_scores
from litterlab.experiments.our_runs import experiment_scene
from litterlab.world import worlds


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="paper", choices=worlds.names())
    ap.add_argument("--scene", type=scene_name, default="scene1", help="scene1, scene2 or random-SEED")
    ap.add_argument("--distances", default="3,4,5,6", help="comma-separated, m (default 3,4,5,6)")
    ap.add_argument("--objects", default=None, help="comma-separated indices (default: all)")
    ap.add_argument("--t-camera", type=float, default=None, help="the detector at this T (default: the world's)")
    ap.add_argument("--seed", type=int, default=0, help="the frames' noise")
    a = ap.parse_args(argv)
    scene = experiment_scene(a.scene)
    try:
        distances = csv_list(a.distances, float, "distances")
        chosen = csv_list(a.objects, int, "objects") if a.objects else list(range(len(scene.objects)))
    except ValueError as e:
        ap.error(str(e))
    if not distances or min(distances) <= 0:
        ap.error("--distances must be positive")
    if not all(0 <= j < len(scene.objects) for j in chosen):
        ap.error(f"--objects: the scene has objects 0-{len(scene.objects) - 1}")
    detector = load_detector("camera", temperature=a.t_camera, world=a.world)
    rows = object_view_scores(scene, detector, distances, a.world, a.seed, objects=chosen)
    for row in rows:
        s = np.array([v["score"] for v in row["views"]])
        colour = "(" + ", ".join(f"{c:.2f}" for c in row["albedo"]) + ")"
        med, top = (f"{np.nanmedian(s):.2f}", f"{np.nanmax(s):.2f}") if np.isfinite(s).any() else ("-", "-")
        print(
            f"object {row['object']} ({row['cls']}, albedo {colour}): {row['views'][0]['pixels']} px at "
            f"{distances[0]:g} m; score median {med}, largest {top}; >= {DETECTION_THRESHOLD:g} in "
            f"{row['passed']} of {len(row['views'])} views"
        )
    return rows


if __name__ == "__main__":
    main()
