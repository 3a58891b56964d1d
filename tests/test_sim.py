import dataclasses
import math

import numpy as np
import pytest
from scipy import ndimage

import litterlab as ll

pytest.importorskip("open3d")
from litterlab.sim.datasets import Dataset, busiest_sample, make_dataset


def scene_with(*objects, relief=0.0):
    return ll.Scene.from_dict(
        {
            "name": "t",
            "bounds": [[0, 40], [0, 30]],
            "depth": -18.0,
            "seafloor": {"z": -21.0, "relief": relief, "seed": 2},
            "objects": [{"class": c, "center": [x, y], "size": s} for c, x, y, s in objects],
        }
    )


POSE = ll.Pose(5.0, 15.0, -18.0, 0.0)  # facing +x


def test_camera_sees_an_object_ahead():
    cam = ll.Camera.paper()
    origin, _ = cam.mount(POSE)
    s = scene_with(("sphere", origin[0] + 3.5, 15.0, 0.5))
    f = ll.sim.render_camera(s, POSE, seed=0)
    assert f.image.shape == (120, 160, 3)
    assert f.image.dtype == np.uint8
    assert f.instance.shape == f.label.shape == (120, 160)
    mask = f.instance == 0
    assert mask.sum() > 50
    assert (f.label[mask] == 2).all()
    assert (f.label[~mask] == 0).all()
    # the mask sits where the camera projects the object's centre
    u, v = cam.project(POSE, [s.objects[0].center])
    rows, cols = np.nonzero(mask)
    assert abs(cols.mean() - u[0]) < 5
    assert abs(rows.mean() - v[0]) < 5


def test_camera_occlusion():
    s = scene_with(("cube", 9.0, 15.0, 2.0), ("sphere", 11.5, 15.0, 0.4))
    f = ll.sim.render_camera(s, POSE, seed=0)
    assert (f.instance == 0).sum() > 500
    assert (f.instance == 1).sum() == 0  # hidden behind the big cube
    alone = ll.sim.render_camera(scene_with(("sphere", 11.5, 15.0, 0.4)), POSE, seed=0)
    assert (alone.instance == 0).sum() > 20


def test_empty_scene_has_no_instances():
    s = scene_with()
    for f in (ll.sim.render_camera(s, POSE, seed=1), ll.sim.render_sonar(s, POSE, seed=1)):
        assert (f.instance == -1).all()
        assert (f.label == 0).all()


@pytest.mark.parametrize("render", [ll.sim.render_camera, ll.sim.render_sonar])
def test_a_pose_may_be_given_as_its_numbers(render):
    """``(x, y, z, yaw)`` renders the frame the Pose does; anything else is one clear error."""
    s = scene_with(("cube", 10.0, 15.0, 0.5))
    a, b = render(s, POSE, seed=3), render(s, (5.0, 15.0, -18.0, 0.0), seed=3)
    assert np.array_equal(a.image, b.image)
    assert np.array_equal(a.instance, b.instance)
    with pytest.raises(ValueError, match=r"pose must be a Pose or \(x, y, z\[, yaw\]\), got \(5, 15\)"):
        render(s, (5, 15))
    with pytest.raises(ValueError, match=r"pose\.yaw must be finite"):
        render(s, (5, 15, -18, float("nan")))


def test_sonar_frame_layout():
    f = ll.sim.render_sonar(scene_with(("cube", 15.0, 15.0, 0.5)), POSE, seed=0)
    son = ll.Sonar.paper()
    assert f.image.shape == f.instance.shape == f.label.shape == (son.n_ranges, son.n_beams)
    assert len(f.ranges) == f.image.shape[0]
    assert len(f.bearings) == f.image.shape[1]
    assert np.all(np.diff(f.ranges) > 0)
    assert np.all(np.diff(f.bearings) < 0)


@pytest.mark.parametrize(("x", "y"), [(15.0, 15.0), (20.0, 20.0), (12.0, 9.0), (26.0, 13.0)])
def test_sonar_range_and_bearing_match_the_truth(x, y):
    son = ll.Sonar.paper()
    s = scene_with(("cube", x, y, 0.5))
    f = ll.sim.render_sonar(s, POSE, seed=3)
    rows, cols = np.nonzero(f.instance == 0)
    assert rows.size >= 2
    r_true, th_true = son.range_bearing(POSE, s.object_centers())
    # the echo comes from the object's near faces: within its half-size plus one bin of its centre
    assert abs(f.ranges[rows].mean() - r_true[0]) <= 0.25 * math.sqrt(3) + son.range_res
    half_angle = math.atan2(0.25 * math.sqrt(2), r_true[0])
    assert abs(f.bearings[cols].mean() - th_true[0]) <= half_angle + son.bearing_res
    assert (f.label[rows, cols] == 1).all()
    # the object is brighter than the seafloor at its range
    obj = f.image[rows, cols].mean()
    band = f.image[rows.min() : rows.max() + 1]
    assert obj > np.median(band) + 40


def test_sonar_acoustic_shadow_and_occlusion():
    son = ll.Sonar.paper()
    near = scene_with(("cube", 13.0, 15.0, 2.0))
    both = scene_with(("cube", 13.0, 15.0, 2.0), ("cube", 15.5, 15.0, 0.4))
    empty = scene_with()
    f, fb, fe = (ll.sim.render_sonar(s, POSE, seed=0) for s in (near, both, empty))
    assert (fb.instance == 1).sum() == 0  # the small cube lies in the big one's shadow
    # behind the big cube (same beams, farther range) the seafloor echo is gone
    rows, cols = np.nonzero(f.instance == 0)
    beams = np.unique(cols)[1:-1]  # the beams the cube covers fully
    far = slice(rows.max() + 3, rows.max() + 40)
    # (what is left there leaks in through the beam pattern's side lobes, at -13 dB and below)
    assert np.median(f.echo[far][:, beams]) < 0.05 * np.median(fe.echo[far][:, beams])
    assert son.n_beams > beams.size


def test_seeds():
    s = scene_with(("cube", 15.0, 15.0, 0.5), ("sphere", 8.0, 15.5, 0.5))
    for render in (ll.sim.render_camera, ll.sim.render_sonar):
        a, b, c = render(s, POSE, seed=5), render(s, POSE, seed=5), render(s, POSE, seed=6)
        assert np.array_equal(a.image, b.image)
        assert np.array_equal(a.instance, b.instance)
        assert not np.array_equal(a.image, c.image)


def test_turbidity_and_distance_fade_the_camera():
    cam = ll.Camera.paper()
    origin, _ = cam.mount(POSE)

    def contrast(dist, turbidity):
        s = scene_with(("cube", origin[0] + dist, 15.0, 0.5))
        f = ll.sim.render_camera(s, POSE, seed=0, turbidity=turbidity)
        m = f.instance == 0
        ring = np.zeros_like(m)
        rows, cols = np.nonzero(m)
        ring[max(rows.min() - 8, 0) : rows.max() + 8, max(cols.min() - 8, 0) : cols.max() + 8] = True
        img = f.image.astype(float)
        return np.abs(img[m].mean(axis=0) - img[ring & ~m].mean(axis=0)).sum()

    assert contrast(3.0, 0.5) > contrast(3.0, 2.5)
    assert contrast(3.0, 1.0) > contrast(6.5, 1.0)


def test_red_fades_first():
    cam = ll.Camera.paper()
    origin, _ = cam.mount(POSE)
    ratios = []
    for dist in (2.5, 6.0):
        s = scene_with(("sphere", origin[0] + dist, 15.0, 0.5))  # object 0 is orange: strong red
        f = ll.sim.render_camera(s, POSE, seed=0)
        px = f.image[f.instance == 0].astype(float).mean(axis=0)
        ratios.append(px[0] / px[2])
    assert ratios[0] > ratios[1]


def test_fan_image():
    f = ll.sim.render_sonar(scene_with(("cube", 15.0, 15.0, 0.5)), POSE, seed=0)
    img, extent = ll.sim.fan_image(f, width=200)
    assert img.shape[1] == 200
    assert np.isnan(img).any()
    assert np.nanmax(img) > 100
    assert extent[3] == pytest.approx(30.0)


def test_datasets_are_deterministic(tmp_path):
    a = make_dataset("camera", "train", 4, seed=7, progress=False)
    b = make_dataset("camera", "train", 3, seed=7, progress=False)
    assert np.array_equal(a.images[:3], b.images)
    assert np.array_equal(a.instance[:3], b.instance)
    other = make_dataset("camera", "val", 3, seed=7, progress=False)
    assert not np.array_equal(other.images, b.images)
    a.save(tmp_path / "c.npz")
    back = Dataset.load(tmp_path / "c.npz")
    assert np.array_equal(back.images, a.images)
    assert back.sensor == "camera"
    assert back.split == "train"
    s = make_dataset("sonar", "test", 2, seed=1, progress=False)
    assert s.images.shape[1:] == (200, 96)
    with pytest.raises(ValueError, match="sensor"):
        make_dataset("lidar", "train", 2)
    (tmp_path / "bad.npz").write_bytes(b"x")
    with pytest.raises(ValueError, match="not a valid"):
        Dataset.load(tmp_path / "bad.npz")


@pytest.mark.parametrize("seed", [0, 3])
def test_the_busiest_sample_is_the_rendered_splits_argmax(seed):
    # the first frame with the most objects in view, as rendering all n and taking the argmax
    ds = make_dataset("camera", "test", 24, seed=seed, progress=False)
    counts = [len(np.unique(m[m >= 0])) for m in ds.instance]
    i, frame = busiest_sample("camera", "test", 24, seed=seed)
    assert i == int(np.argmax(counts))
    assert np.array_equal(frame.image, ds.images[i])
    with pytest.raises(ValueError, match="sensor"):
        busiest_sample("lidar", "test", 3)


def test_datasets_mix_empty_single_and_several():
    ds = make_dataset("sonar", "train", 30, seed=0, progress=False)
    per_frame = np.bincount(ds.objects[:, 0].astype(int), minlength=len(ds))
    assert (per_frame == 0).any()
    assert (per_frame == 1).any()
    assert (per_frame >= 2).any()
    assert set(ds.objects[:, 1].astype(int)) == {1, 2}
    assert ds.objects[:, 2].min() < 10
    assert ds.objects[:, 2].max() > 20


def test_clutter_is_seen_but_is_never_an_instance():
    d = {
        "bounds": [[0, 20], [0, 20]],
        "seafloor": {"z": -21.0, "clutter": {"density": 0.0, "seed": 0}},
        "objects": [{"class": "cube", "center": [12.0, 10.0], "size": 0.5}],
    }
    bare = ll.Scene.from_dict(d)
    d["seafloor"]["clutter"] = {"density": 0.3, "seed": 2, "mix": {"boulder": 0.5, "slab": 0.5}}
    rocky = ll.Scene.from_dict(d)
    assert len(rocky.clutter) > 20
    pose = ll.Pose(8.0, 10.0, -18.0, 0.0)
    for render in (ll.sim.render_camera, ll.sim.render_sonar):
        a, b = render(bare, pose, seed=0, world="seabed"), render(rocky, pose, seed=0, world="seabed")
        # the paper's world has no natural clutter: the same scene renders as on a bare floor
        assert np.array_equal(render(rocky, pose, seed=0, world="paper").image, render(bare, pose, seed=0).image)
        assert (a.clutter == -1).all()
        assert (b.clutter >= 0).any()  # the clutter mask shows the rocks ...
        assert set(np.unique(b.instance)) <= {-1, 0}  # ... and the only instance is the cube
        if render is ll.sim.render_camera:
            assert (b.instance[b.clutter >= 0] == -1).all()  # a pixel shows one surface
        assert not np.array_equal(a.image, b.image)


def test_seawater_absorption_follows_francois_garrison():
    from litterlab.sim.acoustics import francois_garrison

    # 35 ppt, 15 C: about 0.21 dB/m at 750 kHz, 0.27-0.30 at 900 kHz, 0.41-0.50 at 1.2 MHz
    assert 0.19 <= francois_garrison(750) <= 0.23
    assert 0.27 <= francois_garrison(900) <= 0.30
    assert 0.41 <= francois_garrison(1200) <= 0.50
    assert francois_garrison(900, temperature=5.0) > francois_garrison(900, temperature=20.0)


def test_the_sonar_equation_model_smears_echoes_and_gives_rock_heavier_tails():
    from litterlab.sim.acoustics import MATERIALS, SonarPhysics, beam_kernel

    k = beam_kernel(3)
    assert k[3] == 1.0
    assert 10 * math.log10(k[4]) == pytest.approx(-13.5, abs=0.3)  # first side lobe of a line array
    assert MATERIALS["rock"].reflection > MATERIALS["sand"].reflection > MATERIALS["plastic"].reflection > 0
    phys = SonarPhysics()
    spike = np.zeros((3, 9))
    spike[1, 4] = 1.0
    smeared = phys.smear(spike)
    assert smeared[1, 4] == 1.0
    assert 0 < smeared[1, 3] == smeared[1, 5] < 0.1  # into the neighbouring beams, symmetric
    rng = np.random.default_rng(0)
    sand = phys.reverberation(np.full(200_000, MATERIALS["sand"].nu), rng)
    rock = phys.reverberation(np.full(200_000, MATERIALS["rock"].nu), rng)
    assert sand.mean() == pytest.approx(1.0, abs=0.02)
    assert rock.mean() == pytest.approx(1.0, abs=0.03)
    assert np.quantile(rock, 0.999) > 1.5 * np.quantile(sand, 0.999)  # heavier tail over rock
    # per ray (a fixed solid angle) the echo falls as r^-2 10^(-2 alpha r / 10); an object of fixed
    # size subtends r^-2 of solid angle, so its echo falls as r^-4: a TVG of 40 log r + 2 alpha r
    # would undo that exactly, the partial 30 log r real sonars apply leaves it 10 log r dimmer
    r = np.linspace(1, 30, 7)
    full = dataclasses.replace(phys, tvg_spreading=40.0)
    assert np.allclose(10 ** (full.tvg_db(r) / 10) * phys.transmission(r) * r**-2, 1.0)
    assert np.allclose(full.tvg_db(r) - phys.tvg_db(r), 10 * np.log10(r))


def test_sonar_equation_frames_are_deterministic_and_keep_the_geometry():
    from litterlab.sim.acoustics import SonarPhysics

    s = scene_with(("cube", 15.0, 15.0, 0.5))
    a = ll.sim.render_sonar(s, POSE, seed=0, physics=SonarPhysics())
    b = ll.sim.render_sonar(s, POSE, seed=0, physics=SonarPhysics())
    loud = ll.sim.render_sonar(s, POSE, seed=0, physics=SonarPhysics(source_level_db=200.0))
    assert np.array_equal(a.image, ll.sim.render_sonar(s, POSE, seed=0).image)  # the default
    assert np.array_equal(a.image, b.image)
    assert np.array_equal(a.instance, loud.instance)  # same rays, same masks
    assert loud.image.astype(int).sum() > a.image.astype(int).sum()  # 10 dB more: brighter
    inside = a.image[a.instance >= 0].astype(float)
    assert inside.mean() > np.median(a.image)  # the cube stands out from the floor


def test_the_echo_fades_with_range_and_noise_rises_with_the_gain():
    """The echo chain of the module docstring: a 0.5 m cube's echo level falls with range
    faster than the partial TVG makes up, its SNR falls, and plastic does not clip."""
    from litterlab.sim.acoustics import DEFAULT_PHYSICS as phys

    son = ll.Sonar.paper()
    noise = phys.noise_db(son.range_res, son.bearing_res, son.vfov)
    peaks, shown = [], []
    for ahead in (4.0, 12.0, 25.0):
        s = scene_with(("cube", POSE.x + ahead, 15.0, 0.5))
        f = ll.sim.render_sonar(s, POSE, seed=0)
        on = f.instance >= 0
        peaks.append(10 * np.log10(f.echo[on].max()))
        shown.append(int(f.image[on].max()))
    snr = np.array(peaks) - noise
    assert snr[0] > snr[1] > snr[2] > 10  # fading, yet above the receiver's noise at 25 m
    assert max(shown) < 255  # the display keeps headroom above plastic litter


def test_beam_attenuation_sets_how_far_the_camera_sees():
    from litterlab.sim.camera import WATER_D, attenuation

    coastal = ll.worlds.get("seabed").beam_attenuation
    beta_d, beta_b = attenuation(0.58)
    assert beta_d[1] == pytest.approx(0.58)  # c is the green channel's beam attenuation
    assert (beta_d > beta_b).all()
    assert beta_d[0] == beta_d.max()  # red goes first
    assert np.allclose(attenuation(0.01)[0], WATER_D)  # no water is clearer than pure seawater

    def contrast(ahead, c):
        """Grey levels between the cube and the sand around it, in its most telling channel."""
        scene = scene_with(("cube", POSE.x + 1.5 + ahead, 15.0, 0.5))
        f = ll.sim.render_camera(scene, POSE, seed=0, beam_attenuation=c)
        on = f.instance >= 0
        ring = ndimage.binary_dilation(on, iterations=4) & ~ndimage.binary_dilation(on)
        img = f.image.astype(float)
        return float(np.abs(img[on].mean(axis=0) - img[ring].mean(axis=0)).max())

    # turbid water (c = 0.9 /m) takes most of the contrast that clear water (0.2 /m) leaves,
    # and contrast falls with range: in coastal water a cube 1.5 m ahead of the camera's
    # footprint (3.7 m slant range) stands out, one 6.5 m ahead (8 m) is lost in the veil
    for ahead in (1.5, 4.0):
        assert contrast(ahead, 0.9) < 0.5 * contrast(ahead, 0.2)
    assert contrast(4.0, 0.2) < contrast(1.5, 0.2)
    assert contrast(1.5, coastal) > 4 * contrast(6.5, coastal)
    clear = ll.worlds.get("paper").beam_attenuation  # the paper's world sees farther
    assert contrast(4.0, clear) > contrast(4.0, coastal)
    with pytest.raises(ValueError, match="beam_attenuation"):
        ll.sim.render_camera(scene_with(("cube", 8.0, 15.0, 0.5)), POSE, beam_attenuation=-1.0)


def test_row_wise_argmax_is_numpys_including_ties():
    """The sonar's per-cell majorities and the instances' class map use ``argmax_rows``: the same
    indices and maxima as numpy's argmax/max over the leading axis, ties to the first row."""
    from litterlab._util.arrays import argmax_rows

    rng = np.random.default_rng(5)
    for shape in ((1, 7), (3, 40, 50), (6, 200)):
        for a in (rng.normal(size=shape), rng.integers(0, 3, size=shape)):  # integers: many ties
            best, top = argmax_rows(a)
            assert np.array_equal(best, a.argmax(axis=0))
            assert np.array_equal(top, a.max(axis=0))
