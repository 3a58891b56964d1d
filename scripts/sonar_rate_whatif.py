"""Does a slower sonar search better? The same search with the sonar sampled at other rates.

    .venv/bin/python scripts/sonar_rate_whatif.py [--world paper|seabed] [--scene scene1|random-SEED]
        [--planner NAME] [--spacing 3] [--sensors camera,sonar] [--seeds 0,1,2] [--rates 20,5,2]
        [--max-distance 150] [--measurement pipeline|model] [--workers 2]

The map's update counts every frame's outcome as independent (eq. 1), and the sonar samples at
20 Hz (paper §IV). A pipeline detector's misses at one geometry repeat frame after frame, so a
far object the vehicle passes without a hit sinks to the clamp (README, "Held-out random
layouts" and "Under the expected-gain utility"). Sampling the sonar less often leaves each
frame's evidence as the tables give it and counts fewer of the correlated frames: if the
overcounted misses are what holds a search back, a slower sonar should finish sooner. Runs each
seed at each ``--rates`` (Hz; each must divide the 60 Hz episode clock), the camera at its own
15 Hz, and prints the distance to find all and how many were found. A diagnosis, not a
setting: the shipped experiments sample the sonar at the paper's 20 Hz. Writes nothing.
"""

from __future__ import annotations

import argparse
import math

from _search import add_search_args, planner_name, planner_of, run_search, seeds_of, sensors_of, sonar_rate

from litterlab._util.parallel import map_unordered


def one(job: tuple[argparse.Namespace, tuple[str, ...], float, int]) -> dict:
    """One search at one sonar rate: its distance to find all (NaN: never) and objects found."""
    a, sensors, rate, seed = job
    res = run_search(argparse.Namespace(**{**vars(a), "sonar_rate": rate}), sensors, planner_of(a), seed, None)
    return {
        "rate": rate,
        "seed": seed,
        "all_found_at": res.distance_all_found,
        "found": res.n_found,
        "objects": len(res.found_at),
        "samples": dict(res.n_samples),
    }


def _outcome(row: dict) -> str:
    if math.isfinite(row["all_found_at"]):
        return f"{row['all_found_at']:.1f} m"
    return f"never ({row['found']} of {row['objects']})"


def _rates(text: str) -> tuple[float, ...]:
    return tuple(sonar_rate(r) for r in text.split(","))


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_search_args(ap, max_distance=150.0, rate=False)  # --rates sets it
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated episode seeds")
    ap.add_argument("--rates", type=_rates, default=(20.0, 5.0, 2.0), help="sonar rates, Hz (default 20,5,2)")
    ap.add_argument("--workers", type=int, default=1, help="processes (default 1)")
    a = ap.parse_args(argv)
    sensors, seeds = sensors_of(ap, a), seeds_of(ap, a)
    jobs = [(a, sensors, r, s) for r in a.rates for s in seeds]
    done = {}
    for i, (job, row) in enumerate(map_unordered(one, jobs, a.workers), 1):  # each as it finishes
        print(f"[{i}/{len(jobs)}] sonar at {row['rate']:g} Hz, seed {row['seed']}: {_outcome(row)}", flush=True)
        done[job[2:]] = row
    rows = [done[job[2:]] for job in jobs]  # in the jobs' order: rate by rate, seed by seed
    name = f"{a.world} {a.scene} {planner_name(a)} {'+'.join(sensors)} ({a.measurement})"
    for r in a.rates:
        mine = [x for x in rows if x["rate"] == r]
        text = ", ".join(_outcome(x) for x in mine)
        print(f"{name}, sonar at {r:g} Hz, seeds {a.seeds}: all found at {text}")
    return rows


if __name__ == "__main__":
    main()
