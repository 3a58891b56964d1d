"""What-if: the sonar U-Net retrained under another loss, evaluated as the shipped one is.

    .venv/bin/python scripts/sonar_loss_whatif.py --weight 5 --dice [--world paper] [--out PATH]

Trains a new sonar network of ``world`` on its shipped training data (the same splits, epochs
and seed as ``litterlab train``) with class-weighted cross-entropy at weights ``1 / W / W``,
plus with ``--dice`` a soft Dice loss on the foreground (any litter class against background;
:class:`litterlab.detect.losses.CrossEntropyDice`), and prints
its test-split AP50, AP, AP25, detections, the share of true detections scoring >= 0.9 at T = 1
and how its masks sit on the ground truth (:func:`litterlab.detect.evaluate.mask_extents`).
The weights go to ``--out`` (default ``/tmp/sonar_whatif.pt``), never to ``data/``: nothing
shipped changes (README "Detection", "Why the sonar's AP50 is low"). About 14 minutes on 2
cores at the full 1500 training frames.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from litterlab.detect import train as training
from litterlab.detect.detector import Detector
from litterlab.detect.evaluate import mask_extents
from litterlab.detect.losses import LossRecipe
from litterlab.sim.datasets import Dataset
from litterlab.world import worlds


def whatif(
    weight: float, dice: bool, world: str = "paper", frames: dict[str, int] | None = None, epochs: int = 8
) -> tuple[Detector, dict, Dataset]:
    """Train the what-if network on ``frames`` per split (default the shipped sizes); returns its
    detector (T = 1), its test evaluation and the test split."""
    wld = worlds.get(world)
    sizes = frames or training.DEFAULT_SIZES
    data = {s: training.get_dataset("sonar", s, sizes[s], seed=0, progress=False, world=wld) for s in sizes}
    recipe = LossRecipe(litter_weight=weight, dice=dice)
    model, _history = training.train_model(
        data["train"], data["val"], epochs=epochs, seed=0, progress=True, loss=recipe
    )
    det = Detector("sonar", model, 1.0, classes=tuple(wld.classes["sonar"]))
    return det, training.evaluate(det, data["test"], (1.0,)), data["test"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="paper", choices=("paper", "seabed"))
    ap.add_argument("--weight", type=float, default=5.0, help="litter classes' cross-entropy weight (shipped: 5)")
    ap.add_argument("--dice", action="store_true", help="add a soft Dice loss on the foreground")
    ap.add_argument("--out", default="/tmp/sonar_whatif.pt")
    args = ap.parse_args()
    t = time.perf_counter()
    det, ev, test = whatif(args.weight, args.dice, args.world)
    torch.save(det.model.state_dict(), args.out)
    e = ev[next(iter(ev))]
    c, own = e["coco"]["litter"], e["classes"]["litter"]
    print(
        f"{args.world} sonar, weights 1/{args.weight:g}/{args.weight:g}{' + Dice' if args.dice else ''} "
        f"({(time.perf_counter() - t) / 60:.1f} min): AP50 {c['AP50']:.3f}, AP {c['AP']:.3f}, AP25 "
        f"{own['ap25_own']:.3f}, {own['n_det']} detections of {own['n_gt']} objects, true ones >= 0.9: "
        f"{e['share_tp_above_0.9']:.0%}"
    )
    a = mask_extents(det, test.images, test.instance, 150)
    print(f"  masks: median IoU {np.median(a[:, 0]):.2f}, area / ground truth {np.median(a[:, 1] / a[:, 2]):.2f}")
    print(f"  weights written to {args.out}")


if __name__ == "__main__":
    main()
