"""What the episode diagnostics share: the options of one search and running it.

``scripts/forgetting.py``, ``scripts/decision_scores.py`` and ``scripts/object_evidence.py``
each watch a search with an episode observer (``scripts/look_outcomes.py`` its map's looks,
``scripts/view_gap.py`` its pipeline frames);
this module spells their common options once (``--world``, ``--scene``,
``--measurement``, ``--planner``, ``--spacing``, ``--sensors``, ``--max-distance``,
``--sonar-rate``, ``--evidence``) and runs the search as all of them do. ``--scene`` is scene 1 by default, or
``scene2`` or a held-out layout ``random-SEED``, named as the experiments name them
(:func:`~litterlab.experiments.our_runs.experiment_scene`; ``scripts/object_views.py`` reads it
with :func:`scene_name` too). Not a script itself (the leading underscore): the scripts import it
from their own folder. :func:`object_ids` gives the traces that look at object voxels frame by
frame each voxel's object, once per map.

``--sonar-rate`` samples the sonar at another rate than the paper's 20 Hz (a what-if), through
``run_episode(rates=...)``: ``litterlab episode --rates sonar=5`` runs one such search from the
command line, and ``litterlab sweep --sonar-rate 20,5,2`` runs them over seeds into a table.

``--evidence look`` counts a voxel's frames from one table cell in a row as one look (a what-if
beyond the paper, ``run_episode(evidence="look")``; ``litterlab episode --evidence look``).
"""

from __future__ import annotations

import argparse
import math
import re
import weakref

import numpy as np

from litterlab.episode import run_episode
from litterlab.episode.loop import checked_rate
from litterlab.experiments.our_runs import experiment_scene
from litterlab.mapping.observe import DEFAULT_EVIDENCE, EVIDENCE
from litterlab.planning import make_planner
from litterlab.world import worlds
from litterlab.world.sensors import sensor_names


def scene_name(text: str) -> str:
    """``--scene``: scene1, scene2 or a held-out layout random-SEED, or argparse's one-line error."""
    if text in ("scene1", "scene2") or re.fullmatch(r"random-\d+", text):
        return text
    raise argparse.ArgumentTypeError(f"scene1, scene2 or random-SEED (a held-out layout: random-101), got {text!r}")


def sonar_rate(text: str) -> float:
    """A sonar rate in Hz that divides the episode clock, or argparse's one-line error."""
    try:
        rate = checked_rate(float(text), "--sonar-rate")  # the episode's own check
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"a rate in Hz that divides the 60 Hz clock (20, 10, 5, 2, 1), got {text!r}"
        ) from None
    return rate


def add_search_args(ap: argparse.ArgumentParser, max_distance: float, rate: bool = True) -> None:
    """The options of one search (module docstring), the seabed world by default; ``--sonar-rate``
    unless ``rate`` is false (a script that sets the rate itself)."""
    ap.add_argument("--world", default="seabed", choices=worlds.names())
    ap.add_argument("--scene", type=scene_name, default="scene1", help="scene1, scene2 or random-SEED")
    ap.add_argument("--measurement", default="pipeline", choices=("pipeline", "model"))
    ap.add_argument("--planner", default=None, help="a planner name (default: the world's)")
    ap.add_argument("--spacing", type=float, default=None, help="candidate grid spacing, m (default: the planner's)")
    ap.add_argument("--sensors", default="camera,sonar", help="comma-separated (default camera,sonar)")
    ap.add_argument("--max-distance", type=float, default=max_distance)
    if rate:
        help_ = "sample the sonar at this rate, Hz (default: the paper's 20)"
        ap.add_argument("--sonar-rate", type=sonar_rate, default=None, help=help_)
    ap.add_argument(
        "--evidence", choices=EVIDENCE, default=DEFAULT_EVIDENCE, help="frame (the paper's) or look: one per table cell"
    )


def sensors_of(ap: argparse.ArgumentParser, a: argparse.Namespace) -> tuple[str, ...]:
    """``--sensors`` as names, or the parser's one-line error (exit 2)."""
    try:
        return tuple(sensor_names(a.sensors))
    except ValueError:
        ap.error(f"--sensors {a.sensors!r}: camera, sonar or both")


def seeds_of(ap: argparse.ArgumentParser, a: argparse.Namespace) -> list[int]:
    """``--seeds`` (comma-separated) as integers, or the parser's one-line error (exit 2)."""
    try:
        return [int(s) for s in a.seeds.split(",") if s]
    except ValueError:
        ap.error(f"--seeds {a.seeds!r}: comma-separated integers")


def planner_name(a: argparse.Namespace) -> str:
    """``--planner``, or the world's default planner."""
    return a.planner or worlds.get(a.world).planner


def planner_of(a: argparse.Namespace):
    """The planner :func:`planner_name` at ``--spacing``."""
    return make_planner(planner_name(a), spacing=a.spacing)


_OBJECT_IDS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def object_ids(vmap) -> np.ndarray:
    """Per voxel of ``vmap``, the index of the object it lies in, -1 outside every object: worked
    out once per map (and forgotten with it), for the traces that ask it of every frame."""
    ids = _OBJECT_IDS.get(vmap)
    if ids is None:
        ids = np.full(vmap.size, -1, dtype=np.int64)
        for j, ix in enumerate(vmap.object_voxels):
            ids[ix] = j
        _OBJECT_IDS[vmap] = ids
    return ids


def all_found_text(res) -> str:
    """Where a search found all its objects, ``"23.8 m"``, or ``"never"``."""
    d = res.distance_all_found
    return f"{d:.1f} m" if d is not None and math.isfinite(d) else "never"


def run_search(
    a: argparse.Namespace, sensors: tuple[str, ...], planner, seed: int, observer, models=None, detectors=None
):
    """One search of ``--scene`` under the options ``a``, watched by ``observer`` (with the tables
    ``models`` and the pipeline's ``detectors`` where given, else the world's shipped ones), the
    sonar at ``--sonar-rate``, frames counted as ``--evidence`` says."""
    rate = getattr(a, "sonar_rate", None)
    return run_episode(
        experiment_scene(a.scene),
        planner,
        sensors=sensors,
        measurement=a.measurement,
        seed=seed,
        observer=observer,
        world=a.world,
        max_distance=a.max_distance,
        keep_map=False,
        models=models,
        detectors=detectors,
        rates={"sonar": rate} if rate is not None and "sonar" in sensors else None,
        evidence=getattr(a, "evidence", DEFAULT_EVIDENCE),
    )
