"""What every planner is: the :class:`Planner` protocol, and the candidate waypoint grid.

A planner is anything with these members (a :class:`typing.Protocol`; no base class to
inherit)::

    planner.name                                   # "active", "lawnmower", ...
    planner.reset(scene, vmap, sensors, models)    # once per episode
    planner.next_waypoint(vmap, pose) -> Pose | None   # None: nothing more to do
    planner.end_reason                             # why it returned None, e.g. "no_gain"
    planner.describe() -> dict                     # its settings, for results and cache keys

:func:`~litterlab.episode.run_episode` needs nothing else.
"""

from __future__ import annotations

import math
from typing import Protocol, runtime_checkable

import numpy as np

from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import VoxelMap
from ..world.scene import Scene
from ..world.sensors import Pose, Sensor

#: The paper's planner settings (§IV; docs/design.md), one place each: eq. (6)'s exploitation
#: weight, the active planner's candidate grid (m) and yaws per waypoint, the lawnmower's lanes (m).
PAPER_ALPHA = 5.0
PAPER_SPACING = 6.0
PAPER_N_YAW = 8
LANE_SPACING = 12.0


@runtime_checkable
class Planner(Protocol):
    """The protocol :func:`~litterlab.episode.run_episode` drives (module docstring)."""

    name: str
    #: The episode's end reason once :meth:`next_waypoint` has returned None.
    end_reason: str

    def reset(
        self, scene: Scene, vmap: VoxelMap, sensors: dict[str, Sensor], models: dict[str, SensorModel]
    ) -> None: ...

    def next_waypoint(self, vmap: VoxelMap, pose: Pose) -> Pose | None: ...

    def describe(self) -> dict: ...


def waypoint_grid(scene: Scene, spacing: float, n_yaw: int) -> np.ndarray:
    """Candidate waypoints ``(x, y, yaw)``: a ``spacing`` grid over the area times ``n_yaw`` yaws.

    Parameters
    ----------
    scene : Scene
        Whose search area.
    spacing : float
        Grid spacing (m).
    n_yaw : int
        Yaws per grid point.
    """
    (x0, x1), (y0, y1) = scene.bounds
    gx = x0 + spacing * np.arange(math.floor((x1 - x0) / spacing + 1e-9) + 1)
    gy = y0 + spacing * np.arange(math.floor((y1 - y0) / spacing + 1e-9) + 1)
    yaw = 2 * math.pi * np.arange(n_yaw) / n_yaw
    X, Y, Q = np.meshgrid(gx, gy, yaw, indexing="ij")
    return np.stack([X.ravel(), Y.ravel(), Q.ravel()], axis=1)
