"""From per-pixel logits to instances: connected components per class, each with a mask, a box,
its class and a score — the mean softmax probability of its class over its pixels, at
temperature ``T`` (eq. 3: ``P_c = exp(l_c / T) / sum_c' exp(l_c' / T)``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

LABELS = {1: "cube", 2: "sphere"}
#: Components smaller than this many pixels are dropped (and ground truth below it is ignored
#: in evaluation): a 2-pixel blob is not an object anyone can segment.
MIN_PIXELS = 4
_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass
class Instance:
    """One detected object: ``mask`` (bool, image-shaped), ``label`` ("cube"/"sphere"),
    ``score`` in [0, 1], ``box`` (col0, row0, col1, row1), exclusive ends."""

    mask: np.ndarray
    label: str
    score: float
    box: tuple[int, int, int, int]

    @property
    def class_id(self) -> int:
        return 1 if self.label == "cube" else 2


def softmax(logits: np.ndarray, temperature: float = 1.0) -> np.ndarray:
    """Eq. (3) over axis 0 of ``logits`` (classes, H, W)."""
    z = logits / temperature
    z = z - z.max(axis=0, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=0, keepdims=True)


def instances_from_logits(logits: np.ndarray, temperature: float = 1.0, min_pixels: int = MIN_PIXELS) -> list[Instance]:
    """Instances of one image's logits (classes, H, W), highest score first."""
    prob = softmax(np.asarray(logits, dtype=np.float64), temperature)
    cls = prob.argmax(axis=0)  # the temperature never changes the argmax: T only reshapes confidence
    out = []
    for c, name in LABELS.items():
        comp, n = ndimage.label(cls == c, structure=_EIGHT)
        if n == 0:
            continue
        idx = np.arange(1, n + 1)
        sizes = ndimage.sum_labels(np.ones_like(comp), comp, idx)
        scores = ndimage.mean(prob[c], comp, idx)
        for k, sl in enumerate(ndimage.find_objects(comp)):
            if sizes[k] < min_pixels:
                continue
            mask = comp == k + 1
            out.append(Instance(mask, name, float(scores[k]), (sl[1].start, sl[0].start, sl[1].stop, sl[0].stop)))
    out.sort(key=lambda i: -i.score)
    return out
