"""The world the UUV searches: scenes (search area, known seafloor, litter) and the sensors'
geometry (pose, mounts, fields of view, projection).

- :mod:`.scene`: :class:`Scene`, :class:`LitterObject`, the JSON format,
  :func:`band_cells_inside` (which voxels of the map an object holds).
- :mod:`.specs`: :func:`resolve_scene` and :func:`one_scene` (scenes named by a spec string,
  :data:`SCENE_SPECS`), :func:`survey`, :func:`check_scene` (what every entry point takes a
  scene through).
- :mod:`.seafloor`: :class:`Seafloor`, the known height field (relief or bathymetry points).
- :mod:`.clutter`: :class:`Clutter`, natural boulders, slabs, cobbles and shell patches.
- :mod:`.sensors`: :class:`Pose`, :class:`Camera`, :class:`Sonar`, :func:`make_sensor`,
  :func:`check_sensor`, :data:`SENSOR_SETS`, :data:`PAPER_RATES`, the far ranges :data:`SONAR_RANGE` and
  :data:`CAMERA_RANGE`.
- :mod:`.worlds`: the two worlds, ``worlds.get("paper" | "seabed")`` -> ``World`` (``ll.worlds``;
  documented there).
"""

from . import worlds  # noqa: F401  (ll.worlds; documented there)
from .clutter import KINDS as CLUTTER_KINDS
from .clutter import Clutter, ClutterItem
from .scene import (
    BAND_LAYERS,
    CLASSES,
    PAPER_SCENES,
    VOXEL_SIZE,
    LitterObject,
    Scene,
    band_cells_inside,
)
from .seafloor import Seafloor, load_points
from .sensors import (
    CAMERA_RANGE,
    PAPER_RATES,
    SENSOR_SETS,
    SENSORS,
    SONAR_RANGE,
    Camera,
    Pose,
    Sensor,
    Sonar,
    check_sensor,
    make_sensor,
    sensor_names,
)
from .specs import SCENE_SPECS, check_scene, one_scene, resolve_scene, survey
from .worlds import World  # noqa: F401  (documented under ll.worlds)

__all__ = [
    "BAND_LAYERS",
    "CAMERA_RANGE",
    "CLASSES",
    "CLUTTER_KINDS",
    "PAPER_RATES",
    "PAPER_SCENES",
    "SCENE_SPECS",
    "SENSORS",
    "SENSOR_SETS",
    "SONAR_RANGE",
    "VOXEL_SIZE",
    "Camera",
    "Clutter",
    "ClutterItem",
    "LitterObject",
    "Pose",
    "Scene",
    "Seafloor",
    "Sensor",
    "Sonar",
    "band_cells_inside",
    "check_scene",
    "check_sensor",
    "load_points",
    "make_sensor",
    "one_scene",
    "resolve_scene",
    "sensor_names",
    "survey",
]
