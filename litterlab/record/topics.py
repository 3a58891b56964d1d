"""The topics of a litterlab recording, and what a recording of your own must carry to be mapped.

Times are the episode clock (60 Hz ticks) as nanoseconds from the start. Foxglove's schemas
(``foxglove.*``, protobuf) are for viewing; the ``/litterlab/*`` topics (JSON) carry exactly
what rebuilding the map needs (:func:`litterlab.record.map_from_recording`).

============================  ===========================  ==========================================
topic                         schema                       what
============================  ===========================  ==========================================
``/tf``                       foxglove.FrameTransforms     ``world`` -> ``uuv`` per sample; ``uuv`` ->
                                                           ``sonar``, ``camera`` (mounts) at the start
``/uuv/pose``                 foxglove.PoseInFrame         the UUV's pose at every sensor sample
``/sonar/image``              foxglove.RawImage (mono8)    the polar frame (range bins x beams)
``/sonar/fan``                foxglove.CompressedImage     the same as a fan seen from above (png)
``/camera/image``             foxglove.CompressedImage     the camera frame (png, lossless)
``/{sensor}/detections``      foxglove.ImageAnnotations    boxes, class, scores, kept or not
``/{sensor}/detections/mask`` foxglove.RawImage (mono8)    the union of the kept masks (255)
``/map``                      foxglove.PointCloud          voxel centres with ``b`` (1 Hz, and at the end)
``/planner/waypoint``         foxglove.PoseInFrame         each chosen waypoint
``/truth/objects``            foxglove.SceneUpdate         the litter objects (ground truth), once
``/litterlab/scene``          JSON                         the scene (its JSON format; a point floor's
                                                           points inline, not its file name), once
``/litterlab/episode``        JSON                         sensors, mode, seed, the sensor tables
``/litterlab/sample``         JSON                         per sensor sample: seq, sensor, exact pose
                                                           ``[x, y, z, yaw]``, voxels in view, and in
                                                           model mode the voxels that measured z = 1
``/litterlab/decision``       JSON                         waypoint ``[x, y, yaw]`` and its eq. (6) score
``/litterlab/found``          JSON                         an object first found: index, distance, time,
                                                           and how many are found so far
============================  ===========================  ==========================================

To map a survey of your own, a recording needs ``/litterlab/scene`` (or pass the scene), and per
sensor sample a ``/litterlab/sample`` message (``seq``, ``sensor``, ``pose``) with, at the same
log time, either the frame (``/sonar/image`` or ``/camera/image``: the detectors run on it) or the
kept-detection mask (``/{sensor}/detections/mask``). Without ``/litterlab/episode`` the shipped
sensor tables are used.
"""

TF = "/tf"
POSE = "/uuv/pose"
MAP = "/map"
WAYPOINT = "/planner/waypoint"
TRUTH = "/truth/objects"
SCENE = "/litterlab/scene"
EPISODE = "/litterlab/episode"
SAMPLE = "/litterlab/sample"
DECISION = "/litterlab/decision"
FOUND = "/litterlab/found"


def image(sensor: str) -> str:
    return f"/{sensor}/image"


def detections(sensor: str) -> str:
    return f"/{sensor}/detections"


def mask(sensor: str) -> str:
    return f"/{sensor}/detections/mask"


FAN = "/sonar/fan"
CLOCK_NS = 10**9  # nanoseconds per second


def tick_ns(tick: int, clock_hz: int) -> int:
    """Log time (ns) of an episode clock tick."""
    return round(tick * CLOCK_NS / clock_hz)
