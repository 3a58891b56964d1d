"""``litterlab calibrate``: learn a sensor's t_hat/f_hat tables from sweeps (paper §III-B)."""

from __future__ import annotations

import argparse

from ..experiments.calibration import CALIBRATION_SEEDS
from ..world.sensors import SENSORS
from ._common import add_world


def add(sub) -> None:
    p = sub.add_parser(
        "calibrate",
        help="learn a sensor's t_hat/f_hat tables from sweeps (paper III-B)",
        description="Learn a sensor's t_hat/f_hat tables from sweeps (paper III-B) and write them over the world's "
        "shipped ones (data/worlds/WORLD/sensor_models/, results/; git restores those), or into --out DIR.",
    )
    p.add_argument("--sensor", choices=tuple(SENSORS), required=True, help="the sensor whose tables to learn")
    p.add_argument(
        "--seeds",
        default=",".join(map(str, CALIBRATION_SEEDS)),
        help="one target-present and one empty sweep per seed and class (default %(default)s, as shipped)",
    )
    add_world(p)
    p.add_argument(
        "--from-sweep",
        action="store_true",
        help="render nothing: rebin the tables from the shipped sweep record at the world's T",
    )
    p.add_argument(
        "--val-frames",
        type=int,
        default=None,
        help="validation frames the validated rule's threshold is chosen on (default: the whole split)",
    )
    p.add_argument(
        "--weights",
        metavar="PATH.pt",
        help="calibrate this detector (a what-if, `litterlab train --out PATH.pt`) instead of the world's; needs --out",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        help="write the tables, sweep record and threshold into this folder instead of over the shipped ones "
        "(`litterlab episode --tables DIR` reads them)",
    )
    p.add_argument(
        "--paint",
        default="index",
        metavar="index|cycle|K",
        help="the camera's sweep targets: index (default, as shipped: object 0's colour), cycle (the k-th seed's "
        "in its class's colour k mod 4, a what-if) or K (every one in colour K); other than index needs --out",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..experiments.calibration import calibrate, output_paths

    try:
        seeds = tuple(int(x) for x in args.seeds.split(","))
    except ValueError:
        raise ValueError(f"--seeds must be comma-separated integers, got {args.seeds!r}") from None
    models = calibrate(
        args.sensor,
        seeds,
        progress=not args.quiet,
        world=args.world,
        from_sweep=args.from_sweep,
        val_frames=args.val_frames,
        weights=args.weights,
        out=args.out,
        paint=args.paint,
    )
    written = output_paths(args.sensor, args.world, args.out)["tables"]
    for rule, m in models.items():
        n_tp = 0 if m.counts_tp is None else int(m.counts_tp.sum())
        n_fp = 0 if m.counts_fp is None else int(m.counts_fp.sum())
        print(
            f"wrote {written[rule]} (rule {rule}): {m}; t_hat >= 0.5 "
            f"straight ahead out to {m.reach_ahead():.1f} m, {n_tp} target-present frames, {n_fp} background samples"
        )
    return 0
