"""Summaries of the preset sweeps (computation only; :mod:`litterlab.viz.figures.sensitivity`
draws them), and of any sweep, one line per setting (:func:`sweep_summary`, ``litterlab sweep
--summary``). Distances, quartiles and ratios follow :mod:`.stats`."""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from .stats import (
    count_quartiles,
    count_text,
    false_find_quartiles,
    found_quantiles,
    never_as_inf,
    quartiles,
    quartiles_text,
    ratio,
)
from .sweep_table import SETTING_COLUMNS


def _dist(r: dict) -> float:
    return float(never_as_inf([r["distance_all_found"]])[0])


def group(rows: list[dict], *keys: str) -> dict[tuple, list[float]]:
    """Distances to find all, grouped by the values of ``keys``."""
    out: dict[tuple, list[float]] = defaultdict(list)
    for r in rows:
        out[tuple(r[k] for k in keys)].append(_dist(r))
    return dict(out)


def _family(scene: str) -> str:
    return "random layouts" if scene.startswith("random:") else scene


def alpha_curves(rows: list[dict]) -> dict[tuple, dict]:
    """Per (sonar_reach, sensors, scene family): alphas and the quartiles over scenes and seeds."""
    by: defaultdict[tuple, defaultdict[float, list[float]]] = defaultdict(lambda: defaultdict(list))
    for r in rows:
        by[r["sonar_reach"], r["sensors"], _family(r["scene"])][r["alpha"]].append(_dist(r))
    out = {}
    for key, per_alpha in by.items():
        alphas = sorted(per_alpha)
        out[key] = {"alpha": np.array(alphas), "q": np.array([quartiles(per_alpha[a]) for a in alphas])}
    return out


def active_planner(rows: list[dict]) -> str:
    """The one active planner of a preset that compares it with the lawnmower."""
    names = sorted({r["planner"] for r in rows} - {"lawnmower"})
    if len(names) != 1:
        raise ValueError(f"expected one active planner beside the lawnmower, got {names}")
    return names[0]


def ratio_by(rows: list[dict], key: str) -> dict[tuple, float]:
    """Median active distance over median lawnmower distance, per (scene, ``key``)."""
    g = group(rows, "scene", key, "planner")
    active = active_planner(rows)
    out = {}
    for (scene, k, planner), d in g.items():
        if planner == active:
            out[scene, k] = ratio(quartiles(d)[1], quartiles(g[scene, k, "lawnmower"])[1])
    return out


def _medians(rows: list[dict]) -> dict[tuple, float]:
    """Median distance to find all per (planner, sonar reach, scene)."""
    return {k: quartiles(d)[1] for k, d in group(rows, "planner", "sonar_reach", "scene").items()}


def planner_table(rows: list[dict]) -> dict[tuple[str, float], dict]:
    """Per (planner, sonar reach), over layouts: the median of (median distance / the
    lawnmower's median distance on that layout), on how many layouts the planner was worse, and
    on how many its median episode found everything (``finished``; the lawnmower too)."""
    med = _medians(rows)
    out = {}
    for planner, reach in sorted({(p, r) for p, r, _ in med}):
        ratios, worse, finished = [], 0, 0
        for p, r, scene in med:
            if (p, r) != (planner, reach):
                continue
            lawn, act = med["lawnmower", reach, scene], med[p, r, scene]
            ratios.append(ratio(act, lawn))
            worse += act > lawn
            finished += bool(np.isfinite(act))
        out[planner, reach] = {
            "median_ratio": float(np.median(ratios)),
            "worse": worse,
            "layouts": len(ratios),
            "finished": finished,
        }
    return out


def found_curves(
    rows: list[dict], grid: np.ndarray, keys: tuple[str, ...] = ("planner", "sonar_reach", "scene")
) -> dict[tuple, np.ndarray]:
    """Per value of ``keys`` (by default (planner, sonar reach, scene)): quartiles over seeds of
    objects found at each distance of ``grid``, shape (3, len(grid))."""
    from types import SimpleNamespace

    by: defaultdict[tuple, list[SimpleNamespace]] = defaultdict(list)
    for r in rows:
        found = np.array([np.nan if x is None else x for x in r["found_at"]], float)
        by[tuple(r[k] for k in keys)].append(SimpleNamespace(found_at=found))
    return {k: found_quantiles(episodes, grid) for k, episodes in by.items()}


#: The ``fusion`` preset's sensor sets, as the fusion figure names them.
FUSION_SETS = {"camera+sonar": "fused", "sonar": "sonar", "camera": "camera"}
#: The three utilities of eq. (6) the ``fusion`` preset compares (issue 27 item 9), in words.
UTILITY_NAMES = {
    "active-paper": "eq. 6 as written",
    "active": "informative voxels only",
    "active-gain": "expected entropy drop",
}


def fusion_table(rows: list[dict], scene: str = "scene1") -> dict[str, dict]:
    """Per planner of the ``fusion`` preset on ``scene``: for each sensor set (``fused``,
    ``sonar``, ``camera``) the quartiles of the distance to find all and on how many seeds it
    found everything; ``fused_over_best``, the fused median over the better single sensor's
    median, and ``sonar_over_camera``, the singles' medians against each other (:func:`.stats.ratio`:
    1 where both never, 0 where only the denominator never, ``inf`` where only the numerator)."""
    g = group([r for r in rows if r["scene"] == scene], "planner", "sensors")
    out: dict[str, dict] = {}
    for planner in sorted({p for p, _ in g}, key=lambda p: list(UTILITY_NAMES).index(p) if p in UTILITY_NAMES else 99):
        q = {lab: quartiles(g[planner, s]) for s, lab in FUSION_SETS.items()}
        n = {lab: int(np.isfinite(g[planner, s]).sum()) for s, lab in FUSION_SETS.items()}
        best = min(q["sonar"][1], q["camera"][1])
        out[planner] = {
            "quartiles": q,
            "finished": n,
            "seeds": len(g[planner, "camera+sonar"]),
            "fused_over_best": ratio(q["fused"][1], best),
            "sonar_over_camera": ratio(q["sonar"][1], q["camera"][1]),
        }
    return out


def fusion_table_markdown(rows: list[dict], scene: str = "scene1") -> str:
    """The README's and ``results.md``'s fusion-by-utility table from the ``fusion`` preset's
    rows (:func:`fusion_table`): per planner, each sensor set's median [IQR] distance to find all
    with how many seeds found everything, fused over the better single and sonar over camera."""
    lines = [
        "| planner | fused: median [IQR]; seeds finding all | sonar alone | camera alone "
        "| fused / better single | sonar / camera |",
        "|---|---|---|---|---|---|",
    ]
    for planner, t in fusion_table(rows, scene).items():
        cells = [
            f"{quartiles_text(t['quartiles'][lab])}; {t['finished'][lab]} of {t['seeds']}"
            for lab in FUSION_SETS.values()
        ]
        name = f"`{planner}` ({UTILITY_NAMES[planner]})" if planner in UTILITY_NAMES else f"`{planner}`"
        lines.append(
            f"| {name} | "
            + " | ".join(cells)
            + f" | {_fmt_ratio(t['fused_over_best'])} | {_fmt_ratio(t['sonar_over_camera'])} |"
        )
    return "\n".join(lines)


def _fmt_ratio(x: float) -> str:
    """A ratio for the table: ``never`` (only the planner never found all), ``0`` (only the
    lawnmower never did), else two decimals."""
    if not np.isfinite(x):
        return "never"
    return "0" if x == 0 else f"{x:.2f}"


def planner_table_markdown(rows: list[dict], scene: str = "scene1") -> str:
    """The README's planners table from the ``planners`` preset's rows: per planner and sonar
    reach, :func:`planner_table`'s median ratio to the lawnmower, how many layouts it was worse
    on and on how many it found everything; on ``scene``, its median distance to find all (and
    that over the lawnmower's)."""
    table = planner_table(rows)
    med = _medians(rows)
    reaches = sorted({r for _, r in table})
    planners = [*sorted({p for p, _ in table} - {"lawnmower"}), "lawnmower"]
    head = [
        "planner",
        *(f"sonar {r:g} m" for r in reaches),
        f"{scene} at " + ", ".join(f"{r:g}" for r in reaches) + " m",
    ]

    def dist(p: str, r: float) -> str:
        d = med[p, r, scene]
        return "never" if not np.isfinite(d) else f"{d:.1f} m"

    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p in planners:
        cells = []
        for r in reaches:
            t = table[p, r]
            vs = "1" if p == "lawnmower" else f"{_fmt_ratio(t['median_ratio'])}, worse on {t['worse']}"
            cells.append(f"{vs}; all found on {t['finished']} of {t['layouts']}")
        if p == "lawnmower":
            on_scene = ", ".join(dist(p, r) for r in reaches)
        else:
            on_scene = ", ".join(
                f"{dist(p, r)} ({_fmt_ratio(ratio(med[p, r, scene], med['lawnmower', r, scene]))})" for r in reaches
            )
        lines.append(f"| `{p}` | " + " | ".join(cells) + f" | {on_scene} |")
    return "\n".join(lines)


def sweep_summary(rows: list[dict]) -> list[dict]:
    """Any sweep's rows, one entry per setting (rows grouped by every setting column but the
    seed), in the order first seen.

    Each entry holds ``settings`` (only the settings that vary across ``rows``: what tells the
    entries apart), ``seeds``, ``all_found`` (seeds that found every object), ``distance`` (the
    quartiles of the distance to find all, "never" as ``inf``: :mod:`.stats`) and ``found``
    (the quartiles of the objects found, of ``n_objects``), ``false_finds`` (the quartiles of the
    false finds at the end, as ``found``; None where no row counted them: rows from before the
    column) and ``measurement`` (the mode, which says whether those false finds mean anything:
    the model modes draw every floor voxel's false alarms from the tables).
    """
    varying = [c for c in SETTING_COLUMNS if len({r[c] for r in rows}) > 1]
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for r in rows:
        groups[tuple(r[c] for c in SETTING_COLUMNS)].append(r)
    out = []
    for rs in groups.values():
        d = never_as_inf([r["distance_all_found"] for r in rs])
        out.append(
            {
                "settings": {c: rs[0][c] for c in varying},
                "seeds": len(rs),
                "all_found": int(np.isfinite(d).sum()),
                "distance": quartiles(d),
                "found": count_quartiles([r["n_found"] for r in rs]),
                "n_objects": max(r["n_objects"] for r in rs),
                "false_finds": false_find_quartiles(r["false_finds"] for r in rs),
                "measurement": rs[0]["measurement"],
            }
        )
    return out


def sweep_summary_lines(rows: list[dict]) -> list[str]:
    """:func:`sweep_summary` as one line per setting: ``planner lawnmower, sonar_rate 5: 10
    seeds, 10 found all; distance to find all 111.1 m [107.8 m, 111.5 m]`` (and the objects
    found, median [IQR], where some seed did not find all; the false finds at the end, median
    [IQR], where the episodes rendered their frames and counted them: pipeline mode)."""
    lines = []
    for e in sweep_summary(rows):
        name = ", ".join(f"{k} {_cell(v)}" for k, v in e["settings"].items()) or "every episode"
        line = f"{name}: {e['seeds']} seeds, {e['all_found']} found all; distance to find all "
        line += quartiles_text(e["distance"])
        if e["all_found"] < e["seeds"]:
            line += f"; found {count_text(e['found'])} of {e['n_objects']}"
        if e["false_finds"] is not None and e["measurement"] == "pipeline":
            line += f"; false finds {count_text(e['false_finds'])}"
        lines.append(line)
    return lines


def _cell(v) -> str:
    return "default" if v is None else f"{v:g}" if isinstance(v, float) else str(v)
