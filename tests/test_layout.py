"""The package's layout: subpackages along the data flow, no import cycle, small modules, typed,
and a README table that matches the tree."""

import ast
import re
from pathlib import Path

import litterlab as ll

ROOT = Path(__file__).resolve().parent.parent
PKG = ROOT / "litterlab"
MAX_LINES = 450


def _modules() -> dict[str, Path]:
    out = {}
    for p in sorted(PKG.rglob("*.py")):
        parts = list(p.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


#: The layers, bottom to top (../shared/DESIGN.md): a module imports only from its own layer or
#: below, imports inside functions and type-only imports included.
LAYERS = (
    "_util",
    "_version",
    "world",
    "sim",
    "detect",
    "mapping",
    "planning",
    "episode",
    "record",
    "experiments",
    "viz",
    "cli",
    "__main__",
)


def _imports(name: str, path: Path, known: set[str], module_level_only: bool = False) -> dict[str, int]:
    """litterlab modules that ``name`` imports, with the line of the first import: every import
    in the file (inside functions and ``if TYPE_CHECKING:`` too), or only those that run when it
    is imported (``module_level_only``)."""
    tree = ast.parse(path.read_text())
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    nodes = tree.body if module_level_only else list(ast.walk(tree))
    out: dict[str, int] = {}
    for node in nodes:
        found = []
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for alias in node.names:
                sub = f"{mod}.{alias.name}"
                found.append(sub if sub in known else mod)
        elif isinstance(node, ast.Import):
            found = [a.name for a in node.names]
        for m in found:
            if m in known and m != name:
                out.setdefault(m, node.lineno)
    return out


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _graph(module_level_only: bool = False) -> dict[str, dict[str, int]]:
    mods = _modules()
    return {n: _imports(n, p, set(mods), module_level_only) for n, p in mods.items()}


def _upward(graph: dict[str, dict[str, int]]) -> list[str]:
    return [
        f"{n}:{line} imports {m}"
        for n, imports in graph.items()
        if n != "litterlab"
        for m, line in imports.items()
        if _layer(m) in LAYERS and LAYERS.index(_layer(m)) > LAYERS.index(_layer(n))
    ]


def _cycle(graph: dict[str, dict[str, int]]) -> list[str] | None:
    state: dict[str, int] = {}

    def visit(n: str, stack: list[str]) -> list[str] | None:
        state[n] = 1
        for m in sorted(graph.get(n, {})):
            if state.get(m) == 1:
                return [*stack[stack.index(m) :], m]
            if m not in state and (found := visit(m, [*stack, m])):
                return found
        state[n] = 2
        return None

    for n in graph:
        if n not in state and (found := visit(n, [n])):
            return found
    return None


def test_every_module_sits_in_a_layer():
    stray = [n for n in _modules() if n != "litterlab" and _layer(n) not in LAYERS]
    assert not stray, f"modules outside the layers {LAYERS}: {stray}"


def test_no_import_runs_up_the_layers():
    upward = _upward(_graph())
    assert not upward, "imports up the layers:\n" + "\n".join(upward)


def test_the_layer_checks_catch_what_they_look_for():
    # an episode module importing the recorder inside a function, and a type-only circle
    tree_graph = {"litterlab.episode.loop": {"litterlab.record.writer": 2}}
    assert _upward(tree_graph) == ["litterlab.episode.loop:2 imports litterlab.record.writer"]
    assert _cycle({"a": {"b": 1}, "b": {"a": 2}}) == ["a", "b", "a"]
    assert _cycle({"a": {"b": 1}, "b": {}}) is None


def test_no_import_cycle_type_only_and_function_level_imports_included():
    cycle = _cycle(_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle or [])


def test_no_module_level_import_cycle():
    assert _cycle(_graph(module_level_only=True)) is None


#: Longest function body (lines, its docstring left out) unless the docstring says why.
MAX_FUNCTION_LINES = 80


def test_functions_are_short_or_say_why():
    long = []
    for p in sorted(PKG.rglob("*.py")):
        for node in ast.walk(ast.parse(p.read_text())):
            if not isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            doc = ast.get_docstring(node) or ""
            body = node.body[1:] if doc else node.body
            n = node.end_lineno - body[0].lineno + 1 if body else 0
            if n > MAX_FUNCTION_LINES and "longer than 80 lines" not in doc:
                long.append(f"{p.relative_to(ROOT)}:{node.lineno} {node.name} ({n} lines)")
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines whose docstring does not say why: {long}"


def test_modules_are_small_and_subpackages_say_what_they_hold():
    long = {
        str(p.relative_to(ROOT)): n for p in PKG.rglob("*.py") if (n := len(p.read_text().splitlines())) > MAX_LINES
    }
    assert not long, f"modules over {MAX_LINES} lines: {long}"
    subpackages = [p.parent for p in PKG.glob("*/__init__.py")]
    assert len([p for p in subpackages if not p.name.startswith("_")]) >= 4
    for init in PKG.rglob("__init__.py"):
        assert ast.get_docstring(ast.parse(init.read_text())), f"{init.relative_to(ROOT)} has no docstring"


def test_the_version_is_written_once():
    """pyproject.toml reads it from litterlab/_version.py; the installed metadata agrees."""
    import importlib.metadata
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" in project["project"]["dynamic"]
    assert "version" not in project["project"]
    assert importlib.metadata.version("litterlab") == ll.__version__


def test_the_package_is_typed():
    assert (PKG / "py.typed").is_file()


def test_readme_what_is_here_table_matches_the_tree():
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## What is here") :]
    section = section[: section.index("\n## ", 4)]
    listed = set(re.findall(r"`(litterlab/[\w/]*(?:\.py)?)`", section))
    assert listed, "the table names no module"
    missing = [p for p in listed if not (ROOT / p).exists()]
    assert not missing, f"README lists paths that do not exist: {missing}"
    public = {f"litterlab/{p.parent.name}/" for p in PKG.glob("*/__init__.py") if not p.parent.name.startswith("_")}
    public |= {f"litterlab/viz/{p.parent.name}/" for p in (PKG / "viz").glob("*/__init__.py")}
    unlisted = sorted(public - listed)
    assert not unlisted, f"subpackages missing from the README table: {unlisted}"


def _heading_slug(heading: str) -> str:
    """GitHub's anchor for a Markdown heading (MyST's ``myst_heading_anchors`` makes the same)."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_readme_contents_links_name_every_section_and_only_sections():
    readme = (ROOT / "README.md").read_text()
    slugs = {_heading_slug(h) for h in re.findall(r"^#{2,3} (.+)$", readme, flags=re.M)}
    links = re.findall(r"\]\(#([\w-]+)\)", readme)
    assert links, "the README links to no section"
    assert not sorted(set(links) - slugs), "README links to sections that do not exist"
    sections = {_heading_slug(h) for h in re.findall(r"^## (.+)$", readme, flags=re.M)}
    contents = readme[readme.index("**Contents:**") : readme.index("## Quickstart")]
    assert set(re.findall(r"\]\(#([\w-]+)\)", contents)) == sections


def test_public_names_stay_at_the_top_level():
    for name in ("Scene", "Pose", "Camera", "Sonar", "VoxelMap", "SensorModel", "ActivePlanner", "Lawnmower"):
        assert hasattr(ll, name)
    for name in ("make_planner", "run_episode", "EpisodeResult", "Planner"):
        assert hasattr(ll, name)
    assert "REGISTRY" in dir(ll.figures)
    assert callable(ll.sim.render_camera)


def test_committed_notebooks_match_their_sources():
    import runpy

    drifted = runpy.run_path(str(ROOT / "scripts" / "check_pairing.py"))["drifted"]()
    assert not drifted, drifted


STRAY_REPR = re.compile(r"<[\w.]+(?: object)? at 0x[0-9a-f]+>|^Text\(|^<Axes|^<function |^\[<matplotlib")


def test_committed_notebooks_show_no_stray_reprs():
    import json

    stray = []
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for k, cell in enumerate(json.loads(path.read_text())["cells"]):
            for out in cell.get("outputs", []):
                text = (
                    "".join(out.get("data", {}).get("text/plain", "")) if out["output_type"] == "execute_result" else ""
                )
                if STRAY_REPR.search(text):
                    stray.append(f"{path.name} cell {k}: {text[:60]}")
    assert not stray, "end these cells on ';' or assign the value: " + "; ".join(stray)


def _in_a_fresh_python(code: str) -> None:
    """Run ``code`` in a fresh interpreter (nothing of the package imported yet); fail with its
    stderr."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr


def test_lazy_packages_load_names_and_submodules_on_first_use():
    code = (
        "import sys, litterlab as ll\n"
        "assert 'open3d' not in sys.modules and 'torch' not in sys.modules\n"
        "assert callable(ll.experiments.run_jobs) and callable(ll.experiments.sweep.sweep)\n"
        "assert ll.detect.rules.RULES == ('paper', 'litter', 'validated') and 'torch' not in sys.modules\n"
        "try:\n    ll.experiments.nope\nexcept AttributeError:\n    pass\n"
        "else:\n    raise SystemExit('nope resolved')\n"
        # dir() (a notebook's tab completion) offers the lazy names before they load, and no
        # import helper of the package's own
        "assert {'sim', 'detect', 'widgets', 'Scene'} <= set(dir(ll)) and 'importlib' not in dir(ll)\n"
        "assert {'render_camera', 'render_sonar', 'datasets'} <= set(dir(ll.sim))\n"
        "assert {'load_detector', 'Detector'} <= set(dir(ll.detect)) and 'TYPE_CHECKING' not in dir(ll.detect)\n"
        "assert 'open3d' not in sys.modules and 'torch' not in sys.modules\n"
    )
    _in_a_fresh_python(code)


def test_no_lazy_name_is_also_a_submodule_of_its_package():
    """A lazy package's name that is also one of its submodules is whichever was imported first:
    importing ``litterlab.experiments.compare`` (as ``litterlab compare`` did) made
    ``ll.experiments.compare`` the module in place of the function. Checked in a fresh process
    that imports every submodule first, and statically for every lazy package."""
    import importlib
    import pkgutil

    for pkg in ("litterlab.sim", "litterlab.detect", "litterlab.experiments"):
        module = importlib.import_module(pkg)
        subs = {m.name for m in pkgutil.iter_modules(module.__path__)}
        assert not set(module.__all__) & subs, f"{pkg}: names that are also submodules"
    code = (
        "import importlib, pkgutil, litterlab as ll, litterlab.experiments as e\n"
        "for m in pkgutil.iter_modules(e.__path__):\n"
        "    importlib.import_module('litterlab.experiments.' + m.name)\n"
        "assert callable(ll.experiments.compare) and not isinstance(ll.experiments.compare, type(e))\n"
    )
    _in_a_fresh_python(code)


def test_every_script_help_opens_with_a_whole_sentence():
    """``scripts/X.py --help`` and ``benchmarks/X.py --help`` show the description the parser is
    given, evaluated here as the script evaluates it: a whole sentence or question, never a
    docstring's first line cut short. Every one has a parser, so --help never runs it."""
    checked = 0
    for path in sorted([*(ROOT / "scripts").glob("*.py"), *(ROOT / "benchmarks").glob("*.py")]):
        tree = ast.parse(path.read_text())
        doc = ast.get_docstring(tree, clean=False)
        parsers = [
            n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "attr", "") == "ArgumentParser"
        ]
        # A script run with --help must say what it does, not do it (build the docs, say).
        assert parsers or path.name.startswith("_"), f"{path.name} has no parser: --help would run it"
        for node in parsers:
            desc = next(k.value for k in node.keywords if k.arg == "description")
            text = " ".join(eval(compile(ast.Expression(desc), str(path), "eval"), {"__doc__": doc}).split())
            assert text.endswith((".", "?")), f"{path.name}: --help says {text!r}"
            checked += 1
    assert checked >= 17
