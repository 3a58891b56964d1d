"""Mapping: the Bayesian occupancy map of the seafloor band and the sensor models that feed it.

- :mod:`.voxelmap`: :class:`VoxelMap`, eq. (1) in log-odds, eq. (2) (:func:`binary_entropy`),
  the "found" rule, open3d and OctoMap export.
- :mod:`.sensor_models`: :class:`SensorModel`, the t̂/f̂ tables over range and bearing, and the
  detection rules (:data:`RULES`: the paper's class score >= 0.8, or litter confidence >= 0.8).
- :mod:`.lattice`: :class:`LatticeView`, field-of-view queries on the map's lattice (compiled,
  with their numpy reference beside them).
- :mod:`._kernels` (private): the compiled view query and model mode's draw with eq. (1).
- :mod:`.calibrate`: the paper's §III-B sweeps that learn the tables (renders and segments, so
  it loads open3d and torch when run; importing it does not).
"""

from .lattice import LatticeView
from .sensor_models import DEFAULT_RULE, DETECTION_THRESHOLD, PROB_MIN, RULES, SensorModel, check_rule, is_detection
from .voxelmap import CLAMP, EPS, VoxelMap, binary_entropy, logit

__all__ = [
    "CLAMP",
    "DEFAULT_RULE",
    "DETECTION_THRESHOLD",
    "EPS",
    "PROB_MIN",
    "RULES",
    "LatticeView",
    "SensorModel",
    "VoxelMap",
    "binary_entropy",
    "check_rule",
    "is_detection",
    "logit",
]
