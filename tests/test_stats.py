"""The one statistics convention (litterlab.experiments.stats) and the worker pool's imports."""

import math
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from litterlab.experiments.stats import count_quartiles, found_by, found_quantiles, found_stats, quartiles, ratio

INF = math.inf


@pytest.mark.parametrize(
    ("x", "base", "want"),
    [
        (10.0, 20.0, 0.5),
        (20.0, 20.0, 1.0),
        (0.0, 0.0, 1.0),  # both found everything before moving: a tie
        (INF, INF, 1.0),  # both never: a tie
        (10.0, INF, 0.0),  # only the baseline never found everything
        (INF, 20.0, INF),  # only x never did
        (5.0, 0.0, INF),
    ],
)
def test_ratio_convention(x, base, want):
    assert ratio(x, base) == want


def test_quartiles_count_never_as_infinite_and_never_interpolate():
    assert quartiles([10.0, 20.0, math.nan]) == (10.0, 20.0, INF)
    assert quartiles([30.0, 10.0, 20.0, 40.0]) == (10.0, 20.0, 30.0)  # values some episode had
    assert quartiles([math.nan, math.nan, 5.0])[1] == INF  # most never: the median is never
    # counts take the upper order statistic where n q is whole (the duals of the distances')
    assert count_quartiles([3, 11, 7, 7]) == (7.0, 7.0, 11.0)
    assert count_quartiles([3, 11, 7]) == (3.0, 7.0, 11.0)  # odd n: the plain quartiles


def test_found_by_and_found_quantiles():
    eps = [SimpleNamespace(found_at=np.array([1.0, 5.0, np.nan])), SimpleNamespace(found_at=np.array([2.0, 3.0, 4.0]))]
    assert found_by(eps, 3.0).tolist() == [1, 2]
    q = found_quantiles(eps, np.array([0.0, 2.0, 10.0]))
    assert q.shape == (3, 3)
    assert q[1].tolist() == [0, 1, 3]


def test_median_found_curve_reaches_all_at_the_median_distance_to_find_all():
    # 10 episodes of 4 objects, finishing at 10, 20, ..., 100 m: the median distance to find all
    # (inverted_cdf) is the 5th, 50 m; the median found curve must reach 4 there, not at 60 m.
    eps = [SimpleNamespace(found_at=np.array([1.0, 2.0, 3.0, 10.0 * (k + 1)])) for k in range(10)]
    med_all = quartiles(max(e.found_at) for e in eps)[1]
    grid = np.arange(0.0, 101.0, 1.0)
    curve = found_quantiles(eps, grid)[1]
    assert med_all == 50.0
    assert grid[np.argmax(curve >= 4)] == med_all
    assert count_quartiles(found_by(eps, 50.0))[1] == 4


def test_found_stats_reports_single_median_and_never():
    eps = [SimpleNamespace(found_at=np.zeros(1), distance_all_found=d) for d in (12.0, math.nan, 8.0)]
    st = found_stats({"a": eps})["a"]
    assert st == {"single": 12.0, "median": 12.0, "q1": 8.0, "q3": INF, "all_found": 2, "n": 3}


def test_model_mode_workers_never_import_torch():
    # A fresh interpreter that has not imported torch: the pool's initializer must not load it,
    # and a model-mode episode in a worker must not either.
    code = (
        "import sys\n"
        "from litterlab._util.parallel import init_worker, map_unordered\n"
        "init_worker()\n"
        "assert 'torch' not in sys.modules, 'init_worker imported torch'\n"
        "def job(seed):\n"
        "    import sys, litterlab as ll\n"
        "    scene = ll.Scene.random(seed=seed)\n"
        "    ll.run_episode(scene, ll.make_planner('lawnmower'), sensors=('sonar',), max_distance=5.0, seed=seed)\n"
        "    return 'torch' in sys.modules\n"
        "print(sorted(r for _, r in map_unordered(job, [0, 1], 2)))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-500:]
    assert out.stdout.strip() == "[False, False]"
