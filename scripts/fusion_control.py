"""Does the camera change what fusion finds? Fused search against fused search with an
uninformative camera, and against the sonar alone, seed by seed.

    .venv/bin/python scripts/fusion_control.py [--world paper|seabed] [--seeds 0-9]
                                               [--measurement pipeline|model] [--max-distance M]

Scene 1, the 3 m grid, the world's planner (eq. 6 as written) and rule, as
``scene1_sensor_sets`` runs it. For each seed it runs three searches and prints the distance at
which each found everything:

- ``fused``: both sensors with the world's tables (the shipped experiment's episode);
- ``control``: both sensors, the camera's tables replaced by uninformative ones (t_hat = f_hat =
  0.5 in every bin), so its frames are never rendered and never update the map, but each camera
  sample still takes its random draw: the sonar sees the same frames, with the same speckle, as
  in ``fused``;
- ``sonar``: the sonar alone (its frames draw another stream).

``control`` equal to ``fused`` means the camera's measurements changed nothing; a gap between
``fused`` and ``sonar`` is then the sonar's own noise. Prints one line per seed and the medians;
writes nothing.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from litterlab.episode import run_episode
from litterlab.experiments.episodes import sensor_models
from litterlab.experiments.our_runs import SENSOR_SET_RUNS
from litterlab.mapping.sensor_models import SensorModel
from litterlab.world import worlds
from litterlab.world.scene import Scene

#: The fusion experiment's curves, from their one definition: the control is the fused curve.
RUNS = {r.label: r for r in SENSOR_SET_RUNS}
#: Its 3 m grid.
SPACING = RUNS["fused"].spacing


def uninformative(model: SensorModel) -> SensorModel:
    """``model``'s bins with t_hat = f_hat = 0.5: every look tells the map nothing."""
    half = np.full(model.shape, 0.5)
    return SensorModel(model.sensor, model.range_edges, model.bearing_edges, half, half)


def searches(world: str, seed: int, measurement: str, max_distance: float) -> dict[str, float]:
    """The three searches of one seed (module docstring): label -> distance to find all (inf: never)."""
    models = sensor_models(worlds.get(world).rule, world=world)
    runs = {
        "fused": (RUNS["fused"], models),
        "control": (RUNS["fused"], dict(models, camera=uninformative(models["camera"]))),
        "sonar": (RUNS["sonar"], models),
    }
    out = {}
    for label, (run, m) in runs.items():
        res = run_episode(
            Scene.paper("scene1"),
            run.make_planner(world),
            sensors=run.sensors,
            models=m,
            measurement=measurement,
            seed=seed,
            max_distance=max_distance,
            world=world,
            keep_map=False,
        )
        out[label] = res.distance_all_found
    return out


def _seeds(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="paper", choices=worlds.names())
    ap.add_argument("--seeds", default="0-9", help="a seed or a range, e.g. 10-19 (default 0-9)")
    ap.add_argument("--measurement", default="pipeline", choices=("pipeline", "model"))
    ap.add_argument("--max-distance", type=float, default=150.0)
    a = ap.parse_args(argv)
    rows = []
    for seed in _seeds(a.seeds):
        d = searches(a.world, seed, a.measurement, a.max_distance)
        rows.append(d)
        print(f"seed {seed}: " + ", ".join(f"{k} {v:.2f} m" for k, v in d.items()), flush=True)
    med = {k: float(np.median([r[k] for r in rows])) for k in rows[0]}
    same = sum(math.isclose(r["control"], r["fused"], abs_tol=0.01) for r in rows)  # never == never
    print("medians: " + ", ".join(f"{k} {v:.2f} m" for k, v in med.items()))
    print(f"control within 0.01 m of fused in {same} of {len(rows)} seeds")


if __name__ == "__main__":
    main()
