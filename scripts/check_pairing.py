"""Check that every committed notebook matches its paired jupytext source, cell for cell.

    python scripts/check_pairing.py            # exit 1 and name the notebooks that drifted

The sources ``notebooks/src/NAME.py`` are the truth; ``make notebooks`` rebuilds
``notebooks/NAME.ipynb`` from them. A notebook edited in JupyterLab without updating its source
(or the reverse) fails here, in pre-commit and in the test suite.
"""

from __future__ import annotations

import sys
from pathlib import Path

import jupytext
import nbformat

ROOT = Path(__file__).resolve().parent.parent


def cells(nb) -> list[tuple[str, str]]:
    return [(c.cell_type, c.source.strip()) for c in nb.cells]


def drifted() -> list[str]:
    out = []
    sources = sorted((ROOT / "notebooks" / "src").glob("*.py"))
    names = {p.stem for p in sources}
    for p in sources:
        ipynb = ROOT / "notebooks" / f"{p.stem}.ipynb"
        if not ipynb.is_file():
            out.append(f"{ipynb.relative_to(ROOT)}: missing (run make notebooks)")
        elif cells(jupytext.read(p)) != cells(nbformat.read(ipynb, as_version=4)):
            out.append(f"{ipynb.relative_to(ROOT)}: differs from {p.relative_to(ROOT)} (run make notebooks)")
    for ipynb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        if ipynb.stem not in names:
            out.append(f"{ipynb.relative_to(ROOT)}: has no source in notebooks/src/")
    return out


if __name__ == "__main__":
    import argparse

    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args()
    problems = drifted()
    for line in problems:
        print(line, file=sys.stderr)
    sys.exit(1 if problems else 0)
