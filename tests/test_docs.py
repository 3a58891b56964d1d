"""docs/design.md's equation table names lines that still hold the named functions."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROW = re.compile(r"^\| (?P<eq>[^|]+) \| (?P<what>[^|]+) \| `(?P<path>[\w/.]+):(?P<line>\d+)` \| `(?P<name>[\w.]+)` \|$")


def _rows() -> list[dict]:
    text = (ROOT / "docs" / "design.md").read_text()
    section = text[text.index("## Equations in the code") :]
    section = section[: section.index("\n## ", 4)]
    return [m.groupdict() for line in section.splitlines() if (m := ROW.match(line))]


def test_the_equation_table_names_the_lines_that_compute_each_equation():
    rows = _rows()
    eqs = {r["eq"].strip() for r in rows}
    assert {"(1)", "(2)", "(3)", "(4)", "(6)", "found", "rule"} <= eqs
    wrong = []
    for r in rows:
        lines = (ROOT / r["path"]).read_text().splitlines()
        k = int(r["line"])
        held = lines[k - 1] if k <= len(lines) else ""
        name = r["name"].rsplit(".", 1)[-1]
        if not re.match(rf"\s*(def|class) {name}\b", held):
            wrong.append(f"{r['path']}:{k} should hold {r['name']}, holds {held.strip()!r}")
        if "." in r["name"]:  # a method: its class is defined above it in the same file
            cls = r["name"].split(".")[0]
            assert any(re.match(rf"class {cls}\b", ln) for ln in lines[: k - 1]), r["name"]
    assert not wrong, "docs/design.md's equation table is stale:\n" + "\n".join(wrong)


def test_the_readmes_python_examples_run_in_order():
    """Every ```python block of the README, run top to bottom in one namespace as a reader pastes
    them: the names they use are the package's, and the values they promise are there."""
    import pytest

    pytest.importorskip("torch")
    pytest.importorskip("open3d")
    import numpy as np

    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)
    assert len(blocks) >= 3
    ns: dict = {}
    for block in blocks:
        exec(compile(block, "README.md", "exec"), ns)
    assert ns["res"].planner["utility"] == "paper"  # the first example is eq. (6) as written
    assert ns["res"].found_at.shape == (11,)
    assert np.isfinite(ns["res"].found_at).all()
    assert ns["f"].image.shape == (200, 96)
