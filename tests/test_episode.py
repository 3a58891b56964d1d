import argparse
import itertools
import math

import numpy as np
import pytest

import litterlab as ll
from litterlab.episode import CLOCK_HZ, SPEED


def test_same_seed_same_episode(small):
    a = ll.run_episode(small, ll.ActivePlanner(), seed=3)
    b = ll.run_episode(small, ll.ActivePlanner(), seed=3)
    c = ll.run_episode(small, ll.ActivePlanner(), seed=4)
    assert np.array_equal(a.found_at, b.found_at, equal_nan=True)
    assert np.array_equal(a.path, b.path)
    assert np.array_equal(a.final_map.logodds, b.final_map.logodds)
    assert not np.array_equal(a.final_map.logodds, c.final_map.logodds)


def test_result_contract(small):
    res = ll.run_episode(small, ll.ActivePlanner(), sensors=("camera", "sonar"), measurement="model", seed=0)
    assert res.found_at.shape == (2,)
    assert res.path.ndim == 2
    assert res.path.shape[1] == 3
    assert res.end_reason in ll.episode.END_REASONS
    d = res.to_dict()
    for k in ("found_at", "n_found", "n_objects", "distance_all_found", "distance"):
        assert k in d
    assert (d["world"], d["rule"]) == ("paper", "paper")  # the world's own rule, named in the JSON
    assert ll.EpisodeResult.from_record(res.to_record()).rule == "paper"
    assert np.isfinite(res.final_map.logodds).all()
    b = res.final_map.b
    assert ((b > 0) & (b < 1)).all()


@pytest.mark.parametrize("planner", [ll.ActivePlanner(), ll.Lawnmower()], ids=["active", "lawnmower"])
def test_finds_the_paper_scene(scene1, planner):
    # analytic tables: the loop's mechanics, not the shipped sonar (blind at its calibrated T)
    models = {n: ll.SensorModel.analytic(n) for n in ("camera", "sonar")}
    res = ll.run_episode(scene1, planner, seed=0, models=models)
    assert res.end_reason == "all_found"
    assert res.n_found == 11
    assert res.distance == pytest.approx(res.distance_all_found)


def test_distance_is_distance_translated(small):
    res = ll.run_episode(small, ll.Lawnmower(), seed=0, max_distance=50.0)
    steps = np.hypot(*np.diff(res.path[:, :2], axis=0).T)
    assert steps.sum() == pytest.approx(res.distance, abs=SPEED / CLOCK_HZ * 4)
    # the UUV never moves faster than 0.7 m/s between samples
    assert steps.max() <= SPEED / CLOCK_HZ * 3 + 1e-9


def test_sensor_rates_and_order(small_dict):
    small_dict["objects"] = []  # nothing to find: the run goes the whole distance
    empty = ll.Scene.from_dict(small_dict)
    res = ll.run_episode(empty, ll.Lawnmower(), seed=0, max_distance=20.0)
    n = res.n_samples
    assert list(n) == ["sonar", "camera"]  # sonar first in every cycle
    assert n["sonar"] / n["camera"] == pytest.approx(20 / 15, rel=0.01)
    only = ll.run_episode(empty, ll.Lawnmower(), sensors=("sonar",), seed=0, max_distance=20.0)
    assert list(only.n_samples) == ["sonar"]
    assert only.n_samples["sonar"] == n["sonar"]
    assert res.rates is None
    assert "rates_hz" not in res.to_dict()


def test_a_sensor_sampled_at_another_rate(small_dict):
    """``rates``: the sonar at 5 Hz fires a quarter as often over the same leg, the camera as
    before, and the result, its JSON and its cache record say so."""
    small_dict["objects"] = []
    empty = ll.Scene.from_dict(small_dict)
    paper = ll.run_episode(empty, ll.Lawnmower(), seed=0, max_distance=20.0)
    slow = ll.run_episode(empty, ll.Lawnmower(), seed=0, max_distance=20.0, rates={"sonar": 5})
    assert slow.n_samples["sonar"] == pytest.approx(paper.n_samples["sonar"] / 4, abs=1)
    assert slow.n_samples["camera"] == paper.n_samples["camera"]
    assert slow.rates == {"camera": 15.0, "sonar": 5.0}
    assert slow.to_dict()["rates_hz"] == slow.rates
    assert ll.EpisodeResult.from_record(slow.to_record()).rates == slow.rates
    same = ll.run_episode(empty, ll.Lawnmower(), seed=0, max_distance=20.0, rates={"sonar": 20})
    assert same.n_samples == paper.n_samples


@pytest.mark.parametrize(
    ("rates", "msg"),
    [
        ({"sonar": 7}, r"rates\['sonar'\] = 7 Hz must divide the 60 Hz clock \(1, 2, 3, 4, 5, 6, 10, 12, 15"),
        ({"sonar": 0}, r"rates\['sonar'\] must be in \(0, 60\]"),
        ({"sonar": 120}, r"rates\['sonar'\] must be in \(0, 60\]"),
        ({"sonar": "fast"}, r"rates\['sonar'\] must be a number"),
        ({"camera": 5}, r"rates names camera, not a sensor of this episode \(sonar\)"),
        ([("sonar", 5)], r"rates must be a dict \{sensor: Hz\}, got list"),
    ],
)
def test_a_rate_off_the_clock_or_for_no_sensor_is_refused(small, rates, msg):
    with pytest.raises(ValueError, match=msg):
        ll.run_episode(small, ll.Lawnmower(), sensors=("sonar",), rates=rates)


def test_max_distance_is_respected(scene1):
    res = ll.run_episode(scene1, ll.Lawnmower(), seed=0, max_distance=10.0)
    assert res.end_reason == "max_distance"
    assert res.distance == pytest.approx(10.0)
    assert res.n_found < 11


def test_a_search_without_progress_ends_and_says_so(small):
    edges_r, edges_b = np.arange(0, 31.0), np.radians(np.arange(-60, 61, 5.0))
    blind = ll.SensorModel("sonar", edges_r, edges_b, np.full((30, 24), 0.3), np.full((30, 24), 0.3))
    # eq. (6) as written still sees entropy in the frustum, moves, learns nothing, and stalls
    res = ll.run_episode(
        small, ll.ActivePlanner(utility="paper"), sensors=("sonar",), models={"sonar": blind}, seed=0, max_distance=300
    )
    assert res.end_reason == "stalled"
    assert res.n_found == 0
    assert len(res.waypoints) <= 10
    # the informative utility sees that no waypoint can teach it anything, and says so at once
    res = ll.run_episode(small, ll.ActivePlanner(utility="informative"), sensors=("sonar",), models={"sonar": blind})
    assert res.end_reason == "no_gain"
    assert len(res.waypoints) == 0


@pytest.mark.slow
def test_empty_scene_is_searched_not_declared_done(small_dict):
    small_dict["objects"] = []
    res = ll.run_episode(ll.Scene.from_dict(small_dict), ll.Lawnmower(), seed=0)
    assert res.end_reason == "plan_complete"
    assert res.distance > 100
    assert math.isnan(res.distance_all_found)


def test_pipeline_episode_finds_an_object_ahead(small_dict):
    pytest.importorskip("torch")
    pytest.importorskip("open3d")
    small_dict["objects"] = [{"class": "cube", "center": [13.0, 1.0], "size": 0.6}]
    scene = ll.Scene.from_dict(small_dict)
    res = ll.run_episode(scene, ll.Lawnmower(), measurement="pipeline", seed=0, max_distance=12.0)
    assert res.n_found == 1
    assert res.found_at[0] < 12.0
    assert set(res.timing) == {"render", "segment", "project", "update"}
    assert all(t > 0 for t in res.timing.values())
    # the map believes in litter where the cube is, not across the seafloor it saw
    b = res.final_map.b
    assert b[res.final_map.object_voxels[0]].max() > 0.95
    seen = res.final_map.logodds != 0
    assert np.median(b[seen & ~res.final_map.occupied]) < 0.5


class _CameraDetector:
    """Callable on a frame, of the camera: no sonar's detector."""

    sensor = "camera"

    def __call__(self, image):
        return []


@pytest.mark.parametrize(
    ("kw", "msg"),
    [
        ({"sensors": ("camera", "lidar")}, "sensors"),
        ({"sensors": ()}, "sensors"),
        ({"measurement": "oracle"}, "measurement"),
        ({"seed": -1}, "seed"),
        ({"max_distance": float("nan")}, "max_distance"),
        ({"start": (5, 0, float("inf"))}, "start"),
        ({"start": (5, 0)}, r"start must be \(x, y, yaw\), got \(5, 0\)"),
        ({"measurement": "pipeline", "detectors": {"sonar": 3}}, r"detectors\['sonar'\] must be the sonar's detector"),
        ({"measurement": "pipeline", "detectors": {"sonar": _CameraDetector()}}, "got the camera's detector"),
    ],
)
def test_bad_episode_arguments(small, kw, msg):
    with pytest.raises(ValueError, match=msg):
        ll.run_episode(small, ll.ActivePlanner(), **kw)


def test_found_curve(small):
    res = ll.run_episode(small, ll.ActivePlanner(), seed=0)
    d, n = res.found_curve()
    assert d[0] == 0
    assert n[0] == 0
    assert n[-1] == res.n_found
    assert d[-1] == res.distance
    assert (np.diff(d) >= 0).all()
    assert (np.diff(n) >= 0).all()


@pytest.mark.slow
def test_long_runs_stay_finite_and_repeatable():
    """100 model-mode episodes on random layouts: the map stays finite and off 0 and 1, and the
    same seed gives the same episode."""
    first = {}
    for k in range(100):
        scene = ll.Scene.random(seed=100 + k)
        res = ll.run_episode(scene, ll.ActivePlanner(), seed=k, max_distance=60.0)
        lo, b = res.final_map.logodds, res.final_map.b
        assert np.isfinite(lo).all()
        assert ((b > 0) & (b < 1)).all()
        assert res.end_reason in ll.episode.END_REASONS
        if k % 10 == 0:
            first[k] = (scene, res)
    for k, (scene, res) in first.items():
        again = ll.run_episode(scene, ll.ActivePlanner(), seed=k, max_distance=60.0)
        assert np.array_equal(again.found_at, res.found_at, equal_nan=True)
        assert np.array_equal(again.final_map.logodds, res.final_map.logodds)


def test_objects_are_found_above_b_hi_of_the_runs_bounds(small):
    # analytic tables: the found rule is the subject here, not the shipped sonar (blind at its T)
    models = {"sonar": ll.SensorModel.analytic("sonar")}
    kw = {"sensors": ("sonar",), "seed": 0, "max_distance": 40.0, "models": models}
    loose = ll.run_episode(small, ll.ActivePlanner(bounds=(0.6, 0.8)), **kw)
    paper = ll.run_episode(small, ll.ActivePlanner(bounds=(0.6, 0.8)), found_threshold=0.95, **kw)
    assert loose.n_found == loose.n_objects
    # the same episode until the first find; a lower b_hi confirms no later than 0.95 does
    assert np.all(np.nan_to_num(loose.found_at, nan=1e9) <= np.nan_to_num(paper.found_at, nan=1e9))
    with pytest.raises(ValueError, match="found_threshold"):
        ll.run_episode(small, ll.Lawnmower(), found_threshold=1.0)


def test_time_counts_turns_and_is_recorded_beside_distance(small):
    res = ll.run_episode(small, ll.ActivePlanner(), seed=0)
    assert res.time >= res.distance / SPEED - 1e-9  # turning costs time, not distance
    assert np.array_equal(np.isnan(res.found_at_time), np.isnan(res.found_at))
    ok = np.isfinite(res.found_at)
    assert np.all(res.found_at_time[ok] >= res.found_at[ok] / SPEED - 1e-9)
    assert res.time_all_found == pytest.approx(np.nanmax(res.found_at_time))
    back = ll.EpisodeResult.from_record(res.to_record())
    assert np.array_equal(back.found_at_time, res.found_at_time, equal_nan=True)
    assert back.time == res.time
    assert back.to_record()["n_waypoints"] == len(res.waypoints) > 0  # a cache written twice keeps it
    d = res.to_dict()
    assert d["time"] == round(res.time, 3)
    assert len(d["found_at_time"]) == res.n_objects
    t, n = res.found_curve("time")
    assert t[-1] == res.time
    assert n[-1] == res.n_found
    old = {k: val for k, val in res.to_record().items() if k not in ("found_at_time", "time")}
    assert np.isnan(ll.EpisodeResult.from_record(old).found_at_time).all()  # caches from before


def test_compiled_model_sample_equals_the_numpy_steps(scene1):
    """VoxelMap.add_drawn (model mode's draw and eq. (1) in one compiled pass) gives the z and the
    log-odds that the numpy steps give, clamp included."""
    from litterlab.mapping import LatticeView

    a = ll.VoxelMap.from_scene(scene1)
    model = ll.SensorModel.load("camera")
    idx, bins = LatticeView(a).query(ll.Camera.paper(), ll.Pose(20, 12, scene1.depth, 0.3), None, model)
    assert idx.size > 1000
    rng = np.random.default_rng(3)
    a.logodds[:] = rng.normal(0, 6, a.size)  # some voxels at the clamp
    a.occupied[idx[::5]] = True  # voxels of both kinds: both rows of the table are used
    b = a.copy()
    for _ in range(5):
        u = rng.random(idx.size, dtype=np.float32)
        z = a.add_drawn(idx, bins, u, model)
        want = u < model.p_detect[bins + model.n_flat * b.occupied[idx]]
        b.add_logodds(idx, model.log_ratio[bins + model.n_flat * want])
        assert np.array_equal(z, want)
        assert np.array_equal(a.logodds, b.logodds)


def test_an_episodes_update_is_voxelmap_update(scene1):
    """The episode's eq. (1) (SensorUpdate.update: log ratios precomputed per table bin) is
    VoxelMap.update with the tables' t_hat, f_hat at each voxel's bin (to float32 rounding of the
    precomputed ratios), and the found rule the loop applies is VoxelMap.found."""
    from litterlab.mapping import LatticeView, SensorUpdate

    a = ll.VoxelMap.from_scene(scene1)
    b = a.copy()
    model = ll.SensorModel.analytic("sonar")  # informative to 20 m (the shipped sonar's is not)
    step = SensorUpdate(ll.Sonar.paper(), model, LatticeView(a), a)
    pose = ll.Pose(12, 10, scene1.depth, 0.5)
    idx, bins = step.in_view(pose)
    assert idx.size > 1000
    z = np.random.default_rng(0).random(idx.size) < 0.3
    step.update(idx, bins, z)
    b.update(idx, z, model.flat_tp[bins], model.flat_fp[bins])
    assert np.allclose(a.logodds, b.logodds, atol=1e-6)
    assert not np.array_equal(a.logodds, ll.VoxelMap.from_scene(scene1).logodds)
    # found: some voxel inside the object past the threshold, per object
    a.logodds[:] = 0.0
    a.logodds[a.object_voxels[2][-1]] = 3.0  # b = 0.953 > 0.95
    assert a.found().tolist() == [k == 2 for k in range(len(scene1.objects))]
    assert not a.found(0.96).any()


def test_an_episode_says_which_sensor_first_lifted_each_object(scene1):
    models = {n: ll.SensorModel.analytic(n) for n in ("camera", "sonar")}
    fused = ll.run_episode(scene1, ll.make_planner("active", spacing=3.0), seed=0, models=models)
    assert set(fused.lifted_by) == {"b_lo", "b_hi"}
    for level in ("b_lo", "b_hi"):
        assert len(fused.lifted_by[level]) == len(scene1.objects)
        assert set(fused.lifted_by[level]) <= {"camera", "sonar", None}
    # every found object was lifted past b_hi (and so past b_lo) by some sensor's sample
    found = np.isfinite(fused.found_at)
    assert all(fused.lifted_by["b_hi"][j] is not None for j in np.flatnonzero(found))
    assert all(fused.lifted_by["b_lo"][j] is not None for j in np.flatnonzero(found))
    # alone, a sensor is credited with everything it lifts
    alone = ll.run_episode(scene1, ll.make_planner("active", spacing=3.0), sensors=("camera",), seed=0, models=models)
    assert set(alone.lifted_by["b_hi"]) <= {"camera", None}
    back = ll.EpisodeResult.from_record(fused.to_record())
    assert back.lifted_by == fused.lifted_by


def test_persistent_model_mode_repeats_an_outcome_per_object_and_cell(scene1):
    from litterlab.episode.measurement import PersistentModelMeasurement, hashed_uniform
    from litterlab.mapping import LatticeView

    model = ll.SensorModel.analytic("sonar")
    pose = ll.Pose(10, 18, scene1.depth, 0.4)
    draws = []
    for _ in range(2):
        vmap = ll.VoxelMap.from_scene(scene1)
        m = PersistentModelMeasurement(ll.Sonar.paper(), model, LatticeView(vmap), vmap)
        rng = np.random.default_rng(0)
        m(pose, rng)
        first = m.last["z"].copy()
        m(pose, rng)  # the same place, the same cells: the same outcomes
        assert np.array_equal(m.last["z"], first)
        draws.append(first)
    assert np.array_equal(draws[0], draws[1])  # the same seed, the same episode
    # all the voxels of one object seen in one cell share their outcome
    idx, bins = m.in_view(pose)
    seen = [ix for ix in vmap.object_voxels if np.isin(idx, ix).any()]
    assert seen, "the pose sees an object"
    inside = np.isin(idx, seen[0])
    u = hashed_uniform(123, m.thing[idx], bins)
    for b in np.unique(bins[inside]):
        assert np.unique(u[inside & (bins == b)]).size == 1
    assert u.min() >= 0.0
    assert u.max() < 1.0
    assert abs(float(hashed_uniform(5, np.arange(20000), np.zeros(20000, int)).mean()) - 0.5) < 0.01


def test_the_fusion_control_script_runs_the_experiments_curves_with_a_silent_camera(load_script):
    """scripts/fusion_control.py: an uninformative camera leaves the map to the sonar alone, yet
    takes its random draw, so the control is the fused episode minus the camera's updates."""
    fc = load_script("fusion_control")
    cam = ll.mapping.SensorModel.load("camera", "paper", "paper")
    silent = fc.uninformative(cam)
    assert silent.shape == cam.shape
    assert np.all(silent.flat_lr_hit == 0)
    assert np.all(silent.flat_lr_miss == 0)
    assert fc.SPACING == 3.0
    d = fc.searches("paper", seed=0, measurement="model", max_distance=25.0)  # all three finish by 25 m
    assert set(d) == {"fused", "control", "sonar"}
    assert all(v > 0 for v in d.values())
    assert fc._seeds("10-12") == [10, 11, 12]
    assert fc._seeds("4") == [4]


def test_the_forgetting_script_counts_a_found_object_falling_below_b_lo(load_script, capsys):
    """scripts/forgetting.py (the README's count of found objects the seabed map forgets): a found
    object counts once when it falls below b_lo, again only after it has been back above b_hi;
    an object never found is never forgotten."""
    fg = load_script("forgetting")
    log = fg.ForgetLog((0.7, 0.95))
    log._reset(3)
    log.found_mask[:] = [True, True, False]
    readings = [
        [0.99, 0.99, 0.001],
        [0.5, 0.99, 0.001],  # object 0 forgotten
        [0.001, 0.99, 0.001],  # still forgotten: no new count
        [0.8, 0.99, 0.001],  # back above b_lo, not past b_hi: still forgotten
        [0.97, 0.99, 0.001],  # re-confirmed
        [0.2, 0.6, 0.001],  # both forgotten
    ]
    for top in readings:
        log.update(np.array(top))
    assert log.events.tolist() == [2, 1, 0]
    assert log.seconds_forgotten.tolist() == [4, 1, 0]
    log.end_belief = np.array([0.2, 0.96, 0.001])
    row = log.row()
    assert (row["forgettings"], row["objects_forgotten"]) == (3, 2)
    assert (row["forgotten_at_end"], row["below_b_hi_at_end"]) == (1, 1)
    rows = fg.main(["--world", "paper", "--measurement", "model", "--seeds", "0", "--max-distance", "6"])
    assert rows[0]["found"] <= 11
    assert max(rows[0]["forgotten_at_end"], rows[0]["objects_forgotten"]) <= rows[0]["found"]
    assert "totals:" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        fg.main(["--seeds", "a,b"])


def test_the_look_outcomes_trace_books_every_object_frame_in_one_look(load_script, monkeypatch, capsys):
    """``scripts/look_outcomes.py`` (the README's looks on objects, pipeline against model mode):
    the finished looks' frames add up to every frame an object voxel was updated in, each look's
    outcome is a whole number of hits over its frames, and the map's update is put back after."""
    from litterlab.mapping.observe import SensorUpdate

    lo = load_script("look_outcomes")
    original = SensorUpdate.update
    frames: dict[str, int] = {}

    def counting(su, idx, bins, z):
        inside = np.zeros(su.vmap.size, bool)
        for ix in su.vmap.object_voxels:
            inside[ix] = True
        keep = inside[idx] & (su.model.log_ratio[bins] != su.model.log_ratio[bins + su.model.n_flat])
        name = type(su.sensor).__name__
        frames[name] = frames.get(name, 0) + int(keep.sum())
        original(su, idx, bins, z)

    monkeypatch.setattr(SensorUpdate, "update", counting)
    out = lo.main(["--world", "paper", "--measurement", "model", "--seeds", "0", "--max-distance", "8"])
    assert SensorUpdate.update is counting  # the trace's own wrapper is gone
    assert out
    assert set(out) <= set(frames)
    for name, rows in out.items():
        n, outcome = rows[:, 0], rows[:, 1]
        assert int(n.sum()) == frames[name]
        assert np.all((outcome > -1e-9) & (outcome < 1 + 1e-9))
        np.testing.assert_allclose(outcome * n, np.round(outcome * n), atol=1e-6)
    assert "looks," in capsys.readouterr().out
    # per frame and object in view: hit when any voxel is; the best voxel's own hits apart
    frames = np.array([[1, 10, 0, 0, 0.2], [1, 11, 0, 1, 0.4], [1, 20, 1, 0, 0.1], [2, 10, 0, 0, 0.2]], dtype=float)
    np.testing.assert_allclose(lo.hit_rates(frames, {10, 20}), [[1, 0.3 + 0.1 + 0.2, 3], [0, 0.5, 3]])


def test_the_object_evidence_trace_accounts_for_every_change_of_an_objects_log_odds(load_script, capsys, small_dict):
    """``scripts/object_evidence.py`` (the README's trace of the sphere the 5 Hz search finds
    last): the changes it books per leg and sensor add up to the object's log-odds at the end,
    legs start where the last one ended, and in pipeline mode a camera frame that shows the
    object is segmented and kept at most as often; an object the scene lacks is refused."""
    ev_mod = load_script("object_evidence")
    args = ["--world", "paper", "--measurement", "model", "--sensors", "camera", "--max-distance", "50"]
    out = ev_mod.main([*args, "--object", "8"])
    assert len(out) >= 2  # the camera alone searches on past its first leg
    total = sum(s["up"] + s["down"] for d in out for s in d["sensors"].values())
    assert total == pytest.approx(out[-1]["logodds"][1], abs=1e-9)
    assert out[0]["logodds"][0] == 0.0
    for before, after in itertools.pairwise(out):
        assert after["logodds"][0] == pytest.approx(before["logodds"][1], abs=1e-9)
    assert all(lo >= -6.91 and hi <= 6.91 for *_, lo, hi in (d["logodds"] for d in out))
    assert "object 8, a cube" in capsys.readouterr().out
    assert all(d["camera_frames"] is None for d in out)  # model mode renders no frame
    far = {"class": "sphere", "center": [36.0, 22.0], "size": 0.5}  # not found in 12 m: the search goes on
    small_dict["objects"] = [{"class": "cube", "center": [13.0, 1.0], "size": 0.6}, far]  # the cube ahead
    ev = ev_mod.Evidence()
    res = ll.run_episode(
        ll.Scene.from_dict(small_dict), ll.Lawnmower(), measurement="pipeline", max_distance=12.0, observer=ev
    )
    (cam,) = {d["leg"]: d["camera_frames"] for d in ev_mod.legs(ev, 0) if d["camera_frames"]}.values()
    assert 0 < cam["kept"] <= cam["segmented"] <= cam["shown"]  # a near-ideal camera at T = 1 keeps some
    assert all(0 <= s <= 1 for s in cam["scores"])
    assert res.found_at[0] < 12.0  # and the cube is found
    with pytest.raises(SystemExit):
        ev_mod.main(["--object", "11"])  # scene 1 has objects 0-10


def test_the_object_evidence_trace_lists_every_object_and_runs_the_camera_at_another_t(load_script, capsys):
    """``--all``: one line per object, its find as the search recorded it, no camera frames in
    model mode. ``--t-camera T``: the camera's detector at T with the tables its sweep record
    gives at T (at the world's own T, the shipped tables). ``--camera-weights``: that network at
    the world's T. Refused off the recorded T, for a missing weights file, in model mode, or
    without the camera."""
    from litterlab.mapping.calibrate import tables_at

    ev_mod = load_script("object_evidence")
    out = ev_mod.main(["--world", "paper", "--measurement", "model", "--max-distance", "30", "--all"])
    assert [d["object"] for d in out] == list(range(11))
    assert all(d["shown"] == 0 and d["kept"] == 0 for d in out)
    assert sum(math.isfinite(d["found_at"]) for d in out) == capsys.readouterr().out.count("found at")
    a = argparse.Namespace(t_camera=1.0, camera_weights=None, world="paper")
    models, detectors = ev_mod._camera_what_if(a, ("camera", "sonar"))
    assert np.array_equal(models["camera"].flat_tp, tables_at("camera", 1.0, world="paper").flat_tp)
    assert np.array_equal(models["sonar"].flat_tp, ll.SensorModel.load("sonar", world="paper").flat_tp)
    assert detectors["camera"].temperature == 1.0
    shipped = ll.SensorModel.load("camera", world="paper")
    assert np.array_equal(tables_at("camera", 4.0, world="paper").flat_tp, shipped.flat_tp)  # the world's T
    # --camera-weights: that network at the world's T, the shipped tables
    weights = ll.worlds.get("paper").weights_path("camera")
    a = argparse.Namespace(t_camera=None, camera_weights=str(weights), world="paper")
    models, detectors = ev_mod._camera_what_if(a, ("camera",))
    assert models is None
    assert detectors["camera"].temperature == ll.worlds.get("paper").temperature["camera"]
    img = ll.sim.render_camera(ll.Scene.paper("scene1"), ll.Pose(8.0, 18.6, -18.0, 0.0)).image
    assert np.array_equal(detectors["camera"].logits(img[None]), ll.detect.load_detector("camera").logits(img[None]))
    for bad in (
        ["--t-camera", "1.7"],
        ["--t-camera", "1", "--measurement", "model"],
        ["--t-camera", "1", "--sensors", "sonar"],
        ["--camera-weights", "/nonexistent.pt"],
        ["--camera-weights", str(weights), "--measurement", "model"],
    ):
        with pytest.raises(SystemExit):
            ev_mod.main(bad)


def test_the_object_views_probe_shows_every_object_from_each_side(load_script, capsys):
    """``scripts/object_views.py`` (the README's colour probe of the camera's T = 4 line): from
    4 m on each of four sides the object fills part of the frame, its colour is the one its index
    picks, and a score is reported per view; bad lists and objects are refused."""
    from litterlab.detect import load_detector
    from litterlab.experiments.detection import VIEW_SIDES
    from litterlab.sim.camera import CUBE_COLOURS, SPHERE_COLOURS

    probe = load_script("object_views")
    rows = probe.main(["--objects", "2,4", "--distances", "4"])
    assert [r["object"] for r in rows] == [2, 4]
    assert rows == ll.experiments.object_view_scores(
        ll.Scene.paper("scene1"), load_detector("camera", world="paper"), (4.0,), objects=[2, 4]
    )
    assert rows[0]["albedo"] == pytest.approx(CUBE_COLOURS[2].tolist())
    assert rows[1]["albedo"] == pytest.approx(SPHERE_COLOURS[0].tolist())
    for r in rows:
        assert [v["side"] for v in r["views"]] == list(VIEW_SIDES)
        assert all(v["pixels"] > 0 for v in r["views"])
        assert 0 <= r["passed"] <= len(r["views"])
        assert all(math.isnan(v["score"]) or 0 <= v["score"] <= 1 for v in r["views"])
    assert "object 4 (sphere" in capsys.readouterr().out
    for bad in (["--objects", "11"], ["--distances", "a"], ["--distances", "-1"]):
        with pytest.raises(SystemExit):
            probe.main(bad)


@pytest.mark.slow
def test_the_colour_whatif_balances_colours_and_paints_only_the_asked_objects(load_script, tmp_path):
    """``scripts/colour_whatif.py`` (the README's test of the camera's colour line): by index the
    training frames hold the first colour of each class far more often than the fourth; the
    hashed pick draws each from its class's palette and evens them out; painting restores the
    simulator's albedo afterwards and changes only the painted objects' pixels; a small what-if
    network trains and is compared colour by colour."""
    from litterlab import sim
    from litterlab.sim import camera as camera_sim
    from litterlab.world.sensors import Pose

    cw = load_script("colour_whatif")
    by_index, hashed = cw.colour_counts(300, "paper"), cw.colour_counts(300, "paper", cw.by_hash)
    assert sum(by_index.values()) == sum(hashed.values())
    for cls, names in cw.NAMES.items():
        assert by_index[cls, names[0]] > 3 * by_index[cls, names[3]]
        assert max(hashed[cls, n] for n in names) < 1.6 * min(hashed[cls, n] for n in names)
    scene = ll.Scene.paper("scene1")
    albedo = cw.balanced_albedo(scene)
    for j, o in enumerate(scene.objects):
        assert (cw.palette(o.cls) == albedo[j]).all(axis=1).any()
    shipped = camera_sim.object_albedo
    pose = Pose(8.0, 18.6, scene.depth, 0.0)  # 1.2 m west of cube 2, heading at it
    plain = sim.render_camera(scene, pose, seed=0)
    with cw.albedo_by(cw._painted(shipped, [2], cw.palette("cube")[0])):
        red = sim.render_camera(scene, pose, seed=0)
    assert camera_sim.object_albedo is shipped
    changed = (plain.image != red.image).any(axis=-1)
    assert changed[plain.instance == 2].mean() > 0.5
    assert not changed[plain.instance != 2].any()
    with pytest.raises(ValueError, match="colours"):
        cw.train_whatif("paper", {"train": 2, "val": 2}, epochs=1, colours="random")
    det = cw.train_whatif("paper", {"train": 12, "val": 4}, epochs=1)
    assert det.card["training"]["epochs"] == 1
    assert det.temperature == 1.0
    scores, sand = cw.painted_views({"what-if": det}, "paper", 4.0, distances=(3.0,))
    res = scores["what-if"]
    assert set(sand) == set(res)
    assert set(res) == {(c, n) for c, names in cw.NAMES.items() for n in names}
    assert all(0 <= p <= n for _, p, n in res.values())
    assert res["cube", "red"][2] == 4 * sum(o.cls == "cube" for o in scene.objects)
    # the test-split summary reproduces the shipped card's evaluation
    shipped_det = ll.detect.load_detector("camera", world="paper")
    ap, sure, kept = cw.test_split(shipped_det, "paper", 4.0)
    card = shipped_det.card["metrics"]
    assert ap == pytest.approx(card["1.0"]["AP50"])
    assert sure == pytest.approx(card["1.0"]["share_tp_above_0.9"])
    assert kept == pytest.approx(card["4.0"]["share_above_0.8"])


def test_a_scene_name_in_place_of_a_scene_is_one_clear_error():
    """The world takes the scene in for the episode and the renderers; the map checks it too."""
    calls = (
        lambda: ll.run_episode("scene1", ll.make_planner("active")),
        lambda: ll.worlds.get("seabed").scene(1),
        lambda: ll.VoxelMap.from_scene("scene1"),
    )
    for call in calls:
        with pytest.raises(ValueError, match=r"scene must be a Scene \(Scene.paper\('scene1'\)"):
            call()


def test_the_view_gap_trace_books_each_frame_and_object_the_map_saw(load_script, monkeypatch, tmp_path, capsys):
    """``scripts/view_gap.py`` (README "Why a search sees its objects less often than the
    tables"): one record per pipeline frame and object with a voxel in view, in the order the
    map was updated; its voxel hit is the map's own ``z`` on the object's voxels; a mask overlaps
    only an object the frame shows; ``t_centre`` is set exactly where the centre is in view; the
    saved file holds the same records; the pipeline's call is put back after."""
    from litterlab.episode.measurement import PipelineMeasurement
    from litterlab.mapping.observe import SensorUpdate

    vg = load_script("view_gap")
    original_update, original_call = SensorUpdate.update, PipelineMeasurement.__call__
    seen: list[tuple[int, bool]] = []  # (object, hit) per update and object, as the map had them

    def counting(su, idx, bins, z):
        ids = np.full(su.vmap.size, -1)
        for j, ix in enumerate(su.vmap.object_voxels):
            ids[ix] = j
        oid = ids[idx]
        for j in np.unique(oid[oid >= 0]):
            seen.append((int(j), bool(z[oid == j].any())))
        original_update(su, idx, bins, z)

    monkeypatch.setattr(SensorUpdate, "update", counting)
    path = tmp_path / "gap.npz"
    args = ["--world", "paper", "--sensors", "sonar", "--seeds", "0", "--max-distance", "4", "--save", str(path)]
    out = vg.main(args)
    assert PipelineMeasurement.__call__ is original_call
    rows = out["sonar"]
    col = {k: i for i, k in enumerate(vg.COLUMNS)}
    assert len(rows) == len(seen) > 0
    np.testing.assert_array_equal(rows[:, col["object"]], [j for j, _ in seen])
    np.testing.assert_array_equal(rows[:, col["voxel"]], [h for _, h in seen])
    assert np.all(rows[:, col["overlap"]] <= rows[:, col["shown"]])
    assert np.array_equal(np.isfinite(rows[:, col["t_centre"]]), rows[:, col["centre"]] == 1)
    key = rows[:, [col["frame"], col["object"]]]
    assert len(np.unique(key, axis=0)) == len(rows)
    with np.load(path) as f:
        np.testing.assert_array_equal(f["sonar"], rows)
        assert list(f["columns"]) == list(vg.COLUMNS)
        assert str(f["world"]) == "paper"
    assert "centre in view" in capsys.readouterr().out


def test_the_scene_factors_versions_take_one_part_away_each(load_script, capsys):
    """``scripts/scene_factors.py``: an object's versions of scene 1 hold it alone in its own
    colour, then in object 0's, then on a flat floor, then without clutter; a short run books a
    hit or a miss per version and view, in range of the bands; the aspect is 0 face-on to 45
    corner-on."""
    from litterlab.experiments.our_runs import experiment_scene
    from litterlab.sim import camera
    from litterlab.world import worlds
    from litterlab.world.sensors import Pose

    sf = load_script("scene_factors")
    scene = worlds.get("seabed").scene(experiment_scene("scene1"))
    v = sf.versions(scene, 5)
    assert list(v) == list(sf.VERSIONS)
    assert v["scene"] is scene
    for name in ("own colour", "alone", "alone, flat", "alone, bare"):
        assert len(v[name].objects) == 1
        assert v[name].objects[0].center == scene.objects[5].center
    assert v["alone, flat"].seafloor.relief == 0.0
    assert v["alone"].seafloor.relief == scene.seafloor.relief
    assert scene.clutter
    assert v["alone"].clutter
    assert not v["alone, bare"].clutter
    own, first = camera.object_albedo(v["own colour"])[0], camera.object_albedo(v["alone"])[0]
    np.testing.assert_array_equal(own, camera.object_albedo(scene)[5])  # sphere 5: the white one
    np.testing.assert_array_equal(first, camera.SPHERE_COLOURS[0])  # as a sweep's target
    out = sf.main(["--world", "paper", "--views", "1", "--ranges", "12,16"])["rows"]
    assert out.shape == (len(scene.objects), 4 + len(sf.VERSIONS))
    assert set(np.unique(out[:, 3:-1])) <= {0.0, 1.0}
    assert np.all((out[:, -1] >= 0) & (out[:, -1] <= 45))
    assert np.all(out[:, 0] == 0)
    assert "alone, flat" in capsys.readouterr().out
    assert sf.aspect(Pose(10.0, 0.0, -18.0, 0.0), np.zeros(3)) == 0.0  # face-on from the east
    assert sf.aspect(Pose(-10.0, -10.0, -18.0, 0.0), np.zeros(3)) == 45.0  # corner-on
    assert sf.aspect(Pose(1.0, np.tan(np.radians(20.0)), -18.0, 0.0), np.zeros(3)) == pytest.approx(20.0)


def test_the_sweeps_paint_their_target_as_asked(load_script, tmp_path):
    """A sweep's ``paint`` (``litterlab calibrate --paint``, ``scripts/sweep_colours.py``): painted
    in object 0's own colour a sweep is the shipped one frame for frame; another colour changes
    what the camera detects; ``"cycle"`` paints the k-th seed's target in colour k, its tables
    written to a what-if folder that says so, and refused over the shipped ones; the colour
    script's rates per band are the hits over the frames in each."""
    from litterlab.experiments.calibration import calibrate, check_paint, run_sweeps
    from litterlab.mapping.sensor_models import tables_in

    sc = load_script("sweep_colours")

    def sweep(seeds=(0,), paint="index"):
        return run_sweeps("camera", seeds=seeds, stride=12, world="paper", progress=False, paint=paint)

    plain = sweep()
    assert plain.present.sum() > 20
    np.testing.assert_array_equal(sweep(paint=0).detected, plain.detected)
    other = sweep(paint=2)
    np.testing.assert_array_equal(other.ranges, plain.ranges)
    assert not np.array_equal(other.detected, plain.detected)
    cycled = sweep((0, 1), "cycle")
    n0 = plain.present.size
    np.testing.assert_array_equal(cycled.detected[:n0], plain.detected)  # seed 0 in colour 0
    np.testing.assert_array_equal(cycled.detected[n0:], sweep((1,), 1).detected)  # seed 1 in colour 1
    models = calibrate("camera", (0, 1), progress=False, stride=12, world="paper", out=tmp_path, paint="cycle")
    loaded = tables_in(tmp_path, ["camera"], world="paper")["camera"]
    assert loaded.meta["paint"] == "cycle"
    np.testing.assert_array_equal(loaded.flat_tp, models["paper"].flat_tp)
    with pytest.raises(ValueError, match="what-if: give out"):
        calibrate("camera", (0,), progress=False, stride=12, world="paper", paint="cycle")
    for bad in ("rainbow", 4, -1, True):
        with pytest.raises(ValueError, match="paint must be one of"):
            check_paint(bad)
    r = np.array([1.0, 2.5, 2.6, 3.5, 7.0])
    hit = np.array([True, True, False, True, False])
    rates = sc.band_rates(r, hit)
    assert rates[0] == 1.0
    assert rates[1] == 0.5
    assert rates[2] == 1.0
    assert rates[5] == 0.0
    assert np.isnan(rates[3])
