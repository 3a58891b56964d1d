"""Does the map forget what it found? Per search (scene 1 by default), how often an object, once found
(some voxel of it past b_hi), falls back below b_lo, and how it ends.

    .venv/bin/python scripts/forgetting.py [--world paper|seabed] [--scene scene1|scene2|random-SEED] [--seeds 0,1,2]
        [--measurement pipeline|model] [--planner NAME] [--spacing 3] [--sensors camera,sonar]
        [--max-distance 150] [--sonar-rate 20]

The record counts an object found when it first passes b_hi and keeps it found; the belief does
not keep it. Each frame's miss multiplies a voxel's odds by (1 - t_hat) / (1 - f_hat), and a
pipeline detector's miss at one geometry repeats frame after frame, so a found object seen again
from where the detector misses it can fall to the clamp (README, "Under the expected-gain
utility"). Once a second of episode time this reads each found object's largest belief; a
*forgetting* is a found object's fall below b_lo (it counts again only after the object has been
back above b_hi). Prints one line per seed and the totals; writes nothing.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from _search import add_search_args, planner_name, planner_of, run_search, seeds_of, sensors_of

from litterlab.mapping.voxelmap import PAPER_BOUNDS, probability


class ForgetLog:
    """An episode observer that follows each found object's largest belief once a second.

    Parameters
    ----------
    bounds : (float, float)
        ``(b_lo, b_hi)``: a found object below ``b_lo`` is forgotten, above ``b_hi`` confirmed.
    """

    seconds = 0.0

    def __init__(self, bounds: tuple[float, float]):
        self.lo, self.hi = bounds
        self.found_mask: np.ndarray | None = None
        self.forgotten: np.ndarray | None = None
        self.events: np.ndarray | None = None
        self.seconds_forgotten: np.ndarray | None = None
        self.end_belief: np.ndarray | None = None

    def _reset(self, n: int) -> None:
        self.found_mask = np.zeros(n, bool)
        self.forgotten = np.zeros(n, bool)
        self.events = np.zeros(n, int)
        self.seconds_forgotten = np.zeros(n, int)

    def start(self, scene, *_a) -> None:
        self._reset(len(scene.objects))

    def sample(self, *_a) -> None: ...

    def decision(self, *_a) -> None: ...

    def found(self, tick, objects, distance, n_found) -> None:
        self.found_mask[np.asarray(objects, int)] = True

    def beliefs(self, vmap) -> np.ndarray:
        """Each object's largest voxel belief on ``vmap`` now (``b = 1 / (1 + exp(-l))`` of
        :meth:`~litterlab.mapping.voxelmap.VoxelMap.object_logodds`)."""
        return probability(vmap.object_logodds())

    def update(self, top: np.ndarray) -> None:
        """One reading of the objects' largest beliefs ``top``."""
        fell = self.found_mask & ~self.forgotten & (top < self.lo)
        self.events += fell
        self.forgotten = (self.forgotten | fell) & ~(top > self.hi)
        self.seconds_forgotten += self.forgotten

    def map(self, tick, vmap) -> None:
        self.update(self.beliefs(vmap))

    def close(self, tick, vmap) -> None:
        self.end_belief = self.beliefs(vmap)

    def row(self) -> dict:
        """What this search did with what it found."""
        found, end = self.found_mask, self.end_belief
        return {
            "found": int(found.sum()),
            "forgettings": int(self.events.sum()),
            "objects_forgotten": int((self.events > 0).sum()),
            "forgotten_at_end": int((found & (end < self.lo)).sum()),
            "below_b_hi_at_end": int((found & (end <= self.hi)).sum()),
            "seconds_forgotten": int(self.seconds_forgotten.sum()),
        }


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_search_args(ap, max_distance=150.0)
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated episode seeds")
    a = ap.parse_args(argv)
    sensors = sensors_of(ap, a)
    seeds = seeds_of(ap, a)
    name = planner_name(a)
    rows = []
    for seed in seeds:
        log = ForgetLog(PAPER_BOUNDS)
        res = run_search(a, sensors, planner_of(a), seed, log)
        done = res.distance_all_found if math.isfinite(res.distance_all_found) else None
        row = {"seed": seed, **log.row(), "all_found_at": done}
        rows.append(row)
        when = "" if done is None else f" (all at {done:.1f} m)"
        print(
            f"{a.world} {name} {'+'.join(sensors)} seed {seed}: found {row['found']} of {len(res.found_at)}{when}; "
            f"{row['forgettings']} forgettings of {row['objects_forgotten']} objects, "
            f"{row['seconds_forgotten']} object-seconds forgotten; at the end {row['forgotten_at_end']} "
            f"below b_lo, {row['below_b_hi_at_end']} at or below b_hi"
        )
    keys = ("forgettings", "objects_forgotten", "forgotten_at_end", "below_b_hi_at_end")
    print("totals:", ", ".join(f"{k} {sum(r[k] for r in rows)}" for k in keys))
    return rows


if __name__ == "__main__":
    main()
