"""Plot functions. Each takes an ``ax`` and data, draws, and returns what it drew.

Computation lives in the rest of the package (statistics in :mod:`litterlab.experiments.stats`);
these functions only draw results. :func:`new_figure` and :func:`use_style` give every figure
the project's one style.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Circle, Rectangle

from ..episode.motion import START
from ..episode.result import EpisodeResult
from ..experiments.stats import found_quantiles
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import VoxelMap
from ..world.scene import Scene
from ..world.sensors import Sonar

#: One colour per strategy or sensor set, used by every figure and notebook (Okabe-Ito).
COLORS = {
    "active": "#0072B2",
    "lawnmower": "#D55E00",
    "fused": "#0072B2",
    "sonar": "#009E73",
    "camera": "#E69F00",
    "active-paper": "#0072B2",
    "active-informative": "#CC79A7",
}
#: One colour per litter class (cubes brown, spheres pink; a litter-only detector's "litter"
#: teal), used wherever objects are drawn.
CLASS_COLORS = {"cube": "#8c564b", "sphere": "#e377c2", "litter": "#17becf"}
#: One line style per strategy or sensor set, so the curves stay apart in greyscale too.
LINESTYLES = {"active": "-", "lawnmower": "--", "fused": "-", "sonar": "--", "camera": ":"}
#: The paper's reported results, drawn as markers labelled "paper".
PAPER_STYLE = {"marker": "D", "ms": 5, "mfc": "white", "mec": "black", "mew": 1.0, "ls": "none", "zorder": 5}
#: Figure widths (in): one column and both columns of a two-column paper.
COLUMN_WIDTH, TEXT_WIDTH = 3.5, 7.16
STYLE_FILE = Path(__file__).with_name("litterlab.mplstyle")


def plot_scene(ax: Axes, scene: Scene, start=START[:2], legend: bool = True, filled: bool = True) -> Axes:
    """Search area, litter objects (squares: cubes, circles: spheres) and the start.

    ``filled=False`` draws the objects as outlines, to overlay them on a map.
    """
    (x0, x1), (y0, y1) = scene.bounds
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec="0.4", lw=1.0, ls="--"))
    for o in scene.objects:
        x, y, _ = o.center
        fc = CLASS_COLORS[o.cls] if filled else "none"
        ec = "k" if filled else "w"
        if o.cls == "cube":
            ax.add_patch(Rectangle((x - o.size / 2, y - o.size / 2), o.size, o.size, fc=fc, ec=ec, lw=0.6))
        else:
            ax.add_patch(Circle((x, y), o.size / 2, fc=fc, ec=ec, lw=0.6))
    ax.plot(*start, marker="*", ms=11, color="k", ls="none", label="start")
    if legend:
        ax.plot([], [], "s", color=CLASS_COLORS["cube"], mec="k", label="cube")
        ax.plot([], [], "o", color=CLASS_COLORS["sphere"], mec="k", label="sphere")
    ax.set_xlim(x0 - 1.5, x1 + 1.5)
    ax.set_ylim(y0 - 1.5, y1 + 1.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    return ax


def plot_trajectory(
    ax: Axes, result: EpisodeResult, color=None, label: str | None = None, waypoints: bool = True, ls: str = "-"
) -> list:
    """The UUV's path from an episode, with the waypoints it reached and a cross where it stopped."""
    path = result.path
    lines = ax.plot(path[:, 0], path[:, 1], color=color, lw=1.6, label=label, ls=ls)
    c = lines[0].get_color()
    if waypoints and len(result.waypoints) and len(path):
        wp = result.waypoints[:, :2]
        reached = np.hypot(*(wp[:, None, :] - path[None, :, :2]).transpose(2, 0, 1)).min(axis=1) < 0.05
        lines += ax.plot(wp[reached, 0], wp[reached, 1], "o", ms=4.5, color=c, mec="k", mew=0.5)
    if len(path):
        lines += ax.plot(path[-1, 0], path[-1, 1], "X", ms=8, color=c, mec="k", mew=0.6)
    return lines


def plot_found_vs_distance(ax: Axes, result: EpisodeResult, color=None, label: str | None = None, **kw) -> list:
    """Objects found against distance travelled, as a step curve (one episode)."""
    d, n = result.found_curve()
    return ax.plot(d, n, color=color, label=label, lw=1.8, **kw)


def plot_found_band(
    ax: Axes,
    results: Sequence[EpisodeResult],
    color=None,
    label: str | None = None,
    max_distance: float | None = None,
    ls: str = "-",
    axis: str = "distance",
) -> list:
    """Median objects found against distance (``axis="distance"``, m) or mission time
    (``"time"``, s, turns included) over several episodes, with the interquartile band;
    ``max_distance`` is the axis' upper end in its unit."""
    top = max_distance or max(r.distance if axis == "distance" else r.time for r in results)
    grid = np.linspace(0, top, 600)
    q1, med, q3 = found_quantiles(results, grid, axis=axis)
    (line,) = ax.step(grid, med, where="post", color=color, lw=1.8, label=label, ls=ls)
    band = ax.fill_between(grid, q1, q3, step="post", color=line.get_color(), alpha=0.2, lw=0)
    return [line, band]


def plot_occupancy(ax: Axes, vmap: VoxelMap, b: np.ndarray | None = None, cmap: str = "viridis", colorbar=True):
    """Top view of the map: the highest occupancy in each column."""
    b = vmap.b if b is None else b
    top = np.asarray(b).reshape(vmap.shape).max(axis=0)
    res = vmap.res
    extent = (vmap.ix0 * res, (vmap.ix0 + vmap.nx) * res, vmap.iy0 * res, (vmap.iy0 + vmap.ny) * res)
    im = ax.imshow(top, origin="lower", extent=extent, vmin=0, vmax=1, cmap=cmap, interpolation="nearest")
    if colorbar:
        ax.figure.colorbar(im, ax=ax, label="max occupancy b in column", shrink=0.8)
    ax.set_xlabel("x (m, east)")
    ax.set_ylabel("y (m, north)")
    ax.set_aspect("equal")
    return im


def plot_sensor_table(
    ax: Axes, model: SensorModel, table: str = "tp", cmap: str = "magma", colorbar=True, vmax: float = 1.0
):
    """A sensor model's table over range (x) and bearing (y), as the paper's Figs. 5-6.

    Bins without information (``t_hat == f_hat``: unsampled, or outside the sensor's view) are
    left grey.
    """
    data = {"tp": model.tp_table, "fp": model.fp_table}[table]
    shown = np.ma.masked_where(model.tp_table == model.fp_table, data)
    im = ax.pcolormesh(
        model.range_edges, np.degrees(model.bearing_edges), shown.T, vmin=0, vmax=vmax, cmap=cmap, shading="flat"
    )
    ax.set_facecolor("0.8")
    if colorbar:
        name = {"tp": r"$\hat t$ = P(z=1 | litter)", "fp": r"$\hat f$ = P(z=1 | seafloor)"}[table]
        ax.figure.colorbar(im, ax=ax, label=name)
    ax.set_xlabel("range (m)")
    ax.set_ylabel("bearing (deg, + port)")
    ax.grid(False)
    return im


def plot_camera_frame(ax: Axes, frame, masks: bool = True, title: str | None = None):
    """A camera frame with its ground-truth instance outlines."""
    im = ax.imshow(frame.image)
    if masks and (frame.instance >= 0).any():
        for j in np.unique(frame.instance[frame.instance >= 0]):
            ax.contour(frame.instance == j, levels=[0.5], colors="w", linewidths=0.8)
    ax.set_axis_off()
    if title:
        ax.set_title(title)
    return im


def plot_sonar_fan(ax: Axes, frame, sonar=None, masks: bool = True, title: str | None = None, cmap="copper"):
    """A sonar frame as a fan (port left, range up) with its ground-truth instance outlines."""
    son = sonar or Sonar.paper()
    img, extent = son.to_fan(frame.image)
    im = ax.imshow(img, extent=extent, origin="lower", cmap=cmap, vmin=0, vmax=230)
    if masks and (frame.instance >= 0).any():
        inst, _ = son.to_fan((frame.instance >= 0).astype(float))
        ax.contour(np.nan_to_num(inst), levels=[0.5], extent=extent, colors="c", linewidths=0.8)
    ax.set_facecolor("0.85")
    ax.set_xlabel("across (m, starboard +)")
    ax.set_ylabel("ahead (m)")
    ax.set_aspect("equal")
    ax.grid(False)
    if title:
        ax.set_title(title)
    return im


def use_style() -> None:
    """Apply the project's figure style (:data:`STYLE_FILE`) to matplotlib."""
    plt.style.use(STYLE_FILE)


def new_figure(ncols: int = 1, span: str = "text", height: float = 2.6, nrows: int = 1, **kw):
    """A figure in the project's style, ``ncols`` panels side by side (in ``nrows`` rows; the axes
    come row by row), as wide as one column of a two-column paper (``span="column"``, 3.5 in) or
    both (``"text"``, 7.16 in)."""
    widths = {"column": COLUMN_WIDTH, "text": TEXT_WIDTH}
    if span not in widths:
        raise ValueError(f"span must be 'column' or 'text', got {span!r}")
    use_style()
    fig, axes = plt.subplots(nrows, ncols, figsize=(widths[span], height), squeeze=False, layout="constrained", **kw)
    return fig, list(axes.ravel())


def plot_paper_points(ax: Axes, distances, counts, label: str = "paper", **kw) -> list:
    """The paper's reported (distance, objects found) points as hollow diamonds (``kw`` overrides
    :data:`PAPER_STYLE`, e.g. the edge colour of the curve they belong to)."""
    return ax.plot(distances, counts, label=label, **{**PAPER_STYLE, **kw})


def plot_candidate_scores(ax: Axes, candidates: np.ndarray, scores: np.ndarray, cmap: str = "magma"):
    """Eq. (6) over the waypoint grid: at each grid point the best score over its yaws, with an
    arrow for the best yaw and a ring around the waypoint the planner would pick."""
    xy, inv = np.unique(candidates[:, :2], axis=0, return_inverse=True)
    inv = inv.ravel()
    best = np.full(len(xy), -np.inf)
    np.maximum.at(best, inv, scores)
    sc = ax.scatter(xy[:, 0], xy[:, 1], c=best, s=140, cmap=cmap, marker="s", edgecolors="0.3", linewidths=0.4)
    for k in range(len(xy)):
        members = np.flatnonzero(inv == k)
        j = members[np.argmax(scores[members])]
        ax.annotate(
            "",
            xy=(xy[k, 0] + 1.4 * np.cos(candidates[j, 2]), xy[k, 1] + 1.4 * np.sin(candidates[j, 2])),
            xytext=(xy[k, 0], xy[k, 1]),
            arrowprops={"arrowstyle": "-|>", "color": "w", "lw": 0.8},
        )
    pick = int(np.argmax(scores))
    ax.plot(*candidates[pick, :2], "o", ms=18, mfc="none", mec="#17becf", mew=2, label="next waypoint")
    ax.figure.colorbar(sc, ax=ax, label="eq. (6) score, best yaw", shrink=0.8)
    return sc
