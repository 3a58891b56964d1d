"""The figure registry: every paper figure by name, computed once, cached, drawn by one function.

``litterlab figures`` (and ``make figures``) writes ``figures/NAME.png`` and ``.pdf`` for each
registered figure. Experiments behind the figures are cached as JSON under ``data/results/``
(written atomically, with a key of everything they depend on), so redrawing takes seconds; a
cache that is missing, corrupt or computed under other settings is recomputed, with a note.

Experiments follow paper §IV with the paper's full measurement loop (pipeline mode: render,
segment, threshold at 0.8, project masks into z_i, update with the calibrated tables), each
episode capped at :data:`MAX_DISTANCE`; every experiment figure says how it was measured.
Recomputing all of them takes about an hour on 2 cores (``--workers 2``).
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import __version__
from . import _validate as v
from ._io import atomic_write, atomic_write_text
from ._parallel import map_unordered
from .episode import EpisodeResult, run_episode
from .paths import data_dir, figures_dir
from .planners import ActivePlanner, Lawnmower
from .scene import Scene
from .sensor_models import SensorModel

N_SEEDS = 10
#: Episodes of the figure experiments stop here (m): past the lawnmower's whole 123 m plan.
MAX_DISTANCE = 150.0
#: Processes for recomputing experiments (``litterlab figures --recompute --workers N``).
WORKERS = 1
#: Experiments (and detection evaluations) computed in this process, so ``--recompute`` runs each once.
_FRESH: set[str] = set()


@dataclass(frozen=True)
class Run:
    """One curve of an experiment: a planner and a sensor set."""

    label: str
    planner: str  # "active" or "lawnmower"
    sensors: tuple[str, ...] = ("camera", "sonar")
    spacing: float | None = None

    def make_planner(self):
        if self.planner == "lawnmower":
            return Lawnmower(spacing=self.spacing or 12.0)
        return ActivePlanner(spacing=self.spacing or 6.0)


@dataclass(frozen=True)
class Experiment:
    name: str
    scene: str
    runs: tuple[Run, ...]
    seeds: tuple[int, ...] = tuple(range(N_SEEDS))
    measurement: str = "pipeline"
    max_distance: float = MAX_DISTANCE


EXPERIMENTS = {
    e.name: e
    for e in (
        Experiment("scene1_active_vs_lawnmower", "scene1", (Run("active", "active"), Run("lawnmower", "lawnmower"))),
        Experiment(
            "scene1_sensor_sets",
            "scene1",
            (
                Run("fused", "active", ("camera", "sonar"), 3.0),
                Run("sonar", "active", ("sonar",), 3.0),
                Run("camera", "active", ("camera",), 3.0),
            ),
        ),
        Experiment("scene2_active_vs_lawnmower", "scene2", (Run("active", "active"), Run("lawnmower", "lawnmower"))),
    )
}


@dataclass
class Results:
    """Cached episodes of one experiment: ``episodes[label][k]`` for ``seeds[k]``."""

    experiment: Experiment
    episodes: dict[str, list[EpisodeResult]]
    tables: dict[str, str] = field(default_factory=dict)  # sensor -> table source


def _key(exp: Experiment) -> str:
    # The planners' full settings (defaults included) and the tables decide the results.
    planners = [r.make_planner().describe() for r in exp.runs]
    h = hashlib.sha1(repr((exp, planners, __version__)).encode())
    for name in ("camera", "sonar"):
        m = SensorModel.load(name)
        h.update(m.flat_tp.tobytes() + m.flat_fp.tobytes())
    return h.hexdigest()


def cache_path(name: str) -> Path:
    return data_dir() / "results" / f"{name}.json"


def partial_path(name: str) -> Path:
    """Episodes of an unfinished recompute, one JSON line each, so an interrupted run resumes."""
    return data_dir() / "results" / f"{name}.partial.jsonl"


def _episode_job(scene: str, run: Run, seed: int, measurement: str, max_distance: float, keep_path: bool) -> dict:
    res = run_episode(
        Scene.paper(scene),
        run.make_planner(),
        sensors=run.sensors,
        measurement=measurement,
        seed=seed,
        keep_map=False,
        max_distance=max_distance,
    )
    return res.to_record(path=keep_path)


def _experiment_job(args: tuple) -> dict:
    return _episode_job(*args)


def _read_partial(path: Path, key: str) -> dict[tuple[str, int], dict]:
    """Finished episodes recorded under ``key`` (a torn last line from a kill is skipped)."""
    done = {}
    if not path.is_file():
        return done
    for line in path.read_text().splitlines():
        try:
            d = json.loads(line)
        except json.JSONDecodeError:
            continue
        if d.get("key") == key:
            done[(d["label"], int(d["seed"]))] = d["record"]
    return done


def run_experiment(exp: Experiment, progress: bool = True, workers: int = 1, key: str | None = None) -> Results:
    """Run every curve of ``exp`` for every seed (paths kept for the first seed).

    With ``key``, each finished episode is appended to :func:`partial_path` and episodes already
    there under the same key are not run again: an interrupted recompute resumes where it
    stopped. ``workers > 1`` runs episodes in that many processes; each episode depends only on
    its seed, so the results are the same in any order.
    """
    jobs = [(run, seed) for run in exp.runs for seed in exp.seeds]
    log = partial_path(exp.name) if key else None
    done = _read_partial(log, key) if log else {}
    todo = [(r, s) for r, s in jobs if (r.label, s) not in done]
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(jobs), initial=len(jobs) - len(todo), desc=exp.name, unit="ep", file=sys.stderr)

    def finished(run: Run, seed: int, rec: dict) -> None:
        done[(run.label, seed)] = rec
        if log is not None:
            log.parent.mkdir(parents=True, exist_ok=True)
            with open(log, "a") as f:
                f.write(json.dumps({"key": key, "label": run.label, "seed": seed, "record": rec}) + "\n")
                f.flush()
        if bar is not None:
            bar.update(1)

    args = [(exp.scene, r, s, exp.measurement, exp.max_distance, s == exp.seeds[0]) for r, s in todo]
    for a, rec in map_unordered(_experiment_job, args, workers):
        finished(a[1], a[2], rec)
    if bar is not None:
        bar.close()
    episodes = {r.label: [EpisodeResult.from_record(done[(r.label, s)]) for s in exp.seeds] for r in exp.runs}
    return Results(exp, episodes, {n: SensorModel.load(n).source for n in ("camera", "sonar")})


def load_results(name: str, recompute: bool = False, progress: bool = True, workers: int | None = None) -> Results:
    """Cached results of experiment ``name``; (re)computed when asked, missing, stale or corrupt.

    The cache is replaced atomically only once every episode has finished, so an interrupted
    recompute leaves the previous cache usable (and the next recompute resumes the partial log).
    """
    exp = EXPERIMENTS[name]
    path, key = cache_path(name), _key(exp)
    recompute = recompute and name not in _FRESH  # figures sharing an experiment rerun it once
    if not recompute and path.is_file():
        try:
            d = json.loads(path.read_text())
            if d.get("key") == key:
                eps = {lab: [EpisodeResult.from_record(r) for r in recs] for lab, recs in d["episodes"].items()}
                return Results(exp, eps, d.get("tables", {}))
            print(f"litterlab: {path.name} was computed under other settings; recomputing", file=sys.stderr)
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as e:
            print(f"litterlab: {path} is corrupt ({e}); recomputing", file=sys.stderr)
    res = run_experiment(exp, progress=progress, workers=workers or WORKERS, key=key)
    payload = {
        "key": key,
        "experiment": name,
        "version": __version__,
        "tables": res.tables,
        "episodes": {lab: [r.to_record(path=len(r.path) > 0) for r in eps] for lab, eps in res.episodes.items()},
    }
    atomic_write_text(path, json.dumps(payload, separators=(",", ":")))
    partial_path(name).unlink(missing_ok=True)
    _FRESH.add(name)
    return res


# --------------------------------------------------------------------------- registry
@dataclass(frozen=True)
class FigureSpec:
    name: str
    caption: str
    draw: Callable  # (recompute: bool, progress: bool) -> matplotlib Figure


REGISTRY: dict[str, FigureSpec] = {}


def register(name: str, caption: str):
    def deco(fn):
        REGISTRY[name] = FigureSpec(name, caption, fn)
        return fn

    return deco


def _source_note(res: Results) -> str:
    t = res.tables
    return (
        f"{res.experiment.measurement} mode; tables: sonar {t.get('sonar', '?')}, camera {t.get('camera', '?')}; "
        f"{len(res.experiment.seeds)} seeds"
    )


def _found_figure(res: Results, title: str):
    from .plots import COLORS, new_figure, plot_found_band, plot_found_vs_distance

    fig, (a, b) = new_figure(2, width=3.7, sharey=True)
    # Show up to where the slowest curve's upper quartile has found everything.
    stats = found_stats(res)
    longest = max(r.distance for eps in res.episodes.values() for r in eps)
    top = min(longest, 1.1 * max(s["q3"] for s in stats.values()))
    for run, ls in zip(res.experiment.runs, ("-", "--", ":"), strict=False):
        eps = res.episodes[run.label]
        plot_found_vs_distance(a, eps[0], color=COLORS[run.label], label=run.label, ls=ls)
        plot_found_band(b, eps, color=COLORS[run.label], label=f"{run.label} (median, IQR)", max_distance=top, ls=ls)
    n = len(Scene.paper(res.experiment.scene).objects)
    for ax, sub in ((a, f"single run (seed {res.experiment.seeds[0]})"), (b, "over seeds")):
        ax.set_xlabel("distance travelled (m)")
        ax.set_title(sub)
        ax.set_ylim(-0.3, n + 0.5)
        ax.set_xlim(0, top)
        ax.legend(loc="lower right")
    a.set_ylabel("objects found")
    fig.suptitle(f"{title}\n({_source_note(res)})", fontsize=9)
    return fig


def _register_found(name: str, caption: str, experiment: str, title: str) -> None:
    """Register a found-vs-distance figure of one experiment."""

    def draw(recompute=False, progress=True):
        return _found_figure(load_results(experiment, recompute, progress), title)

    register(name, caption)(draw)


_register_found(
    "active_vs_lawnmower",
    "Active mapping vs lawnmower, both sensors, scene 1 (paper Fig. 7)",
    "scene1_active_vs_lawnmower",
    "Active mapping vs lawnmower, camera + sonar, scene 1",
)


@register("trajectories", "UUV trajectories of the two strategies over scene 1 (paper Fig. 8)")
def fig_trajectories(recompute=False, progress=True):
    from .plots import COLORS, new_figure, plot_scene, plot_trajectory

    res = load_results("scene1_active_vs_lawnmower", recompute, progress)
    fig, (ax,) = new_figure(1, width=6.0, height=5.2)
    plot_scene(ax, Scene.paper("scene1"))
    for run in res.experiment.runs:
        ep = res.episodes[run.label][0]
        plot_trajectory(
            ax, ep, color=COLORS[run.label], label=f"{run.label}: all found at {ep.distance_all_found:.1f} m"
        )
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=8, frameon=False)
    ax.set_title(f"Trajectories, seed {res.experiment.seeds[0]}\n({_source_note(res)})", fontsize=9)
    return fig


_register_found(
    "active_comparison",
    "Fused vs single-sensor active mapping, 3 m grid, scene 1 (paper Fig. 9)",
    "scene1_sensor_sets",
    "Active mapping: fused vs sonar-only vs camera-only, 3 m grid",
)
_register_found(
    "scene2_active_vs_lawnmower",
    "Active mapping vs lawnmower on the second scenario (paper Fig. 10)",
    "scene2_active_vs_lawnmower",
    "Active mapping vs lawnmower, scene 2 (clusters along the top)",
)


def _table_figure(sensor: str):
    from .plots import new_figure, plot_sensor_table

    m = SensorModel.load(sensor)
    counts = m.counts_tp is not None
    fig, axes = new_figure(3 if counts else 2, width=3.6)
    plot_sensor_table(axes[0], m, "tp")
    info = m.tp_table != m.fp_table
    top = max(0.05, float(np.ceil(m.fp_table[info].max() * 20) / 20)) if info.any() else 1.0
    plot_sensor_table(axes[1], m, "fp", vmax=top)
    axes[0].set_title(r"true positive $\hat t$")
    axes[1].set_title(rf"false alarm $\hat f$ (scale 0 to {top:g})")
    if counts:
        im = axes[2].pcolormesh(m.range_edges, np.degrees(m.bearing_edges), m.counts_tp.T, cmap="Greys", shading="flat")
        fig.colorbar(im, ax=axes[2], label="target-present frames per bin")
        axes[2].set(xlabel="range (m)", ylabel="bearing (deg, + port)", title="samples behind each bin")
        axes[2].grid(False)
    note = f", T = {m.meta.get('temperature')}, {m.meta.get('n_frames')} frames" if m.source == "calibrated" else ""
    fig.suptitle(f"{sensor} sensor model ({m.source} tables{note}); grey: no information", fontsize=10)
    return fig


@register("cam_heatmap", "Camera sensor model over range and bearing (paper Fig. 5)")
def fig_cam_heatmap(recompute=False, progress=True):
    return _table_figure("camera")


@register("sonar_heatmap", "Sonar sensor model over range and bearing (paper Fig. 6)")
def fig_sonar_heatmap(recompute=False, progress=True):
    return _table_figure("sonar")


def show(name: str) -> None:
    """Draw registered figure ``name`` in a notebook, from the caches, without progress bars.

    Returns nothing, so the inline backend shows the figure once (returning it as well would
    embed the same image twice).
    """
    if name not in REGISTRY:
        raise ValueError(f"unknown figure {name!r}; registered: {list(REGISTRY)}")
    REGISTRY[name].draw(recompute=False, progress=False)


def make_figures(
    only: list[str] | None = None,
    recompute: bool = False,
    out: Path | None = None,
    progress: bool = True,
    workers: int = 1,
) -> list[Path]:
    """Draw the registered figures (all, or ``only``) to ``out`` as PNG and PDF; experiments
    that are recomputed run their episodes in ``workers`` processes."""
    global WORKERS
    WORKERS = v.positive_int("workers", workers, 1, 256)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(REGISTRY) if not only else only
    unknown = [n for n in names if n not in REGISTRY]
    if unknown:
        raise ValueError(f"unknown figure(s) {unknown}; registered: {list(REGISTRY)}")
    out = Path(out) if out else figures_dir()
    written = []
    for name in names:
        fig = REGISTRY[name].draw(recompute=recompute, progress=progress)
        for ext in ("png", "pdf"):
            written.append(
                atomic_write(
                    out / f"{name}.{ext}",
                    lambda p, e=ext, f=fig: f.savefig(
                        p, format=e, metadata={"CreationDate": None} if e == "pdf" else None
                    ),
                )
            )
        plt.close(fig)
    if not only:  # the whole set: the results table goes with it
        written.append(atomic_write_text(out / "results.md", results_markdown(False, progress)))
    return written


def found_stats(res: Results) -> dict[str, dict]:
    """Per curve: median and IQR of the distance at which all objects were found, over seeds."""
    out = {}
    for label, eps in res.episodes.items():
        d = np.array([e.distance_all_found if np.isfinite(e.distance_all_found) else np.inf for e in eps])
        q1, med, q3 = np.quantile(d, [0.25, 0.5, 0.75], method="inverted_cdf")
        out[label] = {
            "single": float(eps[0].distance_all_found),
            "median": float(med),
            "q1": float(q1),
            "q3": float(q3),
            "all_found": int(np.isfinite(d).sum()),
            "n": int(d.size),
        }
    return out


def found_by(eps: list[EpisodeResult], distance: float) -> np.ndarray:
    """Objects found by ``distance`` (m) in each episode."""
    return np.array([int((e.found_at <= distance).sum()) for e in eps])


#: The paper's numbers (§IV), for the table beside ours.
PAPER = {
    "active_all_m": 27.0,
    "lawnmower_all_m": 110.0,
    "active_by_27": 11,
    "lawnmower_by_27": 4,
    "fusion_speedup": "roughly 2x",
}


def _m(x: float) -> str:
    return f"{x:.1f} m" if np.isfinite(x) else "never"


def _spread(st: dict) -> str:
    never = st["n"] - st["all_found"]
    tail = f"; {never} of {st['n']} never within {MAX_DISTANCE:.0f} m" if never else ""
    return f"{_m(st['median'])} [{_m(st['q1'])}, {_m(st['q3'])}]{tail}"


def results_rows(recompute: bool = False, progress: bool = True) -> list[tuple[str, str, str, str]]:
    """The results table: (quantity, paper, ours single run, ours median [IQR] over seeds)."""
    a = load_results("scene1_active_vs_lawnmower", recompute, progress)
    st = found_stats(a)
    rows = []
    for lab in ("active", "lawnmower"):
        rows.append(
            (
                f"scene 1: {lab}, distance to find all 11",
                f"{PAPER[lab + '_all_m']:.0f} m",
                _m(st[lab]["single"]),
                _spread(st[lab]),
            )
        )
    for lab in ("active", "lawnmower"):
        k = found_by(a.episodes[lab], 27.0)
        q1, med, q3 = np.quantile(k, [0.25, 0.5, 0.75], method="inverted_cdf")
        rows.append(
            (
                f"scene 1: {lab}, objects found by 27 m",
                str(PAPER[lab + "_by_27"]),
                str(k[0]),
                f"{med:g} [{q1:g}, {q3:g}]",
            )
        )
    f = load_results("scene1_sensor_sets", recompute, progress)
    sf = found_stats(f)
    for lab in ("fused", "sonar", "camera"):
        rows.append((f"scene 1, 3 m grid: {lab}, distance to find all", "", _m(sf[lab]["single"]), _spread(sf[lab])))
    for lab in ("sonar", "camera"):
        single = f.episodes[lab][0].distance_all_found / f.episodes["fused"][0].distance_all_found
        ratio = sf[lab]["median"] / sf["fused"]["median"]
        fmt = lambda x: f"{x:.2f}x" if np.isfinite(x) else "never all"  # noqa: E731
        rows.append((f"speed-up of fusion over {lab} alone", PAPER["fusion_speedup"], fmt(single), fmt(ratio)))
    b = load_results("scene2_active_vs_lawnmower", recompute, progress)
    s2 = found_stats(b)
    for lab in ("active", "lawnmower"):
        rows.append(
            (
                f"scene 2: {lab}, distance to find all",
                "active keeps its advantage" if lab == "active" else "",
                _m(s2[lab]["single"]),
                _spread(s2[lab]),
            )
        )
    return rows


def results_markdown(recompute: bool = False, progress: bool = True) -> str:
    """``figures/results.md``: the paper's numbers beside ours, from the cached experiments."""
    rows = results_rows(recompute, progress)
    res = load_results("scene1_active_vs_lawnmower", False, False)
    n = len(res.experiment.seeds)
    lines = [
        "| quantity | paper | ours, single run (seed 0) | ours, median [IQR] over " + f"{n} seeds |",
        "|---|---|---|---|",
        *(f"| {q} | {p} | {s} | {m} |" for q, p, s, m in rows),
    ]
    note = (
        f"Pipeline mode (render, segment, threshold 0.8, masks to z_i, eq. 1 with the calibrated tables); "
        f"episodes capped at {MAX_DISTANCE:.0f} m; written by `litterlab figures` from `data/results/`."
    )
    return "\n".join(["# Results: the paper's numbers beside ours", "", *lines, "", note, ""])


# --------------------------------------------------------------------------- detection figures
def detection_results(sensor: str, recompute: bool = False, progress: bool = True) -> dict:
    """Test-split evaluation of the shipped detector (``data/results/detection_SENSOR.json``,
    written by ``litterlab train``); recomputed from the shipped weights when asked or missing."""
    path = data_dir() / "results" / f"detection_{sensor}.json"
    recompute = recompute and f"detection_{sensor}" not in _FRESH
    if not recompute and path.is_file():
        try:
            return json.loads(path.read_text())
        except json.JSONDecodeError as e:
            print(f"litterlab: {path} is corrupt ({e}); recomputing", file=sys.stderr)
    from .detect import load_detector
    from .detect.train import DEFAULT_SIZES, evaluate, get_dataset

    det = load_detector(sensor)
    seed = det.card.get("dataset", {}).get("seed", 0)
    test = get_dataset(sensor, "test", DEFAULT_SIZES["test"], seed=seed, progress=progress)
    ev = evaluate(det, test, tuple(dict.fromkeys((1.0, det.temperature))))
    atomic_write_text(path, json.dumps(ev))
    _FRESH.add(f"detection_{sensor}")
    return ev


def _temperatures(ev: dict) -> tuple[str, str]:
    keys = sorted(ev, key=float)
    return keys[0], keys[-1]


@register("confidence_histograms", "Confidence of the camera and sonar segmenters on test data (paper Fig. 2)")
def fig_confidence(recompute=False, progress=True):
    from .plots import new_figure

    fig, axes = new_figure(2, width=3.7, sharey=False)
    bins = np.linspace(0, 1, 26)
    for ax, sensor in zip(axes, ("camera", "sonar"), strict=True):
        ev = detection_results(sensor, recompute, progress)
        t1, tc = _temperatures(ev)
        for t, style in (
            (t1, {"color": "0.55", "alpha": 0.6, "label": "T = 1"}),
            (tc, {"histtype": "step", "lw": 1.8, "color": "C0", "label": f"T = {float(tc):g}"}),
        ):
            scores = [s for c in ev[t]["classes"].values() for s in c["scores_tp"] + c["scores_fp"]]
            ax.hist(scores, bins=bins, **style)
        ax.axvline(0.8, color="k", ls="--", lw=1, label="threshold 0.8")
        ax.set_xlabel("detection confidence")
        ax.set_ylabel("detections")
        ax.set_title(f"{sensor}: {100 * ev[tc]['share_above_threshold']:.0f} % above 0.8 at T = {float(tc):g}")
        ax.legend(loc="upper left")
    return fig


@register("pr_curves", "Precision-recall of the camera and sonar segmenters on test data, IoU >= 0.5 (paper Fig. 3)")
def fig_pr(recompute=False, progress=True):
    from .plots import new_figure

    fig, axes = new_figure(2, width=3.7, sharey=True)
    for ax, sensor in zip(axes, ("camera", "sonar"), strict=True):
        ev = detection_results(sensor, recompute, progress)
        _, tc = _temperatures(ev)
        for (name, c), col in zip(ev[tc]["classes"].items(), ("#8c564b", "#e377c2"), strict=True):
            ap = ev[tc]["coco"][name]["AP50"]
            ax.plot(
                [0, *c["recall"]],
                [1, *c["precision"]],
                color=col,
                lw=1.8,
                label=f"{name}: AP50 {ap:.2f} (n={c['n_gt']})",
            )
        ax.set_xlabel("recall")
        ax.set_xlim(0, 1.02)
        ax.set_ylim(0, 1.02)
        ax.set_title(f"{sensor} (T = {float(tc):g})")
        ax.legend(loc="lower left")
    axes[0].set_ylabel("precision")
    return fig


@register("detection_outputs", "Segmenter outputs on test frames: masks, boxes, classes, scores (paper Fig. 4)")
def fig_detection_outputs(recompute=False, progress=True):
    from matplotlib.colors import to_rgb
    from matplotlib.patches import Rectangle

    from .detect import load_detector
    from .detect.train import DEFAULT_SIZES, get_dataset
    from .plots import new_figure

    fig, axes = new_figure(2, width=4.2, height=3.4)
    colours = {"cube": "#ff7f0e", "sphere": "#e377c2"}
    for ax, sensor in zip(axes, ("camera", "sonar"), strict=True):
        det = load_detector(sensor)
        test = get_dataset(
            sensor, "test", DEFAULT_SIZES["test"], seed=det.card.get("dataset", {}).get("seed", 0), progress=progress
        )
        # the test frame with the most objects in view (first such), so the figure shows several
        counts = [len(np.unique(test.instance[i][test.instance[i] >= 0])) for i in range(len(test))]
        i = int(np.argmax(counts))
        img = test.images[i]
        insts = det(img)
        if sensor == "camera":
            ax.imshow(img)
        else:
            ax.imshow(img, cmap="copper", aspect="auto", origin="lower", vmax=230)
        for inst in insts:
            overlay = np.zeros((*inst.mask.shape, 4))
            overlay[inst.mask] = (*to_rgb(colours[inst.label]), 0.45)
            ax.imshow(
                overlay, origin="lower" if sensor == "sonar" else "upper", aspect="auto" if sensor == "sonar" else None
            )
            c0, r0, c1, r1 = inst.box
            ax.add_patch(Rectangle((c0 - 0.5, r0 - 0.5), c1 - c0, r1 - r0, fill=False, ec=colours[inst.label], lw=1.2))
            ax.text(
                c0,
                r1 + 1 if sensor == "sonar" else r0 - 2,
                f"{inst.label} {inst.score:.2f}",
                color="w",
                fontsize=7,
                bbox={"fc": colours[inst.label], "ec": "none", "pad": 0.8, "alpha": 0.85},
            )
        ax.set_title(f"{sensor} test frame {i}: {len(insts)} detections, T = {det.temperature:g}")
        ax.set_xlabel("beam (port to starboard)" if sensor == "sonar" else "pixel column")
        ax.set_ylabel("range bin (near to far)" if sensor == "sonar" else "pixel row")
        ax.grid(False)
    return fig


from . import sensitivity  # noqa: E402, F401  (registers the sensitivity figures)
