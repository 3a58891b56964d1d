"""``litterlab infer-t``: infer the paper's T once, on scene 1, in the paper's world."""

from __future__ import annotations

import argparse


def add(sub) -> None:
    p = sub.add_parser(
        "infer-t",
        help="infer the paper's (T_camera, T_sonar) on scene 1"
        " (a model-persistent grid, then a pipeline stage where one is set; resumable)",
    )
    p.add_argument("--workers", type=int, default=1, help="local processes (default 1)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..experiments.runner import check_workers
    from ..experiments.temperature import fit_path, infer_temperature

    check_workers(args.workers)  # before the grid's caches are read
    fit = infer_temperature(progress=not args.quiet, workers=args.workers)
    best, model, pipe, grid = fit["best"], fit["model"]["best"], fit["pipeline"], fit["grid"]
    searched = f"the model stage's {len(grid['camera'])} x {len(grid['sonar'])} grid"
    if pipe is not None:
        searched = (
            f"the pipeline stage over T_sonar {', '.join(f'{t:g}' for t in pipe['T_sonar'])}, after {searched} "
            f"picked ({model['T_camera']:g}, {model['T_sonar']:g}) at loss {model['loss']:.3f}"
        )
    print(
        f"wrote {fit_path()}: T_camera = {best['T_camera']:g}, T_sonar = {best['T_sonar']:g} "
        f"(loss {best['loss']:.3f}; {searched})"
    )
    for name, r in best["residuals"].items():
        print(f"  residual {name}: {r:+.3f}")
    for label, m in best["medians"].items():
        print(f"  {label}: median distance to find all {m['distance']:.1f} m, found by 27 m {m['by_27']:g}")
    return 0
