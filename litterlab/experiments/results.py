"""The results table: the paper's numbers (§IV) beside ours, from the cached experiments."""

from __future__ import annotations

from typing import Any

import numpy as np

from .caches import Caches
from .settings import MAX_DISTANCE
from .stats import count_quartiles, found_by, found_stats, never_as_inf, ratio

#: The paper's numbers (§IV), for the table beside ours.
PAPER: dict[str, Any] = {
    "active_all_m": 27.0,
    "lawnmower_all_m": 110.0,
    "active_by_27": 11,
    "lawnmower_by_27": 4,
    "fusion_speedup": "roughly 2x",
}


#: The paper's reported points on its found-vs-distance figures: per experiment and curve,
#: ``(distance m, objects found)`` (§IV: active 11/11 by 27 m; lawnmower 4 at 27 m, 11 at 110 m).
PAPER_POINTS: dict[str, dict[str, list[tuple[float, int]]]] = {
    "scene1_active_vs_lawnmower": {
        "active": [(PAPER["active_all_m"], PAPER["active_by_27"])],
        "lawnmower": [(27.0, PAPER["lawnmower_by_27"]), (PAPER["lawnmower_all_m"], 11)],
    }
}
#: The paper's fusion claim (§IV, Fig. 9): fused search finds all about this many times sooner
#: than either single sensor.
PAPER_FUSION_SPEEDUP = 2.0


def _m(x: float) -> str:
    return f"{x:.1f} m" if np.isfinite(x) else "never"


def _times(x: float) -> str:
    return f"{x:.2f}x" if np.isfinite(x) else "never all"


def _spread(st: dict) -> str:
    never = st["n"] - st["all_found"]
    tail = f"; {never} of {st['n']} never within {MAX_DISTANCE:.0f} m" if never else ""
    return f"{_m(st['median'])} [{_m(st['q1'])}, {_m(st['q3'])}]{tail}"


def results_rows(caches: Caches | None = None) -> list[tuple[str, str, str, str]]:
    """The results table: (quantity, paper, ours single run, ours median [IQR] over seeds)."""
    caches = caches or Caches()
    a = caches.experiment("scene1_active_vs_lawnmower")
    st = found_stats(a.episodes)
    rows = []
    for lab in ("active", "lawnmower"):
        rows.append(
            (
                f"scene 1: {lab}, distance to find all 11",
                f"{PAPER[lab + '_all_m']:.0f} m",
                _m(st[lab]["single"]),
                _spread(st[lab]),
            )
        )
    for lab in ("active", "lawnmower"):
        k = found_by(a.episodes[lab], 27.0)
        q1, med, q3 = count_quartiles(k)
        rows.append(
            (
                f"scene 1: {lab}, objects found by 27 m",
                str(PAPER[lab + "_by_27"]),
                str(k[0]),
                f"{med:g} [{q1:g}, {q3:g}]",
            )
        )
    f = caches.experiment("scene1_sensor_sets")
    sf = found_stats(f.episodes)
    for lab in ("fused", "sonar", "camera"):
        rows.append((f"scene 1, 3 m grid: {lab}, distance to find all", "", _m(sf[lab]["single"]), _spread(sf[lab])))
    for lab in ("sonar", "camera"):
        single = ratio(
            *never_as_inf([f.episodes[lab][0].distance_all_found, f.episodes["fused"][0].distance_all_found])
        )
        median = ratio(sf[lab]["median"], sf["fused"]["median"])
        rows.append((f"speed-up of fusion over {lab} alone", PAPER["fusion_speedup"], _times(single), _times(median)))
    b = caches.experiment("scene2_active_vs_lawnmower")
    s2 = found_stats(b.episodes)
    for lab in ("active", "lawnmower"):
        rows.append(
            (
                f"scene 2: {lab}, distance to find all",
                "active keeps its advantage" if lab == "active" else "",
                _m(s2[lab]["single"]),
                _spread(s2[lab]),
            )
        )
    return rows


def results_markdown(caches: Caches | None = None) -> str:
    """``figures/results.md``: the paper's numbers beside ours, from the cached experiments."""
    caches = caches or Caches()
    rows = results_rows(caches)
    res = caches.experiment("scene1_active_vs_lawnmower")
    n = len(res.experiment.seeds)
    lines = [
        "| quantity | paper | ours, single run (seed 0) | ours, median [IQR] over " + f"{n} seeds |",
        "|---|---|---|---|",
        *(f"| {q} | {p} | {s} | {m} |" for q, p, s, m in rows),
    ]
    mode = res.experiment.measurement
    how = (
        "render, segment, keep instances whose class score is >= 0.8 (the paper's rule), masks to z_i, eq. 1 "
        "with the calibrated tables"
        if mode == "pipeline"
        else "z_i drawn from the calibrated tables of the paper's rule (t_hat inside objects, f_hat elsewhere), "
        "eq. 1; the pipeline rerun on this seabed is pending"
    )
    note = (
        f"{mode.capitalize()} mode ({how}). Scenes with their natural clutter; episodes capped at "
        f"{MAX_DISTANCE:.0f} m; written by `litterlab figures` from `data/results/`."
    )
    return "\n".join(
        ["# Results: the paper's numbers beside ours", "", *lines, "", note, "", *detection_markdown(caches), ""]
    )


def detection_markdown(caches: Caches) -> list[str]:
    """The detectors on the cluttered test split under both rules (:func:`~.detection.rule_report`)."""
    lines = [
        "## The detectors on the cluttered test split, under both detection rules",
        "",
        "| sensor | rule | AP50 cube | AP50 sphere | kept per frame | false alarms per frame on clutter "
        "| on bare floor | on clutter, frames with clutter in view |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for sensor in ("camera", "sonar"):
        r = caches.rules(sensor)
        for t, per_rule in r["by_temperature"].items():
            for rule in ("paper", "litter"):
                x = per_rule[rule]
                fa, fc = x["false_alarms_per_frame"], x["false_alarms_per_frame_with_clutter"]
                shipped = " (shipped)" if float(t) == r["temperature"] else ""
                lines.append(
                    f"| {sensor}, T = {t}{shipped} | {rule} | {x['ap50']['cube']:.3f} | {x['ap50']['sphere']:.3f} "
                    f"| {x['kept_per_frame']:.3f} | {fa['on_clutter']:.3f} | {fa['on_floor']:.3f} "
                    f"| {fc['on_clutter']:.3f} |"
                )
    lines += [
        "",
        "Kept: class score (paper) or litter confidence (litter) >= 0.8 at that T (the shipped one and T = 1). "
        "A false alarm is a kept "
        "detection matching no object at IoU >= 0.5 (of its class under the paper's rule); it is on clutter when "
        "at least half its pixels lie on a rock or shell patch. AP50 ranks detections by the rule's confidence. "
        "Test frames carry natural clutter at 0 to 0.04 items per m² (`litterlab.sim.datasets`).",
    ]
    return lines
