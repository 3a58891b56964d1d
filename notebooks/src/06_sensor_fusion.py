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
# confirms litter straight ahead to about 5 m; the sonar's `t̂` is 0.8 at 2–4 m and 0.1–0.2 beyond,
# out to 22 m — present, but weak; neither has false alarms on the bare floor. On the seabed (its
# own detectors, the same `T`) both see less and rocks fool them:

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
# **Here the paper's finding appears, and more, for a reason the paper does not give.** Fused
# finds all 11 in every seed by a median 23.3 m, the sonar alone by 107.9 m — fused 0.22× the
# sonar alone, a speed-up of 4.6× against the paper's 2× — and the camera alone never within 150 m
# (7–8 of 11).
#
# The camera alone does not fail for want of looks (`scripts/object_evidence.py --sensors camera
# --spacing 3 --all`; README, "Why the camera alone never finishes"). In every seed it misses cubes
# 2 and 3 and sphere 5, which its path shows in 253–495 frames each, from as near as 2.9–5.8 m, and
# the network segments with the right class. At the paper's `T` = 4 their scores stay under 0.8
# (medians 0.69–0.73), so the paper's rule keeps none, while their neighbours cross it in 23–112
# frames. With the camera at `T` = 1 (a what-if) the same search finds 10 of 11.
#
# In this network what sets them apart is their colour (`scripts/object_views.py`, every object
# from the same 16 views): the simulator gives cube 2 yellow, sphere 5 white and sphere 7 cyan, and
# those never pass 0.8 at `T` = 4 from any of the views, where the red, blue and orange objects pass
# in 4–11. Green cube 3 passes in 4 of them, none of which its search takes. The colours' order is
# the network's own, though: a second training of the same recipe passes the white and cyan spheres
# from some views, and the camera alone still finds 8 of 11 with it; a third finds 6
# (`scripts/colour_whatif.py`; notebook 03).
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
# got there first, and adds no evidence the map keeps. It changes the plan.
#
# At the first decision the map is the prior everywhere and eq. (6) scores each view by its
# frustum's entropy: the sonar alone puts (8, 3) ahead of (35, 21) by 6 nats of 36 073, and the
# camera's frustum, added, tips fused to (35, 21) by 7 (seed 0, `scripts/decision_scores.py
# --spacing 3 --sensors sonar`). Fused flies that one leg through both east clusters; the sonar
# alone begins with a 4 m leg, works along the south edge, and confirms the last two objects only on
# a final leg to (35, 21), at 92–148 m.
#
# In the paper's account fusion is about twice as fast because a sonar flags candidates from afar
# and a camera confirms them up close; here the camera confirms nothing first. The sensors' reach
# straight ahead side by side, at the paper's `T`: the sonar's `t̂ ≥ 0.5` to 4 m and 0.1–0.2 to
# 22 m, the camera's to 5 m (above). The same question on a real seabed, with that world's
# detectors:

# %%
figures.show("active_comparison", world="seabed")

# %%
# NBVAL_CHECK_OUTPUT
sb = ll.experiments.Caches(progress=False, world="seabed").experiment("scene1_sensor_sets").episodes
for level in ("b_lo", "b_hi"):
    who = Counter(s or "never" for e in sb["fused"] for s in e.lifted_by.get(level, []))
    print(f"seabed, past {level}: " + ", ".join(f"{k} {v}" for k, v in sorted(who.items())))

# %% [markdown]
# On the seabed (pipeline mode, under the threshold chosen on its validation split) fused finds all
# 11 in every seed by a median 47.5 m, the sonar alone by 48.0 m (all 11 in 8 seeds of 10), the
# camera alone never (9–10 of 11): a speed-up of 1.01× on the median, which hides the spread (fused
# finishes every seed by 48.7 m, the sonar alone 5), and again the sonar's samples lifted every
# object.
#
# Where the camera counts is the plan: fused flies (35, 24) and then (8, 21) or (8, 24) in all 10
# seeds, finishing on that second leg at 45.1–48.7 m; the sonar alone does the same in 5 seeds
# (45.7–48.0 m) and in the other 5 turns back down to (35, 3), once or more (80.4 m, 105.1 m,
# 147.8 m, and twice not within 150 m).
#
# And the false finds: the camera alone, sure to 7.5 m under its validated 0.55, makes 2–6 a search
# on the rocks, fused 0–2, the sonar alone none.
#
# ## The seabed under the paper's 0.8
#
# The paper fixes 0.8. At the paper's `T` the seabed sonar's litter confidence passes 0.8 on 8 % of
# its validation objects, so under the paper's rule (here on the litter confidence, the seabed's
# twins) its table is informative only within 4 m, and the camera's covers 34 % of the validation
# objects instead of 76 %. The same experiment under it:

# %%
figures.show("active_comparison_litter", world="seabed")

# %%
# NBVAL_CHECK_OUTPUT
sv = ll.experiments.Caches(progress=False, world="seabed").experiment("scene1_sensor_sets_litter").episodes
for label, eps in sv.items():
    d = ", ".join(distance_text(e.distance_all_found) for e in eps)
    found = ", ".join(str(e.n_found) for e in eps)
    print(f"seabed, litter rule at 0.8, {label:<6}: distance to find all {d} (found {found} of 11)")

# %% [markdown]
# No search finds all 11: the camera alone confirms 10 of 11 in every seed, fused 5–6 and the sonar
# alone 4. Fused does worse than the camera alone: it flies first toward the sonar's side (first
# waypoint (35, 21) against the camera alone's (20, 9)) and then back and forth between there and
# (8, 0)–(8, 3), as the sonar alone does. Eq. (6) as written scores the sonar's whole 30 m frustum,
# though under 0.8 its table separates t̂ from f̂ by 0.62 only within 4 m and by at most 0.29
# beyond; not traced here, this looks like the oscillation `../shared/references/sonar-diagnosis.md`
# measured with hand-set tables.
#
# The paper's world has a validated threshold of its own, 0.65 for both sensors (README "Sensor
# models"): at the paper's `T` the sonar's confidences spread below 0.8, and 0.65 keeps 92 % of
# the validation objects where 0.8 keeps 9 %; the camera's wins back what the raised `T` took from
# it. The same experiment under it, with each run's first waypoint:

# %%
# NBVAL_CHECK_OUTPUT
pv = ll.experiments.Caches(progress=False).experiment("scene1_sensor_sets_validated").episodes
for label, eps in pv.items():
    d = ", ".join(distance_text(e.distance_all_found) for e in eps)
    x, y, _yaw = eps[0].waypoints[0]
    print(f"paper world, validated rule, {label:<6}: distance to find all {d}; first waypoint ({x:g}, {y:g})")

# %% [markdown]
# Under it the paper world's sonar is the undegraded one again (`t̂ ≥ 0.5` to 28 m): fused and
# the sonar alone both fly to (35, 24) and confirm the area in 7.1–8.1 and 5.0–7.1 m; the camera
# alone, now sure to 8 m, confirms 10 of 11 in every seed and still never all within 150 m.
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
# On the seabed the expected-gain utility does not beat eq. (6) as written on the 3 m grid either:
# fused finishes at 48.3 m, 113.3 m and, in seed 2, not within 150 m (10 of 11), where eq. (6)
# finished seeds 0–2 at 45.3–48.3 m; the sonar alone at 46.4 and 46.6 m and 10 of 11 in seed 1 (eq.
# 6: 46.4 m, never, 80.4 m). The slow seeds fly down the east edge to (35, 3), the leg that eq. (6)
# as written takes in half its sonar-alone seeds.
#
# Traced on fused seed 1 (README, "Under the expected-gain utility"): by the end of the first leg
# the unfound west cube and three found objects sit at the clamp (b 0.001), the map having counted
# the sonar's misses, twenty frames a second, as independent, and there a look offers no gain; the
# next choices, the best six within 4 %, head down the east edge toward found cubes the same misses
# knocked down, and the west cube waits.
#
# Counted over whole searches with this sonar (`scripts/forgetting.py`, seeds 0–2): on the seabed's
# 3 m grid a fused search under eq. (6) lets a found object fall back below b_lo 15–22 times and
# ends with 2–3 of the 11 there; under the gain utility 16–31 times and 2–5; in the paper's world
# 3–10 times.
#
# What if the map counted a run of frames from one range and bearing cell as one look
# (`run_episode(..., evidence="look")`, beyond the paper; notebook 01 shows it on one voxel)?
# Measured in pipeline mode (README, "Counting looks, not frames"; 5 seeds on the 3 m grid): in the
# paper's world the sonar alone then finishes sooner (74.6 m against 107.9) and fused search later
# (48.8 m against 23.3), so fusion's 4.6× shrinks to 1.5×. On the seabed fused search takes
# 51.8 m and the sonar alone 57.5 m, and active search on scene 1 no longer flies the empty east
# leg (every seed finishes, a median 51.8 m against 96.1). The forgettings fall to 6–8 a search,
# but nearly as many objects are forgotten. Cached as `scene1_sensor_sets_look` in both worlds:

# %%
figures.show("active_comparison_look")

# %% [markdown]
# The camera alone does no better under the gain utility (9 of 11 on the seabed, with 3–6 false finds, against
# 9–10 under eq. 6; 3–4 in the paper world against 7–8): with no travel cost every unseen patch
# offers the camera's short view the same expected gain, and it zigzags across the area on long
# legs, seeing little on the way.
#
# In the paper's world the gain utility helps the sonar alone (35.3–67.8 m against 107.9–148.4 m
# under eq. 6 on seeds 0–2) and slows fused search (53.4–69.1 m against 22.6–45.5 m). The same
# comparison in model mode, 10 seeds and all three utilities (`litterlab sweep --preset fusion`):

# %%
figures.show("fusion_planners")

# %%
figures.show("fusion_planners", world="seabed")

# %% [markdown]
# Model mode, with a fresh draw every frame, tells a different story from the pipeline here. In
# the paper's world fused and the sonar alone tie under eq. (6) (12.9 against 13.2 m, where the
# pipeline gives 23.3 against 107.9 m), and over informative voxels or with the gain utility fused
# is 2.56× and 1.74× the sonar alone; on the seabed fused and the sonar alone finish in 4.9 m
# under every utility (the pipeline under eq. 6: medians 47.5 and 48.0 m), and the camera alone
# never. Independent draws let a
# weak sonar's few hits add up quickly; the pipeline's correlated frames do not.
#
# Where the paper's finding holds over the worlds and T, under both fixed rules:

# %%
figures.show("claims_map")

# %% [markdown]
# The ringed cell, the paper's world at its T, reads "never" where the pipeline finishes every
# seed (23.8 m). The grid learns its tables from light sweeps (2 seeds, every second stand-off),
# the same for every cell so that cells compare, and at T_sonar = 18 that sweep leaves the sonar
# informative in 13 bins of 120, none beyond 16 m. Eq. (6) then flies corner to corner toward
# frustums full of entropy no look can lower, and the four west cubes, 11–14 m from every leg,
# stay at the prior: 7 of 11 in 150 m (`scripts/decision_scores.py --world paper --measurement
# model --light-sweep`). Where the sonar is this weak the grid's model mode is a screen, and the
# pipeline the verdict.
