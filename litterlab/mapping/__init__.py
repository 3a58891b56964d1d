"""Mapping: the Bayesian occupancy map of the seafloor band and the sensor models that feed it.

- :mod:`.voxelmap`: :class:`VoxelMap`, eq. (1) in log-odds, eq. (2) (:func:`binary_entropy`),
  the "found" rule and the paper's interval (:data:`PAPER_BOUNDS`), open3d and OctoMap export.
- :mod:`.sensor_models`: :class:`SensorModel`, the t̂/f̂ tables over range and bearing, per
  detection rule (the rule itself is :mod:`litterlab.detect.rules`'), and :func:`tables_in`, a
  calibration's output folder read back.
- :mod:`.observe`: :class:`SensorUpdate`, one sensor sample into the map (the voxels in view,
  ``z`` from a kept mask by :func:`mask_measurements`, eq. (1)): the step the episode, the
  recording reader and the calibration sweeps share.
- :mod:`.lattice`: :class:`LatticeView`, field-of-view queries on the map's lattice (compiled,
  with their numpy reference beside them).
- :mod:`._kernels` (private): the compiled view query and model mode's draw with eq. (1).
- :mod:`.finds`: false finds, the places past b_hi that hold no litter (beyond the paper).
- :mod:`.export`: the open3d point cloud and the OctoMap file behind ``VoxelMap.to_*``.
- :mod:`.calibrate`: t̂/f̂ estimated from a sweep record (binning, smoothing, significance); the
  sweeps that record it are :mod:`litterlab.experiments.calibration`.
"""

from .lattice import LatticeView
from .observe import SensorUpdate, mask_lookup, mask_measurements
from .sensor_models import PROB_MIN, SensorModel, tables_in
from .voxelmap import CLAMP, EPS, FOUND_THRESHOLD, PAPER_BOUNDS, VoxelMap, binary_entropy, logit

__all__ = [
    "CLAMP",
    "EPS",
    "FOUND_THRESHOLD",
    "PAPER_BOUNDS",
    "PROB_MIN",
    "LatticeView",
    "SensorModel",
    "SensorUpdate",
    "VoxelMap",
    "binary_entropy",
    "logit",
    "mask_lookup",
    "mask_measurements",
    "tables_in",
]
