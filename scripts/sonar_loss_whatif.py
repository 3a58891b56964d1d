"""What-if: the sonar U-Net retrained under another loss, evaluated as the shipped one is.

    .venv/bin/python scripts/sonar_loss_whatif.py --weight 5 --dice [--world paper] [--epochs 8]
        [--one-class] [--out PATH]

Trains a new sonar network of ``world`` on its shipped training data (the same splits and seed
as ``litterlab train``, 8 epochs unless ``--epochs``) with class-weighted cross-entropy at
weights ``1 / W / W``, plus with ``--dice`` a soft Dice loss on the foreground (any litter class
against background; :class:`litterlab.detect.losses.CrossEntropyDice`); with ``--one-class`` on
labels where cube and sphere are one litter class (the classes the sonar reports, so no
capacity goes to telling them apart and no small object's probability is split between them;
the network keeps its three outputs, the sphere's never a target). It prints
its test-split AP50, AP, AP25, detections, the share of true detections scoring >= 0.9 at T = 1
and how its masks sit on the ground truth (:func:`litterlab.detect.evaluate.mask_extents`).
The detector goes to ``--out`` (default ``/tmp/sonar_whatif.pt``, with its card beside it),
loadable by ``load_detector("sonar", path=...)`` and ``scripts/sonar_misses.py --weights``, never
to ``data/``: nothing shipped changes (README "Detection", "The sonar's loss", "What the sonars
miss"). About 10-14 minutes on 2 cores at the full 1500 training frames and 8 epochs.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

from litterlab.detect import train as training
from litterlab.detect.detector import Detector, save_detector
from litterlab.detect.evaluate import mask_extents
from litterlab.detect.losses import LossRecipe
from litterlab.sim.datasets import Dataset
from litterlab.world import worlds


def one_class(ds: Dataset) -> Dataset:
    """``ds`` with every litter label 1: cube and sphere are one class."""
    return dataclasses.replace(ds, label=np.minimum(ds.label, 1).astype(ds.label.dtype))


def whatif(
    weight: float,
    dice: bool,
    world: str = "paper",
    frames: dict[str, int] | None = None,
    epochs: int = 8,
    merge: bool = False,
) -> tuple[Detector, dict, Dataset]:
    """Train the what-if network on ``frames`` per split (default the shipped sizes), on one
    litter class if ``merge``; returns its detector (T = 1), its test evaluation and the test
    split."""
    wld = worlds.get(world)
    sizes = frames or training.DEFAULT_SIZES
    data = {s: training.get_dataset("sonar", s, sizes[s], seed=0, progress=False, world=wld) for s in sizes}
    fit = {s: one_class(data[s]) if merge else data[s] for s in ("train", "val")}
    recipe = LossRecipe(litter_weight=weight, dice=dice)
    model, history = training.train_model(fit["train"], fit["val"], epochs=epochs, seed=0, progress=True, loss=recipe)
    det = Detector("sonar", model, 1.0, classes=tuple(wld.classes["sonar"]))
    det.card = {
        "sensor": "sonar",
        "world": wld.name,
        "what_if": recipe.describe(),
        "one_class": merge,
        "training": history,
    }
    return det, training.evaluate(det, data["test"], (1.0,)), data["test"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="paper", choices=("paper", "seabed"))
    ap.add_argument("--weight", type=float, default=5.0, help="litter classes' cross-entropy weight (shipped: 5)")
    ap.add_argument("--dice", action="store_true", help="add a soft Dice loss on the foreground")
    ap.add_argument("--epochs", type=int, default=8, help="training epochs (shipped: 8)")
    ap.add_argument("--one-class", action="store_true", help="train on cube and sphere as one litter class")
    ap.add_argument("--out", default="/tmp/sonar_whatif.pt")
    args = ap.parse_args()
    t = time.perf_counter()
    det, ev, test = whatif(args.weight, args.dice, args.world, epochs=args.epochs, merge=args.one_class)
    save_detector(det, Path(args.out))
    e = ev[next(iter(ev))]
    c, own = e["coco"]["litter"], e["classes"]["litter"]
    print(
        f"{args.world} sonar, weights 1/{args.weight:g}/{args.weight:g}{' + Dice' if args.dice else ''}"
        f"{', one class' if args.one_class else ''}, {args.epochs} epochs "
        f"({(time.perf_counter() - t) / 60:.1f} min): AP50 {c['AP50']:.3f}, AP {c['AP']:.3f}, AP25 "
        f"{own['ap25_own']:.3f}, {own['n_det']} detections of {own['n_gt']} objects, true ones >= 0.9: "
        f"{e['share_tp_above_0.9']:.0%}"
    )
    a = mask_extents(det, test.images, test.instance, 150)
    print(f"  masks: median IoU {np.median(a[:, 0]):.2f}, area / ground truth {np.median(a[:, 1] / a[:, 2]):.2f}")
    print(f"  detector written to {args.out}")


if __name__ == "__main__":
    main()
