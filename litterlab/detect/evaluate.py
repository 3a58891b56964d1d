"""Evaluation the field's way: COCO mask AP with pycocotools (``COCOeval``, iouType "segm", RLE
masks), per class, plus precision-recall over the confidence threshold at IoU >= 0.5 from our own
greedy matching (cross-checked against COCOeval's AP@0.5), and confidence histograms.

Ground truth below :data:`MIN_PIXELS` pixels (an object barely in view) is left out, as are
detections that small; COCO's own area ranges are kept at "all".
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
from dataclasses import dataclass

import numpy as np

from ..world.sensors import Sonar
from .instances import BOTH_CLASSES, LABELS, LITTER_ID, LITTER_ONLY, MIN_PIXELS, Instance


@dataclass
class GroundTruth:
    image: int
    class_id: int
    mask: np.ndarray


def class_ids(classes: tuple[str, ...] = BOTH_CLASSES) -> dict[int, str]:
    """Class id -> name of a detector that resolves ``classes``."""
    return {LITTER_ID: "litter"} if tuple(classes) == LITTER_ONLY else dict(LABELS)


def ground_truth(
    instance: np.ndarray, label: np.ndarray, image: int, classes: tuple[str, ...] = BOTH_CLASSES
) -> list[GroundTruth]:
    """Objects of one frame from its instance and label maps (tiny ones left out), in the
    ``classes`` a detector resolves (every object is ``litter`` to a litter-only one)."""
    out = []
    litter_only = tuple(classes) == LITTER_ONLY
    for j in np.unique(instance[instance >= 0]):
        m = instance == j
        if m.sum() >= MIN_PIXELS:
            out.append(GroundTruth(image, LITTER_ID if litter_only else int(np.bincount(label[m]).argmax()), m))
    return out


def iou(a: np.ndarray, b: np.ndarray) -> float:
    inter = np.logical_and(a, b).sum()
    return float(inter / (np.logical_or(a, b).sum() or 1))


def match(gts: list[list[GroundTruth]], dets: list[list[Instance]], class_id: int, thr: float = 0.5):
    """Greedy matching by descending score, per image, one class.

    Returns ``(scores, is_tp, n_gt)`` over all detections of that class.
    """
    scores, tps, n_gt = [], [], 0
    for g, d in zip(gts, dets, strict=True):
        gm = [x.mask for x in g if x.class_id == class_id]
        n_gt += len(gm)
        used = np.zeros(len(gm), bool)
        for inst in sorted((x for x in d if x.class_id == class_id), key=lambda x: -x.score):
            best, k = thr, -1
            for i, m in enumerate(gm):
                if not used[i]:
                    o = iou(inst.mask, m)
                    if o >= best:
                        best, k = o, i
            if k >= 0:
                used[k] = True
            scores.append(inst.score)
            tps.append(k >= 0)
    return np.array(scores, float), np.array(tps, bool), n_gt


def match_litter(gts: list[list[GroundTruth]], dets: list[list[Instance]], thr: float = 0.5):
    """:func:`match` for litter of any class, by the instances' ``litter`` confidence: what the
    map needs is that a kept detection lies on some object, whatever its class."""
    g = [[GroundTruth(x.image, 1, x.mask) for x in gi] for gi in gts]
    d = [[Instance(x.mask, "cube", x.litter, x.box, x.litter) for x in di] for di in dets]
    return match(g, d, 1, thr)


def pr_curve(scores: np.ndarray, is_tp: np.ndarray, n_gt: int):
    """Precision and recall at every confidence threshold (descending scores)."""
    order = np.argsort(-scores, kind="stable")
    tp = np.cumsum(is_tp[order])
    fp = np.cumsum(~is_tp[order])
    recall = tp / max(n_gt, 1)
    precision = tp / np.maximum(tp + fp, 1)
    return precision, recall, scores[order]


def average_precision(precision: np.ndarray, recall: np.ndarray) -> float:
    """COCO's 101-point interpolated AP from a PR curve."""
    if precision.size == 0:
        return 0.0
    p = np.maximum.accumulate(precision[::-1])[::-1]  # precision envelope
    pts = np.linspace(0, 1, 101)
    idx = np.searchsorted(recall, pts, side="left")
    return float(np.where(idx < p.size, p[np.minimum(idx, p.size - 1)], 0.0).mean())


#: Far edges (m) within which a sonar detector's AP50 is also reported: a 0.5 m object shrinks
#: with range to a few cells, the size of a rock's echo (its echo stays far above the noise:
#: README "The sonar's echo chain"), so AP50 over the whole 30 m fan mixes the ranges where a
#: detector tells litter from clutter with ranges where the seabed's does not (README "Detection").
SONAR_REACHES = (8.0, 12.0, 16.0, 20.0)


def ap50_within(
    gts: list[list[GroundTruth]], dets: list[list[Instance]], rows: int, thr: float = 0.5
) -> tuple[float, int]:
    """AP at IoU >= ``thr`` for litter of any class (:func:`match_litter`) on the first ``rows``
    rows of every frame (a sonar image's nearest ranges).

    Every mask is cut to those rows; ground truth left with fewer than :data:`MIN_PIXELS` pixels
    and detections left empty are dropped. Returns ``(AP, number of objects)``.
    """

    def cut(m: np.ndarray) -> np.ndarray:
        c = m.copy()
        c[rows:] = False
        return c

    g = [[GroundTruth(x.image, x.class_id, c) for x in gi if (c := cut(x.mask)).sum() >= MIN_PIXELS] for gi in gts]
    d = [[dataclasses.replace(x, mask=c) for x in di if (c := cut(x.mask)).any()] for di in dets]
    s, tp, n = match_litter(g, d, thr)
    p, r, _ = pr_curve(s, tp, n)
    return average_precision(p, r), n


def sonar_ap50_within(gts, dets, n_rows: int) -> dict[str, dict]:
    """Per far edge of :data:`~litterlab.detect.evaluate.SONAR_REACHES`, a sonar test split's
    AP50 and object count within that range (``{"12": {"AP50": ..., "n_gt": ...}}``); the rows'
    ranges are the paper's sonar's (:meth:`Sonar.paper`) over ``n_rows`` range bins."""
    centres = Sonar(n_ranges=n_rows).ranges
    out = {}
    for reach in SONAR_REACHES:
        ap, n = ap50_within(gts, dets, int(np.searchsorted(centres, reach)))
        out[f"{reach:g}"] = {"AP50": ap, "n_gt": n}
    return out


#: Ground-truth sizes (cells) at which :func:`recall_by_size` splits a split's objects: the
#: sonar's 4-7-cell objects (far, or barely in the beam) hold most of its misses (README
#: "Detection").
SIZE_EDGES = (4, 8, 16)


def best_overlaps(gts: list[list[GroundTruth]], dets: list[list[Instance]]) -> np.ndarray:
    """Per ground-truth object (frame order), its size in cells and its best IoU with any
    detection of its frame, whatever the class (0 where none touches it): ``(n, 2)``."""
    rows = [
        (g.mask.sum(), max((iou(d.mask, g.mask) for d in di if (d.mask & g.mask).any()), default=0.0))
        for gi, di in zip(gts, dets, strict=True)
        for g in gi
    ]
    return np.array(rows, dtype=float).reshape(-1, 2)


def recall_by_size(
    gts: list[list[GroundTruth]],
    dets: list[list[Instance]],
    edges: tuple[int, ...] = SIZE_EDGES,
    thresholds: tuple[float, ...] = (0.25, 0.5),
) -> list[dict]:
    """Which objects a detector misses, by size: one row per bin ``[edges[k], edges[k + 1])``
    cells of ground truth (the last bin open), with its objects ``n``, the share that some
    detection overlaps at IoU >= each threshold (``recall@0.25``, ...; any detection, not a
    one-to-one matching, so an upper bound on the PR curves' recall) and the share that no
    detection touches at all (``untouched``)."""
    b = best_overlaps(gts, dets)
    k = np.digitize(b[:, 0], edges) - 1
    out = []
    for j, lo in enumerate(edges):
        m = k == j
        row: dict = {"cells": f"{lo}-{edges[j + 1] - 1}" if j + 1 < len(edges) else f">={lo}", "n": int(m.sum())}
        for t in thresholds:
            row[f"recall@{t:g}"] = float((b[m, 1] >= t).mean()) if m.any() else float("nan")
        row["untouched"] = float((b[m, 1] == 0).mean()) if m.any() else float("nan")
        out.append(row)
    return out


def coco_ap(
    gts: list[list[GroundTruth]],
    dets: list[list[Instance]],
    shape: tuple[int, int],
    classes: tuple[str, ...] = BOTH_CLASSES,
) -> dict:
    """COCO mask AP via pycocotools: AP@0.5 and AP@[.5:.95] per class (of ``classes``) and overall."""
    labels = class_ids(classes)
    from pycocotools import mask as mask_util
    from pycocotools.coco import COCO
    from pycocotools.cocoeval import COCOeval

    h, w = shape
    images = [{"id": i, "height": h, "width": w} for i in range(len(gts))]
    cats = [{"id": c, "name": n} for c, n in labels.items()]

    def rle(m):
        r = mask_util.encode(np.asfortranarray(m.astype(np.uint8)))
        r["counts"] = r["counts"].decode("ascii")
        return r

    anns, k = [], 1
    for g in gts:
        for x in g:
            anns.append(
                {
                    "id": k,
                    "image_id": x.image,
                    "category_id": x.class_id,
                    "segmentation": rle(x.mask),
                    "area": float(x.mask.sum()),
                    "iscrowd": 0,
                    "bbox": list(mask_util.toBbox(rle(x.mask)).astype(float)),
                }
            )
            k += 1
    results = [
        {"image_id": i, "category_id": d.class_id, "segmentation": rle(d.mask), "score": d.score}
        for i, ds in enumerate(dets)
        for d in ds
    ]
    out = {}
    with contextlib.redirect_stdout(io.StringIO()):
        gt = COCO()
        gt.dataset = {"images": images, "annotations": anns, "categories": cats}
        gt.createIndex()
        dt = gt.loadRes(results) if results else None
        for c, name in [(None, "all"), *labels.items()]:
            if dt is None:
                out[name] = {"AP50": 0.0, "AP": 0.0}
                continue
            ev = COCOeval(gt, dt, "segm")
            if c is not None:
                ev.params.catIds = [c]
            ev.evaluate()
            ev.accumulate()
            ev.summarize()
            prec = ev.eval["precision"]  # [IoU thresholds, recall points, classes, areas, maxDets]
            p50 = prec[0, :, :, 0, -1]
            out[name] = {"AP50": _mean_valid(p50), "AP": _mean_valid(prec[:, :, :, 0, -1])}
            if c is not None:
                out[name]["precision_at_iou50"] = p50[:, 0].tolist()
    return out


def _mean_valid(a: np.ndarray) -> float:
    a = a[a > -1]
    return float(a.mean()) if a.size else 0.0


def resolution_by_range(logits: np.ndarray, ds, edges, temperature: float = 1.0) -> dict[str, np.ndarray]:
    """Can a detector tell the litter classes apart? Per range bin (``edges``, m) of a dataset's
    objects (``ds``: a :class:`~litterlab.sim.datasets.Dataset`, ``logits`` its frames' logits):
    the share of objects (of at least :data:`MIN_PIXELS` pixels) that some instance of either
    class overlaps (``seen``), that the best-overlapping one labels with the right class
    (``right_class``), that it labels so with class score >= 0.8 (``class_kept``), and that it
    holds with litter confidence >= 0.8 (``litter_kept``); ``n`` objects per bin. Instances are
    taken with both classes (:data:`BOTH_CLASSES`) whatever the detector reports."""
    from .instances import instances_from_logits

    rows = []
    for i in range(len(ds)):
        inst = instances_from_logits(logits[i], temperature)
        objs = ds.objects[ds.objects[:, 0] == i]
        for j, o in enumerate(objs):
            gt = ds.instance[i] == j
            if gt.sum() < MIN_PIXELS:
                continue
            best, hit = 0.0, None
            for x in inst:
                o_iou = iou(x.mask, gt) if (x.mask & gt).any() else 0.0
                if o_iou > best:
                    best, hit = o_iou, x
            if hit is None:
                rows.append((o[2], False, False, False, False))
                continue
            right = hit.class_id == int(o[1])
            rows.append((o[2], True, right, right and hit.score >= 0.8, hit.litter >= 0.8))
    r = np.array(rows, dtype=float).reshape(-1, 5)
    e = np.asarray(edges, dtype=float)
    k = np.digitize(r[:, 0], e) - 1
    out: dict[str, np.ndarray] = {"edges": e, "n": np.bincount(k[(k >= 0) & (k < len(e) - 1)], minlength=len(e) - 1)}
    for c, name in enumerate(("seen", "right_class", "class_kept", "litter_kept"), start=1):
        out[name] = np.array([r[k == b, c].mean() if (k == b).any() else np.nan for b in range(len(e) - 1)])
    return out


def mask_extents(detector, images: np.ndarray, instance: np.ndarray, n: int | None = None) -> np.ndarray:
    """How a detector's masks sit on the ground truth: one row per object of the first ``n``
    frames (ground truth of at least :data:`MIN_PIXELS`) that some detection overlaps.

    Columns: the best-overlapping detection's IoU, its area and the ground truth's (pixels or
    cells), the difference of their extents along image rows (the sonar's range bins) and
    columns (its beams), and the ground truth's mean row.

    Parameters
    ----------
    detector : callable
        A detector: image -> instances (:class:`~litterlab.detect.detector.Detector`).
    images, instance : arrays
        Frames (N, H, W[, 3]) and their instance maps (N, H, W; -1 off every object).
    n : int, optional
        Frames to read (default all).
    """
    rows = []
    for k in range(len(images) if n is None else min(n, len(images))):
        dets = detector(images[k])
        for g in np.unique(instance[k][instance[k] >= 0]):
            gm = instance[k] == g
            if gm.sum() < MIN_PIXELS or not dets:
                continue
            ious = [iou(x.mask, gm) for x in dets]
            if max(ious) == 0:
                continue
            pm = dets[int(np.argmax(ious))].mask
            (rg, cg), (rp, cp) = np.nonzero(gm), np.nonzero(pm)
            rows.append((max(ious), pm.sum(), gm.sum(), np.ptp(rp) - np.ptp(rg), np.ptp(cp) - np.ptp(cg), rg.mean()))
    return np.array(rows, dtype=float).reshape(-1, 6)
