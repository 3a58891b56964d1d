# %% [markdown]
# # 06 · Single sensors against fusion
#
# The paper's second experiment (§IV, Fig. 9): active search on a 3 m grid (the camera sees too
# little from 6 m apart) with the camera alone, the sonar alone, and both. The paper found fusion
# "roughly twice faster in finding all the objects than either the sonar or camera separately".
#
# Fusion in litterlab is the paper's: the two sensors are conditionally independent given the
# map, so each sample runs eq. (1) with its own sensor's tables; in a cycle where both deliver,
# the sonar's update comes first and its posterior is the camera's prior.

# %%
import matplotlib.pyplot as plt
import numpy as np

import litterlab as ll
from litterlab import figures

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()
scene = ll.Scene.paper("scene1")

# %% [markdown]
# ## Two sonars: the shipped one, and the same one at T = 1
#
# On the cluttered floor the sonar's segmenter is right about 40 % of the time, so the
# calibration criterion (notebook 03) sets its temperature to 8, where no sonar detection reaches
# the paper's 0.8: the shipped sonar tables carry no information at all. Every sweep frame was
# also scored at T = 1 (notebook 04), where the sonar does speak — noisily. This notebook uses
# both: the shipped tables for the paper's experiment, the T = 1 tables to see what fusion does
# when the sonar has something to say.

# %%
# NBVAL_CHECK_OUTPUT
from litterlab.mapping.calibrate import tables_at

cam, son = ll.SensorModel.load("camera"), ll.SensorModel.load("sonar")
son1 = tables_at("sonar", 1.0)
for name, m in (("camera (shipped)", cam), ("sonar (shipped)", son), ("sonar at T = 1", son1)):
    t = m.meta["temperature"]
    print(f"{name:<17} T = {t:g}: reach {m.reach():4.1f} m, t_hat at 10 m ahead {m.tp(10.0, 0.0):.2f}")

# %% [markdown]
# ## Two fields of view, one map
#
# From the start pose, the voxels each sensor can inform (table bins with `t̂ ≠ f̂`; the sonar at
# T = 1): the camera's short footprint ahead, the sonar's wide fan beyond a blind near field.
# Eq. (6) for the fused case scores the union.

# %%
vmap = ll.VoxelMap.from_scene(scene)
pose = ll.Pose(5.0, 0.0, scene.depth, np.pi / 3)
fig, ax = plt.subplots(figsize=(6.5, 4.6), layout="constrained", dpi=72)
ll.plots.plot_scene(ax, scene, legend=False)
for name, color, model in (("sonar", ll.plots.COLORS["sonar"], son1), ("camera", ll.plots.COLORS["camera"], cam)):
    sensor = ll.make_sensor(name)
    r, th = sensor.range_bearing(pose, vmap.centers)
    seen = sensor.in_view(pose, vmap.centers) & (model.tp(r, th) != model.fp(r, th))
    ax.plot(*vmap.centers[seen, :2].T, ",", color=color, alpha=0.6)
    ax.plot([], [], "s", color=color, label=f"{name}: {seen.sum()} voxels")
ax.legend(loc="upper right")
_ = ax.set_title("informed voxels from the start, yaw 60 deg")

# %% [markdown]
# ## Order does not matter (up to the clamp)
#
# In log-odds, eq. (1) adds one term per measurement, so sonar-then-camera equals
# camera-then-sonar — except where the clamp to `[b_min, b_max]` bites in between. A sonar miss
# at 12 m (T = 1) and a camera detection at 4 m, in both orders:

# %%
# NBVAL_CHECK_OUTPUT
t_s, f_s = son1.tp(12.0, 0.0), son1.fp(12.0, 0.0)
t_c, f_c = cam.tp(4.0, 0.0), cam.fp(4.0, 0.0)
for order in (("sonar", "camera"), ("camera", "sonar")):
    m = ll.VoxelMap.from_scene(scene)
    for s in order:
        tp, fp, z = (t_s, f_s, False) if s == "sonar" else (t_c, f_c, True)
        m.update(np.array([0]), np.array([z]), np.array([tp]), np.array([fp]))
    print(" then ".join(order), f"-> b = {m.b[0]:.6f}")

# %% [markdown]
# ## The experiment: 10 seeds, pipeline mode

# %%
figures.show("active_comparison")

# %%
# NBVAL_CHECK_OUTPUT
for q, paper, single, spread in ll.experiments.results_rows()[4:9]:
    print(f"{q:<45} paper {paper or '-':>10} | ours: {single:>8}, median [IQR] {spread}")

# %% [markdown]
# **Here our result differs from the paper's.** With the shipped sonar silent, "fused" is the
# camera alone: the two curves fly the same path (they differ only in the camera frames' noise
# draws), both confirm 8–10 of 11 within 150 m in coastal water, and the sonar alone confirms
# nothing. "Never all"
# on both sides is a tie between two searches that never finish, not a finding about fusion.
#
# ## When does fusion pay? When the sonar speaks
#
# The same experiment in the paper's loop, with the sonar's network at `T = 1` (its detections
# pass 0.8 there) and the tables calibrated at that temperature — 10 seeds, pipeline mode:

# %%
figures.show("active_comparison_sonar_t1")

# %%
# NBVAL_CHECK_OUTPUT
for q, single, spread in ll.experiments.beside_rows()[4:]:
    print(f"{q:<55} | ours: {single:>9}, median [IQR] {spread}")

# %% [markdown]
# Now both sensors matter, and fusion helps — though not the way the paper reports. The camera
# alone still never finds all eleven (8–10 of them). The sonar alone finds all eleven by 31–37 m
# in 9 seeds of 10. Fused, the search has the two best runs of all (23.0 and 23.1 m, where the
# sonar alone needs 31.3 m in the same seeds) and more objects by 27 m (9–11 against the sonar's
# 8–10), but in other seeds the planner's union of the two fields of view sends the UUV to look
# closely at areas the sonar alone would have left (37–70 m), and in 2 of 10 it misses one
# object within 150 m. So fusion buys the fastest starts and the best runs; its median, 37 m, is
# 1.18× the sonar's, not half of it.
#
# The same comparison in model mode (fast; notebook 05 says how it differs from the pipeline),
# 3 seeds, 3 m grid, with the shipped sonar and with the sonar at T = 1:

# %%
sets = {"fused": ("camera", "sonar"), "sonar": ("sonar",), "camera": ("camera",)}
sonars = {"shipped (T = 8)": son, "T = 1": son1}
first = next(iter(sonars))
table = {}
for key, sonar in sonars.items():
    for label, sensors in sets.items():
        if label == "camera" and key != first:
            table[key, label] = table[first, label]  # the camera alone: the same episodes
            continue
        d = [
            ll.run_episode(
                scene,
                ll.ActivePlanner(spacing=3.0),
                sensors=sensors,
                models={"camera": cam, "sonar": sonar},
                seed=s,
                keep_map=False,
                max_distance=150.0,
            ).distance_all_found
            for s in range(3)
        ]
        table[key, label] = float(np.median(np.nan_to_num(d, nan=np.inf)))

# %%
# NBVAL_CHECK_OUTPUT
for key in sonars:
    row = "  ".join(f"{lab} {table[key, lab]:6.1f} m" for lab in sets)
    best = min(table[key, "sonar"], table[key, "camera"])
    print(f"sonar {key:<16} {row}   fused/best single = {table[key, 'fused'] / best:.2f}")

# %% [markdown]
# With the sonar at `T = 1` model mode is far more optimistic than the paper's loop above: the
# sonar alone confirms all eleven by about 10 m (31 m in pipeline mode) and fusion ties it,
# because independent draws at every one of 20 samples a second confirm a voxel even where `t̂`
# is only 0.2–0.3, while real frames repeat their misses from one sample to the next; the camera
# has nothing left to add. The camera alone confirms all eleven on the 3 m grid at 86.7 m in
# model mode, never in the pipeline. "Twice as fast" needs two sensors that each find everything
# and help each other on the way; neither sonar here does that with this camera.
#
# `figures/claims_map.png` runs the same question over clutter density and temperature, under
# both detection rules:

# %%
figures.show("claims_map")

# %% [markdown]
# Under the paper's rule the sonar speaks only at `T = 1`; there active search needs 0.38× the
# lawnmower's distance at the default clutter, and fusion is 0.90–1.10× the better single
# sensor. The litter rule asks the sonar only "litter or not", and it speaks up to `T = 3`:
# active / lawnmower is 0.10–0.15 at `T = 1` and 0.30–0.43 at `T = 2`. Fusion's "twice as fast"
# appears in one cell of the 30 — litter rule, `T = 1`, twice the default clutter: fused 6.8 m,
# the sonar alone 31.4 m — and at `T = 3` fusion is slower than the sonar alone (1.21–2.33).
# Two sensors that each find everything and help each other on the way are what the paper's
# finding needs; our sonar and camera meet that only in a corner of the grid.
