"""Sensitivity figures the paper lacks, drawn from the preset sweeps (``litterlab sweep --preset``).

``sensitivity_alpha``: distance to find all against alpha; ``sensitivity_bounds``: the same over
``(b_lo, b_hi)``; ``random_layouts``: active against lawnmower on 20 random layouts;
``reach_advantage``: active's advantage as the sonar's reach grows; ``planner_comparison`` and
``planner_found_curves``: the planners beyond the paper; ``fusion_planners``: the fusion figure
(3 m grid, scene 1) under each of eq. (6)'s three utilities, in both worlds. All in model mode, from the committed
tables ``data/worlds/WORLD/results/sensitivity_*.csv`` (rerun or completed when missing); the summaries are
:mod:`litterlab.experiments.sensitivity`'s.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ...experiments.caches import Caches
from ...experiments.sensitivity import (
    FUSION_SETS,
    UTILITY_NAMES,
    active_planner,
    alpha_curves,
    found_curves,
    fusion_table,
    group,
    planner_table,
    ratio_by,
)
from ...experiments.settings import MAX_DISTANCE
from ...experiments.stats import quartiles
from ..plots import COLORS, LINESTYLES, new_figure
from .registry import register


def _show(d: np.ndarray) -> np.ndarray:
    """Distances for plotting: never-found drawn at the cap."""
    return np.where(np.isfinite(d), d, MAX_DISTANCE)


@register("sensitivity_alpha", "Distance to find all against alpha, per sonar reach and sensor set (model mode)")
def fig_alpha(caches: Caches) -> Figure:
    curves = alpha_curves(caches.preset("alpha"))
    reaches = sorted({k[0] for k in curves}, reverse=True)
    fig, axes = new_figure(len(reaches), height=2.9, sharey=True)
    colors = {"scene1": COLORS["active"], "scene2": "#CC79A7", "random layouts": "#7f7f7f"}
    for ax, reach in zip(axes, reaches, strict=True):
        for (r, sensors, fam), c in sorted(curves.items()):
            if r != reach:
                continue
            x = c["alpha"] + 1.0
            ls = "-" if sensors == "camera+sonar" else "--"
            ax.plot(x, _show(c["q"][:, 1]), ls, marker="o", ms=3, color=colors[fam], label=f"{fam}, {sensors}")
            ax.fill_between(x, _show(c["q"][:, 0]), _show(c["q"][:, 2]), color=colors[fam], alpha=0.12, lw=0)
        ax.axvline(6.0, color="0.4", ls=":", lw=1)
        ax.set(xscale="log", xlabel="alpha + 1", title=f"sonar reach {reach:g} m")
    axes[0].set_ylabel("distance to find all (m)\n(median, IQR; top = never)")
    axes[0].annotate(
        "paper: alpha = 5",
        (6.0, 0.97),
        xycoords=("data", "axes fraction"),
        fontsize=8,
        color="0.35",
        xytext=(3, -10),
        textcoords="offset points",
    )
    axes[-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # clear of the data and the note
    fig.suptitle(
        f"Sensitivity to alpha (eq. 6), {caches.world} world, model mode, 3 seeds per layout; "
        "solid: camera + sonar, dashed: sonar alone"
    )
    return fig


@register("sensitivity_bounds", "Distance to find all over the exploitation interval (b_lo, b_hi) (model mode)")
def fig_bounds(caches: Caches) -> Figure:
    rows = caches.preset("bounds")
    g = group(rows, "alpha", "b_lo", "b_hi")
    alphas = sorted({k[0] for k in g})
    los = sorted({k[1] for k in g})
    his = sorted({k[2] for k in g})
    fig, axes = new_figure(len(alphas), height=2.7)
    vmax = max(_show(np.array([quartiles(d)[1] for d in g.values()])))
    for ax, a in zip(axes, alphas, strict=True):
        grid = np.full((len(los), len(his)), np.nan)
        for i, lo in enumerate(los):
            for j, hi in enumerate(his):
                if (a, lo, hi) in g:
                    grid[i, j] = _show(np.array([quartiles(g[a, lo, hi])[1]]))[0]
        im = ax.imshow(grid, origin="lower", cmap="viridis_r", vmin=0, vmax=vmax, aspect="auto")
        for i in range(len(los)):
            for j in range(len(his)):
                if np.isfinite(grid[i, j]):
                    ax.text(j, i, f"{grid[i, j]:.0f}", ha="center", va="center", fontsize=8, color="w")
        ax.set_xticks(range(len(his)), [f"{h:g}" for h in his])
        ax.set_yticks(range(len(los)), [f"{lo:g}" for lo in los])
        ax.set(xlabel="b_hi", ylabel="b_lo", title=f"alpha = {a:g}")
        ax.grid(False)
    fig.colorbar(im, ax=axes, label="median distance to find all (m)", shrink=0.85)
    reach = ", ".join(f"{r:g}" for r in sorted({r["sonar_reach"] for r in rows}))
    n_seeds = len({r["seed"] for r in rows})
    fig.suptitle(
        f"Scene 1, {caches.world} world, sonar reach {reach} m, model mode, {n_seeds} seeds (paper: [0.7, 0.95])"
    )
    return fig


@register("random_layouts", "Active vs lawnmower on 20 random layouts (model mode)")
def fig_layouts(caches: Caches) -> Figure:
    rows = caches.preset("layouts")
    g = group(rows, "scene", "planner", "sonar_reach")
    active = active_planner(rows)
    scenes = sorted({k[0] for k in g}, key=lambda s: int(s.split(":")[1]))
    reaches = sorted({k[2] for k in g}, reverse=True)
    fig, (ax,) = new_figure(1, span="column", height=3.6)
    top = 0.0
    notes = []
    for reach, color in zip(reaches, plt_colors(len(reaches)), strict=True):
        act = _show(np.array([quartiles(g[s, active, reach])[1] for s in scenes]))
        lawn = _show(np.array([quartiles(g[s, "lawnmower", reach])[1] for s in scenes]))
        top = max(top, act.max(), lawn.max())
        ax.scatter(lawn, act, s=26, color=color, edgecolors="k", linewidths=0.4, label=f"sonar reach {reach:g} m")
        notes.append(
            f"{reach:g} m: shorter {(act < lawn).sum()}, tied {(act == lawn).sum()}, longer {(act > lawn).sum()}"
        )
    top *= 1.05
    ax.plot([0, top], [0, top], color="0.5", lw=0.8, ls="--", label="equal")
    ax.set(
        xlim=(-1, top),
        ylim=(-1, top),
        xlabel="lawnmower: distance to find all (m)",
        ylabel="active: distance to find all (m)",
        aspect="equal",
    )
    ax.set_title(
        f"{caches.world} world, one point per layout, median of 3 seeds\nactive " + ";\n".join(notes), fontsize=7
    )
    ax.legend(loc="upper left")
    return fig


@register("reach_advantage", "Active's advantage over the lawnmower against sonar reach (model mode)")
def fig_reach(caches: Caches) -> Figure:
    rows = caches.preset("reach")
    ratios = ratio_by(rows, "sonar_reach")
    scenes = sorted({k[0] for k in ratios}, key=lambda s: (s.startswith("random"), s))
    fig, (ax,) = new_figure(1, height=3.0)
    for s in scenes:
        reach = sorted(k[1] for k in ratios if k[0] == s)
        y = [ratios[s, r] for r in reach]
        style = {"lw": 2.0} if not s.startswith("random") else {"lw": 0.9, "alpha": 0.6}
        ax.plot(reach, y, marker="o", ms=3, label=s, **style)
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set(
        xlabel="sonar reach (m): calibrated tables cut beyond",
        ylabel="active / lawnmower\n(median distance to find all)",
    )
    ax.set_ylim(bottom=0)
    ax.legend(ncol=2, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=6.5)
    ax.set_title(
        f"{caches.world} world. Below 1: active search wins (0: the lawnmower never found all in 150 m); 3 seeds"
    )
    return fig


@register(
    "planner_comparison", "eq. (6), informative eq. (6) and distance-aware planners vs the lawnmower (model mode)"
)
def fig_planners(caches: Caches) -> Figure:
    rows = caches.preset("planners")
    table = planner_table(rows)
    n_seeds = len({r["seed"] for r in rows})
    planners = sorted({p for p, _ in table} - {"lawnmower"})
    reaches = sorted({r for _, r in table})
    fig, (ax,) = new_figure(1, height=3.0)
    width = 0.8 / len(planners)
    for k, p in enumerate(planners):
        x = np.arange(len(reaches)) + (k - (len(planners) - 1) / 2) * width
        y = np.array([table[p, r]["median_ratio"] for r in reaches])
        cap = 1.5  # a median that never finished is drawn at the cap, marked "never"
        ax.bar(x, np.minimum(y, cap), width, label=p, hatch=["//" if yi > cap else "" for yi in y])
        for xi, r, yi in zip(x, reaches, y, strict=True):
            if table[p, r]["worse"]:
                # white on a bar, black where the bar is too short to hold it (a ratio of 0)
                colour = "w" if min(yi, cap) >= 0.12 else "k"
                ax.text(xi, 0.02, f"{table[p, r]['worse']}!", ha="center", fontsize=7, color=colour)
            if yi > cap:
                ax.text(xi, cap + 0.03, "never", ha="center", va="bottom", fontsize=6, rotation=90)
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set_ylim(0, 1.8)
    ax.set_xticks(np.arange(len(reaches)), [f"{r:g} m" for r in reaches])
    n = next(iter(table.values()))["layouts"]
    ax.set(xlabel="sonar reach", ylabel="distance to find all,\nrelative to the lawnmower")
    ax.set_title(
        f"{caches.world} world: median over {n} layouts (scene 1, scene 2, 10 random), {n_seeds} seeds each\n"
        "'n!': worse than the lawnmower on n layouts; hatched: never found all within 150 m",
        fontsize=8,
    )
    ax.legend(fontsize=7, ncol=2)
    return fig


@register("planner_found_curves", "Objects found against distance on scene 1 for every planner, per sonar reach")
def fig_planner_curves(caches: Caches) -> Figure:
    rows = caches.preset("planners")
    grid = np.linspace(0.0, MAX_DISTANCE, 301)
    curves = found_curves([r for r in rows if r["scene"] == "scene1"], grid)
    reaches = sorted({k[1] for k in curves})
    planners = sorted({k[0] for k in curves}, key=lambda p: (p == "lawnmower", p))
    fig, axes = new_figure(len(reaches), height=2.7, sharey=True)
    colors = dict(zip(planners, plt_colors(len(planners)), strict=True))
    for ax, reach in zip(axes, reaches, strict=True):
        drawn: dict[str, np.ndarray] = {}
        for p in planners:
            q = curves[p, reach, "scene1"]
            ls = "--" if p == "lawnmower" else "-"
            # A median drawn exactly over an earlier one hides it: the legend names the hidden one.
            twin = next((o for o, m in drawn.items() if np.array_equal(m, q[1])), None)
            drawn[p] = q[1]
            label = p if twin is None else f"{p} (same as {twin})"
            ax.step(grid, q[1], where="post", color=colors[p], ls=ls, lw=1.5, label=label)
            ax.fill_between(grid, q[0], q[2], step="post", color=colors[p], alpha=0.12, lw=0)
        ax.set(xlabel="distance travelled (m)", title=f"sonar reach {reach:g} m", xlim=(0, 100))
    axes[0].set_ylabel("objects found (median, IQR)")
    axes[-1].legend(fontsize=6.5, loc="lower right")
    n_seeds = len({r["seed"] for r in rows})
    fig.suptitle(f"Scene 1, {caches.world} world, model mode, {n_seeds} seeds per planner and reach")
    return fig


@register(
    "fusion_planners",
    "Fused vs each sensor alone under eq. (6) as written, informative and gain, 3 m grid, scene 1 (model mode)",
)
def fig_fusion_planners(caches: Caches) -> Figure:
    rows = [r for r in caches.preset("fusion") if r["scene"] == "scene1"]
    grid = np.linspace(0.0, MAX_DISTANCE, 301)
    curves = found_curves(rows, grid, keys=("planner", "sensors"))
    table = fusion_table(rows)
    fig, axes = new_figure(len(table), height=2.8, sharey=True)
    n = max(int(r["n_objects"]) for r in rows)
    for ax, (planner, t) in zip(axes, table.items(), strict=True):
        for sensors, lab in FUSION_SETS.items():
            q = curves[planner, sensors]
            done = f"{t['finished'][lab]}/{t['seeds']}"
            ax.step(grid, q[1], where="post", color=COLORS[lab], ls=LINESTYLES[lab], lw=1.5, label=f"{lab} ({done})")
            ax.fill_between(grid, q[0], q[2], step="post", color=COLORS[lab], alpha=0.12, lw=0)
        ratio = t["fused_over_best"]
        verdict = f"fused / better single {ratio:.2f}" if np.isfinite(ratio) else "fused never finds all"
        ax.set(xlabel="distance travelled (m)", xlim=(0, MAX_DISTANCE), ylim=(-0.3, n + 0.5))
        ax.set_title(f"{planner}: {UTILITY_NAMES.get(planner, planner)}\n{verdict}", fontsize=8)
        ax.legend(fontsize=6.5, loc="lower right", title="seeds finding all", title_fontsize=6.5)
    axes[0].set_ylabel("objects found (median, IQR)")
    fig.suptitle(
        f"Fusion under each utility: scene 1, 3 m grid, {caches.world} world, model mode, "
        f"{len({r['seed'] for r in rows})} seeds (paper: fused about 2x faster)"
    )
    return fig


def plt_colors(n: int) -> list:
    """``n`` distinct colours from matplotlib's default cycle."""
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    return [cycle[k % len(cycle)] for k in range(n)]
