"""What-if: the camera's network trained on frames whose litter colours do not depend on the
object's index, beside the shipped one, on the same views.

    .venv/bin/python scripts/colour_whatif.py [--world paper] [--epochs 16] [--frames 1500,300]
        [--colours hash|index] [--train-seed 0] [--out PATH] [--weights PATH]

The simulator picks each object's albedo from its index in the scene
(:func:`litterlab.sim.camera.object_albedo`: ``CUBE_COLOURS[j % 4]`` or ``SPHERE_COLOURS[j % 4]``).
A training frame holds no object in 20 % of draws, one in 40 % and two to five in the rest
(:mod:`litterlab.sim.datasets`), so the first colour of each class is drawn about five times as
often as the fourth: in the paper world's 1500 training frames, 667 red cubes against 134 green
ones, 675 orange spheres against 164 cyan ones (printed). This script renders the same frames
(the same scenes, poses and noise, ``--frames`` train and validation) with each object's colour
drawn uniformly from its class's four by a hash of the frame and the index
(:func:`balanced_albedo`), trains a network on them as ``litterlab train`` trains the shipped one
(same recipe, seed and epochs), and then puts both networks through the same fixed views:
every object of scene 1 in each of its class's four colours, at 3-6 m on four sides, as
:func:`litterlab.experiments.detection.object_view_scores` views them, each view rendered once
(:func:`painted_views`). Per colour it prints the median pooled margin of the object's class
over background (nats, at T = 1) and in how many views the class score passes the paper's 0.8 at
the world's camera T, beside how far that colour renders from the sand, and each network's AP50,
share of sure true detections and share of detections above 0.8 at T on the camera's test split
(:func:`test_split`).

The detector goes to ``--out`` (default ``/tmp/camera_colour_whatif.pt``, its card beside it),
never to ``data/``: nothing shipped changes. ``--weights PATH`` skips the training and compares a
detector written so before. ``--colours index --train-seed 1`` is the control: the shipped frames
and recipe, another seed, so that a retraining's own spread of the margins is measured beside
what balancing does. About 22 minutes on 2 cores at the full frames and 16 epochs
(README "Why the camera alone never finishes").
"""

from __future__ import annotations

import argparse
import contextlib
import time
import zlib
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import numpy as np

import litterlab.sim.camera as camera_sim
from litterlab.cli._common import csv_list
from litterlab.detect import load_detector
from litterlab.detect import train as training
from litterlab.detect.detector import Detector, save_detector
from litterlab.detect.rules import DETECTION_THRESHOLD
from litterlab.experiments.detection import best_on, view_poses
from litterlab.experiments.our_runs import experiment_scene
from litterlab.sim import render_camera
from litterlab.sim.datasets import make_dataset, sample
from litterlab.world import worlds
from litterlab.world.sensors import Camera

NAMES = {
    "cube": ("red", "blue", "yellow", "green"),
    "sphere": ("orange", "white", "pink", "cyan"),
}


def palette(cls: str) -> np.ndarray:
    """The four albedos the simulator gives objects of class ``cls``."""
    return camera_sim.CUBE_COLOURS if cls == "cube" else camera_sim.SPHERE_COLOURS


def by_index(scene, j: int) -> int:
    """The simulator's pick: object ``j`` gets its class's colour ``j % 4``."""
    return j % 4


def by_hash(scene, j: int) -> int:
    """The what-if's pick: a colour drawn uniformly from the four by a hash of the scene's name
    (one per training frame) and the object's index."""
    return int(np.random.default_rng([zlib.crc32(scene.name.encode()), j]).integers(4))


def balanced_albedo(scene) -> np.ndarray:
    """:func:`~litterlab.sim.camera.object_albedo` with each object's colour picked by
    :func:`by_hash`, not by its index."""
    rows = [palette(o.cls)[by_hash(scene, j)] for j, o in enumerate(scene.objects)]
    return np.array([*rows, camera_sim.SAND], dtype=np.float32).reshape(-1, 3)


@contextlib.contextmanager
def albedo_by(pick) -> Iterator[None]:
    """Render the camera with ``pick(scene) -> (n_objects + 1, 3)`` albedos in place of the
    simulator's, restored afterwards."""
    shipped = camera_sim.object_albedo
    camera_sim.object_albedo = pick
    try:
        yield
    finally:
        camera_sim.object_albedo = shipped


def colour_counts(n: int, world: str, pick=by_index) -> Counter:
    """How many objects of each (class, colour name) ``n`` training frames hold, colours picked by
    ``pick(scene, j)``."""
    out: Counter = Counter()
    for i in range(n):
        scene = sample("camera", "train", 0, i, world)[0]
        for j, o in enumerate(scene.objects):
            out[(o.cls, NAMES[o.cls][pick(scene, j)])] += 1
    return out


def train_whatif(world: str, frames: dict[str, int], epochs: int, colours: str = "hash", seed: int = 0) -> Detector:
    """A camera network trained (torch seed ``seed``) on ``frames`` per split, their colours
    picked by :func:`by_hash` (``colours="hash"``, :func:`balanced_albedo`) or by the simulator's
    index (``"index"``: the shipped frames; with another ``seed``, a control for how far a
    retraining alone moves the margins)."""
    if colours not in ("hash", "index"):
        raise ValueError(f"colours must be 'hash' or 'index', got {colours!r}")
    wld = worlds.get(world)
    with albedo_by(balanced_albedo if colours == "hash" else camera_sim.object_albedo):
        data = {s: make_dataset("camera", s, n, seed=0, world=wld) for s, n in frames.items()}
    t = time.perf_counter()
    model, history = training.train_model(data["train"], data["val"], epochs=epochs, seed=seed, progress=True)
    det = Detector("camera", model, 1.0, classes=tuple(wld.classes["camera"]))
    det.card = {
        "sensor": "camera",
        "world": wld.name,
        "what_if": f"litter colours picked by {'a hash of the frame and index' if colours == 'hash' else 'index'}",
        "train_seed": seed,
        "frames": frames,
        "training": history,
        "train_minutes": (time.perf_counter() - t) / 60,
    }
    return det


def painted_views(
    dets: dict[str, Detector], world: str, t: float, distances=(3.0, 4.0, 5.0, 6.0)
) -> tuple[dict[str, dict], dict[tuple[str, str], tuple]]:
    """Scene 1's objects of each class, all painted each of its colours in turn (the others keep
    theirs), from :func:`~litterlab.experiments.detection.view_poses`' views at ``distances``,
    each view rendered once as
    :func:`~litterlab.experiments.detection.object_view_scores` renders it and put through every
    detector of ``dets``. Returns

    * per detector name, per (class, colour name): the median pooled margin of the class over
      background at T = 1 of the best instance on the object
      (:func:`~litterlab.experiments.detection.best_on`), the views whose class score at ``t``
      reaches 0.8, and how many views;
    * per (class, colour name), how far the painted objects render from the sand: the median over
      views of the distance (8-bit RGB levels) between the median colour of the object's pixels
      and that of the floor's in the same frame, and the medians over views of the object's and
      the floor's median colours (R, G, B levels).
    """
    scene = experiment_scene("scene1")
    shipped, camera = camera_sim.object_albedo, Camera.paper()
    scores: dict[str, dict] = {name: {} for name in dets}
    sand = {}
    for cls in NAMES:
        js = [j for j, o in enumerate(scene.objects) if o.cls == cls]
        for k, colour in enumerate(NAMES[cls]):
            margins: dict[str, list[float]] = {name: [] for name in dets}
            passed = dict.fromkeys(dets, 0)
            gaps, colours, floors = [], [], []
            with albedo_by(_painted(shipped, js, palette(cls)[k])):
                for j in js:
                    for _, _, pose in view_poses(scene, j, distances):
                        f = render_camera(scene, pose, seed=0, camera=camera, world=world)
                        px = f.instance == j
                        for name, det in dets.items():
                            lg = det.logits(f.image)[0]
                            best = best_on(det.instances(lg, t), px)
                            if best is not None:
                                pooled = lg[:, best.mask].mean(axis=1)
                                margins[name].append(float(pooled[best.class_id] - pooled[0]))
                                passed[name] += best.score >= DETECTION_THRESHOLD
                        colours.append(np.median(f.image[px], axis=0))
                        floors.append(np.median(f.image[(f.instance < 0) & np.isfinite(f.depth)], axis=0))
                        gaps.append(float(np.linalg.norm(colours[-1] - floors[-1])))
            for name in dets:
                m = margins[name]
                scores[name][cls, colour] = (float(np.median(m)) if m else np.nan, int(passed[name]), len(gaps))
            sand[cls, colour] = (float(np.median(gaps)), np.median(colours, axis=0), np.median(floors, axis=0))
    return scores, sand


def test_split(det: Detector, world: str, t: float) -> tuple[float, float, float]:
    """``det`` on the world's camera test split (the shipped 400 frames, as ``litterlab train``
    reads or renders them): AP50 (the same at any T), the share of true detections scoring >= 0.9
    at T = 1, and the share of all detections whose class score reaches 0.8 at ``t``."""
    test = training.get_dataset("camera", "test", training.DEFAULT_SIZES["test"], seed=0, progress=False, world=world)
    ev = training.evaluate(det, test, (1.0, t))
    one, at = ev["1.0"], ev[str(float(t))]
    return one["coco"]["all"]["AP50"], one["share_tp_above_0.9"], at["share_above_threshold"]


def _painted(shipped, js: list[int], colour: np.ndarray):
    """``shipped``'s albedos with the objects ``js`` painted ``colour``."""

    def pick(scene) -> np.ndarray:
        a = shipped(scene).copy()
        a[js] = colour
        return a

    return pick


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="paper", choices=worlds.names())
    ap.add_argument("--epochs", type=int, default=None, help="training epochs (default the shipped recipe's)")
    ap.add_argument("--frames", default="1500,300", help="train,val frames (default 1500,300)")
    ap.add_argument("--out", default="/tmp/camera_colour_whatif.pt")
    ap.add_argument("--weights", default=None, help="compare this what-if detector instead of training one")
    ap.add_argument("--colours", default="hash", choices=("hash", "index"), help="how training colours are picked")
    ap.add_argument("--train-seed", type=int, default=0, help="the training's torch seed (shipped: 0)")
    a = ap.parse_args(argv)
    try:
        n_train, n_val = csv_list(a.frames, int, "frames")
    except ValueError as e:
        ap.error(str(e))
    wld = worlds.get(a.world)
    epochs = training.recipe("camera", wld)["epochs"] if a.epochs is None else a.epochs
    for label, pick in (("by index (shipped)", by_index), ("balanced", by_hash)):
        c = colour_counts(n_train, wld.name, pick)
        print(f"training objects, colours {label}: " + ", ".join(f"{n} {c[k, n]}" for k in NAMES for n in NAMES[k]))
    if a.weights is None:
        det = train_whatif(wld.name, {"train": n_train, "val": n_val}, epochs, a.colours, a.train_seed)
        save_detector(det, Path(a.out))
        print(f"what-if detector written to {a.out} ({det.card['train_minutes']:.1f} min of training)")
    else:
        det = load_detector("camera", path=a.weights, world=wld.name)
    t = float(wld.temperature["camera"])
    shipped = load_detector("camera", world=wld.name)
    dets = {"shipped": shipped, "what-if": det}
    res, sand = painted_views(dets, wld.name, t)
    res["sand"] = sand
    for name, d in (("shipped", shipped), ("what-if", det)):
        res[f"{name} test"] = test_split(d, wld.name, t)
    _print(res, t)
    return res


def _print(res: dict, t: float) -> None:
    """The comparison :func:`main` computed, as the README quotes it."""
    for name in ("shipped", "what-if"):
        ap, sure, kept = res[f"{name} test"]
        print(
            f"{name} network on the test split: AP50 {ap:.3f}, true detections >= 0.9 at T = 1: {sure:.1%}, "
            f"detections >= 0.8 at T = {t:g}: {kept:.1%}"
        )
    floor = next(iter(res["sand"].values()))[2].astype(int)
    print(
        f"scene 1's objects painted each colour: their median colour and distance from the sand's {floor} "
        f"(8-bit RGB), margin over background (T = 1), views >= 0.8 at T = {t:g}"
    )
    for key in res["shipped"]:
        (m0, p0, n), (m1, p1, _) = res["shipped"][key], res["what-if"][key]
        print(
            f"  {key[0]:6s} {key[1]:6s}  RGB {res['sand'][key][1].astype(int)}, {res['sand'][key][0]:4.1f} from the "
            f"sand   shipped {m0:5.2f} nats, {p0:3d}/{n}   what-if {m1:5.2f} nats, {p1:3d}/{n}"
        )


if __name__ == "__main__":
    main()
