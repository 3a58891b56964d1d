"""Pipeline-mode episodes side by side with model mode (calibrated tables), scene 1, both sensors,
in the paper's world (its detectors, tables and rule).

    .venv/bin/python benchmarks/pipeline_episodes.py [n_seeds]

Writes benchmarks/pipeline_episodes.json: per strategy and seed the distance at which all
objects were found in each mode, and where a pipeline episode's time went.
"""

import json
import statistics
import time
from pathlib import Path

from _readme import write_table

import litterlab as ll


def main(n_seeds: int = 3) -> None:
    scene = ll.Scene.paper("scene1")
    world = "paper"
    out = {
        "world": world,
        "tables": {s: ll.SensorModel.load(s, world=world).source for s in ("camera", "sonar")},
        "runs": [],
    }
    for seed in range(n_seeds):
        strategies = (
            ("active-informative", lambda: ll.ActivePlanner(utility="informative")),
            ("active-paper", lambda: ll.ActivePlanner(utility="paper")),
            ("lawnmower", ll.Lawnmower),
        )
        for name, make in strategies:
            for mode in ("model", "pipeline"):
                t = time.perf_counter()
                r = ll.run_episode(
                    scene, make(), measurement=mode, seed=seed, keep_map=False, max_distance=200.0, world=world
                )
                row = {
                    "strategy": name,
                    "mode": mode,
                    "seed": seed,
                    "distance_all_found": r.distance_all_found,
                    "n_found": r.n_found,
                    "distance": r.distance,
                    "end_reason": r.end_reason,
                    "wall_s": time.perf_counter() - t,
                    "timing": r.timing,
                    "n_samples": r.n_samples,
                }
                out["runs"].append(row)
                print(json.dumps(row), flush=True)
    for name in ("active-informative", "active-paper", "lawnmower"):
        for mode in ("model", "pipeline"):
            d = [r["distance_all_found"] for r in out["runs"] if r["strategy"] == name and r["mode"] == mode]
            out[f"median_{name}_{mode}"] = statistics.median(x if x == x else float("inf") for x in d)
    Path(__file__).with_name("pipeline_episodes.json").write_text(json.dumps(out, indent=1) + "\n")
    write_table(TABLE_START, TABLE_END, markdown_table(out))


def markdown_table(out: dict) -> str:
    """The README's table of one run (``pipeline_episodes.json``): model against pipeline mode."""

    def fmt(rows, key):
        vals = [r[key] for r in rows]
        return ", ".join("never" if v != v else f"{v:.1f}" for v in vals)

    lines = [
        "| strategy | model mode: all found at (m) | pipeline mode: all found at (m) | pipeline found | "
        "pipeline wall time (s) |",
        "| --- | --- | --- | --- | --- |",
    ]
    for name in ("active-informative", "active-paper", "lawnmower"):
        m = [r for r in out["runs"] if r["strategy"] == name and r["mode"] == "model"]
        p = [r for r in out["runs"] if r["strategy"] == name and r["mode"] == "pipeline"]
        lines.append(
            f"| {name} | {fmt(m, 'distance_all_found')} | {fmt(p, 'distance_all_found')} | "
            f"{', '.join(str(r['n_found']) for r in p)} of 11 | {fmt(p, 'wall_s')} |"
        )
    return "\n".join(lines)


TABLE_START = "<!-- pipeline-table: written by benchmarks/pipeline_episodes.py -->"
TABLE_END = "<!-- /pipeline-table -->"


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("n_seeds", nargs="?", type=int, default=3, help="seeds per strategy (default 3)")
    a = ap.parse_args()
    if not 1 <= a.n_seeds <= 100:
        ap.error(f"n_seeds must be in [1, 100], got {a.n_seeds}")
    main(a.n_seeds)
