"""The one place planners are built from names: :func:`make_planner`.

Names (the grammar ``litterlab sweep``, ``litterlab episode``, the experiments and the explorer
share):

* ``lawnmower``;
* ``active`` with optional parts joined by ``-``: ``paper`` (eq. 6's frustum as written) or
  ``informative`` (only voxels where the tables are informative: the default) or ``gain`` (each
  sensor's expected entropy reduction over its informative view, beyond the paper), ``exp`` or
  ``relative`` (distance-aware: gain e^(-0.05 d) or gain / (d + 5 m)), ``hN`` (non-myopic,
  horizon N in 1..5, beam 6). E.g. ``active-h3-relative``.

Keyword overrides set any other constructor argument (``spacing``, ``alpha``, ``bounds``, ...);
an override of ``None`` means "the default", so callers can pass optional settings through.
"""

from __future__ import annotations

import inspect
from typing import Any

from .active import UTILITIES, ActivePlanner
from .base import Planner
from .lawnmower import Lawnmower

#: The planners the presets compare (any name of the grammar is accepted).
PLANNERS = (
    "active",
    "active-paper",
    "active-gain",
    "active-exp",
    "active-relative",
    "active-h2",
    "active-h3-relative",
    "lawnmower",
)
_GRAMMAR = "'lawnmower' or 'active[-paper|-informative|-gain][-exp|-relative][-hN]'"


def planner_kwargs(name: str) -> dict[str, Any]:
    """The :class:`ActivePlanner` keyword arguments an active planner's name stands for.

    Parameters
    ----------
    name : str
        An active planner's name, e.g. ``"active-h3-relative"``.
    """
    if not isinstance(name, str):
        raise ValueError(f"planner names are strings, got {name!r}")
    parts = name.split("-")
    if parts[0] != "active":
        raise ValueError(f"planner must be {_GRAMMAR}, got {name!r}")
    kw: dict[str, Any] = {}
    for p in parts[1:]:
        if p in UTILITIES and "utility" not in kw:
            kw["utility"] = p
        elif p in ("exp", "relative") and "travel" not in kw:
            kw["travel"] = p
        elif p[:1] == "h" and p[1:].isdigit() and "horizon" not in kw and 1 <= int(p[1:]) <= 5:
            kw["horizon"] = int(p[1:])
        else:
            raise ValueError(
                f"planner {name!r}: unknown or repeated part {p!r} (paper, informative, gain, exp, relative, h1..h5)"
            )
    return kw


def planner_name(description: dict) -> str:
    """The name in the grammar (module docstring) of the planner a ``describe()`` describes: the
    name :func:`make_planner` builds that kind of planner from (its alpha, bounds, spacing and
    yaws aside). Every active planner describes itself as ``"active"``; this tells eq. (6) as
    written (``active-paper``) from the informative default (``active``).

    Parameters
    ----------
    description : dict
        A planner's ``describe()``; one that is no :class:`ActivePlanner`'s is named by its
        ``"planner"`` entry.

    Examples
    --------
    >>> planner_name(make_planner("active-relative-h3-paper").describe())
    'active-paper-h3-relative'
    """
    name = str(description.get("planner"))
    if name != "active":
        return name
    default = inspect.signature(ActivePlanner).parameters["utility"].default
    utility = description.get("utility", default)
    parts = [name, *([utility] if utility != default else [])]
    horizon = int(description.get("horizon", 1))
    parts += [f"h{horizon}"] if horizon > 1 else []
    parts += [description["travel"]] if description.get("travel", "none") != "none" else []
    return "-".join(parts)


def make_planner(name: str, **overrides: Any) -> Planner:
    """A planner from its name and keyword overrides (module docstring).

    Parameters
    ----------
    name : str
        ``"lawnmower"`` or ``"active"`` with optional parts (module docstring), e.g.
        ``"active-h3-relative"``.
    **overrides
        Any other constructor argument (``spacing``, ``alpha``, ``bounds``, ...); ``None``
        means "the default".

    Returns
    -------
    Planner

    >>> make_planner("active-h3-relative", spacing=3.0).describe()["horizon"]
    3
    """
    given = {k: val for k, val in overrides.items() if val is not None}
    if name == "lawnmower":
        extra = sorted(set(given) - {"spacing"})
        if extra:
            also = f" (nor {', '.join(extra[1:])})" if len(extra) > 1 else ""
            raise ValueError(f"{extra[0]} is not a lawnmower setting{also}: the lawnmower takes only spacing")
        return Lawnmower(**given)
    kw = planner_kwargs(name)
    clash = sorted(set(kw) & set(given))
    if clash:
        raise ValueError(f"planner {name!r} already sets {clash}; drop the override or the name part")
    unknown = sorted(set(given) - set(inspect.signature(ActivePlanner).parameters))
    if unknown:
        raise ValueError(f"planner {name!r}: unknown setting(s) {unknown}")
    return ActivePlanner(**kw, **given)
