"""Every registered figure fits its canvas, in one style, with the paper's points beside ours."""

import dataclasses

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

import litterlab as ll
from litterlab.viz.plots import COLUMN_WIDTH, TEXT_WIDTH

TOL = 0.01  # in


@pytest.mark.slow
@pytest.mark.parametrize("name", list(ll.figures.REGISTRY))
def test_every_figure_fits_its_canvas_at_a_paper_width(name):
    spec = ll.figures.REGISTRY[name]
    fig = spec.draw(progress=False, world=spec.worlds[0])  # the seabed's own figures in the seabed
    try:
        fig.canvas.draw()  # runs the layout engine
        bb = fig.get_tightbbox(fig.canvas.get_renderer())
        w, h = fig.get_size_inches()
        assert bb.x0 >= -TOL
        assert bb.y0 >= -TOL
        assert bb.x1 <= w + TOL, f"{name}: drawn to {bb.x1:.2f} in of {w:.2f}"
        assert bb.y1 <= h + TOL, f"{name}: drawn to {bb.y1:.2f} in of {h:.2f}"
        assert round(w, 2) in (COLUMN_WIDTH, TEXT_WIDTH)
    finally:
        plt.close(fig)


def test_found_figure_shows_the_papers_points_and_its_fusion_claim():
    fig = ll.figures.REGISTRY["active_vs_lawnmower"].draw(progress=False)
    (legend,) = fig.legends  # one legend under the panels, none inside them to cover a curve
    assert all(ax.get_legend() is None for ax in fig.axes)
    labels = [t.get_text() for t in legend.get_texts()]
    assert "paper: active" in labels
    assert "paper: lawnmower" in labels
    paper = next(line for line in fig.axes[1].lines if line.get_label() == "paper: lawnmower")
    assert list(paper.get_xdata()) == [27.0, 110.0]
    assert list(paper.get_ydata()) == [4, 11]
    assert fig.axes[1].get_xlim()[1] >= 110.0  # the paper's lawnmower point is on the plot
    plt.close(fig)
    fig = ll.figures.REGISTRY["active_comparison"].draw(progress=False)
    assert "paper: fused about 2x faster" in fig._suptitle.get_text()  # across the top, not over one panel
    plt.close(fig)


def test_found_figures_give_each_curves_false_finds_in_pipeline_mode_only():
    """The legend gives each curve's false finds at the end over seeds, median [IQR] as the
    results table counts them; in model mode (the tables' draws) the label alone."""
    from litterlab.experiments.caches import Caches
    from litterlab.experiments.stats import count_quartiles, count_text
    from litterlab.viz.figures.paper import _curve_label

    res = Caches(world="seabed", progress=False).experiment("scene1_sensor_sets")
    fig = ll.figures.REGISTRY["active_comparison"].draw(progress=False, world="seabed")
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    plt.close(fig)
    want = [
        f"{lab} (false finds {count_text(count_quartiles([e.false_finds for e in eps]))})"
        for lab, eps in res.episodes.items()
    ]
    assert labels[: len(want)] == want
    model = dataclasses.replace(res, experiment=dataclasses.replace(res.experiment, measurement="model"))
    assert [_curve_label(model, lab) for lab in res.episodes] == list(res.episodes)


def test_the_time_view_shows_what_the_distance_view_shows():
    """Both views end where the slowest curve's upper quartile has found everything, or at the
    longest episode where one never does: the camera alone never finishes on the seabed's 3 m grid
    under looks, so the time view runs to the longest episode's end, not to the sonar's last find."""
    from litterlab.experiments.caches import Caches

    res = Caches(world="seabed", progress=False).experiment("scene1_sensor_sets_look")
    eps = [e for v in res.episodes.values() for e in v]
    assert not np.isfinite([e.time_all_found for e in res.episodes["camera"]]).any()
    fig = ll.figures.REGISTRY["active_comparison_look"].draw(progress=False, world="seabed")
    try:
        assert fig.axes[2].get_xlim()[1] == pytest.approx(max(e.time for e in eps))
        assert fig.axes[1].get_xlim()[1] == pytest.approx(max(e.distance for e in eps))
    finally:
        plt.close(fig)
    fig = ll.figures.REGISTRY["active_vs_lawnmower"].draw(progress=False)  # every curve finishes
    try:
        t_all = [
            e.time_all_found
            for v in Caches(progress=False).experiment("scene1_active_vs_lawnmower").episodes.values()
            for e in v
        ]
        assert np.isfinite(t_all).all()
        assert fig.axes[2].get_xlim()[1] <= 1.1 * max(t_all) + 1e-9
    finally:
        plt.close(fig)


def test_pdfs_embed_truetype_fonts(tmp_path):
    ll.figures.make_figures(["cam_heatmap"], out=tmp_path, progress=False)
    pdf = (tmp_path / "cam_heatmap.pdf").read_bytes()
    assert b"/FontFile2" in pdf  # TrueType (Type 42) embedded
    assert b"/Type3" not in pdf


def test_the_fusion_note_says_in_words_which_curve_never_finishes():
    from litterlab.viz.figures.paper import _fusion_note

    def st(fused, sonar, camera):
        return {lab: {"median": m} for lab, m in (("fused", fused), ("sonar", sonar), ("camera", camera))}

    inf = float("inf")
    assert _fusion_note(st(10.0, inf, inf)).endswith("here: neither sensor alone finds all")
    assert _fusion_note(st(inf, inf, inf)).endswith("here: no median finds all")
    one = _fusion_note(st(10.0, 20.0, inf))
    assert "speed-up over sonar 0.50x" in _fusion_note(st(20.0, 10.0, inf))  # fused slower: below 1
    assert "speed-up over sonar 2.00x" in one
    assert "camera alone never finds all" in one


def test_each_world_runs_scene_1_again_under_its_twin_rule_and_draws_it_there_only():
    from litterlab.detect.rules import RULES
    from litterlab.experiments.our_runs import EXPERIMENTS, RULE_TWINS, twin_name, twin_of
    from litterlab.experiments.paper_numbers import _rule_words

    for name in ll.worlds.names():
        w = ll.worlds.get(name)
        assert w.twin_rule in RULES, name
        assert w.twin_rule != w.rule, name
        for base in RULE_TWINS:
            exp = EXPERIMENTS[name][twin_name(base, w.twin_rule)]
            assert (exp.rule, exp.world, twin_of(exp.name)) == (w.twin_rule, name, base)
    for rule in RULES:
        drawn_in = {n for n in ll.worlds.names() if ll.worlds.get(n).twin_rule == rule}
        for fig in (f"active_vs_lawnmower_{rule}", f"active_comparison_{rule}", f"sonar_heatmap_{rule}"):
            if drawn_in:
                assert set(ll.figures.REGISTRY[fig].worlds) == drawn_in
            else:
                assert fig not in ll.figures.REGISTRY  # no figure drawn in no world
    taus = {"camera": {"threshold": 0.65}, "sonar": {"threshold": 0.9}}
    assert _rule_words("validated", taus) == (
        "validated rule (camera >= 0.65, sonar >= 0.90)",
        "the validated threshold",
    )
    assert _rule_words("litter", taus) == ("litter rule (>= 0.8)", "the litter rule at 0.8")


def test_each_world_runs_scene_1_again_counting_looks_and_draws_it():
    """The look twins: the same scene, curves and settings as the paper's experiment, every
    episode under ``evidence="look"``, drawn in both worlds; the paper's experiments keep their
    count (and so their cache keys: the field enters a job's key only where set)."""
    from litterlab.experiments.our_runs import EVIDENCE_EXPERIMENTS, EXPERIMENTS, twin_name, twin_of
    from litterlab.experiments.runner import job_key

    for name in ll.worlds.names():
        for evidence, twins in EVIDENCE_EXPERIMENTS.items():
            for base, seeds in twins.items():
                exp, own = EXPERIMENTS[name][twin_name(base, evidence)], EXPERIMENTS[name][base]
                assert (exp.evidence, exp.world, exp.rule, twin_of(exp.name), exp.seeds) == (
                    evidence,
                    name,
                    own.rule,
                    base,
                    seeds,
                )
                assert exp.runs == own.runs
                jobs, paper = exp.jobs(), {job_key(j) for *_, j in own.jobs()}
                assert {j.evidence for *_, j in jobs} == {evidence}
                assert {job_key(j) for *_, j in jobs}.isdisjoint(paper)
                assert {j.evidence for *_, j in own.jobs()} == {"frame"}
                # the same jobs but for the count
                assert {job_key(dataclasses.replace(j, evidence="frame")) for *_, j in jobs} <= paper
    for fig in ("active_vs_lawnmower_look", "active_comparison_look"):
        assert set(ll.figures.REGISTRY[fig].worlds) == set(ll.worlds.names())


def test_each_worlds_figure_folder_holds_what_make_figures_draws_there_and_nothing_else():
    """No figure left behind by an earlier arrangement (a paper-world twin under a rule that world
    no longer runs, a figure since renamed) sits beside the current ones as if it were current."""
    for name in ll.worlds.names():
        folder = ll.worlds.get(name).figures
        drawn = {f"{n}.{ext}" for n, s in ll.figures.REGISTRY.items() if name in s.worlds for ext in ("png", "pdf")}
        extra = {"results.md"} if name == ll.worlds.DEFAULT_WORLD else set()
        have = {p.name for p in folder.iterdir() if p.is_file()}
        assert have - drawn - extra == set(), f"{folder}: not drawn by `litterlab figures --world {name}`"
        assert drawn - have == set(), f"{folder}: missing; `litterlab figures --world {name}` draws them"


def test_caches_take_keywords_and_a_real_recompute_flag():
    """``Caches("seabed")`` would read as ``recompute="seabed"`` and rerun (and rewrite) every
    cache it draws: it is refused, as is any recompute that is not a bool."""
    from litterlab.experiments import Caches

    with pytest.raises(TypeError):
        Caches("seabed")
    with pytest.raises(TypeError, match="recompute must be True or False"):
        Caches(recompute="seabed")
    assert Caches(world="seabed").recompute is False


def test_planner_curves_name_a_planner_whose_curve_lies_under_another():
    """``planner_found_curves``: where two planners' medians coincide (in the shipped preset,
    ``active-gain`` over ``active``), the one drawn on top says which it hides."""
    fig = ll.figures.REGISTRY["planner_found_curves"].draw(progress=False)
    try:
        labels = [t.get_text() for t in fig.axes[-1].get_legend().get_texts()]
        lines = {ln.get_label(): ln.get_ydata() for ln in fig.axes[-1].lines}
        for label in labels:
            if " (same as " in label:
                _, other = label.split(" (same as ")
                assert np.array_equal(lines[label], lines[other.rstrip(")")])
        assert "active-gain (same as active)" in labels
    finally:
        plt.close(fig)


def test_an_unknown_figure_name_lists_the_registered_ones():
    with pytest.raises(KeyError, match=r"unknown figure 'trajectory'; registered: .*trajectories"):
        ll.figures.REGISTRY["trajectory"]
    assert ll.figures.REGISTRY.get("trajectory") is None
    assert "trajectories" in ll.figures.REGISTRY
    with pytest.raises(ValueError, match=r"unknown figure\(s\) nope, foo \(litterlab figures --list names them all\)"):
        ll.figures.make_figures(["nope", "cam_heatmap", "foo"])
    with pytest.raises(ValueError, match="unknown figure 'nope'; registered: active_vs_lawnmower, "):
        ll.figures.show("nope")
