# %% [markdown]
# # 04 · Sensor models learned from sweeps
#
# The map update (eq. 1) needs, for each sensor, `t̂(r, θ) = P(z = 1 | litter)` and
# `f̂(r, θ) = P(z = 1 | seafloor)` as functions of the range and bearing of a voxel from the
# sensor. The paper learns them from data (§III-B): one object at a known spot, the UUV sweeping
# around it — yaw rotations along a forward-backward line and circular orbits — and the same
# motion replayed with the object removed. Every frame is segmented; the measurement is "litter
# detected with confidence ≥ 0.8" (the instances' litter confidence, notebook 03). Binned over
# range × bearing, the detection frequency is `t̂` (object present) and `f̂` (empty scene).
# A target frame counts as a hit when a kept detection overlaps the target's ground truth (a
# sphere's sonar echo comes from its front surface, ahead of its centre); in the empty frames
# `z` is read where the pipeline reads it, at voxel-like points inside a kept mask.
#
# `litterlab calibrate --sensor sonar --world paper` does all of this and writes
# `data/worlds/paper/sensor_models/sonar_paper.npz` (and the raw sweep record to
# `data/worlds/paper/results/sweep_sonar.npz`); each world has its own. This notebook reads
# them, and ends with the one number the project fits: the paper's temperature `T`.

# %%
import matplotlib.pyplot as plt
import numpy as np

import litterlab as ll
from litterlab.experiments.calibration import sweep_poses
from litterlab.mapping.calibrate import BINS, Sweep, sweep_path, tables_from_sweep

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()

# %% [markdown]
# ## How a sweep samples the geometry
#
# One sweep's poses around the target (the star), and where the target falls in each sensor's
# range × bearing plane:

# %%
fig, axes = plt.subplots(1, 3, figsize=(11, 3.3), layout="constrained", dpi=72)
for sensor, ax in (("sonar", axes[1]), ("camera", axes[2])):
    s = ll.make_sensor(sensor)
    poses = sweep_poses(sensor, np.random.default_rng(0))
    if sensor == "sonar":
        xy = np.array([(p.x, p.y) for p in poses])
        axes[0].plot(xy[:, 0], xy[:, 1], ".", ms=2, alpha=0.5)
        axes[0].plot(0, 0, "k*", ms=10)
        axes[0].set(aspect="equal", xlabel="x (m)", ylabel="y (m)", title="sonar sweep poses")
    rb = np.array([s.range_bearing(p, np.array([[0.0, 0.0, -20.75]])) for p in poses])[:, :, 0]
    ax.plot(rb[:, 0], np.degrees(rb[:, 1]), ".", ms=2, alpha=0.4)
    r_edges, b_edges = BINS[sensor]
    ax.set(
        xlim=(0, r_edges[-1]),
        ylim=(b_edges[0] - 20, b_edges[-1] + 20),
        xlabel="range (m)",
        ylabel="bearing (deg)",
        title=f"{sensor}: target geometry",
    )
    for b in (b_edges[0], b_edges[-1]):
        ax.axhline(b, color="k", lw=0.8, ls="--")

# %% [markdown]
# ## The learned tables (paper Figs. 5 and 6), in the paper's world
#
# Bins with fewer than 8 samples, and bins outside the sensor's field of view, carry no
# information (`t̂ = f̂`). Frequencies are Jeffreys-smoothed, `(k + ½)/(n + 1)`. The tables
# are at the paper's `T` (below).

# %%
from litterlab import figures

figures.show("sonar_heatmap")

# %%
figures.show("cam_heatmap")

# %% [markdown]
# Each sensor's reach straight ahead (`t̂ ≥ 0.5`), how far it is informative at all
# (`t̂ − f̂ > 0.05`), and its false-alarm rate where it is informative (the other bins hold `t̂ = f̂`,
# whatever `f̂` is), in both worlds — the seabed's own detectors and
# tables, at the same `T`:

# %%
# NBVAL_CHECK_OUTPUT
for world in ll.worlds.names():
    for sensor in ("sonar", "camera"):
        m = ll.SensorModel.load(sensor, world=world)
        print(
            f"{world:>6} {sensor}: {m.source}, T = {m.meta.get('temperature')}, reach (t >= 0.5 ahead) "
            f"{m.reach_ahead():.1f} m, informative out to {m.reach():.1f} m, "
            f"median f_hat where informative {np.median(m.fp_table[m.tp_table - m.fp_table > 0.05]):.4f}"
        )

# %% [markdown]
# A bin carries information only where the target is detected significantly more often than
# the background (a one-sided Fisher test at 1 %): smoothing alone would otherwise turn "never
# detected in 30 target frames" against "never in 1400 background samples" into a 40-fold
# likelihood ratio.

# %% [markdown]
# ## The tables by hand
#
# What `litterlab calibrate` does with a sweep record, step by step, for the camera: every
# recorded frame gives the target's range and bearing and whether it was detected (`detected`,
# under the paper's rule at the paper's `T`). Count detections `k` and frames `n` per
# range × bearing bin, for target-present frames and for empty ones; smooth as
# `(k + ½)/(n + 1)`; a bin carries information only with at least 8 frames of each kind, inside
# the sensor's field of view, and where the target is detected significantly more often than the
# background — elsewhere `t̂ = f̂`. Then compare with the shipped table:

# %%
# NBVAL_CHECK_OUTPUT
from litterlab.mapping.calibrate import MIN_SAMPLES, distinguishable

cam_sweep = Sweep.load(sweep_path("camera"))  # the paper world's
r_edges, b_edges = BINS["camera"][0], np.radians(BINS["camera"][1])


def counts(sel):
    """Detections k and frames n per (range, bearing) bin of the frames ``sel``."""
    r, th, hit = cam_sweep.ranges[sel], cam_sweep.bearings[sel], cam_sweep.detected[sel]
    n, _, _ = np.histogram2d(r, th, bins=(r_edges, b_edges))
    k, _, _ = np.histogram2d(r[hit], th[hit], bins=(r_edges, b_edges))
    return k, n


k_tp, n_tp = counts(cam_sweep.present)
k_fp, n_fp = counts(~cam_sweep.present)
t_hat, f_hat = (k_tp + 0.5) / (n_tp + 1), (k_fp + 0.5) / (n_fp + 1)  # Jeffreys
cam = ll.make_sensor("camera")
rc, bc = (r_edges[:-1] + r_edges[1:]) / 2, (b_edges[:-1] + b_edges[1:]) / 2
outside = (rc[:, None] > cam.max_range) | (np.abs(bc)[None, :] > cam.hfov / 2)
no_info = (n_tp < MIN_SAMPLES) | (n_fp < MIN_SAMPLES) | outside | ~distinguishable(k_tp, n_tp, k_fp, n_fp)
t_hat = np.where(no_info, f_hat, t_hat)
shipped = ll.SensorModel.load("camera")
# tables are kept inside [0.001, 0.999] (a finite sweep proves nothing impossible)
t_hat, f_hat = (np.clip(t, 0.001, 0.999) for t in (t_hat, f_hat))
assert np.array_equal(n_tp, shipped.counts_tp)
assert np.array_equal(n_fp, shipped.counts_fp)
assert np.allclose(t_hat, shipped.tp_table)
assert np.allclose(f_hat, shipped.fp_table)
print(
    f"{int(n_tp.sum())} target frames, {int(n_fp.sum())} background samples, {int((~no_info).sum())} informative bins"
)
print("t_hat straight ahead by hand, 0.5 m bins:", np.round(t_hat[:12, 4], 2))
print("the shipped table's               :", np.round(shipped.tp_table[:12, 4], 2))

# %% [markdown]
# ## What temperature does to the tables
#
# Every sweep frame was also scored at 21 temperatures from 1 to 24 (the network runs once per
# frame; only eq. 3 is re-applied). A hotter `T` lowers confidences, so fewer detections pass
# 0.8: `t̂` shrinks, first at long range where the objects are small and the network least sure
# — the graded loss of reach the paper's degradation relies on. The camera's reach falls from 8 m at
# `T = 1` to 5 m at 4. The sonar is far surer of what it finds: its pooled litter margins are 12–19
# nats, and keeping a detection at 0.8 needs a margin of `T ln 4` (8.3 nats at `T = 6`, 25 at 18),
# so its reach holds at 28 m to `T = 6` and then gives way: 20 m at 12, 16 m at 14, and at the
# paper's `T_sonar = 18` its `t̂` straight ahead is above 0.5 only at 2–4 m and 0.1–0.2 beyond:
# present, but weak.

# %%
# NBVAL_CHECK_OUTPUT
temps = {"sonar": (1.0, 6.0, 12.0, 14.0, 18.0), "camera": (1.0, 2.0, 2.5, 3.0, 4.0)}
fig, axes = plt.subplots(2, 5, figsize=(2.6 * 5, 4.8), layout="constrained", dpi=72)
for row, sensor in enumerate(("sonar", "camera")):
    sweep = Sweep.load(sweep_path(sensor))
    reach = []
    for ax, t in zip(axes[row], temps[sensor], strict=True):
        m = tables_from_sweep(sweep.at(t), t)
        ll.plots.plot_sensor_table(ax, m, "tp", colorbar=False)
        ax.set_title(f"{sensor} t_hat, T = {t:g}\nreach {m.reach_ahead():.1f} m")
        reach.append(m.reach_ahead())
    print(f"{sensor}: reach (t >= 0.5 ahead) at T = {list(temps[sensor])}: {reach} m")

# %% [markdown]
# ## Model mode and pipeline mode on the same episode
#
# *Model mode* draws each voxel's measurement from these tables; *pipeline mode* is the paper's
# loop: render the frame, segment it, and set `z_i = 1` for voxels whose centres project inside
# a kept mask. Both update the map with the same tables. *Persistent model mode* draws from the
# same tables once per object (or seafloor voxel) and table cell, so a look from the same spot
# repeats its outcome, as a segmenter's does. The lawnmower's first 12 m on scene 1 in each
# mode, in the paper's world:

# %%
# NBVAL_CHECK_OUTPUT
scene = ll.Scene.paper("scene1")
runs = {}
for mode in ("model", "model-persistent", "pipeline"):
    runs[mode] = ll.run_episode(scene, ll.Lawnmower(), measurement=mode, seed=0, max_distance=12.0)
    r = runs[mode]
    print(
        f"{mode:>16}: found {r.n_found}/11 by 12 m; first finds at",
        np.round(np.sort(r.found_at[np.isfinite(r.found_at)])[:3], 1),
        "m",
    )

# %% [markdown]
# Where the pipeline's time went (it varies from machine to machine):

# %%
print("pipeline time split:", {k: f"{v:.1f} s" for k, v in runs["pipeline"].timing.items()})

# %%
fig, axes = plt.subplots(1, 3, figsize=(12, 3.2), layout="constrained", dpi=72)
for ax, (mode, r) in zip(axes, runs.items(), strict=True):
    ll.plots.plot_occupancy(ax, r.final_map, colorbar=mode == "pipeline")
    ll.plots.plot_scene(ax, scene, legend=False, filled=False)
    ax.set_title(f"{mode} mode after 12 m")

# %% [markdown]
# ## What a table averages over
#
# A table is `P(z = 1 | object, range, bearing)` over whatever the sweeps vary, and a sweep has
# one target, object 0 of its scene, seen from every side. A search sees other objects from its
# own views, and two things the tables average away come back (README, "Why a search sees its
# objects less often than the tables say"):
#
# - **colour**: the simulator picks an object's albedo by its index, so every sweep target is the
#   red cube or the orange sphere. The paper camera detects scene 1's other colours far less: a
#   sweep repainted in all four colours gives `t̂` about 0.55–0.6 at 2.5–4 m where the shipped
#   table says 0.96–0.99 (`scripts/sweep_colours.py`);
# - **aspect**: scene 1's cubes lie square to the axes, and so do the planners' grids. Beyond
#   12 m most of a search's sonar frames of a cube see it face-on, where the seabed sonar detects
#   a lone cube in a third of the views it detects it corner-on (`scripts/scene_factors.py`).
#
# The map's own reading (a voxel centre inside a kept mask) is not the gap: it agrees with the
# sweeps' (a kept mask overlapping the object) within a point (`scripts/view_gap.py`). The
# shipped tables stay as the paper's method builds them.
#
# ## The paper's T, inferred once
#
# The paper degrades its near-ideal detectors by raising `T` and does not say by how much. The
# project infers `(T_camera, T_sonar)` once, on scene 1 only, against the paper's scene-1
# numbers: active search finds all 11 by 27 m, the lawnmower 4 by 27 m and all 11 by 110 m, and
# on the 3 m grid fusion is about twice as fast as either sensor alone with no clear winner
# between them (`litterlab.experiments.temperature`, `litterlab infer-t`). Each pair of the
# grid runs the five curves for 3 seeds in persistent model mode with the tables rebuilt at
# that pair from the sweep records above; the loss is the sum of squared residuals (log ratios
# of the median distances to 27 m, 110 m and to half the better single sensor, the found-by-27 m
# counts' gaps over 11, and half the log ratio of the two singles). Nothing else is fitted:
# scene 2, random layouts and the seabed world are predictions.

# %%
# NBVAL_CHECK_OUTPUT
from litterlab.experiments.temperature import load_fit

fit = load_fit()
best, model, pipe = fit["best"], fit["model"], fit["pipeline"]
print("grid:", fit["grid"], ";", len(fit["seeds"]), "seeds a pair, scene 1,", model["measurement"])
print("pipeline stage:", "none" if pipe is None else f"T_camera {pipe['T_camera']:g}, T_sonar {pipe['T_sonar']}")
print(f"chosen: T_camera = {best['T_camera']:g}, T_sonar = {best['T_sonar']:g}, loss {best['loss']:.3f}")
print("the worlds' T:", dict(ll.worlds.get("paper").temperature), dict(ll.worlds.get("seabed").temperature))
print("pairs tied at the least loss (the smallest T of a tie is chosen):", (pipe or model)["tied"])
for name, r in best["residuals"].items():
    print(f"  residual {name:>16}: {r:+.3f}")
for label, m in best["medians"].items():
    print(f"  {label:>9}: median distance to find all {m['distance']:6.1f} m, found by 27 m {m['by_27']:g}")

# %%
figures.show("temperature_fit")

# %% [markdown]
# The fit has two stages. In persistent model mode the sonar's `T` ties up to 9 (loss 4.36: the
# sonar confirms all 11 objects within 9 m of the start on its own, fused = sonar alone) and the
# least loss is at `(4, 14)`, 2.10; but model mode does not stand for the pipeline there (fused
# search 40 m in model mode, 11 m on rendered frames). So the pipeline stage runs the same five
# curves on rendered frames at `T_camera = 4` and `T_sonar` over 1, 12, 14, 16, 18 and 20, and its
# least loss, 0.79 at `T_sonar = 18`, is the paper's `T`: active 23.8 m (the paper's 27), the
# lawnmower 58.3 m (110), fused 0.36× the sonar alone (about 0.5); on rendered frames the camera
# alone never finds all 11 within 150 m at any of these `T`. The largest residuals left are the
# lawnmower's (−0.63) and the singles' (−0.50). At 20 no search with the sonar finds all 11.
#
# The pipeline stage never varied `T_camera`. Run afterwards at `T_sonar = 18`
# (`scripts/camera_t_probe.py`), `T_camera` 1 and 2 give loss 1.38 (fused too fast, 0.22× the
# sonar), 5 and 6 give 0.75 (fused 42.3 m against 39.6): the pipeline does not pin `T_camera`
# between 4 and 6 on three seeds. Over the shipped experiments' ten seeds
# (`camera_t_probe.py --shipped`) `T_camera` 5 and 4 give the same median in every curve and the
# same loss, 1.40, and the fit's tie rule keeps the smaller: the shipped pair stands (README, "The
# paper's T").
