"""``litterlab sweep``: episodes over a grid of settings, in parallel (local or Dask), resumable."""

from __future__ import annotations

import argparse
import dataclasses
import json

from ..episode.loop import MAX_DISTANCE
from ..episode.measurement import MEASUREMENTS
from ..experiments.presets import PRESETS
from ..experiments.sweep import WORLD_RULE, Job, SweepSpec, expand, expand_dict
from ..mapping.voxelmap import PAPER_BOUNDS
from ..planning.base import LANE_SPACING, PAPER_ALPHA, PAPER_N_YAW, PAPER_SPACING
from ..world.sensors import PAPER_RATES, SENSOR_SETS, SONAR_RANGE
from ..world.specs import SCENE_SPECS
from ._common import add_evidence, csv_list


def add(sub) -> None:
    p = sub.add_parser("sweep", help="parameter sweeps: episodes over a grid of settings, in parallel, resumable")
    p.add_argument("--preset", help="a named sweep behind the sensitivity figures: " + ", ".join(PRESETS))
    p.add_argument("--spec", help="a JSON sweep spec (keys as the options below; lists or single values)")
    p.add_argument("--scene", default="scene1", help=f"comma-separated, each {SCENE_SPECS}")
    p.add_argument(
        "--planner",
        default="active",
        help="comma-separated: lawnmower, active[-paper|-informative|-gain][-exp|-relative][-hN], e.g. active-gain",
    )
    p.add_argument("--alpha", default=f"{PAPER_ALPHA:g}", help=f"comma-separated alphas (default {PAPER_ALPHA:g})")
    lo, hi = PAPER_BOUNDS
    p.add_argument("--bounds", default=f"{lo}:{hi}", help=f"comma-separated b_lo:b_hi pairs (default {lo}:{hi})")
    grid, lanes = f"{PAPER_SPACING:g} m", f"{LANE_SPACING:g} m"
    p.add_argument("--spacing", default="", help=f"comma-separated grid/lane spacings (default {grid} / {lanes})")
    p.add_argument("--n-yaw", default=str(PAPER_N_YAW), help=f"comma-separated yaw counts (default {PAPER_N_YAW})")
    sets = list(SENSOR_SETS)
    p.add_argument("--sensors", default=sets[0], help="comma-separated: " + ", ".join(sets))
    p.add_argument("--measurement", default=MEASUREMENTS[0], help="comma-separated: " + ", ".join(MEASUREMENTS))
    p.add_argument(
        "--rule",
        default=WORLD_RULE,
        help="comma-separated detection rules: paper, litter, validated, or world (each world's own: the default)",
    )
    p.add_argument(
        "--world", default="paper", help="comma-separated worlds: paper, seabed (a preset runs in the first)"
    )
    p.add_argument(
        "--sonar-reach",
        default=f"{SONAR_RANGE:g}",
        help=f"comma-separated sonar reaches in m (tables cut beyond; default {SONAR_RANGE:g}, no cut)",
    )
    for sensor, hz in PAPER_RATES.items():
        p.add_argument(
            f"--{sensor}-rate",
            default=f"{hz:g}",
            help=f"comma-separated {sensor} sampling rates in Hz, each dividing the 60 Hz clock (a what-if beyond the "
            f"paper; default its {hz:g} Hz)",
        )
    add_evidence(p, several=True)
    seeds = SweepSpec().seeds
    p.add_argument("--seeds", type=int, default=seeds, help=f"seeds 0..N-1 per setting (default {seeds})")
    p.add_argument(
        "--max-distance", type=float, default=MAX_DISTANCE, help=f"episode cap in m (default {MAX_DISTANCE:g})"
    )
    p.add_argument("--out", help="result table (CSV, appended row by row; rerun to resume)")
    p.add_argument("--workers", type=int, default=None, help="local processes (default: all cores)")
    p.add_argument("--dask", help="run on a Dask cluster: scheduler address, or 'local' for a LocalCluster")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--summary",
        action="store_true",
        help="then print one line per setting (seeds, how many found all, distance to find all: median [IQR]); "
        "on a finished table it runs nothing and only summarises",
    )
    p.set_defaults(func=run)


#: The options that set a sweep's settings, one per field of its spec: a ``--spec`` file or a
#: ``--preset`` gives them instead.
SETTINGS = tuple(f.name for f in dataclasses.fields(SweepSpec))


def _refuse_ignored(args: argparse.Namespace) -> None:
    """One error where a setting given would be ignored: beside ``--spec`` (which holds them
    all) or ``--preset`` (which fixes all but the world), or the two together."""
    parser = args.parser_
    given = [str(parser.option_of(d)) for d in SETTINGS if parser.was_set(args, d)]
    if args.spec and args.preset:
        raise ValueError("--spec and --preset each name a whole sweep; give one")
    if args.spec and given:
        raise ValueError(f"--spec {args.spec} holds the settings; {', '.join(given)} would be ignored: put them in it")
    given = [g for g in given if g != "--world"]
    if args.preset and given:
        ignored = ", ".join(given)
        raise ValueError(f"--preset {args.preset} fixes its settings but the world; {ignored} would be ignored")


def _pair(t: str) -> tuple[float, float]:
    lo, hi = t.split(":")
    return float(lo), float(hi)


def jobs_from_args(args: argparse.Namespace) -> list[Job]:
    """The episodes (:func:`~litterlab.experiments.sweep.expand`, every value checked) of the
    sweep that ``--spec`` or the options give; a bad value in a spec file is named with the file."""
    from pathlib import Path

    if args.spec:
        try:
            return expand_dict(json.loads(Path(args.spec).read_text()), Path(args.spec).parent)
        except OSError as e:
            raise ValueError(f"cannot read the sweep spec {args.spec}: {e.strerror}") from None
        except json.JSONDecodeError as e:
            raise ValueError(f"{args.spec} is not valid JSON: {e.msg} (line {e.lineno})") from None
        except ValueError as e:
            raise ValueError(f"{args.spec}: {e}") from None
    return expand(
        SweepSpec(
            scene=csv_list(args.scene, str, "scene"),
            planner=csv_list(args.planner, str, "planner"),
            alpha=csv_list(args.alpha, float, "alpha"),
            bounds=csv_list(args.bounds, _pair, "bounds"),
            spacing=csv_list(args.spacing, float, "spacing") if args.spacing else [None],
            n_yaw=csv_list(args.n_yaw, int, "n-yaw"),
            sensors=csv_list(args.sensors, str, "sensors"),
            measurement=csv_list(args.measurement, str, "measurement"),
            rule=csv_list(args.rule, str, "rule"),
            world=csv_list(args.world, str, "world"),
            sonar_reach=csv_list(args.sonar_reach, float, "sonar-reach"),
            camera_rate=csv_list(args.camera_rate, float, "camera-rate"),
            sonar_rate=csv_list(args.sonar_rate, float, "sonar-rate"),
            evidence=csv_list(args.evidence, str, "evidence"),
            seeds=args.seeds,
            max_distance=args.max_distance,
        )
    )


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..experiments.presets import preset_path, preset_rows, preset_spec
    from ..experiments.sweep import sweep, sweep_jobs
    from ..world.worlds import get

    if args.preset and args.preset not in PRESETS:
        raise ValueError(f"unknown preset {args.preset!r}; presets: {', '.join(PRESETS)}")
    _refuse_ignored(args)
    world = get(csv_list(args.world, str, "world")[0]).name
    if args.preset and args.out:
        # the preset's episodes into a table of one's own (fresh, or resumed), the committed one untouched
        out = Path(args.out)
        spec = preset_spec(args.preset, world)
        rows = sweep(spec, out, workers=args.workers, dask=args.dask, progress=not args.quiet)
    elif args.preset:
        rows = preset_rows(args.preset, workers=args.workers, progress=not args.quiet, dask=args.dask, world=world)
        out = preset_path(args.preset, world)
    else:
        if not args.out:
            raise ValueError("--out FILE.csv is needed (or --preset NAME, one of " + ", ".join(PRESETS) + ")")
        out = Path(args.out)
        rows = sweep_jobs(jobs_from_args(args), out, workers=args.workers, dask=args.dask, progress=not args.quiet)
    found = sum(r["n_found"] == r["n_objects"] for r in rows)
    print(f"{len(rows)} episodes in {out} ({found} found every object)")
    if args.summary:
        from ..experiments.sensitivity import sweep_summary_lines

        print("\n".join(sweep_summary_lines(rows)))
    return 0
