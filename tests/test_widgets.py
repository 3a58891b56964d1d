"""The explorer behind notebook 08, the 3D map view, and the results table."""

import matplotlib

matplotlib.use("Agg")

import json
import re

import numpy as np
import pytest

import litterlab as ll
from litterlab.viz.widgets import Explorer, Settings, explore_episode, summary


@pytest.fixture(scope="module")
def explorer():
    return Explorer("scene1")


def test_explorer_reruns_and_redraws_in_place(explorer):
    first = explorer.result
    image, path = explorer.view.image, explorer.view.path
    res = explorer.set(sonar_reach=12.0)
    assert res is not first
    assert explorer.settings.sonar_reach == 12.0
    # the same artists carry the new episode: nothing is re-created
    assert explorer.view.image is image
    assert explorer.view.path is path
    assert np.array_equal(path.get_xdata(), res.path[:, 0])
    assert not np.array_equal(res.path, first.path)  # a shorter sonar changes the search
    assert summary(res) in explorer.status.value
    explorer.set(sonar_reach=30.0)


def test_explorer_sonar_temperature_changes_what_the_sonar_reports(explorer):
    from litterlab.viz.widgets import sonar_tables

    shipped = explorer.result
    cool = explorer.set(sonar_temperature=1.0)
    assert explorer.controls["sonar_temperature"].value == 1.0
    # a cooler sonar than the paper's (T = 18) keeps more detections: its tables reach farther, and
    # what it finds changes
    assert sonar_tables(1.0).reach_ahead() > sonar_tables(0.0).reach_ahead()
    assert not np.array_equal(cool.found_at, shipped.found_at)
    explorer.set(sonar_temperature=0.0)


def test_explorer_controls_drive_it_and_revisits_are_cached(explorer):
    explorer.controls["alpha"].value = 5.0
    n = len(explorer.latencies)
    explorer.controls["sonar_reach"].value = 12.0
    assert explorer.settings.sonar_reach == 12.0
    assert len(explorer.latencies) == n + 1
    again = explorer.set(sonar_reach=30.0)
    assert again is explorer._cache[Settings()]  # seen before: no new episode


def test_explorer_reports_bad_bounds_without_raising(explorer):
    """Bounds both sliders allow but the search refuses go to the status line."""
    assert explorer.set(b_lo=0.9, b_hi=0.85) is None
    assert "b_lo < b_hi" in explorer.status.value
    assert explorer.set(b_lo=0.7, b_hi=0.95) is explorer._cache[Settings()]


@pytest.mark.parametrize(
    ("change", "said"),
    [
        ({"alpha": -1.0}, "alpha must be one of [0.0, 1.0,"),
        ({"spacing": 0.0}, "spacing must be one of [3.0, 6.0, 9.0]"),
        ({"sonar_reach": 50.0}, "sonar_reach must be in [4, 30]"),  # the slider would clamp it to 30
        ({"b_lo": 0.96}, "b_lo must be in [0.5, 0.9]"),
    ],
)
def test_a_value_no_control_offers_is_refused_and_changes_nothing(explorer, change, said):
    """It used to be stored before the control refused it, so every later change failed too."""
    before = explorer.settings
    with pytest.raises(ValueError, match=re.escape(said)):
        explorer.set(**change)
    assert explorer.settings == before
    assert explorer.set(alpha=5.0) is explorer._cache[Settings()]  # the explorer still works


def test_sonar_reach_truncates_the_tables():
    son = ll.SensorModel.analytic("sonar")
    cut = son.truncated(12.0)
    near, far = son.range_edges[:-1] < 12.0, son.range_edges[:-1] >= 12.0
    assert np.array_equal(cut.tp_table[near], son.tp_table[near])
    assert np.array_equal(cut.tp_table[far], cut.fp_table[far])
    assert cut.reach() <= 12.0 < son.reach()
    with pytest.raises(ValueError):
        son.truncated(float("nan"))


@pytest.mark.slow
def test_a_shorter_sonar_needs_longer_searches():
    scene = ll.Scene.paper("scene1")
    # the sonar at T = 1, where it passes 0.8 (the shipped one is silent: reach changes nothing)
    full = explore_episode(scene, Settings())
    short = explore_episode(scene, Settings(sonar_reach=8.0))
    assert short.distance_all_found > full.distance_all_found or not np.isfinite(short.distance_all_found)


def test_render_map_draws_the_occupied_voxels():
    scene = ll.Scene.paper("scene1")
    res = explore_episode(scene, Settings())
    img = ll.view3d.render_map(res.final_map, scene, size=(160, 100))
    assert img.shape == (100, 160, 3)
    assert np.isfinite(img).all()
    assert 0 <= img.min() <= img.max() <= 1
    empty = ll.view3d.render_map(ll.VoxelMap.from_scene(scene), scene, size=(160, 100))
    assert not np.allclose(img, empty)  # the confirmed litter shows


def test_candidate_scores_plot_marks_the_best_waypoint():
    import matplotlib.pyplot as plt

    scene = ll.Scene.paper("scene1")
    planner = ll.ActivePlanner()
    res = ll.run_episode(scene, planner, seed=0, max_legs=1)
    scores = planner.scores(res.final_map)
    fig, ax = plt.subplots()
    ll.plots.plot_candidate_scores(ax, planner.candidates, scores)
    ring = ax.lines[-1]
    assert np.allclose([ring.get_xdata()[0], ring.get_ydata()[0]], planner.candidates[np.argmax(scores), :2])
    plt.close(fig)


def test_results_table_is_computed_from_the_cached_experiments():
    from litterlab.experiments import Caches, found_stats, results_markdown, results_rows
    from litterlab.experiments.stats import distance_text

    caches = {w: Caches(progress=False, world=w) for w in ll.worlds.names()}
    rows = results_rows(caches["paper"])
    assert len(rows) == 16
    assert all(len(r) == 4 for r in rows)
    st = found_stats(caches["paper"].experiment("scene1_active_vs_lawnmower").episodes)
    assert rows[0][2] == f"{st['active']['single']:.1f} m"
    assert rows[0][3].startswith(distance_text(st["active"]["median"]))
    md = results_markdown(caches)
    main = md.split("## ")[0]
    assert main.count("\n|") == 18  # header, rule and the 16 rows
    assert "ours, paper world" in main
    assert "ours, seabed world" in main
    seabed = results_rows(caches["seabed"])
    assert all(f"| {s[3]} |" in main for s in seabed if s[3])  # the seabed's column is its own
    parts = {part.splitlines()[0]: part for part in md.split("## ")[1:]}
    # the detectors under the rules: per world and sensor, the world's T and T = 1 (one T where
    # they coincide, as for the sonar at T = 1), the two fixed rules each, and the validated rule
    # at the world's T
    from litterlab import worlds
    from litterlab.experiments.detection import REPORT_TEMPERATURES

    detectors = {t.split(" world")[0]: p for t, p in parts.items() if "detectors on its test split" in t}
    assert list(detectors) == ["The paper", "The seabed"]
    for world, part in zip(("paper", "seabed"), detectors.values(), strict=True):
        temps = worlds.get(world).temperature
        assert part.count("\n|") == 2 + sum(2 * len({*REPORT_TEMPERATURES, temps[s]}) + 1 for s in ("camera", "sonar"))
        assert part.count("| validated (0.") == 2
    # each world's scene 1 under its rule and the validated one: the rows of scene 1, two columns
    validated = [p for title, p in parts.items() if "validated threshold" in title]
    assert [p.split(" world")[0] for p in validated] == ["The paper", "The seabed"]
    for part in validated:
        assert part.count("\n|") == 2 + 14
        assert all(line.count(" | ") == 2 for line in part.splitlines() if line.startswith("| scene"))
    # the held-out layouts: one row each and the pooled row
    (held,) = (p for title, p in parts.items() if "held-out random layouts" in title)
    assert held.count("\n| random-") == 5
    assert "| all 5 layouts x 3 seeds" in held
    # beyond eq. (6): per world, scene 1 under eq. (6) and active-gain (pipeline, 14 rows, two
    # columns), then the fusion preset under the three utilities (model mode, 3 rows)
    (gain,) = (p for title, p in parts.items() if "expected entropy reduction" in title)
    assert gain.count("| quantity | `active-paper` (`scene1_active_vs_lawnmower`") == 2
    assert gain.count("\n| scene 1, 3 m grid: fused, distance to find all |") == 2
    assert gain.count("\n| `active-gain` (expected entropy drop) |") == 2
    assert all(line.count(" | ") == 2 for line in gain.splitlines() if line.startswith("| scene"))


def test_readme_and_results_md_carry_the_table_the_caches_give():
    from pathlib import Path

    from litterlab.experiments import Caches, results_markdown

    root = Path(__file__).resolve().parent.parent
    md = results_markdown({w: Caches(progress=False, world=w) for w in ll.worlds.names()}).split("## ")[0]
    table = [line for line in md.splitlines() if line.startswith("|")]
    readme = (root / "README.md").read_text()
    a = readme.index("<!-- results-table")
    block = readme[a : readme.index("<!-- /results-table -->")]
    assert [line for line in block.splitlines() if line.startswith("|")] == table
    shipped = (root / "figures" / "results.md").read_text().split("## ")[0].splitlines()
    assert [line for line in shipped if line.startswith("|")] == table


def test_the_play_control_replays_the_episode_leg_by_leg():
    ex = Explorer("scene1", Settings(sonar_reach=12.0))
    res = ex.result
    n = len(res.leg_samples)
    assert n >= 3
    assert ex.leg.max == ex.play.max == n - 1
    assert ex.leg.value == n - 1
    assert len(res.snapshots) == n
    final = np.asarray(ex.view.image.get_array()).copy()
    ex.leg.value = 0  # as the play button does
    first = np.asarray(ex.view.image.get_array()).copy()
    assert not np.array_equal(first, final)
    assert len(ex.view.path.get_xdata()) == res.leg_samples[0]
    assert ex.view.found.get_xdata()[-1] == pytest.approx(res.leg_distance[0])
    assert "after leg 1" in ex.view.ax_map.get_title()
    ex.leg.value = n - 1
    assert np.array_equal(np.asarray(ex.view.image.get_array(), dtype=np.float16), np.asarray(res.snapshots[-1]))


@pytest.mark.parametrize(
    ("kw", "said"),
    [
        ({"settings": Settings(world="moon")}, "settings.world must be one of ['paper', 'seabed']"),
        ({"settings": Settings(sonar_reach=50.0)}, "settings.sonar_reach must be in [4, 30]"),
        ({"scene": 42}, "scene must be a Scene (Scene.paper('scene1'), Scene.from_json(path), ...), got 42"),
        ({"scene": "scene3"}, "scene must be scene1, scene2, random:N, random-SEED, survey:AREA[:SEED] or a scene"),
        ({"scene": "random:2"}, "scene names one scene; 'random:2' gives 2"),
    ],
)
def test_an_explorer_starts_only_where_its_controls_can_show(kw, said):
    """A reach of 50 m ran while the slider, clamped, showed 30; a world no menu offers was a
    TraitError."""
    with pytest.raises(ValueError, match=re.escape(said)):
        Explorer(**kw)


def test_an_explorer_started_elsewhere_shows_it_on_its_controls():
    ex = Explorer("scene1", Settings(world="seabed", sonar_reach=12.0, spacing=3.0))
    assert [ex.controls[k].value for k in ("world", "sonar_reach", "spacing")] == ["seabed", 12.0, 3.0]
    assert ex.result is not None
    assert ex.result.world == "seabed"


def test_an_explorer_opens_a_scene_file(tmp_path, small_dict):
    """A spec as --scene takes it: a scene JSON, not only the paper's two names."""
    (tmp_path / "my.json").write_text(json.dumps(small_dict))
    ex = Explorer(str(tmp_path / "my.json"))
    assert len(ex.scene.objects) == len(small_dict["objects"])
    assert ex.result is not None
