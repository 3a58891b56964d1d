"""UUV pose and the two sensors' geometry: mounting transform, field of view, range and
bearing, and projection into the image (camera pixel, sonar range/bearing cell).

Frames: world x east, y north, z up; body x forward, y port (left), z up; a sensor frame is the
body frame moved by the mount offset and pitched down by ``pitch`` about its y axis, so the
sensor looks along its own +x. Range is the distance from the sensor origin; bearing is the
azimuth ``atan2(y_s, x_s)`` in the sensor frame (0 straight ahead, positive to port), elevation
``atan2(z_s, hypot(x_s, y_s))``.

Every geometric function is written once on broadcastable coordinate arrays, so the same code
serves a list of points (``in_view(pose, points)``) and the map's lattice (``(layers, ny, nx)``
arrays in the planner and the episode loop).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .._util import validate as v

#: The sensors' far range (m), one place each: the paper's sonar sees 30 m ahead, our camera 8 m
#: (docs/design.md). Table bins, sweeps' "no cut" reach and the explorer's slider follow them.
SONAR_RANGE = 30.0
CAMERA_RANGE = 8.0


@dataclass(frozen=True)
class Pose:
    """UUV pose: position (m) and yaw (rad from +x, counter-clockwise). The UUV stays level.

    Parameters
    ----------
    x, y, z : float
        Position (m): east, north, up.
    yaw : float
        Heading (rad from +x, counter-clockwise).
    """

    x: float
    y: float
    z: float
    yaw: float = 0.0

    def __post_init__(self):
        for name in ("x", "y", "z", "yaw"):
            object.__setattr__(self, name, v.finite(f"pose.{name}", getattr(self, name)))

    @classmethod
    def of(cls, pose: object) -> Pose:
        """``pose`` as a :class:`Pose`: one already, or a sequence ``(x, y, z[, yaw])``.

        Parameters
        ----------
        pose : Pose or sequence of float
            The pose, or its numbers.
        """
        if isinstance(pose, cls):
            return pose
        if isinstance(pose, str) or not isinstance(pose, Sequence | np.ndarray) or len(pose) not in (3, 4):
            raise ValueError(f"pose must be a Pose or (x, y, z[, yaw]), got {pose!r}")
        return cls(*pose)


class Sensor:
    """Common geometry of a sensor rigidly mounted on the UUV (the paper's ``q_s = T_s q``).

    Parameters
    ----------
    name : str
        ``"camera"`` or ``"sonar"``.
    rate : float
        Sampling rate (Hz).
    offset : (3,) float
        Mount position in the body frame (m).
    pitch : float
        Downward pitch of the boresight (rad).
    min_range, max_range : float
        Range limits (m).
    """

    name = "sensor"
    #: tan of half the horizontal and the vertical field of view (set by each sensor).
    _tan_h: float
    _tan_v: float

    def __init__(
        self, rate: float, offset=(0.0, 0.0, 0.0), pitch: float = 0.0, min_range: float = 0.1, max_range: float = 30.0
    ):
        self.rate = v.finite(f"{self.name}.rate", rate, 0.0, 1000.0, lo_open=True)
        off = np.asarray(offset, dtype=float)
        if off.shape != (3,) or not np.isfinite(off).all() or np.abs(off).max() > 10:
            raise ValueError(f"{self.name}.offset must be three finite numbers within 10 m, got {offset!r}")
        self.offset = off
        self.pitch = v.finite(f"{self.name}.pitch", pitch, -math.pi / 2, math.pi / 2)
        self.max_range = v.finite(f"{self.name}.max_range", max_range, 0.0, 1000.0, lo_open=True)
        self.min_range = v.finite(f"{self.name}.min_range", min_range, 0.0, self.max_range, hi_open=True)

    # ------------------------------------------------------------------ transforms
    def origin(self, pose: Pose) -> tuple[float, float, float]:
        """Sensor origin in the world: the mount offset turned by the yaw, added to the pose."""
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        ox, oy, oz = self.offset
        return pose.x + c * ox - s * oy, pose.y + s * ox + c * oy, pose.z + oz

    def mount(self, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """Sensor origin (3,) and rotation (3, 3) whose columns are the sensor axes in the world."""
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        cb, sb = math.cos(self.pitch), math.sin(self.pitch)
        origin = np.array(self.origin(pose))
        rot = np.array([[c * cb, -s, c * sb], [s * cb, c, s * sb], [-sb, 0.0, cb]])
        return origin, rot

    def to_sensor(self, pose: Pose, x, y, z):
        """World coordinates (broadcastable arrays) to sensor-frame ``(xs, ys, zs)``."""
        oz = self.origin(pose)[2]
        fwd, lat = self.level_frame(pose, x, y)
        return self.pitch_frame(fwd, lat, z - oz)

    def level_frame(self, pose: Pose, x, y):
        """Horizontal coordinates relative to the sensor origin, in the level (unpitched) frame:
        ``(forward, port)``."""
        ox, oy, _ = self.origin(pose)
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        dx, dy = x - ox, y - oy
        return c * dx + s * dy, c * dy - s * dx

    def pitch_frame(self, fwd, lat, dz):
        """Level-frame ``(forward, port, up)`` offsets to the pitched sensor frame ``(xs, ys, zs)``."""
        cb, sb = math.cos(self.pitch), math.sin(self.pitch)
        return cb * fwd - sb * dz, lat, sb * fwd + cb * dz

    def column_cull(self, fwd, lat, dz_lo: float, dz_hi: float, reach: float):
        """Conservative test on level-frame columns: can a voxel of the column with ``dz`` in
        ``[dz_lo, dz_hi]`` be in view within ``reach``? (False only where none can.)"""
        # Pitched, xs = cos(b) fwd - sin(b) dz, and a voxel in the fan has |ys| <= tan(hfov/2) xs.
        cb, sb = math.cos(self.pitch), math.sin(self.pitch)
        xs_max = cb * fwd + max(-sb * dz_lo, -sb * dz_hi)
        return (fwd * fwd + lat * lat <= reach * reach) & (np.abs(lat) <= self._tan_h * xs_max) & (xs_max > 0)

    def fov_local(self, xs, ys, zs) -> np.ndarray:
        """Field-of-view test on sensor-frame coordinates; subclasses define the shape."""
        raise NotImplementedError

    # ------------------------------------------------------------------ public, on points
    def in_view(self, pose: Pose, points: ArrayLike) -> np.ndarray:
        """Which of ``points`` (N, 3) lie in the field of view: (N,) bool."""
        p = _points(points)
        return np.asarray(self.fov_local(*self.to_sensor(pose, p[:, 0], p[:, 1], p[:, 2])), dtype=bool)

    def range_bearing(self, pose: Pose, points: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Range (m) and bearing (rad) of ``points`` (N, 3) from the sensor's own mount."""
        p = _points(points)
        xs, ys, zs = self.to_sensor(pose, p[:, 0], p[:, 1], p[:, 2])
        return np.sqrt(xs * xs + ys * ys + zs * zs), np.arctan2(ys, xs)

    def describe(self) -> dict:
        return {
            "name": self.name,
            "rate_hz": self.rate,
            "offset_m": self.offset.tolist(),
            "pitch_deg": math.degrees(self.pitch),
            "range_m": [self.min_range, self.max_range],
        }


class Camera(Sensor):
    """Pinhole camera: vertical FOV ``vfov``, image ``width`` x ``height``, pitched down.

    Its range is limited by underwater visibility (``max_range``).

    Parameters
    ----------
    rate : float
        Frames per second (the paper's 15 Hz).
    vfov : float
        Vertical field of view (rad; the paper's 60 deg).
    width, height : int
        Image size (pixels, 4:3).
    offset : (3,) float
        Mount position in the body frame (m).
    pitch : float
        Downward pitch of the optical axis (rad).
    min_range, max_range : float
        Range limits (m); the far one set by underwater visibility.
    """

    name = "camera"

    def __init__(
        self,
        rate: float = 15.0,
        vfov: float = math.radians(60),
        width: int = 160,
        height: int = 120,
        offset=(0.4, 0.0, -0.1),
        pitch: float = math.radians(45),
        min_range: float = 0.1,
        max_range: float = CAMERA_RANGE,
    ):
        super().__init__(rate, offset, pitch, min_range, max_range)
        self.vfov = v.finite("camera.vfov", vfov, 0.0, math.radians(170), lo_open=True)
        self.width = v.positive_int("camera.width", width, 8, 8192)
        self.height = v.positive_int("camera.height", height, 8, 8192)
        self.focal = (self.height / 2) / math.tan(self.vfov / 2)  # pixels, square pixels
        self.hfov = 2 * math.atan((self.width / 2) / self.focal)
        self._tan_h, self._tan_v = math.tan(self.hfov / 2), math.tan(self.vfov / 2)

    @classmethod
    def paper(cls) -> Camera:
        """The paper's camera: 15 Hz, 60 deg vertical FOV (4:3 image, pitch and range are ours)."""
        return cls()

    def fov_local(self, xs, ys, zs):
        r2 = xs * xs + ys * ys + zs * zs
        return (
            (xs > 0)
            & (np.abs(ys) <= self._tan_h * xs)
            & (np.abs(zs) <= self._tan_v * xs)
            & (r2 <= self.max_range**2)
            & (r2 >= self.min_range**2)
        )

    def project(self, pose: Pose, points: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Pixel coordinates ``(u, v)`` (column, row; pixel ``(j, i)`` spans ``[j, j+1) x [i, i+1)``).

        Points behind the camera get NaN.

        Parameters
        ----------
        pose : Pose
            The UUV's pose.
        points : (N, 3) float
            World points (m).
        """
        p = _points(points)
        xs, ys, zs = self.to_sensor(pose, p[:, 0], p[:, 1], p[:, 2])
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = np.where(xs > 0, 1.0 / xs, np.nan)
        return self.width / 2 - self.focal * ys * inv, self.height / 2 - self.focal * zs * inv

    def pixel_rays(self) -> np.ndarray:
        """Unit ray directions through every pixel centre in the sensor frame, (H, W, 3), read-only
        (computed once per image geometry: every frame casts them)."""
        return _pixel_rays(self.width, self.height, self.focal)

    def describe(self) -> dict:
        return {
            **super().describe(),
            "vfov_deg": math.degrees(self.vfov),
            "hfov_deg": math.degrees(self.hfov),
            "image": [self.height, self.width],
        }


class Sonar(Sensor):
    """Forward-looking sonar: ``hfov`` x ``vfov`` fan out to ``max_range``, pitched down.

    Its polar image has ``n_ranges`` range bins over ``[min_range, max_range]`` (rows, near to
    far) and ``n_beams`` bearing bins over ``[-hfov/2, hfov/2]`` (columns, port to starboard,
    i.e. as the fan looks from above with the sonar pointing up the page).

    Parameters
    ----------
    rate : float
        Pings per second (the paper's 20 Hz).
    hfov, vfov : float
        Horizontal and vertical aperture (rad; the paper's 120 x 60 deg).
    offset : (3,) float
        Mount position in the body frame (m).
    pitch : float
        Downward pitch of the fan's axis (rad).
    min_range, max_range : float
        Range limits (m; the paper's 30 m far).
    n_ranges, n_beams : int
        Range bins (rows) and beams (columns) of the polar image.
    """

    name = "sonar"

    def __init__(
        self,
        rate: float = 20.0,
        hfov: float = math.radians(120),
        vfov: float = math.radians(60),
        offset=(0.5, 0.0, 0.0),
        pitch: float = math.radians(20),
        min_range: float = 0.5,
        max_range: float = SONAR_RANGE,
        n_ranges: int = 200,
        n_beams: int = 96,
    ):
        super().__init__(rate, offset, pitch, min_range, max_range)
        self.hfov = v.finite("sonar.hfov", hfov, 0.0, math.radians(179), lo_open=True)
        self.vfov = v.finite("sonar.vfov", vfov, 0.0, math.radians(179), lo_open=True)
        self.n_ranges = v.positive_int("sonar.n_ranges", n_ranges, 2, 8192)
        self.n_beams = v.positive_int("sonar.n_beams", n_beams, 2, 8192)
        self._tan_h, self._tan_v = math.tan(self.hfov / 2), math.tan(self.vfov / 2)

    @classmethod
    def paper(cls) -> Sonar:
        """The paper's sonar: 20 Hz, 120 x 60 deg, 30 m (pitch and bin counts are ours)."""
        return cls()

    @property
    def range_res(self) -> float:
        return (self.max_range - self.min_range) / self.n_ranges

    @property
    def bearing_res(self) -> float:
        return self.hfov / self.n_beams

    @property
    def ranges(self) -> np.ndarray:
        """Range-bin centres (m), near to far."""
        return self.min_range + (np.arange(self.n_ranges) + 0.5) * self.range_res

    @property
    def bearings(self) -> np.ndarray:
        """Bearing-bin centres (rad), port (+) to starboard (-)."""
        return self.hfov / 2 - (np.arange(self.n_beams) + 0.5) * self.bearing_res

    def fov_local(self, xs, ys, zs):
        h2 = xs * xs + ys * ys
        r2 = h2 + zs * zs
        return (
            (xs > 0)
            & (np.abs(ys) <= self._tan_h * xs)
            & (zs * zs <= self._tan_v**2 * h2)
            & (r2 <= self.max_range**2)
            & (r2 >= self.min_range**2)
        )

    def project(self, pose: Pose, points: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Polar image cell ``(range_bin, bearing_bin)`` of ``points``; -1 outside the image.

        Parameters
        ----------
        pose : Pose
            The UUV's pose.
        points : (N, 3) float
            World points (m).
        """
        r, th = self.range_bearing(pose, points)
        i = np.floor((r - self.min_range) / self.range_res).astype(np.int64)
        j = np.floor((self.hfov / 2 - th) / self.bearing_res).astype(np.int64)
        bad = (i < 0) | (i >= self.n_ranges) | (j < 0) | (j >= self.n_beams)
        return np.where(bad, -1, i), np.where(bad, -1, j)

    def to_fan(self, polar: np.ndarray, width: int = 480) -> tuple[np.ndarray, tuple[float, float, float, float]]:
        """A polar image (range bins x beams) resampled to a fan seen from above, sonar pointing up
        the page, port on the left. Returns the image (NaN outside the fan) and its ``extent``
        (left, right, bottom, top) in metres for ``imshow(..., extent=extent, origin="lower")``.

        Parameters
        ----------
        polar : (n_ranges, n_beams) array
            A polar sonar image.
        width : int
            Width of the fan image (pixels).
        """
        polar = np.asarray(polar)
        if polar.shape[:2] != (self.n_ranges, self.n_beams):
            raise ValueError(f"polar image must be {self.n_ranges} x {self.n_beams}, got {polar.shape}")
        half = self.max_range * math.sin(self.hfov / 2)
        height = round(width * self.max_range / (2 * half))
        X, Y = np.meshgrid(np.linspace(-half, half, width), np.linspace(0, self.max_range, height))
        r, th = np.hypot(X, Y), np.arctan2(-X, Y)  # +x is starboard; bearing is + to port
        i = np.floor((r - self.min_range) / self.range_res).astype(int)
        j = np.floor((self.hfov / 2 - th) / self.bearing_res).astype(int)
        inside = (i >= 0) & (i < self.n_ranges) & (j >= 0) & (j < self.n_beams)
        out = np.full(X.shape, np.nan)
        out[inside] = polar[i[inside], j[inside]]
        return out, (-half, half, 0.0, self.max_range)

    def describe(self) -> dict:
        return {
            **super().describe(),
            "hfov_deg": math.degrees(self.hfov),
            "vfov_deg": math.degrees(self.vfov),
            "image": [self.n_ranges, self.n_beams],
        }


SENSORS: dict[str, type[Camera] | type[Sonar]] = {"camera": Camera, "sonar": Sonar}
#: The sensor sets of the experiments, sweeps and explorer, by name; fusion is "camera+sonar".
SENSOR_SETS: dict[str, tuple[str, ...]] = {
    "camera+sonar": ("camera", "sonar"),
    "sonar": ("sonar",),
    "camera": ("camera",),
}


def check_sensor(name: object) -> str:
    """``name`` if it names a sensor of :data:`SENSORS`, else one ``ValueError``."""
    if not isinstance(name, str) or name not in SENSORS:
        raise ValueError(f"sensor must be 'camera' or 'sonar', got {name!r}")
    return name


def make_sensor(name: str) -> Camera | Sonar:
    """The paper's sensor called ``name``.

    Parameters
    ----------
    name : {"camera", "sonar"}
        Which sensor (:data:`SENSORS`).
    """
    return SENSORS[check_sensor(name)].paper()


#: Each sensor's sampling rate in the paper (Hz): camera 15, sonar 20.
PAPER_RATES: dict[str, float] = {n: make_sensor(n).rate for n in SENSORS}


def sensor_names(sensors) -> list[str]:
    """Validated, de-duplicated sensor names from a sequence or a comma-separated string."""
    if isinstance(sensors, str):
        sensors = [s for s in sensors.split(",") if s]
    names = list(dict.fromkeys(sensors))
    if not names:
        raise ValueError("sensors must name at least one of 'camera', 'sonar'")
    for n in names:
        if n not in SENSORS:
            raise ValueError(f"sensors must be 'camera' and/or 'sonar', got {n!r}")
    return names


@functools.lru_cache(maxsize=8)
def _pixel_rays(width: int, height: int, focal: float) -> np.ndarray:
    j, i = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    d = np.stack([np.full(j.shape, focal), width / 2 - j, height / 2 - i], axis=-1)
    rays = d / np.linalg.norm(d, axis=-1, keepdims=True)
    rays.flags.writeable = False
    return rays


def _points(points) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    if p.ndim == 1 and p.shape == (3,):
        p = p[None]
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points must be an (N, 3) array, got shape {p.shape}")
    return p
