import functools
import inspect

import numpy as np
import pytest

import litterlab as ll

torch = pytest.importorskip("torch")
from litterlab.detect import instances_from_logits, load_detector, softmax  # noqa: E402
from litterlab.detect.detector import Detector  # noqa: E402
from litterlab.detect.evaluate import GroundTruth, ap50_within, average_precision, coco_ap, match, pr_curve  # noqa: E402
from litterlab.detect.instances import LITTER_ONLY, Instance, litter_foreground  # noqa: E402
from litterlab.detect.losses import class_weights  # noqa: E402
from litterlab.detect.model import UNet  # noqa: E402
from litterlab.detect.train import recipe, train_model  # noqa: E402
from litterlab.sim.datasets import make_dataset  # noqa: E402


def scene_with(*objects):
    return ll.Scene.from_dict(
        {
            "bounds": [[0, 40], [0, 30]],
            "depth": -18.0,
            "seafloor": {"z": -21.0, "relief": 0.1, "seed": 4},
            "objects": [{"class": c, "center": [x, y], "size": 0.5} for c, x, y in objects],
        }
    )


POSE = ll.Pose(5.0, 15.0, -18.0, 0.0)


def test_eq3_temperature():
    logits = np.array([[[2.0]], [[0.5]], [[-1.0]]])
    p1, p3 = softmax(logits, 1.0)[:, 0, 0], softmax(logits, 3.0)[:, 0, 0]
    assert p1.sum() == pytest.approx(1)
    assert p3.sum() == pytest.approx(1)
    assert p1[0] == pytest.approx(np.exp(2) / (np.exp(2) + np.exp(0.5) + np.exp(-1)))
    assert p3[0] < p1[0]
    assert p3.argmax() == p1.argmax()


def test_instances_from_logits():
    lg = np.zeros((3, 20, 30))
    lg[0] = 2.0
    lg[1, 2:6, 3:8] = 6.0  # a cube blob
    lg[2, 10:15, 20:26] = 5.0  # a sphere blob
    lg[1, 18, 0] = 9.0  # one pixel: below MIN_PIXELS, dropped
    inst = instances_from_logits(lg)
    assert [i.label for i in inst] == ["cube", "sphere"] or [i.label for i in inst] == ["sphere", "cube"]
    cube = next(i for i in inst if i.label == "cube")
    assert cube.box == (3, 2, 8, 6)
    assert cube.mask.sum() == 20
    assert 0.9 < cube.score <= 1.0
    hot = instances_from_logits(lg, temperature=4.0)
    assert max(i.score for i in hot) < max(i.score for i in inst)
    assert cube.litter >= cube.score  # litter of any class is at least as likely as one class


def test_litter_confidence_survives_class_confusion():
    lg = np.zeros((3, 12, 12))
    lg[0] = 1.0
    lg[1, 2:8, 2:5] = 3.0  # cube barely ahead of sphere ...
    lg[2, 2:8, 2:5] = 2.6  # ... so the class is uncertain, litter is not
    (inst,) = instances_from_logits(lg)
    assert inst.label == "cube"
    assert inst.mask.sum() == 18
    assert inst.score < 0.8 < inst.litter


def test_pooled_logits_are_not_drowned_by_the_edge():
    lg = np.zeros((3, 9, 9))
    lg[0] = 0.0
    lg[1, 2:7, 2:7] = 1.0  # a soft rim ...
    lg[1, 3:6, 3:6] = 12.0  # ... around a sure core
    (inst,) = instances_from_logits(lg)
    rim_mean_prob = np.exp(1) / (np.exp(1) + 2)
    assert inst.score > 0.9 > rim_mean_prob + 0.2


def test_pr_and_ap_on_a_hand_made_case():
    m = np.zeros((10, 10), bool)
    a, b, c = m.copy(), m.copy(), m.copy()
    a[0:3, 0:3] = True
    b[5:9, 5:9] = True
    c[0:3, 6:9] = True
    gts = [[GroundTruth(0, 1, a), GroundTruth(0, 1, b)], [GroundTruth(1, 1, c)]]
    dets = [
        [Instance(a, "cube", 0.9, (0, 0, 3, 3)), Instance(c, "cube", 0.8, (6, 0, 9, 3))],  # TP, FP
        [Instance(c, "cube", 0.7, (6, 0, 9, 3))],
    ]  # TP
    s, tp, n = match(gts, dets, 1)
    assert n == 3
    assert tp.tolist() == [True, False, True]
    p, r, _ = pr_curve(s, tp, n)
    assert p == pytest.approx([1.0, 0.5, 2 / 3])
    assert r == pytest.approx([1 / 3, 1 / 3, 2 / 3])
    # 101-point interpolated AP: precision 1 up to recall 1/3, 2/3 up to 2/3, 0 beyond
    want = (34 * 1.0 + 33 * (2 / 3)) / 101
    assert average_precision(p, r) == pytest.approx(want)
    coco = coco_ap(gts, dets, (10, 10))
    assert coco["cube"]["AP50"] == pytest.approx(want, abs=1e-6)


def test_ap50_within_cuts_frames_to_their_near_rows():
    near, far, straddle = (np.zeros((40, 10), bool) for _ in range(3))
    near[2:5, 2:5] = True
    far[30:34, 2:5] = True
    straddle[8:14, 6:9] = True  # 2 of its 6 rows lie inside the first 10
    gts = [[GroundTruth(0, 1, near), GroundTruth(0, 1, far), GroundTruth(0, 1, straddle)]]
    # the near object found, the far one missed, the straddling one found whole
    dets = [[Instance(near, "litter", 0.9, (2, 2, 5, 5), 0.9), Instance(straddle, "litter", 0.8, (6, 8, 9, 14), 0.8)]]
    ap_all, n_all = ap50_within(gts, dets, 40)
    assert n_all == 3
    assert ap_all == pytest.approx(67 / 101)  # precision 1 up to recall 2/3
    ap_near, n_near = ap50_within(gts, dets, 10)
    assert n_near == 2  # the far object is out; the straddling one keeps 6 pixels
    assert ap_near == pytest.approx(1.0)
    ap_tight, n_tight = ap50_within(gts, dets, 4)
    assert n_tight == 1  # only the near object keeps 4 pixels; the other detection is cut away
    assert ap_tight == pytest.approx(1.0)


def test_recall_by_size_splits_objects_by_their_cells_and_counts_the_untouched():
    from litterlab.detect.evaluate import best_overlaps, recall_by_size

    small, small_missed, big = (np.zeros((20, 20), bool) for _ in range(3))
    small[1:3, 1:3] = True  # 4 cells
    small_missed[10:12, 1:4] = True  # 6 cells, no detection near it
    big[5:9, 10:15] = True  # 20 cells
    half = np.zeros((20, 20), bool)
    half[5:9, 10:12] = True  # 8 of the big object's 20 cells: IoU 0.4
    gts = [[GroundTruth(0, 1, small), GroundTruth(0, 1, small_missed)], [GroundTruth(1, 1, big)]]
    dets = [[Instance(small, "litter", 0.9, (1, 1, 3, 3), 0.9)], [Instance(half, "litter", 0.9, (10, 5, 12, 9), 0.9)]]
    b = best_overlaps(gts, dets)
    assert b.tolist() == [[4, 1.0], [6, 0.0], [20, pytest.approx(0.4)]]
    rows = recall_by_size(gts, dets)
    assert [r["cells"] for r in rows] == ["4-7", "8-15", ">=16"]
    assert [r["n"] for r in rows] == [2, 0, 1]
    assert (rows[0]["recall@0.25"], rows[0]["recall@0.5"], rows[0]["untouched"]) == (0.5, 0.5, 0.5)
    assert np.isnan(rows[1]["recall@0.5"])
    assert (rows[2]["recall@0.25"], rows[2]["recall@0.5"], rows[2]["untouched"]) == (1.0, 0.0, 0.0)


def test_litter_over_background_keeps_a_cell_whose_litter_probability_is_split(load_script):
    misses = load_script("sonar_misses")
    # background 0.37 against cube and sphere 0.31 each: the argmax of three says background,
    # litter (0.63) beats it
    lg = np.zeros((1, 3, 4, 4), np.float32)
    lg[0, 1:, 1:3, 1:3] = -0.2
    lg[0, 1:, 0, 0] = -5.0
    merged = misses.litter_over_background(lg)
    assert (lg[0].argmax(axis=0) == 0).all()
    fg = merged[0].argmax(axis=0) > 0
    assert fg[1:3, 1:3].all()
    assert not fg[0, 0]
    assert (merged[0].argmax(axis=0) != 2).all()  # the third class never wins
    assert softmax(merged[0])[0, 1, 1] == pytest.approx(softmax(lg[0])[0, 1, 1])  # P(background) kept


def test_the_sonar_misses_script_reports_recall_by_size_for_both_masks(load_script, capsys, tmp_path, monkeypatch):
    misses = load_script("sonar_misses")
    weights = ll.worlds.get("paper").weights_path("sonar")
    monkeypatch.setenv("LITTERLAB_DATA", str(tmp_path))  # its 12 rendered frames stay out of data/
    out = misses.main(["--world", "paper", "--frames", "12", "--weights", str(weights)])
    assert (tmp_path / "datasets" / "paper" / "sonar_test.npz").is_file()
    assert set(out) == {"shipped masks", "litter over background"}
    for rows in out.values():
        assert sum(r["n"] for r in rows) > 0
        assert all(0 <= r["untouched"] <= 1 for r in rows if r["n"])
    text = capsys.readouterr().out
    assert "echo peak" in text
    assert "litter over background: AP50" in text
    assert "by the largest foreground blob on them" in text


def test_foreground_blobs_reads_the_largest_blob_touching_each_object(load_script):
    misses = load_script("sonar_misses")
    lg = np.zeros((1, 3, 6, 6), np.float32)
    lg[0, 0] = 1.0  # background everywhere but two blobs
    lg[0, 1, 0, 0:2] = 2.0  # a 2-cell blob on the first object
    lg[0, 2, 3:5, 3:5] = 2.0  # a 4-cell blob across the second
    first = np.zeros((6, 6), bool)
    first[0, 0:3] = True
    second = np.zeros((6, 6), bool)
    second[4, 4] = True
    third = np.zeros((6, 6), bool)
    third[2, 0] = True  # nothing marked there
    gts = [[GroundTruth(0, 1, first), GroundTruth(0, 1, second), GroundTruth(0, 1, third)]]
    assert misses.foreground_blobs(gts, lg).tolist() == [2.0, 4.0, 0.0]


def test_a_lower_mask_level_takes_a_cell_of_less_litter_probability():
    lg = np.zeros((3, 2, 2))
    lg[0] = np.log(0.6)  # P(background) 0.6, cube and sphere 0.2 each: P(litter) 0.4
    lg[1:] = np.log(0.2)
    lg[:, 0, 0] = np.log([0.95, 0.025, 0.025])  # P(litter) 0.05
    assert not litter_foreground(lg, 0.5).any()
    assert litter_foreground(lg, 0.3).sum() == 3
    assert not litter_foreground(lg, 0.3)[0, 0]
    with pytest.raises(ValueError, match="mask level"):
        litter_foreground(lg, 1.0)


def test_a_mask_level_grows_a_litter_only_mask_and_keeps_its_pooled_score():
    lg = np.full((3, 6, 6), -4.0)
    lg[0] = 0.0
    lg[1:, 2:4, 2:4] = 2.0  # a sure 2 x 2 core
    lg[1:, 2:4, 4] = -0.9  # a rim of P(litter) 0.45: background by the argmax
    shipped = instances_from_logits(lg, 1.0, 4, LITTER_ONLY)
    grown = instances_from_logits(lg, 1.0, 4, LITTER_ONLY, mask_level=0.2)
    assert [i.mask.sum() for i in shipped] == [4]
    assert [i.mask.sum() for i in grown] == [6]
    pooled = lg[:, grown[0].mask].mean(axis=1)  # eq. (3) on the blob's mean logits, unshifted
    assert grown[0].score == pytest.approx(1 - softmax(pooled[:, None])[0, 0])
    assert instances_from_logits(lg, 1.0, 5, LITTER_ONLY) == []  # under the smallest instance
    with pytest.raises(ValueError, match="litter-only"):
        instances_from_logits(lg, 1.0, 4, mask_level=0.3)


def test_a_detectors_card_sets_how_its_logits_become_instances():
    net = UNet(1)
    assert load_detector("sonar", world="paper").min_pixels == 4
    det = Detector("sonar", net, card={"min_pixels": 3, "mask_level": 0.3}, classes=LITTER_ONLY)
    assert (det.min_pixels, det.mask_level) == (3, 0.3)
    with pytest.raises(ValueError, match="mask_level"):
        Detector("sonar", net, card={"mask_level": 1.5}, classes=LITTER_ONLY)


def test_the_sonar_misses_script_chooses_post_processing_on_val(load_script, capsys, tmp_path, monkeypatch):
    misses = load_script("sonar_misses")
    weights = ll.worlds.get("paper").weights_path("sonar")
    monkeypatch.setenv("LITTERLAB_DATA", str(tmp_path))  # its rendered frames stay out of data/
    out = misses.main(["--world", "paper", "--frames", "8", "--weights", str(weights), "--postprocess"])
    grid = out["grid"]
    assert (grid[0]["level"], grid[0]["min_pixels"]) == (None, 4)  # the shipped masks first
    assert len(grid) == 1 + len(misses.pp.MASK_LEVELS) * len(misses.pp.MIN_SIZES)
    assert out["chosen"]["val"]["AP50"] == max(r["val"]["AP50"] for r in grid)
    for level in misses.pp.MASK_LEVELS:  # a smaller smallest instance keeps at least as many
        n = [r["test"]["n_det"] for r in grid if r["level"] == level]
        assert n == sorted(n, reverse=True)
    assert "chosen on val" in capsys.readouterr().out
    # another grid, where a choice sits at the default grid's edge
    out = misses.main(
        ["--frames", "8", "--weights", str(weights), "--postprocess", "--levels", "0.1,0.05", "--sizes", "4"]
    )
    assert [(r["level"], r["min_pixels"]) for r in out["grid"]] == [(None, 4), (0.1, 4), (0.05, 4)]
    assert "P(litter) > 0.05" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        misses.main(["--postprocess", "--levels", "1.5"])


def test_mirror_averaged_logits_mirror_with_the_frame(load_script, capsys, tmp_path, monkeypatch):
    misses = load_script("sonar_misses")
    det = load_detector("sonar", temperature=1.0, world="paper")
    rng = np.random.default_rng(0)
    frames = rng.integers(0, 256, size=(3, 200, 96), dtype=np.uint8)
    avg = misses.mirror_averaged(det, frames, batch=2)
    plain = det.logits(frames)
    assert avg.shape == plain.shape
    assert not np.allclose(avg, plain)  # the mirror image is not the frame
    # a frame mirrored port for starboard gets its logits mirrored: the average is equivariant
    assert np.allclose(misses.mirror_averaged(det, frames[:, :, ::-1].copy()), avg[..., ::-1], atol=1e-5)
    assert np.array_equal(misses.mirror_averaged(det, frames, logits=plain), avg)
    weights = ll.worlds.get("paper").weights_path("sonar")
    monkeypatch.setenv("LITTERLAB_DATA", str(tmp_path))  # its rendered frames stay out of data/
    out = misses.main(["--frames", "8", "--weights", str(weights), "--postprocess", "--mirror", "--sizes", "4"])
    assert len(out["grid"]) == 1 + len(misses.pp.MASK_LEVELS)
    assert "logits mirror-averaged" in capsys.readouterr().out


def test_a_few_training_steps_lower_the_loss():
    ds = make_dataset("camera", "train", 12, seed=3, progress=False)
    val = make_dataset("camera", "val", 4, seed=3, progress=False)
    w = class_weights(ds.label)
    assert w[0] == 1
    assert (w[1:] >= 1).all()
    _, hist = train_model(ds, val, epochs=3, batch=4, lr=3e-3, progress=False, patience=5)
    assert hist["train_loss"][-1] < hist["train_loss"][0]


def test_training_is_bit_identical_at_one_thread_count_and_leaves_the_count_as_it_was():
    """The same seed, data and thread count give the same weights bit for bit; the count is in
    the history (the card's ``training.threads``), and the process gets its own count back."""
    ds = make_dataset("camera", "train", 8, seed=3, progress=False)
    val = make_dataset("camera", "val", 4, seed=3, progress=False)
    torch.set_num_threads(1)
    runs = [train_model(ds, val, epochs=1, batch=4, progress=False, threads=2) for _ in range(2)]
    assert torch.get_num_threads() == 1
    assert all(h["threads"] == 2 for _, h in runs)
    (a, _), (b, _) = runs
    assert all(torch.equal(p, q) for p, q in zip(a.state_dict().values(), b.state_dict().values(), strict=True))


@pytest.mark.parametrize("world", ["paper", "seabed"])
@pytest.mark.parametrize("sensor", ["camera", "sonar"])
def test_shipped_detectors(sensor, world):
    det = load_detector(sensor, world=world)
    assert det.temperature == ll.worlds.get(world).temperature[sensor]
    assert det.card["sensor"] == sensor
    assert det.card.get("world", "seabed") == world
    # trained by its world's recipe, so `litterlab train` (and scripts/regenerate.sh) remakes it
    own = recipe(sensor, world)
    ran = det.card["training"]
    patience = inspect.signature(train_model).parameters["patience"].default
    assert ran["epochs"] == own["epochs"] or ran["epochs"] - ran["best_epoch"] == patience  # or stopped early
    assert ("postprocess" in det.card) == own["postprocess"]
    render = functools.partial(ll.sim.render_camera if sensor == "camera" else ll.sim.render_sonar, world=world)
    # an object in clear view, and nothing at all
    cam = ll.Camera.paper()
    ahead = cam.mount(POSE)[0][0] + (3.0 if sensor == "camera" else 9.0)
    hits = [det(render(scene_with(("cube", ahead, 15.0)), POSE, seed=k).image) for k in range(3)]
    want = "cube" if "cube" in det.classes else "litter"  # the sonar resolves litter alone
    assert det.classes == tuple(ll.worlds.get(world).classes[sensor])
    if sensor == "sonar":  # the card says how AP50 falls with range (README "Detection")
        assert set(det.card["metrics"]["1.0"]["AP50_within_m"]) == {"8", "12", "16", "20"}
    assert sum(any(i.label == want for i in h) for h in hits) >= 2
    empty = [det(render(scene_with(), POSE, seed=k).image) for k in range(3)]
    assert sum(len(e) for e in empty) <= 1
    for h in hits:
        for inst in h:
            assert inst.mask.dtype == bool
            assert 0 <= inst.score <= 1
            assert len(inst.box) == 4


def test_temperature_lowers_the_top_confidence():
    det = load_detector("camera")
    img = ll.sim.render_camera(scene_with(("sphere", 8.4, 15.0)), POSE, seed=0).image
    cold, hot = det(img, temperature=1.0), det(img, temperature=5.0)
    assert cold
    assert hot
    assert max(i.score for i in hot) < max(i.score for i in cold)


def test_bad_weights_are_one_clear_error(tmp_path):
    with pytest.raises(ValueError, match="no trained"):
        load_detector("camera", path=tmp_path / "absent.pt")
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a torch file")
    with pytest.raises(ValueError, match="not a valid camera detector"):
        load_detector("camera", path=bad)
    with pytest.raises(ValueError, match="not a valid sonar detector"):
        load_detector("sonar", path=ll.worlds.get("paper").weights_path("camera"))  # mismatched: a camera model
    with pytest.raises(ValueError, match="unknown world"):
        load_detector("sonar", world="moon")
    with pytest.raises(ValueError, match="sensor"):
        load_detector("lidar")
    with pytest.raises(ValueError, match="channel"):
        load_detector("sonar")(np.zeros((200, 96, 3), np.uint8))


def test_loading_a_detector_pins_torch_to_its_inference_threads():
    from litterlab.detect.detector import INFERENCE_THREADS

    torch.set_num_threads(2)
    load_detector("sonar")
    assert torch.get_num_threads() == INFERENCE_THREADS == 1


@pytest.mark.parametrize("sensor", ["camera", "sonar"])
def test_onnxruntime_matches_torch(sensor):
    """The default runtime gives torch's logits to float rounding, hence the same instances."""
    ort_det, torch_det = load_detector(sensor), load_detector(sensor, runtime="torch")
    assert (ort_det.runtime, torch_det.runtime) == ("onnxruntime", "torch")
    render = ll.sim.render_camera if sensor == "camera" else ll.sim.render_sonar
    ahead = ll.Camera.paper().mount(POSE)[0][0] + (3.0 if sensor == "camera" else 9.0)
    images = np.stack([render(scene_with(("cube", ahead, 15.0)), POSE, seed=k).image for k in range(2)])
    a, b = ort_det.logits(images), torch_det.logits(images)
    assert a.shape == b.shape == (2, 3, *images.shape[1:3])
    assert np.abs(a - b).max() < 1e-4
    for x, y in zip(ort_det.batch(images), torch_det.batch(images), strict=True):
        assert [(i.label, round(i.score, 3)) for i in x] == [(i.label, round(i.score, 3)) for i in y]


def test_onnx_session_follows_the_weights():
    """Weights edited in place (a training step) are exported again; a detector pickles."""
    import pickle

    from litterlab.detect import Detector, UNet

    torch.manual_seed(0)
    det = Detector("sonar", UNet(1, (4, 8, 8)))
    img = np.random.default_rng(0).integers(0, 255, (16, 12), dtype=np.uint8)
    before = det.logits(img)
    with torch.no_grad():
        det.model.head.bias.add_(1.0)
    after = det.logits(img)
    assert np.allclose(after, before + 1.0, atol=1e-4)
    clone = pickle.loads(pickle.dumps(det))
    assert np.allclose(clone.logits(img), after, atol=1e-6)
    with pytest.raises(ValueError, match="runtime"):
        Detector("sonar", UNet(1, (4, 8, 8)), runtime="tflite")


def test_mask_extents_measure_the_shipped_sonar_masks_against_the_ground_truth():
    from litterlab.detect.evaluate import mask_extents

    det = load_detector("sonar", world="paper")
    ds = make_dataset("sonar", "test", 6, seed=0, progress=False, world="paper")
    rows = mask_extents(det, ds.images, ds.instance)
    assert rows.shape[1] == 6
    assert len(rows) >= 3  # frames with objects the detector overlaps
    iou, pred, truth = rows[:, 0], rows[:, 1], rows[:, 2]
    assert ((iou > 0) & (iou <= 1)).all()
    assert (truth >= 4).all()
    assert (pred >= 1).all()
    # what the README reports: trained on cross-entropy plus Dice, the shipped masks have the
    # ray-hit ground truth's area (median 1.00x over 150 frames; 2.0x under the earlier loss)
    assert 0.8 <= np.median(pred / truth) <= 1.25
    assert np.median(iou) >= 0.6
    # a perfect detector's masks are the ground truth: IoU 1, no extent difference
    frames = iter(ds.instance)  # mask_extents reads the frames in order, once each
    perfect = mask_extents(lambda img: _truth_instances(next(frames)), ds.images, ds.instance)
    assert np.allclose(perfect[:, 0], 1.0)
    assert np.allclose(perfect[:, 3:5], 0.0)
    assert mask_extents(lambda img: [], ds.images, ds.instance).shape == (0, 6)


def _truth_instances(instance):
    return [Instance(instance == j, "litter", 1.0, (0, 0, 1, 1), 1.0) for j in np.unique(instance[instance >= 0])]


def test_the_sonar_mask_diagnosis_script_reads_the_package_function(load_script):
    diag = load_script("sonar_mask_extent")
    assert diag.mask_extents is ll.detect.evaluate.mask_extents


def test_the_sonar_loss_is_cross_entropy_plus_one_minus_dice():
    import torch

    from litterlab.detect.losses import LOSSES, CrossEntropyDice, LossRecipe, make_loss

    logits, y = torch.randn(2, 3, 8, 8), torch.randint(0, 3, (2, 8, 8))
    ce = torch.nn.CrossEntropyLoss()(logits, y)
    both = CrossEntropyDice()(logits, y)
    assert ce < both <= ce + 1  # 1 - Dice lies in [0, 1]
    # a perfect foreground: Dice 1, only the cross-entropy is left
    perfect = torch.where(torch.nn.functional.one_hot(y, 3).permute(0, 3, 1, 2) > 0, 30.0, -30.0)
    assert float(CrossEntropyDice()(perfect, y)) == pytest.approx(0.0, abs=1e-6)
    assert isinstance(make_loss(LOSSES["camera"], y.numpy()), torch.nn.CrossEntropyLoss)
    sonar = make_loss(LOSSES["sonar"], y.numpy())
    assert isinstance(sonar, CrossEntropyDice)
    assert sonar.ce.weight.tolist() == [1.0, 5.0, 5.0]
    assert "Dice" in LossRecipe(5.0, True).describe()


def test_saving_a_detector_is_byte_stable_and_leaves_unchanged_weights_alone(tmp_path):
    import json
    import os

    from litterlab.detect import save_detector
    from litterlab.detect.detector import Detector
    from litterlab.detect.model import UNet

    torch.manual_seed(0)
    det = Detector("sonar", UNet(1), 1.0, classes=("litter",))
    det.card = {"sensor": "sonar"}
    a, b = save_detector(det, tmp_path / "a.pt"), save_detector(det, tmp_path / "b.pt")
    assert a.read_bytes() == b.read_bytes()  # no temporary file's name inside the archive
    os.utime(a, ns=(1, 1))
    save_detector(det, a)  # the same weights and settings: the file is not rewritten
    assert a.stat().st_mtime_ns == 1
    det.temperature = 2.0  # another T: the card records it, the weights file is left alone
    save_detector(det, a)
    assert a.stat().st_mtime_ns == 1
    assert json.loads(a.with_suffix(".json").read_text())["temperature"] == 2.0
    assert "temperature" not in torch.load(a, weights_only=True)
    with torch.no_grad():
        next(det.model.parameters()).add_(1.0)  # other weights: rewritten
    save_detector(det, a)
    assert a.stat().st_mtime_ns != 1
