"""Which objects the sonar misses, and that their echo is there: recall by ground-truth size.

    .venv/bin/python scripts/sonar_misses.py [--world paper|seabed] [--split test|val] [--weights PATH]

Reads ``world``'s sonar detector (or the network at ``--weights``, e.g. a what-if's) and the split
(rendered if missing), and prints at T = 1:

- AP50, AP@[.5:.95] and AP25 (our matching) of the shipped masks;
- per ground-truth size (4-7, 8-15, >= 16 cells; :func:`litterlab.detect.evaluate.recall_by_size`),
  the objects, the share some detection overlaps at IoU >= 0.25 and >= 0.5 and the share no
  detection touches;
- the echo of the 4-7-cell objects, touched and untouched: the median over objects of the peak
  display level on the object's cells and of the mean level on a ring 2-3 cells around it
  (0-255);
- per range of the objects: the share some detection touches, the median peak level on the
  object, and the median peak on the same cells moved sideways by up to 40 beams onto bare
  seafloor (clear of every object), what the object has to stand out from at that range;
- the same for one variant of the masks, ``litter over background``: a cell is foreground where
  the network's litter probability (cube plus sphere) beats background's, ``l_bg <
  logaddexp(l_cube, l_sphere)``, instead of where one litter class beats both others (the
  argmax of three the shipped masks take). A network that cannot tell cube from sphere splits
  a small object's probability between them, and the argmax can hand such a cell to background
  although litter is the likelier.

``--weights data/worlds/paper/models/sonar.pt --world seabed`` runs the paper world's network on
the seabed's frames (README "Detection": the detectors swapped). A diagnosis, not a setting: the
shipped detectors, tables and results use the shipped masks.
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np
from scipy import ndimage

from litterlab.detect import load_detector
from litterlab.detect.detector import Detector
from litterlab.detect.evaluate import SIZE_EDGES, best_overlaps, recall_by_size
from litterlab.detect.train import DEFAULT_SIZES, evaluate, get_dataset, truth_and_logits


def litter_over_background(logits: np.ndarray) -> np.ndarray:
    """Logits (N, 3, H, W) whose argmax is "litter beats background": background's, the
    litter classes' log-sum-exp, and a class that never wins (module docstring)."""
    lg = np.asarray(logits, dtype=np.float32)
    never = np.full_like(lg[:, :1], np.finfo(np.float32).min / 4)
    return np.concatenate([lg[:, :1], np.logaddexp(lg[:, 1:2], lg[:, 2:3]), never], axis=1)


RANGE_EDGES = (0.0, 8.0, 12.0, 16.0, 20.0, 24.0, 30.0)


def object_echoes(ds, gts, seed: int = 0) -> np.ndarray:
    """Per ground-truth object (``gts`` order), what the frame shows of it, whatever a detector
    makes of it: ``(n, 5)`` rows of its cells, its range (m), its peak level, the mean level on a
    ring 2-3 cells around it, and the median peak of the same cells moved sideways by up to 40
    beams (5 draws) onto bare seafloor clear of every object (NaN where no draw lands there)."""
    rng = np.random.default_rng(seed)
    rows = []
    for gi in gts:
        if not gi:
            continue
        i = gi[0].image
        img = ds.images[i].astype(float)
        objs = ds.objects[ds.objects[:, 0] == i]
        clear = ~ndimage.binary_dilation(ds.instance[i] >= 0, iterations=4)
        for g in gi:
            j = int(np.unique(ds.instance[i][g.mask])[0])
            ring = ndimage.binary_dilation(g.mask, iterations=3) & ~ndimage.binary_dilation(g.mask, iterations=1)
            r, c = np.nonzero(g.mask)
            bare = []
            for shift in rng.integers(-40, 41, size=5):
                c2 = c + shift
                if c2.min() >= 0 and c2.max() < img.shape[1] and clear[r, c2].all():
                    bare.append(img[r, c2].max())
            rows.append(
                (g.mask.sum(), objs[j][2], img[g.mask].max(), img[ring].mean(), np.median(bare) if bare else np.nan)
            )
    return np.array(rows, dtype=float).reshape(-1, 5)


def report(det: Detector, ds, label: str, truth: tuple, echoes: np.ndarray) -> list[dict]:
    """Print one variant's AP, recall by size and echo from its ``truth`` (ground truth and
    logits, :func:`~litterlab.detect.train.truth_and_logits`) and the split's
    :func:`object_echoes`; returns the recall rows."""
    e = evaluate(det, ds, (1.0,), truth=truth)["1.0"]
    c, own = e["coco"]["litter"], e["classes"]["litter"]
    print(
        f"{label}: AP50 {c['AP50']:.3f}, AP {c['AP']:.3f}, AP25 {own['ap25_own']:.3f}, "
        f"{own['n_det']} detections of {own['n_gt']} objects"
    )
    gts, logits = truth
    dets = [det.instances(lg, 1.0) for lg in logits]
    rows = recall_by_size(gts, dets)
    for r in rows:
        print(
            f"  {r['cells']:>5} cells: {r['n']:>3} objects, overlapped at IoU >= 0.25 {r['recall@0.25']:.3f}, "
            f">= 0.5 {r['recall@0.5']:.3f}, untouched {r['untouched']:.3f}"
        )
    touched = best_overlaps(gts, dets)[:, 1] > 0
    small = echoes[:, 0] < SIZE_EDGES[1]
    for name, m in (("touched", small & touched), ("untouched", small & ~touched)):
        peak, ring = np.median(echoes[m, 2:4], axis=0) if m.any() else (np.nan, np.nan)
        print(f"  4-7-cell objects {name}: {m.sum()}, echo peak {peak:.0f}, around them {ring:.0f} (median, 0-255)")
    for lo, hi in itertools.pairwise(RANGE_EDGES):
        m = (echoes[:, 1] >= lo) & (echoes[:, 1] < hi)
        if m.any():
            print(
                f"  {lo:4.0f}-{hi:<2.0f} m: {m.sum():>3} objects, touched {touched[m].mean():.2f}, "
                f"echo peak {np.median(echoes[m, 2]):.0f}, bare seafloor {np.nanmedian(echoes[m, 4]):.0f}"
            )
    return rows


def main(argv: list[str] | None = None) -> dict[str, list[dict]]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="paper", choices=("paper", "seabed"))
    ap.add_argument("--split", default="test", choices=("test", "val"))
    ap.add_argument("--weights", default=None, help="another sonar network's file (default the world's)")
    ap.add_argument("--frames", type=int, default=None, help="the split's first N frames (default all)")
    a = ap.parse_args(argv)
    det = load_detector("sonar", temperature=1.0, path=a.weights, world=a.world)
    ds = get_dataset("sonar", a.split, a.frames or DEFAULT_SIZES[a.split], progress=True, world=a.world)
    print(f"{a.world} world, sonar, {a.split} split ({len(ds)} frames), T = 1")
    gts, logits = truth_and_logits(det, ds)  # the network runs once; both variants read its logits
    echoes = object_echoes(ds, gts)
    return {
        "shipped masks": report(det, ds, "shipped masks", (gts, logits), echoes),
        "litter over background": report(
            det, ds, "litter over background", (gts, litter_over_background(logits)), echoes
        ),
    }


if __name__ == "__main__":
    main()
