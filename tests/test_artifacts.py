"""Every shipped artifact is regenerable by its documented command: each path, on small data."""

import dataclasses
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import litterlab as ll
from litterlab._util.paths import data_dir

pytest.importorskip("torch")
pytest.importorskip("open3d")
REPO_DATA = data_dir()


def _copy_weights(tmp_data: Path, sensor: str, world: str = "paper") -> None:
    """The shipped weights of ``world``'s ``sensor`` into the test's data folder."""
    src = REPO_DATA / "worlds" / world / "models"
    dst = tmp_data / "worlds" / world / "models"
    dst.mkdir(parents=True, exist_ok=True)
    for f in (f"{sensor}.pt", f"{sensor}.json"):
        shutil.copy(src / f, dst / f)


def _with(monkeypatch, module, exp) -> None:
    """Register experiment ``exp`` in its world for the test's lifetime."""
    monkeypatch.setitem(module.EXPERIMENTS[exp.world], exp.name, exp)


@pytest.fixture
def tmp_data(tmp_path, monkeypatch):
    monkeypatch.setenv("LITTERLAB_DATA", str(tmp_path))
    shutil.copytree(REPO_DATA / "scenes", tmp_path / "scenes")
    return tmp_path


@pytest.mark.slow
def test_train_writes_weights_and_card(tmp_data):
    from litterlab.detect.train import train_detector

    det, _card = train_detector("camera", {"train": 16, "val": 8, "test": 8}, epochs=1, progress=False)
    models = tmp_data / "worlds" / "paper" / "models"
    assert (models / "camera.pt").is_file()
    assert (tmp_data / "datasets" / "paper" / "camera_train.npz").is_file()
    back = ll.detect.load_detector("camera")
    assert back.temperature == det.temperature == ll.worlds.get("paper").temperature["camera"]
    assert back.card["dataset"]["sizes"]["train"] == 16
    card = json.loads((models / "camera.json").read_text())
    assert card["metrics"]
    assert card["world"] == "paper"
    img = np.zeros((120, 160, 3), np.uint8)
    assert np.array_equal(back.logits(img), det.logits(img))


@pytest.mark.slow
def test_train_out_writes_a_what_if_beside_the_shipped_detector(tmp_data, capsys):
    """``litterlab train --out PATH.pt`` writes the weights and card there, loadable by path,
    and leaves the world's detector files alone; a path that is not ``.pt`` is one error line."""
    from litterlab.cli import main

    out = tmp_data / "whatif" / "cam.pt"
    args = ["train", "--sensor", "camera", "--n-train", "8", "--n-val", "8", "--n-test", "8", "--epochs", "1"]
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    assert "the shipped camera detector is unchanged" in capsys.readouterr().out
    assert out.is_file()
    assert json.loads(out.with_suffix(".json").read_text())["training"]["threads"] >= 1
    assert not (tmp_data / "worlds" / "paper" / "models").exists()
    assert not ll.worlds.get("paper").evaluation_path("camera").exists()
    assert ll.detect.load_detector("camera", path=out).card["dataset"]["sizes"]["train"] == 8
    assert main([*args, "--out", str(tmp_data / "cam.txt")]) == 2
    assert "--out must name a .pt file" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("kw", "said"),
    [
        ({"sensor": "lidar"}, "sensor must be 'camera' or 'sonar', got 'lidar'"),
        ({"sensor": "camera", "sizes": {"train": 0}}, "n_train must be in [1, 100000], got 0"),
        ({"sensor": "sonar", "epochs": 0}, "epochs must be in [1, 200], got 0"),
        ({"sensor": "camera", "out": "cam.pth"}, "out must name a .pt file"),
    ],
)
def test_train_detector_refuses_bad_arguments_before_rendering_a_frame(tmp_data, kw, said):
    from litterlab.detect.train import train_detector

    with pytest.raises(ValueError, match=re.escape(said)):
        train_detector(progress=False, **kw)
    assert not (tmp_data / "datasets").exists()


@pytest.mark.slow
def test_the_sonar_card_reports_ap50_within_each_reach(tmp_data):
    from litterlab.detect.evaluate import SONAR_REACHES
    from litterlab.detect.train import train_detector

    _det, card = train_detector("sonar", {"train": 8, "val": 4, "test": 8}, epochs=1, progress=False)
    within = card["metrics"]["1.0"]["AP50_within_m"]
    assert list(within) == [f"{r:g}" for r in SONAR_REACHES]
    counts = [v["n_gt"] for v in within.values()]
    assert counts == sorted(counts)  # a farther edge keeps every object a nearer one keeps
    assert all(0.0 <= v["AP50"] <= 1.0 for v in within.values())


@pytest.mark.slow
def test_train_postprocess_writes_the_validation_choice_into_the_card_and_retabling_keeps_it(tmp_data):
    """``litterlab train --postprocess`` chooses the sonar's mask level and smallest instance on
    the validation split by AP50 and the card carries them (the loaded detector follows them);
    ``--skip-training``, which the retable step runs, keeps that choice; the camera refuses."""
    from litterlab.detect import postprocess as pp
    from litterlab.detect.instances import MIN_PIXELS
    from litterlab.detect.train import train_detector

    sizes = {"train": 8, "val": 8, "test": 8}
    _det, card = train_detector("sonar", sizes, epochs=1, progress=False, postprocess=True)
    rows = card["postprocess"]["grid"]
    best = pp.choose(rows)
    assert len(rows) == 1 + len(pp.MASK_LEVELS) * len(pp.MIN_SIZES)
    assert card.get("mask_level") == best["level"]
    assert card.get("min_pixels", MIN_PIXELS) == best["min_pixels"]
    back = ll.detect.load_detector("sonar")
    assert (back.mask_level, back.min_pixels) == (best["level"], best["min_pixels"])
    _det, again = train_detector("sonar", sizes, progress=False, skip_training=True)
    assert {k: again.get(k) for k in ("mask_level", "min_pixels", "postprocess")} == {
        k: card.get(k) for k in ("mask_level", "min_pixels", "postprocess")
    }
    with pytest.raises(ValueError, match="litter-only"):
        train_detector("camera", sizes, epochs=1, progress=False, postprocess=True)


@pytest.mark.slow
def test_calibrate_writes_tables(tmp_data):
    from litterlab.experiments.calibration import calibrate
    from litterlab.mapping.calibrate import Sweep, sweep_path

    _copy_weights(tmp_data, "sonar")
    models = calibrate("sonar", seeds=(0,), progress=False, stride=9, val_frames=8)
    assert set(models) == {"paper", "litter", "validated"}
    tau = ll.detect.load_threshold("sonar")
    assert tau in ll.detect.thresholds.THRESHOLD_GRID
    assert models["validated"].meta["threshold"] == tau
    assert models["litter"].meta["threshold"] == 0.8
    for rule, m in models.items():
        back = ll.SensorModel.load("sonar", rule)
        assert back.source == "calibrated"
        assert back.meta["rule"] == rule
        assert np.array_equal(back.tp_table, m.tp_table)
        assert back.counts_tp.sum() > 50
        assert back.meta["seeds"] == [0]
    # One frame set, two rules: the same samples; the class-agnostic rule passes at least as many.
    assert np.array_equal(models["paper"].counts_tp, models["litter"].counts_tp)
    sw = Sweep.load(sweep_path("sonar"))
    assert (~sw.present).sum() > sw.present.sum()  # background points besides the target spot
    assert {1.0, 1.5, 2.0} <= set(sw.temperatures("paper")) == set(sw.temperatures("litter"))
    assert (sw.at(rule="litter").detected >= sw.at(rule="paper").detected).all()
    # The recorded confidences reproduce the litter rule's detections at its own threshold.
    assert set(sw.temperatures("validated")) == set(sw.temperatures("litter"))
    assert np.array_equal(sw.at(rule="validated", threshold=0.8).detected, sw.at(rule="litter").detected)
    assert np.array_equal(sw.at(rule="validated", threshold=tau).detected, sw.confidence_at[sw.temperature] >= tau)
    # Conditioned on the target in view: every kept frame has it inside the sonar's aperture.
    s = ll.make_sensor("sonar")
    assert (sw.ranges <= s.max_range).all()
    assert (np.abs(sw.bearings) <= s.hfov / 2 + 1e-9).all()


@pytest.mark.slow
def test_calibrate_runs_in_a_world_whose_rule_is_the_validated_one(tmp_data):
    """The seabed's rule is ``validated``, which a sweep records as confidences, not detections:
    the sweep's own reading is then the litter rule's (a full seabed calibration once failed on
    it with a KeyError, where only ``--from-sweep`` had been run since the rule changed)."""
    from litterlab.experiments.calibration import calibrate
    from litterlab.mapping.calibrate import Sweep, sweep_path

    assert ll.worlds.get("seabed").rule == "validated"
    _copy_weights(tmp_data, "sonar", "seabed")
    models = calibrate("sonar", seeds=(0,), progress=False, stride=27, world="seabed", val_frames=8)
    assert set(models) == {"paper", "litter", "validated"}
    sw = Sweep.load(sweep_path("sonar", "seabed"))
    assert sw.rule == "litter"
    assert np.array_equal(sw.at(rule="validated", threshold=0.8).detected, sw.detected)
    # and retabling from that record (regenerate.sh's `retable`) reads it the same way
    again = calibrate("sonar", progress=False, world="seabed", from_sweep=True)
    assert np.array_equal(again["validated"].tp_table, models["validated"].tp_table)


def test_calibrate_from_the_shipped_sweep_into_a_folder_writes_every_file_there(tmp_path):
    """``calibrate --from-sweep --out DIR`` rebins the shipped sweep into DIR: the tables, the
    sweep record and the shipped threshold they were rebinned at, so the folder reads back
    alone (``tables_at(folder=)`` under the validated rule) and matches the shipped tables."""
    from litterlab.detect.thresholds import threshold_path
    from litterlab.experiments.calibration import calibrate, output_paths
    from litterlab.mapping.calibrate import tables_at

    out = tmp_path / "re"
    models = calibrate("sonar", progress=False, from_sweep=True, out=out)
    files = output_paths("sonar", "paper", out)
    assert files["threshold"].read_text() == threshold_path("sonar", "paper").read_text()
    t = ll.worlds.get("paper").temperature["sonar"]
    again = tables_at("sonar", t, "validated", folder=out)
    assert np.array_equal(again.flat_tp, models["validated"].flat_tp)
    assert np.array_equal(again.flat_tp, ll.SensorModel.load("sonar", "validated", "paper").flat_tp)


@pytest.mark.slow
def test_calibrate_a_what_if_detector_into_a_folder_and_run_an_episode_on_it(tmp_data, capsys):
    """``litterlab calibrate --weights PATH.pt --out DIR`` sweeps with that detector (the world's
    own is not even present here) and writes every file into DIR, none over the world's; the
    tables read back by ``tables_in`` name their world and weights, and ``litterlab episode
    --tables DIR --weights sonar=PATH.pt`` runs on them and says so in its JSON; so does
    ``litterlab compare`` in pipeline mode, with the episode's result."""
    from litterlab.cli import main
    from litterlab.experiments.calibration import calibrate, output_paths
    from litterlab.mapping import tables_in
    from litterlab.mapping.calibrate import tables_at

    src = REPO_DATA / "worlds" / "paper" / "models"
    what_if = tmp_data / "what_if" / "sonar_20.pt"
    what_if.parent.mkdir()
    shutil.copy(src / "sonar.pt", what_if)
    shutil.copy(src / "sonar.json", what_if.with_suffix(".json"))
    out = tmp_data / "what_if" / "tables"
    models = calibrate("sonar", seeds=(0,), progress=False, stride=27, val_frames=8, weights=what_if, out=out)
    files = output_paths("sonar", "paper", out)
    assert {p.name for p in out.iterdir()} == {files["sweep"].name, files["threshold"].name} | {
        p.name for p in files["tables"].values()
    }
    assert not (tmp_data / "worlds" / "paper" / "sensor_models").exists()
    assert not (tmp_data / "worlds" / "paper" / "results").exists()
    assert json.loads(files["threshold"].read_text())["weights"] == str(what_if)
    back = tables_in(out, ["camera", "sonar"], "paper")
    assert list(back) == ["sonar"]  # no camera tables there: the episode keeps the world's
    assert np.array_equal(back["sonar"].tp_table, models["paper"].tp_table)
    assert back["sonar"].meta["world"] == "paper"
    assert back["sonar"].meta["weights"] == str(what_if)
    with pytest.raises(ValueError, match="calibrated in the paper world, not the seabed one"):
        tables_in(out, ["sonar"], "paper", "seabed")
    with pytest.raises(ValueError, match="weights is a what-if detector"):
        calibrate("sonar", seeds=(0,), progress=False, weights=what_if)
    with pytest.raises(ValueError, match="needs sweeps of its own"):
        calibrate("sonar", progress=False, weights=what_if, out=out, from_sweep=True)

    args = ["episode", "--sensors", "sonar", "--max-distance", "2", "--json", "--tables", str(out)]
    assert main([*args, "--measurement", "pipeline", "--weights", f"sonar={what_if}"]) == 0
    said = capsys.readouterr()
    assert "note" not in said.err  # the tables are the ones calibrated from this network
    d = json.loads(said.out)
    assert d["tables"] == {"sonar": str(files["tables"]["paper"])}
    assert d["weights"] == {"sonar": str(what_if)}
    assert d["n_samples"]["sonar"] > 0
    # compare runs the same episode through the runner, and names the files too
    cmp = ["compare", "--scenes", "scene1", "--strategies", "active-paper", "--seeds", "1", *args[1:]]
    assert main([*cmp, "--measurement", "pipeline", "--weights", f"sonar={what_if}"]) == 0
    c = json.loads(capsys.readouterr().out)
    assert (c["tables"], c["weights"]) == (d["tables"], d["weights"])
    from litterlab.experiments.comparison import compare

    def one(**kw):  # the episode above through the library's compare
        (row,) = compare("scene1", "active-paper", 1, "sonar", False, max_distance=2, measurement="pipeline", **kw)
        return row.n_found, row.distance

    assert one(models=back, weights={"sonar": what_if}) == (d["n_found"], d["distance"])
    # at another T: the network at that T on its tables rebinned from its own sweep record at it
    hot = ["--temperatures", "sonar=24", "--weights", f"sonar={what_if}"]
    assert main([*args, "--measurement", "pipeline", *hot]) == 0
    d24 = json.loads(capsys.readouterr().out)
    assert d24["tables"] == {"sonar": f"{files['sweep']} at T = 24"}
    assert main([*cmp, "--measurement", "pipeline", *hot]) == 0
    assert json.loads(capsys.readouterr().out)["temperatures"] == {"sonar": 24.0}
    at_24 = {"models": {"sonar": tables_at("sonar", 24.0, folder=out)}, "temperatures": (("sonar", 24.0),)}
    assert one(**at_24, weights={"sonar": what_if}) == (d24["n_found"], d24["distance"])
    # the network without its tables runs, and says whose tables the map weighs it by
    assert (
        main(
            [
                "episode",
                "--sensors",
                "sonar",
                "--max-distance",
                "0",
                "--measurement",
                "pipeline",
                "--weights",
                f"sonar={what_if}",
            ]
        )
        == 0
    )
    assert f"litterlab: note: the map weighs the sonar detector {what_if} by the world's" in capsys.readouterr().err


@pytest.mark.slow
def test_figure_cache_is_atomic_and_recomputed_when_corrupt(tmp_data, monkeypatch, capsys):
    from litterlab.experiments import our_runs as figures

    exp = figures.Experiment("tiny", "scene1", (figures.Run("active", "active"),), seeds=(0,), measurement="model")
    _with(monkeypatch, figures, exp)
    a = figures.load_results("tiny", progress=False)
    path = figures.cache_path("tiny")
    assert path.is_file()
    assert not list(path.parent.glob(".tiny*"))
    b = figures.load_results("tiny", progress=False)
    assert b.episodes["active"][0].found_at.tolist() == a.episodes["active"][0].found_at.tolist()
    path.write_text("{truncated")
    c = figures.load_results("tiny", progress=False)
    assert "corrupt" in capsys.readouterr().err
    assert np.array_equal(c.episodes["active"][0].found_at, a.episodes["active"][0].found_at, equal_nan=True)


@pytest.mark.slow
def test_interrupted_recompute_keeps_the_old_cache_and_resumes(tmp_data, monkeypatch):
    from litterlab.experiments import our_runs as figures

    exp = figures.Experiment(
        "tiny2", "scene1", (figures.Run("active", "active"),), seeds=(0, 1, 2), measurement="model"
    )
    _with(monkeypatch, figures, exp)
    first = figures.load_results("tiny2", progress=False)
    path = figures.cache_path("tiny2")
    before = path.read_bytes()

    calls = []
    real = figures.episode_record

    def dies_on_third(job):
        calls.append(job.seed)
        if len(calls) == 3:
            raise KeyboardInterrupt  # Ctrl-C in the middle of a recompute
        return real(job)

    monkeypatch.setattr(figures, "episode_record", dies_on_third)
    with pytest.raises(KeyboardInterrupt):
        figures.load_results("tiny2", recompute=True, progress=False)
    assert path.read_bytes() == before  # the previous cache is untouched and still loads
    assert (
        figures.load_results("tiny2", progress=False).episodes["active"][2].distance
        == first.episodes["active"][2].distance
    )
    assert len(figures.partial_path("tiny2").read_text().splitlines()) == 2

    calls.clear()
    monkeypatch.setattr(figures, "episode_record", lambda job: calls.append(job.seed) or real(job))
    again = figures.load_results("tiny2", recompute=True, progress=False)
    assert calls == [2]  # the two finished episodes are not run again
    assert [e.distance for e in again.episodes["active"]] == [e.distance for e in first.episodes["active"]]
    assert not figures.partial_path("tiny2").exists()


def test_a_torn_partial_log_line_is_skipped(tmp_data):
    from litterlab.experiments import our_runs as figures
    from litterlab.experiments.runner import JsonLines

    store = JsonLines(figures.partial_path("x"))
    store.add("k", {"r": 1})
    good = store.path.read_text()
    store.path.write_text(good + good[:20])  # killed mid-write
    assert store.done() == {"k": {"r": 1}}
    store.add("k2", [2])  # a resumed run appends after the torn line
    assert store.done() == {"k": {"r": 1}, "k2": [2]}


@pytest.mark.slow
def test_experiment_results_do_not_depend_on_worker_count(tmp_data, monkeypatch):
    from litterlab.experiments import our_runs as figures

    exp = figures.Experiment("tiny3", "scene2", (figures.Run("active", "active"),), seeds=(0, 1), measurement="model")
    one = figures.run_experiment(exp, progress=False, workers=1)
    two = figures.run_experiment(exp, progress=False, workers=2)
    for a, b in zip(one.episodes["active"], two.episodes["active"], strict=True):
        assert a.distance == b.distance
        assert np.array_equal(a.found_at, b.found_at, equal_nan=True)


def test_figures_cli_lists_and_draws(tmp_path):
    from litterlab.cli import main

    assert main(["figures", "--list"]) == 0
    assert main(["figures", "--only", "cam_heatmap", "--out", str(tmp_path)]) == 0
    assert (Path(tmp_path) / "cam_heatmap.png").stat().st_size > 10_000
    assert main(["figures", "--only", "nope"]) == 2


def test_a_changed_scene_makes_the_cached_experiment_stale(tmp_data, monkeypatch, capsys):
    from litterlab.experiments import our_runs as paper

    exp = paper.Experiment("tiny4", "scene2", (paper.Run("active", "active"),), seeds=(0,), measurement="model")
    _with(monkeypatch, paper, exp)
    before = paper._key(exp)
    paper.load_results("tiny4", progress=False)
    scene = json.loads((tmp_data / "scenes" / "scene2.json").read_text())
    scene["seafloor"]["clutter"] = {"density": 0.02, "seed": 1}  # the same layout, rocks added
    (tmp_data / "scenes" / "scene2.json").write_text(json.dumps(scene))
    assert paper._key(exp) != before
    paper.load_results("tiny4", progress=False)
    assert "computed under other settings" in capsys.readouterr().err


def test_a_stale_cache_recomputes_only_the_episodes_whose_jobs_changed(tmp_data, monkeypatch, capsys):
    from litterlab.experiments import our_runs as paper

    runs = (paper.Run("active", "active"), paper.Run("lawnmower", "lawnmower"))
    exp = paper.Experiment("tiny5", "scene2", runs, seeds=(0, 1), measurement="model", max_distance=6.0)
    _with(monkeypatch, paper, exp)
    first = paper.load_results("tiny5", progress=False)
    cached = json.loads(paper.cache_path("tiny5").read_text())
    assert [len(k) for k in cached["job_keys"].values()] == [2, 2]
    # the active curve's planner changes; the lawnmower's jobs do not
    changed = dataclasses.replace(exp, runs=(paper.Run("active", "active", spacing=3.0), runs[1]))
    _with(monkeypatch, paper, changed)
    calls = []
    real = paper.episode_record
    monkeypatch.setattr(paper, "episode_record", lambda job: calls.append(job.planner_kw) or real(job))
    again = paper.load_results("tiny5", progress=False)
    assert "computed under other settings" in capsys.readouterr().err
    assert calls == [(("spacing", 3.0),)] * 2  # the two active episodes, not the lawnmower's
    for a, b in zip(first.episodes["lawnmower"], again.episodes["lawnmower"], strict=True):
        assert a.distance == b.distance
        assert np.array_equal(a.found_at, b.found_at, equal_nan=True)
    assert not paper.partial_path("tiny5").exists()


@pytest.mark.slow
def test_rule_report_regenerates_on_small_data(tmp_data):
    from litterlab.experiments.detection import rule_report, rules_path

    _copy_weights(tmp_data, "sonar", "seabed")
    results = tmp_data / "worlds" / "seabed" / "results"
    results.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO_DATA / "worlds" / "seabed" / "results" / "threshold_sonar.json", results)
    r = rule_report("sonar", progress=False, n=6, world="seabed")
    assert rules_path("sonar", "seabed").is_file()
    assert r["n_frames"] == 6
    for rule in ("paper", "litter"):
        fa = r[rule]["false_alarms_per_frame"]
        assert fa["on_clutter"] >= 0
        assert fa["on_floor"] >= 0
        assert set(r[rule]["ap50"]) == {"litter"}  # the sonar resolves litter alone
    assert r["litter"]["kept_per_frame"] >= r["paper"]["kept_per_frame"]
    assert set(r["by_temperature"]) == {"1", f"{r['temperature']:g}"}
    # the validated rule at the world's T only: its threshold was chosen at that T
    assert r["validated_threshold"] == ll.detect.load_threshold("sonar", "seabed")
    for t, rules in r["by_temperature"].items():
        assert ("validated" in rules) == (t == f"{r['temperature']:g}")
    assert rule_report("sonar", progress=False, world="seabed") == r  # read back from the cache
    # another threshold (or weights, or T) makes the cached report stale: it is recomputed
    rec = json.loads((results / "threshold_sonar.json").read_text())
    rec["threshold"] = 0.95 if rec["threshold"] != 0.95 else 0.9
    (results / "threshold_sonar.json").write_text(json.dumps(rec))
    again = rule_report("sonar", progress=False, n=6, world="seabed")
    assert again["validated_threshold"] == rec["threshold"] != r["validated_threshold"]
    assert again["detector"] != r["detector"]


def test_an_experiment_at_another_temperature_uses_that_ts_tables_and_detector(monkeypatch):
    from litterlab.experiments import episodes
    from litterlab.experiments import our_runs as paper
    from litterlab.mapping.calibrate import tables_at

    base = paper.EXPERIMENTS["paper"]["scene1_sensor_sets"]
    exp = dataclasses.replace(base, temperatures=(("sonar", 3.0),))
    models = exp.models()
    assert np.array_equal(models["sonar"].flat_tp, tables_at("sonar", 3.0).flat_tp)
    assert not np.array_equal(models["sonar"].flat_tp, ll.SensorModel.load("sonar").flat_tp)
    assert paper._key(exp) != paper._key(base)
    assert paper._key(dataclasses.replace(base, world="seabed")) != paper._key(base)
    seen = {}

    def fake_episode(scene, planner, **kw):
        seen.update(kw)
        raise StopIteration

    monkeypatch.setattr(episodes, "run_episode", fake_episode)
    _run, _seed, job = exp.jobs()[0]
    with pytest.raises(StopIteration):
        job.run()
    assert seen["detectors"]["sonar"].temperature == 3.0
    assert seen["world"] == "paper"
    assert np.array_equal(seen["models"]["sonar"].flat_fp, models["sonar"].flat_fp)
    assert seen["models"]["camera"].meta == ll.SensorModel.load("camera").meta


@pytest.mark.slow
def test_the_sonar_loss_whatif_trains_and_evaluates_on_small_data(tmp_data, load_script):
    whatif = load_script("sonar_loss_whatif")

    det, ev, test = whatif.whatif(5.0, True, frames={"train": 12, "val": 4, "test": 4}, epochs=1, merge=True)
    assert len(test) == 4
    assert det.temperature == 1.0
    assert set(ev[next(iter(ev))]["classes"]) == {"litter"}
    assert det.card["one_class"]
    assert det.card["training"]["epochs"] == 1
    merged = whatif.one_class(test)
    assert set(np.unique(merged.label)) <= {0, 1}
    assert (merged.label > 0).sum() == (test.label > 0).sum()
    # what it writes is a detector load_detector (and scripts/sonar_misses.py --weights) reads
    path = whatif.save_detector(det, tmp_data / "whatif.pt")
    back = ll.detect.load_detector("sonar", path=path, temperature=1.0)
    img = test.images[0]
    assert np.array_equal(back.logits(img[None]), det.logits(img[None]))
    assert not (REPO_DATA / "worlds" / "paper" / "models" / "sonar_whatif.pt").exists()


@pytest.mark.slow
@pytest.mark.parametrize("world", ["paper", "seabed"])
def test_every_shipped_cache_is_current(world):
    """Each committed cache carries the key the code computes from today's settings, tables and
    weights, so `make figures` and the notebooks read it instead of recomputing (a weight file
    rewritten with other bytes once left the T fit reading as stale)."""
    from litterlab.experiments import claims, detection, our_runs, temperature

    stale = []
    for name, exp in our_runs.EXPERIMENTS[world].items():
        d = json.loads(our_runs.cache_path(name, world).read_text())
        if d["key"] != our_runs._key(exp):
            stale.append(name)
    for sensor in ("camera", "sonar"):
        d = json.loads(detection.rules_path(sensor, world).read_text())
        if d["detector"] != detection._detector_key(sensor, world):
            stale.append(f"detection_rules_{sensor}")
    if world == "paper":
        if json.loads(temperature.fit_path().read_text())["key"] != temperature.fit_key():
            stale.append("temperature_fit")
        if json.loads(claims.claims_path().read_text())["key"] != claims._key(claims._temperatures()):
            stale.append("claims_map")
    assert not stale, f"stale shipped caches in the {world} world: {stale}"


@pytest.mark.parametrize("world", ["paper", "seabed"])
def test_each_worlds_results_folder_holds_the_current_caches_and_nothing_else(world):
    """Every experiment, preset sweep and detector report of the world has its cache, and no
    cache of an experiment or preset since removed is left beside them."""
    from litterlab.detect.thresholds import threshold_path
    from litterlab.experiments import claims, detection, our_runs, presets, temperature
    from litterlab.mapping.calibrate import sweep_path

    w = ll.worlds.get(world)
    want = {our_runs.cache_path(n, world) for n in our_runs.EXPERIMENTS[world]}
    want |= {presets.preset_path(p, world) for p in presets.PRESETS}
    for s in ("camera", "sonar"):
        want |= {w.evaluation_path(s), detection.rules_path(s, world), sweep_path(s, world), threshold_path(s, world)}
    if world == ll.worlds.DEFAULT_WORLD:
        want |= {temperature.fit_path(), claims.claims_path()}
    have = {p for p in w.results.iterdir() if not p.name.endswith(".partial.jsonl")}
    assert (have - want, want - have) == (set(), set())
