"""From per-pixel logits to instances, the way a two-stage detector scores a region.

Each 8-connected blob of pixels whose argmax is one class is an instance of that class. Its
logits are pooled over the blob (the mean per class), as Mask R-CNN's box head classifies one
pooled region, and eq. (3) is applied to the pooled logits at temperature ``T``:
``P_c = exp(l_c / T) / sum_c' exp(l_c' / T)``. That gives two confidences per instance:

* ``score`` — the confidence ``P_c`` of its class (cube or sphere), the one the detection
  figures (histograms, PR curves, AP) are about, as in the paper;
* ``litter`` — ``1 - P_background``, the confidence that the blob is litter of any class. The map
  asks "is there litter in this voxel", and the paper's tables are per sensor, not per class, so
  this is the confidence that the 0.8 threshold applies to in the sweeps and the pipeline.

A detector that cannot tell the litter classes apart reports the one class it resolves,
``litter`` (``classes=LITTER_ONLY``): each 8-connected blob of foreground pixels (argmax not
background) is one instance, its ``score`` and ``litter`` both ``1 - P_background`` of the
pooled logits. The paper's rule, "the target class above 0.8", then reads the litter class.

Why pooled logits and not the mean per-pixel probability: sonar litter is a few cells across,
mostly boundary pixels whose probabilities sit near 1/2; averaging probabilities lets the edge
drown a sure interior, which no region classifier does. (Blobs of the foreground as a whole,
labelled by their pooled logits, were tried too: sonar AP50 fell from 0.63 to 0.60 because
neighbouring objects merge.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .._util.arrays import argmax_rows

LABELS = {1: "cube", 2: "sphere"}
#: The class id and name of a litter-only detector's instances.
LITTER_ID, LITTER = 3, "litter"
#: The class sets a detector may resolve: both litter classes, or litter alone.
BOTH_CLASSES, LITTER_ONLY = ("cube", "sphere"), (LITTER,)
_IDS = {**{n: c for c, n in LABELS.items()}, LITTER: LITTER_ID}
#: Components smaller than this many pixels are dropped (and ground truth below it is ignored
#: in evaluation): a 2-pixel blob is not an object anyone can segment.
MIN_PIXELS = 4
_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass
class Instance:
    """One detected object: ``mask`` (bool, image-shaped), ``label`` ("cube"/"sphere", or
    "litter" from a detector that resolves litter alone),
    ``score`` (class confidence) and ``litter`` (confidence of litter of any class), both in
    [0, 1], and ``box`` (col0, row0, col1, row1), exclusive ends."""

    mask: np.ndarray
    label: str
    score: float
    box: tuple[int, int, int, int]
    litter: float = 1.0

    @property
    def class_id(self) -> int:
        return _IDS[self.label]


def softmax(logits: np.ndarray, temperature: float = 1.0) -> np.ndarray:
    """Eq. (3) over axis 0 of ``logits`` (classes, ...)."""
    z = logits / temperature
    z = z - z.max(axis=0, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=0, keepdims=True)


def litter_foreground(logits: np.ndarray, level: float) -> np.ndarray:
    """Cells of one image's logits (classes, H, W) where litter of any class is likelier than
    ``level``: ``P_litter = 1 - P_background`` of eq. (3) at T = 1, i.e.
    ``logsumexp(l_litter) - l_background > ln(level / (1 - level))``. At 0.5, litter beats
    background; the argmax of all classes can instead hand a cell to background when a small
    object's probability is split between cube and sphere."""
    level = float(level)
    if not 0.0 < level < 1.0:
        raise ValueError(f"mask level must lie in (0, 1), got {level!r}")
    lit = np.logaddexp.reduce(logits[1:], axis=0)
    return lit - logits[0] > np.log(level / (1.0 - level))


def instances_from_logits(
    logits: np.ndarray,
    temperature: float = 1.0,
    min_pixels: int = MIN_PIXELS,
    classes: tuple[str, ...] = BOTH_CLASSES,
    mask_level: float | None = None,
) -> list[Instance]:
    """Instances of one image's logits (classes, H, W), highest class score first; ``classes``
    the detector resolves (:data:`BOTH_CLASSES`, or :data:`LITTER_ONLY`: foreground blobs
    labelled ``litter``, module docstring). Blobs under ``min_pixels`` cells are dropped. For a
    litter-only detector, ``mask_level`` (default None: the argmax of all classes) makes the
    foreground the cells of :func:`litter_foreground` at that level instead; scores are pooled
    from the logits as they are either way."""
    logits = np.asarray(logits, dtype=np.float64)
    cls = argmax_rows(logits)[0]  # the temperature never changes the argmax: T only reshapes confidence
    litter_only = tuple(classes) == LITTER_ONLY
    if not litter_only and tuple(classes) != BOTH_CLASSES:
        raise ValueError(f"classes must be {BOTH_CLASSES} or {LITTER_ONLY}, got {classes!r}")
    if mask_level is not None and not litter_only:
        raise ValueError("mask_level applies to a litter-only detector (classes=LITTER_ONLY)")
    out = []
    fg = (cls > 0) if mask_level is None else litter_foreground(logits, mask_level)
    regions = {LITTER_ID: (fg, LITTER)} if litter_only else {c: (cls == c, n) for c, n in LABELS.items()}
    for c, (where, name) in regions.items():
        comp, n = ndimage.label(where, structure=_EIGHT)
        if n == 0:
            continue
        # per blob, its size and its mean logit per class (ndimage.mean's own sums: a bincount
        # of the values by label, divided by the counts)
        flat = comp.ravel()
        sizes = np.bincount(flat, minlength=n + 1)[1:]
        sums = np.stack([np.bincount(flat, weights=lg.ravel(), minlength=n + 1)[1:] for lg in logits])
        prob = softmax(sums / sizes.astype(np.float64), temperature)  # (classes, n)
        for k, sl in enumerate(ndimage.find_objects(comp)):
            if sizes[k] < min_pixels:
                continue
            box = (sl[1].start, sl[0].start, sl[1].stop, sl[0].stop)
            litter = float(1.0 - prob[0, k])
            out.append(Instance(comp == k + 1, name, litter if litter_only else float(prob[c, k]), box, litter))
    out.sort(key=lambda i: -i.score)
    return out
