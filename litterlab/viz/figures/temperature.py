"""``temperature_fit``: the one fitted number, the paper's T, over its grid (beyond the paper).

Drawn from the committed fit (:func:`litterlab.experiments.temperature.load_fit`): the model
stage's loss over the (T_camera, T_sonar) grid with its least loss ringed; its loss against
T_sonar at the chosen T_camera, with the pipeline stage's where the fit has one, the chosen T
ringed; and the chosen pair's residuals.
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
    cams, sons = d["grid"]["camera"], d["grid"]["sonar"]
    model, pipe, best = d["model"], d["pipeline"], d["best"]
    loss = np.full((len(sons), len(cams)), np.nan)
    for row in model["table"]:
        loss[sons.index(row["T_sonar"]), cams.index(row["T_camera"])] = row["loss"]
    fig, (a, p, b) = new_figure(3, height=3.0)
    im = a.imshow(np.log10(loss), origin="lower", cmap="viridis_r", aspect="auto")
    fig.colorbar(im, ax=a, label="log10 loss")
    mb = model["best"]
    i, j = sons.index(mb["T_sonar"]), cams.index(mb["T_camera"])
    a.add_patch(Rectangle((j - 0.5, i - 0.5), 1.0, 1.0, fill=False, ec="r", lw=2.0))
    a.set_xticks(range(len(cams)), [f"{t:g}" for t in cams])
    a.set_yticks(range(len(sons)), [f"{t:g}" for t in sons], fontsize=5)
    a.set(xlabel="T_camera", ylabel="T_sonar")
    a.set_title(
        f"{model['measurement']} stage: least loss\nat ({mb['T_camera']:g}, {mb['T_sonar']:g}), {mb['loss']:.2f}"
    )
    tc = best["T_camera"]
    at_tc = sorted((row["T_sonar"], row["loss"]) for row in model["table"] if row["T_camera"] == tc)
    p.plot(*zip(*at_tc, strict=True), "s--", color="0.5", mfc="none", label=model["measurement"])
    if pipe is not None:
        p.plot(pipe["T_sonar"], [row["loss"] for row in pipe["table"]], "o-", color="C0", label=pipe["measurement"])
    p.plot([best["T_sonar"]], [best["loss"]], "o", ms=11, mfc="none", mec="r", mew=2.0)
    p.set(xlabel=f"T_sonar (T_camera {tc:g})", ylabel="loss", yscale="log")
    p.legend(fontsize=6)
    stage = "model" if pipe is None else "pipeline"
    p.set_title(
        f"chosen: T_camera {best['T_camera']:g}, T_sonar {best['T_sonar']:g}\n({stage} loss {best['loss']:.3f})"
    )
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
    fig.suptitle(f"The paper's T, inferred once on scene 1 ({len(d['seeds'])} seeds a pair)")
    return fig
