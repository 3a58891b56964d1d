"""litterlab: active mapping of underwater litter with camera-sonar fusion.

The research companion to Rețe, Boros and Bușoniu, *Active Mapping of Underwater Litter Using
Camera-Sonar Fusion*. ``import litterlab as ll`` gives the scene, the voxel map, the sensors and
their tables, the planners and the episode runner; ``ll.sim`` (open3d) and ``ll.detect`` (torch)
load on first use, so model-mode work never pays for either.
"""

from __future__ import annotations

import importlib

from .episode import EpisodeResult, run_episode
from .planners import ActivePlanner, Lawnmower, Planner
from .scene import LitterObject, Scene, Seafloor
from .sensor_models import SensorModel
from .sensors import Camera, Pose, Sonar
from .voxelmap import VoxelMap

__version__ = "0.1.0"
__all__ = [
    "ActivePlanner",
    "Camera",
    "EpisodeResult",
    "Lawnmower",
    "LitterObject",
    "Planner",
    "Pose",
    "Scene",
    "Seafloor",
    "SensorModel",
    "Sonar",
    "VoxelMap",
    "run_episode",
]

_LAZY = {"sim", "detect", "plots", "widgets", "figures", "experiments", "view3d"}


def __getattr__(name: str):
    if name in _LAZY:
        try:
            return importlib.import_module(f".{name}", __name__)
        except ModuleNotFoundError as e:
            if e.name != f"{__name__}.{name}":
                raise
            raise AttributeError(f"litterlab.{name} is not part of this version") from None
    raise AttributeError(f"module 'litterlab' has no attribute {name!r}")
