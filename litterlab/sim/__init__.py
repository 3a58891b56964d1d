"""The project's underwater sensor simulator (the paper used MARUS): open3d ray casting renders
camera and forward-looking sonar images with ground-truth instance masks.

- :mod:`.camera`: :func:`render_camera`; :mod:`.sonar`: :func:`render_sonar`,
  :func:`echo_vs_range` and its echo chain (:mod:`.acoustics`); :mod:`.raycast`: the ray-casting
  scene (open3d, :class:`RaycastScene`); every renderer takes ``world=`` (:mod:`litterlab.world.worlds`);
- :mod:`.datasets`: training sets of rendered frames with instance masks, :data:`~.datasets.SPLITS`.

Its names load on first use: ``ll.sim.render_camera`` (or ``from litterlab.sim import ...``)
loads open3d; importing a light module of it, such as :mod:`.datasets` for its splits, does not.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .._util.lazy import lazy_names, public_dir

if TYPE_CHECKING:
    from .camera import CameraFrame, render_camera
    from .raycast import RaycastScene, raycast_scene
    from .sonar import SonarFrame, echo_vs_range, fan_image, render_sonar

_LAZY = {
    "CameraFrame": ".camera",
    "render_camera": ".camera",
    "SonarFrame": ".sonar",
    "fan_image": ".sonar",
    "echo_vs_range": ".sonar",
    "render_sonar": ".sonar",
    "RaycastScene": ".raycast",
    "raycast_scene": ".raycast",
}

__all__ = [
    "CameraFrame",
    "RaycastScene",
    "SonarFrame",
    "echo_vs_range",
    "fan_image",
    "raycast_scene",
    "render_camera",
    "render_sonar",
]


_load = lazy_names(__name__, _LAZY)


def __getattr__(name: str) -> Any:
    return _load(name, globals())


__dir__ = public_dir(__name__, __all__)
