# %% [markdown]
# # 08 · Explore alpha and the exploitation bounds
#
# Eq. (6) scores a waypoint `w` by what its field of view `φ(w)` holds:
#
# $$\sum_{i \in \phi(w)} \big(h_i + \alpha\, I(b_i \in [\underline b, \overline b])\big)$$
#
# entropy `h_i` to explore, plus `α` for every voxel that looks like litter (`b ≥ b_lo`) but is
# not confirmed yet (`b ≤ b_hi`). The paper calls `α` "the key tuning parameter" and uses
# `α = 5`, `[b_lo, b_hi] = [0.7, 0.95]`. This notebook measures how much `α` weighs on our map,
# then hands you the sliders. Episodes here run in **model mode** (measurements drawn from the
# calibrated tables), which is fast enough to rerun on every slider move.

# %%
from dataclasses import replace

import matplotlib.pyplot as plt
import numpy as np

import litterlab as ll
from litterlab.viz.widgets import Settings, explore_episode

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()
scene = ll.Scene.paper("scene1")

# %% [markdown]
# ## How big is each term?
#
# At the start every voxel is at the prior `b = 0.5`, entropy `ln 2 ≈ 0.69` nats, and nothing
# is in the interval. After the first leg the map has candidates. Compare, for the best
# waypoint, the entropy sum with the count of voxels in `[b_lo, b_hi]`:

# %%
# NBVAL_CHECK_OUTPUT
planner = ll.ActivePlanner(alpha=5.0, utility="paper")  # eq. (6) as written
res = ll.run_episode(scene, planner, seed=0, max_legs=1)
b = res.final_map.b
h = -(b * np.log(b) + (1 - b) * np.log1p(-b))
candidate = (b >= 0.7) & (b <= 0.95)
entropy, count = planner.fov.scores(h), planner.fov.scores(candidate.astype(float))
best = int(np.argmax(entropy + 5.0 * count))
print(f"voxels in the map: {b.size}; in [0.7, 0.95] after one leg: {candidate.sum()}")
print(f"best waypoint: entropy term {entropy[best]:.0f} nats, candidate voxels in view {count[best]:.0f}")
print(f"alpha at which the two terms weigh the same there: {entropy[best] / max(count[best], 1):.0f}")

# %% [markdown]
# With 0.2 m voxels a field of view holds thousands of uncertain voxels but only the handful of
# candidates that a few detections leave between 0.7 and 0.95. In the paper's world a look with
# `t̂` 0.4–0.99 against `f̂ = 0.001` takes a voxel from 0.5 past 0.99 at once and leaves almost
# nothing in the interval; on the seabed, where rocks fool the detectors and `f̂` is larger,
# single looks are weaker. At `α = 5` the exploitation term is a rounding error beside the
# entropy; it could steer the search only at a few tens to hundreds.
#
# ## Distance to find all objects against alpha
#
# Median over 2 seeds, in the paper's world and on the seabed (each world's own tables, the
# paper's planner):

# %%
alphas = [0.0, 5.0, 50.0, 300.0, 1000.0, 3000.0]
sonars = {"paper world": Settings(), "seabed world": Settings(world="seabed")}
curves = {}
for name, base in sonars.items():
    curves[name] = [
        np.median([explore_episode(scene, replace(base, alpha=a, seed=s)).distance_all_found for s in range(2)])
        for a in alphas
    ]

# %%
# NBVAL_CHECK_OUTPUT
for name, d in curves.items():
    print(f"{name:<18}", "  ".join(f"a={a:g}: {x:.1f} m" for a, x in zip(alphas, d, strict=True)))

# %%
fig, ax = plt.subplots(figsize=(5.5, 3.2), layout="constrained", dpi=72)
for name, d in curves.items():
    ax.plot(np.array(alphas) + 1, d, "o-", label=name)
ax.set(xscale="log", xlabel="alpha + 1", ylabel="distance to find all (m)", title="scene 1, model mode, median of 2")
ax.axvline(6, color="0.5", ls=":", lw=1)
ax.text(6.5, ax.get_ylim()[1] * 0.92, "paper: alpha = 5", fontsize=8, color="0.4")
_ = ax.legend()

# %% [markdown]
# In the paper's world alpha changes nothing: the sonar confirms every object in one look within
# a few metres of the start and leaves nothing in `[b_lo, b_hi]` for the exploitation term to
# weigh. On the seabed, in model mode, it does from a few hundred: 4.9 m up to `α = 50`, 21.2 m
# at 300 and 34.3–34.5 m at 1000–3000 (notebook 09's sweep finds the step between 200 and 500).
# Below it a fresh draw per frame confirms within a metre once the sonar looks; above it the
# term that counts voxels between the bounds outweighs the entropy and steers the search (not
# traced here; notebook 09 says why the seabed's pipeline is another matter).
#
# ## The final map in 3D
#
# One episode's map, voxels with `b > 0.5` drawn as cubes over the seafloor, coloured by
# occupancy (viridis: yellow is confirmed litter). Rendered headless by open3d's ray caster
# (`ll.view3d.render_map`), so it works on a server without a display.

# %%
res = explore_episode(scene, Settings())
fig, ax = plt.subplots(figsize=(7, 4.4), layout="constrained", dpi=72)
ax.imshow(ll.view3d.render_map(res.final_map, scene))
ax.set_axis_off()
_ = ax.set_title(f"scene 1 from the south, after {res.distance:.0f} m (the paper's world)")

# %% [markdown]
# ## Your turn: the live explorer
#
# Move a slider and the episode reruns and redraws in place (ipympl); settings seen before
# redraw at once. Alpha is on a log scale. The explorer starts in the paper's world with the
# shipped sensors at the paper's `T`, where the sonar is weak beyond 4 m and scene 1 takes about
# 11 m in model mode; things to try: cut the sonar's reach to 8–16 m and watch eq. (6) as written
# shuttle; set the sonar's `T` to 1 (the undegraded sonar, which sees the whole area from the
# start) and to 20; switch the world to the seabed; push alpha past 300 and watch the trajectory change; narrow
# `[b_lo, b_hi]` until nothing is ever a candidate; use the camera alone on the 6 m grid and then
# on the 3 m grid (the paper's reason for the finer grid); add a travel cost (notebook 05's
# distance-aware planners) and see the trajectory tighten. The status line shows what each change
# cost: short episodes rerun and redraw in under a second, long ones (a short sonar, the camera alone)
# take longer. (`make demo` serves the same explorer, on its own, as a Voilà app: `notebooks/demo.ipynb`.)

# %%
# %matplotlib widget
explorer = ll.widgets.Explorer(scene)

# %%
# NBVAL_IGNORE_OUTPUT
explorer.widget

# %% [markdown]
# The same from code, for a record of what each change cost (episode + redraw, seconds):

# %%
# NBVAL_IGNORE_OUTPUT
for a in (1.0, 100.0, 1000.0, 5.0):
    explorer.set(alpha=a)
print("latency per change (s):", np.round(explorer.latencies, 2))
