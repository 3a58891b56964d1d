"""The coverage pattern the paper compares against: a lawnmower, lanes along x."""

from __future__ import annotations

import math

import numpy as np

from .._util import validate as v
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import VoxelMap
from ..world.scene import Scene
from ..world.sensors import Pose, Sensor
from .base import LANE_SPACING


class Lawnmower:
    """Coverage pattern: lanes along x, ``spacing`` apart, from the start corner (paper: 12 m, 3 passes).

    The UUV runs each lane facing along it, turns in place at its end to face the next lane,
    moves across, and turns again.

    Parameters
    ----------
    spacing : float
        Distance between lanes (m; the paper's 12).
    """

    name = "lawnmower"
    end_reason = "plan_complete"

    def __init__(self, spacing: float = LANE_SPACING):
        self.spacing = v.finite("spacing", spacing, 0.2, 1000.0)
        self.waypoints: list[Pose] = []
        self._k = 0

    def describe(self) -> dict:
        return {"planner": self.name, "spacing": self.spacing}

    def reset(self, scene: Scene, vmap: VoxelMap, sensors: dict[str, Sensor], models: dict[str, SensorModel]) -> None:
        (x0, x1), (y0, y1) = scene.bounds
        n = math.floor((y1 - y0) / self.spacing + 1e-9)
        lanes = list(y0 + self.spacing * np.arange(n + 1))
        if y1 - lanes[-1] > 1e-6:
            lanes.append(y1)  # cover the far edge too
        z = scene.depth
        wps: list[Pose] = []
        for k, y in enumerate(lanes):
            forward = k % 2 == 0
            xa, xb = (x0, x1) if forward else (x1, x0)
            yaw = 0.0 if forward else math.pi
            if k > 0:
                wps += [Pose(xa, float(y), z, yaw)]
            wps += [Pose(xb, float(y), z, yaw)]
            if k + 1 < len(lanes):
                wps += [Pose(xb, float(y), z, math.pi / 2), Pose(xb, float(lanes[k + 1]), z, math.pi / 2)]
        self.waypoints = wps
        self._k = 0

    def next_waypoint(self, vmap: VoxelMap, pose: Pose) -> Pose | None:
        if self._k >= len(self.waypoints):
            return None
        self._k += 1
        return self.waypoints[self._k - 1]
