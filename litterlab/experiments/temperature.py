"""The paper's T, inferred once: the one fitted number of the project.

The paper raises the temperature of eq. (3) to degrade its near-ideal detectors and does not say
by how much. We infer ``(T_camera, T_sonar)`` once, on scene 1 only, in the paper's world,
against the paper's scene-1 numbers (§IV):

* ``active_vs_lawnmower``: active search finds all 11 objects by 27 m; the lawnmower finds 4 by
  27 m and all 11 by 110 m;
* ``active_comparison`` (the 3 m grid): fused search about twice as fast as either sensor alone,
  with no clear winner between the two singles.

**Grid**: both temperatures over :data:`GRID` (a subset of the temperatures every sweep frame
is scored at, :data:`~litterlab.mapping.calibrate.SWEEP_TEMPERATURES`, so each pair's tables
come from the paper world's sweep records without rendering: :func:`~litterlab.mapping.calibrate.tables_at`).

**Episodes**: each pair runs the five curves (active and lawnmower with both sensors on the 6 m
grid and 12 m lanes; fused, sonar alone and camera alone on the 3 m grid) for :data:`SEEDS`
seeds in ``"model-persistent"`` mode: ``z`` drawn from the pair's tables once per object (or
seafloor voxel) and table cell, the persistence real detections have (a detector that misses an
object from one spot misses it there again), about 50 times faster than the pipeline. Camera
alone depends on ``T_camera`` only and sonar alone on ``T_sonar`` only, so each runs once per
temperature.

**Loss**: the sum of squared residuals

    r_active = ln(D_active / 27)          r_lawn = ln(D_lawn / 110)
    r_27a = (N27_active - 11) / 11        r_27l = (N27_lawn - 4) / 11
    r_fuse = ln((D_fused / min(D_sonar, D_camera)) / 0.5)
    r_tie  = ln(D_sonar / D_camera) / 2   (a 2x gap between the singles costs as much as r_fuse = ln 2 / 2)

``D`` the median over seeds of the distance to find every object (a search that never finds
them all within the cap counts :data:`NEVER` m), ``N27`` the median number found by 27 m. The
pair with the least loss is the paper's T (:data:`~litterlab.world.worlds.PAPER_TEMPERATURE`,
the same in both worlds); a tie goes to the smallest temperatures (the least degradation: the
first in the grid's order, camera before sonar), and the record lists every tied pair
(``tied``); nothing else is fitted, and scene 2, random layouts and the seabed world are
predictions.

``litterlab infer-t`` writes ``data/worlds/paper/results/temperature_fit.json``: the grid, the
loss, every pair's medians and loss, the chosen pair and its residuals.
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from .._util.io import atomic_write_text
from .._version import __version__
from ..mapping.calibrate import Sweep, sweep_path, tables_at
from ..mapping.sensor_models import SensorModel
from ..world import worlds
from ..world.scene import Scene
from .episodes import EpisodeJob
from .runner import JsonLines, run_jobs
from .settings import MAX_DISTANCE
from .stats import count_quartiles, found_by, never_as_inf

#: The temperatures each sensor's T is searched over.
GRID = (1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0)
SEEDS = (0, 1, 2)
MEASUREMENT = "model-persistent"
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


def _pairs(label: str) -> list[tuple[float | None, float | None]]:
    """The pairs a curve is run at (each once)."""
    return list(dict.fromkeys(_pair(label, tc, ts) for tc in GRID for ts in GRID))


def jobs() -> list[tuple[str, tuple[float | None, float | None], int, EpisodeJob]]:
    """Every episode of the fit: ``(curve, (T_camera, T_sonar), seed, job)``."""
    wld = worlds.get(WORLD)
    scene = wld.scene(Scene.paper(SCENE))
    tables: dict[tuple[str, float | None], SensorModel] = {
        (s, t): tables_at(s, t, world=WORLD) for s in ("camera", "sonar") for t in GRID
    }
    out = []
    for label, (planner, sensors, spacing) in CURVES.items():
        name = wld.planner_for(planner)
        for tc, ts in _pairs(label):
            models = {s: tables[s, tc if s == "camera" else ts] for s in sensors}
            for seed in SEEDS:
                job = EpisodeJob.make(
                    scene,
                    name,
                    models,
                    planner_kw=(("spacing", spacing),) if spacing is not None else (),
                    sensors=sensors,
                    measurement=MEASUREMENT,
                    world=WORLD,
                    seed=seed,
                    max_distance=CAP,
                )
                out.append((label, (tc, ts), seed, job))
    return out


def _summary(job: EpisodeJob) -> dict:
    res = job.run()
    d = res.distance_all_found
    return {"all": None if not math.isfinite(d) else round(float(d), 4), "by_27": int(found_by([res], 27.0)[0])}


def _median_distance(recs: list[dict]) -> float:
    d = never_as_inf(math.nan if r["all"] is None else r["all"] for r in recs)
    med = float(np.quantile(d, 0.5, method="inverted_cdf"))
    return med if math.isfinite(med) else NEVER


def _median_count(recs: list[dict]) -> float:
    return count_quartiles([r["by_27"] for r in recs])[1]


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


def fit_key() -> str:
    """The fit's cache key: its settings, the paper world's sweep records and the package version."""
    h = hashlib.sha1(repr((GRID, SEEDS, MEASUREMENT, CAP, NEVER, TARGETS, CURVES, SCENE, __version__)).encode())
    for sensor in ("camera", "sonar"):
        path = sweep_path(sensor, WORLD)
        if not path.is_file():
            h.update(b"missing")
            continue
        sw = Sweep.load(path)  # what it recorded, not which T it was last rebinned at
        for a in (sw.ranges, sw.bearings, sw.present, *(sw.detected_at[k] for k in sorted(sw.detected_at))):
            h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def infer_temperature(progress: bool = True, workers: int = 1, save: bool = True) -> dict:
    """Run the fit (resumable: finished episodes are kept in a log beside the result) and return
    its record: grid, loss, per-pair medians and loss, the chosen pair and its residuals."""
    items = jobs()
    store = JsonLines(fit_path().with_suffix(".partial.jsonl"))
    recs = run_jobs([j for *_, j in items], _summary, store=store, workers=workers, progress=progress, desc="T fit")
    by: dict[tuple[str, float | None, float | None], list[dict]] = {}
    for (label, (tc, ts), _seed, _job), rec in zip(items, recs, strict=True):
        by.setdefault((label, tc, ts), []).append(rec)
    medians = {k: {"distance": _median_distance(v), "by_27": _median_count(v)} for k, v in by.items()}
    table: list[dict[str, Any]] = []
    for tc in GRID:
        for ts in GRID:
            m = {lab: medians[(lab, *_pair(lab, tc, ts))] for lab in CURVES}
            r = residuals(m)
            loss = sum(x * x for x in r.values())
            table.append({"T_camera": tc, "T_sonar": ts, "medians": m, "residuals": r, "loss": loss})
    best = min(table, key=lambda row: row["loss"])  # the first in grid order: the smallest Ts of a tie
    tied = [[row["T_camera"], row["T_sonar"]] for row in table if row["loss"] <= best["loss"] + 1e-12]
    out = {
        "key": fit_key(),
        "world": WORLD,
        "scene": SCENE,
        "measurement": MEASUREMENT,
        "seeds": list(SEEDS),
        "grid": list(GRID),
        "targets": TARGETS,
        "never_counts_as_m": NEVER,
        "loss": "sum of squared residuals (litterlab.experiments.temperature)",
        "chosen": {"camera": best["T_camera"], "sonar": best["T_sonar"]},
        "best": best,
        "tied": tied,
        "table": table,
    }
    if save:
        atomic_write_text(fit_path(), json.dumps(out, indent=1))
        store.remove()
    return out


def load_fit() -> dict:
    """The committed fit (``litterlab infer-t`` writes it); a missing file is one clear error."""
    path = fit_path()
    if not path.is_file():
        raise ValueError(f"no temperature fit at {path}; run `litterlab infer-t`")
    d = json.loads(path.read_text())
    if d.get("key") != fit_key():
        print(f"litterlab: {path.name} was computed from other sweep records or settings", file=sys.stderr)
    return d
