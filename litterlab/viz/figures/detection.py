"""The detection figures (paper Figs. 2-4): confidence histograms, precision-recall, outputs.

They draw the shipped detectors' cached test-split evaluation; the outputs figure runs the
detector (torch, loaded on first use) on one test frame.
"""

from __future__ import annotations

import numpy as np
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ...experiments.caches import Caches
from ..plots import CLASS_COLORS, new_figure
from .registry import register


def _temperatures(ev: dict) -> tuple[str, str]:
    keys = sorted(ev, key=float)
    return keys[0], keys[-1]


@register("confidence_histograms", "Confidence of the camera and sonar segmenters on test data (paper Fig. 2)")
def fig_confidence(caches: Caches) -> Figure:
    fig, axes = new_figure(2, sharey=False)
    bins = np.linspace(0, 1, 26)
    for ax, sensor in zip(axes, ("camera", "sonar"), strict=True):
        ev = caches.detection(sensor)
        t1, tc = _temperatures(ev)
        for t, style in (
            (t1, {"color": "0.55", "alpha": 0.6, "label": "T = 1"}),
            (tc, {"histtype": "step", "lw": 1.8, "color": "C0", "label": f"T = {float(tc):g}"}),
        ):
            scores = [s for c in ev[t]["classes"].values() for s in c["scores_tp"] + c["scores_fp"]]
            ax.hist(scores, bins=bins, **style)
        ax.axvline(0.8, color="k", ls="--", lw=1, label="threshold 0.8")
        ax.set_xlabel("detection confidence")
        ax.set_ylabel("detections")
        ax.set_title(f"{sensor}: {100 * ev[tc]['share_above_threshold']:.0f} % above 0.8 at T = {float(tc):g}")
        ax.legend(loc="upper left")
    return fig


@register("pr_curves", "Precision-recall of the camera and sonar segmenters on test data, IoU >= 0.5 (paper Fig. 3)")
def fig_pr(caches: Caches) -> Figure:
    fig, axes = new_figure(2, sharey=True)
    for ax, sensor in zip(axes, ("camera", "sonar"), strict=True):
        ev = caches.detection(sensor)
        _, tc = _temperatures(ev)
        for name, c in ev[tc]["classes"].items():
            col = CLASS_COLORS[name]
            ap = ev[tc]["coco"][name]["AP50"]
            ax.plot(
                [0, *c["recall"]],
                [1, *c["precision"]],
                color=col,
                lw=1.8,
                label=f"{name}: AP50 {ap:.2f} (n={c['n_gt']})",
            )
        ax.set_xlabel("recall")
        ax.set_xlim(0, 1.02)
        ax.set_ylim(0, 1.02)
        ax.set_title(f"{sensor} (T = {float(tc):g})")
        ax.legend(loc="lower left")
    axes[0].set_ylabel("precision")
    return fig


@register("detection_outputs", "Segmenter outputs on test frames: masks, boxes, classes, scores (paper Fig. 4)")
def fig_detection_outputs(caches: Caches) -> Figure:
    from ...detect import load_detector
    from ...detect.train import DEFAULT_SIZES
    from ...sim.datasets import busiest_sample

    fig, axes = new_figure(2, height=3.0)
    colours = CLASS_COLORS
    for ax, sensor in zip(axes, ("camera", "sonar"), strict=True):
        det = load_detector(sensor, world=caches.world)
        # the test frame with the most objects in view (first such), so the figure shows several;
        # found in a few renders, not the split's 400
        seed = det.card.get("dataset", {}).get("seed", 0)
        i, frame = busiest_sample(sensor, "test", DEFAULT_SIZES["test"], seed=seed, world=caches.world)
        img = frame.image
        insts = det(img)
        if sensor == "camera":
            ax.imshow(img)
        else:
            ax.imshow(img, cmap="copper", aspect="auto", origin="lower", vmax=230)
        for inst in insts:
            overlay = np.zeros((*inst.mask.shape, 4))
            overlay[inst.mask] = (*to_rgb(colours[inst.label]), 0.45)
            ax.imshow(
                overlay, origin="lower" if sensor == "sonar" else "upper", aspect="auto" if sensor == "sonar" else None
            )
            c0, r0, c1, r1 = inst.box
            ax.add_patch(Rectangle((c0 - 0.5, r0 - 0.5), c1 - c0, r1 - r0, fill=False, ec=colours[inst.label], lw=1.2))
            ax.text(
                c0,
                r1 + 1 if sensor == "sonar" else r0 - 2,
                f"{inst.label} {inst.score:.2f}",
                color="w",
                fontsize=6,
                bbox={"fc": colours[inst.label], "ec": "none", "pad": 0.8, "alpha": 0.85},
            )
        ax.set_title(f"{sensor} test frame {i}: {len(insts)} detections, T = {det.temperature:g}")
        ax.set_xlabel("beam (port to starboard)" if sensor == "sonar" else "pixel column")
        ax.set_ylabel("range bin (near to far)" if sensor == "sonar" else "pixel row")
        ax.grid(False)
    return fig
