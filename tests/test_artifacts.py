"""Every shipped artifact is regenerable by its documented command: each path, on small data."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

import litterlab as ll
from litterlab.paths import data_dir

pytest.importorskip("torch")
pytest.importorskip("open3d")
REPO_DATA = data_dir()


@pytest.fixture
def tmp_data(tmp_path, monkeypatch):
    monkeypatch.setenv("LITTERLAB_DATA", str(tmp_path))
    shutil.copytree(REPO_DATA / "scenes", tmp_path / "scenes")
    return tmp_path


def test_train_writes_weights_and_card(tmp_data):
    from litterlab.detect.train import train_detector

    det, _card = train_detector("camera", {"train": 16, "val": 8, "test": 8}, epochs=1, progress=False)
    assert (tmp_data / "models" / "camera.pt").is_file() and (tmp_data / "datasets" / "camera_train.npz").is_file()
    back = ll.detect.load_detector("camera")
    assert back.temperature == det.temperature and back.card["dataset"]["sizes"]["train"] == 16
    assert json.loads((tmp_data / "models" / "camera.json").read_text())["metrics"]
    img = np.zeros((120, 160, 3), np.uint8)
    assert np.array_equal(back.logits(img), det.logits(img))


def test_calibrate_writes_tables(tmp_data):
    from litterlab.calibrate import Sweep, calibrate, sweep_path

    (tmp_data / "models").mkdir()
    for f in ("sonar.pt", "sonar.json"):
        shutil.copy(REPO_DATA / "models" / f, tmp_data / "models" / f)
    m = calibrate("sonar", seeds=(0,), progress=False, stride=9)
    back = ll.SensorModel.load("sonar")
    assert back.source == "calibrated" and np.array_equal(back.tp_table, m.tp_table)
    assert back.counts_tp.sum() > 50 and back.meta["seeds"] == [0]
    sw = Sweep.load(sweep_path("sonar"))
    assert sw.present.sum() == (~sw.present).sum() and set(sw.detected_at) >= {1.0, 2.0}


def test_figure_cache_is_atomic_and_recomputed_when_corrupt(tmp_data, monkeypatch, capsys):
    from litterlab import figures

    exp = figures.Experiment("tiny", "scene1", (figures.Run("active", "active"),), seeds=(0,))
    monkeypatch.setitem(figures.EXPERIMENTS, "tiny", exp)
    a = figures.load_results("tiny", progress=False)
    path = figures.cache_path("tiny")
    assert path.is_file() and not list(path.parent.glob(".tiny*"))  # no temporary left behind
    b = figures.load_results("tiny", progress=False)
    assert b.episodes["active"][0].found_at.tolist() == a.episodes["active"][0].found_at.tolist()
    path.write_text("{truncated")
    c = figures.load_results("tiny", progress=False)
    assert "corrupt" in capsys.readouterr().err
    assert np.array_equal(c.episodes["active"][0].found_at, a.episodes["active"][0].found_at, equal_nan=True)


def test_figures_cli_lists_and_draws(tmp_path):
    from litterlab.cli import main

    assert main(["figures", "--list"]) == 0
    assert main(["figures", "--only", "cam_heatmap", "--out", str(tmp_path)]) == 0
    assert (Path(tmp_path) / "cam_heatmap.png").stat().st_size > 10_000
    assert main(["figures", "--only", "nope"]) == 2
