"""The benchmarks' README tables are the committed runs (``benchmarks/results.json``,
``benchmarks/pipeline_episodes.json``), written by the scripts that measure them."""

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _script(name: str):
    spec = importlib.util.spec_from_file_location(f"bench_{name}", ROOT / "benchmarks" / f"{name}.py")
    assert spec is not None
    assert spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _readme_block(start: str, end: str) -> list[str]:
    text = (ROOT / "README.md").read_text()
    block = text[text.index(start) + len(start) : text.index(end)]
    return [line for line in block.splitlines() if line.startswith("|")]


def test_the_readme_benchmark_table_is_the_committed_run():
    run = _script("run")
    report = json.loads((ROOT / "benchmarks" / "results.json").read_text())
    assert _readme_block(run.TABLE_START, run.TABLE_END) == run.markdown_table(report).splitlines()


def test_every_benchmark_target_has_a_label_and_a_row():
    run = _script("run")
    assert set(run.LABELS) == set(run.TARGETS)
    report = json.loads((ROOT / "benchmarks" / "results.json").read_text())
    assert all("target" in report["results"][k] for k in run.TARGETS)


def test_the_benchmark_table_marks_what_a_run_missed():
    run = _script("run")
    report = {"results": {k: {"value": t, "target": t, "op": op, "meets": True} for k, (t, op) in run.TARGETS.items()}}
    report["results"]["camera_frame_ms"].update(value=12.5, meets=False)
    rows = run.markdown_table(report).splitlines()[2:]
    assert len(rows) == len(run.TARGETS)
    missed = [r for r in rows if r.endswith("| **no** |")]
    assert missed == ["| camera frame, rendered | 12.5 ms | ≤ 10 ms | **no** |"]


def test_the_readme_pipeline_table_is_the_committed_run():
    pipe = _script("pipeline_episodes")
    out = json.loads((ROOT / "benchmarks" / "pipeline_episodes.json").read_text())
    assert _readme_block(pipe.TABLE_START, pipe.TABLE_END) == pipe.markdown_table(out).splitlines()
