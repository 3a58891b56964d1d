"""The detection rule: when a detected instance counts as a measurement ``z = 1`` (torch-free).

One named setting through calibration, tables, the pipeline, the CLI (``--rule``) and sweeps:

* ``"paper"`` (the default): an instance of a litter class whose class score ``P_c`` (eq. 3 at
  the detector's T) is >= 0.8, "the target class detected above a fixed confidence threshold,
  chosen as 0.8" (paper §III-B). In the calibration sweeps the target class is the swept
  object's; in the pipeline either litter class is a target. A detector that resolves litter
  alone (:data:`~litterlab.detect.instances.LITTER_ONLY`) reports ``litter`` instances, and
  ``litter`` is then the target class of every object.
* ``"litter"``: an instance whose litter confidence ``1 - P_background`` is >= 0.8, whatever
  its class (this package's earlier default; class-agnostic, so more detections pass).
* ``"validated"`` (beyond the paper): the litter confidence against a threshold chosen per sensor
  and world on the validation split, to maximise what a look tells the map
  (:mod:`litterlab.detect.thresholds`). Its threshold travels with the tables calibrated under
  it (their ``meta["threshold"]``), so every caller passes it: ``threshold=``.

The rule sits in the detection layer because it is a question about a detector's output; the
map (:mod:`litterlab.mapping`), the episode, the recordings and the calibration all ask it here.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

#: The paper's detection threshold: a detection counts as a measurement z = 1 at confidence >= 0.8,
#: in the calibration sweeps and in the pipeline alike.
DETECTION_THRESHOLD = 0.8
#: The detection rules (module docstring).
RULES = ("paper", "litter", "validated")
#: The rules with the paper's fixed threshold, 0.8.
FIXED_RULES = ("paper", "litter")
DEFAULT_RULE = "paper"


def check_rule(rule: str) -> str:
    """``rule`` if it names a detection rule (:data:`RULES`), else one clear ``ValueError``."""
    if rule not in RULES:
        raise ValueError(f"rule must be one of {RULES}, got {rule!r}")
    return rule


def recorded_rule(rule: str) -> str:
    """The fixed rule whose detections stand for ``rule``'s in a sweep record: ``rule`` itself
    if fixed; for ``"validated"``, ``"litter"``, whose confidence it thresholds elsewhere."""
    return rule if check_rule(rule) in FIXED_RULES else "litter"


def rule_threshold(rule: str, threshold: float | None = None) -> float:
    """The threshold ``rule`` applies: 0.8 for the fixed rules; ``threshold`` (which it needs) for
    ``"validated"``."""
    if check_rule(rule) in FIXED_RULES:
        return DETECTION_THRESHOLD
    if threshold is None:
        raise ValueError(
            "the validated rule needs its threshold: the tables' meta['threshold'], or "
            "litterlab.detect.thresholds.load_threshold(sensor, world)"
        )
    return float(threshold)


def confidence(instance: Any, rule: str = DEFAULT_RULE) -> float:
    """The confidence of a detected instance that the threshold applies to under ``rule``: the
    class score under ``"paper"``, the litter confidence otherwise."""
    return float(instance.score if check_rule(rule) == "paper" else instance.litter)


def is_detection(
    instance: Any, rule: str = DEFAULT_RULE, target: str | None = None, threshold: float | None = None
) -> bool:
    """Does ``instance`` count as a detection ``z = 1`` under ``rule`` (at ``threshold``, which
    only ``"validated"`` takes)? ``target`` (a class name) asks the paper's question of a sweep:
    was *that* class detected (ignored by the class-agnostic rules)."""
    if target is not None and rule == "paper" and instance.label not in (target, "litter"):
        return False
    return confidence(instance, rule) >= rule_threshold(rule, threshold)


def kept_mask(
    instances: Iterable[Any], rule: str = DEFAULT_RULE, target: str | None = None, threshold: float | None = None
) -> np.ndarray | None:
    """Union of the masks of the instances kept under ``rule`` (:func:`is_detection`; with
    ``target``, the paper's rule keeps only that class, as a calibration sweep asks); None when
    none is kept."""
    kept = [i.mask for i in instances if is_detection(i, rule, target, threshold)]
    return np.logical_or.reduce(kept) if kept else None
