# %% [markdown]
# # 00 · Quickstart: one search, two strategies
#
# This is the companion to Rețe, Boros & Bușoniu, *Active Mapping of Underwater Litter Using
# Camera-Sonar Fusion*. A UUV at 18 m depth searches a 33 × 24 m patch of seafloor for litter
# (cubes and spheres). Its camera and forward-looking sonar feed one Bayesian occupancy map, and
# at every step the **active** planner picks the next waypoint by eq. (6): entropy to explore,
# plus a bonus `alpha` for voxels that look like litter but are not confirmed yet. We compare it
# with the **lawnmower** coverage pattern the paper uses as baseline.
#
# Everything here runs in *model mode*: each voxel in view gets a measurement drawn from the
# sensor's true/false-positive tables. It runs in the **paper's world** (`ll.worlds`: the
# scene without natural clutter, clear water, near-ideal detectors at the paper's temperature);
# `world="seabed"` puts the same search on a real seabed. Later notebooks build each piece by
# hand.

# %%
import matplotlib.pyplot as plt

import litterlab as ll

scene = ll.Scene.paper("scene1")
scene

# %% [markdown]
# Run one episode per strategy. Same seed, same episode: every random draw is seeded.

# %%
paper_planner = ll.ActivePlanner(alpha=5.0, bounds=(0.7, 0.95), spacing=6.0, utility="paper")  # eq. (6) as written
active = ll.run_episode(scene, paper_planner, seed=0, world="paper")
lawn = ll.run_episode(scene, ll.Lawnmower(spacing=12.0), seed=0, world="paper")

# %% [markdown]
# `found_at[j]` is the distance travelled when object `j` was first found (some voxel inside it
# passed b > 0.95).

# %%
# NBVAL_CHECK_OUTPUT
for name, r in (("active", active), ("lawnmower", lawn)):
    done = f"all by {r.distance_all_found:.1f} m" if r.n_found == r.n_objects else f"not all in {r.distance:.0f} m"
    print(f"{name:>9}: {r.n_found}/{r.n_objects} found, {done} ({r.end_reason})")
if active.n_found == lawn.n_found == active.n_objects:
    print(f"active needs {active.distance_all_found / lawn.distance_all_found:.2f} x the lawnmower's distance")
else:
    finished = [n for n, r in (("active", active), ("the lawnmower", lawn)) if r.n_found == r.n_objects]
    print(f"only {' and '.join(finished) or 'neither'} found all: no ratio")

# %% [markdown]
# Where each went, and how fast each found the litter:

# %%
# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained", dpi=72)
ll.plots.plot_scene(ax1, scene, legend=False)
ll.plots.plot_trajectory(ax1, active, color=ll.plots.COLORS["active"], label="active")
ll.plots.plot_trajectory(ax1, lawn, color=ll.plots.COLORS["lawnmower"], label="lawnmower")
ax1.legend(loc="center left", fontsize=8)
ll.plots.plot_found_vs_distance(ax2, active, color=ll.plots.COLORS["active"], label="active")
ll.plots.plot_found_vs_distance(ax2, lawn, color=ll.plots.COLORS["lawnmower"], label="lawnmower")
ax2.set(xlabel="distance travelled (m)", ylabel="objects found")
_ = ax2.legend()
# %% [markdown]
# The final map of the active run: each column's highest occupancy, with the true objects
# outlined in white. Bright voxels inside the outlines are litter the UUV confirmed; dark regions
# are seafloor it has resolved as clean; the scattered bright dots are false alarms that later
# looks would clear; teal is still at the prior (corners and wedges between legs that the search
# never needed).

# %%
fig, ax = plt.subplots(figsize=(6, 4), layout="constrained", dpi=72)
ll.plots.plot_occupancy(ax, active.final_map)
_ = ll.plots.plot_scene(ax, scene, legend=False, filled=False)

# %% [markdown]
# **From the shell**, the same episode is `litterlab episode --scene scene1 --world paper --json`,
# `litterlab compare` runs both strategies over scenes and seeds, and `litterlab figures` redraws
# the paper's figures. The numbered notebooks that follow this one rebuild each piece by hand.
