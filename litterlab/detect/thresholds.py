"""The ``"validated"`` detection rule's threshold: chosen per sensor on the validation split to
maximise what one look tells the map (beyond the paper, whose threshold is a fixed 0.8).

A look at a voxel reports ``z = 1`` with probability ``t`` when litter is there and ``f`` when it
is not. What it tells the map, on average, is the expected log-likelihood ratio of the answer:
``KL(t || f)`` at an occupied voxel plus ``KL(f || t)`` at an empty one, the symmetric
(Jeffreys) divergence

    J(t, f) = (t - f) * ln[ t (1 - f) / (f (1 - t)) ]

(0 for an uninformative look, ``t = f``; large when detections are both likely on litter and
rare elsewhere). Each candidate threshold ``tau`` of :data:`THRESHOLD_GRID` on the litter
confidence (``1 - P_background`` at the world's T) is scored on the detector's validation
split, as the tables would see it:

* ``t(tau)``: the share of ground-truth objects overlapped by an instance kept at ``tau`` (the
  calibration's hit, :mod:`litterlab.experiments.calibration`);
* ``f(tau)``: the share of pixels (camera) or cells (sonar) off every object that lie inside a
  kept instance: the per-voxel false-alarm rate, a voxel's ``z`` being read at its centre's pixel.

Both are clipped to ``[EPS, 1 - EPS]`` before ``J`` (a split that saw no false alarm is no proof
that none happen). The chosen ``tau`` is the largest of the grid with the largest ``J`` (below
some confidence every instance the detector finds is kept and ``J`` stops changing; the rule
then keeps what any threshold there would); it is
stored in ``data/worlds/WORLD/results/threshold_SENSOR.json`` (:func:`threshold_path`) and written
into the tables calibrated under the rule, which is where the pipeline reads it.

The statistics are torch-free (:func:`rates`); :func:`choose_threshold` runs a detector.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._util.io import atomic_write_text
from ..world import worlds
from ..world.worlds import DEFAULT_WORLD, World
from .rules import confidence

#: Candidate thresholds on the litter confidence.
THRESHOLD_GRID = tuple(round(0.30 + 0.05 * k, 2) for k in range(14))  # 0.30 ... 0.95
#: Clip of ``t`` and ``f`` before the divergence.
EPS = 1e-3


def look_information(t, f, eps: float = EPS) -> np.ndarray:
    """``J(t, f)`` of the module docstring (nats), elementwise."""
    t = np.clip(np.asarray(t, dtype=float), eps, 1.0 - eps)
    f = np.clip(np.asarray(f, dtype=float), eps, 1.0 - eps)
    return (t - f) * np.log(t * (1.0 - f) / (f * (1.0 - t)))


def confidence_image(instances: Sequence[Any], shape: tuple[int, int], rule: str = "litter") -> np.ndarray:
    """Per pixel or cell, the largest confidence (under ``rule``'s reading,
    :func:`~litterlab.detect.rules.confidence`) of the instances covering it, 0 where none does:
    a threshold ``tau`` keeps exactly the pixels where it is ``>= tau``."""
    out = np.zeros(shape, dtype=np.float32)
    for inst in instances:
        np.maximum(out, np.where(inst.mask, np.float32(confidence(inst, rule)), np.float32(0.0)), out=out)
    return out


def rates(
    objects: Sequence[Sequence[np.ndarray]],
    backgrounds: Sequence[np.ndarray],
    images: Sequence[np.ndarray],
    grid: Sequence[float] = THRESHOLD_GRID,
) -> tuple[np.ndarray, np.ndarray]:
    """``(t, f)`` at each threshold of ``grid`` over frames (module docstring).

    Parameters
    ----------
    objects : per frame, the ground-truth masks of its objects
    backgrounds : per frame, the mask of the pixels off every object
    images : per frame, its :func:`confidence_image`
    """
    best = np.array([img[m].max() if m.any() else 0.0 for obs, img in zip(objects, images, strict=True) for m in obs])
    bg = np.concatenate([img[b] for b, img in zip(backgrounds, images, strict=True)])
    g = np.asarray(grid, dtype=np.float32)[:, None]
    t = (best[None, :] >= g).mean(axis=1) if best.size else np.zeros(len(grid))
    f = (bg[None, :] >= g).mean(axis=1) if bg.size else np.zeros(len(grid))
    return t, f


def threshold_path(sensor: str, world: str | World = DEFAULT_WORLD, folder: str | Path | None = None) -> Path:
    """``data/worlds/WORLD/results/threshold_SENSOR.json``: the validated rule's threshold; or the
    same name in ``folder``, a what-if's (``litterlab calibrate --weights PATH.pt --out DIR``)."""
    name = f"threshold_{sensor}.json"
    return Path(folder) / name if folder is not None else worlds.get(world).results / name


def choose_threshold(
    sensor: str,
    world: str | World = DEFAULT_WORLD,
    n: int | None = None,
    save: bool = True,
    progress: bool = True,
    weights: str | Path | None = None,
    path: str | Path | None = None,
) -> dict:
    """Choose ``sensor``'s validated threshold in ``world`` on its validation split (its first ``n``
    frames; default all of :data:`~litterlab.detect.train.DEFAULT_SIZES`), at the world's T, with
    the world's detector (or the one trained into ``weights``, a what-if). Returns (and with ``save`` writes, to
    ``path`` or the shipped :func:`threshold_path`) the record: the grid, ``t``, ``f``, ``J`` and
    the choice."""
    from .detector import load_detector
    from .train import DEFAULT_SIZES, get_dataset, truth_and_logits

    wld = worlds.get(world)
    n = DEFAULT_SIZES["val"] if n is None else int(n)
    det = load_detector(sensor, path=weights, world=wld)
    val = get_dataset(sensor, "val", n, progress=progress, world=wld)
    gts, logits = truth_and_logits(det, val)
    shape = val.instance.shape[1:3]
    images = [confidence_image(det.instances(lg), shape) for lg in logits]
    objects = [[g.mask for g in frame] for frame in gts]
    t, f = rates(objects, list(val.instance < 0), images)
    info = look_information(t, f)
    k = int(np.flatnonzero(np.isclose(info, info.max(), rtol=1e-9, atol=0.0))[-1])
    rec = {
        "sensor": sensor,
        "world": wld.name,
        "temperature": det.temperature,
        "confidence": "litter (1 - P_background)",
        "split": "val",
        "n_frames": len(val),
        "n_objects": int(sum(len(o) for o in objects)),
        "criterion": "J(t, f) = (t - f) ln[t (1 - f) / (f (1 - t))], t and f clipped to [0.001, 0.999]",
        "grid": list(THRESHOLD_GRID),
        "t": t.tolist(),
        "f": f.tolist(),
        "information": info.tolist(),
        "threshold": THRESHOLD_GRID[k],
        "at_0.8": {"t": float(t[THRESHOLD_GRID.index(0.8)]), "f": float(f[THRESHOLD_GRID.index(0.8)])},
        "command": f"litterlab calibrate --sensor {sensor} --world {wld.name}",
    }
    if weights is not None:
        rec["weights"] = str(weights)  # a what-if's detector, not the world's
    if save:
        atomic_write_text(Path(path) if path else threshold_path(sensor, wld), json.dumps(rec, indent=1))
    return rec


def threshold_record(sensor: str, world: str | World = DEFAULT_WORLD, folder: str | Path | None = None) -> dict:
    """The record :func:`choose_threshold` wrote for ``sensor`` in ``world`` (grid, ``t``, ``f``,
    ``J``, the choice and the T it was chosen at; in ``folder``, a what-if's); one ``ValueError``
    naming the command when there is none."""
    path = threshold_path(sensor, world, folder)
    if not path.is_file():
        raise ValueError(
            f"no validated threshold for the {sensor} in the {worlds.get(world).name} world ({path}); "
            f"run `litterlab calibrate --sensor {sensor} --world {worlds.get(world).name}`"
        )
    return json.loads(path.read_text())


def threshold_at(sensor: str, world: str | World, temperature: float) -> float | None:
    """The validated threshold shipped for ``sensor`` in ``world`` if it was chosen at
    ``temperature`` (the detector's T it applies to), else None: none chosen yet, or chosen at
    another T."""
    if not threshold_path(sensor, world).is_file():
        return None
    rec = threshold_record(sensor, world)
    return float(rec["threshold"]) if math.isclose(float(rec["temperature"]), temperature) else None


def load_threshold(sensor: str, world: str | World = DEFAULT_WORLD, folder: str | Path | None = None) -> float:
    """The validated threshold chosen for ``sensor`` in ``world`` (:func:`choose_threshold`; in
    ``folder``, a what-if's)."""
    return float(threshold_record(sensor, world, folder)["threshold"])
