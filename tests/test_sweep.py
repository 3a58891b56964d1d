"""Parameter sweeps: expansion, identical rows however they run, resume, clear errors."""

import csv
import dataclasses
import json
import math

import numpy as np
import pytest

from litterlab.cli import main
from litterlab.experiments.presets import PRESETS
from litterlab.experiments.sweep import Job, SweepSpec, expand, read_rows, run_job, sweep, sweep_jobs

SMALL = SweepSpec(scene=["scene1"], alpha=[5.0, 1000.0], seeds=2, max_distance=12.0)


def _same(a: list[dict], b: list[dict]) -> bool:
    drop = ("wall_time_s",)
    return [{k: v for k, v in r.items() if k not in drop} for r in a] == [
        {k: v for k, v in r.items() if k not in drop} for r in b
    ]


def test_expand_takes_the_product_and_does_not_repeat_lawnmowers():
    spec = SweepSpec(scene=["scene1", "random:2"], planner=["active", "lawnmower"], alpha=[0.0, 5.0, 50.0], seeds=2)
    jobs = expand(spec)
    active = [j for j in jobs if j.planner == "active"]
    lawn = [j for j in jobs if j.planner == "lawnmower"]
    assert len(active) == 3 * 3 * 2
    assert len(lawn) == 3 * 2
    assert len({j.id for j in jobs}) == len(jobs)
    assert {j.scene for j in jobs} == {"scene1", "random:0", "random:1"}
    assert all(len(expand(p)) > 0 for p in PRESETS.values())


@pytest.mark.parametrize(
    ("bad", "msg"),
    [
        ({"planner": ["nope"]}, "planner must be"),
        ({"planner": ["active-h9"]}, "unknown or repeated part"),
        ({"planner": ["active-exp-relative"]}, "unknown or repeated part"),
        ({"bounds": [(0.9, 0.8)]}, "b_lo < b_hi"),
        ({"alpha": []}, "non-empty list"),
        ({"alpha": [float("nan")]}, "alpha"),
        ({"sensors": ["lidar"]}, "sensors must be one of"),
        ({"scene": ["random:x"]}, "random:N"),
        ({"seeds": 0}, "seeds"),
        ({"sonar_reach": [-1.0]}, "sonar_reach"),
        ({"sonar_rate": [7]}, "sonar_rate = 7 Hz must divide the 60 Hz clock"),
        ({"camera_rate": [0]}, "camera_rate must be in"),
        ({"sonar_rate": ["5"]}, "sonar_rate must be a number"),
    ],
)
def test_bad_specs_are_one_clear_error(bad, msg):
    with pytest.raises(ValueError, match=msg):
        expand(SweepSpec(**bad))


def test_spec_from_json_rejects_unknown_keys_and_accepts_single_values():
    with pytest.raises(ValueError, match="unknown sweep setting"):
        SweepSpec.from_dict({"alpha": 5, "alfa": 3})
    spec = SweepSpec.from_dict({"alpha": 5, "scene": "scene2", "seeds": [4, 7]})
    assert [(j.scene, j.alpha, j.seed) for j in expand(spec)] == [("scene2", 5.0, 4), ("scene2", 5.0, 7)]
    spec = SweepSpec.from_dict({"sonar_rate": [5, 10], "camera_rate": 5, "seeds": 1})
    assert [(j.camera_rate, j.sonar_rate) for j in expand(spec)] == [(5.0, 5.0), (5.0, 10.0)]


@pytest.mark.slow
def test_rows_are_the_same_in_one_process_and_in_two(tmp_path):
    one = sweep(SMALL, tmp_path / "one.csv", workers=1, progress=False)
    two = sweep(SMALL, tmp_path / "two.csv", workers=2, progress=False)
    assert len(one) == 4
    assert _same(one, two)
    back = {r["job"]: r for r in read_rows(tmp_path / "two.csv")}  # written in finishing order
    assert _same([back[r["job"]] for r in one], one)
    assert one[0]["found_at"]
    assert isinstance(one[0]["found_at"], list)


@pytest.mark.slow
def test_rows_are_the_same_on_a_dask_local_cluster(tmp_path):
    pytest.importorskip("dask.distributed")
    local = sweep(SMALL, tmp_path / "local.csv", workers=1, progress=False)
    dask = sweep(SMALL, tmp_path / "dask.csv", workers=2, dask="local", progress=False)
    assert _same(local, dask)


@pytest.mark.slow
def test_a_killed_sweep_resumes_without_repeating_a_finished_episode(tmp_path):
    out = tmp_path / "s.csv"
    calls = []

    def dies_on_third(job: Job) -> dict:
        calls.append(job.id)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return run_job(job)

    with pytest.raises(KeyboardInterrupt):
        sweep(SMALL, out, workers=1, progress=False, job_fn=dies_on_third)
    finished = {r["job"] for r in read_rows(out)}
    assert len(finished) == 2
    with open(out, "a") as f:
        f.write("deadbeef,scene1,act")  # a write torn by the kill
    calls.clear()
    rows = sweep(SMALL, out, workers=1, progress=False, job_fn=lambda j: calls.append(j.id) or run_job(j))
    assert len(calls) == 2
    assert not finished & set(calls)
    assert len(rows) == 4
    assert len(read_rows(out)) == 4
    ref = sweep(SMALL, tmp_path / "ref.csv", workers=1, progress=False)
    assert _same(rows, ref)


def test_cli_sweep_writes_a_table_and_rejects_bad_input(tmp_path, capsys):
    out = tmp_path / "c.csv"
    assert main(["sweep", "--alpha", "5", "--seeds", "1", "--max-distance", "5", "--out", str(out), "--quiet"]) == 0
    assert len(read_rows(out)) == 1
    assert main(["sweep", "--bounds", "0.9:0.8", "--out", str(out)]) == 2
    spec = tmp_path / "bad.json"
    spec.write_text(json.dumps({"alpha": [1], "bogus": 1}))
    assert main(["sweep", "--spec", str(spec), "--out", str(out)]) == 2
    spec.write_text("{not json")
    assert main(["sweep", "--spec", str(spec), "--out", str(out)]) == 2
    assert main(["sweep", "--alpha", "5"]) == 2  # no --out
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.count("litterlab: error:") == 4
    # a value in a spec is named as the file names it, not as the option of the same name
    spec.write_text(json.dumps({"alpha": ["x"]}))
    assert main(["sweep", "--spec", str(spec), "--out", str(out)]) == 2
    assert capsys.readouterr().err.strip() == f"litterlab: error: {spec}: alpha must be a number, got 'x'"


@pytest.mark.parametrize(
    ("args", "said"),
    [
        (["--spec", "S", "--alpha", "7", "--seeds", "2"], "--spec S holds the settings; --alpha, --seeds would be"),
        (["--preset", "alpha", "--alpha", "7"], "--preset alpha fixes its settings but the world; --alpha would be"),
        (["--preset", "alpha", "--sonar-rate", "5"], "--preset alpha fixes its settings but the world; --sonar-rate"),
        (["--preset", "alpha", "--spec", "S"], "--spec and --preset each name a whole sweep; give one"),
    ],
)
def test_cli_sweep_refuses_a_setting_it_would_ignore(tmp_path, capsys, args, said):
    """Beside --spec or --preset an option such as --alpha used to be dropped without a word."""
    spec = tmp_path / "s.json"
    spec.write_text(json.dumps({"alpha": [5], "seeds": 1, "max_distance": 5}))
    out = tmp_path / "o.csv"
    argv = [str(spec) if a == "S" else a for a in args]
    assert main(["sweep", *argv, "--out", str(out), "--quiet"]) == 2
    assert capsys.readouterr().err.startswith("litterlab: error: " + said.replace("S", str(spec)))
    assert not out.exists()
    assert main(["sweep", "--spec", str(spec), "--world", "paper", "--out", str(out), "--quiet"]) == 0  # the default


def test_sensitivity_summaries_on_known_rows():
    from litterlab.experiments import sensitivity

    def row(scene, planner, d, **kw):
        return {
            "scene": scene,
            "planner": planner,
            "distance_all_found": d,
            "sonar_reach": 30.0,
            "sensors": "sonar",
            "alpha": 5.0,
            **kw,
        }

    rows = [row("scene1", "active", d) for d in (10.0, 20.0, 30.0)] + [
        row("scene1", "lawnmower", d) for d in (40.0, 40.0, float("nan"))
    ]
    assert sensitivity.ratio_by(rows, "sonar_reach") == {("scene1", 30.0): 0.5}
    q1, med, q3 = sensitivity.quartiles([10.0, 20.0, float("inf")])
    assert (q1, med, q3) == (10.0, 20.0, float("inf"))
    curves = sensitivity.alpha_curves(rows[:3])
    assert list(curves) == [(30.0, "sonar", "scene1")]
    assert curves[30.0, "sonar", "scene1"]["q"][0, 1] == 20.0


def test_planner_names_parse_into_planner_settings():
    from litterlab.planning import planner_kwargs

    assert planner_kwargs("active") == {}
    assert planner_kwargs("active-h3-relative") == {"horizon": 3, "travel": "relative"}
    assert planner_kwargs("active-paper-exp") == {"utility": "paper", "travel": "exp"}


def test_found_curves_count_objects_found_by_each_distance():
    import numpy as np

    from litterlab.experiments import sensitivity

    rows = [
        {"planner": "active", "sonar_reach": 30.0, "scene": "scene1", "found_at": [1.0, 5.0, None]},
        {"planner": "active", "sonar_reach": 30.0, "scene": "scene1", "found_at": [2.0, 2.0, 9.0]},
    ]
    grid = np.array([0.0, 1.0, 2.0, 5.0, 10.0])
    q = sensitivity.found_curves(rows, grid)["active", 30.0, "scene1"]
    assert q.shape == (3, 5)
    assert q[0].tolist() == [0, 0, 1, 2, 2]
    assert q[2].tolist() == [0, 1, 2, 2, 3]


def test_preset_tables_are_regenerated_by_their_command(tmp_path, monkeypatch, capsys):
    import shutil

    from litterlab._util.paths import data_dir
    from litterlab.experiments import presets as sw

    for sub in ("scenes", "worlds/paper/sensor_models"):  # what an episode reads; results go to the copy
        shutil.copytree(data_dir() / sub, tmp_path / sub)
    monkeypatch.setenv("LITTERLAB_DATA", str(tmp_path))
    monkeypatch.setitem(sw.PRESETS, "tiny", SweepSpec(scene=["scene1"], alpha=[5.0], seeds=1, max_distance=5.0))
    assert main(["sweep", "--preset", "tiny", "--workers", "1", "--quiet"]) == 0
    path = sw.preset_path("tiny")
    assert path.parent == tmp_path / "worlds" / "paper" / "results"
    assert read_rows(path)[0]["world"] == "paper"
    assert len(read_rows(path)) == 1
    again = sw.preset_rows("tiny", recompute=True, workers=1, progress=False)  # rerun from scratch
    assert len(again) == 1
    assert len(read_rows(path)) == 1
    with pytest.raises(ValueError, match="unknown preset"):
        sw.preset_rows("nope")
    # --out runs the preset's episodes into a table of one's own; the committed one is untouched
    mine = tmp_path / "mine.csv"
    before = path.read_bytes()
    assert main(["sweep", "--preset", "tiny", "--out", str(mine), "--workers", "1", "--quiet"]) == 0
    assert [r["job"] for r in read_rows(mine)] == [r["job"] for r in read_rows(path)]
    assert path.read_bytes() == before
    assert main(["sweep", "--preset", "nope", "--out", str(mine), "--quiet"]) == 2
    assert "unknown preset 'nope'" in capsys.readouterr().err


def test_a_changed_scene_or_table_gives_new_job_ids(tmp_path):
    scene = {
        "bounds": [[5, 38], [0, 24]],
        "seafloor": {"z": -21.0},
        "objects": [{"class": "cube", "center": [14.0, 6.0], "size": 0.5}],
    }
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scene))
    spec = SweepSpec(scene=[str(path)], sonar_reach=[30.0, 12.0], seeds=1)
    first = [j.id for j in expand(spec)]
    assert len(set(first)) == 2  # a cut table is another input
    scene["seafloor"]["clutter"] = {"density": 0.02, "seed": 1}
    path.write_text(json.dumps(scene))
    assert not set(first) & {j.id for j in expand(spec)}  # resume will not reuse stale rows


def test_a_pipeline_sweep_is_keyed_by_its_detectors_temperature(monkeypatch):
    from litterlab.world import worlds

    spec = SweepSpec(measurement=["model", "pipeline"], seeds=1)
    model, piped = (j.inputs for j in expand(spec))
    paper = worlds.get("paper")
    hotter = {**paper.temperature, "sonar": paper.temperature["sonar"] + 1.0}
    real = worlds.get
    hot = dataclasses.replace(paper, temperature=hotter)
    monkeypatch.setattr(worlds, "get", lambda name="paper": hot if name in ("paper", paper) else real(name))
    model2, piped2 = (j.inputs for j in expand(spec))
    assert model2 == model  # model mode reads the tables alone
    assert piped2 != piped  # the same tables, frames segmented at another T


@pytest.mark.parametrize(("marker", "world"), [("planners-table", "paper"), ("planners-table-seabed", "seabed")])
def test_the_readme_planners_table_is_the_committed_preset(marker, world):
    from pathlib import Path

    from litterlab.experiments.presets import preset_path
    from litterlab.experiments.sensitivity import planner_table_markdown
    from litterlab.experiments.sweep import read_rows

    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    a = readme.index(f"<!-- {marker}:")
    block = readme[a : readme.index(f"<!-- /{marker} -->")]
    table = planner_table_markdown(read_rows(preset_path("planners", world)))
    assert [line for line in block.splitlines() if line.startswith("|")] == table.splitlines()


@pytest.mark.parametrize("world", ["paper", "seabed"])
def test_the_readme_fusion_tables_are_the_committed_preset(world):
    from pathlib import Path

    from litterlab.experiments.presets import preset_path
    from litterlab.experiments.sensitivity import fusion_table_markdown
    from litterlab.experiments.sweep import read_rows

    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    a = readme.index(f"<!-- fusion-table {world}")
    block = readme[a : readme.index(f"<!-- /fusion-table {world} -->")]
    table = fusion_table_markdown(read_rows(preset_path("fusion", world)))
    assert [line for line in block.splitlines() if line.startswith("|")] == table.splitlines()


def test_the_fusion_table_reads_each_sensor_set_and_the_ratio():
    from litterlab.experiments.sensitivity import fusion_table

    def row(planner, sensors, seed, d):
        return {"scene": "scene1", "planner": planner, "sensors": sensors, "seed": seed, "distance_all_found": d}

    rows = [row("active-gain", s, k, d) for k in range(3) for s, d in (("camera+sonar", 10.0), ("sonar", 20.0))]
    rows += [row("active-gain", "camera", k, [40.0, float("nan"), 30.0][k]) for k in range(3)]
    t = fusion_table(rows)["active-gain"]
    assert t["finished"] == {"fused": 3, "sonar": 3, "camera": 2}
    assert t["quartiles"]["camera"][1] == 40.0  # the median of 30, 40 and never
    assert t["fused_over_best"] == 0.5  # 10 over the sonar's 20 (the better single)
    assert t["sonar_over_camera"] == 0.5


def test_a_sweep_runs_each_world_under_its_own_rule_unless_told():
    jobs = expand(SweepSpec(world=["paper", "seabed"], seeds=1))
    assert sorted((j.world, j.rule) for j in jobs) == [("paper", "paper"), ("seabed", "validated")]
    told = expand(SweepSpec(world=["seabed"], rule=["paper"], seeds=1))
    assert [(j.world, j.rule) for j in told] == [("seabed", "paper")]
    # the paper world's jobs keep the keys they had when the rule was spelled out
    assert {j.id for j in expand(SweepSpec(seeds=2))} == {j.id for j in expand(SweepSpec(rule=["paper"], seeds=2))}


def test_a_preset_recomputed_after_its_tables_changed_keeps_only_its_own_rows(tmp_path, monkeypatch):
    """Rows of a stale job (say, tables recalibrated for a retrained detector: new job ids) are
    dropped from the committed table once the preset's own rows are in, the kept ones byte for byte."""
    from litterlab.experiments import presets
    from litterlab.experiments.sweep import keep_only

    out = tmp_path / "p.csv"
    rows = sweep(SMALL, out, workers=1, progress=False)
    before = out.read_bytes()
    first = before.decode().splitlines(keepends=True)[1]
    stale = "0123456789abcdef" + first[first.index(",") :]  # the same row under a job id no spec has
    with open(out, "a", newline="") as f:
        f.write(stale)
    assert len(read_rows(out)) == len(rows) + 1
    assert keep_only(out, [r["job"] for r in rows]) == 1
    assert out.read_bytes() == before
    assert keep_only(out, [r["job"] for r in rows]) == 0

    monkeypatch.setattr(presets, "preset_path", lambda name, world="paper": out)
    monkeypatch.setattr(presets, "preset_spec", lambda name, world="paper": SMALL)
    with open(out, "a", newline="") as f:
        f.write(stale)
    again = presets.preset_rows("alpha", workers=1, progress=False)
    assert [r["job"] for r in again] == [r["job"] for r in rows]
    assert out.read_bytes() == before


def test_a_spec_files_scene_is_read_beside_the_spec(tmp_path, small_dict, monkeypatch):
    """A spec naming "my.json" means the one next to it, from whatever folder the sweep starts."""
    (tmp_path / "specs").mkdir()
    (tmp_path / "specs" / "my.json").write_text(json.dumps(small_dict))
    spec = tmp_path / "specs" / "s.json"
    spec.write_text(json.dumps({"scene": ["my.json", "scene1"], "seeds": 1, "max_distance": 2}))
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    assert main(["sweep", "--spec", "../specs/s.json", "--out", "o.csv", "--quiet"]) == 0
    with open("o.csv") as f:
        scenes = [r["scene"] for r in csv.DictReader(f)]
    assert sorted(scenes) == sorted([str((tmp_path / "specs" / "my.json").resolve()), "scene1"])


def test_a_spec_files_episodes_are_expanded_once(monkeypatch):
    """from_dict checks every value by expanding; the CLI's --spec wants the episodes too and
    once expanded them a second time (0.1-0.5 s on the presets' specs)."""
    from litterlab.experiments import sweep as sw

    d = {"alpha": [0, 5], "scene": "scene2", "seeds": [4, 7]}
    calls = []
    real = sw.expand
    monkeypatch.setattr(sw, "expand", lambda spec: calls.append(spec) or real(spec))
    jobs = sw.expand_dict(d)
    assert len(calls) == 1
    assert jobs == real(SweepSpec.from_dict(d))
    with pytest.raises(ValueError, match="unknown sweep setting"):
        sw.expand_dict({"alfa": 3})


def test_a_job_at_the_papers_rates_keys_as_before_the_rate_axis():
    """The rate and evidence fields enter a job's key only where set, so every committed row stays
    current."""
    import hashlib

    jobs = expand(SweepSpec(planner=["active", "lawnmower"], seeds=2))
    for j in jobs:
        late = ("camera_rate", "sonar_rate", "evidence")
        old = {k: v for k, v in dataclasses.asdict(j).items() if k not in late}
        assert j.id == hashlib.sha1(json.dumps(old, sort_keys=True).encode()).hexdigest()[:16]
    at_paper = expand(SweepSpec(planner=["active", "lawnmower"], camera_rate=[15], sonar_rate=[20.0], seeds=2))
    assert [j.id for j in at_paper] == [j.id for j in jobs]
    slow = expand(SweepSpec(planner=["active", "lawnmower"], sonar_rate=[5, 20], seeds=2))
    assert len(slow) == 2 * len(jobs)
    assert {j.rates().get("sonar") for j in slow} == {5.0, None}
    # a sensor the set leaves out has no rate to sweep: one set of episodes, not one per value
    cam = expand(SweepSpec(sensors=["camera"], sonar_rate=[5, 10, 20], seeds=2))
    assert len(cam) == 2
    assert all(j.rates() == {} for j in cam)


@pytest.mark.slow
def test_a_rate_row_is_the_episode_at_that_rate(tmp_path):
    """A sweep row at ``sonar_rate=5`` holds what ``run_episode(rates={"sonar": 5})`` finds."""
    from litterlab.episode.loop import run_episode
    from litterlab.planning.factory import make_planner
    from litterlab.world.scene import Scene

    spec = SweepSpec(planner=["lawnmower"], sonar_rate=[5, 20], seeds=[1], max_distance=20.0)
    rows = {r["sonar_rate"]: r for r in sweep(spec, tmp_path / "r.csv", workers=1, progress=False)}
    assert set(rows) == {5.0, 20.0}
    for hz, row in rows.items():
        res = run_episode(
            Scene.paper("scene1"), make_planner("lawnmower"), seed=1, max_distance=20.0, rates={"sonar": hz}
        )
        want = [round(float(x), 4) if math.isfinite(x) else None for x in res.found_at]
        assert row["found_at"] == want
        assert row["false_finds"] == res.false_finds is not None
    assert rows[5.0]["found_at"] != rows[20.0]["found_at"]  # the rate reached the episode


def _table(path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize(
    "lacks", [("camera_rate", "sonar_rate", "evidence", "false_finds"), ("evidence", "false_finds"), ("false_finds",)]
)
def test_a_table_from_before_the_rate_axis_reads_back_and_grows_its_columns(tmp_path, lacks):
    """Rows written without the rate columns (or, since, without the evidence or false-finds
    column) read back at the paper's rates and evidence, their false finds not counted (None); the
    first row appended to such a table gives it the columns, every old cell kept."""
    from litterlab.experiments.sweep import COLUMNS, LATE_COLUMNS

    assert set(lacks) <= set(LATE_COLUMNS)
    out = tmp_path / "old.csv"
    job = expand(SweepSpec(seeds=1))[0]
    row = {**dataclasses.asdict(job), "job": job.id, "n_objects": 11, "n_found": 2, "distance_all_found": "nan"}
    row.update(distance=5.0, end_reason="max_distance", found_at="[1.0, null]", wall_time_s=0.5)
    old_cols = [c for c in COLUMNS if c not in lacks]
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=old_cols)
        w.writeheader()
        w.writerow({c: "" if row[c] is None else row[c] for c in old_cols})
    (before,) = _table(out)
    (back,) = read_rows(out)
    assert (back["job"], back["camera_rate"], back["sonar_rate"], back["found_at"]) == (job.id, 15.0, 20.0, [1.0, None])
    assert back["evidence"] == "frame"
    assert back["false_finds"] is None
    new = dataclasses.replace(job, sonar_rate=5.0)
    fresh = {**row, "sonar_rate": 5.0, "false_finds": 3}
    rows = sweep_jobs([job, new], out, workers=1, progress=False, job_fn=lambda j: {**fresh, "job": j.id})
    assert [r["job"] for r in rows] == [job.id, new.id]
    grown = _table(out)
    assert list(grown[0]) == list(COLUMNS)
    assert {k: grown[0][k] for k in before} == before
    assert (grown[0]["sonar_rate"], grown[1]["sonar_rate"]) == ("20.0", "5.0")
    assert grown[0]["evidence"] == "frame"
    assert (grown[0]["false_finds"], grown[1]["false_finds"]) == ("", "3")
    assert [r["false_finds"] for r in read_rows(out)] == [None, 3]


def test_cli_sweep_sweeps_evidence(tmp_path, capsys):
    """``--evidence frame,look``: two settings whose rows say which, a look row the episode's own
    (``run_episode(evidence="look")``), the paper's keyed as before the axis; a bad value is one line."""
    import litterlab as ll

    out = tmp_path / "e.csv"
    argv = ["sweep", "--planner", "lawnmower", "--evidence", "frame,look", "--seeds", "1", "--max-distance", "30"]
    assert main([*argv, "--out", str(out), "--quiet", "--workers", "1"]) == 0
    rows = {r["evidence"]: r for r in read_rows(out)}
    assert set(rows) == {"frame", "look"}
    look = ll.run_episode(ll.Scene.paper("scene1"), ll.Lawnmower(), max_distance=30, evidence="look", keep_map=False)
    assert rows["look"]["found_at"] == [None if not np.isfinite(x) else round(float(x), 4) for x in look.found_at]
    (paper,) = expand(SweepSpec(planner=["lawnmower"], seeds=1, max_distance=30))
    assert rows["frame"]["job"] == paper.id
    assert main(["sweep", "--evidence", "once", "--out", str(out)]) == 2
    assert "evidence must be one of ('frame', 'look'), got 'once'" in capsys.readouterr().err


def test_cli_sweep_sweeps_rates(tmp_path, capsys):
    out = tmp_path / "r.csv"
    argv = ["sweep", "--sonar-rate", "5,20", "--camera-rate", "15", "--seeds", "1", "--max-distance", "3"]
    assert main([*argv, "--out", str(out), "--quiet", "--workers", "1"]) == 0
    assert sorted(r["sonar_rate"] for r in read_rows(out)) == [5.0, 20.0]
    assert main(["sweep", "--sonar-rate", "7", "--out", str(out)]) == 2
    assert (
        capsys.readouterr()
        .err.strip()
        .endswith("--sonar-rate = 7 Hz must divide the 60 Hz clock (1, 2, 3, 4, 5, 6, 10, 12, 15, 20, 30, 60)")
    )


def test_a_sweep_summary_groups_its_rows_by_setting_and_names_what_varies():
    from litterlab.experiments.sensitivity import sweep_summary, sweep_summary_lines

    base = dataclasses.asdict(expand(SweepSpec(seeds=1))[0])
    nan = float("nan")

    def row(planner, hz, seed, d, n_found=11, false_finds=None, measurement="model"):
        return {
            **base,
            "planner": planner,
            "sonar_rate": hz,
            "seed": seed,
            "distance_all_found": d,
            "n_found": n_found,
            "n_objects": 11,
            "false_finds": false_finds,
            "measurement": measurement,
        }

    rows = [row("lawnmower", 5.0, s, d) for s, d in enumerate((111.0, 107.0, 58.0))]
    rows += [row("lawnmower", 20.0, s, d, n) for s, (d, n) in enumerate(((58.0, 11), (nan, 10), (nan, 9)))]
    summary = sweep_summary(rows)
    assert [e["settings"] for e in summary] == [{"sonar_rate": 5.0}, {"sonar_rate": 20.0}]  # the planner is one
    assert [(e["seeds"], e["all_found"]) for e in summary] == [(3, 3), (3, 1)]
    assert summary[0]["distance"] == (58.0, 107.0, 111.0)
    assert summary[1]["distance"] == (58.0, float("inf"), float("inf"))
    lines = sweep_summary_lines(rows)
    assert lines[0] == "sonar_rate 5: 3 seeds, 3 found all; distance to find all 107.0 m [58.0 m, 111.0 m]"
    assert lines[1].startswith(
        "sonar_rate 20: 3 seeds, 1 found all; distance to find all never [58.0 m, never]; found 10"
    )
    assert summary[0]["false_finds"] is None  # rows from before the column count none
    # false finds are summarised where counted, and printed where the frames were rendered
    counted = [row("lawnmower", 5.0, s, 58.0, false_finds=k) for s, k in enumerate((0, 3, 1))]
    assert sweep_summary(counted)[0]["false_finds"] == (0.0, 1.0, 3.0)
    assert "false finds" not in sweep_summary_lines(counted)[0]  # model mode's are the tables' draws
    piped = [{**r, "measurement": "pipeline"} for r in counted]
    assert sweep_summary_lines(piped)[0].endswith("; false finds 1 [0, 3]")


def test_cli_sweep_summary_reads_a_finished_table_without_running_it(tmp_path, capsys):
    out = tmp_path / "s.csv"
    argv = ["sweep", "--alpha", "5", "--sonar-rate", "5,20", "--seeds", "2", "--max-distance", "3", "--out", str(out)]
    assert main([*argv, "--quiet", "--workers", "1"]) == 0
    capsys.readouterr()
    table = out.read_bytes()
    assert main([*argv, "--quiet", "--summary"]) == 0
    assert out.read_bytes() == table  # nothing reran: a rerun episode would append its row
    said = capsys.readouterr().out.splitlines()
    assert said[0] == f"4 episodes in {out} (0 found every object)"
    assert [s.split(":")[0] for s in said[1:]] == ["sonar_rate 5", "sonar_rate 20"]
