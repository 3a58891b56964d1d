"""The paper's experiment figures (Figs. 5-10): sensor tables, found-vs-distance, trajectories."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...detect.rules import DETECTION_THRESHOLD
from ...experiments.caches import Caches
from ...experiments.our_runs import Results, twin_name, twin_of
from ...experiments.paper_numbers import PAPER_FUSION_SPEEDUP, PAPER_POINTS, speedup_text
from ...experiments.stats import count_text, false_find_quartiles, found_stats, quartiles
from ...mapping.observe import DEFAULT_EVIDENCE
from ...mapping.sensor_models import SensorModel
from ...world import worlds
from ...world.scene import Scene
from ..plots import (
    COLORS,
    LINESTYLES,
    new_figure,
    plot_found_band,
    plot_found_vs_distance,
    plot_paper_points,
    plot_scene,
    plot_sensor_table,
    plot_trajectory,
)
from .registry import register


def _source_note(res: Results) -> str:
    t = res.tables
    sonar, camera = t.get("sonar", "?"), t.get("camera", "?")
    tables = "" if sonar == camera == "calibrated" else f", sonar {sonar}, camera {camera} tables"
    exp = res.experiment
    setting = "".join(f", {n} at T = {t:g}" for n, t in exp.temperatures)
    rule = "" if exp.rule == "paper" else f", {exp.rule} rule"
    own = worlds.get(exp.world).planner
    planners = dict.fromkeys(r.planner_name(exp.world) for r in exp.runs if r.planner != "lawnmower")
    planner = "".join(f", {p}" for p in planners if p != own)
    evidence = "" if exp.evidence == DEFAULT_EVIDENCE else f", evidence {exp.evidence}"
    return (
        f"{exp.world} world, {exp.measurement} mode{tables}{setting}{rule}{planner}{evidence}, {len(exp.seeds)} seeds"
    )


def _fusion_note(st: dict[str, dict]) -> str:
    """Ours beside the paper's fusion claim: each single sensor's median over the fused one's
    (``st``: :func:`found_stats` of the experiment), in words where one never finds all."""
    paper = f"paper: fused about {PAPER_FUSION_SPEEDUP:g}x faster than either alone; here: "
    if not any(np.isfinite(st[lab]["median"]) for lab in ("fused", "sonar", "camera")):
        return paper + "no median finds all"  # ties by the stats convention (1.00x), not speed-ups
    fused = st["fused"]["median"]
    if not any(np.isfinite(st[lab]["median"]) for lab in ("sonar", "camera")):
        return paper + "neither sensor alone finds all"  # one phrase: the two would crowd the titles beside it
    parts = []
    for lab in ("sonar", "camera"):
        single = st[lab]["median"]
        t = speedup_text(single, fused, lab)
        parts.append(f"speed-up over {lab} {t}" if np.isfinite(single) and np.isfinite(fused) else t)
    return paper + "; ".join(dict.fromkeys(parts))  # "neither finds all" once


def _curve_label(res: Results, label: str) -> str:
    """A curve's legend entry: its label, and in pipeline mode its false finds at the end over
    seeds, median [IQR] (beyond the paper: places past b_hi holding no litter). The model modes
    draw every floor voxel's false alarms from the tables, so theirs say nothing."""
    q = false_find_quartiles(e.false_finds for e in res.episodes[label])
    if res.experiment.measurement != "pipeline" or q is None:
        return label
    return f"{label} (false finds {count_text(q)})"


def _view_top(res: Results, axis: str) -> float:
    """Where a found panel's ``axis`` (``"distance"`` or ``"time"``) ends: where the slowest
    curve's upper quartile has found everything, with 10 % to spare, or, where one never does, at
    the longest episode's end, so the time view shows what the distance view shows."""
    end = max(getattr(r, axis) for eps in res.episodes.values() for r in eps)
    q3 = (quartiles(getattr(r, f"{axis}_all_found") for r in eps)[2] for eps in res.episodes.values())
    return min(end, 1.1 * max(q3))


def _found_figure(res: Results, title: str) -> Figure:
    fig, (a, b, c) = new_figure(3, height=2.95)
    points = PAPER_POINTS.get(twin_of(res.experiment.name), {})  # a twin: the same scene
    top = max([_view_top(res, "distance"), *(1.05 * d for pts in points.values() for d, _ in pts)])
    # The time view: the same episodes against mission time (turns at their rate included).
    t_top = _view_top(res, "time")
    for run in res.experiment.runs:
        eps, color, ls = res.episodes[run.label], COLORS[run.label], LINESTYLES[run.label]
        plot_found_vs_distance(a, eps[0], color=color, label=_curve_label(res, run.label), ls=ls)
        plot_found_band(b, eps, color=color, max_distance=top, ls=ls)
        plot_found_band(c, eps, color=color, max_distance=t_top, ls=ls, axis="time")
    for label, pts in points.items():
        for ax in (a, b):
            dist, count = (list(k) for k in zip(*pts, strict=True))
            plot_paper_points(ax, dist, count, label=f"paper: {label}", mec=COLORS[label])
    n = len(res.experiment.make_scene().objects)
    for ax, sub in ((a, f"single run (seed {res.experiment.seeds[0]})"), (b, "median and IQR over seeds")):
        ax.set_xlabel("distance travelled (m)")
        ax.set_title(sub)
        ax.set_xlim(0, top)
    c.set_xlabel("mission time (s, turns included)")
    c.set_title("the same, against time")
    c.set_xlim(0, t_top)
    for ax in (a, b, c):
        ax.set_ylim(-0.3, n + 0.5)
    a.set_ylabel("objects found")
    # One legend under the panels: inside them it covered curves and the paper's points (the
    # lawnmower's 4 at 27 m in panel b); the lines mean the same in all three.
    handles, labels = a.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), frameon=False)
    # The fusion claim across the top: in panel b's title it crowded the medians it speaks of.
    fusion = f"\n{_fusion_note(found_stats(res.episodes))}" if "fused" in res.episodes else ""
    fig.suptitle(f"{title}\n({_source_note(res)}){fusion}")
    return fig


def _register_found(
    name: str, caption: str, experiment: str, title: str, worlds: tuple[str, ...] = ("paper", "seabed")
) -> None:
    """Register a found-vs-distance figure of one experiment, drawn for ``worlds``."""

    def draw(caches: Caches) -> Figure:
        return _found_figure(caches.experiment(experiment), title)

    register(name, caption, worlds)(draw)


_register_found(
    "active_vs_lawnmower",
    "Active mapping vs lawnmower, both sensors, scene 1 (paper Fig. 7)",
    "scene1_active_vs_lawnmower",
    "Active mapping vs lawnmower, camera + sonar, scene 1",
)


@register("trajectories", "UUV trajectories of the two strategies over scene 1 (paper Fig. 8)")
def fig_trajectories(caches: Caches) -> Figure:
    res = caches.experiment("scene1_active_vs_lawnmower")
    fig, (ax,) = new_figure(1, span="column", height=4.2)
    plot_scene(ax, Scene.paper("scene1"))
    for run in res.experiment.runs:
        ep = res.episodes[run.label][0]
        plot_trajectory(
            ax,
            ep,
            color=COLORS[run.label],
            ls=LINESTYLES[run.label],
            label=(
                f"{run.label}: all found at {ep.distance_all_found:.1f} m"
                if np.isfinite(ep.distance_all_found)
                else f"{run.label}: {ep.n_found} of {ep.n_objects} found in {ep.distance:.0f} m"
            ),
        )
    fig.legend(loc="outside lower center", ncol=1, frameon=False)
    ax.set_title(f"Trajectories, seed {res.experiment.seeds[0]}\n({_source_note(res)})")
    return fig


_register_found(
    "active_comparison",
    "Fused vs single-sensor active mapping, 3 m grid, scene 1 (paper Fig. 9)",
    "scene1_sensor_sets",
    "Active mapping: fused vs sonar-only vs camera-only, 3 m grid",
)
_register_found(
    "scene2_active_vs_lawnmower",
    "Active mapping vs lawnmower on the second scenario (paper Fig. 10)",
    "scene2_active_vs_lawnmower",
    "Active mapping vs lawnmower, scene 2 (clusters along the top)",
)


def _table_figure(sensor: str, world: str, rule: str | None = None) -> Figure:
    m = SensorModel.load(sensor, rule, world=world)
    counts = m.counts_tp
    fig, axes = new_figure(3 if counts is not None else 2, height=2.4)
    plot_sensor_table(axes[0], m, "tp")
    info = m.tp_table != m.fp_table
    top = max(0.05, float(np.ceil(m.fp_table[info].max() * 20) / 20)) if info.any() else 1.0
    plot_sensor_table(axes[1], m, "fp", vmax=top)
    axes[0].set_title(r"true positive $\hat t$")
    axes[1].set_title(rf"false alarm $\hat f$ (scale 0 to {top:g})")
    if counts is not None:
        im = axes[2].pcolormesh(m.range_edges, np.degrees(m.bearing_edges), counts.T, cmap="Greys", shading="flat")
        fig.colorbar(im, ax=axes[2], label="target-present frames per bin")
        axes[2].set(xlabel="range (m)", ylabel="bearing (deg, + port)", title="samples behind each bin")
        axes[2].grid(False)
    note = f", T = {m.meta.get('temperature')}, {m.meta.get('n_frames')} frames" if m.source == "calibrated" else ""
    head = f"{sensor} sensor model, {world} world"
    if rule is not None:  # a second line: the one-line title would not fit the width
        head += f", {rule} rule (threshold {m.meta.get('threshold')})\n"
    fig.suptitle(f"{head} ({m.source} tables{note}); grey: no information")
    return fig


@register("cam_heatmap", "Camera sensor model over range and bearing (paper Fig. 5)")
def fig_cam_heatmap(caches: Caches) -> Figure:
    return _table_figure("camera", caches.world)


@register("sonar_heatmap", "Sonar sensor model over range and bearing (paper Fig. 6)")
def fig_sonar_heatmap(caches: Caches) -> Figure:
    return _table_figure("sonar", caches.world)


def _twin_worlds(rule: str) -> tuple[str, ...]:
    """The worlds whose scene-1 twins run under ``rule`` (:attr:`~litterlab.world.worlds.World.twin_rule`)."""
    return tuple(w for w in worlds.names() if worlds.get(w).twin_rule == rule)


#: The rules the worlds' scene-1 twins run under, each once.
_TWIN_RULES = tuple(dict.fromkeys(worlds.get(w).twin_rule for w in worlds.names()))
#: How a twin's figures name its rule: in full, and short for the longer title.
_TWIN_WORDS = {
    "validated": ("validated detection thresholds", "validated thresholds"),
    "litter": (f"the litter confidence >= {DETECTION_THRESHOLD:g}", f"litter confidence >= {DETECTION_THRESHOLD:g}"),
    "paper": (f"the class score >= {DETECTION_THRESHOLD:g}", f"class score >= {DETECTION_THRESHOLD:g}"),
}

# Beyond the paper, in both worlds: scene 1 again under the world's other rule (World.twin_rule:
# the validated threshold per sensor, litterlab.detect.thresholds, beside a fixed 0.8), with
# that rule's tables; each figure drawn in the worlds whose twins run under its rule.
for _rule in _TWIN_RULES:
    _register_found(
        f"active_vs_lawnmower_{_rule}",
        f"Active mapping vs lawnmower, scene 1, the {_rule} rule (beyond the paper)",
        twin_name("scene1_active_vs_lawnmower", _rule),
        f"Active mapping vs lawnmower, scene 1, {_TWIN_WORDS[_rule][0]}",
        worlds=_twin_worlds(_rule),
    )
    _register_found(
        f"active_comparison_{_rule}",
        f"Fused vs single-sensor active mapping, 3 m grid, the {_rule} rule (beyond the paper)",
        twin_name("scene1_sensor_sets", _rule),
        f"Active mapping: fused vs sonar-only vs camera-only, 3 m grid, {_TWIN_WORDS[_rule][1]}",
        worlds=_twin_worlds(_rule),
    )

_register_found(
    "active_vs_lawnmower_gain",
    "Active mapping (expected-gain utility, beyond the paper) vs lawnmower, scene 1",
    twin_name("scene1_active_vs_lawnmower", "gain"),
    "Active mapping (active-gain) vs lawnmower, camera + sonar, scene 1",
)
_register_found(
    "active_comparison_gain",
    "Fused vs single-sensor active mapping, 3 m grid, the expected-gain utility (beyond the paper)",
    twin_name("scene1_sensor_sets", "gain"),
    "Active mapping (active-gain): fused vs sonar-only vs camera-only, 3 m grid",
)
_register_found(
    "active_vs_lawnmower_look",
    "Active mapping vs lawnmower, scene 1, each look counted once (beyond the paper)",
    twin_name("scene1_active_vs_lawnmower", "look"),
    "Active mapping vs lawnmower, camera + sonar, scene 1, looks counted instead of frames",
)
_register_found(
    "active_comparison_look",
    "Fused vs single-sensor active mapping, 3 m grid, each look counted once (beyond the paper)",
    twin_name("scene1_sensor_sets", "look"),
    "Active mapping, looks counted instead of frames: fused vs sonar-only vs camera-only, 3 m grid",
)


def _register_twin_tables(sensor: str, name: str, rule: str) -> None:
    """Register figure ``name``: the ``sensor``'s tables under the twins' ``rule``."""

    def draw(caches: Caches) -> Figure:
        return _table_figure(sensor, caches.world, rule)

    register(name, f"The {sensor}'s tables under the {rule} rule (beyond the paper)", _twin_worlds(rule))(draw)


for _rule in _TWIN_RULES:
    _register_twin_tables("sonar", f"sonar_heatmap_{_rule}", _rule)
    _register_twin_tables("camera", f"cam_heatmap_{_rule}", _rule)
