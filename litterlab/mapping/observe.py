"""One sensor sample into the map: the voxels in view, their measurements ``z`` from a mask, and
eq. (1) with the sensor's tables — the step the episode, the recording reader and the
calibration sweeps all take.

* :class:`SensorUpdate`: for one sensor, its tables and a map, the voxels a pose can inform
  (:meth:`~SensorUpdate.in_view`, with each voxel's table bin) and eq. (1) on them
  (:meth:`~SensorUpdate.update`), every frame as independent evidence (``evidence="frame"``,
  the paper's) or, beyond the paper, one look per table cell (``evidence="look"``,
  :data:`EVIDENCE`).
* :func:`mask_measurements`: the paper's ``z_i`` (§III-B): a ray from the sensor through voxel
  ``i``'s centre lands inside a kept segmentation mask (camera: its pixel; sonar: its
  range/bearing cell).
"""

from __future__ import annotations

import numpy as np

from ..world.sensors import Camera, Pose, Sensor, Sonar
from .lattice import LatticeView
from .sensor_models import SensorModel
from .voxelmap import VoxelMap

#: How eq. (1) counts a sensor's frames, the paper's first (:class:`SensorUpdate`):
#:
#: * ``"frame"``: every frame is independent evidence (the paper's update, eq. 1 per frame).
#: * ``"look"``, beyond the paper: a voxel's frames from one table cell (range and bearing bin),
#:   in a row, are one look. A detector that misses an object from one geometry keeps missing it
#:   there, so twenty frames a second of the same miss are not twenty draws; the look counts as
#:   one measurement whose outcome is the fraction of its frames that detected.
EVIDENCE = ("frame", "look")
#: The paper's count, every command's default.
DEFAULT_EVIDENCE = EVIDENCE[0]


def check_evidence(evidence: object) -> str:
    """``evidence`` if it is one of :data:`EVIDENCE`, else one ``ValueError`` naming them."""
    if evidence not in EVIDENCE:
        raise ValueError(f"evidence must be one of {EVIDENCE}, got {evidence!r}")
    return str(evidence)


class SensorUpdate:
    """The voxels one sensor can inform from a pose, and eq. (1) on them with its tables.

    Parameters
    ----------
    sensor : Sensor
    model : SensorModel
        The sensor's ``t_hat``/``f_hat`` tables.
    view : LatticeView
        Field-of-view queries on ``vmap``'s lattice.
    vmap : VoxelMap
        The map the samples update.
    evidence : {"frame", "look"}
        How frames count (:data:`EVIDENCE`): each as independent evidence (the paper's), or one
        look per voxel and table cell (:meth:`update`).
    """

    def __init__(
        self, sensor: Sensor, model: SensorModel, view: LatticeView, vmap: VoxelMap, evidence: str = DEFAULT_EVIDENCE
    ):
        self.sensor, self.model, self.view, self.vmap = sensor, model, view, vmap
        self.evidence = check_evidence(evidence)
        if self.evidence == "look":
            # per voxel, this sensor's current look: its table bin, the sample it was last seen
            # in, its frames so far, their mean log-likelihood ratio, and what it has moved the map
            self._bin = np.full(vmap.size, -1, dtype=np.int64)
            self._seen = np.full(vmap.size, -2, dtype=np.int64)
            self._n = np.zeros(vmap.size, dtype=np.int64)
            self._mean = np.zeros(vmap.size)
            self._applied = np.zeros(vmap.size)
            self._sample = 0
        # Beyond this range every bin has t_hat == f_hat: eq. (1) would add exactly zero.
        self.reach = min(sensor.max_range, model.reach(threshold=0.0))
        self._in_table = np.arange(model.flat_tp.size) < model.flat_tp.size - 1  # every bin but the last, "outside"

    def in_view(self, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """Voxels in view from ``pose`` whose table bin carries information, and those bins.

        Parameters
        ----------
        pose : Pose
            The UUV's pose.
        """
        idx, bins = self.view.query(self.sensor, pose, self.reach, self.model, self._in_table)
        assert bins is not None  # a query with a model gives bins
        if self.evidence == "look":
            self._sample += 1  # one query per sample: a voxel missing from this one ends its look
        return idx, bins

    def update(self, idx: np.ndarray, bins: np.ndarray, z: np.ndarray) -> None:
        """Eq. (1) with the tables at each voxel's bin, in log-odds (:meth:`VoxelMap.update`'s
        arithmetic on precomputed ratios):

        l_i += log(P(z_i | m_i = 1) / P(z_i | m_i = 0))

        With ``evidence="look"`` (beyond the paper) a voxel's frames in one table bin, on
        consecutive samples of this sensor, are one look: after its ``n``-th frame the look adds
        the mean of their ratios, ``(1/n) sum_k log(P(z_k | m=1) / P(z_k | m=0))``, to the
        log-odds the voxel had without it (then the clamp), so a look of ``k`` hits in ``n``
        frames counts as one measurement of outcome ``k/n``. A new bin, or a sample that did not
        see the voxel, starts a new look.

        Parameters
        ----------
        idx : (M,) int
            Voxels in view (unique).
        bins : (M,) int
            Each voxel's flat table bin.
        z : (M,) bool
            The measurements.
        """
        step = self.model.log_ratio[bins + self.model.n_flat * z]
        if self.evidence == "frame":
            self.vmap.add_logodds(idx, step)
            return
        same = (self._bin[idx] == bins) & (self._seen[idx] == self._sample - 1)
        n = np.where(same, self._n[idx] + 1, 1)
        applied = np.where(same, self._applied[idx], 0.0)
        # the running mean of the look's ratios: m_n = m_(n-1) + (step - m_(n-1)) / n
        mean = np.where(same, self._mean[idx], 0.0)
        mean += (step - mean) / n
        before = self.vmap.logodds[idx] - applied  # the voxel without this look
        self.vmap.add_logodds(idx, mean - applied)
        self._applied[idx] = self.vmap.logodds[idx] - before
        self._bin[idx], self._seen[idx], self._n[idx], self._mean[idx] = bins, self._sample, n, mean


def mask_measurements(sensor: Sensor, pose: Pose, points: np.ndarray, mask: np.ndarray | None) -> np.ndarray:
    """``z`` of each point: 1 where it projects inside ``mask``; all 0 when no mask was kept.

    Parameters
    ----------
    sensor : Sensor
        The sensor whose frame the mask is of.
    pose : Pose
        The UUV's pose at the frame.
    points : (N, 3) float
        World points (m), the voxels' centres.
    mask : (H, W) bool or None
        The union of the kept instances' masks; None when none was kept.
    """
    if mask is None:
        return np.zeros(points.shape[0], dtype=bool)
    return mask_lookup(sensor, pose, points, mask)


def mask_lookup(sensor: Sensor, pose: Pose, points: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Does each point project inside ``mask`` (camera pixel or sonar range/bearing cell)? With a
    non-boolean image (a confidence image, say), the value each point projects onto (0 outside).

    Parameters
    ----------
    sensor : Sensor
        The sensor whose frame the mask is of.
    pose : Pose
        The UUV's pose at the frame.
    points : (N, 3) float
        World points (m), the voxels' centres.
    mask : (H, W) bool or float
        Camera pixels or sonar (range, bearing) cells.
    """
    if isinstance(sensor, Camera):
        u, v = sensor.project(pose, points)
        i = np.floor(np.nan_to_num(v, nan=-1.0)).astype(np.int64)
        j = np.floor(np.nan_to_num(u, nan=-1.0)).astype(np.int64)
    elif isinstance(sensor, Sonar):
        i, j = sensor.project(pose, points)
    else:
        raise ValueError(f"no mask lookup for a {type(sensor).__name__}")
    h, w = mask.shape
    ok = (i >= 0) & (i < h) & (j >= 0) & (j < w)
    out = np.zeros(points.shape[0], dtype=mask.dtype)
    out[ok] = mask[i[ok], j[ok]]
    return out
