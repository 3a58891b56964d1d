import json
import math
import re

import numpy as np
import pytest

import litterlab as ll


def test_paper_scenes_match_the_paper():
    s1, s2 = ll.Scene.paper("scene1"), ll.Scene.paper("scene2")
    for s in (s1, s2):
        assert len(s.objects) == 11
        assert s.bounds == ((5.0, 38.0), (0.0, 24.0))
        assert s.depth == -18.0
    c = s1.object_centers()
    classes = [o.cls for o in s1.objects]
    # 4 cubes upper-left, 4 spheres upper-right, 3 cubes lower-right (paper §IV)
    upper_left = (c[:, 0] < 21.5) & (c[:, 1] > 12)
    upper_right = (c[:, 0] > 21.5) & (c[:, 1] > 12)
    lower_right = (c[:, 0] > 21.5) & (c[:, 1] < 12)
    assert [classes[i] for i in np.flatnonzero(upper_left)] == ["cube"] * 4
    assert [classes[i] for i in np.flatnonzero(upper_right)] == ["sphere"] * 4
    assert [classes[i] for i in np.flatnonzero(lower_right)] == ["cube"] * 3
    # scene 2: every cluster along the top
    assert (s2.object_centers()[:, 1] > 16).all()


def test_objects_rest_on_the_seafloor(scene1):
    for o in scene1.objects:
        assert o.center[2] == pytest.approx(float(scene1.height(o.center[0], o.center[1])) + o.size / 2)


def test_relief_is_gentle_and_bounded():
    s = ll.Scene.from_dict(
        {"bounds": [[0, 40], [0, 40]], "seafloor": {"z": -21, "relief": 0.3, "seed": 3}, "objects": []}
    )
    x, y = np.meshgrid(np.linspace(0, 40, 81), np.linspace(0, 40, 81))
    z = s.height(x, y)
    assert np.abs(z + 21).max() <= 0.3 + 1e-12
    assert z.std() > 0.01  # there is relief
    assert np.abs(np.diff(z, axis=1)).max() < 0.2  # no cliffs at 0.5 m spacing


def test_json_round_trip(tmp_path, small_dict):
    p = tmp_path / "s.json"
    p.write_text(json.dumps(small_dict))
    s = ll.Scene.from_json(p)
    s.to_json(tmp_path / "again.json")
    again = ll.Scene.from_json(tmp_path / "again.json")
    assert again.to_dict() == s.to_dict()


def test_point_cloud_seafloor(tmp_path, small_dict):
    x, y = np.meshgrid(np.arange(0, 45, 1.0), np.arange(-5, 30, 1.0))
    z = -21 + 0.01 * x
    np.savetxt(tmp_path / "bathy.xyz", np.c_[x.ravel(), y.ravel(), z.ravel()])
    small_dict["seafloor"] = {"points": "bathy.xyz"}
    (tmp_path / "s.json").write_text(json.dumps(small_dict))
    s = ll.Scene.from_json(tmp_path / "s.json")
    assert float(s.height(20.5, 10.0)) == pytest.approx(-21 + 0.205, abs=1e-9)
    assert s.objects[0].center[2] == pytest.approx(-21 + 0.14 + 0.25)


def test_a_point_floor_travels_inline_where_its_file_does_not(tmp_path, small_dict, monkeypatch):
    """to_dict(inline_points=True) carries the points themselves (exactly), so the scene rebuilds
    from another folder; by default the JSON names the file, as written."""
    x, y = np.meshgrid(np.arange(0.0, 45.0), np.arange(-5.0, 30.0))
    np.savetxt(tmp_path / "bathy.xyz", np.c_[x.ravel(), y.ravel(), (-21 + 0.3 * np.sin(x / 5)).ravel()])
    (tmp_path / "s.json").write_text(json.dumps({**small_dict, "seafloor": {"points": "bathy.xyz"}}))
    s = ll.Scene.from_json(tmp_path / "s.json")
    assert s.to_dict()["seafloor"] == {"points": "bathy.xyz"}
    monkeypatch.chdir(tmp_path.parent)
    with pytest.raises(ValueError, match=r"bathy\.xyz"):
        ll.Scene.from_dict(s.to_dict())  # relative to a folder this dict does not know
    again = ll.Scene.from_dict(json.loads(json.dumps(s.to_dict(inline_points=True))))
    assert np.array_equal(again.seafloor.points, s.seafloor.points)
    assert again.to_dict(inline_points=True) == s.to_dict(inline_points=True)
    assert [o.center for o in again.objects] == [o.center for o in s.objects]
    # a floor of points held in memory has no file to name: its JSON holds the points
    mem = ll.Scene.from_dict({**small_dict, "seafloor": {"points": s.seafloor.points.tolist()}})
    assert np.array_equal(ll.Scene.from_dict(mem.to_dict()).seafloor.points, s.seafloor.points)


def test_a_scene_saved_elsewhere_still_finds_its_bathymetry(tmp_path, small_dict):
    """to_json names the points' file from the folder it writes to: an edited copy saved in
    another folder once named 'bathy.xyz' there, where there is none."""
    (tmp_path / "a").mkdir()
    x, y = np.meshgrid(np.arange(0.0, 45.0), np.arange(-5.0, 30.0))
    np.savetxt(tmp_path / "a" / "bathy.xyz", np.c_[x.ravel(), y.ravel(), (-21 + 0.01 * x).ravel()])
    (tmp_path / "a" / "s.json").write_text(json.dumps({**small_dict, "seafloor": {"points": "bathy.xyz"}}))
    s = ll.Scene.from_json(tmp_path / "a" / "s.json")
    s.to_json(tmp_path / "b" / "copy.json")
    assert json.loads((tmp_path / "b" / "copy.json").read_text())["seafloor"] == {"points": "../a/bathy.xyz"}
    again = ll.Scene.from_json(tmp_path / "b" / "copy.json")
    assert np.array_equal(again.seafloor.points, s.seafloor.points)
    s.to_json(tmp_path / "a" / "same.json")  # beside it: the name as written
    assert json.loads((tmp_path / "a" / "same.json").read_text())["seafloor"] == {"points": "bathy.xyz"}


def _with(d, **kw):
    return {**d, **kw}


def _obj(**kw):
    return {"class": "cube", "center": [14.0, 6.0], "size": 0.5, **kw}


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: _with(d, objects=[_obj(**{"class": "tyre"})]), "class"),
        (lambda d: _with(d, objects=[_obj(center=[99, 9])]), "outside the area"),
        (lambda d: _with(d, objects=[_obj(center=[5.1, 9])]), "outside the area"),
        (lambda d: _with(d, objects=[_obj(size=-0.5)]), "size"),
        (lambda d: _with(d, objects=[_obj(size=float("nan"))]), "size"),
        (lambda d: _with(d, objects=[_obj(center=[float("inf"), 9])]), "center x"),
        (lambda d: _with(d, objects=[_obj(center="here")]), "center"),
        (lambda d: _with(d, objects=[_obj(), _obj(center=[14.2, 6.1])]), "overlap"),
        (lambda d: _with(d, objects=[_obj(hue="red")]), "unknown keys"),
        (lambda d: _with(d, objects=[_obj(colour="red")]), r"objects\[0\]\.colour"),
        (lambda d: _with(d, objects=[_obj(colour=4)]), r"colour must be in \[0, 3\]"),
        (lambda d: _with(d, objects=[_obj(colour=1.5)]), "colour"),
        (lambda d: _with(d, objects="none"), "objects must be a list"),
        (lambda d: _with(d, extra=1), "unknown keys"),
        (lambda d: _with(d, bounds=[[38, 5], [0, 24]]), "bounds"),
        (lambda d: _with(d, bounds=[5, 38]), "bounds"),
        (lambda d: _with(d, depth=-20.8), "depth"),
        (lambda d: _with(d, depth="deep"), "depth"),
        (lambda d: _with(d, seafloor={"z": -21, "relief": -1}), "relief"),
        (lambda d: _with(d, seafloor={"points": "missing.xyz"}), "not found"),
        (lambda d: _with(d, seafloor={"points": [[0, 0, -21], [1, 0]]}), r"\[x, y, z\] triples"),
        (lambda d: _with(d, seafloor={"points": [[0, 0, -21], [1, 0, "a"], [0, 1, -21]]}), "numbers"),
        (lambda d: _with(d, seafloor={"points": [[0, 0, -21], [1, 0, -21]]}), "N >= 3"),
        (lambda d: _with(d, seafloor={"points": 3}), "file name"),
        (lambda d: {k: v for k, v in d.items() if k != "objects"}, "objects"),
        (lambda d: [1, 2], "JSON object"),
    ],
)
def test_bad_scenes_are_clear_errors(small_dict, change, message):
    with pytest.raises(ValueError, match=message):
        ll.Scene.from_dict(change(small_dict))


def test_an_objects_colour_is_its_own_or_its_index(small_dict):
    """An object's optional ``colour`` picks its camera albedo from its class's palette and
    round-trips through the JSON; without one the simulator picks by index, as before, and the
    JSON has no such key (so every scene's cache key stays as it was)."""
    from litterlab.sim.camera import CUBE_COLOURS, object_albedo

    d = _with(small_dict, objects=[_obj(), _obj(center=[20.0, 9.0]), _obj(center=[26.0, 9.0], colour=3)])
    s = ll.Scene.from_dict(d)
    assert [o.colour for o in s.objects] == [None, None, 3]
    np.testing.assert_array_equal(object_albedo(s)[:3], CUBE_COLOURS[[0, 1, 3]])
    out = s.to_dict()["objects"]
    assert "colour" not in out[0]
    assert out[2]["colour"] == 3
    assert ll.Scene.from_dict(s.to_dict()).objects[2].colour == 3


def test_bad_json_file(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text("{not json")
    with pytest.raises(ValueError, match="not valid JSON"):
        ll.Scene.from_json(p)
    with pytest.raises(ValueError, match="not found"):
        ll.Scene.from_json(tmp_path / "absent.json")
    with pytest.raises(ValueError, match="scene1"):
        ll.Scene.paper("scene3")


def test_random_scenes_are_deterministic_and_valid():
    a, b, c = ll.Scene.random(seed=4), ll.Scene.random(seed=4), ll.Scene.random(seed=5)
    assert a.to_dict() == b.to_dict()
    assert a.to_dict() != c.to_dict()
    for s in (a, c):
        assert 9 <= len(s.objects) <= 12
        (x0, x1), (y0, y1) = s.bounds
        xy = s.object_centers()[:, :2]
        assert ((xy[:, 0] > x0) & (xy[:, 0] < x1) & (xy[:, 1] > y0) & (xy[:, 1] < y1)).all()
        d = np.linalg.norm(xy[:, None] - xy[None], axis=-1) + np.eye(len(xy)) * 99
        assert d.min() > 0.5
    big = ll.Scene.random(seed=1, bounds=((0, 66), (0, 48)), n_clusters=6)
    assert big.area == pytest.approx(4 * 792)


def test_huge_object_lists_are_validated_quickly(small_dict):
    objs = [{"class": "cube", "center": [6 + (k % 30), 1 + (k // 30) * 0.75], "size": 0.3} for k in range(900)]
    s = ll.Scene.from_dict(_with(small_dict, objects=objs))
    assert len(s.objects) == 900
    with pytest.raises(ValueError, match="at most"):
        ll.Scene.from_dict(_with(small_dict, objects=objs * 2))


def test_repr_names_the_counts(scene1):
    assert "objects=11" in repr(scene1)
    assert not math.isnan(scene1.area)


def test_object_sizes_are_checked_against_the_map_lattice(small_dict):
    small_dict["objects"] = [{"class": "sphere", "center": [14.0, 6.0], "size": 0.25}]
    with pytest.raises(ValueError, match=r"objects\[0\] \(sphere, size 0.25 m\) holds no voxel centre"):
        ll.Scene.from_dict(small_dict)
    for klass, size in (("cube", 0.2), ("sphere", 0.35), ("sphere", 0.4)):
        small_dict["objects"] = [{"class": klass, "center": [14.0, 6.0], "size": size}]
        scene = ll.Scene.from_dict(small_dict)
        assert ll.VoxelMap.from_scene(scene).object_voxels[0].size > 0  # every accepted object maps


def _cluttered(d, **spec):
    d = {**d, "seafloor": {**d["seafloor"], "clutter": {"density": 0.05, "seed": 3, **spec}}}
    return ll.Scene.from_dict(d)


def test_clutter_is_placed_deterministically_and_never_is_litter(small_dict):
    a, b = _cluttered(small_dict), _cluttered(small_dict)
    assert len(a.clutter) > 10
    assert a.clutter == b.clutter  # same seed, same field
    assert len(a.objects) == 2  # clutter is not litter
    assert _cluttered(small_dict, seed=4).clutter != a.clutter
    assert {c.kind for c in a.clutter} <= set(ll.world.CLUTTER_KINDS)
    for c in a.clutter:  # never on top of litter
        for o in a.objects:
            assert math.hypot(c.center[0] - o.center[0], c.center[1] - o.center[1]) >= (c.size + o.size) / 2
    again = ll.Scene.from_dict(a.to_dict())  # the spec round-trips through the JSON form
    assert again.clutter == a.clutter
    assert _cluttered(small_dict, density=0.0).clutter == []
    only = _cluttered(small_dict, mix={"slab": 1.0})
    assert {c.kind for c in only.clutter} == {"slab"}


@pytest.mark.parametrize(
    ("spec", "msg"),
    [
        ({"density": -1}, "density must be in"),
        ({"density": "many"}, "density must be a number"),
        ({"density": 0.02, "mix": {"tyre": 1.0}}, "unknown kinds"),
        ({"density": 0.02, "mix": {"boulder": 0.5}}, "add up to 1"),
        ({"density": 0.02, "colour": "grey"}, "unknown keys"),
        ({"seed": 1}, "lacks the required key 'density'"),
    ],
)
def test_bad_clutter_is_rejected_with_one_line(small_dict, spec, msg):
    small_dict["seafloor"]["clutter"] = spec
    with pytest.raises(ValueError, match=msg):
        ll.Scene.from_dict(small_dict)


def test_paper_scenes_come_with_or_without_clutter():
    plain = ll.Scene.paper("scene1", clutter=False)
    assert plain.seafloor.clutter is None
    assert plain.clutter == []
    assert len(plain.objects) == len(ll.Scene.paper("scene1").objects) == 11
    rocky = ll.Scene.random(seed=2, clutter={"density": 0.03, "seed": 1})
    assert rocky.clutter
    assert len(rocky.objects) == len(ll.Scene.random(seed=2).objects)


def test_clutter_meshes_are_closed_outward_and_rest_on_the_floor(small_dict):
    s = _cluttered(small_dict, density=0.1)
    for c in s.clutter[:12]:
        verts, tris = c.mesh()
        a, b, cc = (verts[tris[:, k]].astype(float) for k in range(3))
        outward = np.einsum("ij,ij->i", np.cross(b - a, cc - a), (a + b + cc) / 3 - verts.mean(axis=0))
        assert (outward > 0).all()
        assert verts[:, 2].min() <= c.center[2] + 1e-3  # touches or sinks into the floor
        assert verts[:, 2].max() - c.center[2] <= c.size  # no taller than it is wide


def test_survey_scenes_scale_the_papers_area():
    s = ll.world.survey(4, seed=1)
    assert s.bounds == ((5.0, 71.0), (0.0, 48.0))
    assert s.area == pytest.approx(4 * 33 * 24)
    assert len(s.objects) >= 3 * 4 * 3  # three clusters of at least three per paper-sized patch
    assert ll.world.resolve_scene("survey:4:1")[0].objects == s.objects
    assert s.name == "survey-4-1"
    big = ll.world.survey(64)
    assert big.area == pytest.approx(64 * 33 * 24)  # 264 m x 192 m, inside MAX_AREA
    for bad in (3, 0, 81):
        with pytest.raises(ValueError, match="square number"):
            ll.world.survey(bad)
    with pytest.raises(ValueError, match="survey:AREA"):
        ll.world.resolve_scene("survey:big")


def test_one_layout_by_its_seed_as_results_name_it():
    """random-101 is the held-out layout of seed 101 (random:N is the first N layouts)."""
    s = ll.world.one_scene("random-101")
    assert s.name == "random-101"
    assert s.to_dict() == ll.Scene.random(seed=101).to_dict()
    assert [x.name for x in ll.world.resolve_scene("random:2")] == ["random-0", "random-1"]
    from litterlab.world.specs import names_a_file

    assert names_a_file("random-1.json")
    assert not any(names_a_file(x) for x in ("random-7", "random:3", "survey:4", "scene2"))
    with pytest.raises(ValueError, match="names one scene"):
        ll.world.one_scene("random:2")


@pytest.mark.parametrize(
    ("kw", "said"),
    [
        ({"per_cluster": 3}, "per_cluster must be (min, max), got 3"),
        ({"cluster_radius": -1}, "cluster_radius must be in [0, 100], got -1"),
        ({"margin": -1}, "margin must be in [0, 100], got -1"),
        ({"size": 5}, "size must be in [0.2, 2], got 5"),
    ],
)
def test_random_names_the_argument_it_refuses(kw, said):
    """These used to surface as a TypeError, an object 'outside the area' or 'lower per_cluster'."""
    with pytest.raises(ValueError, match=re.escape(said)):
        ll.Scene.random(0, **kw)
