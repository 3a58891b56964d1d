"""``litterlab infer-t``: infer the paper's T once, on scene 1, in the paper's world (or, with
``--weights``, the same fit for a what-if detector)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ._common import weights, what_if_phrases


def add(sub) -> None:
    p = sub.add_parser(
        "infer-t",
        help="infer the paper's (T_camera, T_sonar) on scene 1"
        " (a model-persistent grid, then a pipeline stage where one is set; resumable)",
    )
    p.add_argument("--workers", type=int, default=1, help="local processes (default 1)")
    p.add_argument(
        "--weights",
        type=weights,
        default=None,
        metavar="SENSOR=PATH.pt[,...]",
        help="a what-if: run the same fit for this detector (`litterlab train --out PATH.pt`) in the world's "
        "detector's place; needs --tables and --out",
    )
    p.add_argument(
        "--tables",
        metavar="DIR",
        help="the what-if's sweep records, which `litterlab calibrate --weights PATH.pt --out DIR` wrote there",
    )
    p.add_argument(
        "--out", metavar="FILE.json", help="where the what-if's fit goes (the shipped fit stays the shipped detectors')"
    )
    p.add_argument("--recompute", action="store_true", help="run the fit again even where its record's key is current")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..experiments.runner import check_workers
    from ..experiments.temperature import CAP, NEVER, fit_path, infer_temperature

    check_workers(args.workers)  # before the grid's caches are read
    path = Path(args.out) if args.out else fit_path()
    before = path.stat().st_mtime_ns if path.is_file() else None
    fit = infer_temperature(
        progress=not args.quiet,
        workers=args.workers,
        weights=args.weights,
        tables=args.tables,
        out=args.out,
        recompute=args.recompute,
    )
    best, model, pipe, grid = fit["best"], fit["model"]["best"], fit["pipeline"], fit["grid"]
    searched = f"the model stage's {len(grid['camera'])} x {len(grid['sonar'])} grid"
    if pipe is not None:
        searched = (
            f"the pipeline stage over T_sonar {', '.join(f'{t:g}' for t in pipe['T_sonar'])}, after {searched} "
            f"picked ({model['T_camera']:g}, {model['T_sonar']:g}) at loss {model['loss']:.3f}"
        )
    detectors = what_if_phrases({}, args.weights, None)
    written = f"{path} (a what-if{detectors})" if args.weights else str(path)
    kept = before is not None and path.is_file() and path.stat().st_mtime_ns == before
    verb = "kept" if kept else "wrote"
    if kept:
        written += ", current: its key matches the settings, sweep records and weights (--recompute runs it again)"
    print(
        f"{verb} {written}: T_camera = {best['T_camera']:g}, T_sonar = {best['T_sonar']:g} "
        f"(loss {best['loss']:.3f}; {searched})"
    )
    for name, r in best["residuals"].items():
        print(f"  residual {name}: {r:+.3f}")
    for label, m in best["medians"].items():
        dist = (
            f"{m['distance']:.1f} m" if m["distance"] < NEVER else f"never within {CAP:g} m ({NEVER:g} m in the loss)"
        )
        print(f"  {label}: median distance to find all {dist}, found by 27 m {m['by_27']:g}")
    return 0
