"""Why the sonar's AP at IoU 0.5 is low while nearly every object gets a detection: its masks'
extent against the ground truth, and what undoing the training's class weights does to it.

    .venv/bin/python scripts/sonar_mask_extent.py [--world paper|seabed] [--frames N]

Reads ``world``'s shipped sonar detector and its test split (rendered if missing), and prints:

- per object (ground truth of at least 4 cells), the best-overlapping detection's IoU, its area
  over the ground truth's and the difference of their extents in range bins and beams, by range;
- AP50, AP@[.5:.95], AP25 (our matching), detections and the share of true ones scoring >= 0.9,
  at T = 1, for the shipped masks and for three variants that undo the class weights of training
  (``detect.losses.LOSSES["sonar"]``: weighted cross-entropy learns logits shifted by ln w_c,
  so the argmax favours the rare litter classes at a blob's edge; the sonar trained at weights
  1 / 30 / 30 until its loss became 1 / 5 / 5 plus Dice):

  * ``prior``: the logits minus ln w_c (blobs, masks and scores all from them);
  * ``half prior``: minus ln(w_c) / 2;
  * ``mask only``: the shipped blobs and scores, each mask cut to the cells where the
    prior-corrected foreground wins (the whole blob where none does).

A diagnosis, not a setting: the shipped detectors, tables and results use the shipped masks.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from litterlab.detect import load_detector
from litterlab.detect.evaluate import mask_extents
from litterlab.detect.losses import LOSSES, recipe_weights
from litterlab.detect.train import DEFAULT_SIZES, evaluate, get_dataset, truth_and_logits


def summary(ev: dict) -> str:
    e = ev[next(iter(ev))]
    c = e["coco"]["litter"]
    own = e["classes"]["litter"]
    return (
        f"AP50 {c['AP50']:.3f}, AP {c['AP']:.3f}, AP25 {own['ap25_own']:.3f}, {own['n_det']} detections "
        f"of {own['n_gt']} objects, true ones >= 0.9: {e['share_tp_above_0.9']:.0%}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="paper", choices=("paper", "seabed"))
    ap.add_argument("--frames", type=int, default=150, help="frames for the extent table (default 150)")
    args = ap.parse_args()
    det = load_detector("sonar", world=args.world)
    test = get_dataset("sonar", "test", DEFAULT_SIZES["test"], progress=True, world=args.world)
    a = mask_extents(det, test.images, test.instance, args.frames)
    print(f"{args.world} world, sonar, {len(a)} objects in the first {args.frames} test frames")
    for lo, hi in ((0, 50), (50, 100), (100, 200), (0, 200)):
        m = (a[:, 5] >= lo) & (a[:, 5] < hi)
        print(
            f"  range bins {lo:>3}-{hi:<3} ({lo * 0.145:4.1f}-{hi * 0.145:4.1f} m): {m.sum():>3} objects, "
            f"median IoU {np.median(a[m, 0]):.2f}, area / ground truth {np.median(a[m, 1] / a[m, 2]):.2f}, "
            f"ground truth {np.median(a[m, 2]):.0f} cells, extent +{np.median(a[m, 3]):.0f} bins "
            f"+{np.median(a[m, 4]):.0f} beams"
        )
    w = recipe_weights(LOSSES["sonar"], test.label).numpy().astype(np.float64)
    shift = np.log(w).astype(np.float32)[None, :, None, None]
    print(f"class weights (background, classes): {w.round(2).tolist()}; ln w = {np.log(w).round(2).tolist()}")
    gts, logits = truth_and_logits(det, test)  # the network runs once; every variant reads its logits
    instances = det.instances
    print(f"  shipped masks:  {summary(evaluate(det, test, (1.0,), truth=(gts, logits)))}")
    for name, frac in (("prior", 1.0), ("half prior", 0.5)):
        print(f"  {name + ':':<15} {summary(evaluate(det, test, (1.0,), truth=(gts, logits - frac * shift)))}")

    def mask_only(lg, temperature=None):
        fg = (lg - shift[0]).argmax(axis=0) > 0
        out = []
        for x in instances(lg, temperature):
            core = x.mask & fg
            out.append(dataclasses.replace(x, mask=core) if core.any() else x)
        return out

    det.instances = mask_only
    print(f"  {'mask only:':<15} {summary(evaluate(det, test, (1.0,), truth=(gts, logits)))}")


if __name__ == "__main__":
    main()
