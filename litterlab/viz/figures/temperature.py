"""``temperature_fit``: the one fitted number, the paper's T, over its grid (beyond the paper).

Drawn from the committed fit (:func:`litterlab.experiments.temperature.load_fit`): the loss over
the (T_camera, T_sonar) grid with the chosen pair ringed, and the chosen pair's residuals.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ...experiments.caches import Caches
from ...experiments.temperature import load_fit
from ..plots import new_figure
from .registry import register


@register(
    "temperature_fit",
    "The paper's T inferred on scene 1: loss over the (T_camera, T_sonar) grid, and the residuals",
    worlds=("paper",),
)
def fig_temperature_fit(caches: Caches) -> Figure:
    d = load_fit()
    grid = d["grid"]
    loss = np.full((len(grid), len(grid)), np.nan)
    for row in d["table"]:
        loss[grid.index(row["T_sonar"]), grid.index(row["T_camera"])] = row["loss"]
    fig, (a, b) = new_figure(2, height=2.9)
    im = a.imshow(np.log10(loss), origin="lower", cmap="viridis_r", aspect="auto")
    fig.colorbar(im, ax=a, label="log10 loss")
    best = d["best"]
    i, j = grid.index(best["T_sonar"]), grid.index(best["T_camera"])
    a.add_patch(Rectangle((j - 0.5, i - 0.5), 1.0, 1.0, fill=False, ec="r", lw=2.0))
    ticks = [f"{t:g}" for t in grid]
    a.set_xticks(range(len(grid)), ticks)
    a.set_yticks(range(len(grid)), ticks)
    a.set(xlabel="T_camera", ylabel="T_sonar")
    a.set_title(f"chosen: T_camera {best['T_camera']:g}, T_sonar {best['T_sonar']:g}\n(loss {best['loss']:.3f})")
    names = list(best["residuals"])
    b.barh(range(len(names)), [best["residuals"][n] for n in names], color="0.4")
    b.axvline(0.0, color="k", lw=0.8)
    b.set_yticks(range(len(names)), names)
    b.set(xlabel="residual at the chosen pair")
    m = best["medians"]
    b.set_title(
        f"active {m['active']['distance']:.0f} m, lawnmower {m['lawnmower']['distance']:.0f} m;\n"
        f"3 m grid: fused {m['fused']['distance']:.0f}, sonar {m['sonar']['distance']:.0f},\n"
        f"camera {m['camera']['distance']:.0f} m (never: {d['never_counts_as_m']:.0f})",
        fontsize=6,
    )
    fig.suptitle(f"The paper's T, inferred once on scene 1 ({d['measurement']} mode, {len(d['seeds'])} seeds a pair)")
    return fig
