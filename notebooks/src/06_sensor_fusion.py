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
from litterlab.experiments.stats import distance_text

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()
scene = ll.Scene.paper("scene1")

# %% [markdown]
# ## The two sensors in the paper's world
#
# Both detectors are near-ideal at `T = 1` and run at the paper's `T` (notebook 04): the camera
# confirms litter straight ahead to about 5 m, the sonar to 28 m, neither with false alarms on
# the bare floor. On the seabed (its own detectors, the same `T`) both see less and rocks fool
# them:

# %%
# NBVAL_CHECK_OUTPUT
tables = {w: {s: ll.SensorModel.load(s, world=w) for s in ("camera", "sonar")} for w in ll.worlds.names()}
for w, per in tables.items():
    for name, m in per.items():
        print(
            f"{w:>6} {name:<6} T = {m.meta['temperature']:g}: t_hat >= 0.5 ahead to {m.reach_ahead():4.1f} m, "
            f"t_hat at 4 m {m.tp(4.0, 0.0):.2f}, at 12 m {m.tp(12.0, 0.0):.2f}, "
            f"median f_hat where informative {np.median(m.fp_table[m.tp_table - m.fp_table > 0.05]):.4f}"
        )
cam, son = tables["paper"]["camera"], tables["paper"]["sonar"]

# %% [markdown]
# ## Two fields of view, one map
#
# From the start pose, the voxels each sensor can inform (table bins with `t̂ ≠ f̂`, the paper's
# world): the camera's short footprint ahead, the sonar's wide fan beyond a blind near field.
# Eq. (6) for the fused case scores the union.

# %%
vmap = ll.VoxelMap.from_scene(scene)
pose = ll.Pose(5.0, 0.0, scene.depth, np.pi / 3)
fig, ax = plt.subplots(figsize=(6.5, 4.6), layout="constrained", dpi=72)
ll.plots.plot_scene(ax, scene, legend=False)
for name, color, model in (("sonar", ll.plots.COLORS["sonar"], son), ("camera", ll.plots.COLORS["camera"], cam)):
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
# at 12 m and a camera detection at 4 m, in both orders:

# %%
# NBVAL_CHECK_OUTPUT
t_s, f_s = son.tp(12.0, 0.0), son.fp(12.0, 0.0)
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
# **Here our result differs from the paper's.** Fused finds all 11 in every seed by a median
# 7.8 m, the sonar alone by 6.1 m — fusion's speed-up 0.77×, not the paper's 2× — and the camera
# alone never within 150 m (7–8 of 11): in the paper's world the sonar sees the whole area from
# the start pose and confirms each object with one look, so there is nothing left for the camera
# to do, and eq. (6) as written flies the camera alone on long legs between far-apart waypoints.
# The 0.77× is not the camera slowing the sonar down: fused and the sonar alone fly the same
# single leg, to (35, 24), and a fused run whose camera tables tell the map nothing (`t̂ = f̂`)
# ends within 0.01 m of the shipped fused run in all 10 seeds (`scripts/fusion_control.py`).
# What differs is the speckle each sonar frame draws; on seeds 10–19 the order turns (fused
# 6.7 m, the sonar alone 7.8 m).
#
# ## Why fusion helps, or does not: who lifted each object
#
# Every episode records, per object, which sensor's sample first lifted one of its voxels past
# `b_lo` (a candidate) and past `b_hi` (found). Over the 10 fused runs:

# %%
# NBVAL_CHECK_OUTPUT
from collections import Counter

fused = ll.experiments.Caches(progress=False).experiment("scene1_sensor_sets").episodes["fused"]
for level in ("b_lo", "b_hi"):
    who = Counter(s or "never" for e in fused for s in e.lifted_by.get(level, []))
    print(f"past {level}: " + ", ".join(f"{k} {v}" for k, v in sorted(who.items())) + f" (of {11 * len(fused)})")

# %% [markdown]
# Every object of every fused run was lifted past both levels by a sonar sample: the camera never
# got there first. Fusion is about twice as fast where each sensor finds everything on its own
# and helps the other on the way — a sonar that flags candidates from afar but confirms them
# slowly, a camera that confirms up close. The mechanism missing here is the first half: a
# sonar present but weak at range. The sensors' reach straight ahead side by side, at the
# paper's T: the sonar's `t̂ ≥ 0.5` to 28 m, the camera's to 5 m (above); the same question on a
# real seabed, with that world's detectors:

# %%
figures.show("active_comparison", world="seabed")

# %%
# NBVAL_CHECK_OUTPUT
sb = ll.experiments.Caches(progress=False, world="seabed").experiment("scene1_sensor_sets").episodes
for level in ("b_lo", "b_hi"):
    who = Counter(s or "never" for e in sb["fused"] for s in e.lifted_by.get(level, []))
    print(f"seabed, past {level}: " + ", ".join(f"{k} {v}" for k, v in sorted(who.items())))

# %% [markdown]
# On the seabed (pipeline mode, 0.8 on the litter confidence) fused finds all 11 in every seed by
# a median 51.6 m, the sonar alone by 52.4 m, the camera alone never (10 of 11 in every seed): a
# speed-up of 1.01×, and again the sonar's samples lifted every object. Where the camera does
# count is the plan: fused flies (35, 24) and then (8, 21) or (8, 24) in all 10 seeds, finishing on
# that second leg, while the sonar alone turns back to (32, 3) in 3 seeds and takes 74–137 m. The
# camera keeps the fused search off the sonar's detours through eq. (6)'s score, never through
# its detections.
#
# ## The seabed under a threshold chosen on validation
#
# The paper fixes 0.8. A threshold chosen on the validation split to maximise what one look
# tells the map (`ll.detect.thresholds`; README "Sensor models") is 0.85 for the seabed sonar —
# whose confidences sit at 0.9–1.0, so it keeps what 0.8 keeps — and 0.55 for its camera, whose
# kept instances then cover 76 % of the validation objects instead of 34 %. The same experiment
# under that `validated` rule:

# %%
figures.show("active_comparison_validated", world="seabed")

# %%
# NBVAL_CHECK_OUTPUT
sv = ll.experiments.Caches(progress=False, world="seabed").experiment("scene1_sensor_sets_validated").episodes
for label, eps in sv.items():
    d = ", ".join(distance_text(e.distance_all_found) for e in eps)
    print(f"seabed, validated rule, {label:<6}: distance to find all {d}")
for level in ("b_lo", "b_hi"):
    who = Counter(s or "never" for e in sv["fused"] for s in e.lifted_by.get(level, []))
    print(f"past {level}: " + ", ".join(f"{k} {v}" for k, v in sorted(who.items())))

# %% [markdown]
# Fused and the sonar alone find all 11 in every seed, as under 0.8 (52.3 and 55.3 m, 5 seeds);
# the camera alone, now sure to 7.5 m, confirms 9–10 of 11 and pays for it with 3–5 false finds a
# search. Fusion is about twice as fast only where the sonar flags from afar but confirms slowly
# and the camera confirms up close; a seabed sonar that confirms to 12–16 m is not that sonar.
#
# The paper's world has a validated threshold of its own, 0.65 for the camera and 0.90 for the
# sonar (README "Detection"): the sonar's confidences sit at 0.9–1.0, so 0.90 keeps what 0.8
# keeps, and the camera's threshold wins back what the raised `T` took from it. The same
# experiment under it, with each run's first waypoint:

# %%
# NBVAL_CHECK_OUTPUT
pv = ll.experiments.Caches(progress=False).experiment("scene1_sensor_sets_validated").episodes
for label, eps in pv.items():
    d = ", ".join(distance_text(e.distance_all_found) for e in eps)
    x, y, _yaw = eps[0].waypoints[0]
    print(f"paper world, validated rule, {label:<6}: distance to find all {d}; first waypoint ({x:g}, {y:g})")

# %% [markdown]
# The sonar alone runs exactly as under 0.8, seed for seed, and fused as closely (both fly to
# (35, 24) first); the camera alone, now sure to 8 m, confirms 10 of 11 in every seed and still
# never all within 150 m.
#
# ## Another utility: what each look would teach
#
# Eq. (6) as written scores the entropy of every voxel in a view's frustum, whether or not a
# look from there can lower it. Beyond the paper, `active-gain` sums, per voxel, each sensor's
# *expected* entropy reduction from one look (from its tables and the map's current belief), so
# a voxel no look can resolve counts for nothing and each sensor counts by what it would teach.
# The fusion experiment again under it, pipeline mode, 3 seeds per world (cached:
# `scene1_sensor_sets_gain`):

# %%
figures.show("active_comparison_gain", world="seabed")

# %%
# NBVAL_CHECK_OUTPUT
for world in ll.worlds.names():
    caches = ll.experiments.Caches(progress=False, world=world)
    for name in ("scene1_sensor_sets", "scene1_sensor_sets_gain"):
        eps = caches.experiment(name).episodes
        for label in ("fused", "sonar", "camera"):
            d = [e.distance_all_found for e in eps[label]][:3]  # seeds 0-2 in both
            shown = ", ".join(distance_text(x) for x in d)
            found = ", ".join(str(e.n_found) for e in eps[label][:3])
            print(f"{world:<7} {name:<24} {label:<6}: all found at {shown} (found {found} of 11)")

# %% [markdown]
# On the seabed the expected-gain utility, which finishes the 6 m grid's search at 32.7 m
# (notebook 05), does worse on the 3 m grid than eq. (6) as written: fused finds all 11 only in
# one seed of 3 (130.7 m; 10 of 11 in the others), the sonar alone in two (91.6 and 115.0 m),
# where eq. (6) finished every seed (fused 52–53 m, the sonar alone 52–137 m); both shuttle among
# waypoints along the south and east edges. Traced (README, "Under the expected-gain utility"):
# on its first leg the sonar misses the cube at (10.5, 21.2) frame after frame from 14–22 m, where
# its table promises t̂ 0.10–0.46 against f̂ 0.001, and by the second decision that cube's voxels
# sit at the clamp (b 0.001): a voxel the map holds as surely empty offers no gain, and it is never
# looked at from close by again, while the exploitation term sends the vehicle back to re-confirm
# objects already found whose beliefs the same far misses keep knocking down. Counted over whole
# searches (`scripts/forgetting.py`, 3 seeds): on the seabed's 3 m grid a fused search under eq. (6)
# lets a found object fall back below b_lo 11–17 times and ends with 3–4 of the 11 there; under
# the gain utility 38–44 times; in the paper's world 1–3 times. The camera alone does worse under it too
# (8–9 of 11 on the seabed against 10 under eq. 6; 3–4 in the paper world against 7–8): with no
# travel cost every unseen patch offers the camera's 5 m view the same expected gain, and it
# zigzags across the area on long legs, seeing little on the way. In the paper's world fused and
# the sonar alone take exactly the distances they took under eq. (6) (5.0–8.0 m): its sonar
# confirms from the start pose under any utility. The same comparison in model mode, 10 seeds and
# all three utilities (`litterlab sweep --preset fusion`):

# %%
figures.show("fusion_planners")

# %%
figures.show("fusion_planners", world="seabed")

# %% [markdown]
# Model mode says much the same for fusion — fused / better single 0.99–1.01 under eq. (6) as
# written and `active-gain` in both worlds; 0.70 on the seabed over informative voxels only
# (`active`: fused 6.9 m, the sonar alone 9.8 m), the one case where fusion is clearly faster —
# but it flatters the seabed: every frame's independent draw lets the sonar alone finish in 7–10 m.
#
# Where the paper's finding holds over the worlds and T, under both fixed rules:

# %%
figures.show("claims_map")
