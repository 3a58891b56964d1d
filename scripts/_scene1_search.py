"""What the episode diagnostics share: the options of one scene-1 search and running it.

``scripts/forgetting.py`` and ``scripts/decision_scores.py`` each watch a search of scene 1 with
an episode observer; this module spells their common options once (``--world``,
``--measurement``, ``--planner``, ``--spacing``, ``--sensors``, ``--max-distance``) and runs the
search as both do. Not a script itself (the leading underscore): the scripts import it from
their own folder.
"""

from __future__ import annotations

import argparse

from litterlab.episode import run_episode
from litterlab.planning import make_planner
from litterlab.world import worlds
from litterlab.world.scene import Scene
from litterlab.world.sensors import sensor_names


def add_search_args(ap: argparse.ArgumentParser, max_distance: float) -> None:
    """The options of one scene-1 search (module docstring), the seabed world by default."""
    ap.add_argument("--world", default="seabed", choices=worlds.names())
    ap.add_argument("--measurement", default="pipeline", choices=("pipeline", "model"))
    ap.add_argument("--planner", default=None, help="a planner name (default: the world's)")
    ap.add_argument("--spacing", type=float, default=None, help="candidate grid spacing, m (default: the planner's)")
    ap.add_argument("--sensors", default="camera,sonar", help="comma-separated (default camera,sonar)")
    ap.add_argument("--max-distance", type=float, default=max_distance)


def sensors_of(ap: argparse.ArgumentParser, a: argparse.Namespace) -> tuple[str, ...]:
    """``--sensors`` as names, or the parser's one-line error (exit 2)."""
    try:
        return tuple(sensor_names(a.sensors))
    except ValueError:
        ap.error(f"--sensors {a.sensors!r}: camera, sonar or both")


def planner_name(a: argparse.Namespace) -> str:
    """``--planner``, or the world's default planner."""
    return a.planner or worlds.get(a.world).planner


def planner_of(a: argparse.Namespace):
    """The planner :func:`planner_name` at ``--spacing``."""
    return make_planner(planner_name(a), spacing=a.spacing)


def run_scene1(a: argparse.Namespace, sensors: tuple[str, ...], planner, seed: int, observer, models=None):
    """One search of scene 1 under the options ``a``, watched by ``observer`` (with the tables
    ``models`` where given, else the world's shipped ones)."""
    return run_episode(
        Scene.paper("scene1"),
        planner,
        sensors=sensors,
        measurement=a.measurement,
        seed=seed,
        observer=observer,
        world=a.world,
        max_distance=a.max_distance,
        keep_map=False,
        models=models,
    )
