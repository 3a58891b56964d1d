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
for q, _paper, single, spread in ll.experiments.results_rows()[9:]:
    print(f"{q:<40} | ours: {single:>8}, median [IQR] {spread}")

# %% [markdown]
# ## Random layouts
#
# `Scene.random(seed)` scatters clusters of cubes and spheres over the paper's area. In model
# mode (notebook 05: optimistic, but fast), 5 layouts × 3 seeds, active against lawnmower, with
# the shipped sonar (silent at its `T = 8`, notebook 04) and with the same sonar at `T = 1`:

# %%
from litterlab.mapping.calibrate import tables_at

layouts = [ll.Scene.random(seed=k) for k in range(5)]
cam = ll.SensorModel.load("camera")
sonars = {"shipped, T = 8": ll.SensorModel.load("sonar"), "T = 1": tables_at("sonar", 1.0)}
ratios = {}
for key, son in sonars.items():
    models = {"camera": cam, "sonar": son}
    rows = ll.experiments.compare(
        layouts,
        ["active", "lawnmower"],
        seeds=range(3),
        progress=False,
        models=models,
        max_distance=150.0,
    )
    ratios[key] = ll.experiments.ratio_table(ll.experiments.summarise(rows))

# %%
# NBVAL_CHECK_OUTPUT
for key, table in ratios.items():
    cells = "  ".join(f"{r['scene']}: {r['ratio']:.2f}" for r in table)
    print(f"sonar {key:<15} active / lawnmower median distance:  {cells}")

# %%
fig, ax = plt.subplots(figsize=(6, 3), layout="constrained", dpi=72)
width = 0.38
for k, (key, table) in enumerate(ratios.items()):
    x = np.arange(len(table)) + (k - 0.5) * width
    ax.bar(x, [r["ratio"] for r in table], width, label=f"sonar {key}")
ax.axhline(1.0, color="k", lw=0.8, ls="--")
ax.set_xticks(np.arange(len(layouts)), [f"random {k}" for k in range(len(layouts))])
ax.set(ylabel="active / lawnmower\n(distance to find all)", title="below 1: active search wins")
_ = ax.legend(fontsize=8)

# %% [markdown]
# With the shipped sonar silent, both strategies search with the camera alone, and where the
# lawnmower's 12 m lanes miss objects the ratio is 0 (the lawnmower never finds all within
# 150 m: active search wins outright; on random-4 both finish and active needs 0.48×). With the
# sonar at `T = 1` both see farther: active search needs 0.17–0.25× the lawnmower's distance on
# three layouts and ties on the two where the lawnmower's first lane passes the litter.
# Notebook 09 repeats the comparison over 20 layouts.
