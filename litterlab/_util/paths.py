"""Where litterlab finds its shipped data (scenes, sensor tables, weights, cached results)."""

from __future__ import annotations

import os
from pathlib import Path


def data_dir() -> Path:
    """The ``data/`` folder: ``$LITTERLAB_DATA`` if set, else the repository's ``data/``."""
    env = os.environ.get("LITTERLAB_DATA")
    return Path(env) if env else Path(__file__).resolve().parents[2] / "data"


def figures_dir() -> Path:
    """The ``figures/`` folder: ``$LITTERLAB_FIGURES`` if set, else the repository's ``figures/``."""
    env = os.environ.get("LITTERLAB_FIGURES")
    return Path(env) if env else Path(__file__).resolve().parents[2] / "figures"


def world_dir(world: str) -> Path:
    """``data/worlds/WORLD``: one world's shipped artefacts (:mod:`litterlab.world.worlds`)."""
    return data_dir() / "worlds" / world


def weights_path(sensor: str, world: str) -> Path:
    """Where ``world``'s ``sensor`` detector weights are shipped (torch-free, so cache keys need
    no torch)."""
    return world_dir(world) / "models" / f"{sensor}.pt"
