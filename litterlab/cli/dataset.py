"""``litterlab dataset``: render a synthetic training set (frames and instance masks)."""

from __future__ import annotations

import argparse

from ..sim.datasets import SPLITS
from ..world.sensors import SENSORS
from ._common import add_world


def add(sub) -> None:
    p = sub.add_parser("dataset", help="render a synthetic training set (frames + instance masks)")
    p.add_argument("--sensor", choices=tuple(SENSORS), required=True, help="the sensor whose frames to render")
    p.add_argument("--split", choices=tuple(SPLITS), required=True, help="which split (each draws its own scenes)")
    p.add_argument("--n", type=int, required=True, help="number of frames")
    p.add_argument("--seed", type=int, default=0, help="the scenes, poses and noise drawn (default 0)")
    p.add_argument("--out", help="output .npz (default data/datasets/WORLD/SENSOR_SPLIT.npz)")
    add_world(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from .._util.io import ensure_folder
    from ..sim.datasets import default_path, make_dataset

    if args.out:  # before the frames are rendered (minutes for a training split)
        if not args.out.endswith(".npz"):
            raise ValueError(f"--out: a dataset is an .npz file, got {args.out}")
        ensure_folder(args.out)
    ds = make_dataset(args.sensor, args.split, args.n, seed=args.seed, progress=not args.quiet, world=args.world)
    path = ds.save(args.out or default_path(args.sensor, args.split, args.world))
    n_obj = len(ds.objects)
    print(
        f"wrote {path}: {len(ds)} {args.sensor} frames, {n_obj} objects, "
        f"{int((ds.instance.reshape(len(ds), -1).max(axis=1) < 0).sum())} frames with no object in view"
    )
    return 0
