"""Read a recording back and rebuild the map from it (``litterlab map --from run.mcap``).

:func:`map_from_recording` replays every ``/litterlab/sample`` in the recorded order: it finds the
voxels in view from the recorded pose, takes their measurements ``z`` from the recorded frame
(running the detector on it), the recorded kept-detection mask, or the recorded model-mode
positives, and applies eq. (1) with the recorded tables. Replayed this way a recording gives the
live episode's final map, voxel for voxel.
"""

from __future__ import annotations

import io
import json
import struct
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..detect.rules import DEFAULT_RULE, kept_mask
from ..mapping.lattice import LatticeView
from ..mapping.observe import DEFAULT_EVIDENCE, SensorUpdate, mask_measurements
from ..mapping.sensor_models import SensorModel, checked_models
from ..mapping.voxelmap import VoxelMap
from ..world.scene import Scene
from ..world.sensors import Pose, make_sensor
from ..world.worlds import DEFAULT_WORLD
from . import topics as T

SOURCES = ("auto", "frames", "detections", "positives")


@dataclass
class Recording:
    """What :func:`read_recording` found: the JSON topics decoded, images and masks by
    ``(topic, log_time)``, and per topic its schema name and message count."""

    path: Path
    json: dict[str, list[tuple[int, dict]]] = field(default_factory=dict)
    images: dict[tuple[str, int], np.ndarray] = field(default_factory=dict)
    schemas: dict[str, str] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)


def read_recording(path: str | Path, images: bool = True) -> Recording:
    """Read ``path``; one ``ValueError`` if it is missing, not MCAP, or truncated."""
    from google.protobuf.message import DecodeError
    from mcap.exceptions import McapError
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"recording not found: {path}")
    rec = Recording(path)
    image_topics = {T.image("sonar"), T.image("camera"), T.mask("sonar"), T.mask("camera")}
    decode = DecoderFactory()
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            for schema, channel, message in reader.iter_messages(log_time_order=True):
                topic = channel.topic
                rec.counts[topic] = rec.counts.get(topic, 0) + 1
                rec.schemas.setdefault(topic, schema.name if schema is not None else "")
                if channel.message_encoding == "json":
                    rec.json.setdefault(topic, []).append((message.log_time, json.loads(message.data)))
                elif images and topic in image_topics:
                    fn = decode.decoder_for(channel.message_encoding, schema)
                    if fn is None:
                        raise ValueError(f"cannot decode {topic} ({channel.message_encoding})")
                    rec.images[topic, message.log_time] = _image(fn(message.data))
    # A torn or foreign file surfaces as any of these (struct.error and IndexError from the
    # record parser, DecodeError from protobuf, ValueError covers JSON and UTF-8 errors).
    except (McapError, EOFError, OSError, KeyError, IndexError, ValueError, struct.error, DecodeError) as e:
        raise ValueError(
            f"{path} is not a readable MCAP recording, truncated or corrupt ({type(e).__name__}: {e})"
        ) from None
    if not rec.counts:
        raise ValueError(f"{path} holds no messages")
    return rec


def _image(msg: Any) -> np.ndarray:
    """A foxglove RawImage (mono8) or CompressedImage (png) as an array."""
    if hasattr(msg, "encoding") and msg.encoding == "mono8":
        return np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.width).copy()
    from PIL import Image

    return np.array(Image.open(io.BytesIO(msg.data)))  # a writable copy


def _settings(rec: Recording) -> dict | None:
    """The recorded episode's settings (its ``/litterlab/episode`` message), or None without one."""
    eps = rec.json.get(T.EPISODE, [])
    return eps[0][1] if eps else None


def _tables(rec: Recording) -> dict[str, SensorModel]:
    out = {}
    for name, t in (_settings(rec) or {}).get("tables", {}).items():
        out[name] = SensorModel(name, t["range_edges"], t["bearing_edges"], t["tp"], t["fp"], source=t["source"])
    return out


def _rule(rec: Recording) -> str:
    """The detection rule the recorded episode kept instances by (older recordings: "litter")."""
    settings = _settings(rec)
    return str(settings.get("rule", "litter")) if settings is not None else DEFAULT_RULE


def _world(rec: Recording) -> str:
    """The world the recorded episode ran in (recordings before worlds: the paper's)."""
    return str((_settings(rec) or {}).get("world", DEFAULT_WORLD))


def _evidence(rec: Recording) -> str:
    """How the recorded episode counted frames in eq. (1) (``run_episode(evidence=...)``)."""
    return str((_settings(rec) or {}).get("evidence", DEFAULT_EVIDENCE))


def _scene(rec: Recording) -> Scene:
    """The recorded scene (older recordings name a point floor's file, read where the map is made)."""
    if T.SCENE not in rec.json:
        raise ValueError(f"{rec.path} has no {T.SCENE} message: give the scene (--scene FILE.json)")
    try:
        return Scene.from_dict(rec.json[T.SCENE][0][1])
    except ValueError as e:
        raise ValueError(f"{rec.path}'s scene: {e} (give the scene: --scene FILE.json)") from None


def map_from_recording(
    path: str | Path,
    source: str = "auto",
    scene: Scene | None = None,
    models: dict[str, SensorModel] | None = None,
    detectors: dict | None = None,
    progress: bool = False,
) -> VoxelMap:
    """Rebuild the map of a recording (module docstring).

    Parameters
    ----------
    source : {"auto", "frames", "detections", "positives"}
        Where each sample's measurements come from: the frames (the detectors run on them), the
        recorded kept-detection masks, or model mode's recorded positives. ``"auto"``: the frames
        where a sample has one, else its mask, else its positives.
    scene : Scene, optional
        The known seafloor and area; default the recording's ``/litterlab/scene``.
    models : dict, optional
        Sensor tables; default the recording's, else its world's shipped ones.
    detectors : dict, optional
        ``{sensor: Detector}`` for ``"frames"``; default the recording's world's detectors.
    progress : bool
        A progress bar over the samples (on stderr): replaying frames runs the detectors on
        each, about as long as the pipeline episode took.
    """
    if source not in SOURCES:
        raise ValueError(f"source must be one of {SOURCES}, got {source!r}")
    rec = read_recording(path, images=source != "positives")
    if scene is None:
        scene = _scene(rec)
    samples = rec.json.get(T.SAMPLE, [])
    if not samples:
        raise ValueError(f"{rec.path} has no {T.SAMPLE} messages: nothing to map")
    models = {**_tables(rec), **checked_models(models)}
    vmap = VoxelMap.from_scene(scene)
    view = LatticeView(vmap)
    centers = vmap.centers
    meas: dict[str, SensorUpdate] = {}
    dets = dict(detectors or {})
    replay = sorted(samples, key=lambda ts: ts[1]["seq"])
    if progress:
        from tqdm.auto import tqdm

        replay = tqdm(replay, desc=f"mapping {rec.path.name}", unit="sample", file=sys.stderr)
    for log_time, s in replay:
        name = s["sensor"]
        if name not in meas:
            table = models.get(name) or SensorModel.load(name, world=_world(rec))
            meas[name] = SensorUpdate(make_sensor(name), table, view, vmap, _evidence(rec))
        m = meas[name]
        x, y, z, yaw = s["pose"]
        pose = Pose(x, y, z, yaw)
        idx, bins = m.in_view(pose)
        zs = _measurements(rec, source, name, log_time, s, m, pose, idx, centers, dets)
        m.update(idx, bins, zs)
    return vmap


def _measurements(rec, source, name, log_time, s, m, pose, idx, centers, dets) -> np.ndarray:
    if idx.size == 0:
        return np.zeros(0, dtype=bool)  # nothing in view: the live episode skipped this frame too
    frame = rec.images.get((T.image(name), log_time))
    mask = rec.images.get((T.mask(name), log_time))
    if source == "frames" or (source == "auto" and frame is not None):
        if frame is None:
            raise ValueError(f"sample {s['seq']} ({name}) has no frame on {T.image(name)}")
        if name not in dets:
            from ..detect import load_detector

            dets[name] = load_detector(name, world=_world(rec))
        kept = kept_mask(dets[name](frame), _rule(rec), threshold=m.model.meta.get("threshold"))
        return mask_measurements(m.sensor, pose, centers[idx], kept)
    if source == "detections" or (source == "auto" and mask is not None):
        if mask is None:
            raise ValueError(f"sample {s['seq']} ({name}) has no kept-detection mask on {T.mask(name)}")
        return mask_measurements(m.sensor, pose, centers[idx], mask > 0)
    if "positives" not in s:
        raise ValueError(f"sample {s['seq']} ({name}) carries no frame, mask or positives to map from")
    z = np.zeros(idx.size, bool)
    z[np.isin(idx, np.asarray(s["positives"], dtype=np.int64))] = True
    return z
