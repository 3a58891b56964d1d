"""The results table: the paper's numbers (§IV) beside ours, from the cached experiments."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..detect.rules import DETECTION_THRESHOLD, FIXED_RULES
from ..detect.thresholds import threshold_record
from ..world import worlds
from ..world.worlds import DEFAULT_WORLD
from .caches import Caches
from .settings import MAX_DISTANCE
from .stats import (
    count_quartiles,
    count_text,
    distance_text,
    false_find_quartiles,
    found_by,
    found_stats,
    never_as_inf,
    quartiles_text,
    ratio,
)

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


def speedup_text(single: float, fused: float, lab: str) -> str:
    """A single sensor's distance to find all over the fused one's, said in words where either
    never finds all (the stats convention's 1.00x for two that never finish is a tie, not a
    speed-up)."""
    if not (np.isfinite(single) or np.isfinite(fused)):
        return "neither finds all"
    if not np.isfinite(single):
        return f"{lab} alone never finds all"
    if not np.isfinite(fused):
        return "fused never finds all"
    return f"{ratio(single, fused):.2f}x"


def _spread(st: dict) -> str:
    never = st["n"] - st["all_found"]
    tail = f"; {never} of {st['n']} never within {MAX_DISTANCE:.0f} m" if never else ""
    return quartiles_text((st["q1"], st["median"], st["q3"])) + tail


def _all_found_rows(episodes: dict, labels, what: str) -> list[tuple[str, str, str]]:
    """(quantity, single run, median [IQR]) of the distance to find all, per curve."""
    st = found_stats(episodes)
    return [(what.format(lab=lab), distance_text(st[lab]["single"]), _spread(st[lab])) for lab in labels]


def _by_27_rows(episodes: dict, labels, what: str) -> list[tuple[str, str, str]]:
    """(quantity, single run, median [IQR]) of the objects found by 27 m (the paper's mark)."""
    rows = []
    for lab in labels:
        k = found_by(episodes[lab], 27.0)
        rows.append((what.format(lab=lab), str(k[0]), count_text(count_quartiles(k))))
    return rows


def _fusion_rows(episodes: dict, what: str) -> list[tuple[str, str, str]]:
    """(quantity, single run, median) of each single sensor's distance over the fused one's."""
    st = found_stats(episodes)
    rows = []
    for lab in ("sonar", "camera"):
        single, fused = never_as_inf([episodes[lab][0].distance_all_found, episodes["fused"][0].distance_all_found])
        median = speedup_text(st[lab]["median"], st["fused"]["median"], lab)
        rows.append((what.format(lab=lab), speedup_text(single, fused, lab), median))
    return rows


def _false_find_rows(episodes: dict, labels, what: str) -> list[tuple[str, str, str]]:
    """(quantity, single run, median [IQR]) of the false finds at the end of each curve's episodes."""
    rows = []
    for lab in labels:
        q = false_find_quartiles(e.false_finds for e in episodes[lab])
        first = next((str(e.false_finds) for e in episodes[lab] if e.false_finds is not None), "")
        rows.append((what.format(lab=lab), first, "" if q is None else count_text(q)))
    return rows


def results_rows(caches: Caches | None = None) -> list[tuple[str, str, str, str]]:
    """One world's results table: (quantity, the paper's number, ours single run, ours median
    [IQR] over seeds)."""
    caches = caches or Caches()
    lanes = ("active", "lawnmower")
    singles = ("fused", "sonar", "camera")
    a = caches.experiment("scene1_active_vs_lawnmower").episodes
    f = caches.experiment("scene1_sensor_sets").episodes
    b = caches.experiment("scene2_active_vs_lawnmower").episodes
    paper: list[str] = [
        *(f"{PAPER[lab + '_all_m']:.0f} m" for lab in lanes),
        *(str(PAPER[lab + "_by_27"]) for lab in lanes),
        "",
        "",
        "",
        PAPER["fusion_speedup"],
        PAPER["fusion_speedup"],
        "active keeps its advantage",
        "",
        "",
        "",
        "",
        "",
        "",
    ]
    ours = [
        *_all_found_rows(a, lanes, "scene 1: {lab}, distance to find all 11"),
        *_by_27_rows(a, lanes, "scene 1: {lab}, objects found by 27 m"),
        *_all_found_rows(f, singles, "scene 1, 3 m grid: {lab}, distance to find all"),
        *_fusion_rows(f, "speed-up of fusion over {lab} alone"),
        *_all_found_rows(b, lanes, "scene 2: {lab}, distance to find all"),
        *_false_find_rows(a, lanes, "scene 1: {lab}, false finds at the end"),
        *_false_find_rows(f, singles, "scene 1, 3 m grid: {lab}, false finds at the end"),
    ]
    return [(q, p, s, m) for (q, s, m), p in zip(ours, paper, strict=True)]


def _share_at_fixed(sensor: str, world: str) -> str:
    """The share of ``world``'s validation objects on which ``sensor``'s litter confidence passes
    the paper's 0.8 at the world's T (its threshold record, ``litterlab calibrate``), as text."""
    return f"{100 * threshold_record(sensor, world)['at_0.8']['t']:.0f} %"


def results_markdown(caches: Mapping[str, Caches] | Caches | None = None) -> str:
    """``figures/results.md``: the paper's numbers beside ours in each world, from the cached
    experiments (``caches``: one :class:`Caches` per world, or one world's)."""
    if caches is None:
        caches = {w: Caches(world=w) for w in worlds.names()}
    elif isinstance(caches, Caches):
        caches = {caches.world: caches}
    per_world = {w: results_rows(c) for w, c in caches.items()}
    exps = {w: c.experiment("scene1_active_vs_lawnmower").experiment for w, c in caches.items()}
    mode = next(iter(exps.values())).measurement
    names = list(per_world)
    head = [f"ours, {w} world ({exps[w].measurement}): median [IQR] over {len(exps[w].seeds)} seeds" for w in names]
    lines = [
        "| quantity | paper | " + " | ".join(head) + " |",
        "|---|---|" + "---|" * len(names),
    ]
    for k, (q, p, _s, _m) in enumerate(next(iter(per_world.values()))):
        lines.append(f"| {q} | {p} | " + " | ".join(per_world[w][k][3] for w in names) + " |")
    how = (
        "render, segment, keep instances that pass the world's detection rule, masks to z_i, eq. 1 "
        "with the calibrated tables"
        if mode == "pipeline"
        else "z_i drawn from the calibrated tables (t_hat inside objects, f_hat elsewhere), eq. 1"
    )
    rules = ", ".join(f"the {w} world's {e.rule} rule" for w, e in exps.items())
    temps = ", ".join(f"T_{s} = {t:g}" for s, t in worlds.get(names[0]).temperature.items())
    modes = {w: e.measurement for w, e in exps.items()}
    other = ", ".join(f"the {w} world's in {m} mode" for w, m in modes.items() if m != mode)
    note = (
        f"{mode.capitalize()} mode ({how}){'; ' + other if other else ''}; the paper's planner (eq. 6 as "
        f"written, `active-paper`), {temps}; {rules} (at the paper's T the seabed sonar's litter confidence "
        f"passes 0.8 on {_share_at_fixed('sonar', 'seabed')} of its validation objects and the seabed camera's "
        "class scores almost nowhere, README). "
        f"The paper world: no natural clutter, clear water; the seabed world: natural clutter, coastal water, "
        f"its own detectors and tables. Episodes capped at {MAX_DISTANCE:.0f} m; written by `litterlab figures` "
        "from `data/worlds/WORLD/results/`."
    )
    out = ["# Results: the paper's numbers beside ours, in both worlds", "", *lines, "", note, ""]
    for c in caches.values():
        out += [*rule_twins_markdown(c), ""]
    if DEFAULT_WORLD in caches:
        out += [*held_out_markdown(caches[DEFAULT_WORLD]), ""]
    out += [*fusion_markdown(caches), ""]
    out += [*evidence_markdown(caches), ""]
    for w, c in caches.items():
        out += [*detection_markdown(c, w), ""]
    return "\n".join(out)


def _scene1_column(caches: Caches, pair: Sequence[str]) -> list[tuple[str, str, str]]:
    """Scene 1's rows, (quantity, single run, median [IQR]), from a pair of experiments: active
    against the lawnmower, and the fusion experiment on the 3 m grid."""
    lanes, singles = ("active", "lawnmower"), ("fused", "sonar", "camera")
    a, f = (caches.experiment(n).episodes for n in pair)
    return [
        *_all_found_rows(a, lanes, "scene 1: {lab}, distance to find all 11"),
        *_by_27_rows(a, lanes, "scene 1: {lab}, objects found by 27 m"),
        *_all_found_rows(f, singles, "scene 1, 3 m grid: {lab}, distance to find all"),
        *_fusion_rows(f, "speed-up of fusion over {lab} alone"),
        *_false_find_rows(a, lanes, "scene 1: {lab}, false finds at the end"),
        *_false_find_rows(f, singles, "scene 1, 3 m grid: {lab}, false finds at the end"),
    ]


def _rule_words(rule: str, taus: Mapping[str, dict]) -> tuple[str, str]:
    """How :func:`rule_twins_markdown` names ``rule``: its column's head, and itself in a sentence."""
    if rule in FIXED_RULES:
        return f"{rule} rule (>= {DETECTION_THRESHOLD:g})", f"the {rule} rule at {DETECTION_THRESHOLD:g}"
    return "validated rule (" + ", ".join(f"{s} >= {d['threshold']:.2f}" for s, d in taus.items()) + ")", (
        "the validated threshold"
    )


def _threshold_note(taus: Mapping[str, dict]) -> str:
    """What the validated threshold is and where each sensor's lies (``taus``: its records)."""

    def at(d: dict, key: str) -> float:
        return d[key][d["grid"].index(d["threshold"])]

    return (
        " The validated threshold maximises J(t, f) = (t - f) "
        "ln[t (1 - f) / (f (1 - t))] on the validation split at the world's T (`litterlab.detect.thresholds`): "
        + "; ".join(
            f"{s}: t {at(d, 't'):.2f}, f {at(d, 'f'):.5f} (at 0.8: t {d['at_0.8']['t']:.2f}, f {d['at_0.8']['f']:.5f})"
            for s, d in taus.items()
        )
        + "."
    )


def rule_twins_markdown(caches: Caches) -> list[str]:
    """A world's scene-1 experiments under its own rule and under its twins' (its
    :attr:`~litterlab.world.worlds.World.twin_rule`)."""
    from .our_runs import twin_name

    w = worlds.get(caches.world)
    own = ("scene1_active_vs_lawnmower", "scene1_sensor_sets")
    twins = tuple(twin_name(n, w.twin_rule) for n in own)
    cols = [_scene1_column(caches, pair) for pair in (own, twins)]
    taus = {s: threshold_record(s, w) for s in ("camera", "sonar")}
    rule = caches.experiment(own[0]).experiment.rule
    (own_col, own_words), (twin_col, twin_words) = _rule_words(rule, taus), _rule_words(w.twin_rule, taus)
    own_head = f"{rule}, {DETECTION_THRESHOLD:g}" if rule in FIXED_RULES else own_words
    lines = [
        f"## The {w.name} world under two rules: its own ({own_head}) and {twin_words}",
        "",
        f"| quantity | {own_col} | {twin_col} |",
        "|---|---|---|",
    ]
    for (q, _s, m0), (_q, _s1, m1) in zip(*cols, strict=True):
        lines.append(f"| {q} | {m0} | {m1} |")
    lines += [
        "",
        "Median [IQR] over seeds ("
        + ", ".join(f"`{n}` {len(caches.experiment(n).experiment.seeds)}" for n in (*own, *twins))
        + f"), {caches.experiment(own[0]).experiment.measurement} mode."
        + (_threshold_note(taus) if "validated" in (rule, w.twin_rule) else ""),
    ]
    return lines


def fusion_markdown(caches: Mapping[str, Caches]) -> list[str]:
    """Beyond eq. (6) as written, per world: scene 1 in pipeline mode under the expected-gain
    utility (:func:`utility_pipeline_markdown`), then fusion under each utility in model mode
    (the ``fusion`` preset, :func:`~.sensitivity.fusion_table_markdown`)."""
    from .sensitivity import fusion_table_markdown

    lines = [
        "## Beyond eq. (6) as written: each sensor's expected entropy reduction (`active-gain`)",
        "",
        *utility_pipeline_markdown(caches),
        "",
        "Median [IQR] over seeds, the world's own rule; the lawnmower's episodes do not depend on the utility "
        "(its seeds 0-2 are the same episodes in both columns). `active-gain` sums, per voxel, each sensor's "
        "expected entropy reduction from one look (`litterlab.planning.active`), so a voxel no look can resolve "
        "counts for nothing; eq. (6) as written scores the entropy of every voxel in the frustum.",
        "",
        "Fusion under each utility, model mode (`litterlab sweep --preset fusion --world WORLD`; z_i drawn from "
        "the world's tables under its own rule, every frame afresh):",
        "",
    ]
    for w, c in caches.items():
        rows = c.preset("fusion")
        lines += [f"The {w} world ({len({r['seed'] for r in rows})} seeds):", "", fusion_table_markdown(rows), ""]
    lines.append(
        "`active-paper` is eq. (6) as written (the paper's), `active` counts only voxels where a sensor's tables "
        "inform, `active-gain` each sensor's expected entropy reduction. Ratios of medians; never: only the "
        f"numerator never found everything within {MAX_DISTANCE:.0f} m; 0: only the denominator never did."
    )
    return lines


def utility_pipeline_markdown(caches: Mapping[str, Caches]) -> list[str]:
    """Scene 1's two experiments in pipeline mode under each world's planner (eq. 6 as written)
    and under each utility twin (:data:`~.our_runs.UTILITY_EXPERIMENTS`), per world."""
    from .our_runs import UTILITY_EXPERIMENTS, UTILITY_TWINS, twin_name

    own = UTILITY_TWINS
    pairs = [own, *(tuple(twin_name(n, u) for n in own) for u in UTILITY_EXPERIMENTS)]
    return _twin_columns(caches, pairs, lambda exp, w: f"`{exp.runs[0].planner_name(w)}`")


def evidence_markdown(caches: Mapping[str, Caches]) -> list[str]:
    """Beyond eq. (1) counted frame by frame, per world: scene 1's two experiments in pipeline
    mode with each look counted once (:data:`~.our_runs.EVIDENCE_EXPERIMENTS`) beside the
    paper's count."""
    from .our_runs import EVIDENCE_EXPERIMENTS, twin_name

    own = tuple(next(iter(EVIDENCE_EXPERIMENTS.values())))  # the paper's count of the same experiments
    pairs = [own, *(tuple(twin_name(n, e) for n in twins) for e, twins in EVIDENCE_EXPERIMENTS.items())]
    return [
        "## Beyond eq. (1) frame by frame: each look counted once (`--evidence look`)",
        "",
        *_twin_columns(caches, pairs, lambda exp, w: f"evidence `{exp.evidence}`"),
        "",
        "Median [IQR] over seeds, the world's own rule and planner, its shipped detectors, tables and T (inferred "
        "with frames counted one by one, not refitted). `frame` is the paper's eq. (1) every frame; `look` takes "
        "a voxel's frames from one table cell on consecutive samples as one look and adds the mean of their "
        "log-likelihood ratios (README, Counting looks, not frames).",
    ]


def _twin_columns(caches: Mapping[str, Caches], pairs: Sequence[Sequence[str]], name) -> list[str]:
    """Per world, a table of scene 1's rows (:func:`_scene1_column`) with one column per pair of
    experiments, each headed by ``name(experiment, world)``, its experiments and its seeds."""
    lines = []
    for w, c in caches.items():
        cols = [_scene1_column(c, pair) for pair in pairs]
        heads = []
        for pair in pairs:
            exp = c.experiment(pair[0]).experiment
            seeds = "/".join(dict.fromkeys(str(len(c.experiment(n).experiment.seeds)) for n in pair))
            heads.append(f"{name(exp, w)} (`{pair[0]}`, `{pair[1]}`), {seeds} seeds")
        lines += [
            f"The {w} world, pipeline mode:",
            "",
            "| quantity | " + " | ".join(heads) + " |",
            "|---|" + "---|" * len(pairs),
            *(f"| {col[0][0]} | " + " | ".join(r[2] for r in col) + " |" for col in zip(*cols, strict=True)),
            "",
        ]
    return lines[:-1]


def _ratio_text(x: float) -> str:
    return f"{x:.2f}" if np.isfinite(x) else "never"


def _per_seed(ratios: np.ndarray, num: np.ndarray, den: np.ndarray) -> str:
    """Per-seed ratios, "neither" where neither run found everything (the stats' tie of 1)."""
    return ", ".join(
        "neither" if not (np.isfinite(a) or np.isfinite(b)) else _ratio_text(x)
        for x, a, b in zip(ratios, num, den, strict=True)
    )


def _quartile_text(q: tuple[float, float, float]) -> str:
    q1, med, q3 = (_ratio_text(x) for x in q)
    return f"{med} [{q1}, {q3}]"


def held_out_markdown(caches: Caches) -> list[str]:
    """The paper world's held-out random layouts (:mod:`.held_out`): per layout and pooled."""
    from .held_out import held_out_ratios, pooled
    from .settings import HELD_OUT_SEEDS

    rows = held_out_ratios(caches)
    n = len(HELD_OUT_SEEDS)
    lines = [
        "## The paper world on held-out random layouts (predictions of the fitted T)",
        "",
        "| layout | objects | active / lawnmower, per seed | fused / best single, per seed "
        "| seeds finding all: active, lawnmower, fused, sonar, camera |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        f, d = r.all_found, r.distances
        lines.append(
            f"| random-{r.layout} | {r.n_objects} | "
            + _per_seed(r.active_over_lawnmower, d["active"], d["lawnmower"])
            + " | "
            + _per_seed(r.fused_over_best_single, d["fused"], r.best_single)
            + f" | {f['active']}, {f['lawnmower']}, {f['fused']}, {f['sonar']}, {f['camera']} (of {n}) |"
        )
    lines += [
        f"| all {len(rows)} layouts x {n} seeds: median [IQR] | | "
        f"{_quartile_text(pooled(rows, 'active_over_lawnmower'))} "
        f"| {_quartile_text(pooled(rows, 'fused_over_best_single'))} | |",
        "",
        "Distance to find every object, the paper world's pipeline mode, the planner and curves of "
        "scene 1 (active: 6 m grid; fused and the singles: 3 m grid); best single: the better of sonar alone and "
        "camera alone on the same seed. The paper's scene-1 values: 27 / 110 = 0.25, and about 0.5. "
        "never: only the numerator never found everything within "
        f"{MAX_DISTANCE:.0f} m; 0.00: only the denominator never did; neither: both never did (a tie, 1, "
        "in the pooled quartiles). Layouts: `Scene.random` seeds "
        "declared before the T fit (`experiments.settings.HELD_OUT_LAYOUTS`).",
    ]
    return lines


def _rule_text(rule: str, report: dict) -> str:
    return f"validated ({report['validated_threshold']:g})" if rule == "validated" else rule


def detection_markdown(caches: Caches, world: str) -> list[str]:
    """``world``'s detectors on its test split under the detection rules (:func:`~.detection.rule_report`)."""
    lines = [
        f"## The {world} world's detectors on its test split, under the detection rules",
        "",
        "| sensor | rule | AP50 per class | kept per frame | false alarms per frame on clutter "
        "| on bare floor | on clutter, frames with clutter in view |",
        "|---|---|---|---|---|---|---|",
    ]
    for sensor in ("camera", "sonar"):
        r = caches.rules(sensor)
        for t, per_rule in r["by_temperature"].items():
            for rule, x in per_rule.items():
                fa, fc = x["false_alarms_per_frame"], x["false_alarms_per_frame_with_clutter"]
                shipped = " (the world's)" if float(t) == r["temperature"] else ""
                lines.append(
                    f"| {sensor}, T = {t}{shipped} | {_rule_text(rule, r)} | "
                    + ", ".join(f"{c} {ap:.3f}" for c, ap in x["ap50"].items())
                    + " "
                    f"| {x['kept_per_frame']:.3f} | {fa['on_clutter']:.3f} | {fa['on_floor']:.3f} "
                    f"| {fc['on_clutter']:.3f} |"
                )
    lines += [
        "",
        "Kept: class score (paper) or litter confidence (litter) >= 0.8 at that T (the world's and T = 1); "
        "validated: litter confidence >= the threshold chosen on the validation split at the world's T "
        "(`litterlab.detect.thresholds`), reported at that T. "
        "A false alarm is a kept "
        "detection matching no object at IoU >= 0.5 (of its class under the paper's rule); it is on clutter when "
        "at least half its pixels lie on a rock or shell patch. AP50 ranks detections by the rule's confidence. "
        + (
            "Test frames carry natural clutter at 0 to 0.04 items per m² (`litterlab.sim.datasets`)."
            if worlds.get(world).clutter
            else "The paper world's test frames carry no natural clutter."
        ),
    ]
    return lines
