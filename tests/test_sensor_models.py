import numpy as np
import pytest

import litterlab as ll
from litterlab.mapping.sensor_models import PROB_MIN, SensorModel


def test_analytic_tables_shape_the_sensors():
    son, cam = SensorModel.analytic("sonar"), SensorModel.analytic("camera")
    assert son.source == cam.source == "analytic"
    for m in (son, cam):
        assert (m.tp_table >= m.fp_table - 1e-12).all()
        assert ((m.tp_table > 0) & (m.tp_table < 1)).all()
    # the sonar out-reaches the camera, fades to no information well inside its 30 m frustum
    assert son.reach() > cam.reach()
    assert 15 <= son.reach() <= 22
    assert 4 <= cam.reach() <= 7
    r = np.array([2.0, 10.0, 25.0])
    assert np.all(np.diff(son.tp(r, np.zeros(3))) < 0)
    assert son.tp(25.0, 0.0) == pytest.approx(son.fp(25.0, 0.0))
    # and with bearing
    assert son.tp(5.0, 0.0) > son.tp(5.0, np.radians(55))


def test_no_information_outside_the_table():
    m = SensorModel.analytic("camera")
    r = np.array([50.0, 3.0, -1.0, np.nan])
    th = np.array([0.0, 1.5, 0.0, 0.0])
    assert np.array_equal(m.tp(r, th), m.fp(r, th))
    assert m.bin_index(3.0, 0.0) < m.shape[0] * m.shape[1]


def test_save_load_round_trip(tmp_path):
    m = SensorModel.analytic("sonar")
    m.meta["note"] = "test"
    m.save(tmp_path / "sonar.npz")
    back = SensorModel.load(tmp_path / "sonar.npz")
    assert np.array_equal(back.tp_table, m.tp_table)
    assert np.array_equal(back.fp_table, m.fp_table)
    assert back.source == "analytic"
    assert back.meta["note"] == "test"


def test_calibrated_tables_become_the_default(tmp_path, monkeypatch):
    folder = tmp_path / "worlds" / "paper" / "sensor_models"
    folder.mkdir(parents=True)
    m = SensorModel.analytic("camera")
    SensorModel(
        "camera",
        m.range_edges,
        m.bearing_edges,
        m.tp_table,
        m.fp_table,
        source="calibrated",
        counts_tp=np.ones(m.shape),
        counts_fp=np.ones(m.shape),
    ).save(folder / "camera_paper.npz")
    monkeypatch.setenv("LITTERLAB_DATA", str(tmp_path))
    assert SensorModel.load("camera").source == "calibrated"
    assert SensorModel.load("sonar").source == "analytic"
    assert SensorModel.load("camera", world="seabed").source == "analytic"  # each world its own


def test_bad_tables_are_rejected(tmp_path):
    edges = np.arange(4.0)
    with pytest.raises(ValueError, match="probabilities"):
        SensorModel("sonar", edges, edges, np.full((3, 3), 1.2), np.full((3, 3), 0.1))
    with pytest.raises(ValueError, match="probabilities"):
        SensorModel("sonar", edges, edges, np.full((3, 3), np.nan), np.full((3, 3), 0.1))
    with pytest.raises(ValueError, match="shape"):
        SensorModel("sonar", edges, edges, np.full((2, 3), 0.5), np.full((3, 3), 0.1))
    with pytest.raises(ValueError, match="increasing"):
        SensorModel("sonar", edges[::-1], edges, np.full((3, 3), 0.5), np.full((3, 3), 0.1))
    with pytest.raises(ValueError, match="sensor"):
        SensorModel("lidar", edges, edges, np.full((3, 3), 0.5), np.full((3, 3), 0.1))
    # exact 0 and 1 are clamped by the documented rule
    m = SensorModel("sonar", edges, edges, np.ones((3, 3)), np.zeros((3, 3)))
    assert m.tp_table.max() == 1 - PROB_MIN
    assert m.fp_table.min() == PROB_MIN
    assert np.isfinite(m.flat_lr_hit).all()
    assert np.isfinite(m.flat_lr_miss).all()


@pytest.mark.parametrize("content", [b"", b"not a zip", None])
def test_corrupt_files_are_one_clear_error(tmp_path, content):
    p = tmp_path / "m.npz"
    if content is None:
        np.savez(p, tp=np.zeros(3))  # valid npz, missing fields
    else:
        p.write_bytes(content)
    with pytest.raises(ValueError, match="not a valid sensor model"):
        SensorModel.load(p)
    with pytest.raises(ValueError, match="not found"):
        SensorModel.load(tmp_path / "absent.npz")


@pytest.mark.parametrize("name", ["lidar", "Sonar", 3])
def test_a_name_that_is_no_sensor_and_no_file_says_what_load_takes(name):
    with pytest.raises(ValueError, match=r"name_or_path must be 'camera', 'sonar' or a tables \.npz file, got"):
        SensorModel.load(name)


def test_an_episodes_tables_are_checked_where_given_and_shipped_elsewhere():
    """``models_for``: a given entry must be a SensorModel of its own sensor (None: the shipped
    one); the sensors not given get the world's tables."""
    from litterlab.mapping.sensor_models import models_for

    own = SensorModel.analytic("sonar")
    got = models_for(("camera", "sonar"), {"sonar": own})
    assert got["sonar"] is own
    assert got["camera"].source == SensorModel.load("camera").source
    assert models_for(("sonar",), {"sonar": None})["sonar"].source == SensorModel.load("sonar").source
    with pytest.raises(ValueError, match=r"models\['sonar'\] holds the camera's tables"):
        models_for(("sonar",), {"sonar": SensorModel.analytic("camera")})
    with pytest.raises(ValueError, match=r"models\['sonar'\] must be a SensorModel .*got 3"):
        ll.run_episode(ll.Scene.paper("scene1"), ll.Lawnmower(), models={"sonar": 3})
    with pytest.raises(ValueError, match="models must be a dict"):
        models_for(("sonar",), [own])


def test_bins_finite_matches_bin_index():
    m = ll.SensorModel.load("sonar")
    rng = np.random.default_rng(1)
    r = rng.uniform(-2, 35, 5000)
    th = rng.uniform(-1.5, 1.5, 5000)
    assert np.array_equal(m.bins_finite(r, th), m.bin_index(r, th))


@pytest.mark.parametrize("world", ["paper", "seabed"])
@pytest.mark.parametrize("sensor", ["camera", "sonar"])
def test_shipped_calibrated_tables(sensor, world):
    m = SensorModel.load(sensor, world=world)
    assert m.source == "calibrated"
    assert m.counts_tp is not None
    assert m.meta["seeds"]
    # no information outside the sensor's fan, nor where the sweep left a bin too thin
    s = ll.make_sensor(sensor)
    bc = (m.bearing_edges[:-1] + m.bearing_edges[1:]) / 2
    outside = np.abs(bc) > s.hfov / 2
    assert np.array_equal(m.tp_table[:, outside], m.fp_table[:, outside])
    thin = (m.counts_tp < 8) | (m.counts_fp < 8)
    assert np.array_equal(m.tp_table[thin], m.fp_table[thin])
    assert (m.tp_table >= m.fp_table - 0.05).mean() > 0.95  # litter is seen more often than imagined


def test_shipped_tables_are_their_sweeps_at_the_detectors_temperature():
    from litterlab.detect import load_detector
    from litterlab.mapping.calibrate import Sweep, sweep_path, tables_from_sweep

    for world in ll.worlds.names():
        for sensor in ("camera", "sonar"):
            t = load_detector(sensor, world=world).temperature
            assert t == ll.worlds.get(world).temperature[sensor]
            sweep = Sweep.load(sweep_path(sensor, world))
            for rule in ("paper", "litter"):
                shipped = SensorModel.load(sensor, rule, world)
                again = tables_from_sweep(sweep.at(t, rule), t)
                assert np.allclose(shipped.tp_table, again.tp_table)
                assert np.allclose(shipped.fp_table, again.fp_table)


def test_in_the_papers_world_the_sonar_out_reaches_the_camera_and_t_shortens_the_cameras_reach():
    from litterlab.mapping.calibrate import tables_at

    sonar, camera = SensorModel.load("sonar"), SensorModel.load("camera")
    # at the paper's T the sonar is weak but informative (t_hat - f_hat > 0.05) far beyond the camera
    assert sonar.reach() > 2 * camera.reach()
    for sensor in ("camera", "sonar"):
        reach = [tables_at(sensor, t).reach_ahead() for t in (1.0, 2.0, 4.0)]
        assert reach[0] >= reach[1] >= reach[2]  # a raised T never lengthens the reach
    assert tables_at("camera", 1.0).reach_ahead() > tables_at("camera", 4.0).reach_ahead()
    # the sonar trained on cross-entropy + Dice scores its true detections >= 0.9: T barely moves
    # its tables (README "The paper's T": by at most 0.09 a cell from T = 1 to 6)
    cool, hot = tables_at("sonar", 1.0), tables_at("sonar", 6.0)
    assert np.abs(cool.tp_table - hot.tp_table).max() <= 0.1
    # ... and only a large T degrades it: at the paper's T its t_hat >= 0.5 reach shrinks to a few metres
    assert sonar.reach_ahead() < cool.reach_ahead() / 2


def test_tables_in_reads_a_calibration_folder_by_the_shipped_names(tmp_path):
    """``tables_in`` takes the sensors as a list or a comma-separated string, leaves out a sensor
    the folder has no tables of, and refuses a folder with none, another sensor's file, or tables
    of another world."""
    from litterlab.mapping import tables_in

    sonar = SensorModel.analytic("sonar")
    sonar.meta["world"] = "paper"
    sonar.save(tmp_path / "sonar_paper.npz")
    assert list(tables_in(tmp_path, "camera,sonar", "paper")) == ["sonar"]
    got = tables_in(tmp_path, ["sonar"], "paper")["sonar"]
    assert np.array_equal(got.tp_table, sonar.tp_table)
    with pytest.raises(ValueError, match=r"holds none of camera_litter\.npz, sonar_litter\.npz"):
        tables_in(tmp_path, "camera,sonar", "litter")
    with pytest.raises(ValueError, match="calibrated in the paper world, not the seabed one"):
        tables_in(tmp_path, "sonar", "paper", "seabed")
    with pytest.raises(ValueError, match="sensors must be 'camera' and/or 'sonar'"):
        tables_in(tmp_path, "lidar")
    (tmp_path / "sonar_paper.npz").rename(tmp_path / "camera_paper.npz")
    with pytest.raises(ValueError, match="holds the sonar's tables"):
        tables_in(tmp_path, "camera", "paper")
    with pytest.raises(ValueError, match="tables folder not found"):
        tables_in(tmp_path / "nope", "camera")
