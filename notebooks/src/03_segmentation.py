# %% [markdown]
# # 03 · Segmentation: a compact U-Net, and what temperature does to its confidence
#
# The paper trained Mask R-CNN (ResNet-50 FPN, COCO weights) per sensor. Neither torchvision nor
# downloadable weights exist here, so litterlab trains its own compact segmenter in plain torch
# — one architecture, one model per sensor — and keeps the paper's interface: **instances, each
# with a mask, a class and a score**. The network gives per-pixel logits `l_c` for
# {background, cube, sphere}; instances are connected components of each class. Like Mask
# R-CNN's box head, which classifies one pooled region, litterlab pools each instance's logits
# over its mask and applies eq. (3) at temperature `T` to the pooled logits:
# `P_c = exp(l_c/T) / Σ exp(l_c'/T)`. Two confidences come out:
#
# * `score = P_class` — how sure it is of *cube* or *sphere*: the paper's detection figures,
#   and what the paper's rule (the default, `rule="paper"`) thresholds at 0.8 in the sweeps and
#   the pipeline;
# * `litter = 1 − P_background` — how sure it is that the blob is litter at all, what the
#   `rule="litter"` setting thresholds instead (the map only asks "is there litter here").
#
# Each world has its own detectors, trained on its own frames (`litterlab train --world W`);
# this notebook uses the paper world's. Its sonar reports one class, `litter` (the blobs of
# foreground pixels, scored `1 − P_background`): a 0.5 m object is a few 1.25° beams across, and
# the sonar network, sure that it sees litter, is much less sure which kind (below).

# %%
import matplotlib.pyplot as plt
import numpy as np

import litterlab as ll
from litterlab.detect.train import DEFAULT_SIZES, get_dataset

# %config InlineBackend.figure_formats = ["jpeg"]
ll.plots.use_style()

# %% [markdown]
# ## Data
#
# Training frames come from the simulator (`litterlab dataset`): no object, one, or several,
# both classes, at varied ranges and bearings. Split sizes and seeds are recorded in the model
# card. Here are a few test frames with their ground-truth outlines (rendered on first use,
# then read from `data/datasets/`).

# %%
test = {
    s: get_dataset(s, "test", DEFAULT_SIZES["test"], seed=0, progress=False, world="paper") for s in ("camera", "sonar")
}
fig, axes = plt.subplots(2, 4, figsize=(11, 4.6), layout="constrained", dpi=72)
for k in range(4):
    ll.plots.plot_camera_frame(
        axes[0, k],
        ll.sim.CameraFrame(test["camera"].images[k], test["camera"].instance[k], test["camera"].label[k], None, None),
    )
    axes[1, k].imshow(test["sonar"].images[k], cmap="copper", aspect="auto", origin="lower", vmax=230)
    axes[1, k].contour(test["sonar"].instance[k] >= 0, levels=[0.5], colors="c", linewidths=0.7, origin="lower")
    axes[1, k].set_axis_off()

# %% [markdown]
# ## Training
#
# `litterlab train --sensor camera --world paper` (the camera 16 epochs, about 22 minutes on 2
# CPU cores; the sonar 8, 13 minutes) trains on its sensor's loss (`ll.detect.losses.LOSSES`:
# class-weighted cross-entropy, the sonar's plus a soft Dice loss, below), keeps the epoch
# with the lowest validation loss, evaluates at `T = 1` and at the paper's `T`, and writes
# `data/worlds/paper/models/camera.pt` with a JSON card. This notebook loads the shipped
# weights; set `RETRAIN = True` to train again (it overwrites them). Training is bit-identical
# for the same seed, frames and torch thread count (`LITTERLAB_TRAIN_THREADS`, default every
# core, recorded in the card as `training.threads`); another count sums in another order, and
# the weights drift apart from the first epoch on.

# %%
RETRAIN = False
if RETRAIN:
    from litterlab.detect.train import train_detector

    for sensor in ("camera", "sonar"):
        train_detector(sensor, world="paper")
dets = {s: ll.detect.load_detector(s, world="paper") for s in ("camera", "sonar")}
dets

# %% [markdown]
# The model cards record the data, the training and the test metrics (COCO mask AP via
# pycocotools, at `T = 1` and at the paper's `T`; AP25 is the same at IoU ≥ 0.25):

# %%
# NBVAL_CHECK_OUTPUT
for s, d in dets.items():
    c = d.card
    print(f"{s}: {c['parameters']} parameters, {c['training']['epochs']} epochs, {c['train_minutes']:.1f} min")
    for t, m in c["metrics"].items():
        per = ", ".join(f"{k} {v['AP50']:.2f} (AP25 {v['AP25']:.2f})" for k, v in m["per_class"].items())
        print(
            f"  T={float(t):g}: AP50 {m['AP50']:.3f} ({per}), AP {m['AP']:.3f}, "
            f"score >= 0.8: {100 * m['share_above_0.8']:.0f} %, true ones >= 0.9: "
            f"{100 * m['share_tp_above_0.9']:.0f} %, litter >= 0.8: {100 * m['litter_share_above_0.8']:.0f} % "
            f"(of those right: {100 * m['litter_precision_kept']:.0f} %)"
        )

# %% [markdown]
# The sonar's AP50 counts every object of its 30 m fan, and an object shrinks with range: a
# 0.5 m cube fills 29 cells at 4 m and 5 at 25 m (notebook 02), while its echo stays far above
# the receiver's noise. So its card also gives AP50 with every mask cut to the nearest 8, 12, 16
# and 20 m, here beside the seabed world's sonar, which sees through coastal water and among
# rocks:

# %%
# NBVAL_CHECK_OUTPUT
for world in ("paper", "seabed"):
    m = ll.detect.load_detector("sonar", world=world).card["metrics"]["1.0"]
    within = ", ".join(f"{k} m {v['AP50']:.3f}" for k, v in m["AP50_within_m"].items())
    print(f"{world:<6} sonar: AP50 {m['AP50']:.3f} over the fan; within {within}")

# %% [markdown]
# In the paper's world the sonar keeps its AP50 at every reach. On the seabed it falls from 0.85
# within 12 m to 0.62 over the whole fan, just over the seabed's target (AP50 ≥ 0.6), which its
# world's recipe reaches by training 20 epochs and choosing on the validation split where a cell
# joins a mask (the network's litter probability above 0.2) and how small an instance may be
# (2 cells).
#
# The detector it replaced, 8 epochs and the plain argmax masks, reached 0.52, and not because the
# echo fades: litter's brightest cell reads a median 173–190 of 255 at every range, against 24–50 on
# bare seafloor at the same ranges beyond 12 m (`scripts/sonar_misses.py`, README "Detection").
#
# From 12 m on a 0.5 m object is a few cells, the size of a rock's echo, and a network trained among
# rocks leaves many such blobs alone; the longer training and the looser masks together keep more of
# them (AP50 0.74 within 20 m, against 0.63), at the price of more rocks taken for litter (74 % of
# the kept detections on litter, against 84 %).

# %% [markdown]
# ## The paper's detection figures
#
# Confidence histograms (Fig. 2), precision-recall at IoU ≥ 0.5 (Fig. 3) and example outputs
# (Fig. 4), each drawn by the figure registry that `litterlab figures` uses.

# %%
from litterlab import figures

figures.show("confidence_histograms")

# %%
figures.show("pr_curves")

# %%
figures.show("detection_outputs")

# %% [markdown]
# ## Can the sonar tell a cube from a sphere?
#
# Per range of the test split's objects, at `T = 1`, with the network's two litter classes kept
# apart: the share that some detection overlaps, that the best one names the right class, that
# it names it with class score ≥ 0.8 (the paper's rule, class by class), and that it holds with
# litter confidence ≥ 0.8:

# %%
# NBVAL_CHECK_OUTPUT
from litterlab.detect.evaluate import resolution_by_range

for s, edges in (("sonar", [0, 4, 8, 12, 16, 20, 25, 30]), ("camera", [0, 3, 5, 8])):
    lg = np.concatenate([dets[s].logits(test[s].images[k : k + 32]) for k in range(0, len(test[s]), 32)])
    r = resolution_by_range(lg, test[s], edges)
    print(f"{s}: range bin (m), objects, seen, right class, right class >= 0.8, litter >= 0.8")
    for b in range(len(edges) - 1):
        print(
            f"  {edges[b]:>2}-{edges[b + 1]:<2} {r['n'][b]:4d}  {r['seen'][b]:.2f}  {r['right_class'][b]:.2f}"
            f"  {r['class_kept'][b]:.2f}  {r['litter_kept'][b]:.2f}"
        )

# %% [markdown]
# The sonar sees 97 % of the objects out to 12 m, 90–92 % to 20 m and 67–76 % beyond, and is
# sure it is litter whenever it sees one, but names the class right on only 47–64 % — a coin
# toss — and passes 0.8 on the class score on at most 19 % of them from 4 m on (its loss weighs
# the two litter classes alike and its Dice term asks only for the foreground). So, as the paper's rule
# allows, the sonar reports the one class it can resolve, `litter`, and "the target class at
# ≥ 0.8" reads that class (`ll.worlds.get("paper").classes`). The camera keeps both.

# %% [markdown]
# At `T = 1` both are near-ideal, as the paper's were: the camera's AP@0.5 is 0.95 for cubes and
# 0.98 for spheres, and every one of its true detections scores at least 0.9; so does every one
# of the sonar's. The sonar's AP@0.5, 0.86, is the mask overlap of objects 5–12 cells across,
# where the ground truth (the cells the rays that hit the object return into) and the network's
# blob can differ by a cell, which halves the IoU; at IoU ≥ 0.25, the overlap the calibration
# counts, it is 0.91.
#
# How do the masks sit on the truth? Per object of the first 60 sonar test frames, the detection
# that overlaps it best, its area against the ground truth's, and their extents in range bins
# and beams (`ll.detect.evaluate.mask_extents`):

# %%
# NBVAL_CHECK_OUTPUT
ext = ll.detect.evaluate.mask_extents(dets["sonar"], test["sonar"].images, test["sonar"].instance, n=60)
print(
    f"{len(ext)} objects: median IoU {np.median(ext[:, 0]):.2f}, detected area / ground truth "
    f"{np.median(ext[:, 1] / ext[:, 2]):.2f}, extent +{np.median(ext[:, 3]):.0f} range bins, "
    f"+{np.median(ext[:, 4]):.0f} beams"
)

# %% [markdown]
# The masks have the truth's area and extent. They did not when the sonar trained on the
# camera's loss: litter covers well under 1 % of a sonar frame, so the inverse-frequency
# cross-entropy weighted litter pixels 30 times a background pixel
# (`ll.detect.losses.class_weights`), and a network trained so learns logits shifted by
# ln 30 ≈ 3.4 nats toward litter — at a blob's edge, where the evidence is even, the argmax said
# litter, the masks came out twice the truth's area and AP@0.5 was 0.33. The sonar now trains at
# weights 1 / 5 / 5 plus a soft Dice loss, `1 - 2|F∩G| / (|F| + |G|)` on the foreground, which
# counts a mask's extra cells against its overlap (`ll.detect.losses.CrossEntropyDice`; the
# measurements behind the choice are in the README, "The sonar's loss").
#
# So what keeps the sonar's AP@0.5 at 0.86 rather than 0.9? Not the masks of the objects it
# finds. Split the test objects by how many cells their ground truth holds, and ask of each
# whether some detection overlaps it at IoU ≥ 0.25 and ≥ 0.5, or touches it at all
# (`ll.detect.evaluate.recall_by_size`):

# %%
# NBVAL_CHECK_OUTPUT
from litterlab.detect.evaluate import recall_by_size
from litterlab.detect.train import truth_and_logits

gts, lg = truth_and_logits(dets["sonar"], test["sonar"])
for r in recall_by_size(gts, [dets["sonar"].instances(x, 1.0) for x in lg]):
    print(
        f"{r['cells']:>5} cells: {r['n']:3d} objects, IoU >= 0.25 {r['recall@0.25']:.2f}, "
        f">= 0.5 {r['recall@0.5']:.2f}, untouched {r['untouched']:.2f}"
    )

# %% [markdown]
# Every object of 8 cells or more is found; the misses are all among the 4–7-cell ones (far, or
# barely in the beam), more than half of the split, and 13 % of those no detection touches, though
# their echo is plain in the frame (a median peak of 166 on the object against 21 around it:
# `scripts/sonar_misses.py`). The network does see them: 40 of the 41 carry a cell at P(litter) >
# 0.9, in a blob of 1–3 cells, and the detector drops every blob under 4 cells (`MIN_PIXELS`).
# Four what-ifs, measured and not shipped, each leave AP@0.5 below 0.9: training 16 epochs instead
# of 8 (0.85, tighter masks, the same misses), training on one litter class instead of cube and
# sphere (0.87), masks where litter beats background rather than the argmax of three classes
# (0.87), and a mask level and smallest blob chosen on the validation split (P(litter) > 0.3, 3
# cells: 0.89 on test; `--postprocess`) (README "Detection").
#
# ## Why a temperature?
#
# At `T = 1` the networks are sure of almost everything they find — too good to be true for real
# underwater sensing, the paper's point. Dividing the logits by `T > 1` flattens the softmax: the
# masks do not change (the argmax does not), but confidences spread out and fewer detections pass
# the 0.8 threshold. The paper raised `T` on purpose and does not say by how much; the project
# infers the paper's `T` once, on scene 1 (notebook 04): `T_camera = 4`, `T_sonar = 18` (this sonar
# is so sure of what it finds that only a large `T` degrades it). Beside it the card records the `T`
# a calibration criterion would pick (the lowest validation Brier score of the class scores against
# being right), which is a different question — how much to trust a score — from the paper's:

# %%
# NBVAL_CHECK_OUTPUT
for s, d in dets.items():
    brier = d.card["temperature_brier_val"]
    print(
        s,
        "paper's T =",
        d.temperature,
        "| Brier would pick",
        d.card["temperature_brier"],
        "| Brier by T:",
        {k: round(v, 4) for k, v in brier.items()},
    )

# %% [markdown]
# ## Eq. (3) by hand
#
# One camera test frame: the network's per-pixel logits `l_c` for {background, cube, sphere},
# and the detector's most confident instance. Pool the logits over its mask (the mean per
# class), apply eq. (3) at a temperature, and read off the two confidences —
# `score = P_class` and `litter = 1 − P_background` — then ask the package for the same
# instance at that `T`:

# %%
# NBVAL_CHECK_OUTPUT
det = dets["camera"]
k = next(k for k, inst in enumerate(test["camera"].instance) if (inst >= 0).sum() > 200)
frame = test["camera"].images[k]
logits_c = det.logits(frame)[0].astype(np.float64)  # (3, H, W)
top = det(frame)[0]  # the detector's instances at its own T, most confident first
pooled = logits_c[:, top.mask].mean(axis=1)  # one logit per class for the region
c = 1 if top.label == "cube" else 2
for T in sorted({1.0, det.temperature, 8.0}):
    e = np.exp(pooled / T)
    P = e / e.sum()  # eq. (3): P_c = exp(l_c / T) / sum_c' exp(l_c' / T)
    same = next(i for i in ll.detect.instances_from_logits(logits_c, T) if np.array_equal(i.mask, top.mask))
    assert np.isclose(P[c], same.score, rtol=1e-9)
    assert np.isclose(1 - P[0], same.litter, rtol=1e-9)
    print(
        f"T = {T:g}: pooled logits {np.round(pooled, 2)} -> P = {np.round(P, 3)}; "
        f"{top.label} score {P[c]:.3f}, litter {1 - P[0]:.3f} (the package's: {same.score:.3f}, {same.litter:.3f})"
    )

# %% [markdown]
# The mask and the class do not move with `T` (the argmax is the same); only the confidences do.
#
# Move `T` and watch the litter confidences on one sonar frame, and the share of test detections
# above 0.8:

# %%
# NBVAL_IGNORE_OUTPUT
import ipywidgets as widgets

sonar_frame = test["sonar"].images[int(np.argmax([len(np.unique(x)) for x in test["sonar"].instance]))]
logits = dets["sonar"].logits(sonar_frame)[0]
test_logits = dets["sonar"].logits(test["sonar"].images[:120])


def show(T=1.0):
    inst = dets["sonar"].instances(logits, T)
    scores = [i.litter for d in test_logits for i in dets["sonar"].instances(d, T)]
    _fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3), layout="constrained", dpi=72)
    a.imshow(sonar_frame, cmap="copper", aspect="auto", origin="lower", vmax=230)
    for i in inst:
        c0, _r0, _c1, r1 = i.box
        a.text(c0, r1 + 2, f"{i.litter:.2f}", color="w", fontsize=8, bbox={"fc": "k", "alpha": 0.6, "pad": 1})
    a.set_title(f"T = {T:.1f}")
    b.hist(scores, bins=np.linspace(0, 1, 21))
    b.axvline(0.8, color="k", ls="--")
    b.set(
        xlabel="litter confidence",
        ylabel="detections",
        title=f"{100 * np.mean(np.array(scores) >= 0.8):.0f} % of test detections >= 0.8",
    )
    plt.show()


_ = widgets.interact(show, T=widgets.FloatSlider(value=dets["sonar"].temperature, min=1.0, max=24.0, step=1.0))

# %% [markdown]
# ## Which objects pass 0.8 at the paper's `T`
#
# At `T = 4` the camera's confidences crowd the 0.8 line, so which objects pass it is not left to
# chance frame by frame: it belongs to the object. Here every object of scene 1 is seen through the
# camera from the same eight views (3 and 5 m away, on four sides, looking at it). The simulator
# picks each object's colour from its index:

# %%
views = ll.experiments.object_view_scores(ll.Scene.paper("scene1"), dets["camera"], distances=(3.0, 5.0))
for row in views:
    s = np.array([v["score"] for v in row["views"]])
    colour = ", ".join(f"{c:.2f}" for c in row["albedo"])
    print(
        f"object {row['object']:>2} {row['cls']:<6} albedo ({colour}): median score {np.nanmedian(s):.2f}, "
        f"largest {np.nanmax(s):.2f}, >= 0.8 in {row['passed']} of {len(s)} views"
    )

# %% [markdown]
# The yellow cubes, the white sphere and the cyan one stay under 0.8 from every view, and the
# paper's rule never keeps them. Size and depth are not the reason: spheres 4 and 5 fill the same
# pixels at the same depth. A search with the camera alone misses cube 2 and sphere 5 in every
# seed and sphere 7 in most, however often it passes them, and green cube 3, which passes only from
# views that search does not take (notebook 06; README, "Why the camera alone never finishes"). At
# `T = 1` all of them score near 1.
#
# Nor is it that the network saw these colours less often, and mostly it is not the colours
# either. The index-picked colours do make the training frames unbalanced (667 red cubes against
# 134 green ones), but a network retrained with every colour equally often moves the margins less
# than a second training of the shipped recipe on the same frames does (`scripts/colour_whatif.py`,
# about 22 minutes a network). That second network passes the white sphere from 13 of 64 views and
# the cyan one from 46; a third passes the yellow cube from 19 of 112. At `T = 4` the scores sit so
# near 0.8 that which objects cross it is largely the network's own: no colour fails from every
# view in all four networks tried.
