# %% [markdown]
# # 05 · Next-best-view search against the lawnmower
#
# The paper's first experiment (§IV, Figs. 7 and 8): both sensors, active search on a 6 m
# waypoint grid with 8 yaws, against a lawnmower with 12 m lanes. Here we build one planning
# step by hand, run both strategies live, and then read the full experiment — 10 seeds — from
# the cache that `litterlab figures` keeps under `data/worlds/paper/results/`, computed in the
# paper's measurement loop (*pipeline mode*: render → segment → the 0.8 rule → masks → `z_i` →
# eq. 1) in the paper's world, at the paper's T; and, beside it, the same on a real seabed.

# %%
import matplotlib.pyplot as plt

import litterlab as ll
from litterlab import figures

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()
scene = ll.Scene.paper("scene1")

# %% [markdown]
# ## One planning step by hand
#
# The candidates are every grid point × every yaw (`ActivePlanner.candidates`, `(x, y, ψ)`).
# Their fields of view `φ(w)` are computed once per map and stored run-length encoded, so
# scoring all of them is one pass over the per-voxel values `h_i + α I(b_i ∈ [b_lo, b_hi])`.
# After the first leg the map has seen the area around the start; eq. (6) now prefers:

# %%
planner = ll.make_planner("active-paper")  # the paper's planner: eq. (6) as written, 6 m grid
first = ll.run_episode(scene, planner, seed=0, max_legs=1, measurement="model")
scores = planner.scores(first.final_map)
fig, ax = plt.subplots(figsize=(7.5, 4.8), layout="constrained", dpi=72)
ll.plots.plot_occupancy(ax, first.final_map, colorbar=False)
ll.plots.plot_candidate_scores(ax, planner.candidates, scores)
ll.plots.plot_scene(ax, scene, legend=False, filled=False)
ax.legend(loc="lower right", fontsize=8)
_ = ax.set_title("eq. (6) after the first leg (model mode)")

# %% [markdown]
# Bright squares are grid points whose best yaw looks at much still-uncertain seafloor; the
# arrows give that yaw. Near the start the map is resolved, so those points score low.

# %% [markdown]
# Now the same step by hand, for eq. (6) as the paper writes it (`utility="paper"`: `φ(w)` is
# every voxel whose centre lies in either sensor's field of view from `w`). On the map after
# that first leg: each voxel's entropy (eq. 2) plus `α` where its belief is inside
# `[b_lo, b_hi]`, summed over `φ(w)` for every candidate, each `φ(w)` found by asking the
# sensors' own `in_view` of every voxel centre — then compared with `planner.scores`, which does
# the same sum from its precomputed, run-length-encoded fields of view:

# %%
# NBVAL_CHECK_OUTPUT
import numpy as np

vmap = first.final_map
paper_planner = ll.ActivePlanner(alpha=5.0, spacing=6.0, utility="paper")
sensors = {n: ll.make_sensor(n) for n in ("camera", "sonar")}
paper_planner.reset(scene, vmap, sensors, {n: ll.SensorModel.load(n) for n in sensors})
b = vmap.b
h = -(b * np.log(b) + (1 - b) * np.log(1 - b))  # eq. (2)
alpha, (b_lo, b_hi) = 5.0, (0.7, 0.95)
value = h + alpha * ((b >= b_lo) & (b <= b_hi))  # the summand of eq. (6)
by_hand = np.empty(len(paper_planner.candidates))
for c, (x, y, yaw) in enumerate(paper_planner.candidates):
    w = ll.Pose(x, y, scene.depth, yaw)
    phi = sensors["camera"].in_view(w, vmap.centers) | sensors["sonar"].in_view(w, vmap.centers)  # phi(w)
    by_hand[c] = value[phi].sum()
package = paper_planner.scores(vmap)
assert np.allclose(by_hand, package, rtol=1e-9)
best = int(np.argmax(by_hand))
x, y, yaw = paper_planner.candidates[best]
print(f"{len(by_hand)} candidates; largest |by hand - planner.scores| = {np.abs(by_hand - package).max():.1e}")
print(f"eq. (6)'s choice: ({x:.0f}, {y:.0f}) heading {np.degrees(yaw):.0f} deg, score {by_hand[best]:.1f}")
assert best == int(np.argmax(package))
#
# ## Both strategies, live, in the paper's loop
#
# One active episode in pipeline mode (every sensor sample rendered and segmented; about 50 s
# here). Where the time goes is recorded per stage; a sample whose tables can inform no voxel
# renders nothing, so the time per frame divides by the samples of the sensors that inform:

# %%
# NBVAL_CHECK_OUTPUT
active = ll.run_episode(scene, ll.make_planner("active-paper"), measurement="pipeline", seed=0, keep_map=False)
print(f"active: {active.n_found}/{active.n_objects} found, all by {active.distance_all_found:.1f} m")

# %%
# NBVAL_IGNORE_OUTPUT
informs = {s: ll.SensorModel.load(s).reach(0.0) > 0 for s in active.n_samples}
n = sum(k for s, k in active.n_samples.items() if informs[s])
per_frame = {k: f"{v / n * 1e3:.1f} ms" for k, v in active.timing.items()}
print(f"{sum(active.n_samples.values())} sensor samples, {n} rendered, wall {active.wall_time_s:.1f} s;", per_frame)

# %% [markdown]
# ## The experiment: 10 seeds, pipeline mode
#
# The paper shows one run per strategy. We show that run (seed 0, left) and the median with
# its interquartile band over 10 seeds (right), each seed a different draw of sensor noise and
# speckle:

# %%
figures.show("active_vs_lawnmower")

# %%
figures.show("trajectories")

# %% [markdown]
# The numbers beside the paper's (the same table as `figures/results.md`):

# %%
# NBVAL_CHECK_OUTPUT
for q, paper, single, spread in ll.experiments.results_rows()[:4]:
    print(f"{q:<45} paper {paper:>5} | ours: {single:>8}, median [IQR] {spread}")

# %% [markdown]
# **In the paper's world the finding holds.** Active search finds all 11 in every seed by a median
# 23.8 m (paper: 27 m), the lawnmower by 58.3 m (paper: 110 m); by 27 m, 11 against 3 (paper: 11 and
# 4). Active search flies one leg, to (35, 24): the start turn toward it brings the four west cubes,
# about 20 m off, into the sonar's fan, and they are confirmed at 0–4 m; the spheres and the east
# cubes follow along the leg.
#
# The lawnmower heads east and reaches the west cubes only on its way back, at 55–58 m. At the
# paper's `T` the sonar is present but weak beyond 4 m (`t̂` 0.1–0.2, notebook 04), so an object
# takes several looks; what the fit could not give is the paper's slower lawnmower, 110 m (README,
# "The paper's T").
#
# How many looks the map counts matters as much. It takes every sonar frame as independent, at the
# paper's 20 Hz. In a what-if beyond the paper (`run_episode(..., rates={"sonar": 5})`, or
# `litterlab episode --rates sonar=5`; `litterlab sweep --sonar-rate 20,10,5,2` runs the seeds;
# README, "Sampling the sonar less often") the sonar sampled at 5 Hz gives the paper's lawnmower, a
# median 111.1 m over 10 seeds, and active search a median 43.9 m, 0.39× the lawnmower (0.41 at
# 20 Hz); fused search then trails the sonar alone. The lawnmower finishes on its first pass (about
# 58 m) or on its second (96–112 m), and the slower the sonar, the more seeds need the second.
# Active search's two slowest seeds at 5 Hz, 117 m, lose one sphere the same way
# (`scripts/object_evidence.py`): the camera segments it in most frames of the first leg, at scores
# of 0.47–0.80 under its `T` = 4, and the paper's 0.8 keeps none. Its table expects a detection at
# 3 m, so each frame counts a miss, and at 15 Hz those outvote the 5 Hz sonar's hits and take the
# sphere to b = 0.001, where eq. (6) gives it no value. Two later legs pass it with none kept; the
# fourth finds it, from two frames at 0.80.
#
# The same experiment on a real seabed, with that world's own detectors:

# %%
figures.show("active_vs_lawnmower", world="seabed")

# %% [markdown]
# On the seabed (pipeline mode; its own detectors at the paper's `T`, under the threshold chosen per
# sensor on its validation split: at this `T` its sonar's litter confidence passes the paper's 0.8
# on only 8 % of the validation objects) the finding splits in two. Active search is far ahead early
# — 10 objects against the lawnmower's 7 by 27 m, in every seed — but the lawnmower finishes first,
# by a median 49.3 m against 96.1 m.
#
# The episodes' waypoints say why: eq. (6) as written flies first to (35, 24), and by 27 m all but
# one object are found, every seed's last being the cube at (10.5, 21.2). In 3 seeds it then crosses
# to (11, 24) or (5, 24) and finishes at 47.0–48.7 m; in the other 7 it flies 24 m back down to
# (35, 0) and up to (35, 24) again, once or twice, before crossing (94.5–144.6 m; seed 2 not within
# 150 m). Eq. (6) has no travel cost, so a 24 m leg costs it nothing: traced on seed 1, that leg won
# on a 1 % margin among the leftovers of a nearly resolved map (README, "The seabed world").
#
# The paper's fixed 0.8 on the litter confidence (the seabed's twins) leaves its sonar little to
# report at this `T`: 8 % of its validation objects pass it, and its table is informative only
# within 4 m. The search is left mostly to the camera, which sees 4.5 m in coastal water:

# %%
figures.show("active_vs_lawnmower_litter", world="seabed")

# %% [markdown]
# Active search never finds all 11 within 150 m: it confirms 4 by 27 m and 5–6 in all, shuttling
# between (35, 24) and (5, 0) (notebook 06 has a like shuttle on the 3 m grid, and what may cause
# it). The lawnmower finds all 11 in every seed, at 90.3 m [66.9, 90.7], 3 of them by 27 m.
#
# A remedy beyond the paper: a utility that counts, per voxel, each sensor's *expected* entropy
# reduction from one look (`active-gain`), so that voxels no look can resolve count for nothing. On
# the 6 m grid (3 seeds) it flies (35, 24) and then straight to (5, 24) in two seeds, finishing at
# 48.3 and 46.9 m against the lawnmower's 48.2–50.0 m, and in the third shuttles along the east edge
# as eq. (6) does and ends with 10 of 11: it does not remove the empty leg. On the 3 m grid it does
# no better (notebook 06):

# %%
figures.show("active_vs_lawnmower_gain", world="seabed")

# %% [markdown]
# ## Model mode: the cheaper approximation
#
# Model mode draws each voxel's measurement from the tables instead of rendering; it is about
# 50× faster but treats every sample as independent, so it is optimistic where a detector's
# errors repeat from one frame to the next (what it misses from here it keeps missing). The
# same 10 seeds in model mode, beside the pipeline's median above:

# %%
# NBVAL_CHECK_OUTPUT
rows = ll.experiments.compare(
    [scene],
    ["active-paper", "lawnmower"],
    seeds=range(10),
    progress=False,
)
for s in ll.experiments.summarise(rows):
    print(f"model mode, {s['strategy']:>9}: median {s['median']:.1f} m [{s['q1']:.1f}, {s['q3']:.1f}]")

# %% [markdown]
# ## Beyond the paper: distance-aware and non-myopic planners
#
# Eq. (6) is myopic and ignores how far a waypoint is. Two remedies from the next-best-view
# literature, both options of `ActivePlanner`:
#
# * **distance-aware**: the gain `g` of a candidate at distance `d` becomes `g·e^(−λd)`
#   (`travel="exp"`, nbvplanner's RRT value, λ = 0.05 /m) or `g / (d + d0)`
#   (`travel="relative"`, mav_active_3d_planning's relative gain, d0 = 5 m);
# * **non-myopic** (`horizon=2` or `3`): sequences of waypoints scored by beam search, each
#   waypoint's view assumed looked at once (its voxels take their *expected* value after one
#   look, from the current beliefs — never the true map).
#
# One decision of the horizon-3 planner on the 6 m grid (`make bench` holds it to 50 ms):

# %%
# NBVAL_IGNORE_OUTPUT
import time

deep = ll.ActivePlanner(horizon=3)
res = ll.run_episode(scene, deep, seed=0, max_legs=1)
pose = ll.Pose(*res.path[-1, :2], scene.depth, res.path[-1, 2])
t = time.perf_counter()
deep.next_waypoint(res.final_map, pose)
print(f"horizon-3 decision: {1e3 * (time.perf_counter() - t):.0f} ms")

# %% [markdown]
# All of them against the lawnmower on scene 1, scene 2 and 10 random layouts (the paper's
# world, model mode, 3 seeds; `litterlab sweep --preset planners`). A bar below 1 means shorter
# searches than the lawnmower; "n!" marks the layouts where a planner did worse. With this
# sonar every planner finishes everywhere, in 0.18–0.46 of the lawnmower's distance (medians
# over layouts; eq. (6) as written the shortest, the horizon-2 planner the longest). In model mode
# the lawnmower's 58.1 m matches the pipeline's 58.3 m, and active search's 10.9 m is under half
# the pipeline's 23.8 m: independent draws confirm sooner than a detector whose misses repeat.

# %%
figures.show("planner_comparison")

# %% [markdown]
# And on scene 1, objects found against distance (median and IQR over seeds):

# %%
figures.show("planner_found_curves")

# %%
# NBVAL_CHECK_OUTPUT
from litterlab.experiments import sensitivity
from litterlab.experiments.presets import preset_rows

table = sensitivity.planner_table(preset_rows("planners", progress=False))
for (planner, reach), t in sorted(table.items()):
    found = f"all found on {t['finished']}/{t['layouts']}"
    if planner == "lawnmower":
        print(f"{planner:<20} reach {reach:4.0f} m: {found}")
        continue
    worse = f"worse on {t['worse']}/{t['layouts']}"
    print(f"{planner:<20} reach {reach:4.0f} m: median ratio {t['median_ratio']:.2f}, {worse}, {found}")
