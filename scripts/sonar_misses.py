"""Which objects the sonar misses, and that their echo is there: recall by ground-truth size.

    .venv/bin/python scripts/sonar_misses.py [--world paper|seabed] [--split test|val] [--weights PATH]
        [--frames N] [--mirror] [--postprocess [--levels L,...] [--sizes N,...]]

Reads ``world``'s sonar detector (or the network at ``--weights``, e.g. a what-if's) and the split
(rendered if missing), and prints at T = 1:

- AP50, AP@[.5:.95] and AP25 (our matching) of the shipped masks;
- per ground-truth size (4-7, 8-15, >= 16 cells; :func:`litterlab.detect.evaluate.recall_by_size`),
  the objects, the share some detection overlaps at IoU >= 0.25 and >= 0.5 and the share no
  detection touches;
- the echo of the 4-7-cell objects, touched and untouched: the median over objects of the peak
  display level on the object's cells and of the mean level on a ring 2-3 cells around it
  (0-255), and the untouched ones counted by the largest foreground blob the network marks on
  them (:func:`foreground_blobs`; the detector drops blobs under ``MIN_PIXELS`` = 4 cells);
- per range of the objects: the share some detection touches, the median peak level on the
  object, and the median peak on the same cells moved sideways by up to 40 beams onto bare
  seafloor (clear of every object), what the object has to stand out from at that range;
- the same for one variant of the masks, ``litter over background``: a cell is foreground where
  the network's litter probability (cube plus sphere) beats background's, ``l_bg <
  logaddexp(l_cube, l_sphere)``, instead of where one litter class beats both others (the
  argmax of three the shipped masks take). A network that cannot tell cube from sphere splits
  a small object's probability between them, and the argmax can hand such a cell to background
  although litter is the likelier.

With ``--postprocess`` it asks instead whether post-processing alone lifts AP50: over a grid of
mask levels (a cell joins the mask where the network's litter probability beats 0.5, 0.3, 0.2
or 0.1: ``mask_level`` of :func:`~litterlab.detect.instances.instances_from_logits`, which a
detector's card can set) and smallest instances (2, 3 or 4 cells; the shipped
detector drops blobs under 4, ``MIN_PIXELS``), it chooses the pair with the best AP50 on the
validation split and reads it on the test split, the shipped masks beside them (``--levels``
and ``--sizes`` take another grid, e.g. lower levels where the choice sits at the grid's
edge; ``litterlab train --postprocess`` keeps the default one). The small
objects it misses are segmented 1-3 cells large where their ground truth is 4-7 (README "What
the sonars miss").

``--mirror`` averages the network's logits over each frame and its mirror image (the beams
reversed, port for starboard, and the result reversed back; :func:`mirror_averaged`): the
test-time counterpart of the left-right flips the detectors train with. Measured, not shipped
(README "What the sonars miss").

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
from litterlab.detect import postprocess as pp
from litterlab.detect.detector import Detector
from litterlab.detect.evaluate import SIZE_EDGES, best_overlaps, recall_by_size
from litterlab.detect.instances import MIN_PIXELS
from litterlab.detect.train import DEFAULT_SIZES, evaluate, get_dataset, truth_and_logits


def litter_over_background(logits: np.ndarray) -> np.ndarray:
    """Logits (N, 3, H, W) whose argmax is "litter beats background": background's, the
    litter classes' log-sum-exp, and a class that never wins (module docstring)."""
    lg = np.asarray(logits, dtype=np.float32)
    never = np.full_like(lg[:, :1], np.finfo(np.float32).min / 4)
    return np.concatenate([lg[:, :1], np.logaddexp(lg[:, 1:2], lg[:, 2:3]), never], axis=1)


def mirror_averaged(det: Detector, images: np.ndarray, logits: np.ndarray | None = None, batch: int = 32) -> np.ndarray:
    """The network's logits (N, C, H, W) on sonar ``images`` (N, range bins, beams), averaged with
    its logits on the mirror images (the beams reversed) reversed back (``--mirror``).
    ``logits``: the network's own on ``images`` if already at hand."""
    out = []
    for k in range(0, len(images), batch):
        x = np.asarray(images[k : k + batch])
        own = det.logits(x) if logits is None else logits[k : k + batch]
        out.append(0.5 * (own + det.logits(x[:, :, ::-1].copy())[..., ::-1]))
    return np.concatenate(out)


def _truth(det: Detector, ds, mirror: bool) -> tuple:
    """The split's ground truth and logits, mirror-averaged if ``mirror``."""
    gts, logits = truth_and_logits(det, ds)
    return (gts, mirror_averaged(det, ds.images, logits)) if mirror else (gts, logits)


def postprocess(
    det: Detector,
    world: str,
    frames: int | None,
    levels: tuple[float, ...] = pp.MASK_LEVELS,
    sizes: tuple[int, ...] = pp.MIN_SIZES,
    mirror: bool = False,
) -> dict:
    """Choose the mask level and smallest instance over ``levels`` x ``sizes`` on the
    validation split by AP50 and read the choice on the test split (``--postprocess``); prints
    the grid, returns it and the choice."""
    truths, shape = {}, (0, 0)
    for split in ("val", "test"):
        ds = get_dataset("sonar", split, frames or DEFAULT_SIZES[split], progress=True, world=world)
        truths[split], shape = _truth(det, ds, mirror), ds.images.shape[1:3]
    rows = pp.grid(det.classes, truths, shape, levels, sizes)
    how = ", logits mirror-averaged" if mirror else ""
    print(f"{world} world, sonar, T = 1{how}: mask level and smallest instance, AP50 (AP) on val and test")
    for r in rows:
        name = "shipped (argmax of three)" if r["level"] is None else f"P(litter) > {r['level']:g}"
        print(
            f"  {name:>26}, >= {r['min_pixels']} cells: "
            + ", ".join(f"{s} {r[s]['AP50']:.3f} ({r[s]['AP']:.3f}), {r[s]['n_det']} det" for s in truths)
        )
    best = pp.choose(rows)
    print(
        f"chosen on val: level {best['level']}, >= {best['min_pixels']} cells: val AP50 {best['val']['AP50']:.4f}, "
        f"test AP50 {best['test']['AP50']:.4f} (the argmax masks: test {rows[0]['test']['AP50']:.4f})"
    )
    return {"grid": rows, "chosen": best}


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


def foreground_blobs(gts, logits: np.ndarray) -> np.ndarray:
    """Per ground-truth object (``gts`` order), the size in cells of the largest 8-connected
    blob of the detector's foreground (argmax not background) that touches it, 0 where none
    does: what the network marked there before the smallest-instance floor."""
    out = []
    for gi in gts:
        if not gi:
            continue
        fg = logits[gi[0].image].argmax(axis=0) > 0
        comp, _ = ndimage.label(fg, structure=np.ones((3, 3), bool))
        sizes = np.bincount(comp.ravel())
        for g in gi:
            ids = np.unique(comp[g.mask])
            out.append(max((sizes[k] for k in ids if k > 0), default=0))
    return np.array(out, dtype=float)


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
    blobs = foreground_blobs(gts, logits)[small & ~touched]
    print(
        "  4-7-cell objects untouched, by the largest foreground blob on them: "
        + ", ".join(f"{k} cells {n}" for k, n in enumerate(np.bincount(blobs.astype(int), minlength=MIN_PIXELS)))
        + f" (blobs under {MIN_PIXELS} cells are dropped)"
    )
    for lo, hi in itertools.pairwise(RANGE_EDGES):
        m = (echoes[:, 1] >= lo) & (echoes[:, 1] < hi)
        if m.any():
            print(
                f"  {lo:4.0f}-{hi:<2.0f} m: {m.sum():>3} objects, touched {touched[m].mean():.2f}, "
                f"echo peak {np.median(echoes[m, 2]):.0f}, bare seafloor {np.nanmedian(echoes[m, 4]):.0f}"
            )
    return rows


def _levels(text: str) -> tuple[float, ...]:
    out = tuple(float(v) for v in text.split(","))
    if not all(0.0 < v < 1.0 for v in out):
        raise argparse.ArgumentTypeError(f"mask levels are litter probabilities in (0, 1), got {text!r}")
    return out


def _sizes(text: str) -> tuple[int, ...]:
    out = tuple(int(v) for v in text.split(","))
    if not all(v >= 1 for v in out):
        raise argparse.ArgumentTypeError(f"smallest instances are cell counts >= 1, got {text!r}")
    return out


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="paper", choices=("paper", "seabed"))
    ap.add_argument("--split", default="test", choices=("test", "val"))
    ap.add_argument("--weights", default=None, help="another sonar network's file (default the world's)")
    ap.add_argument("--frames", type=int, default=None, help="the split's first N frames (default all)")
    ap.add_argument(
        "--postprocess", action="store_true", help="choose mask level and smallest instance on val, read test"
    )
    ap.add_argument("--mirror", action="store_true", help="average the logits over each frame and its mirror image")
    ap.add_argument("--levels", type=_levels, default=pp.MASK_LEVELS, help="--postprocess: mask levels, e.g. 0.1,0.05")
    ap.add_argument("--sizes", type=_sizes, default=pp.MIN_SIZES, help="--postprocess: smallest instances, e.g. 3,4")
    a = ap.parse_args(argv)
    det = load_detector("sonar", temperature=1.0, path=a.weights, world=a.world)
    if a.postprocess:
        return postprocess(det, a.world, a.frames, a.levels, a.sizes, a.mirror)
    ds = get_dataset("sonar", a.split, a.frames or DEFAULT_SIZES[a.split], progress=True, world=a.world)
    how = ", logits mirror-averaged" if a.mirror else ""
    print(f"{a.world} world, sonar, {a.split} split ({len(ds)} frames), T = 1{how}")
    gts, logits = _truth(det, ds, a.mirror)  # the network runs once; both variants read its logits
    echoes = object_echoes(ds, gts)
    return {
        "shipped masks": report(det, ds, "shipped masks", (gts, logits), echoes),
        "litter over background": report(
            det, ds, "litter over background", (gts, litter_over_background(logits)), echoes
        ),
    }


if __name__ == "__main__":
    main()
