"""``litterlab figures``: draw the paper's figures into ``figures/`` from the cached experiments."""

from __future__ import annotations

import argparse

from ..world.worlds import WORLDS


def add(sub) -> None:
    p = sub.add_parser("figures", help="draw the paper's figures into figures/ (cached experiments)")
    p.add_argument("--only", help="comma-separated figure names (see --list)")
    p.add_argument("--list", action="store_true", help="list the registered figures")
    p.add_argument("--recompute", action="store_true", help="rerun the experiments instead of using the cached results")
    p.add_argument("--out", help="output folder (default figures/, the seabed world's in figures/seabed/)")
    p.add_argument("--world", choices=tuple(WORLDS), default=None, help="draw one world's figures (default: both)")
    p.add_argument(
        "--workers", type=int, default=None, help="processes for recomputed experiments (default 1; e.g. 2 on 2 cores)"
    )
    p.add_argument(
        "--dask",
        help="recompute on a Dask cluster: a scheduler address, or 'local' for a LocalCluster of --workers workers",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar (a recompute's episodes)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..viz.figures import REGISTRY, make_figures

    if args.list:
        for spec in REGISTRY.values():
            print(f"{spec.name:<28} {spec.caption}")
        return 0
    for option, given in (("--dask", args.dask), ("--workers", args.workers)):
        if given is not None and not args.recompute:  # drawing from the caches runs no episode
            raise ValueError(f"{option} runs a recompute: give --recompute too")
    only = args.only.split(",") if args.only else None
    written = make_figures(
        only,
        recompute=args.recompute,
        out=args.out,
        workers=1 if args.workers is None else args.workers,
        dask=args.dask,
        world=args.world,
        progress=not args.quiet,
    )
    for p in written:
        print(p)
    return 0
