"""``litterlab train``: train a sensor's segmenter on the simulator's data (CPU, minutes)."""

from __future__ import annotations

import argparse

from ..world.sensors import SENSORS
from ._common import add_world


def add(sub) -> None:
    # The defaults live in litterlab.detect.train (it loads torch, so --help does not read them).
    p = sub.add_parser("train", help="train a segmenter on the simulator's data (CPU: 12-45 min on 2 cores)")
    p.add_argument("--sensor", choices=tuple(SENSORS), required=True, help="the sensor whose segmenter to train")
    p.add_argument("--epochs", type=int, default=None, help="default: the sensor's in this world (detect.train.recipe)")
    p.add_argument(
        "--seed", type=int, default=0, help="the splits' frames and the training's torch seed (default 0, as shipped)"
    )
    p.add_argument("--n-train", type=int, default=None, help="training frames (default: detect.train.DEFAULT_SIZES)")
    p.add_argument("--n-val", type=int, default=None, help="validation frames (default: DEFAULT_SIZES)")
    p.add_argument("--n-test", type=int, default=None, help="test frames (default: DEFAULT_SIZES)")
    p.add_argument(
        "--skip-training",
        action="store_true",
        help="keep the shipped weights; redo only the choice of T, the evaluation and the card",
    )
    p.add_argument(
        "--postprocess",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="sonar: choose the mask level and smallest instance on the validation split (AP50), into the card "
        "(default: the world's recipe, detect.train.recipe; under --skip-training the card's choice is kept)",
    )
    p.add_argument(
        "--out",
        default=None,
        metavar="PATH.pt",
        help="write the weights and card here (a what-if) instead of the world's shipped files",
    )
    add_world(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..detect.train import train_detector

    sizes = {k: n for k, n in (("train", args.n_train), ("val", args.n_val), ("test", args.n_test)) if n is not None}
    det, card = train_detector(
        args.sensor,
        sizes,
        epochs=args.epochs,
        seed=args.seed,
        progress=not args.quiet,
        skip_training=args.skip_training,
        world=args.world,
        postprocess=args.postprocess,
        out=args.out,
    )
    m = card["metrics"]
    if args.out is not None:
        print(
            f"wrote {args.out} and its card; the shipped {args.sensor} detector is unchanged (its tables: "
            f"`litterlab calibrate --sensor {args.sensor} --world {args.world} --weights {args.out} --out DIR`)"
        )
    print(
        f"{args.sensor} ({args.world} world): trained {card['training']['epochs']} epochs in "
        f"{card['train_minutes']:.1f} min; T = {det.temperature:g} (the world's; by validation Brier score "
        f"{card['temperature_brier']:g})"
    )
    if "postprocess" in card:
        level = card.get("mask_level")
        print(
            f"  masks: {'the argmax of all classes' if level is None else f'litter probability > {level:g}'}, "
            f">= {det.min_pixels} cells (chosen on the validation split by AP50)"
        )
    for t, r in m.items():
        per = ", ".join(
            f"{c} {r['per_class'][c]['AP50']:.3f} (AP25 {r['per_class'][c]['AP25']:.3f})" for c in r["per_class"]
        )
        print(
            f"  T={t}: AP50 {r['AP50']:.3f} ({per}), AP {r['AP']:.3f}, detections >= 0.8: "
            f"{100 * r['share_above_0.8']:.0f} %, true ones >= 0.9: {100 * r['share_tp_above_0.9']:.0f} %"
        )
        if "AP50_within_m" in r:
            within = ", ".join(f"{k} m {v['AP50']:.3f}" for k, v in r["AP50_within_m"].items())
            print(f"    AP50 within {within}")
    return 0
