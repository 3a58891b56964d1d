"""litterlab: active mapping of underwater litter with camera-sonar fusion.

The research companion to Rețe, Boros and Bușoniu, *Active Mapping of Underwater Litter Using
Camera-Sonar Fusion*. ``import litterlab as ll`` gives the scene, the voxel map, the sensors and
their tables, the planners and the episode runner. The subpackages follow the data flow:

- :mod:`litterlab.world`: scenes, sensor geometry and the two worlds (``ll.worlds``: ``paper``,
  ``seabed``);
- :mod:`litterlab.sim`: the ray-cast camera and sonar (open3d);
- :mod:`litterlab.detect`: the torch segmenters and temperature scaling;
- :mod:`litterlab.mapping`: the voxel map, eq. (1)/(2), sensor tables and their calibration;
- :mod:`litterlab.planning`: eq. (6), the lawnmower, beyond-the-paper planners, ``make_planner``;
- :mod:`litterlab.episode`: the plan-fly-sense-update loop;
- :mod:`litterlab.experiments`: the paper's experiments, comparisons, sweeps, statistics;
- :mod:`litterlab.viz`: plots, the figure registry, widgets, the 3D view.

``ll.sim`` (open3d), ``ll.detect`` (torch), ``ll.experiments`` and the drawing modules
(``ll.plots``, ``ll.figures``, ``ll.widgets``, ``ll.view3d``) load on first use, so model-mode
work never pays for open3d or torch.
"""

from __future__ import annotations

import importlib as _importlib
from types import ModuleType as _ModuleType

from ._util.lazy import public_dir as _public_dir
from ._version import __version__
from .episode import EpisodeResult, run_episode
from .mapping import SensorModel, VoxelMap
from .planning import ActivePlanner, Lawnmower, Planner, make_planner
from .world import Camera, LitterObject, Pose, Scene, Seafloor, Sonar, make_sensor, worlds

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
    "__version__",
    "make_planner",
    "make_sensor",
    "run_episode",
    "worlds",
]

#: Subpackages and modules that load on first use, by the name ``ll.NAME`` gives them.
_LAZY = {
    "record": "litterlab.record",
    "sim": "litterlab.sim",
    "detect": "litterlab.detect",
    "experiments": "litterlab.experiments",
    "viz": "litterlab.viz",
    "plots": "litterlab.viz.plots",
    "figures": "litterlab.viz.figures",
    "widgets": "litterlab.viz.widgets",
    "view3d": "litterlab.viz.view3d",
}


def __getattr__(name: str) -> _ModuleType:
    if name in _LAZY:
        module = _importlib.import_module(_LAZY[name])
        globals()[name] = module
        return module
    raise AttributeError(f"module 'litterlab' has no attribute {name!r}")


__dir__ = _public_dir(__name__, [*__all__, *_LAZY])  # the lazy subpackages too, before they load
