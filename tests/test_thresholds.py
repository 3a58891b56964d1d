"""The validated rule: its threshold statistics, its choice and where the rule asks for it."""

import numpy as np
import pytest

import litterlab as ll
from litterlab.detect.instances import Instance
from litterlab.detect.rules import is_detection, kept_mask, rule_threshold
from litterlab.detect.thresholds import THRESHOLD_GRID, confidence_image, look_information, rates


def _inst(mask, litter, score=None, label="litter"):
    return Instance(mask, label, litter if score is None else score, (0, 0, 1, 1), litter)


def test_look_information_is_zero_when_uninformative_and_grows_with_separation():
    assert look_information(0.3, 0.3) == pytest.approx(0.0)
    assert look_information(0.9, 0.01) > look_information(0.6, 0.01) > look_information(0.6, 0.1) > 0
    # J is symmetric in the sense of the module docstring: KL(t||f) + KL(f||t).
    t, f = 0.7, 0.05
    kl = t * np.log(t / f) + (1 - t) * np.log((1 - t) / (1 - f))
    kl_back = f * np.log(f / t) + (1 - f) * np.log((1 - f) / (1 - t))
    assert look_information(t, f) == pytest.approx(kl + kl_back)


def test_confidence_image_and_rates_count_hits_and_false_alarm_cells():
    a = np.zeros((4, 6), bool)
    a[0:2, 0:2] = True  # on the object, confidence 0.7
    b = np.zeros((4, 6), bool)
    b[3, 3:6] = True  # on the background, confidence 0.9
    img = confidence_image([_inst(a, 0.7), _inst(b, 0.9)], (4, 6))
    assert img[0, 0] == pytest.approx(0.7)
    assert img[3, 4] == pytest.approx(0.9)
    assert img[2, 2] == 0
    obj = np.zeros((4, 6), bool)
    obj[1:3, 1:3] = True  # overlaps the first instance at one cell
    t, f = rates([[obj]], [~obj], [img], grid=(0.5, 0.8, 0.95))
    assert t.tolist() == [1.0, 0.0, 0.0]
    n_bg = int((~obj).sum())
    assert f == pytest.approx([6 / n_bg, 3 / n_bg, 0.0])  # 3 of a's 4 cells are off the object


def test_rules_ask_the_validated_threshold_and_keep_the_fixed_ones_at_0_8():
    m = np.ones((2, 2), bool)
    x = _inst(m, 0.65, score=0.65, label="cube")
    assert rule_threshold("paper") == rule_threshold("litter") == 0.8
    assert not is_detection(x, "litter")
    assert is_detection(x, "validated", threshold=0.6)
    assert not is_detection(x, "validated", threshold=0.7)
    assert kept_mask([x], "validated", threshold=0.6) is not None
    with pytest.raises(ValueError, match="validated rule needs its threshold"):
        is_detection(x, "validated")
    with pytest.raises(ValueError, match="rule must be one of"):
        rule_threshold("lenient")


def test_missing_validated_tables_are_an_error_not_hand_set_ones(tmp_path, monkeypatch):
    monkeypatch.setenv("LITTERLAB_DATA", str(tmp_path))
    with pytest.raises(ValueError, match="litterlab calibrate --sensor sonar"):
        ll.SensorModel.load("sonar", "validated")
    with pytest.raises(ValueError, match="no validated threshold"):
        ll.detect.load_threshold("sonar", "seabed")
    assert ll.detect.thresholds.threshold_at("sonar", "seabed", 2.5) is None  # none shipped here
    assert ll.SensorModel.load("sonar", "litter").source in ("analytic", "calibrated")


def test_shipped_validated_thresholds_are_on_the_grid_and_in_their_tables():
    for world in ll.worlds.names():
        for sensor in ("camera", "sonar"):
            tau = ll.detect.load_threshold(sensor, world)
            assert tau in THRESHOLD_GRID
            m = ll.SensorModel.load(sensor, "validated", world)
            assert m.meta["threshold"] == tau
            # shipped for the world's T, and for no other
            t = ll.worlds.get(world).temperature[sensor]
            assert ll.detect.thresholds.threshold_at(sensor, world, t) == tau
            assert ll.detect.thresholds.threshold_at(sensor, world, t + 0.5) is None
            assert m.meta["rule"] == "validated"
