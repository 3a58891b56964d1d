"""Detection: a compact torch U-Net per sensor plays the part of the paper's Mask R-CNN, with the
same interface — instances, each with a mask, a class and a score — and temperature scaling
(eq. 3).

- :mod:`.rules`: the detection rule (:data:`RULES`, class score >= 0.8), torch-free;
- :mod:`.thresholds`: the ``"validated"`` rule's threshold, chosen on the validation split;
- :mod:`.instances`: instances from per-pixel logits, eq. (3)'s :func:`softmax`;
- :mod:`.model`, :mod:`.detector`: the U-Net, :func:`load_detector` (:func:`load_detectors`:
  several), ONNX Runtime inference;
- :mod:`.train`, :mod:`.evaluate`: training on CPU, temperature choice, AP and PR curves.
- :mod:`.postprocess`: a litter-only detector's mask level and smallest instance, chosen on
  the validation split (``litterlab train --postprocess``).

The rule imports numpy only; every other name loads on first use (the detector's and the
U-Net's load torch), so the map, the episode
and the recordings can ask the rule without paying for torch.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .._util.lazy import lazy_names, public_dir
from .rules import (
    DEFAULT_RULE,
    DETECTION_THRESHOLD,
    FIXED_RULES,
    RULES,
    check_rule,
    confidence,
    is_detection,
    kept_mask,
    rule_threshold,
)

if TYPE_CHECKING:
    from .detector import Detector, load_detector, load_detectors, save_detector
    from .instances import Instance, instances_from_logits, softmax
    from .model import UNet
    from .thresholds import choose_threshold, load_threshold, look_information, threshold_path

_LAZY = {
    "Detector": ".detector",
    "load_detector": ".detector",
    "load_detectors": ".detector",
    "save_detector": ".detector",
    "UNet": ".model",
    "Instance": ".instances",
    "instances_from_logits": ".instances",
    "softmax": ".instances",
    "choose_threshold": ".thresholds",
    "load_threshold": ".thresholds",
    "look_information": ".thresholds",
    "threshold_path": ".thresholds",
}

__all__ = [
    "DEFAULT_RULE",
    "DETECTION_THRESHOLD",
    "FIXED_RULES",
    "RULES",
    "Detector",
    "Instance",
    "UNet",
    "check_rule",
    "choose_threshold",
    "confidence",
    "instances_from_logits",
    "is_detection",
    "kept_mask",
    "load_detector",
    "load_detectors",
    "load_threshold",
    "look_information",
    "rule_threshold",
    "save_detector",
    "softmax",
    "threshold_path",
]


_load = lazy_names(__name__, _LAZY)


def __getattr__(name: str) -> Any:
    return _load(name, globals())


__dir__ = public_dir(__name__, __all__)
