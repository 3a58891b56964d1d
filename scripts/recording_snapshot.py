"""Record a scene 1 pipeline episode to MCAP, measure the recording, and draw one moment of it
from the file alone: ``docs/recording.png`` (sonar fan, camera frame with its detections, the map)
and ``docs/recording_stats.json`` (size per minute of mission, write overhead per sample).

    .venv/bin/python scripts/recording_snapshot.py      # about a minute
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

import litterlab as ll
from litterlab.record import topics as T
from litterlab.viz import plots

ROOT = Path(__file__).resolve().parent.parent


def _decoded(path: Path, topic: str, log_time: int):
    """The message on ``topic`` at or just before ``log_time``, decoded (protobuf)."""
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    best = None
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _schema, _channel, message, decoded in reader.iter_decoded_messages(topics=[topic]):
            if message.log_time <= log_time:
                best = decoded
    return best


def main() -> int:
    scene = ll.Scene.paper("scene1")
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "scene1.mcap"
        t0 = time.perf_counter()
        res = ll.record.record_episode(
            path, scene, ll.ActivePlanner(), measurement="pipeline", seed=0, max_distance=30.0
        )
        wall = time.perf_counter() - t0
        n = sum(res.n_samples.values())
        size = path.stat().st_size
        rec = ll.record.read_recording(path)
        stats = {
            "episode": "scene 1, active, pipeline mode, seed 0",
            "mission_s": res.time,
            "samples": n,
            "size_mb": size / 1e6,
            "mb_per_mission_minute": size / 1e6 / (res.time / 60.0),
            "record_s": res.timing["record"],
            "record_ms_per_sample": 1e3 * res.timing["record"] / n,
            "record_share_of_episode": res.timing["record"] / wall,
            "episode_wall_s": wall,
            "messages": rec.counts,
        }
        samples = rec.json[T.SAMPLE]
        t_mid = samples[len(samples) // 2][0]
        fan = _decoded(path, T.FAN, t_mid)
        cam = _decoded(path, T.image("camera"), t_mid)
        ann = _decoded(path, T.detections("camera"), t_mid)
        cloud = _decoded(path, T.MAP, t_mid)
    import io

    from PIL import Image

    plots.use_style()
    fig, axes = plt.subplots(1, 3, figsize=(plots.TEXT_WIDTH, 2.6), layout="constrained")
    when = f"t = {t_mid / 1e9:.1f} s"
    fan_img = np.asarray(Image.open(io.BytesIO(fan.data)))[::-1]
    half = 30.0 * np.sin(np.radians(60))
    axes[0].imshow(fan_img, cmap="copper", origin="lower", extent=(-half, half, 0, 30), vmax=230)
    axes[0].set(title=f"/sonar/fan, {when}", xlabel="across (m)", ylabel="ahead (m)")
    axes[0].grid(False)
    axes[1].imshow(np.asarray(Image.open(io.BytesIO(cam.data))))
    for box in ann.points:
        xs = [p.x for p in box.points]
        ys = [p.y for p in box.points]
        c = box.outline_color
        axes[1].add_patch(
            Rectangle((min(xs), min(ys)), max(xs) - min(xs), max(ys) - min(ys), fill=False, ec=(c.r, c.g, c.b), lw=1.2)
        )
    axes[1].set(title="/camera/image + /camera/detections")
    axes[1].set_axis_off()
    pts = np.frombuffer(cloud.data, np.float32).reshape(-1, 4)
    order = np.argsort(pts[:, 3])
    sc = axes[2].scatter(pts[order, 0], pts[order, 1], c=pts[order, 3], s=0.3, cmap="viridis", vmin=0, vmax=1)
    fig.colorbar(sc, ax=axes[2], label="b", shrink=0.8)
    axes[2].set(title="/map (voxel centres, b)", xlabel="x (m)", ylabel="y (m)", aspect="equal")
    out = ROOT / "docs" / "recording.png"
    fig.savefig(out, dpi=200)
    (ROOT / "docs" / "recording_stats.json").write_text(json.dumps(stats, indent=1) + "\n")
    print(json.dumps({k: v for k, v in stats.items() if k != "messages"}, indent=1))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    import argparse

    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args()
    sys.exit(main())
