# %% [markdown]
# # 07 · A second scenario, and layouts nobody chose
#
# The paper checks robustness on a second scene whose clusters line up along the top of the
# area (§IV, Fig. 10): "active search maintains its advantage". We rerun it in pipeline mode over
# 10 seeds, and then go further than the paper: random layouts (`Scene.random`), in model mode.

# %%
import matplotlib.pyplot as plt
import numpy as np

import litterlab as ll
from litterlab import figures

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()

# %%
fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), layout="constrained", dpi=72)
for ax, name in zip(axes, ("scene1", "scene2"), strict=True):
    ll.plots.plot_scene(ax, ll.Scene.paper(name), legend=name == "scene1")
    ax.set_title(name)
_ = axes[0].legend(loc="center", fontsize=8)

# %% [markdown]
# ## Scene 2, pipeline mode, 10 seeds

# %%
figures.show("scene2_active_vs_lawnmower")

# %%
# NBVAL_CHECK_OUTPUT
for q, _paper, single, spread in ll.experiments.results_rows()[9:11]:
    print(f"{q:<40} | ours: {single:>8}, median [IQR] {spread}")

# %% [markdown]
# ## Random layouts
#
# `Scene.random(seed)` scatters clusters of cubes and spheres over the paper's area. In
# persistent model mode (notebook 04: the tables, with a detector's persistence; fast), 2
# layouts × 2 seeds, the paper's planner against the lawnmower, in both worlds, each under its own
# detection rule (the seabed's validated threshold; about 40 s;
# notebook 09 reads 20 layouts × 3 seeds per world from the committed `layouts` preset):

# %%
layouts = [ll.Scene.random(seed=k) for k in range(2)]
ratios = {}
for world in ll.worlds.names():
    rows = ll.experiments.compare(
        layouts,
        ["active-paper", "lawnmower"],
        seeds=range(2),
        progress=False,
        measurement="model-persistent",
        world=world,
        max_distance=150.0,
    )
    ratios[world] = ll.experiments.ratio_table(ll.experiments.summarise(rows))

# %%
# NBVAL_CHECK_OUTPUT
for key, table in ratios.items():
    cells = "  ".join(f"{r['scene']}: {r['ratio']:.2f}" for r in table)
    print(f"{key:<7} world, active / lawnmower median distance:  {cells}")

# %%
fig, ax = plt.subplots(figsize=(6, 3), layout="constrained", dpi=72)
width = 0.38
for k, (key, table) in enumerate(ratios.items()):
    x = np.arange(len(table)) + (k - 0.5) * width
    r = np.array([row["ratio"] for row in table])
    ax.bar(x, np.minimum(r, 2.0), width, label=f"{key} world")  # inf (only active never finishes) drawn at 2
    for xi in x[r == 0]:  # 0: only the lawnmower never finishes, a bar of no height
        ax.text(xi, 0.02, "lawn-\nmower\nnever", ha="center", va="bottom", fontsize=7)
ax.axhline(1.0, color="k", lw=0.8, ls="--")
ax.set_xticks(np.arange(len(layouts)), [f"random {k}" for k in range(len(layouts))])
ax.set(ylabel="active / lawnmower\n(distance to find all)", title="below 1: active search wins; 2: active never")
_ = ax.legend(fontsize=8)

# %% [markdown]
# The printed ratios are the medians of 2 seeds per layout (0: only the lawnmower never finds all
# within 150 m; inf: only active search never does). Notebook 09 repeats the comparison over 20
# layouts in each world.
#
# ## Held-out layouts, pipeline mode
#
# Five more layouts, `Scene.random` seeds 101–105 (`experiments.settings.HELD_OUT_LAYOUTS`),
# were set aside before the paper's `T` was fitted on scene 1 and never looked at during the
# fit. Each gets every curve of scene 1 — active and lawnmower, and fused, sonar alone and
# camera alone on the 3 m grid — in the paper world's pipeline mode, 3 seeds a curve (cached;
# `litterlab figures --world paper --only held_out_layouts --recompute` reruns them). Per layout
# and seed, active / lawnmower and fused / the better single sensor, of the distance to find
# everything:

# %%
figures.show("held_out_layouts")

# %%
# NBVAL_CHECK_OUTPUT
for r in ll.experiments.held_out_ratios():
    d = {k: ", ".join(f"{x:.1f}" if np.isfinite(x) else "never" for x in v) for k, v in r.distances.items()}
    print(f"random-{r.layout} ({r.n_objects} objects): active {d['active']} m, lawnmower {d['lawnmower']} m")
    print(f"    fused {d['fused']} m, sonar {d['sonar']} m, camera {d['camera']} m")

# %% [markdown]
# Pooled over the 15 layout-seeds, active / lawnmower is a median 1.13 [IQR 0.00, 3.84] and fused
# / best single 1.03 [0.98, 3.05] (0.00: only the lawnmower, or the better single sensor, never
# finished within 150 m). The paper's findings, which hold on scene 1, where `T` was fitted, and on
# scene 2, do not carry to these layouts: active search finishes before the lawnmower on
# random-102 and 103, where the lawnmower never finishes, and after it, or never, on 101, 104 and
# 105; fused trails the better single sensor on 101 and 104, ties it on 102 and 103, and never
# finishes on 105; the camera alone never finishes any layout.
#
# Why, traced on random-101 (`scripts/decision_scores.py --world paper --scene random-101
# --max-distance 150`, seed 0, which reproduces the cached episode): the first leg passes 3.1 m from
# the sphere at (25.6, 12.5) with the sphere at the edge of the camera's field, and leaves it at the
# clamp, b = 0.001, as the sonar's misses pile up. The camera segments it in 118 frames, at scores
# of 0.38–0.78 under its `T` = 4, and the paper's 0.8 keeps none (`scripts/object_evidence.py`;
# notebook 06 meets the same line with the camera alone). After that leg the corner views tie within 1 %,
# and eq. (6), with no travel cost, flies the east edge back and forth, never nearer the sphere than
# 9.4 m. A voxel at the clamp has no entropy left and sits outside [b_lo, b_hi], so eq. (6) gives it
# no value; a sonar hit at 14.7 m confirms it only at 147.8 m, where the lawnmower took 46.6 m.
# Random-105 goes the same way, and one sphere is never found. These are mechanisms scene 1 shows
# too (notebooks 05 and 06): no travel cost, and a detector's misses at one geometry counted as
# independent.
