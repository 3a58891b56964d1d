"""Build a notebook from a compact cell list and execute it in place (used to author notebooks/).

    python scripts/make_notebook.py notebooks/00_quickstart.py

A source file holds cells separated by lines ``# %% [markdown]`` or ``# %%``; the notebook is
written next to it (same stem, .ipynb), executed top to bottom, with widget state stripped.
"""

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient


def parse(text: str):
    cells, kind, buf = [], None, []
    for line in text.splitlines():
        if line.startswith("# %%"):
            if kind is not None:
                cells.append((kind, "\n".join(buf).strip("\n")))
            kind, buf = ("markdown" if "[markdown]" in line else "code"), []
        else:
            buf.append(
                line[2:]
                if kind == "markdown" and line.startswith("# ")
                else ("" if kind == "markdown" and line == "#" else line)
            )
    if kind is not None:
        cells.append((kind, "\n".join(buf).strip("\n")))
    return cells


def build(src: Path) -> Path:
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    for kind, text in parse(src.read_text()):
        nb.cells.append(nbformat.v4.new_markdown_cell(text) if kind == "markdown" else nbformat.v4.new_code_cell(text))
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(src.parent)}}).execute()
    nb.metadata.pop("widgets", None)
    for c in nb.cells:
        c.metadata.pop("execution", None)
    out = src.with_suffix(".ipynb")
    nbformat.write(nb, out)
    return out


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        print(build(Path(arg)))
