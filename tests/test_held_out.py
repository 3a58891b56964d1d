"""The held-out random layouts: their experiments and the two ratios."""

import numpy as np
import pytest

from litterlab.experiments.held_out import LayoutRatios, pooled
from litterlab.experiments.our_runs import EXPERIMENTS, HELD_OUT_RUNS, held_out_name
from litterlab.experiments.settings import HELD_OUT_LAYOUTS, HELD_OUT_SEEDS
from litterlab.world.scene import Scene

INF = np.inf


def test_held_out_experiments_run_every_scene1_curve_on_their_random_layout():
    assert set(HELD_OUT_LAYOUTS).isdisjoint(range(12))  # not the layouts preset's seeds 0-11
    for k in HELD_OUT_LAYOUTS:
        exp = EXPERIMENTS["paper"][held_out_name(k)]
        assert exp.seeds == HELD_OUT_SEEDS
        assert exp.runs == HELD_OUT_RUNS
        assert exp.measurement == "pipeline"
        assert exp.rule == "paper"
        assert exp.make_scene().to_dict() == Scene.random(seed=k).to_dict()
        assert {r.label for r in exp.runs} == {"active", "lawnmower", "fused", "sonar", "camera"}
    assert not any(n.startswith("held_out_") for n in EXPERIMENTS["seabed"])


def test_ratios_follow_the_stats_convention_for_never():
    r = LayoutRatios(
        101,
        11,
        {
            "active": np.array([10.0, INF, 5.0, INF]),
            "lawnmower": np.array([50.0, 40.0, INF, INF]),
            "fused": np.array([6.0, 6.0, INF, 8.0]),
            "sonar": np.array([12.0, INF, INF, INF]),
            "camera": np.array([INF, 3.0, 20.0, INF]),
        },
    )
    assert r.active_over_lawnmower.tolist() == [0.2, INF, 0.0, 1.0]
    assert r.best_single.tolist() == [12.0, 3.0, 20.0, INF]
    assert r.fused_over_best_single.tolist() == [0.5, 2.0, INF, 0.0]
    assert r.all_found == {"active": 2, "lawnmower": 2, "fused": 3, "sonar": 1, "camera": 2}
    q1, med, q3 = pooled([r, r], "fused_over_best_single")
    assert (q1, med, q3) == (0.0, 0.5, 2.0)  # of 0, 0, 0.5, 0.5, 2, 2, inf, inf (inverted CDF)
    with pytest.raises(AttributeError):
        pooled([r], "nothing")
