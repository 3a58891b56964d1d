"""The project's underwater sensor simulator (the paper used MARUS): open3d ray casting renders
camera and forward-looking sonar images with ground-truth instance masks.

``import litterlab.sim`` (or ``ll.sim``) loads open3d; the rest of litterlab never does.
"""

from .camera import CameraFrame, render_camera
from .sonar import SonarFrame, fan_image, render_sonar
from .world import World, world

__all__ = ["CameraFrame", "SonarFrame", "World", "fan_image", "render_camera", "render_sonar", "world"]
