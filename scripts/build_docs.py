"""Build the documentation site offline: ``make docs`` (``python scripts/build_docs.py``).

Assembles the Sphinx sources under ``docs/_build/src`` — ``docs/conf.py`` and the pages in
``docs/pages/``, ``docs/design.md``, the README, the committed notebooks (rendered from their
stored outputs, never executed), the figures and a generated API page and figures page — and
builds ``docs/_build/html`` with warnings as errors (``-W --keep-going``). It touches nothing
outside ``docs/_build``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BUILD = ROOT / "docs" / "_build"
SRC = BUILD / "src"
#: The subpackages whose public names get pages of their own, beside the top-level names.
SUBPACKAGES = ("world", "sim", "detect", "mapping", "planning", "episode", "record", "experiments", "viz.figures")


def api_page() -> str:
    """The API reference: every name of ``litterlab.__all__``, then each subpackage's summary
    and its public names that the top level does not re-export."""
    import importlib

    import litterlab as ll

    top = [n for n in ll.__all__ if not n.startswith("_")]
    out = [
        "# API reference",
        "",
        "Every public name of `import litterlab as ll`, then each subpackage: what it holds and",
        "the names it adds. Each page gives the signature and the docstring, and where a notebook",
        "builds the name by hand, a link to it.",
        "",
        "## `litterlab`",
        "",
        "```{eval-rst}",
        ".. currentmodule:: litterlab",
        "",
        ".. autosummary::",
        "   :toctree: generated",
        "",
        *[f"   {n}" for n in top],
        "```",
        "",
    ]
    for sub in SUBPACKAGES:
        mod = importlib.import_module(f"litterlab.{sub}")
        own = [n for n in getattr(mod, "__all__", []) if n not in top and not n.startswith("_")]
        out += [f"## `litterlab.{sub}`", "", "```{eval-rst}", f".. automodule:: litterlab.{sub}", "   :no-members:", ""]
        if own:
            out += [f".. currentmodule:: litterlab.{sub}", "", ".. autosummary::", "   :toctree: generated", ""]
            out += [f"   {n}" for n in own]
        out += ["```", ""]
    return "\n".join(out)


def figures_page() -> str:
    """Every registered figure with its caption, and the paper's numbers beside ours."""
    from litterlab.viz.figures import REGISTRY

    out = [
        "# Figures",
        "",
        "Every figure `litterlab figures` draws, from the committed caches, with its caption. The",
        "paper's numbers beside ours (`figures/results.md`):",
        "",
        "```{include} figures/results.md",
        ":heading-offset: 1",
        "```",
        "",
    ]
    for spec in REGISTRY.values():
        folder = "figures" if "paper" in spec.worlds else "figures/seabed"  # the seabed's own in its folder
        out += [f"## `{spec.name}`", "", spec.caption + ".", "", f"![{spec.caption}]({folder}/{spec.name}.png)", ""]
    return "\n".join(out)


def assemble() -> None:
    if SRC.exists():
        shutil.rmtree(SRC)
    SRC.mkdir(parents=True)
    shutil.copy(ROOT / "docs" / "conf.py", SRC / "conf.py")
    shutil.copytree(ROOT / "docs" / "_templates", SRC / "_templates")
    for page in (ROOT / "docs" / "pages").glob("*.md"):
        shutil.copy(page, SRC / page.name)
    shutil.copy(ROOT / "docs" / "design.md", SRC / "design.md")
    shutil.copy(ROOT / "README.md", SRC / "README.md")
    (SRC / "notebooks").mkdir()
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        shutil.copy(nb, SRC / "notebooks" / nb.name)
    shutil.copytree(ROOT / "figures", SRC / "figures", ignore=shutil.ignore_patterns("*.pdf"))
    (SRC / "docs").mkdir()
    shutil.copy(ROOT / "docs" / "recording.png", SRC / "docs" / "recording.png")
    (SRC / "api.md").write_text(api_page())
    (SRC / "figures.md").write_text(figures_page())


def main() -> int:
    t = time.perf_counter()
    assemble()
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", str(SRC), str(BUILD / "html")]
    code = subprocess.call(cmd, cwd=ROOT)
    if code == 0:
        print(f"docs/_build/html/index.html: built in {time.perf_counter() - t:.0f} s")
    return code


if __name__ == "__main__":
    import argparse

    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args()
    sys.exit(main())
