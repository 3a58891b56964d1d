"""``claims_map``: where the paper's two findings hold, over the worlds and temperature.

Drawn from :func:`litterlab.experiments.claims.load_claims` (model mode, one set of tables per
cell): each panel is a ratio of medians on the ((world, clutter density), T) grid, the paper's
value and the issue's target named in its title, one row of panels per detection rule (the
paper's first), the paper's world at its T ringed.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ...detect.rules import DEFAULT_RULE
from ...experiments.caches import Caches
from ...experiments.claims import claims_grid
from ..plots import new_figure
from .registry import register

#: Beyond the paper's figures: drawn for the paper's world only.
PAPER_ONLY = ("paper",)

#: Per panel: (grid key, title with the paper's value and the target, target, colour-scale top,
#: what a ratio of 0 and of inf mean there: only the baseline, or only the candidate, never finds all).
PANELS = (
    (
        "active_vs_lawnmower",
        "active / lawnmower\n(paper 0.25; target <= 0.4)",
        0.4,
        1.5,
        "lawnm.\nnever",
        "active\nnever",
    ),
    (
        "fused_vs_best_single",
        "fused / best single sensor\n(paper ~0.5; target <= 0.65)",
        0.65,
        1.5,
        "singles\nnever",
        "fused\nnever",
    ),
)


@register(
    "claims_map",
    "Where the findings hold: ratios of medians over the worlds x temperature (model mode)",
    worlds=PAPER_ONLY,
)
def fig_claims_map(caches: Caches) -> Figure:
    d = caches.claims()
    dens, temps = [tuple(st) for st in d["settings"]], d["temperatures"]
    rules = d.get("rules", [DEFAULT_RULE])
    fig, axes = new_figure(len(PANELS), height=2.7 * len(rules), nrows=len(rules))
    shipped = d["default"]
    ts = shipped["temperature"]
    ship = f"paper's\n({ts['camera']:g}, {ts['sonar']:g})"
    n_panels = len(PANELS)
    for k, rule in enumerate(rules):
        grid = claims_grid(d, rule)
        row = axes[k * n_panels : (k + 1) * n_panels]
        for ax, (key, title, target, top, zero, inf) in zip(row, PANELS, strict=True):
            g = grid[key]
            shown = np.ma.masked_invalid(np.minimum(g, top))
            cmap = plt.get_cmap("RdYlGn_r").with_extremes(bad="0.85")
            im = ax.imshow(shown, origin="lower", cmap=cmap, vmin=0.0, vmax=top, aspect="auto")
            for i in range(len(dens)):
                for j in range(len(temps)):
                    x = g[i, j]
                    txt = "neither" if np.isnan(x) else inf if np.isinf(x) else zero if x == 0 else f"{x:.2f}"
                    ok = bool(np.isfinite(x) and 0 < x <= target)
                    ax.text(j, i, txt, ha="center", va="center", fontsize=7, fontweight="bold" if ok else "normal")
            if rule == shipped.get("rule", DEFAULT_RULE):
                # The paper's setting: its world, each detector at the paper's T (the last column).
                j0 = temps.index("shipped")
                i0 = [w for w, _ in dens].index(shipped["world"])
                ax.add_patch(Rectangle((j0 - 0.48, i0 - 0.48), 0.96, 0.96, fill=False, lw=2.0, ec="k"))
            ax.set_xticks(range(len(temps)), [ship if t == "shipped" else f"{t:g}" for t in temps])
            ax.set_yticks(range(len(dens)), [f"{w}\n{x:g} / m²" if x else f"{w}\nbare" for w, x in dens])
            ax.set_xlabel("T of both detectors, then the paper's (camera, sonar)")
            ax.set_ylabel("world, clutter")
            ax.set_title(f"{rule} rule: {title}")
            fig.colorbar(im, ax=ax, shrink=0.85, label="ratio of medians")
    n = len({r["seed"] for r in d["rows"]})
    fig.suptitle(
        f"Where the paper's findings hold, scene 1 (model mode, {n} seeds a cell)\n"
        "top: the paper's rule (class score >= 0.8); bottom: the litter rule (litter confidence >= 0.8)\n"
        "bold: meets the target; grey: neither median finds all within the cap; ringed: the paper's world at its T\n"
        "model mode draws z from the tables: where the sonar is degraded, rendered frames may disagree"
    )
    return fig
