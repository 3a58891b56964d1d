# %% [markdown]
# # 02 · The simulator: what the camera and the sonar see
#
# The paper rendered its sensor images in the MARUS Unity simulator. litterlab has its own, on
# open3d's `RaycastingScene`: the seafloor mesh comes from the known height field, each litter
# object is a mesh with its instance index, and rays are cast from the sensor's mount on the UUV.
# Every frame comes with its **ground-truth instance mask** — what the segmenter learns from.
#
# * **Camera** (160 × 120, 60° vertical FOV, pitched 45° down): underwater image formation after
#   Akkaynak & Treibitz (2018), `I = J·E·e^(−β_D d) + B∞(1 − e^(−β_B d))`, lit by daylight and a
#   lamp on the UUV, with a sand texture, per-object albedo, shot and read noise, and a turbidity
#   knob that multiplies the water's beam attenuation c.
# * **Forward-looking sonar** (120° × 60°, 30 m, 200 range bins × 96 beams, 900 kHz): echoes from
#   the first hit of a few hundred rays per beam through the sonar equation — source level,
#   two-way spreading and absorption, per-material backscatter, side lobes, K-distributed
#   reverberation — then receiver noise, the partial time-varied gain real sonars apply and a
#   dB display window. Only first hits return, so objects cast acoustic shadows.
#
# Every frame is rendered in a **world** (`ll.worlds`): `paper`, the world the paper's
# experiment ran in (no natural clutter, clear water, c = 0.13 /m), and `seabed` (boulders,
# slabs, cobbles and shell patches, coastal water, c = 0.35 /m). The same scene renders in
# either: `ll.sim.render_camera(scene, pose, world="seabed")`.

# %%
import matplotlib.pyplot as plt
import numpy as np

import litterlab as ll

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()
scene = ll.Scene.paper("scene1")
poses = {
    "facing the lower-right cubes": ll.Pose(27.5, 5.0, -18.0, 0.0),
    "turning towards them": ll.Pose(29.5, 3.0, -18.0, 1.2),
    "upper-left cluster": ll.Pose(6.0, 16.0, -18.0, 0.6),
}

# %% [markdown]
# ## The camera from three poses (instance outlines in white), in both worlds

# %%
fig, axes = plt.subplots(2, 3, figsize=(10, 5.2), layout="constrained", dpi=72)
for row, world in enumerate(ll.worlds.names()):
    for ax, (name, pose) in zip(axes[row], poses.items(), strict=True):
        f = ll.sim.render_camera(scene, pose, seed=0, world=world)
        ll.plots.plot_camera_frame(ax, f, title=f"{name} ({world})")

# %% [markdown]
# The frame carries the image, the instance map (−1 background, else the object's index in
# `scene.objects`) and the class label map:

# %%
# NBVAL_CHECK_OUTPUT
f = ll.sim.render_camera(scene, poses["facing the lower-right cubes"], seed=0)
print(f.image.shape, f.image.dtype, "objects in view:", [int(j) for j in np.unique(f.instance) if j >= 0])
print("pixels per object:", {int(j): int((f.instance == j).sum()) for j in np.unique(f.instance) if j >= 0})

# %% [markdown]
# ## Range and water
#
# Red light is absorbed first, so colours fade to blue-green with distance, and the veil of light
# scattered back by the water buries what is far. The water is set by its beam attenuation c
# (1/m at 532 nm) and lit by daylight: the top row is the clear ocean's measured 0.13 /m (the
# paper's world), the middle row coastal water's 0.35 /m (the seabed world), the bottom row a
# turbid harbour's 0.58 /m. A red crate, dark in green against the sand, keeps some contrast
# out to 6–8 m of slant range in coastal water (`tests/test_sim.py`); the orange buoy below,
# whose green matches the sand's, is gone by 4 m ahead there, and in the harbour by 2 m. The
# buoy, moved away from the camera (columns):


# %%
def buoy_at(d):
    return ll.Scene.from_dict(
        {
            "bounds": [[0, 40], [0, 30]],
            "depth": -18.0,
            "seafloor": {"z": -21.0, "relief": 0.1, "seed": 3},
            "objects": [{"class": "sphere", "center": [5.4 + d, 15.0], "size": 0.5}],
        }
    )


pose = ll.Pose(5.0, 15.0, -18.0, 0.0)
fig, axes = plt.subplots(3, 3, figsize=(8, 4.9), layout="constrained", dpi=72)
waters = {"paper world": 0.13, "seabed world": 0.35, "turbid harbour": 0.58}
for i, (water, c) in enumerate(waters.items()):
    for j, d in enumerate((2.0, 4.0, 6.5)):
        f = ll.sim.render_camera(buoy_at(d), pose, seed=0, beam_attenuation=c)
        ll.plots.plot_camera_frame(axes[i, j], f, masks=False, title=f"{d} m ahead, c = {c} /m ({water})")

# %% [markdown]
# ## The sonar's echo chain: what fades with range
#
# The echo of a patch that returns from range r falls as r⁻⁴ (two-way spreading of a point
# target) times e^(−2αr) (absorption: Francois & Garrison give α = 0.28 dB/m at 900 kHz). The
# source level SL = 190 dB re 1 µPa at 1 m makes it a level in µPa²; the receiver adds noise
# (the sea's thermal floor, Mellen 1952, plus a 6 dB noise figure, over the 5 kHz a 15 cm range
# bin needs, less the beam's directivity); then the **partial** time-varied gain real sonars
# apply, `30 log r + 2αr` (the spreading the SeaBat manuals advise starting from): it evens out
# the seafloor's area reverberation, not a small object's r⁻⁴, so litter's displayed echo falls
# by 10 log r while the amplified noise rises by 30 log r + 2αr. The display maps 50 dB below
# a top set 6 dB above a plastic crate's echo, so plastic does not clip and rock can.
#
# A 0.5 m cube and sphere straight ahead, on sand 3 m below the sonar:

# %%
ranges = np.arange(4.0, 29.5, 2.0)
budget = {k: ll.sim.echo_vs_range(ranges, klass=k) for k in ("cube", "sphere")}
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.2), layout="constrained", dpi=72)
for k, e in budget.items():
    a.plot(ranges, e["level_db"], label=f"{k}: echo level")
    a.plot(ranges, e["shown_db"], ls="--", label=f"{k}: after the TVG")
    b.plot(ranges, e["snr_db"], label=k)
a.plot(ranges, budget["cube"]["noise_db"], "k:", label="receiver noise")
a.set(xlabel="distance ahead (m)", ylabel="dB re 1 µPa²", title="brightest cell of the object")
b.set(xlabel="distance ahead (m)", ylabel="SNR (dB)", title="signal over receiver noise")
a.legend(fontsize=7)
_ = b.legend()

# %%
# NBVAL_CHECK_OUTPUT
e = budget["cube"]
print(f"cube SNR: {e['snr_db'][0]:.0f} dB at {ranges[0]:g} m, {e['snr_db'][-1]:.0f} dB at {ranges[-1]:g} m")
print("falls with range:", bool(e["snr_db"][0] > e["snr_db"][-1] + 20))

# %% [markdown]
# The signal fades — the cube's SNR falls by about 30 dB across the fan — but at any realistic
# source level a 0.5 m object stays well above the receiver's noise inside 30 m (the SNR would
# reach 0 dB near 60 m). What shrinks with range is the object in the image: 29 cells at 4 m,
# 5 at 25 m, one 1.25° beam wide. That is what a segmenter's confidence follows, and what the
# temperature of notebook 03 then cuts (the tables of notebook 04).
#
# ## The sonar: polar frames and fans
#
# The raw frame is polar — rows are range bins (near first), columns are beams (port first).
# The fan view resamples it to metres. Note the bright returns of the litter, the dark acoustic
# shadow behind each object, the seabed fading with range into the receiver's noise, and the
# dark near field before the lower edge of the vertical aperture reaches the floor (about 4 m).
# The bottom row is the seabed world: rocks echo brighter than plastic.

# %%
sonar_poses = {
    "from the south": ll.Pose(20.0, 4.0, -18.0, 0.0),
    "mid-area, yaw 23°": ll.Pose(22.0, 10.0, -18.0, 0.4),
    "west edge": ll.Pose(5.0, 12.0, -18.0, 0.7),
}
fig, axes = plt.subplots(2, 3, figsize=(11, 6.2), layout="constrained", dpi=72)
for k, (name, pose) in enumerate(sonar_poses.items()):
    f = ll.sim.render_sonar(scene, pose, seed=0)
    ll.plots.plot_sonar_fan(axes[0, k], f, title=name)
    seabed = ll.sim.render_sonar(scene, pose, seed=0, world="seabed")
    ll.plots.plot_sonar_fan(axes[1, k], seabed, title=f"{name}, seabed")

# %% [markdown]
# The ground truth agrees with the geometry: the cells labelled with an object sit at its range and
# bearing (within a bin and the object's own size).

# %%
# NBVAL_CHECK_OUTPUT
son = ll.Sonar.paper()
pose = sonar_poses["from the south"]
f = ll.sim.render_sonar(scene, pose, seed=0)
r_true, th_true = son.range_bearing(pose, scene.object_centers())
for j in np.unique(f.instance[f.instance >= 0]):
    rows, cols = np.nonzero(f.instance == j)
    print(
        f"object {j}: mask at {f.ranges[rows].mean():5.1f} m, {np.degrees(f.bearings[cols].mean()):6.1f} deg;"
        f" true centre {r_true[j]:5.1f} m, {np.degrees(th_true[j]):6.1f} deg"
    )

# %% [markdown]
# **Datasets.** `litterlab dataset --sensor camera --split train --n 2000 --seed 0` renders
# frames with no object, one, or several (both classes, varied range and bearing, some cut by
# the image edge) into `data/datasets/paper/camera_train.npz` (`--world seabed`: on floors with
# natural clutter, in coastal water of varied turbidity); the next notebook trains on them.

# %% [markdown]
# ## From a frame to the map's voxels
#
# A frame informs the voxels its sensor sees. `Sensor.in_view` is the definition, on any points
# (here every voxel centre of the map, 0.2 m voxels in a 0.6 m band above the floor);
# `LatticeView.query` answers the same question on the map's lattice at every sensor sample of an
# episode. It is compiled (numba), and beside it stays `query_reference`, the same arithmetic in
# numpy, readable top to bottom; the tests hold the two equal bit for bit.

# %%
# NBVAL_CHECK_OUTPUT
from litterlab.mapping import LatticeView

vmap = ll.VoxelMap.from_scene(scene)
view = LatticeView(vmap)
pose = sonar_poses["mid-area, yaw 23°"]
by_definition = np.flatnonzero(son.in_view(pose, vmap.centers))
compiled, _ = view.query(son, pose)
reference, _ = view.query_reference(son, pose)
print(f"{vmap.size} voxels in the map, {by_definition.size} in the sonar's view")
print("compiled query == definition:", np.array_equal(np.sort(compiled), by_definition))
print("compiled query == numpy reference:", np.array_equal(compiled, reference))

# %%
# NBVAL_IGNORE_OUTPUT
import timeit

for name, fn in (
    ("in_view on every centre", lambda: son.in_view(pose, vmap.centers)),
    ("numpy reference", lambda: view.query_reference(son, pose)),
    ("compiled", lambda: view.query(son, pose)),
):
    print(f"{name:>24}: {min(timeit.repeat(fn, number=20, repeat=3)) / 20 * 1e3:.2f} ms")
