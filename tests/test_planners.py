import argparse
import math
import re

import numpy as np
import pytest

import litterlab as ll
from litterlab.planning import RunLengthFOV, candidate_fov, clear_fov_cache, encode_runs, waypoint_grid
from litterlab.world import make_sensor


def _setup(scene, names=("camera", "sonar")):
    vmap = ll.VoxelMap.from_scene(scene)
    sensors = {n: make_sensor(n) for n in names}
    models = {n: ll.SensorModel.load(n) for n in names}
    return vmap, sensors, models


def test_waypoint_grids_match_the_paper(scene1):
    assert len(waypoint_grid(scene1, 6.0, 8)) == 6 * 5 * 8
    g3 = waypoint_grid(scene1, 3.0, 8)
    assert len(g3) == 12 * 9 * 8 == 864
    assert g3[:, 0].min() == 5
    assert g3[:, 0].max() == 38
    assert g3[:, 1].max() == 24
    assert np.allclose(np.unique(g3[:, 2]), np.radians(np.arange(0, 360, 45)))


def test_run_length_encoding_round_trip(rng):
    masks = rng.random((5, 3, 7, 11)) < 0.4
    start, end, owner = encode_runs(masks)
    values = rng.random((3, 7, 11))
    layers, ny, nx = values.shape
    prefix = np.zeros((layers, ny, nx + 1))
    prefix[..., 1:] = np.cumsum(values, axis=-1)
    got = np.bincount(owner, prefix.ravel()[end] - prefix.ravel()[start], minlength=5)
    assert got == pytest.approx((masks * values).sum(axis=(1, 2, 3)))


@pytest.mark.parametrize("utility", ["paper", "informative"])
def test_scores_equal_brute_force(scene1, rng, utility):
    vmap, sensors, models = _setup(scene1)
    p = ll.ActivePlanner(utility=utility)
    p.reset(scene1, vmap, sensors, models)
    vmap.logodds[:] = rng.normal(0, 2, vmap.size)
    scores, values = p.scores(vmap), p.values(vmap)
    c = vmap.centers
    for j in (0, 37, 150, 239):
        x, y, yaw = p.candidates[j]
        pose = ll.Pose(x, y, scene1.depth, yaw)
        phi = np.zeros(vmap.size, bool)
        for n, s in sensors.items():
            inv = s.in_view(pose, c)
            if utility == "informative":
                r, th = s.range_bearing(pose, c)
                inv &= models[n].informative(0.05)[models[n].bin_index(r, th)]
            phi |= inv
        # float32 geometry can flip a voxel exactly on a bin or FOV edge
        assert abs(p.fov.counts[j] - phi.sum()) <= max(3, 1e-3 * phi.sum())
        members = p.fov.members(j)
        assert members.size == p.fov.counts[j]
        assert np.isin(members, np.flatnonzero(phi)).mean() > 0.999
        assert scores[j] == pytest.approx(values[phi].sum(), rel=2e-3, abs=5.0)


def test_eq6_values():
    p = ll.ActivePlanner(alpha=5.0, bounds=(0.7, 0.95))
    vmap = ll.VoxelMap.from_scene(ll.Scene.paper("scene1"))
    vmap.logodds[:3] = [0.0, math.log(0.8 / 0.2), math.log(0.99 / 0.01)]
    v = p.values(vmap)[:3]
    h = lambda b: -(b * math.log(b) + (1 - b) * math.log(1 - b))  # noqa: E731
    assert v == pytest.approx([math.log(2), h(0.8) + 5.0, h(0.99)])


def test_argmax_on_a_constructed_map(scene1):
    vmap, sensors, models = _setup(scene1)
    p = ll.ActivePlanner(alpha=5.0, utility="paper")
    p.reset(scene1, vmap, sensors, models)
    # resolved free seafloor everywhere, one likely-but-unconfirmed patch near (30, 6)
    vmap.logodds[:] = math.log(0.001 / 0.999)
    c = vmap.centers
    patch = np.hypot(c[:, 0] - 30, c[:, 1] - 6) < 1.0
    vmap.logodds[patch] = math.log(0.8 / 0.2)
    wp = p.next_waypoint(vmap, ll.Pose(5, 0, -18, 0))
    assert wp is not None
    assert sensors["sonar"].in_view(wp, c[patch]).mean() > 0.9 or sensors["camera"].in_view(wp, c[patch]).mean() > 0.9
    # its score is the patch's value plus the floor entropy it sees
    j = int(
        np.flatnonzero(
            (p.candidates[:, 0] == wp.x) & (p.candidates[:, 1] == wp.y) & np.isclose(p.candidates[:, 2], wp.yaw)
        )[0]
    )
    assert p.last_scores[j] == p.last_scores[np.isfinite(p.last_scores)].max()


def test_ties_break_deterministically_towards_the_nearest(scene1):
    vmap, sensors, models = _setup(scene1, ("sonar",))
    p = ll.ActivePlanner(utility="paper")
    p.reset(scene1, vmap, sensors, models)
    # A field of view of the planner's own (the cached one is shared and read-only): every
    # seventh run covers one voxel, the rest none, so many candidates tie on the best score.
    end = np.where(np.arange(p.fov.start.size) % 7 == 0, 1, 0)
    p.fov = RunLengthFOV.from_runs(np.zeros_like(p.fov.start), end, p.fov.owner, p.fov.n_candidates, p.fov.shape)
    picks = {p.next_waypoint(vmap, ll.Pose(20, 12, -18, 0)) for _ in range(3)}
    assert len(picks) == 1


def test_current_waypoint_is_never_chosen(scene1):
    vmap, sensors, models = _setup(scene1)
    p = ll.ActivePlanner()
    p.reset(scene1, vmap, sensors, models)
    first = p.next_waypoint(vmap, ll.Pose(5, 0, -18, 0))
    again = p.next_waypoint(vmap, first)
    assert (again.x, again.y, round(again.yaw, 9)) != (first.x, first.y, round(first.yaw, 9))


def test_fov_is_cached_per_map(scene1):
    vmap, sensors, models = _setup(scene1)
    cands = waypoint_grid(scene1, 6.0, 8)
    a = candidate_fov(vmap, cands, scene1.depth, sensors, models, "paper")
    b = candidate_fov(ll.VoxelMap.from_scene(scene1), cands, scene1.depth, sensors, models, "paper")
    assert a is b


def test_lawnmower_covers_the_area(scene1):
    vmap, sensors, models = _setup(scene1)
    lm = ll.Lawnmower(spacing=12.0)
    lm.reset(scene1, vmap, sensors, models)
    wps = np.array([(w.x, w.y) for w in lm.waypoints])
    lanes = sorted({round(w.y, 6) for w in lm.waypoints})
    assert lanes == [0.0, 12.0, 24.0]  # 3 passes 12 m apart
    assert wps[:, 0].min() == 5
    assert wps[:, 0].max() == 38
    run = [w for w in lm.waypoints if w.yaw in (0.0, math.pi)]
    assert len(run) == 5
    assert run[0].x == 38
    assert run[1].x == 38
    assert run[2].x == 5
    # every voxel is in the sonar's view from some point of the path
    c = vmap.centers
    seen = np.zeros(vmap.size, bool)
    for lane_y, (xa, xb), yaw in [(0, (5, 38), 0.0), (12, (38, 5), math.pi), (24, (5, 38), 0.0)]:
        for x in np.linspace(xa, xb, 34):
            seen |= sensors["sonar"].in_view(ll.Pose(x, lane_y, -18, yaw), c)
    assert seen.mean() > 0.99


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"alpha": -1}, "alpha"),
        ({"bounds": (0.95, 0.7)}, "bounds"),
        ({"bounds": (0.0, 0.9)}, "b_lo"),
        ({"bounds": (0.5, 1.0)}, "b_hi"),
        ({"spacing": 0}, "spacing"),
        ({"n_yaw": 0}, "n_yaw"),
        ({"utility": "greedy"}, "utility"),
        ({"alpha": float("nan")}, "alpha"),
        ({"bounds": 0.7}, "bounds"),
    ],
)
def test_bad_planner_parameters(kw, field):
    with pytest.raises(ValueError, match=field):
        ll.ActivePlanner(**kw)
    with pytest.raises(ValueError, match="spacing"):
        ll.Lawnmower(spacing=-12)


def test_distance_aware_utilities_trade_gain_against_travel():
    scene = ll.Scene.paper("scene1")
    plain = ll.ActivePlanner()
    assert "travel" not in plain.describe()  # eq. (6) as the paper wrote it keeps its description
    with pytest.raises(ValueError, match="travel"):
        ll.ActivePlanner(travel="teleport")
    res = ll.run_episode(scene, plain, seed=0, max_legs=1)
    pose = ll.Pose(5.0, 0.0, scene.depth, 0.0)
    gain = plain.scores(res.final_map)
    d_best_gain = math.hypot(*(plain.candidates[np.argmax(gain), :2] - [5.0, 0.0]))
    for travel in ("exp", "relative"):
        p = ll.ActivePlanner(travel=travel)
        # the same candidates and fields of view as the plain planner, without a second precompute
        p.candidates, p.fov, p.depth = plain.candidates, plain.fov, scene.depth
        w = p.travel_weight(pose)
        d = np.hypot(p.candidates[:, 0] - 5.0, p.candidates[:, 1])
        assert np.all(np.diff(w[np.argsort(d, kind="stable")]) <= 1e-12)  # farther never weighs more
        wp = p.next_waypoint(res.final_map, pose)
        assert math.hypot(wp.x - 5.0, wp.y) <= d_best_gain + 1e-9  # never farther than the greedy pick
    zero = ll.ActivePlanner(travel="exp", travel_lambda=0.0)
    zero.candidates = plain.candidates
    assert np.allclose(zero.travel_weight(pose), 1.0)
    r = ll.run_episode(scene, ll.ActivePlanner(travel="relative"), seed=0)
    assert r.n_found == r.n_objects
    assert r.planner["travel"] == "relative"


def test_expected_update_lowers_uncertainty_and_leaves_resolved_voxels():
    p = ll.ActivePlanner(alpha=0.0)
    p._look = (0.9, 0.01)
    b = np.array([0.5, 0.3, 0.999, 0.001])
    h = -(b * np.log(b) + (1 - b) * np.log1p(-b))
    after = p.expected_values(b)
    assert np.all(after[:2] < h[:2] - 0.05)  # a good look is expected to teach something
    assert np.allclose(after[2:], h[2:], atol=0.01)  # nothing left to learn
    assert np.all(after <= h + 1e-12)  # information never hurts in expectation


@pytest.mark.slow
def test_non_myopic_planner_picks_the_head_of_a_sequence_from_its_first_beam():
    scene = ll.Scene.paper("scene1")
    myopic = ll.ActivePlanner()
    res = ll.run_episode(scene, myopic, seed=0, max_legs=1)
    pose = ll.Pose(*res.path[-1, :2], scene.depth, res.path[-1, 2])
    greedy = myopic.scores(res.final_map)
    sensors = {n: make_sensor(n) for n in ("camera", "sonar")}
    models = {n: ll.SensorModel.load(n) for n in sensors}
    deep = ll.ActivePlanner(horizon=3, beam=4)
    deep.reset(scene, res.final_map, sensors, models)
    wp = deep.next_waypoint(res.final_map, pose)
    k = np.flatnonzero(
        (deep.candidates[:, 0] == wp.x) & (deep.candidates[:, 1] == wp.y) & np.isclose(deep.candidates[:, 2], wp.yaw)
    )[0]
    assert k in np.argsort(-greedy, kind="stable")[:4]
    one = ll.ActivePlanner(horizon=2, beam=1)  # a beam of one can only follow the greedy choice
    one.reset(scene, res.final_map, sensors, models)
    w1 = one.next_waypoint(res.final_map, pose)
    assert (w1.x, w1.y) == tuple(myopic.candidates[int(np.argmax(greedy)), :2])
    r = ll.run_episode(scene, ll.ActivePlanner(horizon=2), seed=0)
    assert r.n_found == r.n_objects
    assert r.planner["horizon"] == 2


def test_cached_fields_of_view_are_read_only(scene1):
    vmap, sensors, models = _setup(scene1, ("sonar",))
    p = ll.ActivePlanner(utility="paper")
    p.reset(scene1, vmap, sensors, models)
    for field in (p.fov.start, p.fov.length, p.fov.ptr):
        with pytest.raises(ValueError, match="read-only"):
            field[:] = 0


@pytest.mark.parametrize(
    ("name", "want"),
    [
        ("active", {"utility": "informative"}),
        ("active-informative", {"utility": "informative"}),
        ("active-paper", {"utility": "paper"}),
        ("active-h3-relative", {"horizon": 3, "travel": "relative"}),
        ("active-exp", {"travel": "exp"}),
    ],
)
def test_make_planner_reads_the_name_grammar(name, want):
    d = ll.make_planner(name, spacing=3.0).describe()
    assert d["planner"] == "active"
    assert d["spacing"] == 3.0
    assert {k: d[k] for k in want} == want


@pytest.mark.parametrize(
    ("name", "named"),
    [
        *((n, n) for n in ll.planning.PLANNERS),
        ("active-informative", "active"),  # the default utility goes unnamed
        ("active-relative-h3-gain", None),  # gain plans one waypoint ahead: refused, see below
        ("active-exp-paper-h2", "active-paper-h2-exp"),  # parts in one order: utility, horizon, travel
    ],
)
def test_a_planners_name_from_its_description_builds_the_same_kind(name, named):
    """``planner_name``: every planner describes itself as ``active`` or ``lawnmower``; its name
    in the grammar tells eq. (6) as written from the informative default, and builds it again."""
    from litterlab.planning import planner_name

    if named is None:
        with pytest.raises(ValueError, match="horizon must be 1"):
            ll.make_planner(name)
        return
    kw = {"spacing": 3.0} if name == "lawnmower" else {"spacing": 3.0, "alpha": 50.0}
    d = ll.make_planner(name, **kw).describe()
    assert planner_name(d) == named
    assert ll.make_planner(named, **kw).describe() == d
    assert planner_name({"planner": "spiral", "turns": 3}) == "spiral"  # anyone's own planner


def test_make_planner_defaults_and_overrides():
    assert ll.make_planner("lawnmower").describe() == {"planner": "lawnmower", "spacing": 12.0}
    assert ll.make_planner("lawnmower", spacing=None).describe()["spacing"] == 12.0  # None: the default
    assert ll.make_planner("active", alpha=50.0, bounds=(0.6, 0.9)).describe()["alpha"] == 50.0
    assert ll.make_planner("active", spacing=None).describe() == ll.ActivePlanner().describe()


@pytest.mark.parametrize(
    ("name", "kw", "msg"),
    [
        ("active-foo", {}, "unknown or repeated part 'foo'"),
        ("active-paper-paper", {}, "repeated part 'paper'"),
        ("active-h9", {}, "'h9'"),
        ("greedy", {}, "planner must be 'lawnmower' or"),
        ("lawnmower", {"alpha": 5.0}, "alpha is not a lawnmower setting: the lawnmower takes only spacing"),
        ("active-paper", {"utility": "informative"}, "already sets"),
        ("active", {"speed": 2.0}, "unknown setting"),
        ("active", {"alpha": -1.0}, "alpha must be in"),
    ],
)
def test_make_planner_rejects_bad_names_and_settings(name, kw, msg):
    with pytest.raises(ValueError, match=re.escape(msg)):
        ll.make_planner(name, **kw)


class _Straight:
    """A planner of the protocol's shape that inherits nothing: two legs east, then done."""

    name = "straight"
    end_reason = "out_of_road"

    def reset(self, scene, vmap, sensors, models):
        self.legs = [ll.Pose(x, 0.0, scene.depth, 0.0) for x in (9.0, 13.0)]

    def next_waypoint(self, vmap, pose):
        return self.legs.pop(0) if self.legs else None

    def describe(self):
        return {"planner": self.name}


def test_run_episode_honours_the_planner_protocol(small_dict):
    small_dict["objects"] = []  # nothing to find: the episode runs until the planner is done
    res = ll.run_episode(ll.Scene.from_dict(small_dict), _Straight(), sensors=("sonar",), seed=0)
    assert res.end_reason == "out_of_road"
    assert res.distance == pytest.approx(8.0)
    assert res.planner == {"planner": "straight"}
    with pytest.raises(ValueError, match="Planner protocol"):
        ll.run_episode(ll.Scene.from_dict(small_dict), object(), seed=0)
    with pytest.raises(ValueError, match=r"got str \(ll.make_planner\('active'\) builds one from a name\)"):
        ll.run_episode(ll.Scene.from_dict(small_dict), "active", seed=0)


def test_the_built_in_planners_name_their_own_end():
    assert ll.ActivePlanner().end_reason == "no_gain"
    assert ll.Lawnmower().end_reason == "plan_complete"
    assert isinstance(ll.ActivePlanner(), ll.Planner)
    assert isinstance(ll.Lawnmower(), ll.Planner)


@pytest.mark.parametrize("block", [None, 997])  # the shipped chunk, and one that cuts everything into seams
def test_incremental_scores_equal_full_rescoring_bit_for_bit(scene1, block, monkeypatch):
    from litterlab.planning import fov, incremental
    from litterlab.planning.incremental import IncrementalScores

    if block is not None:
        monkeypatch.setattr(incremental, "RUN_BLOCK", block)
        monkeypatch.setattr(fov, "RUN_BLOCK", block)
    vmap, sensors, models = _setup(scene1)
    p = ll.ActivePlanner(alpha=50.0)
    p.reset(scene1, vmap, sensors, models)
    inc = IncrementalScores(p.fov, p.voxel_values)
    rng = np.random.default_rng(4)
    assert np.array_equal(inc.update(vmap), p.fov.scores(p.values(vmap)))
    # the chunked CSR sums are one bincount over every run, as the store of (start, end, owner) did
    layers, ny, nx = p.fov.shape
    prefix = np.zeros((layers, ny, nx + 1))
    np.cumsum(p.values(vmap).reshape(p.fov.shape), axis=-1, out=prefix[..., 1:])
    flat = prefix.ravel()
    one_pass = np.bincount(p.fov.owner, weights=flat[p.fov.end] - flat[p.fov.start], minlength=p.fov.n_candidates)
    assert np.array_equal(p.fov.scores(p.values(vmap)), one_pass)
    for k in range(12):
        # a patch of the map changes, as after a leg; sometimes nothing, sometimes a lot
        n = (0, 50, 3000, 20000)[k % 4]
        idx = np.unique(rng.integers(0, vmap.size, n))
        vmap.add_logodds(idx, rng.normal(0, 2, idx.size))
        got = inc.update(vmap)
        assert np.array_equal(got, p.fov.scores(p.values(vmap)))
        assert np.array_equal(inc.values, p.values(vmap))


@pytest.mark.parametrize("name", ["scene1", "scene2"])
def test_the_incremental_planner_picks_the_waypoints_full_rescoring_picks(name):
    scene = ll.Scene.paper(name)
    for seed in range(3):
        kw = {"sensors": ("sonar",), "seed": seed, "max_distance": 80.0, "models": {"sonar": _short_sonar()}}
        fast = ll.run_episode(scene, ll.ActivePlanner(), **kw)
        full = ll.run_episode(scene, ll.ActivePlanner(incremental=False), **kw)
        assert np.array_equal(fast.waypoints, full.waypoints)
        assert np.array_equal(fast.found_at, full.found_at, equal_nan=True)


def _short_sonar():
    # a 12 m sonar that speaks (the shipped T = 8 one informs nothing): longer episodes with many
    # decisions (the full 28 m one at T = 1 finds all quickly)
    from litterlab.mapping.calibrate import tables_at

    return tables_at("sonar", 1.0).truncated(12.0)


def test_runs_from_voxel_indices_equal_the_mask_encoding(rng):
    from litterlab.mapping.lattice import runs_of

    masks = rng.random((4, 3, 7, 11)) < 0.4
    ref_s, ref_e, ref_o = encode_runs(masks)
    for c in range(4):
        s, e = runs_of(np.flatnonzero(masks[c]), 11)
        assert np.array_equal(s, ref_s[ref_o == c])
        assert np.array_equal(e, ref_e[ref_o == c])


def test_compiled_union_of_runs_equals_the_numpy_reference(rng):
    from litterlab.mapping.lattice import runs_of
    from litterlab.planning._kernels import union_of_runs
    from litterlab.planning.fov import _sorted_union

    nx = 13
    for trial in range(60):
        size = 4 * 6 * nx
        a = np.flatnonzero(rng.random(size) < rng.uniform(0, 0.9))
        b = np.flatnonzero(rng.random(size) < (0.0 if trial % 5 == 0 else rng.uniform(0, 0.9)))
        want = runs_of(_sorted_union([a, b]), nx)
        got = union_of_runs(*runs_of(a, nx), *runs_of(b, nx))
        assert np.array_equal(got[0], want[0])
        assert np.array_equal(got[1], want[1])


def test_compiled_run_sums_equal_the_numpy_reference_bit_for_bit(scene1, rng):
    vmap, sensors, models = _setup(scene1)
    p = ll.ActivePlanner(spacing=3.0)
    p.reset(scene1, vmap, sensors, models)
    fov = p.fov
    layers, ny, nx = fov.shape
    prefix = np.zeros((layers, ny, nx + 1))
    np.cumsum(rng.normal(0, 1, vmap.size).reshape(fov.shape), axis=-1, out=prefix[..., 1:])
    flat = prefix.ravel()
    every = np.arange(fov.n_candidates)
    # the same additions in the same order: equal, not close (the planner's ties stay ties)
    assert np.array_equal(fov.sums(flat, every), fov.sums_numpy(flat, every))
    some = np.sort(rng.choice(fov.n_candidates, 40, replace=False))
    assert np.array_equal(fov.sums(flat, some), fov.sums_numpy(flat, some))
    assert fov.sums(flat, some[:0]).size == 0
    assert np.array_equal(fov.sums(flat, some), fov.sums(flat, every)[some])


def test_lattice_runs_are_the_runs_of_the_query(scene1):
    """``LatticeView.query_runs`` encodes exactly ``query``'s voxels, compiled or not."""
    from litterlab.mapping import LatticeView
    from litterlab.mapping.lattice import runs_of

    view, rng = LatticeView(ll.VoxelMap.from_scene(scene1)), np.random.default_rng(4)
    re, be = np.array([0.0, 1.0, 2.5, 5.0, 10.0, 20.0, 30.0]), np.radians([-60.0, -20.0, 0.0, 35.0, 60.0])
    uneven = ll.SensorModel("sonar", re, be, np.full((6, 4), 0.6), np.full((6, 4), 0.1))  # the numpy path
    for name in ("camera", "sonar"):
        sensor, model = make_sensor(name), ll.SensorModel.load(name)
        for k in range(30):
            pose = ll.Pose(rng.uniform(0, 40), rng.uniform(-3, 27), scene1.depth, rng.uniform(-4, 4))
            tables = (None, model, uneven if name == "sonar" else model)[k % 3]
            info = tables.informative(0.05) if tables is not None and k % 2 else None
            want = runs_of(view.query(sensor, pose, None, tables, info)[0], view.shape[2])
            got = view.query_runs(sensor, pose, None, tables, info)
            assert np.array_equal(got[0], want[0])
            assert np.array_equal(got[1], want[1])


@pytest.mark.parametrize("utility", ["paper", "informative"])
def test_fields_of_view_are_the_same_whatever_the_threads(scene1, monkeypatch, utility):
    from litterlab.planning import fov as fov_module

    vmap, sensors, models = _setup(scene1)
    cands = waypoint_grid(scene1, 3.0, 8)
    got = []
    for threads in (1, 2, 3):
        monkeypatch.setattr(fov_module, "local_threads", lambda threads=threads: threads)
        clear_fov_cache()
        got.append(candidate_fov(vmap, cands, scene1.depth, sensors, models, utility))
    clear_fov_cache()
    for f in got[1:]:
        for field in ("start", "length", "ptr"):
            assert np.array_equal(getattr(f, field), getattr(got[0], field))
    # and the runs are those of the numpy reference (runs_of of the sorted union), candidate by candidate
    from litterlab.mapping import LatticeView
    from litterlab.mapping.lattice import runs_of
    from litterlab.planning.fov import _sorted_union

    view = LatticeView(vmap)
    for j in range(0, len(cands), 37):
        x, y, yaw = cands[j]
        pose = ll.Pose(float(x), float(y), scene1.depth, float(yaw))
        parts = []
        for n, s in sensors.items():
            m = models[n] if utility == "informative" else None
            parts.append(
                view.query_reference(s, pose, m.reach(0.05) if m else None, m, m.informative(0.05) if m else None)[0]
            )
        s, e = runs_of(_sorted_union(parts), vmap.shape[2])
        lo, hi = got[0].ptr[j], got[0].ptr[j + 1]
        assert np.array_equal(got[0].start[lo:hi], s)
        assert np.array_equal(got[0].end[lo:hi], e)


def test_the_lean_store_on_wide_maps_and_no_candidates(monkeypatch):
    from litterlab._util import parallel
    from litterlab.planning.fov import _length_dtype
    from litterlab.planning.incremental import IncrementalScores

    assert _length_dtype((3, 10, 65_535)) is np.uint16
    assert _length_dtype((3, 10, 65_536)) is np.uint32  # a run may span a whole row
    empty = RunLengthFOV.empty()
    assert empty.scores(np.zeros(0)).size == 0
    assert empty.counts.size == 0
    inc = IncrementalScores(RunLengthFOV.from_runs([], [], [], 0, (1, 2, 3)), lambda b: b)
    assert inc.scores.size == 0
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    assert parallel.local_threads() == 1
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    assert parallel.local_threads() == 3


def _gain_setup(models):
    scene = ll.Scene.paper("scene1")
    vmap = ll.VoxelMap.from_scene(scene)
    vmap.logodds[:] = np.random.default_rng(4).normal(0, 2, vmap.size)
    sensors = {n: ll.make_sensor(n) for n in ("camera", "sonar")}
    return scene, vmap, sensors


def test_the_gain_utility_sums_each_sensors_expected_entropy_reduction():
    from litterlab.mapping.voxelmap import binary_entropy
    from litterlab.planning.active import typical_look

    models = {n: ll.SensorModel.analytic(n) for n in ("camera", "sonar")}
    scene, vmap, sensors = _gain_setup(models)
    p = ll.make_planner("active-gain", spacing=6.0)
    p.reset(scene, vmap, sensors, models)
    b = vmap.b
    want = np.zeros(len(p.candidates))
    lo, hi = p.bounds
    exploit = 5.0 * ((b >= lo) & (b <= hi))
    per_sensor = {}
    for n in ("camera", "sonar"):
        t, f = typical_look(models[n])
        p1 = b * t + (1 - b) * f
        after = p1 * binary_entropy(b * t / p1) + (1 - p1) * binary_entropy(b * (1 - t) / (1 - p1))
        per_sensor[n] = binary_entropy(b) - after  # what one look of this sensor is expected to teach
    one = ll.make_planner("active", spacing=6.0)  # informative views, per sensor and their union
    for c in range(len(p.candidates)):
        for n in ("camera", "sonar"):
            one.reset(scene, vmap, {n: sensors[n]}, {n: models[n]})
            want[c] += per_sensor[n][one.fov.members(c)].sum()
        one.reset(scene, vmap, sensors, models)  # the exploitation term: over the union of both views
        want[c] += exploit[one.fov.members(c)].sum()
        if c > 6:
            break
    assert np.allclose(p.scores(vmap)[:8], want[:8], rtol=1e-9)
    assert (per_sensor["sonar"] >= 0).all()
    assert np.all(per_sensor["camera"] <= binary_entropy(b) + 1e-12)


def test_an_uninformative_sensor_adds_nothing_to_the_gain():
    models = {n: ll.SensorModel.analytic(n) for n in ("camera", "sonar")}
    blind = ll.SensorModel(
        "sonar", np.arange(0, 31.0), np.radians(np.arange(-60, 61, 5.0)), np.full((30, 24), 0.3), np.full((30, 24), 0.3)
    )
    scene, vmap, sensors = _gain_setup(models)
    fused, alone = ll.make_planner("active-gain"), ll.make_planner("active-gain")
    fused.reset(scene, vmap, sensors, {"camera": models["camera"], "sonar": blind})
    alone.reset(scene, vmap, {"camera": sensors["camera"]}, {"camera": models["camera"]})
    assert np.array_equal(fused.scores(vmap), alone.scores(vmap))


def test_the_gain_utilitys_incremental_scores_equal_full_rescoring():
    models = {n: ll.SensorModel.analytic(n) for n in ("camera", "sonar")}
    scene = ll.Scene.paper("scene1")
    runs = [
        ll.run_episode(scene, ll.make_planner("active-gain", incremental=inc), seed=2, max_distance=40.0, models=models)
        for inc in (True, False)
    ]
    assert np.array_equal(runs[0].waypoints, runs[1].waypoints)
    assert np.array_equal(runs[0].found_at, runs[1].found_at, equal_nan=True)
    with pytest.raises(ValueError, match="horizon"):
        ll.make_planner("active-gain-h2")


def test_the_decision_scores_script_splits_each_score_into_its_terms(capsys, load_script):
    """scripts/decision_scores.py (the README's traces of the seabed's empty leg and of the gain
    utility's stall): per decision, the chosen candidate tops the list, each printed score is the
    sum of its terms (eq. 6: entropy plus exploitation; gain: exploitation plus one gain per
    informative sensor), and the chosen view's terms split by place add up to the same terms."""
    ds = load_script("decision_scores")
    rows = ds.main(["--world", "paper", "--measurement", "model", "--max-distance", "6", "--top", "3", "--at", "11,24"])
    assert rows
    first = rows[0]
    assert first["top"][0][0][:2] == first["chosen"][:2]
    for _cand, score, parts in first["top"]:
        assert list(parts) == ["entropy", "exploitation"]
        assert score == pytest.approx(sum(parts.values()), rel=1e-6)
    for name, by_place in first["places"].items():
        assert sum(by_place.values()) == pytest.approx(first["top"][0][2][name], rel=1e-6, abs=1e-6)
    assert first["at"][0][0] == (11.0, 24.0)
    assert set(first["unfound"]) <= set(range(11))
    assert "decision 1" in capsys.readouterr().out
    rows = ds.main(
        [
            "--world",
            "paper",
            "--measurement",
            "model",
            "--planner",
            "active-gain",
            "--spacing",
            "6",
            "--sensors",
            "sonar",
            "--max-distance",
            "6",
            "--top",
            "2",
        ]
    )
    _cand, score, parts = rows[0]["top"][0]
    assert list(parts) == ["exploitation", "gain sonar"]
    assert parts["gain sonar"] > 0
    assert score == pytest.approx(sum(parts.values()), rel=1e-6)
    with pytest.raises(SystemExit):
        ds.main(["--planner", "lawnmower"])


def test_the_decision_trace_runs_on_a_held_out_layout_as_its_experiment_does(load_script, capsys):
    """``--scene random-101``: the held-out layout ``held_out_101`` runs on (the README's trace of
    why its active search lags), the same scene the experiment builds; a bad name is refused."""
    from litterlab.experiments.our_runs import EXPERIMENTS, experiment_scene

    trace = load_script("decision_scores")
    rows = trace.main(["--world", "paper", "--scene", "random-101", "--measurement", "model", "--max-distance", "6"])
    layout = experiment_scene("random-101")
    assert layout.objects == EXPERIMENTS["paper"]["held_out_101"].make_scene().objects
    assert layout.objects != ll.Scene.paper("scene1").objects
    assert set(rows[0]["unfound"]) <= set(range(len(layout.objects)))
    assert "decision 1" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        trace.main(["--scene", "random-x"])


def test_the_traces_sample_the_sonar_at_sonar_rate_through_run_episode(load_script, capsys):
    """``--sonar-rate`` of the traces (``scripts/_search.py``) is ``run_episode(rates=...)``: the
    forgetting trace's search at 2 Hz samples the sonar about a tenth as often as at 20 Hz and
    records the rate; a camera-only search takes the option and ignores it; a rate off the 60 Hz
    clock is refused."""
    search = load_script("_search")
    forget = load_script("forgetting")
    base = ["--world", "paper", "--measurement", "model", "--seeds", "0", "--max-distance", "5"]
    res = {}
    for hz in ("20", "2"):
        ap = argparse.ArgumentParser()
        search.add_search_args(ap, max_distance=5.0)
        a = ap.parse_args(["--world", "paper", "--measurement", "model", "--max-distance", "5", "--sonar-rate", hz])
        res[hz] = search.run_search(a, ("camera", "sonar"), search.planner_of(a), 0, None)
    assert res["20"].n_samples["sonar"] == pytest.approx(10 * res["2"].n_samples["sonar"], rel=0.15)
    assert res["20"].n_samples["camera"] == res["2"].n_samples["camera"]
    assert res["2"].rates == {"camera": 15.0, "sonar": 2.0}
    camera = search.run_search(a, ("camera",), search.planner_of(a), 0, None)
    assert camera.rates is None
    assert set(camera.n_samples) == {"camera"}
    forget.main([*base, "--sonar-rate", "5"])
    assert "seed 0" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        forget.main(["--sonar-rate", "7"])  # 60 Hz / 7 is no whole number of ticks
    # --evidence look is run_episode(evidence="look")
    assert res["20"].evidence == "frame"
    looks = ap.parse_args(["--world", "paper", "--measurement", "model", "--max-distance", "5", "--evidence", "look"])
    assert search.run_search(looks, ("camera", "sonar"), search.planner_of(looks), 0, None).evidence == "look"


def test_the_decision_trace_reads_a_horizon_2_planner_by_its_sequences(load_script, capsys):
    """``scripts/decision_scores.py`` (the README's traces): for a horizon-2 planner each decision
    lists the top candidates by their first step with the best sequence from each, and the one
    flown is the best sequence's first waypoint; a planner with a travel cost is refused."""
    trace = load_script("decision_scores")
    rows = trace.main(["--world", "paper", "--measurement", "model", "--planner", "active-h2", "--max-distance", "6"])
    assert rows
    first = rows[0]
    seqs = first["sequences"]
    assert len(seqs) == len(first["top"])
    best = max(s for s in seqs if np.isfinite(s))
    assert first["chosen_rank"] >= 1
    assert first["chosen_sequence"] == pytest.approx(best)  # the beam is the top candidates by first step
    assert "best sequence from here" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        trace.main(["--measurement", "model", "--planner", "active-exp"])
