"""The trained segmenters behind one small interface: ``det = load_detector("camera")``,
``det(image) -> [Instance, ...]``.

Weights are trained and stored with torch; inference runs on ONNX Runtime by default (the
network exported from those weights when a detector first segments), which measured 1.6x faster
per frame than torch on one thread here (camera 13.4 -> 8.4 ms, sonar 15.4 -> 9.6 ms) with
logits within 1e-5 of torch's. ``runtime="torch"`` (or ``$LITTERLAB_RUNTIME=torch``) keeps torch.
"""

from __future__ import annotations

import io
import json
import os
import pickle
import tempfile
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import torch
from numpy.typing import ArrayLike

from .._util import validate as v
from ..world import worlds
from ..world.sensors import check_sensor
from ..world.worlds import DEFAULT_WORLD, World
from .instances import BOTH_CLASSES, MIN_PIXELS, Instance, instances_from_logits
from .model import UNet, to_input

#: Input channels of each sensor's network (the sensors are :data:`~litterlab.world.sensors.SENSORS`).
IN_CHANNELS = {"camera": 3, "sonar": 1}


#: Threads inference runs on (ONNX Runtime's session, and torch's once a detector is loaded;
#: ``$LITTERLAB_TORCH_THREADS`` overrides). One, deliberately. Measured with torch on this
#: 2-core machine, a frame's logits (camera 160 x 120, sonar 200 x 96): idle, 11.6 and 14.3 ms
#: on one thread, 7.1 and 9.7 ms on two; with the other core busy (a second episode, a pool
#: worker, CI), 12.7 and 14.4 ms on one thread but 77 and 148 ms on two. One thread costs about
#: 40 % on an idle machine and saves 5-10x under any load. The pool workers of recomputes run on
#: one thread too, so a single-process pipeline episode reproduces theirs.
INFERENCE_THREADS = int(os.environ.get("LITTERLAB_TORCH_THREADS", "1"))
#: Where a detector's network runs: ``"onnxruntime"`` (default, on :data:`INFERENCE_THREADS`
#: threads) or ``"torch"``; ``$LITTERLAB_RUNTIME`` overrides.
RUNTIMES = ("onnxruntime", "torch")
RUNTIME = os.environ.get("LITTERLAB_RUNTIME", "onnxruntime")


class Detector:
    """A segmenter for one sensor with its temperature ``T`` (eq. 3).

    Call it on one uint8 image (camera H x W x 3, sonar range x beam) or a batch to get its
    instances; :meth:`logits` gives the raw per-pixel logits (classes, H, W). ``runtime``
    (:data:`RUNTIMES`, default :data:`RUNTIME`) says where the network runs; on ONNX Runtime
    the network is exported from ``model``'s weights at the first call, and again whenever
    they have changed since (training edits them in place).

    How logits become instances (:func:`~litterlab.detect.instances.instances_from_logits`)
    follows the card: ``min_pixels`` (default :data:`~litterlab.detect.instances.MIN_PIXELS`)
    and, for a litter-only detector, ``mask_level`` (default None, the argmax of all classes).
    The shipped cards set neither.
    """

    def __init__(
        self,
        sensor: str,
        model: UNet,
        temperature: float = 1.0,
        card: dict | None = None,
        runtime: str | None = None,
        classes: tuple[str, ...] = BOTH_CLASSES,
    ):
        self.sensor, self.model, self.card = sensor, model.eval(), dict(card or {})
        self.classes = tuple(classes)
        self.temperature = v.finite("temperature", temperature, 0.01, 1000.0)
        self.image_shape = tuple(self.card.get("image_shape", ())) or None
        self.min_pixels = v.positive_int("min_pixels", self.card.get("min_pixels", MIN_PIXELS), 1, 1 << 20)
        level = self.card.get("mask_level")
        self.mask_level = None if level is None else v.finite("mask_level", level, 0.0, 1.0, lo_open=True, hi_open=True)
        self.runtime = runtime or RUNTIME
        if self.runtime not in RUNTIMES:
            raise ValueError(f"runtime must be one of {RUNTIMES}, got {self.runtime!r}")
        self._session: Any = None
        self._session_key: tuple = ()

    def __getstate__(self) -> dict:
        return {**self.__dict__, "_session": None, "_session_key": ()}  # a session does not pickle

    def _weights_key(self) -> tuple:
        """Changes whenever a parameter or buffer of the network is modified in place."""
        return (id(self.model), *(t._version for t in (*self.model.parameters(), *self.model.buffers())))

    def _onnx_session(self, x: torch.Tensor) -> Any:
        key = self._weights_key()
        if self._session is None or key != self._session_key:
            import onnxruntime as ort

            axes = {0: "batch", 2: "height", 3: "width"}
            with tempfile.TemporaryDirectory() as tmp, warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the TorchScript exporter announces its deprecation
                path = Path(tmp) / "net.onnx"
                torch.onnx.export(
                    self.model.eval(), (x,), path, dynamo=False, input_names=["x"], output_names=["logits"],
                    dynamic_axes={"x": axes, "logits": axes},
                )  # fmt: skip
                graph = path.read_bytes()
            opts = ort.SessionOptions()
            opts.intra_op_num_threads, opts.inter_op_num_threads = INFERENCE_THREADS, 1
            opts.log_severity_level = 3  # errors only
            self._session = ort.InferenceSession(graph, opts, providers=["CPUExecutionProvider"])
            self._session_key = key
        return self._session

    def logits(self, images: ArrayLike) -> np.ndarray:
        x = to_input(np.asarray(images))
        if x.shape[1] != self.model.in_channels:
            raise ValueError(
                f"the {self.sensor} detector takes {self.model.in_channels}-channel images, got {x.shape[1]} channels"
            )
        if x.shape[-2] % 4 or x.shape[-1] % 4:
            raise ValueError(f"image height and width must be multiples of 4, got {tuple(x.shape[-2:])}")
        if self.runtime == "onnxruntime":
            return self._onnx_session(x).run(None, {"x": x.numpy()})[0]
        with torch.inference_mode():
            return self.model(x).numpy()

    def __call__(self, image, temperature: float | None = None) -> list[Instance]:
        t = self.temperature if temperature is None else v.finite("temperature", temperature, 0.01, 1000.0)
        return self.instances(self.logits(image)[0], t)

    def batch(self, images, temperature: float | None = None) -> list[list[Instance]]:
        t = self.temperature if temperature is None else temperature
        return [self.instances(lg, t) for lg in self.logits(images)]

    def instances(self, logits: np.ndarray, temperature: float | None = None) -> list[Instance]:
        """Instances of one image's logits at ``temperature`` (default the detector's), in the
        classes it resolves (:attr:`classes`)."""
        t = self.temperature if temperature is None else temperature
        return instances_from_logits(logits, t, self.min_pixels, self.classes, self.mask_level)

    def __repr__(self) -> str:
        return f"Detector({self.sensor!r}, T={self.temperature:g}, classes={self.classes}, widths={self.model.widths})"


def _same_payload(path: Path, payload: dict) -> bool:
    """Whether ``path`` already holds ``payload`` (the same tensors and architecture), so that
    rewriting the card (``litterlab train --skip-training``) leaves the weights' bytes, and the
    experiments keyed on them, alone. Entries of ``path`` beyond the payload's are not compared:
    weights written before T left the file carry a ``temperature`` entry, which nothing reads."""
    if not path.is_file():
        return False
    try:
        old = torch.load(path, map_location="cpu", weights_only=True)
    except Exception:
        return False
    sd, new_sd = old.get("state_dict", {}), payload["state_dict"]
    return (
        {k: old.get(k) for k in payload if k != "state_dict"} == {k: v for k, v in payload.items() if k != "state_dict"}
        and sd.keys() == new_sd.keys()
        and all(torch.equal(sd[k], new_sd[k]) for k in new_sd)
    )


def save_detector(det: Detector, path: Path | None = None, world: str | World = DEFAULT_WORLD) -> Path:
    """Write weights (``.pt``) and the model card (``.json``) atomically, by default where
    ``world``'s are shipped.

    The weights file holds what segments (the tensors and the architecture), not the detector's
    T: T is the world's (:attr:`~litterlab.world.worlds.World.temperature`, what
    :func:`load_detector` applies) and the card records it. So re-deriving the card at another T
    leaves the file's bytes, and every cache keyed on them
    (:func:`~litterlab.experiments.episodes.weights_digest`), alone."""
    from .._util.io import atomic_write, atomic_write_text

    path = Path(path or worlds.get(world).weights_path(det.sensor))
    payload = {
        "state_dict": det.model.state_dict(),
        "sensor": det.sensor,
        "in_channels": det.model.in_channels,
        "widths": list(det.model.widths),
    }
    if not _same_payload(path, payload):
        buf = io.BytesIO()  # a file path would name the archive's root after the temporary file
        torch.save(payload, buf)
        atomic_write(path, lambda p: p.write_bytes(buf.getvalue()))
    atomic_write_text(path.with_suffix(".json"), json.dumps({**det.card, "temperature": det.temperature}, indent=1))
    return path


def load_detector(
    sensor: str,
    temperature: float | None = None,
    path: str | Path | None = None,
    runtime: str | None = None,
    world: str | World = DEFAULT_WORLD,
) -> Detector:
    """``world``'s shipped (or the given) segmenter for ``"camera"`` or ``"sonar"``.

    ``temperature=None`` uses the world's ``T`` (:attr:`~litterlab.world.worlds.World.temperature`);
    the detector reports the classes the world says it resolves (:attr:`~litterlab.world.worlds.World.classes`);
    ``runtime`` where it runs (:class:`Detector`). A missing, corrupt or mismatched weights file
    raises one ``ValueError`` saying what to do.
    """
    check_sensor(sensor)
    w = worlds.get(world)
    what_if = path is not None
    path = Path(path or w.weights_path(sensor))
    if not path.is_file():
        raise ValueError(
            f"no trained {sensor} detector at {path}; train one with "
            f"`litterlab train --sensor {sensor} --world {w.name}{f' --out {path}' if what_if else ''}`"
        )
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
        if payload.get("sensor") != sensor or payload.get("in_channels") != IN_CHANNELS[sensor]:
            raise ValueError(f"it holds a {payload.get('sensor')!r} model with {payload.get('in_channels')} channels")
        model = UNet(payload["in_channels"], tuple(payload["widths"]))
        model.load_state_dict(payload["state_dict"])
    except (
        RuntimeError,
        KeyError,
        TypeError,
        AttributeError,
        EOFError,
        OSError,
        ValueError,
        pickle.UnpicklingError,
    ) as e:
        first = (str(e).strip().splitlines() or [type(e).__name__])[0][:160]
        raise ValueError(
            f"{path} is not a valid {sensor} detector ({first}); retrain with `litterlab train --sensor {sensor}`"
        ) from None
    card_file = path.with_suffix(".json")
    card = json.loads(card_file.read_text()) if card_file.is_file() else {}
    torch.set_num_threads(INFERENCE_THREADS)
    t = float(w.temperature[sensor]) if temperature is None else temperature
    return Detector(sensor, model, t, card, runtime, tuple(w.classes[sensor]))


def load_detectors(
    temperatures: Mapping[str, float] | None = None,
    paths: Mapping[str, str | Path] | None = None,
    world: str | World = DEFAULT_WORLD,
) -> dict[str, Detector]:
    """One detector per sensor that ``temperatures`` (``{sensor: T}``) or ``paths`` (``{sensor:
    PATH.pt}``, what-if networks) names, in sensor order: the given network or the world's, at the
    given T or the world's (:func:`load_detector`)."""
    t, p = dict(temperatures or {}), dict(paths or {})
    return {n: load_detector(n, temperature=t.get(n), path=p.get(n), world=world) for n in sorted({*t, *p})}
