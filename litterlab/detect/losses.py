"""Training losses of the detectors, and each sensor's recipe (:data:`LOSSES`).

The camera trains on class-weighted cross-entropy with inverse-frequency weights
(:func:`class_weights`, capped at 30). The sonar trains on cross-entropy at fixed weights
``1 / 5 / 5`` plus a soft Dice loss on the foreground (:class:`CrossEntropyDice`): with the
camera's weights (1 / 30 / 30 on sonar frames, where litter covers well under 1 %) the network
learns logits shifted ``ln 30`` = 3.4 nats toward litter, so its masks came out 2.0x the ray-hit
ground truth (median IoU 0.50) and right detections of 5-11-cell objects sat at IoU 0.5 (AP50
0.326 in the paper world). Measured with ``scripts/sonar_loss_whatif.py`` (paper world, 8
epochs, seed 0): unweighted cross-entropy collapses to background (no detection), 1 / 5 / 5
gives AP50 0.710, 1 / 5 / 5 plus Dice 0.858 with masks 1.00x the ground truth (README
"The sonar's loss").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn


@dataclass(frozen=True)
class LossRecipe:
    """How a sensor's U-Net is trained.

    Attributes
    ----------
    litter_weight : float or None
        Cross-entropy weight of each litter class against background's 1; ``None``: the
        inverse-frequency weights of :func:`class_weights`.
    dice : bool
        Add ``1 - Dice`` of the foreground (:class:`CrossEntropyDice`).
    """

    litter_weight: float | None = None
    dice: bool = False

    def describe(self) -> str:
        w = "inverse-frequency weights (cap 30)" if self.litter_weight is None else f"weights 1/{self.litter_weight:g}"
        return f"cross-entropy, {w}" + (" + soft Dice on the foreground" if self.dice else "")


#: Each sensor's training loss (module docstring for why the sonar's differs).
LOSSES = {"camera": LossRecipe(), "sonar": LossRecipe(litter_weight=5.0, dice=True)}


def class_weights(labels: np.ndarray) -> torch.Tensor:
    """Inverse-frequency weights, square-root damped and capped, so rare litter pixels count.

    .. math:: w_c = \\min(30, \\max(1, \\sqrt{n_0 / n_c}))
    """
    freq = np.bincount(labels.ravel(), minlength=3).astype(float) + 1.0
    w = np.sqrt(freq[0] / freq)
    return torch.tensor(np.clip(w, 1.0, 30.0), dtype=torch.float32)


class CrossEntropyDice(nn.Module):
    """Weighted cross-entropy plus ``1 - Dice`` of the foreground probability.

    With ``f = 1 - p_background`` per pixel and ``g`` the foreground truth, per image

    .. math:: D = \\frac{2 \\sum f g + 1}{\\sum f + \\sum g + 1}

    (smoothed by 1, so an image without litter asks for ``f = 0``), averaged over the batch; the
    loss is ``CE + 1 - mean(D)``. Dice counts a mask's extra cells against its overlap, which
    cross-entropy's per-pixel weights do not.
    """

    def __init__(self, weight: torch.Tensor | None = None):
        super().__init__()
        self.ce = nn.CrossEntropyLoss(weight=weight)

    def forward(self, logits: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
        fg = 1.0 - torch.softmax(logits, dim=1)[:, 0]
        truth = (y > 0).float()
        inter = (fg * truth).sum(dim=(1, 2))
        dice = (2.0 * inter + 1.0) / (fg.sum(dim=(1, 2)) + truth.sum(dim=(1, 2)) + 1.0)
        return self.ce(logits, y) + (1.0 - dice).mean()


def recipe_weights(recipe: LossRecipe, labels: np.ndarray) -> torch.Tensor:
    """The cross-entropy's class weights (background, classes) under ``recipe``, from the
    training ``labels`` where they are inverse-frequency."""
    if recipe.litter_weight is None:
        return class_weights(labels)
    return torch.tensor([1.0, recipe.litter_weight, recipe.litter_weight], dtype=torch.float32)


def make_loss(recipe: LossRecipe, labels: np.ndarray) -> nn.Module:
    """The loss ``recipe`` names, its class weights from the training ``labels`` where needed."""
    weight = recipe_weights(recipe, labels)
    return CrossEntropyDice(weight) if recipe.dice else nn.CrossEntropyLoss(weight=weight)
