"""``held_out_layouts``: the paper world's two findings on five random layouts the T fit never saw
(beyond the paper; :mod:`litterlab.experiments.held_out`)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...experiments.caches import Caches
from ...experiments.held_out import held_out_ratios, pooled
from ..plots import new_figure
from .registry import register

#: Where a run that never found everything is drawn (the top of the log axis), and the axis' range.
NEVER_AT, FLOOR = 4.0, 0.02


@register(
    "held_out_layouts",
    "The paper world on five held-out random layouts: active / lawnmower and fused / best single, per seed",
    worlds=("paper",),
)
def fig_held_out_layouts(caches: Caches) -> Figure:
    rows = held_out_ratios(caches)
    fig, axes = new_figure(2, height=2.6)
    panels = (
        ("active_over_lawnmower", "active / lawnmower", 27.0 / 110.0, "paper, scene 1: 27 / 110"),
        ("fused_over_best_single", "fused / best single (3 m grid)", 0.5, "paper: about 0.5"),
    )
    for ax, (what, label, paper, paper_label) in zip(axes, panels, strict=True):
        for k, r in enumerate(rows):
            x = np.asarray(getattr(r, what), dtype=float)
            shown = np.clip(np.where(np.isfinite(x), x, NEVER_AT), FLOOR, NEVER_AT)
            jitter = np.linspace(-0.12, 0.12, x.size)
            ax.scatter(k + jitter, shown, s=14, color="C0", marker="o", zorder=3)
        q1, med, q3 = pooled(rows, what)
        ax.axhline(min(med, NEVER_AT), color="C0", lw=1.0, label=f"median {med:.2f} [{q1:.2f}, {q3:.2f}]")
        ax.axhline(paper, color="k", ls="--", lw=0.8, label=paper_label)
        ax.axhline(1.0, color="0.6", lw=0.6)
        ax.set_yscale("log")
        ax.set_ylim(FLOOR, NEVER_AT * 1.3)
        ax.set_xticks(range(len(rows)), [f"random-{r.layout}" for r in rows], rotation=30, fontsize=6)
        ax.set(ylabel=label)
        ax.legend(fontsize=6, loc="lower right")
    axes[0].set_title(
        f"each dot a seed; top edge: {NEVER_AT:g} or more, or the numerator never found all;\n"
        f"bottom edge: {FLOOR:g} or less (0: the numerator found all at 0 m)",
        fontsize=7,
    )
    fig.suptitle("The paper world on held-out layouts (pipeline mode; predictions, not fitted)")
    return fig
