"""Synthetic training data: camera or sonar frames with instance masks, as the paper generated in
MARUS — frames with no object, one object and several, both classes, objects at varied ranges
and bearings (and sometimes cut by the image edge).

Sample ``i`` of a split is drawn from its own seed sequence ``(seed, split, i)``, so a dataset is
deterministic, and its first ``n`` samples do not depend on how many are generated.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._util import validate as v
from .._util.io import atomic_savez, read_npz
from ..world import worlds
from ..world.clutter import DEFAULT_DENSITY
from ..world.scene import Scene
from ..world.sensors import Camera, Pose, Sonar, check_sensor
from ..world.worlds import DEFAULT_WORLD, World

if TYPE_CHECKING:
    from .camera import CameraFrame
    from .sonar import SonarFrame

#: The dataset splits, and the offset each adds to a frame's seed.
SPLITS = {"train": 0, "val": 1, "test": 2}
#: Horizontal distance and bearing ranges at which objects are placed (m, deg). The bearing
#: range reaches past each sensor's half-FOV so some objects are cut by the image edge.
PLACEMENT = {"camera": ((1.0, 8.0), 45.0), "sonar": ((3.0, 29.0), 64.0)}
P_EMPTY, P_SINGLE = 0.2, 0.4
MAX_OBJECTS = 5


@dataclass
class Dataset:
    """Frames of one sensor and split: ``images``, ``instance`` (-1 background or object index
    within the frame), ``label`` (0 background, 1 cube, 2 sphere), ``objects`` (one row per
    object: frame, class label, range (m), bearing (rad), size (m)), and the settings."""

    sensor: str
    split: str
    seed: int
    images: np.ndarray
    instance: np.ndarray
    label: np.ndarray
    objects: np.ndarray
    world: str = DEFAULT_WORLD

    def __len__(self) -> int:
        return len(self.images)

    def save(self, path) -> Path:
        return atomic_savez(
            Path(path),
            images=self.images,
            instance=self.instance,
            label=self.label,
            objects=self.objects,
            sensor=np.array(self.sensor),
            split=np.array(self.split),
            seed=np.array(self.seed),
            world=np.array(self.world),
        )

    @classmethod
    def load(cls, path) -> Dataset:
        z = read_npz(path, "litterlab dataset", "make it with `litterlab dataset`")
        try:
            return cls(
                str(z["sensor"]),
                str(z["split"]),
                int(z["seed"]),
                z["images"],
                z["instance"],
                z["label"],
                z["objects"],
                str(z["world"]),
            )
        except (KeyError, ValueError) as e:
            raise ValueError(f"{path} is not a valid litterlab dataset: {e}") from None


def default_path(sensor: str, split: str, world: str | World = DEFAULT_WORLD) -> Path:
    """``data/datasets/WORLD/SENSOR_SPLIT.npz``."""
    return worlds.get(world).datasets / f"{sensor}_{split}.npz"


def sample(sensor: str, split: str, seed: int, i: int, world: str | World = DEFAULT_WORLD):
    """Scene, pose and render settings of sample ``i`` in ``world`` (deterministic; the draws
    are the same in every world, which then drops the clutter or fixes the water as it has them)."""
    w = worlds.get(world)
    rng = np.random.default_rng([seed, SPLITS[split], i])
    yaw = float(rng.uniform(-math.pi, math.pi))
    pose = Pose(0.0, 0.0, -18.0, yaw)
    u = rng.uniform()
    n = 0 if u < P_EMPTY else 1 if u < P_EMPTY + P_SINGLE else int(rng.integers(2, MAX_OBJECTS + 1))
    (r_lo, r_hi), b_max = PLACEMENT[sensor]
    placed: list[tuple[float, float]] = []
    objects = []
    for _ in range(n):
        for _try in range(50):
            r = rng.uniform(r_lo, r_hi)
            b = math.radians(rng.uniform(-b_max, b_max))
            x, y = r * math.cos(yaw + b), r * math.sin(yaw + b)
            if all(math.hypot(x - a, y - c) > 1.0 for a, c in placed):
                break
        else:
            continue
        placed.append((x, y))
        objects.append(
            {
                "class": ("cube", "sphere")[int(rng.integers(2))],
                "center": [x, y],
                "size": round(float(rng.uniform(0.4, 0.6)), 3),
            }
        )
    reach = r_hi + 3
    # Natural clutter (background, never an instance) from a bare floor to twice the default.
    clutter = {"density": round(float(rng.uniform(0.0, 2 * DEFAULT_DENSITY)), 4), "seed": int(rng.integers(2**31))}
    scene = Scene.from_dict(
        {
            "name": f"{sensor}-{split}-{i}",
            "bounds": [[-reach, reach], [-reach, reach]],
            "depth": -18.0,
            "seafloor": {
                "z": float(-21.0 + rng.uniform(-0.4, 0.4)),
                "relief": float(rng.uniform(0.0, 0.4)),
                "seed": int(rng.integers(2**31)),
                "clutter": clutter,
            },
            "objects": objects,
        }
    )
    settings = {"seed": int(rng.integers(2**31)), "turbidity": float(rng.uniform(*w.turbidity_range))}
    return w.scene(scene), pose, settings


def render_sample(
    sensor: str,
    split: str,
    seed: int,
    i: int,
    world: str | World = DEFAULT_WORLD,
    camera: Camera | None = None,
    sonar: Sonar | None = None,
) -> tuple[Scene, Pose, CameraFrame | SonarFrame, Camera | Sonar]:
    """Sample ``i`` of a split rendered (:func:`sample`): its scene, pose, frame and sensor, the
    frame :func:`make_dataset` stores at index ``i``."""
    from .camera import render_camera
    from .sonar import render_sonar

    scene, pose, st = sample(sensor, split, seed, i, world)
    if sensor == "camera":
        f = render_camera(scene, pose, seed=st["seed"], turbidity=st["turbidity"], camera=camera, world=world)
        return scene, pose, f, camera or Camera.paper()
    return scene, pose, render_sonar(scene, pose, seed=st["seed"], sonar=sonar, world=world), sonar or Sonar.paper()


def busiest_sample(
    sensor: str, split: str, n: int, seed: int = 0, world: str | World = DEFAULT_WORLD
) -> tuple[int, CameraFrame | SonarFrame]:
    """The first of the split's ``n`` frames with the most objects in view (distinct instance
    ids), and that frame, rendering as few frames as it can.

    A frame shows at most the objects its sample placed, so the samples are drawn (no
    rendering) and, in index order, those that placed the most are rendered until one shows all
    of them: that is the first argmax over all ``n`` frames. Only if none does are the rest
    rendered too. Same answer as rendering the split and taking the argmax, in a few renders.
    """
    check_sensor(sensor)
    n = v.positive_int("n", n, 1, 1_000_000)
    placed = np.array([len(sample(sensor, split, seed, i, world)[0].objects) for i in range(n)])
    best, best_i, best_f = -1, n, None
    for i in sorted(range(n), key=lambda k: (-placed[k], k)):
        if (placed[i], -i) < (best, -best_i):  # it cannot show more, nor as many from earlier
            break
        f = render_sample(sensor, split, seed, i, world)[2]
        count = len(np.unique(f.instance[f.instance >= 0]))
        if (count, -i) > (best, -best_i):
            best, best_i, best_f = count, i, f
    assert best_f is not None
    return best_i, best_f


def make_dataset(
    sensor: str,
    split: str,
    n: int,
    seed: int = 0,
    progress: bool = True,
    camera: Camera | None = None,
    sonar: Sonar | None = None,
    world: str | World = DEFAULT_WORLD,
) -> Dataset:
    """Render ``n`` frames of ``sensor`` for ``split`` in ``world``."""
    check_sensor(sensor)
    if split not in SPLITS:
        raise ValueError(f"split must be one of {tuple(SPLITS)}, got {split!r}")
    n = v.positive_int("n", n, 1, 1_000_000)
    seed = v.positive_int("seed", seed, 0, 2**32 - 1)
    it = range(n)
    if progress:
        from tqdm.auto import tqdm

        it = tqdm(it, desc=f"{sensor} {split}", unit="frame", file=sys.stderr)
    images, instances, labels, rows = [], [], [], []
    for i in it:
        scene, pose, f, s = render_sample(sensor, split, seed, i, world, camera=camera, sonar=sonar)
        images.append(f.image)
        instances.append(f.instance.astype(np.int16))
        labels.append(f.label)
        if scene.objects:
            r, th = s.range_bearing(pose, scene.object_centers())
            for j, o in enumerate(scene.objects):
                rows.append((i, 1 if o.cls == "cube" else 2, r[j], th[j], o.size))
    objects = np.array(rows, dtype=np.float32).reshape(-1, 5)
    name = worlds.get(world).name
    return Dataset(sensor, split, seed, np.stack(images), np.stack(instances), np.stack(labels), objects, name)
