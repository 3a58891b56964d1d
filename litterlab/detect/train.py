"""Training on CPU, temperature choice and the test-split evaluation behind the model card.

``litterlab train --sensor camera|sonar`` renders the simulator's datasets if they are missing,
trains a :class:`UNet` on its sensor's loss (:mod:`.losses`: class-weighted cross-entropy, the
sonar's plus a soft Dice loss; litter covers well under 1 % of a sonar frame), keeps the
weights of the epoch with the lowest validation loss (early stopping), picks the temperature,
evaluates on the test split and writes ``data/models/SENSOR.pt`` and its card.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import torch

from .._util import validate as v
from .._util.io import atomic_write_text, ensure_folder
from ..sim.datasets import Dataset, default_path, make_dataset
from ..world import worlds
from ..world.sensors import check_sensor
from ..world.worlds import DEFAULT_WORLD, World
from . import postprocess as pp
from .detector import IN_CHANNELS, Detector, save_detector
from .evaluate import (
    average_precision,
    class_ids,
    coco_ap,
    ground_truth,
    match,
    match_litter,
    pr_curve,
    sonar_ap50_within,
)
from .instances import MIN_PIXELS
from .losses import LOSSES, LossRecipe, make_loss
from .model import UNet, to_input
from .rules import DETECTION_THRESHOLD

DEFAULT_SIZES = {"train": 1500, "val": 300, "test": 400}
#: What a training accepts: frames per split, and epochs.
SPLIT_SIZE_RANGE, EPOCH_RANGE = (1, 100_000), (1, 200)
#: Torch threads while training (``LITTERLAB_TRAIN_THREADS``, default every core). Training is
#: bit-identical for the same seed, data and thread count, across processes; another count sums
#: its reductions in another order (1 against 2 threads: weights 3e-7 apart after one epoch on
#: 48 frames), so the count is recorded in the card (``training.threads``).
TRAIN_THREADS = int(os.environ.get("LITTERLAB_TRAIN_THREADS", str(os.cpu_count() or 1)))
#: Epochs per sensor: the camera in coastal water was still improving at 8 (validation loss
#: 0.129, 0.120, 0.116 over epochs 6-8; AP50 0.624 at 8, 0.632 at 16); the sonar keeps 8 (under
#: its earlier loss 20 epochs gave AP50 0.307 against 0.270; under cross-entropy plus Dice the
#: paper world's validation loss was lowest at epoch 7 of 8, AP50 0.858; in the seabed world 20
#: epochs gave AP50 0.585 against 0.517, its validation loss flat at 0.40-0.41 from epoch 14:
#: README "Detection").
DEFAULT_EPOCHS = {"camera": 16, "sonar": 8}
#: Where a world's recipe departs from :data:`DEFAULT_EPOCHS` and the default masks, keyed by
#: (sensor, world): the seabed's sonar trains 20 epochs and chooses its mask level and smallest
#: instance on the validation split (``postprocess``; measured: AP50 0.616 against 0.517 at 8
#: epochs and the argmax masks, README "What the sonars miss").
WORLD_RECIPES: dict[tuple[str, str], dict[str, Any]] = {("sonar", "seabed"): {"epochs": 20, "postprocess": True}}
#: The card entries of a post-processing choice (:mod:`.postprocess`), kept by ``skip_training``.
POSTPROCESS_KEYS = ("mask_level", "min_pixels", "postprocess")
#: Temperatures tried when choosing ``T`` (eq. 3).
TEMPERATURES = (1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0)


def get_dataset(
    sensor: str, split: str, n: int, seed: int = 0, progress: bool = True, world: str | World = DEFAULT_WORLD
) -> Dataset:
    """The split from ``data/datasets/WORLD/`` if it holds at least ``n`` frames of that seed and
    world, else rendered."""
    name = worlds.get(world).name
    path = default_path(sensor, split, name)
    if path.is_file():
        try:
            ds = Dataset.load(path)
            if ds.seed == seed and ds.world == name and len(ds) >= n:
                return _head(ds, n)
        except ValueError as e:
            print(f"litterlab: {e}; rendering it again", file=sys.stderr)
    ds = make_dataset(sensor, split, n, seed=seed, progress=progress, world=name)
    ds.save(path)
    return ds


def _head(ds: Dataset, n: int) -> Dataset:
    keep = ds.objects[:, 0] < n
    return Dataset(
        ds.sensor, ds.split, ds.seed, ds.images[:n], ds.instance[:n], ds.label[:n], ds.objects[keep], ds.world
    )


@contextlib.contextmanager
def torch_threads(n: int) -> Iterator[None]:
    """Run the block with ``n`` torch threads, then restore the count it found (a loaded
    detector pins inference to :data:`~.detector.INFERENCE_THREADS`)."""
    before = torch.get_num_threads()
    torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def _epoch(model: UNet, opt, loss_fn, train: Dataset, batch: int, rng: np.random.Generator, bar) -> float:
    """One pass over ``train`` in shuffled batches, each mirrored port/starboard at random; the
    mean batch loss."""
    model.train()
    order = rng.permutation(len(train))
    losses = []
    for k in range(0, len(order), batch):
        idx = np.sort(order[k : k + batch])
        x, y = to_input(train.images[idx]), torch.as_tensor(train.label[idx].astype(np.int64))
        flip = torch.as_tensor(rng.uniform(size=len(idx)) < 0.5)  # mirror port/starboard
        x[flip], y[flip] = x[flip].flip(-1), y[flip].flip(-1)
        opt.zero_grad()
        batch_loss = loss_fn(model(x), y)
        batch_loss.backward()
        opt.step()
        losses.append(batch_loss.item())
        if bar is not None:
            bar.update(1)
            bar.set_postfix(loss=f"{np.mean(losses[-20:]):.3f}")
    return float(np.mean(losses))


def _val_loss(model: UNet, loss_fn, x_val: torch.Tensor, y_val: torch.Tensor, batch: int = 64) -> float:
    """The mean loss over the validation split's batches, the model in eval mode."""
    model.eval()
    with torch.inference_mode():
        losses = [
            float(loss_fn(model(x_val[k : k + batch]), y_val[k : k + batch])) for k in range(0, len(x_val), batch)
        ]
    return float(np.mean(losses))


def train_model(
    train: Dataset,
    val: Dataset,
    epochs: int = 8,
    batch: int = 16,
    lr: float = 2e-3,
    seed: int = 0,
    patience: int = 5,  # 2 ended a 20-epoch camera run at epoch 5 on two noisy validation epochs
    progress: bool = True,
    max_seconds: float | None = None,
    loss: LossRecipe | None = None,
    threads: int | None = None,
) -> tuple[UNet, dict]:
    """Train a U-Net; returns the best-on-validation model and the history.

    ``loss``: the recipe (:mod:`.losses`); default the sensor's :data:`~.losses.LOSSES` entry.
    ``threads``: torch threads while training (default :data:`TRAIN_THREADS`), recorded in the
    history; the same seed, data and count give the same weights bit for bit.
    """
    threads = TRAIN_THREADS if threads is None else threads
    with torch_threads(threads):  # restored after, also on an error
        torch.manual_seed(seed)
        rng = np.random.default_rng(seed)
        model = UNet(IN_CHANNELS[train.sensor])
        opt = torch.optim.Adam(model.parameters(), lr=lr)
        sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=max(epochs, 1))
        recipe = LOSSES[train.sensor] if loss is None else loss
        loss_fn = make_loss(recipe, train.label)
        x_val, y_val = to_input(val.images), torch.as_tensor(val.label.astype(np.int64))
        history: dict[str, Any] = {"train_loss": [], "val_loss": [], "epoch_s": [], "loss": recipe.describe()}
        best, best_state, bad = math.inf, None, 0
        t_start = time.perf_counter()
        bar = None
        if progress:
            from tqdm.auto import tqdm

            total = epochs * math.ceil(len(train) / batch)
            bar = tqdm(total=total, desc=f"train {train.sensor}", unit="batch", file=sys.stderr)
        for _ in range(epochs):
            t0 = time.perf_counter()
            mean_loss = _epoch(model, opt, loss_fn, train, batch, rng, bar)
            sched.step()
            v = _val_loss(model, loss_fn, x_val, y_val)
            history["train_loss"].append(mean_loss)
            history["val_loss"].append(v)
            history["epoch_s"].append(time.perf_counter() - t0)
            if v < best - 1e-4:
                best, bad = v, 0
                best_state = {k: t.clone() for k, t in model.state_dict().items()}
            else:
                bad += 1
                if bad >= patience:
                    break
            if max_seconds is not None and time.perf_counter() - t_start > max_seconds:
                break
        if bar is not None:
            bar.close()
        if best_state is not None:
            model.load_state_dict(best_state)
        history["epochs"] = len(history["val_loss"])
        history["best_epoch"] = int(np.argmin(history["val_loss"])) + 1
        history["train_s"] = time.perf_counter() - t_start
    history["threads"] = threads
    return model.eval(), history


#: Overlap at which a detection counts as right when choosing ``T``. Sonar litter is a few cells
#: across, where a one-cell boundary shift halves the IoU; what the map needs is that a kept
#: detection lies on the object, so the choice of ``T`` uses a lenient 0.25 (AP keeps COCO's).
CALIBRATION_IOU = 0.25


def truth_and_logits(det: Detector, ds: Dataset, batch: int = 32):
    """Ground-truth objects of every frame of ``ds`` and the detector's logits for them (the
    network runs once; instances at any ``T`` follow from the logits)."""
    gts = [ground_truth(ds.instance[i], ds.label[i], i, det.classes) for i in range(len(ds))]
    logits = np.concatenate([det.logits(ds.images[k : k + batch]) for k in range(0, len(ds), batch)])
    return gts, logits


def choose_temperature(
    det: Detector, val: Dataset, temperatures=TEMPERATURES, truth: tuple | None = None
) -> tuple[float, dict]:
    """``T >= 1`` with the lowest Brier score of the instances' class score against being right
    (IoU >= :data:`CALIBRATION_IOU` with an object of that class) on the validation split: the
    confidence the paper's rule thresholds at 0.8 should read as a probability of being right,
    which is what raising T "to degrade the over-confident detections a simulator gives" (paper
    §III-A) asks for. The same T serves both detection rules. ``truth``: the split's
    :func:`truth_and_logits` if already at hand, as for :func:`evaluate`."""
    gts, logits = truth if truth is not None else truth_and_logits(det, val)
    brier: dict[float, float] = {}
    for t in temperatures:
        dets = [det.instances(lg, t) for lg in logits]
        parts = [match(gts, dets, c, CALIBRATION_IOU) for c in class_ids(det.classes)]
        s = np.concatenate([p[0] for p in parts])
        tp = np.concatenate([p[1] for p in parts])
        brier[t] = float(np.mean((s - tp) ** 2)) if s.size else math.inf
    best = min(brier, key=lambda t: brier[t])
    return best, brier


def evaluate(det: Detector, test: Dataset, temperatures: tuple[float, ...], truth: tuple | None = None) -> dict:
    """AP (COCO), PR curves, confidence histograms and the share above 0.8, per temperature.

    ``truth``: the split's :func:`truth_and_logits` if already at hand (or logits of a variant
    of the network's, as the diagnosis scripts pass), so the network does not run again."""
    shape = test.images.shape[1:3]
    gts, logits = truth_and_logits(det, test) if truth is None else truth
    out = {}
    for t in temperatures:
        dets = [det.instances(lg, t) for lg in logits]
        res: dict[str, Any] = {"coco": coco_ap(gts, dets, shape, det.classes), "classes": {}}
        all_scores = np.array([d.score for ds in dets for d in ds])
        for c, name in class_ids(det.classes).items():
            s, tp, n_gt = match(gts, dets, c)
            p, r, thr = pr_curve(s, tp, n_gt)
            s25, tp25, _ = match(gts, dets, c, CALIBRATION_IOU)
            p25, r25, _ = pr_curve(s25, tp25, n_gt)
            res["classes"][name] = {
                "n_gt": n_gt,
                "n_det": int(s.size),
                "ap50_own": average_precision(p, r),
                "ap25_own": average_precision(p25, r25),
                "precision": p.tolist(),
                "recall": r.tolist(),
                "threshold": thr.tolist(),
                "scores_tp": s[tp].tolist(),
                "scores_fp": s[~tp].tolist(),
            }
        litter = np.array([d.litter for ds in dets for d in ds])
        res["share_above_threshold"] = float((all_scores >= DETECTION_THRESHOLD).mean()) if all_scores.size else 0.0
        res["litter_share_above_threshold"] = float((litter >= DETECTION_THRESHOLD).mean()) if litter.size else 0.0
        s, tp, _ = match_litter(gts, dets, CALIBRATION_IOU)
        kept = s >= DETECTION_THRESHOLD
        res["litter_precision_kept"] = float(tp[kept].mean()) if kept.any() else 0.0
        res["n_detections"] = int(all_scores.size)
        tp_scores = np.concatenate([res["classes"][n]["scores_tp"] for n in det.classes])
        res["share_tp_above_0.9"] = float((tp_scores >= 0.9).mean()) if tp_scores.size else 0.0
        if det.sensor == "sonar":
            res["ap50_within"] = sonar_ap50_within(gts, dets, shape[0])
        out[str(t)] = res
    return out


def _inference_ms(det: Detector, x: np.ndarray, n: int = 20) -> float:
    """Milliseconds per frame of ``det`` on the frame ``x[0]`` (a warm-up call first), the
    mean of ``n`` calls."""
    with torch.inference_mode():
        det.logits(x)
        t1 = time.perf_counter()
        for _ in range(n):
            det(x[0])
        return (time.perf_counter() - t1) / n * 1e3


def _chosen_masks(classes: tuple[str, ...], val: Dataset, truth: tuple) -> dict[str, Any]:
    """The card entries of the mask level and smallest instance chosen on ``val`` (its
    :func:`truth_and_logits` ``truth``) by AP50 (:mod:`.postprocess`): ``mask_level`` and
    ``min_pixels`` where they differ from the defaults, and the grid under ``postprocess``."""
    rows = pp.grid(classes, {"val": truth}, val.images.shape[1:3])
    best = pp.choose(rows)
    out: dict[str, Any] = {"postprocess": {"chosen_on": "val", "by": "AP50", "grid": rows}}
    if best["level"] is not None:
        out["mask_level"] = best["level"]
    if best["min_pixels"] != MIN_PIXELS:
        out["min_pixels"] = best["min_pixels"]
    return out


def recipe(sensor: str, world: str | World = DEFAULT_WORLD) -> dict[str, Any]:
    """The training recipe of ``sensor`` in ``world``: ``epochs`` and ``postprocess`` (whether
    the masks are chosen on the validation split), :data:`WORLD_RECIPES` over the defaults."""
    name = worlds.get(world).name
    return {"epochs": DEFAULT_EPOCHS[sensor], "postprocess": False, **WORLD_RECIPES.get((sensor, name), {})}


def _checked(sizes: dict | None, epochs: int, out: str | Path | None) -> tuple[dict[str, int], int]:
    """A training's frames per split (the defaults filled in) and epochs, checked, and its ``out``."""
    sizes = {k: v.positive_int(f"n_{k}", n, *SPLIT_SIZE_RANGE) for k, n in {**DEFAULT_SIZES, **(sizes or {})}.items()}
    if out is not None and Path(out).suffix != ".pt":
        raise ValueError(f"out must name a .pt file (its card goes beside it as .json), got {str(out)!r}")
    if out is not None:
        ensure_folder(out)  # made now, or refused before minutes of training
    return sizes, v.positive_int("epochs", epochs, *EPOCH_RANGE)


def train_detector(
    sensor: str,
    sizes: dict | None = None,
    epochs: int | None = None,
    seed: int = 0,
    progress: bool = True,
    save: bool = True,
    max_seconds: float | None = None,
    skip_training: bool = False,
    world: str | World = DEFAULT_WORLD,
    postprocess: bool | None = None,
    out: str | Path | None = None,
) -> tuple[Detector, dict]:
    """The whole recipe behind ``litterlab train``: data, training, evaluation, card, files.

    ``out``: write the weights and card to this ``.pt`` path (a what-if, beside the shipped
    detector) instead of the world's files; the world's test evaluation is then left alone.

    Trains on ``world``'s frames and writes that world's weights. The detector runs at the
    world's T (:attr:`~litterlab.world.worlds.World.temperature`); the T that the validation
    Brier score would choose is recorded in the card beside it (``temperature_brier``), and the
    test split is evaluated at T = 1 and at the world's T. ``skip_training`` keeps the shipped
    weights (and their recorded training history) and redoes only the evaluation and the card.
    ``epochs=None`` and ``postprocess=None``: the world's :func:`recipe` (``postprocess=None``
    under ``skip_training``: the shipped card's choice is kept).

    ``postprocess`` (a litter-only detector: the sonar's) chooses the mask level and smallest
    instance on the validation split by AP50 (:mod:`.postprocess`) and writes them into the card
    (``mask_level``, ``min_pixels``, and the grid under ``postprocess``), which the detector then
    follows, test evaluation included. Without it a retrained detector takes the default masks,
    and ``skip_training`` keeps the shipped card's choice.
    """
    wld = worlds.get(world)
    classes = tuple(wld.classes[check_sensor(sensor)])
    own = recipe(sensor, wld)
    sizes, epochs = _checked(sizes, own["epochs"] if epochs is None else epochs, out)  # before any frame
    postprocess = (own["postprocess"] and not skip_training) if postprocess is None else postprocess
    if postprocess:
        pp.check_litter_only(classes)
    splits = ("val", "test") if skip_training else ("train", "val", "test")
    data: dict[str, Dataset] = {
        s: get_dataset(sensor, s, sizes[s], seed=seed, progress=progress, world=wld) for s in splits
    }
    t0 = time.perf_counter()
    if skip_training:
        from .detector import load_detector

        old = load_detector(sensor, world=wld)
        model, history = old.model, old.card["training"]
        train_minutes = old.card.get("train_minutes")
    else:
        model, history = train_model(
            data["train"], data["val"], epochs=epochs, seed=seed, progress=progress, max_seconds=max_seconds
        )
        train_minutes = (time.perf_counter() - t0) / 60
    # the network runs on the validation split once: its logits do not depend on the card's masks
    val_truth = truth_and_logits(Detector(sensor, model, 1.0, classes=classes), data["val"])
    if postprocess:
        kept = _chosen_masks(classes, data["val"], val_truth)
    else:  # a retrained detector takes the default masks; retabling keeps the card's choice
        kept = {k: old.card[k] for k in POSTPROCESS_KEYS if k in old.card} if skip_training else {}
    det = Detector(sensor, model, 1.0, card=kept, classes=classes)
    t_best, brier = choose_temperature(det, data["val"], truth=val_truth)
    det.temperature = float(wld.temperature[sensor])
    ev = evaluate(det, data["test"], tuple(dict.fromkeys((1.0, det.temperature))))
    infer_ms = _inference_ms(det, data["test"].images[:1])
    card: dict[str, Any] = {
        "sensor": sensor,
        "architecture": f"U-Net widths {list(model.widths)}",
        "parameters": int(sum(p.numel() for p in model.parameters())),
        "dataset": {
            "seed": seed,
            "sizes": {
                s: (len(data[s]) if s in data else sizes[s]) for s in [*splits, *(["train"] if skip_training else [])]
            },
            "command": f"litterlab dataset --sensor {sensor} --split SPLIT --n N --seed {seed} --world {wld.name}",
        },
        "image_shape": list(data["test"].images.shape[1:3]),
        "training": dict(history.items()),
        "train_minutes": train_minutes,
        "world": wld.name,
        "classes": list(det.classes),
        "temperature": det.temperature,
        "temperature_brier": t_best,
        "temperature_brier_val": {str(k): v for k, v in brier.items()},
        "metrics": {
            t: {
                "AP50": r["coco"]["all"]["AP50"],
                "AP": r["coco"]["all"]["AP"],
                "per_class": {n: {**r["coco"][n], "AP25": r["classes"][n]["ap25_own"]} for n in det.classes},
                "share_above_0.8": r["share_above_threshold"],
                "litter_share_above_0.8": r["litter_share_above_threshold"],
                "litter_precision_kept": r["litter_precision_kept"],
                "share_tp_above_0.9": r["share_tp_above_0.9"],
                "n_detections": r["n_detections"],
                **({"AP50_within_m": r["ap50_within"]} if "ap50_within" in r else {}),
            }
            for t, r in ev.items()
        },
        "inference_ms_per_frame": infer_ms,
        "torch": torch.__version__,
        **kept,
    }
    for r in card["metrics"].values():
        for cls in r["per_class"].values():
            cls.pop("precision_at_iou50", None)
    det.card = card
    if save:
        _write(det, ev, wld, out)
    return det, card


def _write(det: Detector, ev: dict, wld: World, out: str | Path | None) -> None:
    """The weights and card at ``out``, else the world's, with its test evaluation."""
    if out is not None:
        save_detector(det, path=Path(out))
        return
    save_detector(det, world=wld)
    atomic_write_text(wld.evaluation_path(det.sensor), json.dumps(ev))
