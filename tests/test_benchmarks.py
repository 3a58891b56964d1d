"""The benchmarks' README tables are the committed runs (``benchmarks/results.json``,
``benchmarks/pipeline_episodes.json``), written by the scripts that measure them."""

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_the_readme_benchmark_table_is_the_committed_run(load_script):
    run, readme = load_script("run", "benchmarks"), load_script("_readme", "benchmarks")
    report = json.loads((ROOT / "benchmarks" / "results.json").read_text())
    assert readme.table_rows(run.TABLE_START, run.TABLE_END) == run.markdown_table(report).splitlines()


def test_every_benchmark_target_has_a_label_and_a_row(load_script):
    run = load_script("run", "benchmarks")
    assert set(run.LABELS) == set(run.TARGETS)
    report = json.loads((ROOT / "benchmarks" / "results.json").read_text())
    assert all("target" in report["results"][k] for k in run.TARGETS)


def test_the_benchmark_table_marks_what_a_run_missed(load_script):
    run = load_script("run", "benchmarks")
    report = {"results": {k: {"value": t, "target": t, "op": op, "meets": True} for k, (t, op) in run.TARGETS.items()}}
    report["results"]["camera_frame_ms"].update(value=12.5, meets=False)
    rows = run.markdown_table(report).splitlines()[2:]
    assert len(rows) == len(run.TARGETS)
    missed = [r for r in rows if r.endswith("| **no** |")]
    assert missed == ["| camera frame, rendered | 12.5 ms | ≤ 10 ms | **no** |"]


def test_the_readme_pipeline_table_is_the_committed_run(load_script):
    pipe, readme = load_script("pipeline_episodes", "benchmarks"), load_script("_readme", "benchmarks")
    out = json.loads((ROOT / "benchmarks" / "pipeline_episodes.json").read_text())
    assert readme.table_rows(pipe.TABLE_START, pipe.TABLE_END) == pipe.markdown_table(out).splitlines()
