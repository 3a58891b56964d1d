"""Build the committed notebooks from their paired sources and execute them.

    python scripts/make_notebook.py notebooks/src/00_quickstart.py [...]
    python scripts/make_notebook.py --prose notebooks/src/05_active_vs_lawnmower.py [...]

Sources are jupytext "percent" scripts (cells separated by ``# %%``, markdown cells by
``# %% [markdown]``, magics commented out as ``# %magic``), so they diff and lint as code. Each
is converted with jupytext, executed top to bottom in a fresh kernel, stripped of execution
timing and widget state, given stable cell ids, and written to ``notebooks/NAME.ipynb``.

``--prose`` takes only the markdown cells from the source into the committed notebook and keeps
its executed code cells and their outputs: for wording that follows what a run printed. It
refuses (exit 1) when any code cell differs from the source's, which would need a run.
"""

import hashlib
import sys
import time
from pathlib import Path

import jupytext
import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parent.parent


def build(src: Path) -> Path:
    nb = jupytext.read(src)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.metadata.pop("jupytext", None)
    t = time.perf_counter()
    NotebookClient(
        nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "notebooks")}}
    ).execute()
    nb.metadata.pop("widgets", None)  # stale widget state breaks rendering on GitHub and nbviewer
    for k, cell in enumerate(nb.cells):
        cell.metadata.pop("execution", None)
        # Stable cell ids (nbformat makes random ones): a rebuild changes only what changed.
        cell.id = hashlib.sha1(f"{src.stem}:{k}".encode()).hexdigest()[:8]
    out = ROOT / "notebooks" / f"{src.stem}.ipynb"
    nbformat.write(nb, out)
    print(f"{out.relative_to(ROOT)}: executed in {time.perf_counter() - t:.1f} s, {out.stat().st_size / 1024:.0f} KiB")
    return out


def prose(src: Path) -> Path:
    new = jupytext.read(src)
    out = ROOT / "notebooks" / f"{src.stem}.ipynb"
    old = nbformat.read(out, as_version=4)
    kinds = [c.cell_type for c in new.cells]
    if kinds != [c.cell_type for c in old.cells] or any(
        a.source.strip() != b.source.strip() for a, b in zip(new.cells, old.cells, strict=True) if a.cell_type == "code"
    ):
        sys.exit(f"{out.relative_to(ROOT)}: its code differs from {src.name}; build it (run) instead")
    for a, b in zip(new.cells, old.cells, strict=True):
        if a.cell_type == "markdown":
            b.source = a.source
    nbformat.write(old, out)
    print(f"{out.relative_to(ROOT)}: prose taken from {src.name}, outputs kept")
    return out


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--prose", action="store_true", help="take only the markdown cells; keep the stored outputs")
    ap.add_argument("sources", nargs="+", type=Path, help="paired sources, notebooks/src/NAME.py")
    a = ap.parse_args()
    for src in a.sources:
        if not src.is_file():
            ap.error(f"no such source: {src}")
    for src in a.sources:
        (prose if a.prose else build)(src.resolve())
