"""The one place litterlab imports open3d (lazily, by the modules that need it)."""

import os

# open3d starts a WebRTC visualiser and prints a banner whenever it is imported inside Jupyter;
# litterlab draws with matplotlib, so neither is wanted.
os.environ.setdefault("OPEN3D_DISABLE_WEB_VISUALIZER", "true")

import open3d

__all__ = ["open3d"]
