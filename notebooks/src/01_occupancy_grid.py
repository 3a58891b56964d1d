# %% [markdown]
# # 01 · The occupancy grid: eq. (1), eq. (2), and why eq. (6) has an interval term
#
# The map is a grid of voxels, each with a belief `b_i = P(m_i = 1)` that it holds litter. A
# sensor reading `z_i ∈ {0, 1}` updates it by Bayes' rule, the paper's eq. (1):
#
# $$ b_i' = \frac{P(z_i \mid m_i = 1)\, b_i}{P(z_i \mid m_i = 0)(1 - b_i) + P(z_i \mid m_i = 1)\, b_i} $$
#
# with `P(z=1 | m=1) = t̂` (true positive) and `P(z=1 | m=0) = f̂` (false alarm). We compute it by
# hand, then check litterlab's `VoxelMap.update` against it.

# %%
import math

import matplotlib.pyplot as plt
import numpy as np

import litterlab as ll

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()


def bayes(b, z, tp, fp):
    """Eq. (1), written out."""
    like1 = tp if z else 1 - tp  # P(z | m = 1)
    like0 = fp if z else 1 - fp  # P(z | m = 0)
    return like1 * b / (like0 * (1 - b) + like1 * b)


# %% [markdown]
# A sonar with `t̂ = 0.8`, `f̂ = 0.1` sees a voxel twice: a detection, then a miss.

# %%
# NBVAL_CHECK_OUTPUT
b = 0.5
for z in (1, 0):
    b = bayes(b, z, 0.8, 0.1)
    print(f"after z = {z}: b = {b:.4f}")

# %% [markdown]
# litterlab stores log-odds `l = log(b / (1 − b))`, in which eq. (1) is an addition of
# `log(P(z | m=1) / P(z | m=0))`. Same numbers, no products of small probabilities, and a clamp
# keeps `b` inside [0.001, 0.999] so no voxel ever becomes certain:

# %%
# NBVAL_CHECK_OUTPUT
m = ll.VoxelMap.from_scene(ll.Scene.paper("scene1"))
idx = np.array([0])
for z in (True, False):
    m.update(idx, np.array([z]), np.array([0.8]), np.array([0.1]))
    print(f"VoxelMap after z = {int(z)}: b = {m.b[0]:.4f}")

# %% [markdown]
# Fusion: when sonar and camera report in the same cycle, the sonar's posterior is the camera's
# prior — eq. (1) twice. Because the sensors are treated as conditionally independent, the order
# does not change the result (litterlab applies the sonar first, as the paper does).

# %%
# NBVAL_CHECK_OUTPUT
sonar, camera = (0.7, 0.05), (0.95, 0.01)
a = bayes(bayes(0.5, 1, *sonar), 0, *camera)
b2 = bayes(bayes(0.5, 0, *camera), 1, *sonar)
print(f"sonar then camera: {a:.4f}; camera then sonar: {b2:.4f}")

# %% [markdown]
# ## How fast does belief move?
#
# Repeated looks at one voxel, litter or seafloor, for a strong sensor (camera up close) and a
# weak one (sonar far away). One detection from a sensor with very few false alarms says a lot;
# a miss from a sensor that often misses says little.

# %%
rng = np.random.default_rng(0)
fig, axes = plt.subplots(1, 2, figsize=(9, 3), layout="constrained", dpi=72, sharey=True)
for ax, (name, tp, fp) in zip(axes, (("camera up close", 0.95, 0.01), ("sonar far away", 0.25, 0.01)), strict=True):
    for truth, colour in ((1, "C3"), (0, "C0")):
        for _ in range(5):
            b, trace = 0.5, [0.5]
            for _k in range(40):
                z = rng.uniform() < (tp if truth else fp)
                b = min(max(bayes(b, z, tp, fp), 0.001), 0.999)
                trace.append(b)
            ax.plot(trace, color=colour, alpha=0.6, lw=1)
    ax.axhline(0.95, color="k", ls="--", lw=0.8)
    ax.set(title=f"{name}: t = {tp}, f = {fp}", xlabel="looks")
_ = axes[0].set_ylabel("b (red: litter, blue: seafloor)")
# %% [markdown]
# ## When frames are not independent looks
#
# The traces above draw every look afresh. Eq. (1) takes every *frame* as such a look, and a sonar
# sends twenty a second. A real detector that misses an object from one range and bearing keeps
# missing it from there, so one second held still can be twenty frames of the same few hits. Here a
# sonar 8 m from scene 1's first cube, whose table expects a detection in about 80 % of frames
# there, detects it in 5 of 20 frames. The paper's update (`evidence="frame"`) sums the twenty;
# a what-if beyond the paper (`evidence="look"`, also `run_episode(..., evidence="look")`) counts a
# voxel's frames from one table cell in a row as one look whose outcome is the fraction that
# detected (README, "Counting looks, not frames").

# %%
# NBVAL_CHECK_OUTPUT
from litterlab.mapping import LatticeView, SensorUpdate
from litterlab.mapping.voxelmap import probability

scene = ll.Scene.paper("scene1")
sonar_table = ll.SensorModel.analytic("sonar")
cube = scene.objects[0]
pose = ll.Pose(cube.center[0] - 8, cube.center[1], scene.depth, 0.0)  # facing the cube, 8 m off
for evidence in ("frame", "look"):
    vm = ll.VoxelMap.from_scene(scene)
    step = SensorUpdate(ll.Sonar.paper(), sonar_table, LatticeView(vm), vm, evidence=evidence)
    for k in range(20):  # one second at 20 Hz: a hit in every fourth frame
        idx, bins = step.in_view(pose)
        step.update(idx, bins, np.full(idx.size, k % 4 == 0))
    b_cube = probability(vm.object_logodds()[0])
    print(f"evidence={evidence!r}: the cube's largest b after 5 hits in 20 frames = {b_cube:.3f}")
# %% [markdown]
# Summed frame by frame, a cube that the sonar plainly sees now and then reads as empty floor
# after one second; counted as one look it is still undecided. Which count stands for the real
# detector is a question of how its misses repeat; the README measures what each does to the
# paper's searches.
# %% [markdown]
# ## Entropy, eq. (2)
#
# $h_i = -(b_i \log b_i + (1-b_i)\log(1-b_i))$ measures how unsure the map is about voxel `i`:
# `ln 2 ≈ 0.693` nats at the prior, near 0 once resolved either way.

# %%
# NBVAL_CHECK_OUTPUT
for bb in (0.5, 0.8, 0.95, 0.999):
    h = -(bb * math.log(bb) + (1 - bb) * math.log(1 - bb))
    m.logodds[0] = math.log(bb / (1 - bb))
    print(f"b = {bb:<5}: h = {h:.4f} nats; VoxelMap.entropy() = {m.entropy()[0]:.4f}")

# %% [markdown]
# ## Why eq. (6) adds an interval term
#
# The planner scores a waypoint `w` by `Σ_{i∈φ(w)} h_i + α·I(b_lo ≤ b_i ≤ b_hi)`. Entropy alone
# is symmetric: a voxel at `b = 0.8` (probably litter, worth confirming) is *less* attractive than
# one at the prior, because it is already less uncertain. Left alone, entropy spreads the search
# evenly, like a lawnmower. The indicator adds `α` for voxels that look like litter but are not
# yet confirmed (`b_lo = 0.7 ≤ b ≤ b_hi = 0.95`), so a half-seen object pulls the UUV back.

# %%
bs = np.linspace(0.001, 0.999, 500)
h = -(bs * np.log(bs) + (1 - bs) * np.log(1 - bs))
fig, ax = plt.subplots(figsize=(6, 3), layout="constrained", dpi=72)
for alpha in (0, 1, 5):
    ax.plot(bs, h + alpha * ((bs >= 0.7) & (bs <= 0.95)), label=f"alpha = {alpha}")
ax.set(xlabel="occupancy b", ylabel="value of one voxel in eq. (6)")
_ = ax.legend()
# %% [markdown]
# With `α = 5` one unconfirmed litter voxel (5.5) is worth about eight unexplored ones (0.69): the paper’s
# balance between exploring and confirming. Notebook 00 runs the planner; its value per voxel is
# `ll.ActivePlanner(alpha=5).values(vmap)`.

# %%
# NBVAL_CHECK_OUTPUT
p = ll.ActivePlanner(alpha=5.0, bounds=(0.7, 0.95))
m.logodds[:3] = [0.0, math.log(0.8 / 0.2), math.log(0.99 / 0.01)]
print("values at b = 0.5, 0.8, 0.99:", np.round(p.values(m)[:3], 4))
