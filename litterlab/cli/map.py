"""``litterlab map``: rebuild the map from a recording (``litterlab episode --record``, or your own)."""

from __future__ import annotations

import argparse

from ..mapping.voxelmap import FOUND_THRESHOLD
from ..record.reader import SOURCES
from ..world.specs import SCENE_SPECS
from ._common import probability, scene


def add(sub) -> None:
    p = sub.add_parser("map", help="rebuild the map from a recording (litterlab episode --record, or your own)")
    p.add_argument("--from", dest="source_file", required=True, help="the .mcap recording")
    p.add_argument("--out", help="write the map as an OctoMap file (.ot probabilities, .bt binary)")
    p.add_argument(
        "--source",
        choices=SOURCES,
        default=SOURCES[0],
        help="measurements from the frames (detectors run), the kept-detection masks, or model-mode positives",
    )
    p.add_argument("--scene", help=f"the known seafloor and area: {SCENE_SPECS} (default: the recording's)")
    p.add_argument(
        "--found-threshold",
        type=probability,
        default=FOUND_THRESHOLD,
        help=f"b above which an object counts as found (default the paper's b_hi, {FOUND_THRESHOLD:g})",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    import numpy as np

    from ..record import map_from_recording

    if args.out:
        from ..mapping.export import check_octomap_path

        check_octomap_path(args.out)  # before the recording is read and replayed
    known = scene(args.scene) if args.scene else None
    vmap = map_from_recording(args.source_file, source=args.source, scene=known, progress=not args.quiet)
    b = vmap.b
    found = vmap.found(args.found_threshold) if vmap.object_voxels else np.zeros(0, bool)
    print(
        f"{args.source_file}: {vmap}; {int((abs(b - vmap.prior) > 1e-3).sum())} voxels informed, "
        f"{int((b > 0.5).sum())} above b = 0.5, objects found (b > {args.found_threshold:g}): "
        f"{int(sum(found))} of {len(found)}"
    )
    if args.out:
        print(f"wrote {vmap.to_octomap(Path(args.out))}")
    return 0
