"""Write an episode as it runs to an MCAP file with Foxglove's schemas (:mod:`.topics`).

The episode loop calls the :class:`Recorder`'s hooks (it is an
:class:`~litterlab.episode.observer.EpisodeObserver`): :meth:`~Recorder.start`,
:meth:`~Recorder.sample` after every sensor sample, :meth:`~Recorder.decision` after every
waypoint choice, :meth:`~Recorder.found` when an object is first found, :meth:`~Recorder.map`
once a second and :meth:`~Recorder.close` at the end. The recorder writes through a private
``foxglove.Context``, so two recordings in one process never share a channel.
"""

from __future__ import annotations

import io
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from .._util.io import ensure_folder
from ..detect.rules import DEFAULT_RULE, check_rule
from ..episode.loop import run_episode
from ..episode.motion import CLOCK_HZ
from ..episode.result import EpisodeResult
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import VoxelMap
from ..world.scene import Scene
from ..world.sensors import Pose, Sensor, Sonar
from . import topics as T


def _quat(yaw: float, pitch: float = 0.0) -> dict[str, float]:
    """Quaternion of a yaw about z then a pitch about the new y (the sensors' mount)."""
    cy, sy, cp, sp = math.cos(yaw / 2), math.sin(yaw / 2), math.cos(pitch / 2), math.sin(pitch / 2)
    return {"x": -sy * sp, "y": cy * sp, "z": sy * cp, "w": cy * cp}


def _png(image: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="png", compress_level=1)
    return buf.getvalue()


class Recorder:
    """Records one episode to ``path`` (``.mcap``); see the module docstring. An
    :class:`~litterlab.episode.observer.EpisodeObserver`: hand it to
    ``run_episode(..., observer=Recorder(path))``, or call :func:`record_episode`."""

    def __init__(self, path: str | Path, clock_hz: int = CLOCK_HZ, rule: str = DEFAULT_RULE):
        try:
            import foxglove
            from foxglove import channels as C
            from foxglove import messages as M
        except ImportError:
            raise ValueError("recording needs the foxglove-sdk package: pip install foxglove-sdk") from None
        path = Path(path)
        if path.suffix != ".mcap":
            raise ValueError(f"a recording is an .mcap file, got {path.name}")
        ensure_folder(path)  # made, as every writer's is; a file in the way is one line
        self.path, self.clock_hz, self.M = path, clock_hz, M
        self.rule = check_rule(rule)
        self.ctx = foxglove.Context()
        self._writer = foxglove.open_mcap(str(path), allow_overwrite=True, context=self.ctx)
        self._json: dict[str, Any] = {}
        self._foxglove = foxglove
        self.C = C
        self._typed: dict[str, Any] = {}
        self.seconds = 0.0  # time spent recording (write overhead)
        self.n_messages = 0
        self._seq = 0

    # ------------------------------------------------------------------ channels
    def _log_json(self, topic: str, payload: dict, tick: int) -> None:
        if topic not in self._json:
            name = "litterlab." + topic.rsplit("/", 1)[-1].capitalize()  # e.g. litterlab.Sample
            schema = self._foxglove.Schema(name=name, encoding="jsonschema", data=b'{"type": "object"}')
            self._json[topic] = self._foxglove.Channel(topic, schema=schema, message_encoding="json", context=self.ctx)
        self._json[topic].log(json.dumps(payload).encode(), log_time=T.tick_ns(tick, self.clock_hz))
        self.n_messages += 1

    def _log(self, topic: str, channel: str, msg: Any, tick: int) -> None:
        if topic not in self._typed:
            self._typed[topic] = getattr(self.C, channel)(topic, context=self.ctx)
        self._typed[topic].log(msg, log_time=T.tick_ns(tick, self.clock_hz))
        self.n_messages += 1

    def _stamp(self, tick: int) -> Any:
        ns = T.tick_ns(tick, self.clock_hz)
        return self.M.Timestamp(sec=ns // T.CLOCK_NS, nsec=ns % T.CLOCK_NS)

    def _pose(self, x: float, y: float, z: float, yaw: float, pitch: float = 0.0) -> Any:
        M = self.M
        return M.Pose(position=M.Vector3(x=x, y=y, z=z), orientation=M.Quaternion(**_quat(yaw, pitch)))

    def _transform(self, parent: str, child: str, tick: int, xyz, yaw: float, pitch: float = 0.0) -> Any:
        M = self.M
        x, y, z = (float(c) for c in xyz)
        return M.FrameTransform(
            timestamp=self._stamp(tick),
            parent_frame_id=parent,
            child_frame_id=child,
            translation=M.Vector3(x=x, y=y, z=z),
            rotation=M.Quaternion(**_quat(yaw, pitch)),
        )

    # ------------------------------------------------------------------ hooks
    def start(
        self,
        scene: Scene,
        sensors: dict[str, Sensor],
        models: dict[str, SensorModel],
        settings: dict,
    ) -> None:
        t0 = time.perf_counter()
        M = self.M
        # The episode's own clock and rule, where it says them (run_episode does).
        self.clock_hz = int(settings.get("clock_hz", self.clock_hz))
        self.rule = check_rule(settings.get("rule", self.rule))
        self._log_json(T.SCENE, scene.to_dict(inline_points=True), 0)  # the floor's file stays behind
        tables = {
            n: {
                "range_edges": m.range_edges.tolist(),
                "bearing_edges": m.bearing_edges.tolist(),
                "tp": m.tp_table.tolist(),
                "fp": m.fp_table.tolist(),
                "source": m.source,
            }
            for n, m in models.items()
        }
        self._log_json(T.EPISODE, {**settings, "sensors": list(sensors), "tables": tables}, 0)
        mounts = [self._transform("uuv", name, 0, s.offset, 0.0, s.pitch) for name, s in sensors.items()]
        self._log(T.TF, "FrameTransformsChannel", M.FrameTransforms(transforms=mounts), 0)
        entities = []
        for j, o in enumerate(scene.objects):
            color = M.Color(r=1.0, g=0.5, b=0.1, a=0.9)
            pose = self._pose(*o.center, 0.0)
            size = M.Vector3(x=o.size, y=o.size, z=o.size)
            shape = (
                {"cubes": [M.CubePrimitive(pose=pose, size=size, color=color)]}
                if o.cls == "cube"
                else {"spheres": [M.SpherePrimitive(pose=pose, size=size, color=color)]}
            )
            entities.append(M.SceneEntity(timestamp=self._stamp(0), frame_id="world", id=f"litter-{j}", **shape))
        self._log(T.TRUTH, "SceneUpdateChannel", M.SceneUpdate(entities=entities), 0)
        self.seconds += time.perf_counter() - t0

    def sample(self, name: str, sensor: Sensor, tick: int, pose: Pose, last: dict) -> None:
        """One sensor sample: the exact pose, what was measured, and the frame if there is one."""
        t0 = time.perf_counter()
        M = self.M
        stamp = self._stamp(tick)
        payload: dict[str, Any] = {
            "seq": self._seq,
            "sensor": name,
            "pose": [pose.x, pose.y, pose.z, pose.yaw],
            "n_view": int(last.get("n_view", 0)),
        }
        if "z" in last:  # model mode: the voxels in view that measured z = 1
            payload["positives"] = last["in_view"][last["z"]].tolist()
        self._seq += 1
        self._log_json(T.SAMPLE, payload, tick)
        self._log(
            T.POSE,
            "PoseInFrameChannel",
            M.PoseInFrame(timestamp=stamp, frame_id="world", pose=self._pose(pose.x, pose.y, pose.z, pose.yaw)),
            tick,
        )
        uuv = self._transform("world", "uuv", tick, (pose.x, pose.y, pose.z), pose.yaw)
        self._log(T.TF, "FrameTransformsChannel", M.FrameTransforms(transforms=[uuv]), tick)
        frame = last.get("frame")
        if frame is not None:
            image = np.ascontiguousarray(frame.image)
            if isinstance(sensor, Sonar):
                h, w = image.shape
                self._log(
                    T.image(name),
                    "RawImageChannel",
                    M.RawImage(
                        timestamp=stamp,
                        frame_id=name,
                        width=w,
                        height=h,
                        encoding="mono8",
                        step=w,
                        data=image.tobytes(),
                    ),
                    tick,
                )
                fan, _ = sensor.to_fan(image, width=240)
                fan8 = np.nan_to_num(fan[::-1], nan=0.0).astype(np.uint8)
                self._log(
                    T.FAN,
                    "CompressedImageChannel",
                    M.CompressedImage(timestamp=stamp, frame_id=name, data=_png(fan8), format="png"),
                    tick,
                )
            else:
                self._log(
                    T.image(name),
                    "CompressedImageChannel",
                    M.CompressedImage(timestamp=stamp, frame_id=name, data=_png(image), format="png"),
                    tick,
                )
            self._detections(name, stamp, tick, last.get("instances", []), last.get("mask"), image.shape[:2])
        self.seconds += time.perf_counter() - t0

    def _detections(self, name: str, stamp: Any, tick: int, instances: list, mask, shape) -> None:
        M = self.M
        points, texts = [], []
        for inst in instances:
            c0, r0, c1, r1 = (float(v) for v in inst.box)
            # Instances are disjoint: one is kept exactly when it lies in the kept mask (under any rule).
            kept = mask is not None and bool(mask[inst.mask].any())
            color = M.Color(r=0.1, g=0.9, b=0.2, a=1.0) if kept else M.Color(r=0.9, g=0.2, b=0.1, a=1.0)
            corners = [M.Point2(x=c0, y=r0), M.Point2(x=c1, y=r0), M.Point2(x=c1, y=r1), M.Point2(x=c0, y=r1)]
            points.append(
                M.PointsAnnotation(
                    timestamp=stamp,
                    type=M.PointsAnnotationType.LineLoop,
                    points=corners,
                    outline_color=color,
                    thickness=1.0,
                )
            )
            verdict = "kept" if kept else "below 0.8"
            texts.append(
                M.TextAnnotation(
                    timestamp=stamp,
                    position=M.Point2(x=c0, y=r0),
                    text=f"{inst.label} {inst.score:.2f} (litter {inst.litter:.2f}, {verdict})",
                    font_size=10.0,
                    text_color=color,
                )
            )
        self._log(T.detections(name), "ImageAnnotationsChannel", M.ImageAnnotations(points=points, texts=texts), tick)
        h, w = shape
        m8 = np.zeros((h, w), np.uint8) if mask is None else (np.asarray(mask, bool) * np.uint8(255))
        self._log(
            T.mask(name),
            "RawImageChannel",
            M.RawImage(timestamp=stamp, frame_id=name, width=w, height=h, encoding="mono8", step=w, data=m8.tobytes()),
            tick,
        )

    def decision(self, tick: int, waypoint: Pose, score: float | None) -> None:
        t0 = time.perf_counter()
        M = self.M
        self._log_json(
            T.DECISION,
            {"waypoint": [waypoint.x, waypoint.y, waypoint.yaw], "score": None if score is None else float(score)},
            tick,
        )
        pose = self._pose(waypoint.x, waypoint.y, waypoint.z, waypoint.yaw)
        self._log(
            T.WAYPOINT,
            "PoseInFrameChannel",
            M.PoseInFrame(timestamp=self._stamp(tick), frame_id="world", pose=pose),
            tick,
        )
        self.seconds += time.perf_counter() - t0

    def found(self, tick: int, objects: np.ndarray, distance: float, n_found: int) -> None:
        """Objects first found at ``tick``; ``n_found`` counts all found so far (for a plot)."""
        t0 = time.perf_counter()
        new = np.asarray(objects).tolist()
        for k, j in enumerate(new):
            payload = {
                "object": j,
                "distance": distance,
                "time": tick / self.clock_hz,
                "n_found": n_found - len(new) + k + 1,
            }
            self._log_json(T.FOUND, payload, tick)
        self.seconds += time.perf_counter() - t0

    def map(self, tick: int, vmap: VoxelMap) -> None:
        """The map as a point cloud of voxel centres with ``b`` (float32 x, y, z, b)."""
        t0 = time.perf_counter()
        M = self.M
        b = vmap.b
        seen = np.abs(b - vmap.prior) > 1e-3
        pts = np.concatenate([vmap.centers[seen], b[seen, None]], axis=1).astype(np.float32)
        f32 = M.PackedElementFieldNumericType.Float32
        fields = [M.PackedElementField(name=n, offset=4 * k, type=f32) for k, n in enumerate("xyzb")]
        cloud = M.PointCloud(
            timestamp=self._stamp(tick),
            frame_id="world",
            pose=self._pose(0.0, 0.0, 0.0, 0.0),
            point_stride=16,
            fields=fields,
            data=pts.tobytes(),
        )
        self._log(T.MAP, "PointCloudChannel", cloud, tick)
        self.seconds += time.perf_counter() - t0

    def close(self, tick: int, vmap: VoxelMap) -> None:
        self.map(tick, vmap)
        t0 = time.perf_counter()
        self._writer.close()
        self.seconds += time.perf_counter() - t0


def record_episode(path: str | Path, scene: Scene, planner: Any, **episode_kw: Any) -> EpisodeResult:
    """:func:`~litterlab.episode.run_episode` with a :class:`Recorder` writing it to ``path``
    (``.mcap``); ``episode_kw`` are ``run_episode``'s (``res.timing["record"]``: what writing cost)."""
    return run_episode(scene, planner, observer=Recorder(path), **episode_kw)
