"""The detection rule as one named setting: what counts as z = 1, and where the setting reaches."""

import json

import numpy as np
import pytest

import litterlab as ll
from litterlab.detect.instances import Instance
from litterlab.detect.rules import FIXED_RULES, RULES, check_rule, is_detection, kept_mask
from litterlab.detect.rules import is_detection as is_kept
from litterlab.detect.thresholds import load_threshold
from litterlab.experiments.claims import claims_grid
from litterlab.experiments.sweep import SweepSpec, expand
from litterlab.mapping.calibrate import Sweep
from litterlab.mapping.sensor_models import default_path


def _inst(label="cube", score=0.5, litter=0.9, on=(0, 0)):
    mask = np.zeros((4, 4), bool)
    mask[on] = True
    return Instance(mask, label, score, (0, 0, 1, 1), litter)


def test_rules_threshold_different_confidences():
    sure_litter_unsure_class = _inst(score=0.55, litter=0.95)
    assert not is_detection(sure_litter_unsure_class, "paper")
    assert is_detection(sure_litter_unsure_class, "litter")
    sure_class = _inst(score=0.85, litter=0.9)
    assert is_detection(sure_class, "paper")
    assert is_detection(sure_class, "paper", target="cube")
    # the paper's sweep question: was the *target's* class detected?
    assert not is_detection(sure_class, "paper", target="sphere")
    assert is_detection(sure_class, "litter", target="sphere")  # the litter rule ignores class
    assert is_detection(_inst(score=0.8, litter=0.8), "paper")  # >= 0.8, as the paper says


def test_kept_mask_follows_the_rule():
    a, b = _inst(score=0.9, litter=0.95, on=(0, 0)), _inst(score=0.6, litter=0.9, on=(3, 3))
    assert kept_mask([a, b], "paper").sum() == 1
    assert kept_mask([a, b], "litter").sum() == 2
    assert kept_mask([b], "paper") is None
    assert is_kept(a)  # the default is the paper's rule
    assert not is_kept(b)


def test_bad_rule_is_one_clear_error():
    with pytest.raises(ValueError, match="rule must be one of"):
        check_rule("strict")
    with pytest.raises(ValueError, match="rule must be one of"):
        expand(SweepSpec(rule=["strict"], seeds=1))
    with pytest.raises(ValueError, match="rule must be one of"):
        ll.run_episode(ll.Scene.paper("scene1"), ll.make_planner("lawnmower"), rule="strict")


def test_each_rule_has_its_own_tables_and_job_ids():
    assert RULES[0] == "paper"
    assert default_path("sonar", "paper").name == "sonar_paper.npz"
    assert default_path("sonar", "litter").name == "sonar_litter.npz"
    assert default_path("sonar", "litter", "seabed").parent.parent.name == "seabed"
    for rule in FIXED_RULES:
        m = ll.SensorModel.load("sonar", rule)
        assert m.source == "calibrated"
        assert m.meta["rule"] == rule
    # the validated rule's tables are thresholded where validation chose (0.85 for the seabed's
    # sonar since its Dice-trained weights: above the paper's 0.8 as readily as below it)
    assert (*FIXED_RULES, "validated") == RULES
    m = ll.SensorModel.load("sonar", "validated", "seabed")
    assert m.meta["rule"] == "validated"
    assert m.meta["threshold"] == ll.detect.load_threshold("sonar", "seabed")
    jobs = expand(SweepSpec(rule=["paper", "litter"], seeds=1))
    assert sorted(j.rule for j in jobs) == ["litter", "paper"]
    assert jobs[0].id != jobs[1].id
    assert jobs[0].inputs != jobs[1].inputs  # different tables, different inputs


def test_sweep_record_keeps_both_rules_and_round_trips(tmp_path):
    rng = np.random.default_rng(0)
    n = 50
    at = {(rule, t): rng.uniform(size=n) < 0.5 for rule in FIXED_RULES for t in (1.0, 3.0)}
    sw = Sweep(
        "sonar", rng.uniform(0, 30, n), rng.uniform(-1, 1, n), rng.uniform(size=n) < 0.5, at["paper", 3.0], [0], 3.0, at
    )
    back = Sweep.load(sw.save(tmp_path / "s.npz"))
    assert back.rule == "paper"
    assert back.temperatures("litter") == [1.0, 3.0]
    assert np.array_equal(back.at(1.0, "litter").detected, at["litter", 1.0])
    assert back.at(rule="litter").temperature == 3.0
    with pytest.raises(ValueError, match="was not recorded"):
        back.at(2.0)


def _rows(ratios):
    rows = []
    for (dn, t), med in ratios.items():
        for label, d in med.items():
            for seed in range(3):
                rows.append(
                    {
                        "rule": "paper",
                        "world": "paper",
                        "density": dn,
                        "temperature": t,
                        "label": label,
                        "seed": seed,
                        "distance_all_found": d,
                        "n_found": 11,
                        "found_by_27": 5,
                    }
                )
    return rows


def test_claims_grid_is_ratios_of_medians():
    meds = {
        (0.0, 1.0): {"active": 20.0, "lawnmower": 80.0, "fused": 30.0, "sonar": 60.0, "camera": 40.0},
        (0.0, 3.0): {"active": 50.0, "lawnmower": 50.0, "fused": 30.0, "sonar": None, "camera": None},
    }
    g = claims_grid({"settings": [["paper", 0.0]], "temperatures": [1.0, 3.0], "rows": _rows(meds)})
    assert g["active_vs_lawnmower"][0].tolist() == [0.25, 1.0]
    assert g["fused_vs_best_single"][0, 0] == 0.75  # against the better single sensor, the camera
    assert g["fused_vs_best_single"][0, 1] == 0.0  # neither single sensor ever finds all: 0 by convention
    never = {(0.0, 1.0): dict.fromkeys(("active", "lawnmower", "fused", "sonar", "camera"))}
    g = claims_grid({"settings": [["paper", 0.0]], "temperatures": [1.0], "rows": _rows(never)})
    assert np.isnan(g["active_vs_lawnmower"][0, 0])  # neither finds all: no ratio, not a tie
    assert g["lawnmower_by_27"][0].tolist() == [5.0]


def test_shipped_claims_map_and_rule_reports_are_consistent():
    from litterlab.experiments.claims import claims_path
    from litterlab.experiments.detection import rules_path

    d = json.loads(claims_path().read_text())
    g = claims_grid(d)
    assert g["active_vs_lawnmower"].shape == (len(d["settings"]), len(d["temperatures"]))
    assert d["temperatures"][-1] == "shipped"
    assert [w for w, _ in d["settings"]] == ["paper", "seabed", "seabed"]
    # both rules, each over the whole grid; rows of one rule never leak into the other's grid
    assert d["rules"] == ["paper", "litter"]
    per_rule = {rule: sum(r["rule"] == rule for r in d["rows"]) for rule in d["rules"]}
    assert per_rule["paper"] == per_rule["litter"] == len(d["rows"]) / 2
    litter = claims_grid(d, "litter")
    assert litter["active_vs_lawnmower"].shape == g["active_vs_lawnmower"].shape
    for world in ll.worlds.names():
        for sensor in ("camera", "sonar"):
            r = json.loads(rules_path(sensor, world).read_text())
            # the class-agnostic rule keeps at least what the paper's keeps, at every temperature
            for per_rule in r["by_temperature"].values():
                assert per_rule["litter"]["kept_per_frame"] >= per_rule["paper"]["kept_per_frame"]
            assert r["paper"] == r["by_temperature"][f"{r['temperature']:g}"]["paper"]
            # the validated rule at the world's T, at the threshold the world chose at that T
            own = r["by_temperature"][f"{r['temperature']:g}"]
            assert own["validated"] == r["validated"]
            assert r["validated_threshold"] == load_threshold(sensor, world)
            if r["validated_threshold"] <= 0.8:  # a lower litter threshold keeps at least as much
                assert own["validated"]["kept_per_frame"] >= own["litter"]["kept_per_frame"]
            if ll.worlds.get(world).clutter:
                assert 0 < r["n_frames_with_clutter"] <= r["n_frames"]
            else:
                assert r["n_frames_with_clutter"] == 0
