"""Where the paper's two findings hold: a grid over the worlds (the paper's bare floor; the seabed
at two clutter densities) and the detectors' temperature, under each detection rule.

The findings are ratios of medians over seeds (:mod:`.stats` conventions):

* ``active / lawnmower``: the active planner's distance to find all objects of scene 1 over the
  lawnmower's (both sensors, 6 m grid and 12 m lanes; the paper's is about 27 / 110 = 0.25);
* ``fused / best single``: fused search on the 3 m grid over the better of sonar alone and
  camera alone (the paper's is about 0.5).

Each cell of the grid has its own sensor tables, learned by the §III-B sweeps
(:func:`~litterlab.experiments.calibration.run_sweeps`) in that world (its detectors, water and
echo chain) on floors with that clutter density, and read under that detection rule
(:data:`~litterlab.detect.rules.FIXED_RULES`; one sweep scores both) at that temperature (every sweep
frame is scored at each of :data:`~litterlab.mapping.calibrate.SWEEP_TEMPERATURES` and at the
world's T, so T costs no rendering); the last column, ``"shipped"``, runs each detector at the
world's T (the paper's, inferred: :mod:`.temperature`). The episodes run in model mode
(``z ~ Bernoulli(t_hat or f_hat)``): the tables carry what clutter and T do to the detector,
and a grid of pipeline episodes would take hours here. The sweeps are lighter than
``litterlab calibrate``'s (:data:`SWEEP_SEEDS`, every :data:`SWEEP_STRIDE`-th stand-off), the
same for every cell, so cells compare with each other; the paper's world at its T is marked.

``litterlab figures --only claims_map --recompute --workers 2`` writes
``data/worlds/paper/results/claims_map.json`` (keyed by both worlds' detectors, the scene and
these settings).
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._util.io import atomic_write_text
from .._util.paths import weights_path
from ..detect.rules import DEFAULT_RULE, FIXED_RULES
from ..mapping.calibrate import SWEEP_TEMPERATURES, Sweep, tables_from_sweep
from ..world import worlds
from ..world.clutter import DEFAULT_DENSITY
from ..world.scene import Scene
from ..world.worlds import DEFAULT_WORLD
from .calibration import run_sweeps
from .episodes import EpisodeJob
from .runner import JsonLines, run_jobs
from .settings import MAX_DISTANCE
from .stats import never_as_inf, quartiles, ratio

#: The grid's rows: (world, clutter density in items per m²): the paper's bare floor, the seabed
#: at the default density and at twice it.
SETTINGS = (("paper", 0.0), ("seabed", DEFAULT_DENSITY), ("seabed", 0.04))
SWEEP_SEEDS = (0, 1)
SWEEP_STRIDE = 2
SEEDS = tuple(range(4))
SCENE = "scene1"
#: The curves of each cell: (label, planner, sensors, grid spacing or None for the default);
#: ``"active"`` is the world's active planner (eq. 6 as written).
RUNS = (
    ("active", "active", ("camera", "sonar"), None),
    ("lawnmower", "lawnmower", ("camera", "sonar"), None),
    ("fused", "active", ("camera", "sonar"), 3.0),
    ("sonar", "active", ("sonar",), 3.0),
    ("camera", "active", ("camera",), 3.0),
)
#: The grid's swept temperature columns (both detectors at that T).
TEMPERATURES = (1.0, 2.0, 3.0, 4.0)
#: The temperature column where each detector runs at the world's T (the paper's, inferred).
SHIPPED = "shipped"


def _temperatures() -> tuple:
    """The grid's temperature columns: the swept Ts for both detectors, then the worlds' T."""
    assert set(TEMPERATURES) <= set(SWEEP_TEMPERATURES)
    return (*TEMPERATURES, SHIPPED)


def claims_path() -> Path:
    """``data/worlds/paper/results/claims_map.json`` (the grid spans both worlds)."""
    return worlds.get(DEFAULT_WORLD).results / "claims_map.json"


def partial_path() -> Path:
    """The grid's finished episodes while it is recomputed (one JSON line each), for resuming."""
    return worlds.get(DEFAULT_WORLD).results / "claims_map.partial.jsonl"


def _key(temperatures: tuple) -> str:
    settings = (SETTINGS, SWEEP_SEEDS, SWEEP_STRIDE, SEEDS, RUNS, temperatures, MAX_DISTANCE, FIXED_RULES)
    h = hashlib.sha1(repr(settings).encode())
    for w in dict.fromkeys(w for w, _ in SETTINGS):
        h.update(repr(sorted(worlds.get(w).temperature.items())).encode() + worlds.get(w).planner.encode())
        for sensor in ("camera", "sonar"):
            path = weights_path(sensor, w)
            h.update(path.read_bytes() if path.is_file() else b"missing")
    h.update(json.dumps(Scene.paper(SCENE).to_dict(), sort_keys=True).encode())
    return h.hexdigest()


@dataclass(frozen=True)
class SweepJob:
    """The light §III-B sweep of one sensor in one world, on floors of one clutter density (a
    runner job)."""

    world: str
    density: float
    sensor: str

    def run(self) -> Sweep:
        return run_sweeps(
            self.sensor,
            SWEEP_SEEDS,
            progress=False,
            stride=SWEEP_STRIDE,
            clutter_density=self.density,
            world=self.world,
        )


def _sweep(job: SweepJob) -> Sweep:
    return job.run()


def cell_tables(sweeps: dict[str, Sweep], temperature: dict[str, float], rule: str) -> dict:
    """A cell's sensor tables: each sensor's light sweep (``sweeps[sensor]``) read at its
    temperature under ``rule``, binned at that T."""
    return {s: tables_from_sweep(sweeps[s].at(t, rule), t) for s, t in temperature.items()}


def _summary(job: EpisodeJob) -> dict:
    """What the grid keeps of an episode."""
    res = job.run()
    d = res.distance_all_found
    return {
        "distance_all_found": None if not math.isfinite(d) else round(float(d), 4),
        "n_found": res.n_found,
        "found_by_27": int((res.found_at <= 27.0).sum()),
    }


def run_claims(progress: bool = True, workers: int = 1, dask: str | None = None) -> dict:
    """Sweep every density, then run every cell's curves under each rule; the rows and the grid's
    settings. Both stages go through the runner (:func:`~.runner.run_jobs`); the episodes resume
    from :func:`partial_path` after an interruption."""
    temps = _temperatures()
    sweep_jobs = [SweepJob(w, d, s) for w, d in SETTINGS for s in ("camera", "sonar")]
    done = run_jobs(
        sweep_jobs, _sweep, workers=workers, dask=dask, progress=progress, desc="claims: sweeps", unit="sweep"
    )
    sweeps = {(j.world, j.density, j.sensor): sw for j, sw in zip(sweep_jobs, done, strict=True)}
    labels, jobs = [], []
    for rule in FIXED_RULES:
        for w, density in SETTINGS:
            wld = worlds.get(w)
            scene = _scene(w, density)
            for t in temps:
                per = {s: float(wld.temperature[s]) if t == SHIPPED else float(t) for s in ("camera", "sonar")}
                models = cell_tables({s: sweeps[w, density, s] for s in per}, per, rule)
                for label, planner, sensors, spacing in RUNS:
                    for seed in SEEDS:
                        cell = {"rule": rule, "world": w, "density": density, "temperature": t}
                        labels.append({**cell, "label": label, "seed": seed})
                        kw = (("spacing", spacing),) if spacing is not None else ()
                        jobs.append(
                            EpisodeJob.make(
                                scene,
                                wld.planner_for(planner),
                                models,
                                planner_kw=kw,
                                sensors=sensors,
                                rule=rule,
                                world=w,
                                seed=seed,
                                max_distance=MAX_DISTANCE,
                            )
                        )
    store = JsonLines(partial_path())
    summaries = run_jobs(
        jobs, _summary, store=store, workers=workers, dask=dask, progress=progress, desc="claims: episodes"
    )
    rows = [{**lab, **summ} for lab, summ in zip(labels, summaries, strict=True)]
    order = {t: k for k, t in enumerate(temps)}
    at = {st: k for k, st in enumerate(SETTINGS)}
    rows.sort(key=lambda r: _order(r, at, order))
    return {
        "key": _key(temps),
        "settings": [list(st) for st in SETTINGS],
        "temperatures": list(temps),
        "default": {"world": DEFAULT_WORLD, "temperature": dict(worlds.get(DEFAULT_WORLD).temperature)}
        | {"rule": DEFAULT_RULE},
        "rules": list(FIXED_RULES),
        "rows": rows,
    }


def _order(r: dict, at: dict, order: dict) -> tuple:
    """Sort key of a grid row: rule, setting, temperature, curve, seed."""
    return (FIXED_RULES.index(r["rule"]), at[r["world"], r["density"]], order[r["temperature"]], r["label"], r["seed"])


def _scene(world: str, density: float) -> Scene:
    """Scene 1 on a floor of natural clutter at ``density`` (none in the paper's world)."""
    d = Scene.paper(SCENE).to_dict()
    floor = d["seafloor"]
    seed = floor.get("clutter", {}).get("seed", 0)
    floor.pop("clutter", None)
    if density > 0:
        floor["clutter"] = {"density": density, "seed": seed}
    return worlds.get(world).scene(Scene.from_dict(d))


def load_claims(recompute: bool = False, progress: bool = True, workers: int = 1, dask: str | None = None) -> dict:
    """The cached grid (:func:`claims_path`); recomputed when asked, missing, corrupt or computed
    from other detectors, scene or settings."""
    path = claims_path()
    if not recompute and path.is_file():
        try:
            d = json.loads(path.read_text())
            if d.get("key") == _key(_temperatures()):
                return d
            print(f"litterlab: {path.name} was computed under other settings; recomputing", file=sys.stderr)
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as e:
            print(f"litterlab: {path} is corrupt ({e}); recomputing", file=sys.stderr)
    d = run_claims(progress, workers, dask)
    atomic_write_text(path, json.dumps(d, separators=(",", ":")))
    JsonLines(partial_path()).remove()
    return d


def claims_grid(d: dict, rule: str = DEFAULT_RULE) -> dict[str, np.ndarray]:
    """Per finding under ``rule``, the ratio of medians on the ((world, density), temperature)
    grid (NaN where neither curve's median finds all), and the lawnmower's median found by 27 m:
    arrays of shape (len(settings), len(temperatures))."""
    settings, temps = [tuple(st) for st in d["settings"]], d["temperatures"]
    cells: dict[tuple, list] = {}
    for r in d["rows"]:
        if r["rule"] == rule:
            cells.setdefault(((r["world"], r["density"]), r["temperature"], r["label"]), []).append(r)

    def med(dn: tuple, t: float, label: str) -> float:
        return quartiles(
            never_as_inf(
                np.nan if r["distance_all_found"] is None else r["distance_all_found"] for r in cells[dn, t, label]
            )
        )[1]

    shape = (len(settings), len(temps))
    out = {k: np.full(shape, np.nan) for k in ("active_vs_lawnmower", "fused_vs_best_single", "lawnmower_by_27")}
    for i, dn in enumerate(settings):
        for j, t in enumerate(temps):
            for key, x, base in (
                ("active_vs_lawnmower", med(dn, t, "active"), med(dn, t, "lawnmower")),
                ("fused_vs_best_single", med(dn, t, "fused"), min(med(dn, t, "sonar"), med(dn, t, "camera"))),
            ):
                out[key][i, j] = ratio(x, base) if np.isfinite(x) or np.isfinite(base) else np.nan
            out["lawnmower_by_27"][i, j] = float(np.median([r["found_by_27"] for r in cells[dn, t, "lawnmower"]]))
    return out
