import json
import subprocess
import sys
from pathlib import Path

import pytest

EXE = str(Path(sys.executable).with_name("litterlab"))


def run(*args, timeout=120):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


def test_episode_json(tmp_path, small_dict):
    p = tmp_path / "s.json"
    p.write_text(json.dumps(small_dict))
    out = run("episode", "--scene", str(p), "--planner", "active", "--sensors", "camera,sonar", "--seed", "0", "--json")
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["n_objects"] == 2
    assert len(r["found_at"]) == 2
    assert set(r) >= {"found_at", "n_found", "n_objects", "distance_all_found", "distance"}
    human = run("episode", "--scene", str(p), "--planner", "lawnmower", "--max-distance", "5")
    assert human.returncode == 0
    assert "lawnmower" in human.stdout
    assert "model mode" in human.stdout  # the mode decides what a false find means (README)
    # the line names the planner as --planner takes it: eq. (6) as written is not the default active
    for given, named in (((), "active-paper on"), (("--planner", "active"), "active on")):
        line = run("episode", "--scene", str(p), *given, "--max-distance", "3").stdout
        assert line.startswith(named), line


def test_episode_samples_a_sensor_at_another_rate(small_dict, tmp_path):
    """``--rates sonar=5``: a quarter of the sonar's samples over the same leg, in the JSON and in
    the line."""
    p = tmp_path / "s.json"
    p.write_text(json.dumps({**small_dict, "objects": []}))
    base = ("episode", "--scene", str(p), "--planner", "lawnmower", "--max-distance", "10")
    paper, slow = (json.loads(run(*base, *extra, "--json").stdout) for extra in ((), ("--rates", "sonar=5")))
    assert "rates_hz" not in paper
    assert slow["rates_hz"] == {"camera": 15.0, "sonar": 5.0}
    assert slow["n_samples"]["sonar"] == pytest.approx(paper["n_samples"]["sonar"] / 4, abs=1)
    assert slow["n_samples"]["camera"] == paper["n_samples"]["camera"]
    assert "(paper world, model mode, sonar at 5 Hz)" in run(*base, "--rates", "sonar=5").stdout


def test_a_model_modes_false_finds_say_where_they_come_from():
    """Persistent model mode's start turn on scene 1 leaves false finds (80 at 5 m, seed 0) that
    the pipeline would not: the line says they are the tables' draws."""
    out = run("episode", "--measurement", "model-persistent", "--max-distance", "5")
    assert out.returncode == 0, out.stderr
    assert "(paper world, model-persistent mode)" in out.stdout
    assert "false finds (model modes draw each floor voxel's false alarms from the tables; README)" in out.stdout


@pytest.mark.parametrize(
    "args",
    [
        ["--alpha", "-1"],
        ["--bounds", "0.9,0.5"],
        ["--bounds", "x"],
        ["--bounds", "0.1,nan"],
        ["--scene", "nope.json"],
        ["--sensors", "camera,lidar"],
        ["--planner", "spiral"],
        ["--measurement", "sim"],
        ["--spacing", "0"],
        ["--seed", "-3"],
        ["--n-yaw", "0"],
        ["--max-distance", "inf"],
        ["--scene", "random:x"],
        ["--utility", "best"],
        ["--scene", "scene3"],  # a typo is not a missing file: the line lists what --scene takes
        ["--scene", "survey:3"],
        ["--alpha", "7", "--planner", "lawnmower"],  # the active planner's option, named as typed
        ["--rates", "sonar=7"],  # off the 60 Hz clock
        ["--rates", "sonar"],
        ["--rates", "sonr=5"],
        ["--rates", "sonar=5", "--sensors", "camera"],
    ],
)
def test_bad_input_exits_2_without_traceback(args):
    out = run("episode", *args, "--json")
    assert out.returncode == 2, out
    text = out.stdout + out.stderr
    assert "Traceback" not in text
    assert len(out.stderr.strip().splitlines()) == 1
    assert out.stderr.startswith("litterlab: error:")
    assert args[0] in out.stderr  # the option as typed, not the library's parameter (max_distance)


@pytest.mark.parametrize(
    ("command", "args", "option"),
    [
        (["dataset", "--sensor", "camera", "--split", "val"], ["--n", "0"], "--n"),
        (["dataset", "--sensor", "camera", "--split", "val"], ["--n", "1", "--seed", "-1"], "--seed"),
        (["sweep", "--seeds", "1"], ["--workers", "0"], "--workers"),
        (["sweep", "--seeds", "1"], ["--max-distance", "-1"], "--max-distance"),
        (["compare", "--seeds", "1"], ["--max-distance", "-1"], "--max-distance"),
        (["train", "--sensor", "camera"], ["--epochs", "0"], "--epochs"),
        (["train", "--sensor", "camera"], ["--n-val", "0"], "--n-val"),  # 0 once read as 'not given'
        (["train", "--sensor", "camera"], ["--n-train", "100001"], "--n-train"),
    ],
)
def test_a_value_the_library_refuses_names_the_option_and_runs_nothing(tmp_path, command, args, option):
    """The range is the library's (written once); the line names the option, and it comes before
    any frame or episode: no progress bar, no output file."""
    out_name = {"compare": None, "train": "o.pt", "dataset": "o.npz"}.get(command[0], "o")
    writes = [] if out_name is None else ["--out", str(tmp_path / out_name), "--quiet"]
    out = run(*command, *args, *writes)
    assert out.returncode == 2, out
    assert out.stderr.startswith(f"litterlab: error: {option} must be in"), out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("args", [["--workers", "2"], ["--dask", "local"]])
def test_figures_refuses_a_recompute_option_without_recompute(tmp_path, args):
    """Drawing from the caches runs no episode: a worker count there was once taken silently."""
    out = run("figures", "--only", "cam_heatmap", "--out", str(tmp_path), *args)
    assert out.returncode == 2, out
    assert out.stderr.strip() == f"litterlab: error: {args[0]} runs a recompute: give --recompute too"
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("command", "out", "said"),
    [
        (["dataset", "--split", "val", "--n", "2"], "ds.txt", "a dataset is an .npz file"),
        (["dataset", "--split", "val", "--n", "2"], "afile/ds.npz", "is a file, not"),
        (["train", "--n-train", "2", "--epochs", "1"], "afile/w.pt", "is a file, not"),  # once after training
    ],
)
def test_a_slow_command_checks_its_out_before_it_starts(tmp_path, command, out, said):
    (tmp_path / "afile").write_text("")
    r = run(*command, "--sensor", "camera", "--out", str(tmp_path / out))
    assert r.returncode == 2, r
    assert said in r.stderr
    assert "/s" not in r.stderr  # no progress bar: nothing was rendered or trained
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_bad_scene_file_exits_2(tmp_path):
    p = tmp_path / "s.json"
    p.write_text('{"bounds": [[5, 38], [0, 24]], "objects": [{"class": "tyre", "center": [9, 9]}]}')
    out = run("episode", "--scene", str(p))
    assert out.returncode == 2
    assert "class" in out.stderr
    assert "Traceback" not in out.stderr


def test_model_mode_imports_neither_torch_nor_open3d():
    code = (
        "import sys, io, contextlib; from litterlab.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()): main(['episode', '--max-distance', '3', '--json'])\n"
        "bad = [m for m in ('torch', 'open3d', 'matplotlib') if m in sys.modules]\n"
        "assert not bad, bad"
    )
    _in_a_fresh_python(code)


def _in_a_fresh_python(code: str) -> None:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr


@pytest.mark.slow
def test_compare_small():
    out = run("compare", "--scenes", "scene1", "--seeds", "1", "--json")
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert {s["strategy"] for s in r["summary"]} == {"active-paper", "active-informative", "lawnmower"}
    ratios = {x["strategy"]: x["ratio"] for x in r["ratios"]}
    # model mode, the shipped tables: both active planners find all 11 before the lawnmower
    assert ratios["active-informative"] < 1
    assert all(x <= 1 for x in ratios.values())
    human = run("compare", "--scenes", "scene1", "--seeds", "1", "--strategies", "lawnmower", "--max-distance", "3")
    assert human.returncode == 0, human.stderr
    assert human.stdout.startswith("paper world, model mode"), human.stdout  # what the numbers are
    assert "false finds [IQR]" in human.stdout.splitlines()[1]
    assert human.stdout.splitlines()[2].split()[2:5] == ["never", "never-never", "0/1"]  # 3 m finds not all
    assert all(s["false_finds"]["median"] >= 0 for s in r["summary"])
    # a ratio of medians where one is never says so: 1 by the convention reads as a tie
    base = ("compare", "--scenes", "scene1", "--seeds", "1", "--strategies", "lawnmower,active-paper")
    assert "active-paper         neither finds all" in run(*base, "--max-distance", "3").stdout
    assert "0.00 (only the lawnmower never finds all)" in run(*base, "--max-distance", "30").stdout


def test_compare_runs_each_world_under_its_own_rule_unless_told():
    """``compare --world seabed`` once ran the seabed under the paper's rule, at which its sonar
    keeps nothing; it now follows the world's own (validated), as ``episode`` and ``sweep`` do,
    and ``--rule`` and ``--measurement`` set them, named in the header."""
    import litterlab as ll
    from litterlab.experiments import compare

    scene = ll.Scene.paper("scene1")
    kw = {"seeds": [0], "progress": False, "max_distance": 6.0, "world": "seabed"}

    def outcome(rows):
        return [(r.n_found, r.distance, r.end_reason) for r in rows]

    own = compare([scene], ["active-paper"], **kw)
    assert outcome(own) == outcome(compare([scene], ["active-paper"], rule="validated", **kw))
    assert own[0].n_found == 11  # the seabed sonar under its validated threshold
    assert compare([scene], ["active-paper"], rule="paper", **kw)[0].n_found < 11
    base = ("compare", "--scenes", "scene1", "--seeds", "1", "--strategies", "lawnmower", "--max-distance", "1")
    head = run(*base, "--world", "seabed").stdout.splitlines()[0]
    assert head.startswith("seabed world, model mode"), head
    assert "rule validated" in head
    head = run(*base, "--rule", "litter", "--measurement", "model-persistent").stdout.splitlines()[0]
    assert head.startswith("paper world, persistent model mode"), head
    assert "rule litter" in head


def test_episode_on_a_survey_scene_with_a_progress_bar():
    out = run("episode", "--scene", "survey:4", "--max-distance", "4", "--progress", "--json")
    assert out.returncode == 0, out.stderr[-300:]
    assert json.loads(out.stdout)["distance"] == pytest.approx(4.0)
    assert "m/s" in out.stderr or "4.0/4.0" in out.stderr  # tqdm's bar, on stderr


class _Stop(Exception):
    pass


@pytest.mark.parametrize(
    ("args", "bar"),
    [
        ([], False),  # model mode: about a second
        (["--measurement", "pipeline"], True),  # tens of seconds: a bar unless told not to
        (["--measurement", "pipeline", "--quiet"], False),
        (["--measurement", "pipeline", "--json"], False),  # as compare --json
        (["--progress", "--json"], True),
    ],
)
def test_episode_shows_a_bar_where_it_is_slow(monkeypatch, args, bar):
    from litterlab.cli import main
    from litterlab.episode import loop

    seen = {}

    def record(*a, **kw):
        seen.update(kw)
        raise _Stop

    monkeypatch.setattr(loop, "run_episode", record)
    with pytest.raises(_Stop):
        main(["episode", *args])
    assert seen["progress"] is bar


def test_the_bar_follows_the_flight_and_ends_full(small, capsys):
    import litterlab as ll

    res = ll.run_episode(small, ll.ActivePlanner(), seed=0, progress=True)
    assert res.end_reason == "all_found"
    err = capsys.readouterr().err.replace("\r", "\n")
    shown = {line.split("|")[-1].split("[")[0].strip() for line in err.splitlines() if "|" in line}
    flown = f"{round(res.distance, 1)}/{round(res.distance, 1)}"
    assert flown in shown, shown  # full at the distance flown, not at the 150 m cap
    assert len(shown) >= 3, shown  # and between, not only at the start and at legs' ends


def test_help_imports_nothing_heavy():
    code = (
        "import sys, io, contextlib\nfrom litterlab.cli import main\n"
        "try:\n    with contextlib.redirect_stdout(io.StringIO()): main(['--help'])\nexcept SystemExit:\n    pass\n"
        "bad = [m for m in ('torch', 'open3d', 'matplotlib', 'dask', 'scipy', 'onnxruntime') if m in sys.modules]\n"
        "assert not bad, bad"
    )
    _in_a_fresh_python(code)


def test_every_subcommands_choices_come_from_the_packages_constants():
    from litterlab.cli import parser
    from litterlab.detect.rules import RULES
    from litterlab.episode.loop import MAX_DISTANCE
    from litterlab.episode.measurement import MEASUREMENTS
    from litterlab.planning.active import TRAVEL, UTILITIES
    from litterlab.record.reader import SOURCES
    from litterlab.sim.datasets import SPLITS
    from litterlab.world.sensors import SENSORS

    subs = next(a for a in parser()._actions if a.dest == "command").choices
    want = {
        ("episode", "rule"): RULES,
        ("episode", "measurement"): MEASUREMENTS,
        ("episode", "utility"): UTILITIES,
        ("episode", "travel"): TRAVEL,
        ("map", "source"): SOURCES,
        ("dataset", "sensor"): tuple(SENSORS),
        ("dataset", "split"): tuple(SPLITS),
        ("train", "sensor"): tuple(SENSORS),
        ("calibrate", "sensor"): tuple(SENSORS),
    }
    for (cmd, dest), choices in want.items():
        action = next(a for a in subs[cmd]._actions if a.dest == dest)
        assert tuple(action.choices) == tuple(choices), (cmd, dest)
    for cmd in ("episode", "compare", "sweep"):  # one cap for episodes, sweeps and comparisons
        action = next(a for a in subs[cmd]._actions if a.dest == "max_distance")
        assert action.default == MAX_DISTANCE, cmd


def test_an_option_alone_overrides_the_worlds_planner_and_a_named_clash_is_refused():
    """``--utility gain`` without ``--planner`` runs the world's planner (active-paper) with the
    gain utility, where it once clashed with the default's ``paper`` part; a clash the user names
    (``--planner active-paper --utility gain``) stays an error."""
    from litterlab.cli import parser
    from litterlab.cli.episode import planner

    def built(*argv):
        return planner(parser().parse_args(["episode", *argv])).describe()

    assert built()["utility"] == "paper"
    assert built("--utility", "gain")["utility"] == "gain"
    assert built("--travel", "exp", "--horizon", "2")["utility"] == "paper"
    assert built("--planner", "active")["utility"] == "informative"
    with pytest.raises(ValueError, match="already sets"):
        built("--planner", "active-paper", "--utility", "gain")


def test_every_option_of_every_subcommand_says_what_it_does():
    import argparse

    from litterlab.cli import parser

    subs = next(a for a in parser()._actions if a.dest == "command").choices
    silent = [
        (cmd, a.option_strings[0])
        for cmd, p in subs.items()
        for a in p._actions
        if not isinstance(a, argparse._HelpAction) and not (a.help or "").strip()
    ]
    assert not silent
    assert len(subs) == 9
    helps = {a.dest: a.help for a in next(a for a in parser()._actions if a.dest == "command")._choices_actions}
    for cmd, p in subs.items():  # ``litterlab CMD --help`` opens with the line ``litterlab --help`` gives it
        assert p.description.lower().startswith(helps[cmd].lower()), cmd  # then, for calibrate, where it writes


def test_map_checks_what_it_will_write_before_it_reads_the_recording(tmp_path):
    """The output's kind and the threshold are checked first: the recording named is not even
    looked for (replaying one takes seconds)."""
    missing = str(tmp_path / "none.mcap")
    out = run("map", "--from", missing, "--out", str(tmp_path / "m.txt"))
    assert out.returncode == 2
    assert out.stderr.startswith("litterlab: error: OctoMap files end in .ot"), out.stderr
    out = run("map", "--from", missing, "--found-threshold", "1.5")
    assert out.returncode == 2
    assert "--found-threshold: must be in (0, 1), got 1.5" in out.stderr, out.stderr


def test_an_output_folder_that_cannot_be_made_is_one_line(tmp_path):
    """A folder under a file cannot be made, even by root: one line naming the file, exit 2."""
    (tmp_path / "a_file").write_text("")
    where = tmp_path / "a_file" / "figs"
    out = run("figures", "--world", "paper", "--only", "cam_heatmap", "--out", str(where), timeout=300)
    assert out.returncode == 2, out.stderr[-300:]
    expected = f"litterlab: error: cannot write {where / '{}'}: {tmp_path / 'a_file'} is a file, not a folder"
    assert out.stderr.strip() == expected.format("cam_heatmap.png")
    out = run("sweep", "--seeds", "1", "--out", str(where / "s.csv"), "--quiet")  # before any episode
    assert out.returncode == 2, out.stderr[-300:]
    assert out.stderr.strip() == expected.format("s.csv")


def _strict_json(text: str):
    """JSON as a strict reader (jq, JavaScript) takes it: no NaN or Infinity."""

    def refuse(constant: str):
        raise AssertionError(f"{constant} is not JSON")

    return json.loads(text, parse_constant=refuse)


def test_json_output_is_strict_json_even_when_nothing_is_found():
    """A search that never finishes has an infinite median: null in the JSON, never Infinity."""
    one = ["--scenes", "scene1", "--strategies", "lawnmower", "--seeds", "1", "--max-distance", "1"]
    out = run("compare", *one, "--json")
    assert out.returncode == 0, out.stderr[-300:]
    (row,) = _strict_json(out.stdout)["summary"]
    assert row["all_found"] == 0
    assert row["median"] is None
    out = run("episode", "--max-distance", "1", "--json")
    assert _strict_json(out.stdout)["distance_all_found"] is None


def test_version_from_the_script_and_from_python_m():
    from litterlab import __version__

    for cmd in ([EXE], [sys.executable, "-m", "litterlab"]):
        out = subprocess.run([*cmd, "--version"], capture_output=True, text=True, timeout=60)
        assert out.returncode == 0, out.stderr
        assert out.stdout.strip() == f"litterlab {__version__}"


@pytest.mark.parametrize(
    ("args", "said"),
    [
        (["--val-frames", "0"], "--val-frames must be in [1, 100000], got 0"),
        (["--seeds", "0,-1"], "--seeds must be in"),
        (["--weights", "mine.pt"], "--weights is a what-if detector: give out"),
        (["--weights", "mine.pt", "--out", "t", "--from-sweep"], "--from-sweep rebins the shipped"),
        (["--weights", "/nonexistent/mine.pt", "--out", "t"], "no trained sonar detector at /nonexistent/mine.pt"),
    ],
)
def test_calibrate_refuses_bad_values_before_any_frame(args, said):
    out = run("calibrate", "--sensor", "sonar", *args)
    assert out.returncode == 2
    assert out.stderr.startswith(f"litterlab: error: {said}"), out.stderr


@pytest.mark.parametrize(
    ("args", "said"),
    [
        (["--weights", "sonar=x.pt"], "--weights runs in pipeline mode only"),
        (["--weights", "sonar=x.pt", "--measurement", "pipeline", "--sensors", "camera"], "--weights names sonar"),
        (["--weights", "sonar"], "argument --weights: must be SENSOR=PATH.pt pairs"),
        (["--weights", "sonar=/nonexistent/x.pt", "--measurement", "pipeline"], "no trained sonar detector at /nonex"),
        (["--tables", "/nonexistent"], "--tables folder not found: /nonexistent"),
    ],
)
@pytest.mark.parametrize("command", ["episode", "compare"])
def test_episode_and_compare_refuse_a_bad_what_if_before_any_sample(command, args, said):
    if command == "compare":
        args = ["--scenes", "scene1", "--seeds", "1", *args]
    out = run(command, *args)
    assert out.returncode == 2
    assert out.stderr.startswith(f"litterlab: error: {said}"), out.stderr


def test_compare_samples_a_sensor_at_another_rate_as_episode_does():
    """``compare --rates sonar=5`` runs each episode as ``episode --rates sonar=5`` does (the same
    distance, seed 0), names the rate in its header and JSON, and refuses a rate that does not
    divide the clock in one line."""
    common = ["--planner", "lawnmower", "--max-distance", "60", "--json"]
    one = json.loads(run("episode", *common, "--rates", "sonar=5").stdout)
    paper = json.loads(run("episode", *common).stdout)
    assert one["distance"] != paper["distance"]  # the rate changes the search
    args = ["compare", "--scenes", "scene1", "--strategies", "lawnmower", "--seeds", "1", "--max-distance", "60"]
    out = run(*args, "--rates", "sonar=5", "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["rates_hz"] == {"sonar": 5.0}
    assert d["summary"][0]["median"] == pytest.approx(one["distance_all_found"], abs=0.005)  # episode rounds to cm
    assert "sonar at 5 Hz" in run(*args, "--rates", "sonar=5", "--quiet").stdout
    out = run(*args, "--rates", "sonar=7")
    assert out.returncode == 2
    assert out.stderr.startswith("litterlab: error: --rates['sonar'] = 7 Hz must divide the 60 Hz clock"), out.stderr


def test_episode_and_compare_count_looks_from_the_command_line():
    """``--evidence look`` (beyond the paper: one look per voxel and table cell): in the episode's
    and compare's JSON and header, the same search in both, and a bad value is argparse's line."""
    common = ["--planner", "lawnmower", "--max-distance", "40", "--json"]
    one = json.loads(run("episode", *common, "--evidence", "look").stdout)
    assert one["evidence"] == "look"
    assert "evidence" not in json.loads(run("episode", *common).stdout)
    args = ["compare", "--scenes", "scene1", "--strategies", "lawnmower", "--seeds", "1", "--max-distance", "40"]
    d = json.loads(run(*args, "--evidence", "look", "--json").stdout)
    assert d["evidence"] == "look"
    assert d["summary"][0]["all_found"] == int(one["distance_all_found"] is not None)
    assert ", one look per cell," in run(*args, "--evidence", "look", "--quiet").stdout
    out = run(*args, "--evidence", "once")
    assert out.returncode == 2
    assert "argument --evidence: invalid choice: 'once'" in out.stderr


def test_a_detector_at_another_t_runs_on_its_tables_rebinned_at_that_t():
    """``--temperatures sonar=T`` (episode and compare alike) takes the sonar's tables rebinned at
    T from its sweep record and names them: at the world's own T that is the shipped episode, at
    another T another one; a T the sweep did not record, or a sensor the run does not use, is one
    line."""
    import litterlab as ll
    from litterlab.mapping.calibrate import sweep_path

    own = float(ll.worlds.get("paper").temperature["sonar"])
    common = ["--planner", "lawnmower", "--max-distance", "40", "--json"]
    shipped = json.loads(run("episode", *common).stdout)
    at_own = json.loads(run("episode", *common, "--temperatures", f"sonar={own:g}").stdout)
    assert at_own["found_at"] == shipped["found_at"]
    assert at_own["tables"] == {"sonar": f"{sweep_path('sonar', 'paper')} at T = {own:g}"}
    assert at_own["temperatures"] == {"sonar": own}
    hot = json.loads(run("episode", *common, "--temperatures", "sonar=24").stdout)
    assert hot["found_at"] != shipped["found_at"]
    args = ["compare", "--scenes", "scene1", "--strategies", "lawnmower", "--seeds", "1", "--max-distance", "40"]
    d = json.loads(run(*args, "--temperatures", "sonar=24", "--json").stdout)
    assert d["temperatures"] == {"sonar": 24.0}
    assert d["summary"][0]["all_found"] == int(hot["distance_all_found"] is not None)
    for bad, said in [
        ("sonar=1.7", "--temperatures sonar=1.7: temperature 1.7 under rule 'paper' was not recorded"),
        ("camera=1", None),
    ]:
        out = run("episode", "--temperatures", bad, "--sensors", "sonar")
        assert out.returncode == 2
        said = said or "--temperatures names camera, which this run does not use"
        assert out.stderr.startswith(f"litterlab: error: {said}"), out.stderr


def test_a_what_if_network_on_tables_not_calibrated_from_it_is_noted(tmp_path):
    """``--weights`` on another network's tables runs (a what-if too) but says so: tables
    without a what-if in ``meta`` are the shipped network's; the same file, or the same bytes
    elsewhere, is no mismatch; a missing file or an unused sensor is left to the run's refusal."""
    import litterlab as ll
    from litterlab.cli._common import mismatch_notes

    a, b, c = tmp_path / "a.pt", tmp_path / "b.pt", tmp_path / "c.pt"
    a.write_bytes(b"one network")
    b.write_bytes(b"one network")
    c.write_bytes(b"another network")
    model = ll.SensorModel.analytic("sonar")
    model.meta["weights"] = str(a)
    assert mismatch_notes({"sonar": str(a)}, {"sonar": model}, "sonar") == []
    assert mismatch_notes({"sonar": str(b)}, {"sonar": model}, "camera,sonar") == []
    assert mismatch_notes({"sonar": str(c)}, {"sonar": model}, "sonar") == [
        f"the sonar tables given were calibrated from {a}, not {c}"
    ]
    del model.meta["weights"]
    assert mismatch_notes({"sonar": str(a)}, {"sonar": model}, "sonar") == [
        f"the sonar tables given were calibrated from the shipped network, not {a}"
    ]
    (note,) = mismatch_notes({"sonar": str(a)}, None, "sonar")
    assert note.startswith(f"the map weighs the sonar detector {a} by the world's sonar tables")
    assert mismatch_notes({"sonar": str(tmp_path / "missing.pt")}, None, "sonar") == []
    assert mismatch_notes({"sonar": str(a)}, None, "camera") == []


def test_episode_and_compare_run_on_a_tables_folder_and_say_so(tmp_path):
    """``--tables DIR`` takes each sensor's tables from DIR where it holds them (here hand-set
    sonar tables that see nothing: the sonar-alone lawnmower then finds nothing) and the JSON
    names the file, as compare's does."""
    import litterlab as ll

    blind = ll.SensorModel.analytic("sonar")
    flat = blind.tp_table * 0 + 0.3
    blind = ll.SensorModel("sonar", blind.range_edges, blind.bearing_edges, flat, flat, meta={"world": "paper"})
    blind.save(tmp_path / "sonar_paper.npz")
    common = ["--sensors", "sonar", "--max-distance", "20", "--json"]
    out = run("episode", "--planner", "lawnmower", "--tables", str(tmp_path), *common)
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["tables"] == {"sonar": str(tmp_path / "sonar_paper.npz")}
    assert d["n_found"] == 0  # t = f: no look tells the map anything
    shipped = json.loads(run("episode", "--planner", "lawnmower", *common).stdout)
    assert "tables" not in shipped
    assert shipped["n_found"] > 0
    args = ["compare", "--scenes", "scene1", "--strategies", "lawnmower", "--seeds", "1", "--tables", str(tmp_path)]
    out = run(*args, *common)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["tables"] == {"sonar": str(tmp_path / "sonar_paper.npz")}
    (tmp_path / "sonar_paper.npz").rename(tmp_path / "camera_paper.npz")
    out = run("episode", "--tables", str(tmp_path), "--sensors", "camera")
    assert out.returncode == 2
    assert "camera_paper.npz holds the sonar's tables" in out.stderr, out.stderr


def test_a_scene_files_own_field_is_not_blamed_on_the_option_of_that_name(tmp_path, small_dict):
    """A scene file's bad ``bounds`` once read '--bounds must span ...' (episode has --bounds, the
    exploitation interval): the line names the file, and only an option the user set is named."""
    bad = tmp_path / "s.json"
    bad.write_text(json.dumps({**small_dict, "bounds": [[38, 5], [0, 24]]}))
    for extra in ([], ["--bounds", "0.6,0.9"]):
        out = run("episode", "--scene", str(bad), *extra)
        assert out.returncode == 2
        assert out.stderr.startswith(f"litterlab: error: {bad}: bounds must span"), out.stderr


def test_a_scene_typo_says_what_scene_takes():
    out = run("episode", "--scene", "scene3")
    assert out.returncode == 2
    from litterlab.world import SCENE_SPECS

    assert f"--scene must be {SCENE_SPECS}, got 'scene3'" in out.stderr
    assert SCENE_SPECS == "scene1, scene2, random:N, random-SEED, survey:AREA[:SEED] or a scene JSON file"
    assert "file not found: nope.json" in run("episode", "--scene", "nope.json").stderr  # a file, missing


def test_episode_and_compare_headers_name_their_what_ifs_in_one_order():
    from litterlab.cli._common import what_if_phrases

    said = what_if_phrases({"sonar": "mine/"}, {"sonar": "mine.pt"}, {"sonar": 5.0, "camera": 3})
    assert said == ", sonar tables mine/, sonar detector mine.pt, sonar at 5 Hz, camera at 3 Hz"
    assert what_if_phrases({}, None, None) == ""
