import math

import numpy as np
import pytest

import litterlab as ll
from litterlab.mapping import LatticeView

SENSORS = [ll.Camera.paper(), ll.Sonar.paper()]


def floor_point(pose, forward, left=0.0, z=-20.9):
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return [pose.x + c * forward - s * left, pose.y + s * forward + c * left, z]


@pytest.mark.parametrize("sensor", SENSORS, ids=lambda s: s.name)
@pytest.mark.parametrize("yaw", [0.0, 1.0, -2.5])
def test_fov_ahead_behind_beyond(sensor, yaw):
    pose = ll.Pose(20.0, 12.0, -18.0, yaw)
    ahead = 4.0 if sensor.name == "camera" else 10.0
    pts = np.array(
        [
            floor_point(pose, ahead),  # ahead, in view
            floor_point(pose, -ahead),  # behind
            floor_point(pose, sensor.max_range + 5),  # beyond range
            floor_point(pose, 1.0, 10.0),  # far to port, outside the fan
            floor_point(pose, ahead, 0.0, -10.0),  # far above the sensor, outside the vertical fan
        ]
    )
    assert sensor.in_view(pose, pts).tolist() == [True, False, False, False, False]


@pytest.mark.parametrize("sensor", SENSORS, ids=lambda s: s.name)
def test_range_and_bearing(sensor):
    pose = ll.Pose(20.0, 12.0, -18.0, math.pi / 2)  # facing north
    origin, _ = sensor.mount(pose)
    pts = np.array([[origin[0], origin[1] + 5, origin[2]], [origin[0] - 3, origin[1] + 3, origin[2]]])
    r, th = sensor.range_bearing(pose, pts)
    assert r == pytest.approx([5.0, math.hypot(3, 3)])
    # in the pitched frame a level point straight ahead still has bearing 0; one to the west
    # (port when facing north) has a positive bearing
    assert th[0] == pytest.approx(0.0, abs=1e-12)
    assert th[1] > 0


def test_mount_offset_and_pitch():
    son = ll.Sonar(offset=(1.0, 0.5, -0.2), pitch=math.radians(30))
    pose = ll.Pose(10, 10, -18, math.pi / 2)
    origin, rot = son.mount(pose)
    assert origin == pytest.approx([10 - 0.5, 11.0, -18.2])
    assert rot[:, 0] == pytest.approx([0, math.cos(math.radians(30)), -math.sin(math.radians(30))], abs=1e-12)
    assert np.allclose(rot.T @ rot, np.eye(3))
    # to_sensor agrees with the rotation matrix
    p = np.array([[12.0, 15.0, -20.0]])
    xs, ys, zs = son.to_sensor(pose, p[:, 0], p[:, 1], p[:, 2])
    assert np.allclose(np.c_[xs, ys, zs], (p - origin) @ rot)


def test_camera_projection_round_trip():
    cam = ll.Camera.paper()
    pose = ll.Pose(12.0, 7.0, -18.0, 0.4)
    origin, rot = cam.mount(pose)
    rays = cam.pixel_rays()
    i, j = np.array([0, 60, 119, 30]), np.array([0, 80, 159, 140])
    pts = origin + (rays[i, j] * np.array([[2.0], [3.5], [5.0], [1.0]])) @ rot.T
    u, v = cam.project(pose, pts)
    assert u == pytest.approx(j + 0.5)
    assert v == pytest.approx(i + 0.5)
    assert cam.in_view(pose, pts).all()
    assert math.degrees(cam.hfov) == pytest.approx(75.18, abs=0.01)  # 4:3 with 60 deg vertical
    u, _ = cam.project(pose, [origin - 3 * rot[:, 0]])
    assert np.isnan(u).all()  # behind the camera


def test_sonar_projection_hits_its_bin():
    son = ll.Sonar.paper()
    pose = ll.Pose(20.0, 12.0, -18.0, 0.0)
    origin, rot = son.mount(pose)
    for i, j in [(0, 0), (57, 13), (199, 95), (100, 48)]:
        r, th = son.ranges[i], son.bearings[j]
        p = origin + r * (rot @ np.array([math.cos(th), math.sin(th), 0.0]))
        bi, bj = son.project(pose, p[None])
        assert (bi[0], bj[0]) == (i, j)
    bi, bj = son.project(pose, [origin + 40 * rot[:, 0]])
    assert (bi[0], bj[0]) == (-1, -1)


def test_bad_sensor_inputs():
    with pytest.raises(ValueError, match=r"pose\.x"):
        ll.Pose(float("nan"), 0, 0, 0)
    with pytest.raises(ValueError, match="rate"):
        ll.Sonar(rate=0)
    with pytest.raises(ValueError, match="offset"):
        ll.Camera(offset=(0, 0))
    with pytest.raises(ValueError, match="points"):
        ll.Sonar.paper().in_view(ll.Pose(0, 0, 0), np.zeros((4, 2)))


@pytest.mark.parametrize("sensor", SENSORS, ids=lambda s: s.name)
def test_lattice_query_equals_point_api(scene1, sensor):
    m = ll.VoxelMap.from_scene(scene1)
    view = LatticeView(m)
    model = ll.SensorModel.load(sensor.name)
    centers = m.centers
    for pose in [
        ll.Pose(20, 12, -18, 0.3),
        ll.Pose(5, 0, -18, 0.0),
        ll.Pose(38, 24, -18, 3.9),
        ll.Pose(10, 20, -18.5, -1.2),
    ]:
        reach = sensor.max_range * 0.8
        idx, bins = view.query(sensor, pose, reach, model)
        r, th = sensor.range_bearing(pose, centers)
        want = np.flatnonzero(sensor.in_view(pose, centers) & (r <= reach))
        order = np.argsort(idx)
        assert np.array_equal(idx[order], want)
        # bins agree with the model's own lookup, but for float32 rounding at bin edges
        agree = bins[order] == model.bin_index(r[want], th[want])
        assert agree.mean() > 0.995


@pytest.mark.parametrize("sensor", SENSORS, ids=lambda s: s.name)
def test_compiled_query_equals_the_numpy_reference(sensor):
    """The compiled query gives the reference's voxels, in its order, and their bins, on a
    cluttered, sloping survey-sized floor, from poses in and beyond the map, with and without
    tables and an informative mask."""
    scene = ll.Scene.random(seed=3, bounds=((0.0, 70.0), (0.0, 50.0)), clutter={"density": 0.02, "seed": 1})
    m = ll.VoxelMap.from_scene(scene)
    assert np.ptp(m.kz0) > 0  # the floor's relief moves the layers column by column
    view, model = LatticeView(m), ll.SensorModel.load(sensor.name)
    informative = model.informative(0.05)
    rng = np.random.default_rng(7)
    n_voxels = 0
    # random poses, then the axis-aligned yaws (rows parallel to a fan edge) from the survey's
    # depth and from within the voxel band itself
    aligned = [
        (35.0, 25.0, z, yaw)
        for z in (scene.depth, float(scene.seafloor.height(35.0, 25.0)) + 0.3)
        for yaw in np.pi * np.arange(-1, 1.01, 0.25)
    ]
    for k in range(40 + len(aligned)):
        if k < 40:
            x, y, dz, yaw = rng.uniform(-10, 80), rng.uniform(-10, 60), rng.uniform(-1.5, 1.5), rng.uniform(-4, 4)
            pose = ll.Pose(x, y, scene.depth + dz, yaw)
        else:
            pose = ll.Pose(*aligned[k - 40])
        for reach in (None, sensor.max_range * rng.uniform(0.2, 1.0)):
            for tables, mask in ((None, None), (model, None), (model, informative)):
                idx, bins = view.query(sensor, pose, reach, tables, mask)
                ref_idx, ref_bins = view.query_reference(sensor, pose, reach, tables, mask)
                assert np.array_equal(idx, ref_idx)
                assert (bins is None) == (ref_bins is None)
                if bins is not None:
                    assert bins.dtype == ref_bins.dtype
                    assert np.array_equal(bins, ref_bins)
                n_voxels += idx.size
    assert n_voxels > 10_000  # the poses saw something


@pytest.mark.parametrize("bearings", [(-60.0, 60.0, 24), (-30.0, 30.0, 6)], ids=["fine", "narrow"])
def test_compiled_query_bins_tables_finer_or_narrower_than_the_fan(scene1, bearings):
    """Uniform tables the vectorised bearing pass does not cover: more bearing bins than
    ``MAX_BEARINGS`` (every voxel then takes the arctangent), or fewer bearings than the fan
    spans (voxels outside the table's bearings land in the outside bin): the reference's bins."""
    from litterlab.mapping._kernels import MAX_BEARINGS

    lo, hi, nb = bearings
    re, be = np.linspace(0.0, 30.0, 16), np.radians(np.linspace(lo, hi, nb + 1))
    rng = np.random.default_rng(3)
    tables = ll.SensorModel("sonar", re, be, rng.uniform(0.3, 0.9, (15, nb)), rng.uniform(0.0, 0.2, (15, nb)))
    assert tables._uniform
    assert nb > MAX_BEARINGS or hi < 60.0
    view, sonar = LatticeView(ll.VoxelMap.from_scene(scene1)), ll.Sonar.paper()
    for yaw in (0.0, 0.3, math.pi / 2, -2.0):
        pose = ll.Pose(16.5, 12.0, scene1.depth, yaw)
        idx, bins = view.query(sonar, pose, None, tables)
        ref_idx, ref_bins = view.query_reference(sonar, pose, None, tables)
        assert np.array_equal(idx, ref_idx)
        assert np.array_equal(bins, ref_bins)
        assert (bins == tables.n_flat - 1).any() == (hi < 60.0)  # the outside bin, where the table ends


def test_compiled_query_serves_non_uniform_tables_and_edited_sensors(scene1):
    """Tables with uneven bins take the numpy path (the same answer); a sensor edited between two
    queries is never served the constants cached for its old geometry."""
    m = ll.VoxelMap.from_scene(scene1)
    view = LatticeView(m)
    re = np.array([0.0, 1.0, 2.5, 5.0, 10.0, 20.0, 30.0])
    be = np.radians([-60.0, -20.0, 0.0, 35.0, 60.0])
    shape = (re.size - 1, be.size - 1)
    uneven = ll.SensorModel("sonar", re, be, np.full(shape, 0.6), np.full(shape, 0.1))
    sonar = ll.Sonar.paper()
    pose = ll.Pose(20, 12, scene1.depth, 0.3)
    idx, bins = view.query(sonar, pose, None, uneven)
    ref_idx, ref_bins = view.query_reference(sonar, pose, None, uneven)
    assert np.array_equal(idx, ref_idx)
    assert np.array_equal(bins, ref_bins)
    assert np.unique(bins).size > 10
    wide = view.query(sonar, pose)[0]
    sonar.max_range = 10.0
    near = view.query(sonar, pose)[0]
    assert np.array_equal(near, view.query_reference(sonar, pose)[0])
    assert 0 < near.size < wide.size


def test_pixel_rays_are_computed_once_per_geometry_and_read_only():
    a, b = ll.Camera.paper(), ll.Camera.paper()
    assert a.pixel_rays() is b.pixel_rays()  # the same geometry shares one array
    assert not a.pixel_rays().flags.writeable
    wide = ll.Camera(width=200)
    assert wide.pixel_rays().shape == (120, 200, 3)
    assert np.allclose(np.linalg.norm(wide.pixel_rays(), axis=-1), 1.0)


def test_a_sensor_with_its_own_field_of_view_takes_the_numpy_query(scene1):
    class NarrowSonar(ll.Sonar):
        def fov_local(self, xs, ys, zs):  # the paper's fan, cut to 10 degrees either side
            return super().fov_local(xs, ys, zs) & (np.abs(ys) <= math.tan(math.radians(10)) * xs)

    view = LatticeView(ll.VoxelMap.from_scene(scene1))
    pose = ll.Pose(20, 12, scene1.depth, 0.3)
    narrow, full = view.query(NarrowSonar(), pose)[0], view.query(ll.Sonar.paper(), pose)[0]
    assert np.array_equal(narrow, view.query_reference(NarrowSonar(), pose)[0])
    assert 0 < narrow.size < full.size / 4
