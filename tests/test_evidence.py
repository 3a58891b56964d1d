"""How eq. (1) counts a sensor's frames: each as independent evidence (the paper's ``"frame"``) or,
beyond the paper, one look per voxel and table cell (``"look"``)."""

import numpy as np
import pytest

import litterlab as ll
from litterlab.experiments.episodes import EpisodeJob
from litterlab.experiments.runner import job_key
from litterlab.mapping import LatticeView, SensorUpdate
from litterlab.mapping.observe import EVIDENCE


@pytest.fixture
def sonar_step(scene1):
    """A map, an informative sonar's update on it counting looks, and what one pose sees."""
    vmap = ll.VoxelMap.from_scene(scene1)
    model = ll.SensorModel.analytic("sonar")
    step = SensorUpdate(ll.Sonar.paper(), model, LatticeView(vmap), vmap, evidence="look")
    pose = ll.Pose(12, 10, scene1.depth, 0.5)
    return vmap, model, step, pose


def test_frames_from_one_cell_in_a_row_are_one_look_of_their_mean_outcome(sonar_step):
    """After n frames from the same pose a voxel holds its prior plus the mean of the n frames'
    log-likelihood ratios, not their sum: k hits in n frames count as one look of outcome k/n."""
    vmap, model, step, pose = sonar_step
    rng = np.random.default_rng(0)
    zs, steps = [], []
    for _ in range(6):
        idx, bins = step.in_view(pose)
        z = rng.random(idx.size) < 0.5
        step.update(idx, bins, z)
        zs.append(z)
        steps.append(model.log_ratio[bins + model.n_flat * z])
    want = np.clip(np.mean(np.array(steps, float), axis=0), vmap._l_lo, vmap._l_hi)
    assert np.allclose(vmap.logodds[idx], want, atol=1e-6)
    # a voxel that saw hits and misses sits between one hit and one miss
    mixed = np.any(zs, axis=0) & ~np.all(zs, axis=0)
    assert mixed.sum() > 100
    hit, miss = model.flat_lr_hit[bins], model.flat_lr_miss[bins]
    assert np.all((vmap.logodds[idx][mixed] < hit[mixed]) & (vmap.logodds[idx][mixed] > miss[mixed]))


def test_a_sample_that_does_not_see_a_voxel_ends_its_look(sonar_step, scene1):
    """Seen, out of view for one sample, seen again from the same cell: two looks, which add."""
    vmap, model, step, pose = sonar_step
    idx, bins = step.in_view(pose)
    z = np.ones(idx.size, bool)
    step.update(idx, bins, z)
    away = ll.Pose(12, 10, scene1.depth, 0.5 + np.pi)  # facing away: none of them in view
    far_idx, _ = step.in_view(away)
    assert not np.isin(idx, far_idx).any()
    step.update(*step.in_view(away), np.zeros(far_idx.size, bool))
    idx2, bins2 = step.in_view(pose)
    assert np.array_equal(idx2, idx)
    step.update(idx2, bins2, z)
    one = model.flat_lr_hit[bins]
    assert np.allclose(vmap.logodds[idx], np.clip(2 * one, vmap._l_lo, vmap._l_hi), atol=1e-9)


def test_a_look_at_the_clamp_does_not_drift(sonar_step):
    """A voxel at the clamp: a look's mean replaces what the look added so far, measured from the
    voxel without it, so hits lost to the clamp are not taken off again by later misses."""
    vmap, model, step, pose = sonar_step
    idx, bins = step.in_view(pose)
    vmap.logodds[idx] = vmap._l_hi
    outcomes = [True, True, False, False, True, False]
    steps = []
    for hit in outcomes:
        idx, bins = step.in_view(pose)
        z = np.full(idx.size, hit)
        step.update(idx, bins, z)
        steps.append(model.log_ratio[bins + model.n_flat * z])
        want = np.clip(vmap._l_hi + np.mean(np.array(steps, float), axis=0), vmap._l_lo, vmap._l_hi)
        assert np.allclose(vmap.logodds[idx], want, atol=1e-6)


def test_the_paper_counts_every_frame(sonar_step, scene1):
    """``"frame"`` (the default) sums the frames, as eq. (1) per frame does."""
    vmap = ll.VoxelMap.from_scene(scene1)
    model = ll.SensorModel.analytic("sonar")
    step = SensorUpdate(ll.Sonar.paper(), model, LatticeView(vmap), vmap)
    assert step.evidence == EVIDENCE[0] == "frame"
    pose = ll.Pose(12, 10, scene1.depth, 0.5)
    idx, bins = step.in_view(pose)
    for _ in range(3):
        step.update(idx, bins, np.zeros(idx.size, bool))
    want = np.clip(3 * model.flat_lr_miss[bins], vmap._l_lo, vmap._l_hi)
    assert np.allclose(vmap.logodds[idx], want, atol=1e-6)
    with pytest.raises(ValueError, match=r"evidence must be one of \('frame', 'look'\), got 'once'"):
        SensorUpdate(ll.Sonar.paper(), model, LatticeView(vmap), vmap, evidence="once")


def test_an_episode_counting_looks_is_its_own_search_and_says_so(scene1):
    """Model mode: the same seed repeats, looks search differently from frames, the result and its
    record say ``evidence``, and the job keys only where it is set."""
    planner = ll.make_planner("lawnmower")
    frame = ll.run_episode(scene1, planner, seed=0, max_distance=40, keep_map=False)
    look = ll.run_episode(scene1, planner, seed=0, max_distance=40, keep_map=False, evidence="look")
    again = ll.run_episode(scene1, planner, seed=0, max_distance=40, keep_map=False, evidence="look")
    assert np.array_equal(look.found_at, again.found_at, equal_nan=True)
    assert not np.array_equal(look.found_at, frame.found_at, equal_nan=True)
    assert "evidence" not in frame.to_dict()
    assert look.to_dict()["evidence"] == "look"
    assert ll.EpisodeResult.from_record(look.to_record()).evidence == "look"
    paper = EpisodeJob.make(scene1, "lawnmower")
    assert job_key(EpisodeJob.make(scene1, "lawnmower", evidence="frame")) == job_key(paper)
    job = EpisodeJob.make(scene1, "lawnmower", evidence="look", max_distance=40)
    assert job_key(job) != job_key(paper)
    assert np.array_equal(job.run().found_at, look.found_at, equal_nan=True)
    with pytest.raises(ValueError, match="evidence must be one of"):
        ll.run_episode(scene1, planner, evidence="per-look")
    with pytest.raises(ValueError, match="evidence must be one of"):
        EpisodeJob.make(scene1, "lawnmower", evidence="per-look")


def test_a_recording_of_looks_rebuilds_its_map(tmp_path, small_dict):
    pytest.importorskip("foxglove")
    from litterlab.record import map_from_recording

    path = tmp_path / "look.mcap"
    models = {n: ll.SensorModel.analytic(n) for n in ("camera", "sonar")}
    scene = ll.Scene.from_dict(small_dict)
    res = ll.record.record_episode(
        path, scene, ll.Lawnmower(), seed=0, max_distance=6.0, models=models, evidence="look"
    )
    assert res.evidence == "look"
    assert np.array_equal(map_from_recording(path).logodds, res.final_map.logodds)


def test_model_modes_look_draws_what_its_frame_draw_would(scene1):
    """Model mode under looks draws ``z`` from the table the compiled frame draw reads: from the
    same pose and random stream the two modes' first samples measure the same ``z``."""
    from litterlab.episode.measurement import ModelMeasurement

    model = ll.SensorModel.analytic("sonar")
    pose = ll.Pose(12, 10, scene1.depth, 0.5)
    zs = {}
    for evidence in EVIDENCE:
        vmap = ll.VoxelMap.from_scene(scene1)
        measure = ModelMeasurement(ll.Sonar.paper(), model, LatticeView(vmap), vmap, evidence)
        measure(pose, np.random.default_rng(3))
        zs[evidence] = measure.last["z"]
    assert zs["frame"].any()
    assert np.array_equal(zs["frame"], zs["look"])
