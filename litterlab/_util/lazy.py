"""Names of a package that load on first use (PEP 562): the one ``__getattr__`` the lazy
packages (``litterlab.sim``, ``litterlab.detect``, ``litterlab.experiments``) share, and the
``__dir__`` that lists those names before they load."""

from __future__ import annotations

import importlib
import importlib.util
import pkgutil
from collections.abc import Callable, Iterable
from typing import Any


def lazy_names(package: str, where: dict[str, str]) -> Callable[[str, dict[str, Any]], Any]:
    """A module ``__getattr__`` body for ``package``: ``name`` is imported from the module
    ``where[name]`` (relative to ``package``) on first use and kept in the package's globals; a
    name that is one of the package's submodules imports that submodule."""

    def load(name: str, namespace: dict[str, Any]) -> Any:
        if name not in where:
            # a submodule not imported yet (``ll.experiments.sweep``) loads as ``import`` would
            if not name.startswith("_") and importlib.util.find_spec(f"{package}.{name}") is not None:
                module = importlib.import_module(f"{package}.{name}")
                namespace[name] = module
                return module
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(where[name], package), name)
        namespace[name] = value
        return value

    return load


def public_dir(package: str, names: Iterable[str]) -> Callable[[], list[str]]:
    """A module ``__dir__`` for ``package``: its public ``names`` and public submodules, loaded
    or not, so that ``dir()`` and a notebook's tab completion offer what ``__getattr__`` gives."""
    spec = importlib.util.find_spec(package)
    where = spec.submodule_search_locations if spec is not None else None
    subs = {m.name for m in pkgutil.iter_modules(where or []) if not m.name.startswith("_")}
    listed = sorted({*names, *subs})
    return lambda: listed
