"""``litterlab episode``: run one search episode and report when each object was found."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..detect.rules import DETECTION_THRESHOLD, RULES
from ..episode.loop import MAX_DISTANCE
from ..episode.measurement import MEASUREMENTS
from ..mapping.voxelmap import PAPER_BOUNDS
from ..planning.active import TRAVEL, TRAVEL_D0, TRAVEL_LAMBDA, UTILITIES
from ..planning.base import LANE_SPACING, PAPER_ALPHA, PAPER_N_YAW, PAPER_SPACING
from ..world.specs import SCENE_SPECS
from ._common import (
    add_evidence,
    add_rates,
    add_what_if,
    add_world,
    bounds,
    folder_tables,
    json_line,
    mismatch_notes,
    scene,
    what_if_phrases,
)


def add(sub) -> None:
    p = sub.add_parser("episode", help="run one search episode and report when each object was found")
    p.add_argument(
        "--scene",
        default="scene1",
        help=f"{SCENE_SPECS} (survey: AREA x the paper's area, 4, 16, 64; default scene1)",
    )
    p.add_argument(
        "--planner",
        default=None,
        help="lawnmower, or active[-paper|-informative|-gain][-exp|-relative][-hN], e.g. active-h3-relative "
        "(default: the world's, active-paper: eq. 6 as the paper writes it)",
    )
    p.add_argument("--sensors", default="camera,sonar", help="comma-separated: camera, sonar (default both)")
    add_rates(p)
    add_evidence(p)
    _planner_options(p)
    p.add_argument("--seed", type=int, default=0, help="the episode's seed: sensor noise and detections (default 0)")
    p.add_argument(
        "--measurement",
        choices=MEASUREMENTS,
        default=MEASUREMENTS[0],
        help="model: draw detections from the sensor tables; pipeline: render, segment and threshold every "
        "sample; model-persistent: one draw per object and geometry cell (default model)",
    )
    p.add_argument(
        "--rule",
        choices=RULES,
        default=None,
        help=f"what counts as a detection: class score >= {DETECTION_THRESHOLD:g} (paper), litter confidence >= "
        f"{DETECTION_THRESHOLD:g} (litter), or "
        "litter confidence >= the threshold chosen on validation (validated); default the world's",
    )
    add_world(p)
    add_what_if(p)
    p.add_argument(
        "--max-distance",
        type=float,
        default=MAX_DISTANCE,
        help=f"stop after this distance (m, default {MAX_DISTANCE:g})",
    )
    p.add_argument(
        "--record", help="write the episode to this .mcap file (Foxglove schemas; see litterlab.record.topics)"
    )
    bar = p.add_mutually_exclusive_group()
    bar.add_argument(
        "--progress",
        action="store_true",
        help="a progress bar over the distance (default: in pipeline mode, unless --json)",
    )
    bar.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _planner_options(p: argparse.ArgumentParser) -> None:
    """The active planner's and the lawnmower's options (``--alpha`` to ``--travel``)."""
    lo, hi = PAPER_BOUNDS
    p.add_argument(
        "--alpha", type=float, default=None, help=f"exploitation weight of eq. (6) (default {PAPER_ALPHA:g})"
    )
    p.add_argument(
        "--bounds", type=bounds, default=None, help=f"exploitation interval b_lo,b_hi (default {lo:g},{hi:g})"
    )
    p.add_argument(
        "--spacing",
        type=float,
        default=None,
        help=f"waypoint grid (active, default {PAPER_SPACING:g} m) or lane spacing (lawnmower, default "
        f"{LANE_SPACING:g} m)",
    )
    p.add_argument("--n-yaw", type=int, default=None, help=f"yaws per active waypoint (default {PAPER_N_YAW})")
    p.add_argument("--horizon", type=int, default=None, help="non-myopic: waypoints per planned sequence (default 1)")
    p.add_argument(
        "--utility",
        choices=UTILITIES,
        default=None,
        help="phi(w) of eq. (6): every voxel in the frustum (paper), only where the tables are informative "
        "(informative), or each sensor's expected entropy reduction over its informative view (gain); default the "
        "planner's (the world's planner, active-paper: paper)",
    )
    p.add_argument(
        "--travel",
        choices=TRAVEL,
        default=None,
        help=f"distance-aware utility: gain*exp(-{TRAVEL_LAMBDA:g} d) or gain/(d + {TRAVEL_D0:g} m); none = eq. (6) "
        "(default)",
    )


def planner(args: argparse.Namespace):
    """The planner named by ``--planner``, with the options given (``None``: not given).

    Without ``--planner`` the world's planner runs, and an option given yields to no part of its
    name: ``--utility gain`` alone runs ``active`` with the gain utility, not a clash with
    ``active-paper``'s ``paper``.
    """
    from ..planning.factory import make_planner, planner_kwargs
    from ..world.worlds import get

    given = {"utility": args.utility, "travel": args.travel, "horizon": args.horizon}
    name = args.planner
    if name is None:
        head, *parts = get(getattr(args, "world", "paper")).planner.split("-")
        keep = [p for p in parts if not any(given[k] is not None for k in planner_kwargs(f"{head}-{p}"))]
        name = "-".join([head, *keep])
    return make_planner(
        name,
        alpha=args.alpha,
        bounds=args.bounds,
        spacing=args.spacing,
        n_yaw=args.n_yaw,
        **given,
    )


def _what_if(args: argparse.Namespace) -> tuple[dict[str, Any], dict[str, Any]]:
    """``run_episode``'s ``models`` and ``detectors`` from ``--tables`` and ``--weights``, and what
    the JSON records of them (``tables`` and ``weights``, the files per sensor, only when given)."""
    names = args.sensors.split(",")
    kw: dict[str, Any] = {}
    said: dict[str, Any] = {}
    models, files = folder_tables(args)
    if models:
        kw["models"], said["tables"] = models, files
    if args.temperatures:
        said["temperatures"] = dict(args.temperatures)
    if args.weights:
        from ..experiments.episodes import checked_weight_files

        checked_weight_files(args.weights, args.measurement, names)
        said["weights"] = dict(args.weights)
        for line in mismatch_notes(args.weights, models, args.sensors):
            print(f"litterlab: note: {line}", file=sys.stderr)
    if args.measurement == "pipeline" and (args.weights or args.temperatures):
        from ..detect import load_detectors

        kw["detectors"] = load_detectors(args.temperatures, args.weights, args.world)
    return kw, said


def run(args: argparse.Namespace) -> int:
    from ..episode.loop import run_episode
    from ..planning.factory import planner_name

    kw, what_if = _what_if(args)
    if args.record:
        from ..record.writer import Recorder

        kw["observer"] = Recorder(args.record)  # the episode tells it its rule and clock
    res = run_episode(
        scene(args.scene),
        planner(args),
        sensors=args.sensors.split(","),
        measurement=args.measurement,
        seed=args.seed,
        max_distance=args.max_distance,
        rule=args.rule,
        world=args.world,
        rates=args.rates,
        evidence=args.evidence,
        keep_map=False,
        progress=args.progress or (args.measurement == "pipeline" and not (args.quiet or args.json)),
        **kw,
    )
    d = {**res.to_dict(), **what_if}
    if args.json:
        print(json_line(d))
        return 0
    dist_all = (
        "not all found"
        if d["distance_all_found"] is None
        else f"all found at {d['distance_all_found']} m ({d['time_all_found']} s)"
    )
    false = f"{d.get('false_finds', 0)} false finds"
    if args.measurement != "pipeline" and d.get("false_finds"):
        false += " (model modes draw each floor voxel's false alarms from the tables; README)"
    at = what_if_phrases(what_if.get("tables", {}), what_if.get("weights"), args.rates, args.evidence)
    print(
        f"{planner_name(res.planner)} on {args.scene} ({args.world} world, {args.measurement} mode{at}): "
        f"{d['n_found']}/{d['n_objects']} objects, {dist_all}, {false}; "
        f"travelled {d['distance']} m in {d['time']} s, ended: {d['end_reason']} "
        f"(computed in {d['wall_time_s']} s)"
    )
    return 0
