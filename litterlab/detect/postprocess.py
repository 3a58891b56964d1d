"""Post-processing of a litter-only detector's masks, chosen on the validation split.

A litter-only detector (the sonar's) turns logits into instances by two settings its card may
hold (:func:`~litterlab.detect.instances.instances_from_logits`): ``mask_level``, the litter
probability a cell needs to join a mask (default None: the argmax of all classes), and
``min_pixels``, the fewest cells an instance keeps (default
:data:`~litterlab.detect.instances.MIN_PIXELS`). Over the grid :data:`MASK_LEVELS` x
:data:`MIN_SIZES`, with the default masks first, :func:`grid` scores each pair's AP50 on given
splits and :func:`choose` takes the best on one of them (README "What the sonars miss";
``litterlab train --postprocess``).
"""

from __future__ import annotations

import itertools
from typing import Any

from .evaluate import coco_ap
from .instances import LITTER_ONLY, MIN_PIXELS, instances_from_logits

#: The litter probability a cell needs to join a mask, and the fewest cells an instance keeps.
MASK_LEVELS, MIN_SIZES = (0.5, 0.3, 0.2, 0.1), (2, 3, 4)


def grid(
    classes: tuple[str, ...],
    truths: dict[str, tuple],
    shape: tuple[int, int],
    levels: tuple[float, ...] = MASK_LEVELS,
    sizes: tuple[int, ...] = MIN_SIZES,
) -> list[dict[str, Any]]:
    """AP50 and AP, and the detections, per split of ``truths`` (split -> ground truth and
    logits at T = 1) for the default masks (``level`` None, :data:`MIN_PIXELS`) and every pair
    of ``levels`` x ``sizes`` (default :data:`MASK_LEVELS` x :data:`MIN_SIZES`, the grid
    ``litterlab train --postprocess`` chooses from), in that order."""
    rows = []
    for level, size in [(None, MIN_PIXELS), *itertools.product(levels, sizes)]:
        row: dict[str, Any] = {"level": level, "min_pixels": size}
        for split, (gts, logits) in truths.items():
            dets = [instances_from_logits(x, 1.0, size, classes, mask_level=level) for x in logits]
            c = coco_ap(gts, dets, shape, classes)["all"]
            row[split] = {"AP50": c["AP50"], "AP": c["AP"], "n_det": sum(map(len, dets))}
        rows.append(row)
    return rows


def choose(rows: list[dict[str, Any]], split: str = "val") -> dict[str, Any]:
    """The row of :func:`grid` with the best AP50 on ``split``; a tie goes to the first (the
    default masks before any other)."""
    return max(rows, key=lambda r: r[split]["AP50"])


def check_litter_only(classes: tuple[str, ...]) -> None:
    """A ``ValueError`` unless ``classes`` are a litter-only detector's (``mask_level`` applies
    to no other)."""
    if tuple(classes) != tuple(LITTER_ONLY):
        raise ValueError(f"post-processing applies to a litter-only detector (the sonar's), not classes {classes}")
