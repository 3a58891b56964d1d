"""Episodes as MCAP recordings (read back with the mcap library, not the writer's code), and maps
rebuilt from them voxel for voxel."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import litterlab as ll

pytest.importorskip("foxglove")
mcap_reader = pytest.importorskip("mcap.reader")
from litterlab.record import map_from_recording  # noqa: E402

FOXGLOVE = {
    "/tf": "foxglove.FrameTransforms",
    "/uuv/pose": "foxglove.PoseInFrame",
    "/map": "foxglove.PointCloud",
    "/planner/waypoint": "foxglove.PoseInFrame",
    "/truth/objects": "foxglove.SceneUpdate",
}
PIPELINE = {
    "/sonar/image": "foxglove.RawImage",
    "/sonar/fan": "foxglove.CompressedImage",
    "/camera/image": "foxglove.CompressedImage",
    "/sonar/detections": "foxglove.ImageAnnotations",
    "/camera/detections": "foxglove.ImageAnnotations",
    "/sonar/detections/mask": "foxglove.RawImage",
}


def _read(path: Path) -> tuple[dict, dict, list]:
    """Topic -> schema name, topic -> messages (log_time, data), every log time in file order."""
    schemas, msgs, times = {}, {}, []
    with open(path, "rb") as f:
        for schema, channel, message in mcap_reader.make_reader(f).iter_messages():
            schemas[channel.topic] = schema.name
            msgs.setdefault(channel.topic, []).append((message.log_time, message.data))
            times.append(message.log_time)
    return schemas, msgs, times


@pytest.fixture(scope="module")
def model_run(tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / "model.mcap"
    models = {n: ll.SensorModel.analytic(n) for n in ("camera", "sonar")}  # sensors that see something
    res = ll.record.record_episode(
        path, ll.Scene.paper("scene1"), ll.Lawnmower(), seed=0, max_distance=12.0, models=models
    )
    return path, res


def test_a_model_mode_recording_round_trips(model_run):
    path, res = model_run
    schemas, msgs, times = _read(path)
    for topic, name in FOXGLOVE.items():
        assert schemas[topic] == name, topic
    assert not set(PIPELINE) & set(schemas)  # model mode: no frames, counts instead
    n = sum(res.n_samples.values())
    assert len(msgs["/uuv/pose"]) == len(msgs["/litterlab/sample"]) == n
    assert len(msgs["/planner/waypoint"]) == len(res.waypoints)
    assert len(msgs["/litterlab/found"]) == res.n_found
    per_tick = [t for t, _ in msgs["/uuv/pose"]]
    assert per_tick == sorted(per_tick)
    assert times == sorted(times)  # the whole file in time order
    samples = [json.loads(d) for _, d in msgs["/litterlab/sample"]]
    assert all("positives" in s and s["n_view"] > 0 for s in samples)
    # the pose track: one path entry per tick on which any sensor fired
    track = {t: s["pose"] for (t, _), s in zip(msgs["/litterlab/sample"], samples, strict=True)}
    xy_yaw = np.array([[p[0], p[1], p[3]] for _, p in sorted(track.items())])
    assert np.array_equal(xy_yaw, res.path)
    assert res.timing["record"] > 0


def test_the_map_from_a_model_mode_recording_is_the_live_map(model_run):
    path, res = model_run
    rebuilt = map_from_recording(path)
    assert np.array_equal(rebuilt.logodds, res.final_map.logodds)


def test_tables_given_to_a_replay_are_checked_and_none_keeps_the_recordings(model_run):
    path, res = model_run
    kept = map_from_recording(path, models={"sonar": None, "camera": None})  # None: the recording's
    assert np.array_equal(kept.logodds, res.final_map.logodds)
    with pytest.raises(ValueError, match=r"models\['sonar'\] holds the camera's tables"):
        map_from_recording(path, models={"sonar": ll.SensorModel.analytic("camera")})


def test_a_recording_carries_its_point_cloud_floor(tmp_path, small_dict):
    """A scene on a bathymetry file maps from its recording wherever the recording goes: the
    floor's points travel in it (once, the file's exact numbers), and the file is not read."""
    x, y = np.meshgrid(np.arange(0.0, 30.0), np.arange(-5.0, 25.0))
    z = -21.0 + 0.3 * np.sin(x / 5.0)
    np.savetxt(tmp_path / "bathy.xyz", np.c_[x.ravel(), y.ravel(), z.ravel()])
    (tmp_path / "s.json").write_text(json.dumps({**small_dict, "seafloor": {"points": "bathy.xyz"}}))
    scene = ll.Scene.from_json(tmp_path / "s.json")
    path = tmp_path / "run.mcap"
    res = ll.record.record_episode(path, scene, ll.Lawnmower(), seed=0, max_distance=6.0)
    (tmp_path / "bathy.xyz").unlink()
    _, msgs, _ = _read(path)
    (recorded,) = [json.loads(d) for _, d in msgs["/litterlab/scene"]]
    assert np.array_equal(recorded["seafloor"]["points"], scene.seafloor.points)
    assert np.array_equal(map_from_recording(path).logodds, res.final_map.logodds)


@pytest.mark.slow
def test_a_pipeline_recording_rebuilds_the_live_map_from_frames_and_from_masks(tmp_path):
    from litterlab.mapping.calibrate import tables_at

    path = tmp_path / "pipe.mcap"
    # the sonar at T = 1: the shipped one is silent, and a sample with nothing in view records no frame
    res = ll.run_episode(
        ll.Scene.paper("scene1"),
        ll.Lawnmower(),
        seed=1,
        max_distance=2.0,
        measurement="pipeline",
        observer=ll.record.Recorder(path),
        models={"sonar": tables_at("sonar", 1.0)},
    )
    schemas, msgs, _ = _read(path)
    for topic, name in {**FOXGLOVE, **PIPELINE}.items():
        if topic in ("/planner/waypoint",):
            continue
        assert schemas[topic] == name, topic
    assert len(msgs["/sonar/image"]) == res.n_samples["sonar"]
    assert len(msgs["/camera/image"]) == res.n_samples["camera"]
    for source in ("frames", "detections"):
        rebuilt = map_from_recording(path, source=source)
        assert np.allclose(rebuilt.logodds, res.final_map.logodds, atol=1e-9), source
    with pytest.raises(ValueError, match="no frame"):
        map_from_recording(_strip(path, tmp_path, {"/sonar/image", "/camera/image"}), source="frames")


def _strip(path: Path, tmp: Path, drop: set) -> Path:
    """A copy of a recording without some topics (written with the mcap library)."""
    from mcap.writer import Writer

    out = tmp / "stripped.mcap"
    with open(path, "rb") as f, open(out, "wb") as g:
        reader = mcap_reader.make_reader(f)
        w = Writer(g)
        w.start()
        ids: dict = {}
        for schema, channel, message in reader.iter_messages():
            if channel.topic in drop:
                continue
            if channel.topic not in ids:
                sid = w.register_schema(schema.name, schema.encoding, schema.data) if schema else 0
                ids[channel.topic] = w.register_channel(channel.topic, channel.message_encoding, sid)
            w.add_message(ids[channel.topic], message.log_time, message.data, message.publish_time)
        w.finish()
    return out


@pytest.mark.parametrize("damage", ["truncate", "junk", "missing"])
def test_a_bad_recording_is_one_clear_error_with_exit_2(model_run, tmp_path, damage):
    path, _ = model_run
    bad = tmp_path / "bad.mcap"
    if damage == "truncate":
        data = path.read_bytes()
        bad.write_bytes(data[: len(data) * 6 // 10])
    elif damage == "junk":
        bad.write_bytes(b"not an mcap file at all")
    out = subprocess.run(
        [sys.executable, "-m", "litterlab.cli", "map", "--from", str(bad)], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_the_cli_records_and_maps_to_octomap(tmp_path):
    rec, ot = tmp_path / "run.mcap", tmp_path / "map.ot"
    cli = [sys.executable, "-m", "litterlab.cli"]
    a = subprocess.run(
        [*cli, "episode", "--planner", "lawnmower", "--max-distance", "5", "--record", str(rec), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert a.returncode == 0, a.stderr[-300:]
    b = subprocess.run([*cli, "map", "--from", str(rec), "--out", str(ot)], capture_output=True, text=True, timeout=120)
    assert b.returncode == 0, b.stderr[-300:]
    assert ot.read_bytes().startswith(b"# Octomap OcTree file")
    assert "mapping run.mcap" in b.stderr  # the replay's progress bar
    quiet = [*cli, "map", "--from", str(rec), "--scene", "scene1", "--quiet"]
    named = subprocess.run(quiet, capture_output=True, text=True, timeout=120)
    assert named.returncode == 0, named.stderr[-300:]  # --scene takes a name, as episode's does
    assert named.stderr == ""
    assert named.stdout.splitlines()[0].split(": ", 1)[1] == b.stdout.splitlines()[0].split(": ", 1)[1]


def test_a_recording_makes_its_folder_or_says_what_is_in_the_way(tmp_path, small_dict):
    """As every other writer: --record runs/today/x.mcap once said 'its folder does not exist'."""
    scene = ll.Scene.from_dict(small_dict)
    deep = tmp_path / "runs" / "today" / "x.mcap"
    ll.record.record_episode(deep, scene, ll.Lawnmower(), seed=0, max_distance=1.0)
    assert deep.stat().st_size > 0
    (tmp_path / "afile").write_text("")
    with pytest.raises(ValueError, match="afile is a file, not a folder"):
        ll.record.Recorder(tmp_path / "afile" / "x.mcap")


def test_a_recording_says_the_rates_its_sensors_ran_at(tmp_path, small_dict):
    """``rates``: the episode's settings on ``/litterlab/episode`` carry them, the samples are as
    many as the result counts, and the map rebuilds voxel for voxel."""
    path = tmp_path / "slow.mcap"
    scene = ll.Scene.from_dict(small_dict)
    res = ll.record.record_episode(path, scene, ll.Lawnmower(), seed=0, max_distance=6.0, rates={"sonar": 5})
    _, msgs, _ = _read(path)
    (episode,) = [json.loads(d) for _, d in msgs["/litterlab/episode"]]
    assert episode["rates_hz"] == {"camera": 15.0, "sonar": 5.0} == res.rates
    assert len(msgs["/litterlab/sample"]) == sum(res.n_samples.values())
    assert np.array_equal(map_from_recording(path).logodds, res.final_map.logodds)
