"""The paper's T, inferred once: the one fitted number of the project.

The paper raises the temperature of eq. (3) to degrade its near-ideal detectors and does not say
by how much. We infer ``(T_camera, T_sonar)`` once, on scene 1 only, in the paper's world,
against the paper's scene-1 numbers (§IV):

* ``active_vs_lawnmower``: active search finds all 11 objects by 27 m; the lawnmower finds 4 by
  27 m and all 11 by 110 m;
* ``active_comparison`` (the 3 m grid): fused search about twice as fast as either sensor alone,
  with no clear winner between the two singles.

**Episodes**: each pair runs the five curves (active and lawnmower with both sensors on the 6 m
grid and 12 m lanes; fused, sonar alone and camera alone on the 3 m grid) for :data:`SEEDS`
seeds. Camera alone depends on ``T_camera`` only and sonar alone on ``T_sonar`` only, so each
runs once per temperature.

**Two stages.** The *model stage* searches each sensor's T over its grid (:data:`GRID`, a subset
of the temperatures every sweep frame is scored at,
:data:`~litterlab.mapping.calibrate.SWEEP_TEMPERATURES`, so each pair's tables come from the
paper world's sweep records without rendering: :func:`~litterlab.mapping.calibrate.tables_at`)
in ``"model-persistent"`` mode: ``z`` drawn from the pair's tables once per object (or seafloor
voxel) and table cell, the persistence real detections have, about 50 times faster than the
pipeline. Where the sonar degrades, model mode does not stand for the pipeline (persistent model
mode put fused search at 40 m at (4, 14), where rendered frames take 11 m), so a *pipeline
stage* can confirm on rendered frames: ``T_camera`` at the model stage's choice, ``T_sonar`` over
:data:`PIPELINE_SONAR`, the detectors run at those T and the tables calibrated at them, the same
curves, seeds and loss; its least loss is then the paper's T.

**Loss**: the sum of squared residuals

    r_active = ln(D_active / 27)          r_lawn = ln(D_lawn / 110)
    r_27a = (N27_active - 11) / 11        r_27l = (N27_lawn - 4) / 11
    r_fuse = ln((D_fused / min(D_sonar, D_camera)) / 0.5)
    r_tie  = ln(D_sonar / D_camera) / 2   (a 2x gap between the singles costs as much as r_fuse = ln 2 / 2)

``D`` the median over seeds of the distance to find every object (a search that never finds
them all within the cap counts :data:`NEVER` m), ``N27`` the median number found by 27 m. The
pair with the least loss is the paper's T (:data:`~litterlab.world.worlds.PAPER_TEMPERATURE`,
the same in both worlds); a tie goes to the smallest temperatures (the least degradation: the
first in the grid's order, camera before sonar), and each stage's record lists every tied pair
(``tied``); nothing else is fitted, and scene 2, random layouts and the seabed world are
predictions.

``litterlab infer-t`` writes ``data/worlds/paper/results/temperature_fit.json``: the grids, the
loss, every pair's medians and loss in each stage, the chosen pair and its residuals.
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._util.io import atomic_write_text
from .._version import __version__
from ..episode.result import EpisodeResult
from ..mapping.calibrate import Sweep, sweep_path, tables_at, what_if_sweep
from ..mapping.sensor_models import SensorModel
from ..world import worlds
from ..world.scene import Scene
from .episodes import EpisodeJob, weights_digest
from .runner import JsonLines, run_jobs
from .settings import MAX_DISTANCE
from .stats import count_quartiles, found_by, never_as_inf

#: The temperatures each sensor's T is searched over in the model stage.
_BASE_GRID = (1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0)
GRID: dict[str, tuple[float, ...]] = {
    "camera": _BASE_GRID,
    # the sonar degrades only from about T = 9 (README "The paper's T"), so its grid runs on to 24
    "sonar": (*_BASE_GRID, *(8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0), *(16.0, 18.0, 20.0, 22.0, 24.0)),
}
#: The pipeline stage's sonar temperatures: T = 1 and the model stage's band where the sonar's
#: table starts to degrade (README "The paper's T").
PIPELINE_SONAR: tuple[float, ...] = (1.0, 12.0, 14.0, 16.0, 18.0, 20.0)
SEEDS = (0, 1, 2)
MEASUREMENT = "model-persistent"
PIPELINE_MEASUREMENT = "pipeline"
#: One episode of the fit: ``(curve, (T_camera, T_sonar), seed, job)``, None for a sensor the
#: curve does not use.
Item = tuple[str, tuple[float | None, float | None], int, EpisodeJob]
#: Each episode's distance cap (m), and what a search that never finds everything within it
#: counts as in the loss.
CAP = MAX_DISTANCE
NEVER = 2 * MAX_DISTANCE
#: The paper's scene-1 numbers the loss compares with (§IV).
TARGETS = {"active_all_m": 27.0, "lawnmower_all_m": 110.0, "active_by_27": 11, "lawnmower_by_27": 4, "fusion": 0.5}
#: The curves: label -> (planner, sensors, grid spacing or None for the planner's default).
CURVES = {
    "active": ("active", ("camera", "sonar"), None),
    "lawnmower": ("lawnmower", ("camera", "sonar"), None),
    "fused": ("active", ("camera", "sonar"), 3.0),
    "sonar": ("active", ("sonar",), 3.0),
    "camera": ("active", ("camera",), 3.0),
}
WORLD = "paper"
SCENE = "scene1"


def fit_path() -> Path:
    """``data/worlds/paper/results/temperature_fit.json``."""
    return worlds.get(WORLD).results / "temperature_fit.json"


def _pair(label: str, tc: float, ts: float) -> tuple[float | None, float | None]:
    """The (T_camera, T_sonar) a curve depends on at the grid point ``(tc, ts)``: None for a
    sensor it does not use."""
    sensors = CURVES[label][1]
    return (tc if "camera" in sensors else None, ts if "sonar" in sensors else None)


def _grid_pairs(cameras: tuple[float, ...], sonars: tuple[float, ...]) -> list[tuple[float, float]]:
    """Every (T_camera, T_sonar) of a stage, camera major."""
    return [(tc, ts) for tc in cameras for ts in sonars]


@dataclass(frozen=True)
class WhatIf:
    """A what-if detector the fit runs in the world's detector's place, beyond the declared fit:
    ``weights`` (``{sensor: PATH.pt}``, ``litterlab train --out``) and ``folder``, where
    ``litterlab calibrate --weights PATH.pt --out DIR`` wrote each one's sweep record, the tables
    at every T come from."""

    weights: tuple[tuple[str, str], ...]
    folder: str

    @classmethod
    def make(cls, weights: Mapping[str, str | Path], folder: str | Path) -> WhatIf:
        """The what-if, checked: each sensor's network loads and its sweep record is in
        ``folder`` (one ``ValueError`` each, before any episode)."""
        from ..detect import load_detector

        if not weights:
            raise ValueError("weights names no detector")
        for n, path in weights.items():
            load_detector(n, path=path, world=WORLD)
            what_if_sweep(n, WORLD, folder)
        return cls(tuple(sorted((n, str(p)) for n, p in weights.items())), str(folder))

    def folder_of(self, sensor: str) -> str | None:
        """Where ``sensor``'s sweep record is: the what-if's folder, or None (the world's)."""
        return self.folder if sensor in dict(self.weights) else None


def _jobs(
    pairs: list[tuple[float, float]],
    measurement: str,
    seeds: tuple[int, ...] | None = None,
    curves: tuple[str, ...] = tuple(CURVES),
    what_if: WhatIf | None = None,
) -> list[Item]:
    """Every episode of one stage at ``pairs``: ``(curve, (T_camera, T_sonar), seed, job)``, each
    of ``curves`` once per pair it depends on, for each of ``seeds`` (default :data:`SEEDS`).
    Model mode runs the pair's tables (:func:`~litterlab.mapping.calibrate.tables_at`); the
    pipeline runs the detectors at those T with the tables calibrated at them (the job's
    ``temperatures``). With ``what_if``, its sensors' tables come from its sweep records and the
    pipeline segments with its networks (the job's ``weight_files``)."""
    wld = worlds.get(WORLD)
    scene = wld.scene(Scene.paper(SCENE))
    tables: dict[tuple[str, float], SensorModel] = {}
    files = dict(what_if.weights) if what_if is not None else {}

    def table(s: str, t: float) -> SensorModel:
        if (s, t) not in tables:
            tables[s, t] = tables_at(s, t, world=WORLD, folder=what_if.folder_of(s) if what_if else None)
        return tables[s, t]

    out = []
    seeds = SEEDS if seeds is None else seeds
    for label in curves:
        planner, sensors, spacing = CURVES[label]
        name = wld.planner_for(planner)
        for tc, ts in dict.fromkeys(_pair(label, tc, ts) for tc, ts in pairs):
            temps = tuple((s, t) for s, t in (("camera", tc), ("sonar", ts)) if t is not None)
            models: dict[str, SensorModel] | None = None
            if measurement == PIPELINE_MEASUREMENT:
                settings: dict[str, Any] = {"temperatures": temps}
                mine = {s: files[s] for s in sensors if s in files}
                if mine:  # a what-if network, and the tables calibrated from it at each T
                    models = {s: table(s, t) for s, t in temps}
                    if measurement == "pipeline":  # what the detectors are (a test's stage may run model mode)
                        settings["weight_files"] = mine
            else:
                settings = {}
                models = {s: table(s, t) for s, t in temps}
            for seed in seeds:
                job = EpisodeJob.make(
                    scene,
                    name,
                    models,
                    planner_kw=(("spacing", spacing),) if spacing is not None else (),
                    sensors=sensors,
                    measurement=measurement,
                    world=WORLD,
                    seed=seed,
                    max_distance=CAP,
                    **settings,
                )
                out.append((label, (tc, ts), seed, job))
    return out


def jobs(what_if: WhatIf | None = None) -> list[Item]:
    """Every episode of the model stage: ``(curve, (T_camera, T_sonar), seed, job)``."""
    return _jobs(_grid_pairs(GRID["camera"], GRID["sonar"]), MEASUREMENT, what_if=what_if)


def pipeline_jobs(t_camera: float, what_if: WhatIf | None = None) -> list[Item]:
    """Every episode of the pipeline stage, at ``T_camera = t_camera`` and :data:`PIPELINE_SONAR`."""
    return _jobs(_grid_pairs((t_camera,), PIPELINE_SONAR), PIPELINE_MEASUREMENT, what_if=what_if)


def _summary(job: EpisodeJob) -> dict:
    return summary_of(job.run())


def _median_distance(recs: list[dict]) -> float:
    d = never_as_inf(math.nan if r["all"] is None else r["all"] for r in recs)
    med = float(np.quantile(d, 0.5, method="inverted_cdf"))
    return med if math.isfinite(med) else NEVER


def _median_count(recs: list[dict]) -> float:
    return count_quartiles([r["by_27"] for r in recs])[1]


def summary_of(res: EpisodeResult) -> dict:
    """One episode as the fit scores it: ``all``, its distance to find every object (None if it
    never did), and ``by_27``, the objects found by 27 m."""
    d = res.distance_all_found
    return {"all": None if not math.isfinite(d) else round(float(d), 4), "by_27": int(found_by([res], 27.0)[0])}


def medians_of(recs: list[dict]) -> dict[str, float]:
    """A curve's medians over its episodes' :func:`summary_of` records: ``distance`` (never =
    :data:`NEVER`) and ``by_27``."""
    return {"distance": _median_distance(recs), "by_27": _median_count(recs)}


def residuals(m: dict[str, dict[str, float]]) -> dict[str, float]:
    """The loss's residuals (module docstring) from the curves' medians ``m[label]``."""
    d = {lab: m[lab]["distance"] for lab in m}
    best = min(d["sonar"], d["camera"])
    return {
        "active": math.log(d["active"] / TARGETS["active_all_m"]),
        "lawnmower": math.log(d["lawnmower"] / TARGETS["lawnmower_all_m"]),
        "active_by_27": (m["active"]["by_27"] - TARGETS["active_by_27"]) / 11,
        "lawnmower_by_27": (m["lawnmower"]["by_27"] - TARGETS["lawnmower_by_27"]) / 11,
        "fusion": math.log(d["fused"] / best / TARGETS["fusion"]),
        "singles_tie": math.log(d["sonar"] / d["camera"]) / 2,
    }


def scored(t_camera: float, t_sonar: float, m: dict[str, dict[str, float]]) -> dict[str, Any]:
    """One row of a stage's table: the pair, its curves' medians ``m``, their :func:`residuals`
    and the loss, the sum of their squares."""
    r = residuals(m)
    return {
        "T_camera": t_camera,
        "T_sonar": t_sonar,
        "medians": m,
        "residuals": r,
        "loss": sum(x * x for x in r.values()),
    }


def fit_key(what_if: WhatIf | None = None) -> str:
    """The fit's cache key: its settings, the paper world's sweep records at the grids'
    temperatures, the detector weights (the pipeline stage's) and the package version; a
    what-if's sweep records and weights in its sensors' place."""
    settings = (GRID, PIPELINE_SONAR, SEEDS, MEASUREMENT, PIPELINE_MEASUREMENT, CAP, NEVER, TARGETS, CURVES, SCENE)
    h = hashlib.sha1(repr((*settings, __version__)).encode())
    for sensor in ("camera", "sonar"):
        path = sweep_path(sensor, WORLD, what_if.folder_of(sensor) if what_if else None)
        if not path.is_file():
            h.update(b"missing")
            continue
        sw = Sweep.load(path)  # what it recorded, not which T it was last rebinned at
        temps = set(GRID[sensor]) | (set(PIPELINE_SONAR) if sensor == "sonar" else set())
        keys = sorted(k for k in sw.detected_at if k[1] in temps)
        for a in (sw.ranges, sw.bearings, sw.present, *(sw.detected_at[k] for k in keys)):
            h.update(np.ascontiguousarray(a).tobytes())
    h.update(weights_digest(("camera", "sonar"), WORLD, dict(what_if.weights) if what_if else None).encode())
    return h.hexdigest()


def _stage(
    pairs: list[tuple[float, float]],
    measurement: str,
    store: JsonLines,
    workers: int,
    progress: bool,
    desc: str,
    seeds: tuple[int, ...] | None = None,
    given: dict[str, dict[str, float]] | None = None,
    what_if: WhatIf | None = None,
) -> dict[str, Any]:
    """Run one stage's episodes (:func:`_jobs` at ``pairs``, for ``seeds``) and score its pairs:
    its table (per-pair medians, residuals and loss), its least-loss row and every pair tied with
    it. A curve in ``given`` (label -> its medians, ``distance`` and ``by_27``) is not run: every
    pair takes those medians for it."""
    given = given or {}
    run = tuple(lab for lab in CURVES if lab not in given)
    items = _jobs(pairs, measurement, seeds, run, what_if)
    recs = run_jobs([j for *_, j in items], _summary, store=store, workers=workers, progress=progress, desc=desc)
    by: dict[tuple[str, float | None, float | None], list[dict]] = {}
    for (label, (tc, ts), _seed, _job), rec in zip(items, recs, strict=True):
        by.setdefault((label, tc, ts), []).append(rec)
    medians = {k: medians_of(v) for k, v in by.items()}
    table: list[dict[str, Any]] = []
    for tc, ts in pairs:
        m = {lab: given[lab] if lab in given else medians[(lab, *_pair(lab, tc, ts))] for lab in CURVES}
        table.append(scored(tc, ts, m))
    best = min(table, key=lambda row: row["loss"])  # the first in grid order: the smallest Ts of a tie
    tied = [[row["T_camera"], row["T_sonar"]] for row in table if row["loss"] <= best["loss"] + 1e-12]
    return {"table": table, "best": best, "tied": tied}


def infer_temperature(
    progress: bool = True,
    workers: int = 1,
    save: bool = True,
    weights: Mapping[str, str | Path] | None = None,
    tables: str | Path | None = None,
    out: str | Path | None = None,
    recompute: bool = False,
) -> dict:
    """Run the fit, both stages (resumable: finished episodes are kept in a log beside the
    result), and return its record: the grids, the loss, each stage's per-pair medians and loss,
    its least loss and ties, and the chosen pair (the pipeline stage's) with its residuals. A
    record already written under the fit's current key (:func:`fit_key`: its settings, sweep
    records and weights) is returned as it is, unless ``recompute``.

    ``weights`` (``{sensor: PATH.pt}``) and ``tables`` (the folder ``litterlab calibrate
    --weights PATH.pt --out DIR`` wrote) run the same fit for a what-if detector, beyond the
    declared one: what T the same curves, seeds and loss would choose for that network. Its
    record goes to ``out`` (required: the shipped fit stays the shipped detectors'), which
    names the what-if; nothing of the world changes."""
    what_if = _what_if(weights, tables, out, save)
    path = Path(out) if out is not None else fit_path()
    if not recompute and path.is_file():
        done = json.loads(path.read_text())
        if done.get("key") == fit_key(what_if):
            return done
    store = JsonLines(path.with_suffix(".partial.jsonl"))
    pairs = _grid_pairs(GRID["camera"], GRID["sonar"])
    model = _stage(pairs, MEASUREMENT, store, workers, progress, "T fit, model stage", what_if=what_if)
    t_camera = model["best"]["T_camera"]
    pipeline = None
    if PIPELINE_SONAR:
        pipe_pairs = _grid_pairs((t_camera,), PIPELINE_SONAR)
        stage = _stage(
            pipe_pairs, PIPELINE_MEASUREMENT, store, workers, progress, "T fit, pipeline stage", what_if=what_if
        )
        pipeline = {"measurement": PIPELINE_MEASUREMENT, "T_camera": t_camera, "T_sonar": list(PIPELINE_SONAR), **stage}
    best = (pipeline or model)["best"]
    record = {
        "key": fit_key(what_if),
        "world": WORLD,
        "scene": SCENE,
        "seeds": list(SEEDS),
        "grid": {s: list(g) for s, g in GRID.items()},
        "targets": TARGETS,
        "never_counts_as_m": NEVER,
        "loss": "sum of squared residuals (litterlab.experiments.temperature)",
        "chosen": {"camera": best["T_camera"], "sonar": best["T_sonar"]},
        "best": best,
        "model": {"measurement": MEASUREMENT, **model},
        "pipeline": pipeline,
    }
    if what_if is not None:
        record["what_if"] = {"weights": dict(what_if.weights), "tables": what_if.folder}
    if save:
        atomic_write_text(path, json.dumps(record, indent=1))
        store.remove()
    return record


def _what_if(
    weights: Mapping[str, str | Path] | None, tables: str | Path | None, out: str | Path | None, save: bool
) -> WhatIf | None:
    """:func:`infer_temperature`'s what-if, checked before any episode (None for the declared fit)."""
    if weights is None and tables is None:
        if out is not None:
            raise ValueError("out is a what-if's record: give weights and tables (the declared fit writes its own)")
        return None
    if weights is None or tables is None:
        raise ValueError(
            "a what-if T fit needs both weights (its networks) and tables (the folder `litterlab calibrate "
            "--weights PATH.pt --out DIR` wrote from them)"
        )
    if save and out is None:
        raise ValueError("weights is a what-if detector: give out, a file for its fit (the shipped fit stays)")
    if out is not None and Path(out).resolve() == fit_path().resolve():
        raise ValueError(f"out is the shipped fit ({fit_path()}): give a what-if's file of its own")
    return WhatIf.make(weights, tables)


def load_fit() -> dict:
    """The committed fit (``litterlab infer-t`` writes it); a missing file is one clear error."""
    path = fit_path()
    if not path.is_file():
        raise ValueError(f"no temperature fit at {path}; run `litterlab infer-t`")
    d = json.loads(path.read_text())
    if d.get("key") != fit_key():
        print(f"litterlab: {path.name} was computed from other sweep records or settings", file=sys.stderr)
    return d
