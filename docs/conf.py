"""Sphinx configuration of litterlab's documentation site (``make docs``).

``scripts/build_docs.py`` assembles the sources under ``docs/_build/src`` (these pages, the
committed notebooks with their stored outputs, the figures, the README) and builds the HTML into
``docs/_build/html`` with warnings as errors, offline: no notebook is executed, nothing is
fetched.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parent
sys.path.insert(0, str(SRC / "_ext"))

import litterlab  # noqa: E402

project = "litterlab"
author = "the litterlab developers"
release = version = litterlab.__version__
copyright = "2026, the litterlab developers"

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_nb",
    "sphinx_codeautolink",
]
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
templates_path = ["_templates"]
# .rst first: autosummary writes its generated pages in the first suffix
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}

# Notebooks render from their stored outputs: the build never executes them.
nb_execution_mode = "off"
nb_merge_streams = True
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]  # the README's and notebooks' own heading levels

autosummary_generate = True
autosummary_imported_members = True
# A module's page lists its __all__ (ll.worlds would otherwise document what it imports).
autosummary_ignore_module_all = False
autodoc_default_options = {"members": True, "inherited-members": False, "show-inheritance": True}
autodoc_typehints = "none"  # numpydoc renders the documented types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# Validation over the public API — the names of ``litterlab.__all__`` and their methods, and the
# method's own layers (mapping, planning, episode): every parameter documented, under its own
# name. The other subpackages' further names are rendered but not yet validated.
numpydoc_validation_checks = {"PR01", "PR02"}
numpydoc_validation_exclude = {
    r"\.__init__$",
    r"\.__call__$",
    r"\.__repr__$",
    r"^litterlab\.(world|sim|detect|record|experiments|viz)\.",
    r"^litterlab\.Planner$",  # Protocols: their signature is typing's (*args, **kwargs)
    r"^litterlab\.episode\.EpisodeObserver$",
}

codeautolink_concat_default = True
codeautolink_warn_on_missing_inventory = False
codeautolink_warn_on_failed_resolve = False

html_theme = "pydata_sphinx_theme"
html_title = f"litterlab {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 6,
    "secondary_sidebar_items": ["page-toc"],
}
html_static_path: list[str] = []
html_show_sourcelink = False

# --------------------------------------------------------------------------- API <-> notebooks
#: Which notebook teaches each public name: the notebooks whose code cells use it (``ll.NAME``,
#: ``ll.NAME.attr``), so that each API page links back to where the name is built by hand.
_TAUGHT: dict[str, list[str]] = {}
for nb in sorted((SRC / "notebooks").glob("*.ipynb")):
    code = "\n".join("".join(c["source"]) for c in json.loads(nb.read_text())["cells"] if c["cell_type"] == "code")
    for name in set(re.findall(r"\bll\.([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)?)", code)):
        _TAUGHT.setdefault(name, []).append(nb.stem)


def _taught_in(app, what, name, obj, options, lines):
    short = name.removeprefix("litterlab.")
    for key in (short, short.split(".")[-1]):
        if key in _TAUGHT and (what in ("class", "function", "method")):
            links = ", ".join(f":doc:`/notebooks/{stem}`" for stem in sorted(set(_TAUGHT[key])))
            lines.extend(["", f"**Taught in** {links}."])
            return


def _link_inline_names(app, doctree, fromdocname):
    """Inline code in a page (a notebook's prose, the README) that names a documented object —
    ``VoxelMap.update``, ``ll.SensorModel.load``, ``litterlab.run_episode`` — links to its API
    entry, so the notebooks point at the reference as the reference points back at them."""
    from docutils import nodes

    objects = app.env.get_domain("py").objects
    for lit in list(doctree.findall(nodes.literal)):
        if isinstance(lit.parent, nodes.reference):
            continue
        text = lit.astext().strip().removesuffix("()")
        name = text.removeprefix("ll.").removeprefix("litterlab.")
        if not re.fullmatch(r"[A-Za-z_][\w.]*", name):
            continue
        entry = objects.get(f"litterlab.{name}")
        if entry is None or entry.docname == fromdocname:
            continue
        uri = app.builder.get_relative_uri(fromdocname, entry.docname) + "#" + entry.node_id
        ref = nodes.reference("", "", internal=True, refuri=uri)
        ref += lit.deepcopy()
        lit.replace_self(ref)


def setup(app):
    app.connect("autodoc-process-docstring", _taught_in)
    app.connect("doctree-resolved", _link_inline_names)
