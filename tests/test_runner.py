"""The one experiment runner: job keys that see every setting, resumable stores, local and Dask
execution giving the same results."""

import dataclasses
import json

import numpy as np
import pytest

import litterlab as ll
from litterlab.experiments.claims import SweepJob
from litterlab.experiments.episodes import EpisodeJob
from litterlab.experiments.runner import WHEN_SET, JsonLines, job_key, run_jobs
from litterlab.experiments.sweep import Job

#: For each keyed field of a job, another value it could take.
EPISODE_CHANGES = {
    "scene": lambda j: ll.Scene.paper("scene2").to_dict().__repr__(),
    "planner": lambda j: "lawnmower",
    "planner_kw": lambda j: (("spacing", 3.0),),
    "sensors": lambda j: ("sonar",),
    "measurement": lambda j: "pipeline",
    "rule": lambda j: "litter",
    "world": lambda j: "seabed",
    "seed": lambda j: 1,
    "max_distance": lambda j: 60.0,
    "temperatures": lambda j: (("sonar", 1.0),),
    "keep_path": lambda j: True,
    "planner_settings": lambda j: '{"alpha": 6.0}',
    "tables": lambda j: "another table digest",
    "weights": lambda j: "another weights digest",
    "rates": lambda j: (("sonar", 5.0),),
    "evidence": lambda j: "look",
    "version": lambda j: "0.0.0",
}


def test_every_setting_of_an_episode_job_is_in_its_key():
    job = EpisodeJob.make(ll.Scene.paper("scene1"), "active")
    keyed = {f.name for f in dataclasses.fields(job) if f.metadata.get("key", True)}
    assert keyed == set(EPISODE_CHANGES), "a new job field needs a line in EPISODE_CHANGES"
    for name, other in EPISODE_CHANGES.items():
        changed = dataclasses.replace(job, **{name: other(job)})
        assert job_key(changed) != job_key(job), name
    assert job_key(dataclasses.replace(job)) == job_key(job)


def test_an_episode_jobs_digests_follow_its_inputs():
    scene = ll.Scene.paper("scene1")
    base = EpisodeJob.make(scene, "active")
    # the tables: explicit ones, or the shipped ones at another temperature
    analytic = {n: ll.SensorModel.analytic(n) for n in ("camera", "sonar")}
    assert EpisodeJob.make(scene, "active", analytic).tables != base.tables
    hot = ll.worlds.get("paper").temperature["camera"] + 1.0  # a T other than the world's
    assert EpisodeJob.make(scene, "active", temperatures=(("camera", hot),)).tables != base.tables
    # the planner's defaults, through its describe()
    assert EpisodeJob.make(scene, "active", planner_kw=(("alpha", 6.0),)).planner_settings != base.planner_settings
    # the detector weights, in pipeline mode only, and the world's own
    assert base.weights == ""
    piped = EpisodeJob.make(scene, "active", measurement="pipeline")
    assert piped.weights != ""
    assert EpisodeJob.make(scene, "active", measurement="pipeline", world="seabed").weights != piped.weights
    # and the T the detectors run at: the job's, else the world's (the same tables can come from two Ts)
    hot_piped = EpisodeJob.make(scene, "active", measurement="pipeline", temperatures=(("camera", hot),))
    assert hot_piped.weights != piped.weights
    own = ll.worlds.get("paper").temperature["camera"]
    assert (
        EpisodeJob.make(scene, "active", measurement="pipeline", temperatures=(("camera", own),)).weights
        == piped.weights
    )
    # the world's tables
    assert EpisodeJob.make(scene, "active", world="seabed").tables != base.tables


def test_a_what_if_detectors_digest_is_its_files_content(tmp_path):
    """``weight_files`` is left out of the key and covered by ``weights``: the world's own
    weights copied elsewhere digest as the world's, another network does not, and a job
    without what-ifs keys as it always has (the shipped caches stay valid)."""
    from litterlab._util.paths import weights_path

    scene = ll.Scene.paper("scene1")
    piped = EpisodeJob.make(scene, "active", measurement="pipeline")
    copy = tmp_path / "copy.pt"
    copy.write_bytes(weights_path("sonar", "paper").read_bytes())
    same = EpisodeJob.make(scene, "active", measurement="pipeline", weight_files={"sonar": copy})
    assert same.weight_files == (("sonar", str(copy)),)
    assert same.weights == piped.weights
    assert job_key(same) == job_key(piped)
    other = tmp_path / "other.pt"
    other.write_bytes(weights_path("camera", "paper").read_bytes())  # another network's bytes
    assert EpisodeJob.make(scene, "active", measurement="pipeline", weight_files={"sonar": other}).weights != (
        piped.weights
    )
    with pytest.raises(ValueError, match="weights runs in pipeline mode only"):
        EpisodeJob.make(scene, "active", weight_files={"sonar": copy})
    with pytest.raises(ValueError, match="weights names sonar, which the episode does not use"):
        EpisodeJob.make(scene, "active", measurement="pipeline", sensors=("camera",), weight_files={"sonar": copy})


@dataclasses.dataclass(frozen=True)
class _Before:
    a: int


@dataclasses.dataclass(frozen=True)
class _After:
    a: int
    b: float = dataclasses.field(default=0.0, metadata={"key": WHEN_SET})


def test_a_setting_added_later_keys_only_where_set():
    """A field added after results were cached enters the key only where it is set: a job at its
    default keys as the job before the field existed, so the cache stays valid."""
    assert job_key(_After(1)) == job_key(_Before(1))
    assert job_key(_After(1, 2.0)) != job_key(_After(1))


def test_an_episode_jobs_rates_are_checked_and_the_paper_rate_is_no_change():
    scene = ll.Scene.paper("scene1")
    base = EpisodeJob.make(scene, "lawnmower")
    at_paper = EpisodeJob.make(scene, "lawnmower", rates={"sonar": 20.0, "camera": 15})
    assert at_paper.rates == ()
    assert job_key(at_paper) == job_key(base)
    slow = EpisodeJob.make(scene, "lawnmower", rates={"sonar": 5})
    assert slow.rates == (("sonar", 5.0),)
    assert job_key(slow) != job_key(base)
    with pytest.raises(ValueError, match="must divide the 60 Hz clock"):
        EpisodeJob.make(scene, "lawnmower", rates={"sonar": 7})
    with pytest.raises(ValueError, match="rates names sonar, not a sensor of this episode"):
        EpisodeJob.make(scene, "lawnmower", sensors=("camera",), rates={"sonar": 5})


def test_every_setting_of_a_sweep_job_is_in_its_key():
    job = Job("scene1")
    for f in dataclasses.fields(job):
        value = getattr(job, f.name)
        other = 3.0 if value is None else value + ("x" if isinstance(value, str) else 1)
        assert dataclasses.replace(job, **{f.name: other}).id != job.id, f.name


def test_every_setting_of_a_claims_sweep_job_is_in_its_key():
    job = SweepJob("seabed", 0.02, "sonar")
    assert job_key(dataclasses.replace(job, world="paper")) != job_key(job)
    assert job_key(dataclasses.replace(job, density=0.04)) != job_key(job)
    assert job_key(dataclasses.replace(job, sensor="camera")) != job_key(job)


def _square(x):
    return {"x": x.x, "sq": x.x**2}


@dataclasses.dataclass(frozen=True)
class _Item:
    x: int


def test_run_jobs_resumes_from_its_store_and_keeps_the_jobs_order(tmp_path):
    store = JsonLines(tmp_path / "log.jsonl")
    items = [_Item(k) for k in (3, 1, 2, 1)]  # a repeated job runs once
    assert run_jobs(items, _square, store=store, progress=False) == [_square(i) for i in items]
    assert len(store.done()) == 3
    calls = []

    def counted(item):
        calls.append(item.x)
        return _square(item)

    more = [*items, _Item(5)]
    assert run_jobs(more, counted, store=store, progress=False) == [_square(i) for i in more]
    assert calls == [5]  # only the new job ran


def test_run_jobs_in_a_pool_equals_in_process():
    items = [_Item(k) for k in range(6)]
    assert run_jobs(items, _square, workers=2, progress=False) == run_jobs(items, _square, progress=False)


def test_jobs_need_to_be_dataclasses():
    with pytest.raises(TypeError, match="dataclass"):
        job_key({"not": "a job"})


@pytest.mark.slow
def test_a_dask_local_cluster_gives_the_pools_episodes():
    scene = ll.Scene.paper("scene1")
    jobs = [EpisodeJob.make(scene, "active", seed=s, max_distance=20.0, keep_path=True) for s in (0, 1)]
    from litterlab.experiments.episodes import episode_record

    pool = run_jobs(jobs, episode_record, workers=2, progress=False)
    dask = run_jobs(jobs, episode_record, workers=2, dask="local", progress=False)
    for a, b in zip(pool, dask, strict=True):
        assert np.array_equal(np.array(a["found_at"], float), np.array(b["found_at"], float), equal_nan=True)
        assert a["distance"] == b["distance"]
        assert a["path"] == b["path"]


@pytest.mark.slow
def test_a_dask_local_cluster_starts_beside_another_on_the_dashboards_port():
    """Dask's default dashboard port taken (another cluster, a notebook's): ours still starts
    (``dashboard_address=None`` would still bind 8787, dask/distributed#8136)."""
    import socket

    pytest.importorskip("distributed")
    with socket.socket() as taken:
        try:
            taken.bind(("127.0.0.1", 8787))
        except OSError:
            pass  # already taken by something else: the same condition
        else:
            taken.listen()
        items = [_Item(k) for k in range(3)]
        assert run_jobs(items, _square, workers=1, dask="local", progress=False) == [_square(i) for i in items]


def test_an_episode_job_carries_its_point_floor(tmp_path, small_dict, monkeypatch):
    """A scene on a bathymetry file runs as a job wherever the job goes (another folder, a Dask
    worker), and another file of the same name is another job: its points are in the key."""
    from litterlab.experiments.runner import job_key

    def scene_on(wave):
        x, y = np.meshgrid(np.arange(0.0, 45.0), np.arange(-5.0, 30.0))
        z = -21 + 0.3 * np.sin(x / wave)
        np.savetxt(tmp_path / "bathy.xyz", np.c_[x.ravel(), y.ravel(), z.ravel()])
        (tmp_path / "s.json").write_text(json.dumps({**small_dict, "seafloor": {"points": "bathy.xyz"}}))
        return ll.Scene.from_json(tmp_path / "s.json")

    scene = scene_on(5.0)
    job = EpisodeJob.make(scene, "lawnmower", max_distance=4.0)
    assert job_key(EpisodeJob.make(scene_on(7.0), "lawnmower", max_distance=4.0)) != job_key(job)
    monkeypatch.chdir(tmp_path.parent)
    (tmp_path / "bathy.xyz").unlink()
    live = ll.run_episode(scene, ll.Lawnmower(), seed=0, max_distance=4.0)
    assert job.run().path.tolist() == live.path.tolist()


def test_an_episode_job_without_a_rule_takes_its_worlds_own():
    """``EpisodeJob.make`` with no rule (or None) keys and runs under the world's rule, as
    ``run_episode`` does: the same key as the rule named, so no shipped cache moves."""
    scene = ll.Scene.paper("scene1")
    for world in ll.worlds.names():
        own = ll.worlds.get(world).rule
        made = EpisodeJob.make(scene, "lawnmower", world=world)
        assert made.rule == own
        assert job_key(made) == job_key(EpisodeJob.make(scene, "lawnmower", world=world, rule=own))
        assert EpisodeJob.make(scene, "lawnmower", world=world, rule=None).rule == own
    assert EpisodeJob.make(scene, "lawnmower", world="seabed", rule="paper").rule == "paper"


def test_compare_reads_names_counts_and_specs_as_the_cli_does():
    """``compare("scene1", "lawnmower,active-paper", seeds=2, sensors="camera,sonar")`` runs the
    episodes of the listed forms (a string was once taken letter by letter); bad input is one
    ``ValueError`` before any episode."""
    from litterlab.experiments import compare

    kw = {"progress": False, "max_distance": 8.0}
    short = compare("scene1", "lawnmower,active-paper", seeds=2, sensors="camera,sonar", **kw)
    listed = compare([ll.Scene.paper("scene1")], ["lawnmower", "active-paper"], seeds=range(2), **kw)
    assert [(r.strategy, r.seed, r.n_found, r.distance) for r in short] == [
        (r.strategy, r.seed, r.n_found, r.distance) for r in listed
    ]
    assert len(compare("random:2", "lawnmower", seeds=1, **kw)) == 2
    for bad, said in (
        ({"scenes": "scene3"}, "scene must be scene1, scene2"),
        ({"scenes": [3]}, "scene must be a Scene"),
        ({"scenes": "scene1", "seeds": 0}, r"seeds must be in \[1, 10000\]"),
        ({"scenes": "scene1", "sensors": "lidar"}, "sensors must be"),
    ):
        with pytest.raises(ValueError, match=said):
            compare(**bad, **kw)


def test_compare_rows_carry_the_episodes_false_finds_and_the_summary_their_quartiles():
    """A row's ``false_finds`` is its episode's; ``summarise`` gives their median and IQR as the
    results tables count them (:func:`~litterlab.experiments.stats.count_quartiles`), None where
    no episode counted any."""
    from litterlab.experiments import compare, summarise
    from litterlab.experiments.comparison import Row
    from litterlab.experiments.stats import count_quartiles

    (row,) = compare("scene1", "active-paper", seeds=[3], progress=False, max_distance=8.0)
    res = ll.run_episode(ll.Scene.paper("scene1"), ll.make_planner("active-paper"), seed=3, max_distance=8.0)
    assert row.false_finds == res.false_finds is not None
    rows = [Row("s", "p", k, 10.0, 11, 11, 10.0, "all_found", 0.1, ff) for k, ff in enumerate((0, 4, 1, 2, 9))]
    s = summarise([*rows, Row("t", "p", 0, 10.0, 11, 11, 10.0, "all_found", 0.1)])[0]
    assert s["false_finds"] == dict(zip(("q1", "median", "q3"), count_quartiles([0, 4, 1, 2, 9]), strict=True))
    assert s["false_finds"]["median"] == 2.0
    assert summarise([Row("t", "p", 0, 10.0, 11, 11, 10.0, "all_found", 0.1)])[0]["false_finds"] is None
