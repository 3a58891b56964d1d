"""The paper's T, inferred once on scene 1: the fit's loss, its record, and the shipped choice."""

import json
import math

import numpy as np
import pytest

import litterlab as ll
from litterlab.experiments import temperature as fit


def test_residuals_are_zero_at_the_papers_numbers():
    m = {
        "active": {"distance": 27.0, "by_27": 11},
        "lawnmower": {"distance": 110.0, "by_27": 4},
        "fused": {"distance": 20.0, "by_27": 11},
        "sonar": {"distance": 40.0, "by_27": 8},
        "camera": {"distance": 40.0, "by_27": 6},
    }
    assert all(abs(r) < 1e-12 for r in fit.residuals(m).values())
    m["camera"]["distance"] = 80.0  # a 2x gap between the singles costs ln 2 / 2
    r = fit.residuals(m)
    assert r["singles_tie"] == pytest.approx(-math.log(2) / 2)
    assert r["fusion"] == 0.0  # fused against the better single, still half


@pytest.fixture
def tiny(tmp_path, monkeypatch):
    """The fit set to both stages on a 2 x 2 grid, one seed, 8 m, analytic tables (the pipeline
    stage in model mode: its plumbing, without rendering), writing to ``tmp_path``."""
    monkeypatch.setattr(fit, "GRID", {"camera": (1.0, 3.0), "sonar": (1.0, 3.0)})
    monkeypatch.setattr(fit, "PIPELINE_SONAR", (1.0, 3.0))
    monkeypatch.setattr(fit, "PIPELINE_MEASUREMENT", "model")
    monkeypatch.setattr(fit, "SEEDS", (0,))
    monkeypatch.setattr(fit, "CAP", 8.0)
    monkeypatch.setattr(fit, "fit_path", lambda: tmp_path / "fit.json")
    analytic = {s: ll.SensorModel.analytic(s) for s in ("camera", "sonar")}
    # a what-if's tables (from a folder) reach half as far, so a test can tell them apart
    monkeypatch.setattr(
        fit,
        "tables_at",
        lambda s, t, world=None, folder=None: analytic[s].truncated((30.0 if folder is None else 15.0) / t),
    )


@pytest.fixture
def tiny_fit(tiny):
    """:func:`tiny`'s fit, run."""
    return fit.infer_temperature(progress=False)


def test_infer_t_cli_reports_both_stages_and_rejects_bad_input(tiny, tmp_path, capsys):
    from litterlab.cli import main

    assert main(["infer-t", "--quiet"]) == 0
    out = capsys.readouterr().out
    d = json.loads((tmp_path / "fit.json").read_text())
    assert f"T_camera = {d['chosen']['camera']:g}, T_sonar = {d['chosen']['sonar']:g}" in out
    assert "pipeline stage over T_sonar 1, 3, after the model stage's 2 x 2 grid" in out
    assert out.startswith("wrote ")
    # a record under the current key is kept, unless --recompute
    assert main(["infer-t", "--quiet"]) == 0
    assert capsys.readouterr().out.startswith(f"kept {tmp_path / 'fit.json'}, current: its key matches")
    assert main(["infer-t", "--quiet", "--recompute"]) == 0
    assert capsys.readouterr().out.startswith("wrote ")
    assert main(["infer-t", "--workers", "0"]) == 2
    assert "--workers" in capsys.readouterr().err


def test_the_fit_runs_on_a_tiny_grid_and_picks_its_least_loss(tiny_fit, tmp_path):
    out = tiny_fit
    assert len(out["model"]["table"]) == 4
    mb = min(out["model"]["table"], key=lambda r: r["loss"])
    assert out["model"]["best"] == mb
    # the pipeline stage runs at the model stage's T_camera, over PIPELINE_SONAR, and picks the pair
    assert out["pipeline"]["T_camera"] == mb["T_camera"]
    assert [(r["T_camera"], r["T_sonar"]) for r in out["pipeline"]["table"]] == [
        (mb["T_camera"], 1.0),
        (mb["T_camera"], 3.0),
    ]
    best = min(out["pipeline"]["table"], key=lambda r: r["loss"])
    assert out["best"] == best
    assert out["chosen"] == {"camera": best["T_camera"], "sonar": best["T_sonar"]}
    assert set(best["residuals"]) == {"active", "lawnmower", "active_by_27", "lawnmower_by_27", "fusion", "singles_tie"}
    assert json.loads((tmp_path / "fit.json").read_text())["chosen"] == out["chosen"]
    assert not (tmp_path / "fit.partial.jsonl").exists()
    # the single-sensor curves depend on one T each: camera alone once per T_camera
    jobs = fit.jobs()
    assert sum(label == "camera" for label, *_ in jobs) == 2
    assert sum(label == "active" for label, *_ in jobs) == 4
    pjobs = fit.pipeline_jobs(1.0)
    assert sum(label == "camera" for label, *_ in pjobs) == 1
    assert {dict(j.temperatures).get("sonar") for label, _, _, j in pjobs if label == "sonar"} == {1.0, 3.0}


def test_the_pipeline_stage_runs_the_detectors_at_its_temperatures(monkeypatch):
    monkeypatch.setattr(fit, "PIPELINE_SONAR", (1.0, 3.0))
    items = fit.pipeline_jobs(4.0)
    assert {j.measurement for *_, j in items} == {"pipeline"}
    for _label, (tc, ts), _seed, job in items:
        assert dict(job.temperatures) == {s: t for s, t in (("camera", tc), ("sonar", ts)) if t is not None}
        assert job.models is None  # the tables calibrated at those T, not given
    assert {ts for label, (_tc, ts), *_ in items if label == "fused"} == set(fit.PIPELINE_SONAR)


@pytest.fixture
def what_if(tmp_path):
    """A what-if paper sonar and the folder its calibration would write: the shipped network and
    sweep record, copied (what the fit reads of them)."""
    import shutil

    from litterlab._util.paths import weights_path
    from litterlab.mapping.calibrate import sweep_path

    folder = tmp_path / "what_if"
    folder.mkdir()
    shutil.copy(weights_path("sonar", "paper"), folder / "sonar.pt")
    shutil.copy(sweep_path("sonar", "paper"), folder / "sweep_sonar.npz")
    return {"sonar": str(folder / "sonar.pt")}, folder


def test_a_what_if_fit_runs_the_same_fit_on_its_tables_and_writes_only_its_own_record(tiny, what_if, tmp_path):
    weights, folder = what_if
    out = fit.infer_temperature(progress=False, weights=weights, tables=folder, out=tmp_path / "wi.json")
    assert out["what_if"] == {"weights": weights, "tables": str(folder)}
    assert json.loads((tmp_path / "wi.json").read_text())["chosen"] == out["chosen"]
    assert not (tmp_path / "fit.json").exists()  # the shipped fit is not touched
    assert out["key"] == fit.fit_key()  # keyed by content: the shipped files copied key as the declared fit
    wi = fit.WhatIf.make(weights, folder)
    analytic = ll.SensorModel.analytic("sonar")
    for _label, (_tc, ts), _seed, job in fit.jobs(wi):
        if ts is not None:  # the sonar's tables are the what-if's, the camera's the world's
            assert np.array_equal(job.models["sonar"].flat_tp, analytic.truncated(15.0 / ts).flat_tp)
    assert fit.fit_key(wi) == out["key"]


def test_a_what_if_fits_pipeline_stage_segments_with_its_network_on_its_tables(what_if, monkeypatch):
    """Each sonar curve runs the what-if network at its T on the tables from its sweep record at
    that T; camera alone is the declared fit's own episode (the same key)."""
    from litterlab.experiments.runner import job_key
    from litterlab.mapping.calibrate import tables_at

    weights, folder = what_if
    monkeypatch.setattr(fit, "PIPELINE_SONAR", (1.0, 18.0))
    wi = fit.WhatIf.make(weights, folder)
    items, declared = fit.pipeline_jobs(4.0, wi), fit.pipeline_jobs(4.0)
    for (label, (tc, ts), _seed, job), (*_, own) in zip(items, declared, strict=True):
        if label == "camera":
            assert job_key(job) == job_key(own)
            continue
        assert job.weight_files == (("sonar", weights["sonar"]),)
        assert dict(job.temperatures)["sonar"] == ts
        assert np.array_equal(job.models["sonar"].flat_tp, tables_at("sonar", ts, folder=folder).flat_tp)
        if tc is not None:
            assert np.array_equal(job.models["camera"].flat_tp, tables_at("camera", tc).flat_tp)
        # the shipped network copied keys as the shipped one, but its tables are given, not calibrated
        assert job.weights == own.weights


@pytest.mark.parametrize(
    ("kw", "said"),
    [
        ({"tables": "x"}, "a what-if T fit needs both weights"),
        ({"out": "x.json"}, "out is a what-if's record"),
        ({"weights": {"sonar": "w.pt"}, "tables": "x"}, "give out, a file for its fit"),
    ],
)
def test_a_what_if_fit_is_refused_before_any_episode(kw, said):
    with pytest.raises(ValueError, match=said):
        fit.infer_temperature(progress=False, **kw)


def test_a_what_if_fit_needs_its_sweep_record_and_its_own_file(what_if, tmp_path, capsys):
    from litterlab.cli import main

    weights, folder = what_if
    with pytest.raises(ValueError, match="out is the shipped fit"):
        fit.infer_temperature(weights=weights, tables=folder, out=fit.fit_path())
    (folder / "sweep_sonar.npz").unlink()
    assert main(["infer-t", "--weights", f"sonar={weights['sonar']}", "--tables", str(folder), "--out", "x.json"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"litterlab: error: no sonar sweep record in {folder} (sweep_sonar.npz); write one"), err


def test_the_shipped_temperature_is_the_committed_fits_choice():
    d = fit.load_fit()
    assert d["world"] == "paper"
    assert d["scene"] == "scene1"
    assert d["chosen"] == dict(ll.worlds.get("paper").temperature)
    assert dict(ll.worlds.get("seabed").temperature) == d["chosen"]  # the same T in both worlds
    model, pipe = d["model"], d["pipeline"]
    assert len(model["table"]) == len(d["grid"]["camera"]) * len(d["grid"]["sonar"])
    assert model["best"]["loss"] == min(r["loss"] for r in model["table"])
    stages = [model]
    if pipe is None:  # no pipeline stage: the model stage's least loss is the choice
        assert d["best"] == model["best"]
    else:
        assert pipe["T_camera"] == model["best"]["T_camera"]
        assert [r["T_sonar"] for r in pipe["table"]] == pipe["T_sonar"]
        assert d["best"] == pipe["best"]
        assert d["best"]["loss"] == min(r["loss"] for r in pipe["table"])
        stages.append(pipe)
    # a tie goes to the smallest temperatures, and every tied pair is listed
    for stage in stages:
        tied = [tuple(p) for p in stage["tied"]]
        assert tied[0] == (stage["best"]["T_camera"], stage["best"]["T_sonar"]) == min(tied)
        assert {(r["T_camera"], r["T_sonar"]) for r in stage["table"] if r["loss"] == stage["best"]["loss"]} == set(
            tied
        )


def test_the_fit_figure_names_the_chosen_pair():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = fit.load_fit()
    figure = ll.figures.REGISTRY["temperature_fit"]
    assert figure.worlds == ("paper",)
    fig = figure.draw(progress=False)
    title = " ".join(ax.get_title() for ax in fig.axes)
    assert f"T_camera {d['chosen']['camera']:g}" in title
    assert f"T_sonar {d['chosen']['sonar']:g}" in title
    plt.close(fig)


def test_the_fit_figure_draws_a_pipeline_stage_beside_the_model_stage(tiny_fit, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from litterlab.viz.figures import temperature as figure_module

    monkeypatch.setattr(figure_module, "load_fit", lambda: tiny_fit)
    fig = ll.figures.REGISTRY["temperature_fit"].draw(progress=False)
    panel = next(ax for ax in fig.axes if ax.get_title().startswith("chosen"))
    assert len(panel.get_lines()) == 3  # the model stage, the pipeline stage, the chosen T ringed
    best = tiny_fit["best"]
    assert f"T_sonar {best['T_sonar']:g}" in panel.get_title()
    assert "pipeline loss" in panel.get_title()
    plt.close(fig)


@pytest.mark.slow
def test_the_camera_t_probe_reproduces_the_fits_own_row_at_its_t_camera(tiny_fit, load_script, capsys):
    """``scripts/camera_t_probe.py`` runs the fit's pipeline stage at other T_camera (README
    "The paper's T"): at the fit's own T_camera it gives the fit's row, and a T_sonar the stage
    did not run is one clear error."""
    probe = load_script("camera_t_probe")
    row = next(r for r in tiny_fit["pipeline"]["table"] if r["T_sonar"] == 1.0)
    other = 3.0 if row["T_camera"] == 1.0 else 1.0
    rows = probe.probe([row["T_camera"], other], 1.0, progress=False)
    assert [r["T_camera"] for r in rows] == [row["T_camera"], other]
    assert rows[0]["medians"] == row["medians"]
    assert rows[0]["loss"] == pytest.approx(row["loss"])
    assert rows[1]["medians"]["sonar"] == row["medians"]["sonar"]  # the sonar alone does not depend on T_camera
    with pytest.raises(SystemExit):
        probe.main(["--t-sonar", "7"])
    assert "no row at T_sonar 7" in capsys.readouterr().err
    # a curve given is not run: every pair takes its medians
    given = {"sonar": {"distance": 123.0, "by_27": 5.0}}
    out = probe.probe([row["T_camera"]], 1.0, progress=False, seeds=(0,), given=given)
    assert out[0]["medians"]["sonar"] == given["sonar"]
    assert out[0]["medians"]["active"] == row["medians"]["active"]
    assert all(label != "sonar" for label, *_ in fit._jobs([(1.0, 1.0)], "model", (0,), ("active", "camera")))


def test_the_shipped_experiments_first_three_seeds_are_the_fits_own_row(load_script):
    """The camera-T probe's ``--shipped`` row is the fit's loss over the shipped experiments'
    cached episodes: cut to the fit's seeds, it is the fit's own pipeline row at the paper's T
    (the same episodes, run twice), and over all 10 seeds the rows' medians are the cached ones."""
    from types import SimpleNamespace

    from litterlab.experiments.our_runs import load_results

    probe = load_script("camera_t_probe")
    seeds, full = probe.shipped_row()
    assert seeds == tuple(range(10))
    n = len(fit.SEEDS)
    cut = {}
    for name in probe.SHIPPED:
        res = load_results(name, progress=False, world=fit.WORLD)
        eps = {label: res.episodes[label][:n] for label in probe.SHIPPED[name]}
        cut[name] = SimpleNamespace(experiment=SimpleNamespace(seeds=res.experiment.seeds[:n]), episodes=eps)
    got_seeds, row = probe.row_of(cut)
    assert got_seeds == fit.SEEDS
    t = ll.worlds.get("paper").temperature
    own = probe.fit_row(t["sonar"])
    assert own["T_camera"] == t["camera"]
    for label, m in own["medians"].items():
        assert row["medians"][label]["distance"] == pytest.approx(m["distance"], abs=1e-3), label
        assert row["medians"][label]["by_27"] == m["by_27"], label
    assert row["loss"] == pytest.approx(own["loss"], abs=1e-4)
    assert full["medians"]["lawnmower"]["distance"] == pytest.approx(58.3, abs=0.05)  # README's results table
