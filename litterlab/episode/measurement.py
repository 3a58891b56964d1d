"""Measurements ``z_i`` for the voxels a sensor sample sees, and eq. (1) with the tables.

* :class:`ModelMeasurement` (``"model"``): a voxel in view gets ``z ~ Bernoulli(t_hat)`` if its
  centre lies inside a true object, else ``z ~ Bernoulli(f_hat)``, at that voxel's range and
  bearing.
* :class:`PersistentModelMeasurement` (``"model-persistent"``): the same tables, but one outcome
  per object (or seafloor voxel) and table cell, as a real detector's errors persist.
* :class:`PipelineMeasurement` (``"pipeline"``): the paper's loop: render the frame with the
  simulator, segment it with the trained detector, and set ``z_i = 1`` for voxels whose centres
  project inside a kept mask (paper §III-B).

:func:`make_measurements` builds one per sensor in the mode an episode names.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from ..detect.rules import DEFAULT_RULE, FIXED_RULES, check_rule, kept_mask, rule_threshold
from ..mapping.lattice import LatticeView
from ..mapping.observe import DEFAULT_EVIDENCE, SensorUpdate, mask_measurements
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import VoxelMap
from ..world import worlds
from ..world.scene import Scene
from ..world.sensors import Camera, Pose, Sensor, Sonar
from ..world.worlds import DEFAULT_WORLD, World

#: The measurement modes (module docstring), the default first.
MEASUREMENTS = ("model", "pipeline", "model-persistent")


class Measurement(SensorUpdate, ABC):
    """What both measurement modes share: the voxels a sensor sample can inform, and eq. (1)
    (:class:`~litterlab.mapping.observe.SensorUpdate`). Calling one measures from ``pose``,
    updates the map and returns how many voxels it informed."""

    def __init__(
        self, sensor: Sensor, model: SensorModel, view: LatticeView, vmap: VoxelMap, evidence: str = DEFAULT_EVIDENCE
    ):
        super().__init__(sensor, model, view, vmap, evidence)
        #: What the last sample measured, for an observer (:mod:`.observer`).
        self.last: dict[str, Any] = {}

    @abstractmethod
    def __call__(self, pose: Pose, rng: np.random.Generator) -> int: ...


class ModelMeasurement(Measurement):
    """Model mode: ``z ~ Bernoulli(t_hat)`` inside true objects, ``Bernoulli(f_hat)`` elsewhere.

    Parameters
    ----------
    sensor : Sensor
        The sensor.
    model : SensorModel
        Its tables.
    view : LatticeView
        Field-of-view queries on ``vmap``.
    vmap : VoxelMap
        The map the samples update.
    evidence : {"frame", "look"}
        How frames count in eq. (1) (:data:`~litterlab.mapping.observe.EVIDENCE`).
    """

    def __call__(self, pose: Pose, rng: np.random.Generator) -> int:
        idx, bins = self.in_view(pose)
        u = self.uniforms(idx, bins, rng)
        if self.evidence == "frame":
            # z ~ Bernoulli(p_detect[bin, m]), then eq. (1): update(idx, bins, z), in one pass
            z = self.vmap.add_drawn(idx, bins, u, self.model)
        else:  # the same draw, then the look's update
            z = u < self.model.p_detect[bins + self.model.n_flat * self.vmap.occupied[idx]]
            self.update(idx, bins, z)
        # what a recording keeps of the sample (its positives, idx[z], picked only if it records)
        self.last = {"in_view": idx, "z": z, "n_view": idx.size}
        return idx.size

    def uniforms(self, idx: np.ndarray, bins: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The uniform draws behind ``z = u < P(z=1 | m)``: fresh for every voxel and frame.

        Parameters
        ----------
        idx : (M,) int
            The voxels in view.
        bins : (M,) int
            Their table bins.
        rng : numpy.random.Generator
            The episode's random stream.
        """
        return rng.random(idx.size, dtype=np.float32)


class PersistentModelMeasurement(ModelMeasurement):
    """Model mode with the persistence real detections have (``"model-persistent"``): one
    outcome per object and geometry cell, not per frame.

    A detector that misses an object from one range and bearing keeps missing it from there, and
    a rock that fools it from one viewpoint fools it again; plain model mode draws every frame's
    ``z`` afresh, so at 20 Hz any informative look confirms within a metre. Here the uniform draw
    behind ``z = u < P(z=1 | m)`` is a hash of the episode's key, the *thing* looked at — the
    object a voxel lies in (all its voxels share one outcome, as a segmentation mask covers the
    whole object), or the voxel itself on the seafloor — and the table bin it is seen in (its
    range and bearing cell). Looking again from the same cell repeats the outcome; a new cell
    draws a new one. The tables, and so ``t_hat``/``f_hat`` per cell, are the same as model mode's.
    """

    def __init__(
        self, sensor: Sensor, model: SensorModel, view: LatticeView, vmap: VoxelMap, evidence: str = DEFAULT_EVIDENCE
    ):
        super().__init__(sensor, model, view, vmap, evidence)
        self.thing = np.arange(vmap.size, dtype=np.uint64)
        for j, ix in enumerate(vmap.object_voxels):
            self.thing[ix] = vmap.size + j
        self.key: int | None = None

    def uniforms(self, idx: np.ndarray, bins: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """One draw per thing seen and table cell: the same whenever that pair comes again.

        Parameters
        ----------
        idx : (M,) int
            The voxels in view.
        bins : (M,) int
            Their table bins.
        rng : numpy.random.Generator
            The episode's random stream (it gives the key, once).
        """
        if self.key is None:  # one key per sensor and episode, from the episode's seed
            self.key = int(rng.integers(2**62))
        return hashed_uniform(self.key, self.thing[idx], bins)


def hashed_uniform(key: int, thing: np.ndarray, cell: np.ndarray) -> np.ndarray:
    """A uniform float32 in [0, 1) per ``(key, thing, cell)``, the same every time it is asked:
    splitmix64 (Steele, Lea & Flood 2014) of the three mixed into one 64-bit word."""
    with np.errstate(over="ignore"):
        x = np.uint64(key) ^ (thing.astype(np.uint64) * np.uint64(0x9E3779B97F4A7C15))
        x = x ^ (cell.astype(np.uint64) * np.uint64(0xD1B54A32D192ED03))
        x = x + np.uint64(0x9E3779B97F4A7C15)
        x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        x = x ^ (x >> np.uint64(31))
    return ((x >> np.uint64(40)).astype(np.float32) * np.float32(2.0**-24)).astype(np.float32)


class PipelineMeasurement(Measurement):
    """The paper's loop for one sensor: render the frame at the sensor's pose, segment it, keep
    the instances that pass the detection ``rule`` (:func:`~litterlab.detect.rules.is_detection`), and for each voxel in
    view set ``z = 1`` iff its centre projects inside a kept mask (camera: its pixel; sonar: its
    range/bearing cell); then eq. (1) with the sensor's tables at the voxel's range and bearing.

    Parameters
    ----------
    sensor : Sensor
        The sensor.
    model : SensorModel
        Its tables.
    view : LatticeView
        Field-of-view queries on ``vmap``.
    vmap : VoxelMap
        The map the samples update.
    scene : Scene
        What is rendered.
    detector : Detector
        The sensor's segmenter.
    timing : dict
        Where each stage's seconds are added (render, segment, project, update).
    rule : {"paper", "litter", "validated"}
        What counts as a detection (``"validated"``: at ``model.meta["threshold"]``).
    world : str or World
        The world frames are rendered in (:mod:`litterlab.world.worlds`).
    evidence : {"frame", "look"}
        How frames count in eq. (1) (:data:`~litterlab.mapping.observe.EVIDENCE`).
    """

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
        world: str | World = DEFAULT_WORLD,
        evidence: str = DEFAULT_EVIDENCE,
    ):
        from .. import sim

        super().__init__(sensor, model, view, vmap, evidence)
        self.scene, self.detector, self.timing = scene, detector, timing
        self.rule = check_rule(rule)
        # The validated rule's threshold travels with the tables calibrated under it.
        self.threshold = None if rule in FIXED_RULES else model.meta.get("threshold")
        rule_threshold(self.rule, self.threshold)  # one clear error now, not at the first frame
        self.world = worlds.get(world)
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
            frame = self.sim.render_camera(self.scene, pose, seed=seed, camera=self.sensor, world=self.world)
        elif isinstance(self.sensor, Sonar):
            frame = self.sim.render_sonar(self.scene, pose, seed=seed, sonar=self.sensor, world=self.world)
        else:
            raise ValueError(f"no simulator for a {type(self.sensor).__name__}")
        t1 = tick()
        instances = self.detector(frame.image)
        mask = kept_mask(instances, self.rule, threshold=self.threshold)
        t2 = tick()
        z = mask_measurements(self.sensor, pose, self.centers[idx], mask)
        t3 = tick()
        self.update(idx, bins, z)  # eq. (1)
        t4 = tick()
        self.last = {"frame": frame, "instances": instances, "mask": mask, "n_view": idx.size}
        for k, dt in (("render", t1 - t0), ("segment", t2 - t1), ("project", t3 - t2 + t_view), ("update", t4 - t3)):
            self.timing[k] += dt
        return idx.size


def make_measurements(
    measurement: str,
    sensors: dict[str, Sensor],
    models: dict[str, SensorModel],
    view: LatticeView,
    vmap: VoxelMap,
    scene: Scene,
    detectors: dict[str, Any] | None = None,
    rule: str = DEFAULT_RULE,
    timing: dict[str, float] | None = None,
    world: str | World = DEFAULT_WORLD,
    evidence: str = DEFAULT_EVIDENCE,
) -> dict[str, Measurement]:
    """The measurement factory: one :class:`~.measurement.Measurement` per sensor in the mode
    ``measurement`` names (``"pipeline"`` loads the shipped detectors unless ``detectors`` holds
    them, and adds its stages' seconds to ``timing``).

    Parameters
    ----------
    measurement : {"model", "pipeline", "model-persistent"}
        The mode.
    sensors : dict
        ``{name: Sensor}``.
    models : dict
        ``{name: SensorModel}``.
    view : LatticeView
        Field-of-view queries on ``vmap``.
    vmap : VoxelMap
        The map the samples update.
    scene : Scene
        What the pipeline renders.
    detectors : dict, optional
        ``{name: Detector}`` for the pipeline; default the shipped ones.
    rule : {"paper", "litter"}
        What counts as a detection.
    timing : dict, optional
        Where the pipeline adds its stages' seconds.
    world : str or World
        Whose detectors are loaded and in which world frames are rendered.
    evidence : {"frame", "look"}
        How frames count in eq. (1) (:data:`~litterlab.mapping.observe.EVIDENCE`).
    """
    if measurement == "model":
        return {n: ModelMeasurement(s, models[n], view, vmap, evidence) for n, s in sensors.items()}
    if measurement == "model-persistent":
        return {n: PersistentModelMeasurement(s, models[n], view, vmap, evidence) for n, s in sensors.items()}
    if measurement != "pipeline":
        raise ValueError(f"measurement must be one of {MEASUREMENTS}, got {measurement!r}")
    from ..detect import load_detector

    for n, d in (detectors or {}).items():  # a detector: called on a frame, of its own sensor
        if d is not None and (not callable(d) or getattr(d, "sensor", n) != n):
            what = f"the {d.sensor}'s detector" if callable(d) else repr(d)
            raise ValueError(f"detectors[{n!r}] must be the {n}'s detector (load_detector({n!r})), got {what}")
    timing = {} if timing is None else timing
    wld = worlds.get(world)
    return {
        n: PipelineMeasurement(
            s,
            models[n],
            view,
            vmap,
            scene,
            (detectors or {}).get(n) or load_detector(n, world=wld),
            timing,
            rule,
            wld,
            evidence,
        )
        for n, s in sensors.items()
    }
