"""litterlab benchmarks: measured side by side in one run, written to benchmarks/results.json.

    make bench        # or: .venv/bin/python benchmarks/run.py

Each entry has the measured value, its target and whether it meets it. Times are medians of
repeats on this machine; ratios compare two implementations measured in the same run.
"""

from __future__ import annotations

import json
import math
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from _readme import write_table

import litterlab as ll
from litterlab.mapping import LatticeView
from litterlab.planning import candidate_fov, clear_fov_cache, waypoint_grid
from litterlab.world import make_sensor

OUT = Path(__file__).with_name("results.json")


def timeit(fn, repeat: int = 7, number: int = 1) -> float:
    """Median seconds per call."""
    fn()  # warm
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t) / number)
    return statistics.median(times)


def bench_update(vmap: ll.VoxelMap) -> dict:
    """Eq. (1) as litterlab applies it (log-odds add + clamp) vs the raw numpy bound l[idx] += d."""
    rng = np.random.default_rng(0)
    idx = np.sort(rng.choice(vmap.size, 25_000, replace=False))  # a typical sonar sample
    step = rng.normal(0, 1, idx.size).astype(np.float32)
    raw = vmap.logodds.copy()

    def ours():
        vmap.add_logodds(idx, step)

    def bound():
        raw[idx] += step

    t_ours, t_raw = timeit(ours, number=50), timeit(bound, number=50)
    out = {"update_ms": t_ours * 1e3, "raw_bound_ms": t_raw * 1e3, "update_vs_raw_bound": t_ours / t_raw}
    try:
        import pyoctomap
    except ImportError:
        return out
    # The same voxels and log-odds steps through the OctoMap library: updateNode per voxel (its
    # only way to apply a different value to each voxel; updateNodes applies one value to all).
    tree = pyoctomap.OcTree(vmap.res)
    pts = vmap.centers[idx].tolist()
    steps = step.astype(float).tolist()

    def octomap():
        for pt, d in zip(pts, steps, strict=True):
            tree.updateNode(pt, d, True)

    t_oct = timeit(octomap, repeat=3)
    out.update(octomap_update_ms=t_oct * 1e3, update_speedup_vs_octomap=t_oct / t_ours)
    return out


def bench_planner(scene: ll.Scene) -> dict:
    vmap = ll.VoxelMap.from_scene(scene)
    sensors = {n: make_sensor(n) for n in ("camera", "sonar")}
    models = {n: ll.SensorModel.load(n) for n in sensors}
    out = {}
    for spacing in (6.0, 3.0):
        p = ll.ActivePlanner(spacing=spacing)
        clear_fov_cache()
        t0 = time.perf_counter()
        p.reset(scene, vmap, sensors, models)
        t_pre = time.perf_counter() - t0
        vmap.logodds[:] = np.random.default_rng(1).normal(0, 2, vmap.size)
        t_step = timeit(lambda p=p: p.scores(vmap), number=20)
        tag = f"{spacing:g}m"
        out[f"planner_candidates_{tag}"] = len(p.candidates)
        out[f"planner_precompute_s_{tag}"] = t_pre
        out[f"planner_step_ms_{tag}"] = t_step * 1e3
        out[f"planner_speedup_vs_recompute_{tag}"] = (t_pre + t_step) / t_step
    # non-myopic decisions (issue: under 50 ms on the 6 m grid): beam search over 2 and 3 waypoints
    pose = ll.Pose(20.0, 12.0, scene.depth, 0.3)
    for horizon in (2, 3):
        p = ll.ActivePlanner(spacing=6.0, horizon=horizon)
        p.reset(scene, vmap, sensors, models)
        out[f"planner_decision_ms_6m_horizon{horizon}"] = (
            timeit(lambda p=p: (setattr(p, "_first_best", None), p.next_waypoint(vmap, pose)), number=10) * 1e3
        )
    # the naive step: the fields of view recomputed every step, as one would without the cache
    cands = waypoint_grid(scene, 3.0, 8)
    clear_fov_cache()
    t = time.perf_counter()
    candidate_fov(vmap, cands, scene.depth, sensors, models, "paper")
    out["naive_step_recompute_s_3m"] = time.perf_counter() - t
    return out


def bench_fov(scene: ll.Scene) -> dict:
    vmap = ll.VoxelMap.from_scene(scene)
    view = LatticeView(vmap)
    pose = ll.Pose(20.0, 12.0, -18.0, 0.3)
    out = {}
    tables = _survey_tables()  # the sonar at T = 1: the shipped one informs no voxel, so its query is empty
    for name in ("sonar", "camera"):
        s, m = make_sensor(name), tables[name]
        reach = m.reach(0.0)
        t_lat = timeit(lambda s=s, m=m, reach=reach: view.query(s, pose, reach, m), number=50)
        t_pts = timeit(lambda s=s, c=vmap.centers: s.in_view(pose, c), number=10)
        out[f"fov_query_ms_{name}"] = t_lat * 1e3
        out[f"fov_points_api_ms_{name}"] = t_pts * 1e3
    return out


def bench_episode(scene: ll.Scene) -> dict:
    times = [ll.run_episode(scene, ll.ActivePlanner(), seed=k, keep_map=False).wall_time_s for k in range(3)]
    lawn = [ll.run_episode(scene, ll.Lawnmower(), seed=k, keep_map=False).wall_time_s for k in range(2)]
    return {"episode_model_s": statistics.median(times), "episode_model_lawnmower_s": statistics.median(lawn)}


def bench_sim(scene: ll.Scene) -> dict:
    """Milliseconds per rendered frame at the default resolutions (camera 160x120, sonar 200x96)."""
    import litterlab.sim as sim

    poses = [ll.Pose(20.0, 4.0, -18.0, 0.0), ll.Pose(27.5, 5.0, -18.0, 0.3), ll.Pose(8.0, 16.0, -18.0, 0.6)]
    sim.render_camera(scene, poses[0])  # builds and caches the ray-casting scene
    cam = statistics.median(timeit(lambda p=p: sim.render_camera(scene, p), number=10) for p in poses)
    son = statistics.median(timeit(lambda p=p: sim.render_sonar(scene, p), number=10) for p in poses)
    return {"camera_frame_ms": cam * 1e3, "sonar_frame_ms": son * 1e3}


def bench_pipeline(scene: ll.Scene) -> dict:
    """Milliseconds per sensor sample of the pipeline loop, split by stage (a short lawnmower run),
    with both sensors at work: the sonar's network and tables at T = 1 (:func:`_survey_tables`;
    the shipped T = 8 sonar informs nothing, so its samples would be skipped unrendered)."""
    import litterlab.sim as sim
    from litterlab.detect import load_detector

    detectors = {"camera": load_detector("camera"), "sonar": load_detector("sonar", temperature=1.0)}
    # A detector's first frame exports its network to ONNX and opens its session (once a process;
    # the exporter's import included): timed apart, so that the rows below are the per-sample
    # cost of a long episode.
    t = time.perf_counter()
    for det in detectors.values():
        channels = (det.model.in_channels,) if det.model.in_channels > 1 else ()
        det(np.zeros((*det.image_shape, *channels), dtype=np.uint8))
    export_s = time.perf_counter() - t
    r = ll.run_episode(
        scene,
        ll.Lawnmower(),
        measurement="pipeline",
        seed=0,
        max_distance=8.0,
        keep_map=False,
        models=_survey_tables(),
        detectors=detectors,
    )
    n = sum(r.n_samples.values())
    out = {f"pipeline_frame_ms_{k}": v / n * 1e3 for k, v in r.timing.items()}
    out["pipeline_frame_ms"] = sum(r.timing.values()) / n * 1e3
    out["pipeline_detector_export_s"] = export_s
    # the floor under the segment stage: the network alone, per frame (ONNX Runtime, one thread)
    frames = {"camera": sim.render_camera(scene, ll.Pose(20.0, 4.0, scene.depth, 0.0)).image,
              "sonar": sim.render_sonar(scene, ll.Pose(20.0, 4.0, scene.depth, 0.0)).image}  # fmt: skip
    for name, det in detectors.items():
        out[f"pipeline_network_ms_{name}"] = timeit(lambda d=det, f=frames[name]: d.logits(f), number=10) * 1e3
    return out


#: Survey scale (issue 15): the paper's area times these factors (side x1, x2, x4, x8).
SURVEY_AREAS = (1, 4, 16, 64)


def _survey_tables() -> dict[str, ll.SensorModel]:
    """The tables the survey rows search with: the camera's shipped ones and the sonar's at
    T = 1, where it passes 0.8 (the shipped T = 8 sonar informs no voxel, so it would leave its
    view queries and updates out of the measurement)."""
    from litterlab.mapping.calibrate import tables_at

    return {"camera": ll.SensorModel.load("camera"), "sonar": tables_at("sonar", 1.0)}


def survey_search(area: int, distance: float) -> dict:
    """One model-mode active search of ``distance`` m on an empty floor of ``area`` x the paper's
    area: wall time split into the planner's precompute (fields of view), its decisions and
    everything per sensor sample; then the same search again under ``tracemalloc`` for the peak
    memory per voxel (map and planner state). Two runs, because tracing every allocation slows
    the search itself."""
    import tracemalloc

    side = math.isqrt(area)
    scene = ll.Scene.random(seed=7, bounds=((5.0, 5.0 + 33.0 * side), (0.0, 24.0 * side)), n_clusters=0)
    models = _survey_tables()
    spent = {"reset": 0.0, "decide": 0.0}

    def timed(kind, fn):
        def call(*a, **k):
            t = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                spent[kind] += time.perf_counter() - t

        return call

    def search(planner):
        clear_fov_cache()
        t = time.perf_counter()
        res = ll.run_episode(scene, planner, seed=0, keep_map=True, max_distance=distance, models=models)
        wall = time.perf_counter() - t
        clear_fov_cache()
        return res, wall

    planner = ll.ActivePlanner()
    planner.reset = timed("reset", planner.reset)  # type: ignore[method-assign]
    planner.next_waypoint = timed("decide", planner.next_waypoint)  # type: ignore[method-assign]
    res, wall = search(planner)
    tracemalloc.start()
    traced, _ = search(ll.ActivePlanner())
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert np.array_equal(traced.waypoints, res.waypoints)  # the same search
    samples = sum(res.n_samples.values())
    tag = f"survey_x{area}"
    return {
        f"{tag}_voxels": res.final_map.size,
        f"{tag}_search_{distance:g}m_s": wall,
        f"{tag}_s_per_m": wall / res.distance,
        f"{tag}_precompute_s": spent["reset"],
        f"{tag}_decision_ms": spent["decide"] / max(len(res.waypoints), 1) * 1e3,
        f"{tag}_sample_ms": (wall - spent["reset"] - spent["decide"]) / max(samples, 1) * 1e3,
        f"{tag}_peak_mb": peak / 2**20,
        f"{tag}_bytes_per_voxel": peak / res.final_map.size,
    }


def bench_survey() -> dict:
    """The survey-scale rows: a 60 m empty-floor search at x1, x4 and x16, 300 m at x64; the
    x16 / x1 time per metre; a sonar sample's view query against its eq. (1) update."""
    out: dict = {}
    for area in SURVEY_AREAS:
        out.update(survey_search(area, 300.0 if area == 64 else 60.0))
    out["survey_x16_vs_x1_s_per_m"] = out["survey_x16_s_per_m"] / out["survey_x1_s_per_m"]
    # one sonar sample at the sonar's informative reach: the view query against the update of its voxels
    scene = ll.Scene.paper("scene1")
    vmap = ll.VoxelMap.from_scene(scene)
    view, sonar, model = LatticeView(vmap), make_sensor("sonar"), _survey_tables()["sonar"]
    pose, reach = ll.Pose(20.0, 12.0, scene.depth, 0.3), model.reach(0.0)
    idx, bins = view.query(sonar, pose, reach, model)
    step = model.log_ratio[bins]
    t_query = timeit(lambda: view.query(sonar, pose, reach, model), number=50)
    t_ref = timeit(lambda: view.query_reference(sonar, pose, reach, model), number=50)
    t_update = timeit(lambda: vmap.add_logodds(idx, step), number=50)
    out.update(
        view_query_ms_sonar=t_query * 1e3,
        view_query_numpy_ms_sonar=t_ref * 1e3,
        view_update_ms_sonar=t_update * 1e3,
        view_voxels_sonar=idx.size,
        view_query_vs_update_sonar=t_query / t_update,
    )
    return out


def bench_kernel_load() -> dict:
    """A fresh process's first view query: importing numba and loading the compiled query from
    its on-disk cache (compiling it, about a second more, when there is none yet). The other
    rows are measured after this one-time cost (:func:`main` warms the query first)."""
    code = (
        "import time; t = time.perf_counter(); import litterlab as ll; from litterlab.mapping import LatticeView; "
        "s = ll.Scene.paper('scene1'); v = LatticeView(ll.VoxelMap.from_scene(s)); t1 = time.perf_counter(); "
        "v.query(ll.Sonar.paper(), ll.Pose(20.0, 12.0, s.depth)); print(time.perf_counter() - t1)"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return {"view_kernel_first_call_s": float(run.stdout.split()[-1])}


def _warm_kernels(scene: ll.Scene) -> None:
    """Load the compiled paths once (the view query and its runs, the model-mode draw, the
    precompute's union of runs), so that no timed row pays numba's one-time cost."""
    from litterlab.planning._kernels import union_of_runs

    vmap = ll.VoxelMap.from_scene(scene)
    model = _survey_tables()["sonar"]
    view, pose = LatticeView(vmap), ll.Pose(20.0, 12.0, scene.depth)
    idx, bins = view.query(make_sensor("sonar"), pose, None, model)
    assert bins is not None  # a query with tables gives bins
    vmap.add_drawn(idx[:10], bins[:10], np.zeros(10, dtype=np.float32), model)
    runs = view.query_runs(make_sensor("sonar"), pose, None, model, model.informative(0.05))
    union_of_runs(*runs, *runs)


def bench_side_by_side(distance: float = 12.0) -> dict:
    """Issue 15: two ``litterlab episode --measurement pipeline`` processes side by side against
    one alone (scene 1, shipped tables, the first ``distance`` m of the active search; each
    process imports, renders and segments on its own). Torch runs on one thread per process, so
    on two cores the pair should take little longer than one."""
    exe = str(Path(sys.executable).with_name("litterlab"))

    def cmd(seed: int) -> list[str]:
        return [exe, "episode", "--scene", "scene1", "--measurement", "pipeline", "--max-distance", f"{distance:g}",
                "--seed", str(seed)]  # fmt: skip

    t = time.perf_counter()
    subprocess.run(cmd(0), capture_output=True, check=True)
    alone = time.perf_counter() - t
    t = time.perf_counter()
    pair = [subprocess.Popen(cmd(k), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for k in (0, 1)]
    codes = [p.wait() for p in pair]
    both = time.perf_counter() - t
    if any(codes):
        raise RuntimeError(f"a side-by-side pipeline episode failed: exit codes {codes}")
    return {"pipeline_cli_alone_s": alone, "pipeline_cli_pair_s": both, "pipeline_cli_pair_vs_alone": both / alone}


def bench_cli() -> dict:
    exe = str(Path(sys.executable).with_name("litterlab"))
    times = []
    for _ in range(5):
        t = time.perf_counter()
        subprocess.run([exe, "episode", "--help"], capture_output=True, check=True)
        times.append(time.perf_counter() - t)
    return {"cli_start_s": statistics.median(times)}


TARGETS = {  # name: (target, "<=" or ">=")
    "planner_step_ms_3m": (5.0, "<="),
    "planner_decision_ms_6m_horizon2": (50.0, "<="),
    "planner_decision_ms_6m_horizon3": (50.0, "<="),
    "episode_model_s": (2.0, "<="),
    "cli_start_s": (1.0, "<="),
    "update_vs_raw_bound": (2.0, "<="),
    "update_speedup_vs_octomap": (50.0, ">="),
    "camera_frame_ms": (10.0, "<="),
    "sonar_frame_ms": (20.0, "<="),
    # Issue 5 asked for 30 ms per sample (a pipeline episode on scene 1 under 90 s); issue 15
    # for 12 ms, split by stage.
    "pipeline_frame_ms": (12.0, "<="),
    # Issue 15, survey scale.
    "survey_x1_search_60m_s": (1.5, "<="),
    "survey_x16_vs_x1_s_per_m": (2.5, "<="),
    "survey_x16_bytes_per_voxel": (64.0, "<="),
    "survey_x64_search_300m_s": (60.0, "<="),
    "survey_x64_peak_mb": (1024.0, "<="),
    "view_query_vs_update_sonar": (3.0, "<="),
    "pipeline_cli_pair_vs_alone": (1.3, "<="),
}


#: What each targeted number measures, and its unit, for the README's table (``markdown_table``).
LABELS = {
    "planner_step_ms_3m": ("eq. (6) planner step, 3 m grid (864 candidates)", "ms"),
    "planner_decision_ms_6m_horizon2": ("non-myopic decision, 6 m grid, horizon 2", "ms"),
    "planner_decision_ms_6m_horizon3": ("non-myopic decision, 6 m grid, horizon 3", "ms"),
    "episode_model_s": ("one model-mode active episode, scene 1", "s"),
    "cli_start_s": ("`litterlab episode --help`", "s"),
    "update_vs_raw_bound": ("clamped eq. (1) update of 25 000 voxels / the raw `l[idx] += d`", "×"),
    "update_speedup_vs_octomap": ("the same update, speed-up over pyoctomap's `updateNode`", "×"),
    "camera_frame_ms": ("camera frame, rendered", "ms"),
    "sonar_frame_ms": ("sonar frame, rendered through the echo chain", "ms"),
    "pipeline_frame_ms": ("pipeline sensor sample, both sensors (render, segment, project, update)", "ms"),
    "survey_x1_search_60m_s": ("survey ×1 (the paper's area): 60 m of model-mode active search", "s"),
    "survey_x16_vs_x1_s_per_m": ("survey ×16 against ×1, time per metre", "×"),
    "survey_x16_bytes_per_voxel": ("survey ×16: peak traced memory per voxel", "bytes"),
    "survey_x64_search_300m_s": ("survey ×64 (264 × 192 m, 3.8 M voxels): 300 m", "s"),
    "survey_x64_peak_mb": ("survey ×64: peak traced memory", "MB"),
    "view_query_vs_update_sonar": ("sonar sample: view query / its eq. (1) update", "×"),
    "pipeline_cli_pair_vs_alone": ("two `litterlab episode --measurement pipeline` side by side / one alone", "×"),
}

TABLE_START = "<!-- bench-table: written by benchmarks/run.py from benchmarks/results.json -->"
TABLE_END = "<!-- /bench-table -->"


def markdown_table(report: dict) -> str:
    """The targeted numbers of one run, as the README's Markdown table (measure, value, target, met)."""
    lines = ["| measure | this run | target | met |", "| --- | --- | --- | --- |"]
    for k, (label, unit) in LABELS.items():
        e = report["results"][k]
        sign = "≤" if e["op"] == "<=" else "≥"
        gap = "" if unit == "×" else " "
        met = "yes" if e["meets"] else "**no**"
        lines.append(f"| {label} | {_three(e['value'])}{gap}{unit} | {sign} {e['target']:g}{gap}{unit} | {met} |")
    return "\n".join(lines)


def _three(v: float) -> str:
    """Three significant digits, trailing zeros kept (13.0, 0.900, 229)."""
    return f"{v:.{max(0, 2 - math.floor(math.log10(abs(v))))}f}" if v else "0"


def main() -> int:
    scene = ll.Scene.paper("scene1")
    results: dict = bench_kernel_load()
    _warm_kernels(scene)
    for part in (
        lambda: bench_update(ll.VoxelMap.from_scene(scene)),
        lambda: bench_planner(scene),
        lambda: bench_fov(scene),
        lambda: bench_episode(scene),
        lambda: bench_sim(scene),
        lambda: bench_pipeline(scene),
        bench_survey,
        bench_side_by_side,
        bench_cli,
    ):
        results.update(part())
    report = {
        "date": time.strftime("%Y-%m-%d"),
        "machine": {
            "python": platform.python_version(),
            "numpy": np.__version__,
            "processor": platform.processor() or platform.machine(),
            "cores": _cores(),
        },
        "results": {},
    }
    for k, v in results.items():
        entry = {"value": round(float(v), 4)}
        if k in TARGETS:
            target, op = TARGETS[k]
            entry.update(target=target, meets=bool(v <= target if op == "<=" else v >= target), op=op)
        report["results"][k] = entry
    OUT.write_text(json.dumps(report, indent=1) + "\n")
    write_table(TABLE_START, TABLE_END, markdown_table(report))
    width = max(map(len, report["results"]))
    for k, e in report["results"].items():
        tgt = f"target {e['op']} {e['target']:g}: {'ok' if e['meets'] else 'MISSED'}" if "target" in e else ""
        print(f"{k:<{width}}  {e['value']:>12.4g}  {tgt}")
    print(f"wrote {OUT}")
    return 0


def _cores() -> int:
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


if __name__ == "__main__":
    import argparse

    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args()
    sys.exit(main())
