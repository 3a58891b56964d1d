"""Measurements ``z_i`` for the voxels a sensor sample sees, and eq. (1) with the tables.

* :class:`ModelMeasurement` (``"model"``): a voxel in view gets ``z ~ Bernoulli(t_hat)`` if its
  centre lies inside a true object, else ``z ~ Bernoulli(f_hat)``, at that voxel's range and
  bearing.
* :class:`PipelineMeasurement` (``"pipeline"``): the paper's loop: render the frame with the
  simulator, segment it with the trained detector, and set ``z_i = 1`` for voxels whose centres
  project inside a kept mask (paper §III-B).
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from ..mapping.lattice import LatticeView
from ..mapping.sensor_models import DEFAULT_RULE, SensorModel, check_rule, is_detection
from ..mapping.voxelmap import VoxelMap
from ..world.scene import Scene
from ..world.sensors import Camera, Pose, Sensor, Sonar


class Measurement(ABC):
    """What both measurement modes share: the voxels a sensor sample can inform, and eq. (1).
    Calling one measures from ``pose``, updates the map and returns how many voxels it informed."""

    def __init__(self, sensor: Sensor, model: SensorModel, view: LatticeView, vmap: VoxelMap):
        self.sensor, self.model, self.view, self.vmap = sensor, model, view, vmap
        #: What the last sample measured, for a recording (:mod:`litterlab.record`).
        self.last: dict[str, Any] = {}
        # Beyond this range every bin has t_hat == f_hat: eq. (1) would add exactly zero.
        self.reach = min(sensor.max_range, model.reach(threshold=0.0))
        self._in_table = np.arange(model.flat_tp.size) < model.flat_tp.size - 1  # every bin but the last, "outside"

    def in_view(self, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """Voxels in view from ``pose`` whose table bin carries information, and those bins."""
        idx, bins = self.view.query(self.sensor, pose, self.reach, self.model, self._in_table)
        assert bins is not None  # a query with a model gives bins
        return idx, bins

    def update(self, idx: np.ndarray, bins: np.ndarray, z: np.ndarray) -> None:
        """Eq. (1) with the tables at each voxel's bin: add log(P(z | m=1) / P(z | m=0))."""
        self.vmap.add_logodds(idx, self.model.log_ratio[bins + self.model.n_flat * z])

    @abstractmethod
    def __call__(self, pose: Pose, rng: np.random.Generator) -> int: ...


class ModelMeasurement(Measurement):
    """Model mode: ``z ~ Bernoulli(t_hat)`` inside true objects, ``Bernoulli(f_hat)`` elsewhere."""

    def __call__(self, pose: Pose, rng: np.random.Generator) -> int:
        idx, bins = self.in_view(pose)
        # z ~ Bernoulli(p_detect[bin, m]), then eq. (1): update(idx, bins, z), in one pass
        z = self.vmap.add_drawn(idx, bins, rng.random(idx.size, dtype=np.float32), self.model)
        # what a recording keeps of the sample (its positives, idx[z], picked only if it records)
        self.last = {"in_view": idx, "z": z, "n_view": idx.size}
        return idx.size


class PipelineMeasurement(Measurement):
    """The paper's loop for one sensor: render the frame at the sensor's pose, segment it, keep
    the instances that pass the detection ``rule`` (:func:`is_kept`), and for each voxel in
    view set ``z = 1`` iff its centre projects inside a kept mask (camera: its pixel; sonar: its
    range/bearing cell); then eq. (1) with the sensor's tables at the voxel's range and bearing."""

    def __init__(
        self,
        sensor: Sensor,
        model: SensorModel,
        view: LatticeView,
        vmap: VoxelMap,
        scene: Scene,
        detector: Any,
        timing: dict[str, float],
        rule: str = DEFAULT_RULE,
    ):
        from .. import sim

        super().__init__(sensor, model, view, vmap)
        self.scene, self.detector, self.timing = scene, detector, timing
        self.rule = check_rule(rule)
        self.sim = sim
        self.centers = vmap.centers
        for k in ("render", "segment", "project", "update"):
            timing.setdefault(k, 0.0)

    def __call__(self, pose: Pose, rng: np.random.Generator) -> int:
        tick = time.perf_counter
        t0 = tick()
        seed = int(rng.integers(2**31))
        idx, bins = self.in_view(pose)
        if idx.size == 0:
            # No voxel this sensor can inform from here (out of its reach, or tables without
            # information): eq. (1) would change nothing, so the frame is neither rendered nor
            # segmented (the same map, the same random stream; a recording gets no frame).
            self.last = {"n_view": 0}
            self.timing["project"] += tick() - t0
            return 0
        t_view = tick() - t0
        t0 = tick()
        frame: Any
        if isinstance(self.sensor, Camera):
            frame = self.sim.render_camera(self.scene, pose, seed=seed, camera=self.sensor)
        elif isinstance(self.sensor, Sonar):
            frame = self.sim.render_sonar(self.scene, pose, seed=seed, sonar=self.sensor)
        else:
            raise ValueError(f"no simulator for a {type(self.sensor).__name__}")
        t1 = tick()
        instances = self.detector(frame.image)
        mask = kept_mask(instances, self.rule)
        t2 = tick()
        z = mask_measurements(self.sensor, pose, self.centers[idx], mask)
        t3 = tick()
        self.update(idx, bins, z)
        t4 = tick()
        self.last = {"frame": frame, "instances": instances, "mask": mask, "n_view": idx.size}
        for k, dt in (("render", t1 - t0), ("segment", t2 - t1), ("project", t3 - t2 + t_view), ("update", t4 - t3)):
            self.timing[k] += dt
        return idx.size


def is_kept(instance: Any, rule: str = DEFAULT_RULE) -> bool:
    """Does a detected instance count as a measurement ``z = 1`` under detection ``rule``?
    (:data:`~litterlab.mapping.sensor_models.RULES`: either litter class at class score >= 0.8,
    or litter confidence >= 0.8)"""
    return is_detection(instance, rule)


def kept_mask(instances: list, rule: str = DEFAULT_RULE, target: str | None = None) -> np.ndarray | None:
    """Union of the masks of the kept instances (:func:`is_kept`; with ``target``, the paper's
    rule keeps only that class, as a calibration sweep asks); None when none is kept."""
    kept = [i.mask for i in instances if is_detection(i, rule, target)]
    return np.logical_or.reduce(kept) if kept else None


def mask_measurements(sensor: Sensor, pose: Pose, points: np.ndarray, mask: np.ndarray | None) -> np.ndarray:
    """``z`` of each point: 1 where it projects inside ``mask``; all 0 when no mask was kept."""
    if mask is None:
        return np.zeros(points.shape[0], dtype=bool)
    return mask_lookup(sensor, pose, points, mask)


def mask_lookup(sensor: Sensor, pose: Pose, points: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Does each point project inside ``mask`` (camera pixel or sonar range/bearing cell)?"""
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
    out = np.zeros(points.shape[0], dtype=bool)
    out[ok] = mask[i[ok], j[ok]]
    return out
