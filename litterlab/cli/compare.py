"""``litterlab compare``: planners side by side over scenes and seeds (model mode by default)."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from ..detect.rules import RULES
from ..episode.loop import MAX_DISTANCE
from ..episode.measurement import MEASUREMENTS
from ..experiments.comparison import STRATEGIES
from ..experiments.settings import N_SEEDS
from ..mapping.observe import DEFAULT_EVIDENCE
from ..world.specs import SCENE_SPECS
from ._common import (
    add_evidence,
    add_rates,
    add_what_if,
    add_world,
    folder_tables,
    json_line,
    mismatch_notes,
    what_if_phrases,
)


def add(sub) -> None:
    p = sub.add_parser("compare", help="planners side by side over scenes and seeds (model mode by default)")
    p.add_argument(
        "--scenes",
        default="scene1,scene2,random:5",
        help=f"comma-separated, each {SCENE_SPECS} (default scene1,scene2,random:5)",
    )
    p.add_argument(
        "--strategies",
        default=",".join(STRATEGIES),
        help=f"comma-separated planner names (default {','.join(STRATEGIES)})",
    )
    p.add_argument("--seeds", type=int, default=N_SEEDS, help=f"seeds 0..N-1 per scene and planner (default {N_SEEDS})")
    p.add_argument("--sensors", default="camera,sonar", help="comma-separated: camera, sonar (default both)")
    p.add_argument(
        "--max-distance", type=float, default=MAX_DISTANCE, help=f"episode cap in m (default {MAX_DISTANCE:g})"
    )
    p.add_argument(
        "--measurement",
        choices=MEASUREMENTS,
        default=MEASUREMENTS[0],
        help="model (default), model-persistent, or pipeline: every sample rendered and segmented (tens of seconds "
        "an episode here)",
    )
    p.add_argument(
        "--rule", choices=RULES, default=None, help="what counts as a detection (episode --rule); default the world's"
    )
    add_what_if(p)
    add_rates(p)
    add_evidence(p)
    p.add_argument("--workers", type=int, default=1, help="local processes (default 1)")
    add_world(p)
    p.add_argument("--json", action="store_true", help="print one JSON object (and draw no progress bar)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..experiments.comparison import compare, ratio_table, summarise
    from ..planning.factory import make_planner
    from ..world.specs import resolve_scene
    from ..world.worlds import get

    try:
        scenes = [s for spec in args.scenes.split(",") for s in resolve_scene(spec)]
    except ValueError as e:
        raise ValueError(f"--scenes: {e}") from None
    names = args.strategies.split(",")
    for n in names:
        try:
            make_planner(n)
        except ValueError as e:
            raise ValueError(f"--strategies: {e}") from None
    models, files = folder_tables(args)
    if args.measurement == "pipeline":  # elsewhere compare refuses --weights
        for line in mismatch_notes(args.weights, models, args.sensors):
            print(f"litterlab: note: {line}", file=sys.stderr)
    rows = compare(
        scenes,
        names,
        seeds=args.seeds,  # a count, checked by compare (the line names --seeds: Parser.as_option)
        sensors=args.sensors.split(","),
        progress=not (args.json or args.quiet),
        max_distance=args.max_distance,
        workers=args.workers,
        world=args.world,
        rule=args.rule,
        measurement=args.measurement,
        models=models,
        weights=args.weights,
        rates=args.rates,
        evidence=args.evidence,
        temperatures=tuple(sorted((args.temperatures or {}).items())),
    )
    summary = summarise(rows)
    if args.json:
        out: dict[str, Any] = {"summary": summary, "ratios": ratio_table(summary) if "lawnmower" in names else []}
        if files:
            out["tables"] = files
        if args.weights:
            out["weights"] = dict(args.weights)
        if args.rates:
            out["rates_hz"] = dict(args.rates)
        if args.evidence != DEFAULT_EVIDENCE:
            out["evidence"] = args.evidence
        if args.temperatures:
            out["temperatures"] = dict(args.temperatures)
        print(json_line(out))
        return 0
    seeds = "seed 0" if args.seeds == 1 else f"seeds 0-{args.seeds - 1}"
    how = {
        "model": "model mode (each z drawn from the tables, no frames rendered)",
        "model-persistent": "persistent model mode (one draw per object or floor voxel and table cell)",
        "pipeline": "pipeline mode (every sample rendered, segmented and thresholded)",
    }[args.measurement]
    rule = args.rule or get(args.world).rule
    tables = what_if_phrases(files, args.weights, args.rates, args.evidence)
    print(
        f"{args.world} world, {how}, rule {rule}{tables}, sensors {args.sensors}, {seeds}, episodes capped at "
        f"{args.max_distance:g} m"
    )
    print(f"{'scene':<12} {'strategy':<20} {'median m':>9} {'IQR m':>15} {'all found':>10}  false finds [IQR]")
    for s in summary:
        print(
            f"{s['scene']:<12} {s['strategy']:<20} {_m(s['median']):>9} {_m(s['q1']):>7}-{_m(s['q3']):<7} "
            f"{s['all_found']:>5}/{s['n']}  {_false_text(s['false_finds'])}"
        )
    if args.measurement != "pipeline" and any((s["false_finds"] or {}).get("q3") for s in summary):
        print("(false finds: the model modes draw each floor voxel's false alarms from the tables; README)")
    if "lawnmower" in names and len(names) > 1:
        print("\nmedian distance to find all, relative to the lawnmower:")
        base = {s["scene"]: s["median"] for s in summary if s["strategy"] == "lawnmower"}
        for r in ratio_table(summary):
            print(f"  {r['scene']:<12} {r['strategy']:<20} {_ratio_text(r['ratio'], r['median'], base[r['scene']])}")
    return 0


def _m(x: float) -> str:
    """A distance in the table's metres, ``never`` where it never happened (as the results tables say)."""
    return f"{x:.1f}" if math.isfinite(x) else "never"


def _false_text(q: dict | None) -> str:
    """The false finds' median and IQR as the table reads them (``-`` where none were counted)."""
    from ..experiments.stats import count_text

    return "-" if q is None else count_text((q["q1"], q["median"], q["q3"]))


def _ratio_text(x: float, median: float, base: float) -> str:
    """A ratio as the line reads it: the number, and what it means where a median is never."""
    if math.isinf(median) and math.isinf(base):
        return "neither finds all"
    if math.isinf(base):
        return "0.00 (only the lawnmower never finds all)"
    if math.isinf(median):
        return "inf (only this strategy never finds all)"
    return f"{x:.2f}"
