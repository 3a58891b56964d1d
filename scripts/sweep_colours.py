"""The camera's calibration sweeps with the target in each colour a scene gives its objects: what
the shipped ``t_hat``, measured on one colour per class, says of the others.

    .venv/bin/python scripts/sweep_colours.py [--world paper|seabed] [--stride 2] [--seeds 0,1,2,3]
        [--write DIR]

A sweep (:mod:`litterlab.experiments.calibration`) renders its lone target as object 0 of its
scene, and the simulator picks an object's albedo by its index
(:func:`~litterlab.sim.camera.object_albedo`): every sweep target is the red cube or the orange
sphere, while scene 1's objects come in four colours per class. ``scripts/scene_factors.py``
measured what that does: in the paper world a lone object of scene 1 seen from 2-4 m is detected
in 85 % of views painted as object 0 and in 52 % in its own colour. This reruns the camera's
sweeps (every ``--stride``-th stand-off, the shipped seeds) once per colour, every target in it
(``run_sweeps(paint=K)``, :data:`~litterlab.experiments.calibration.PAINTS`), and prints the
target-present frames' detection rate per range band (the world's rule at its T and, for
``"validated"``, at the shipped tables' threshold) for each colour, for the four pooled (what the
tables would be with the colours in the proportions of a scene that cycles through them), and for
the shipped sweep record. A what-if: it writes nothing, and the shipped tables stay as they are
(README "Why a search sees its objects less often than the tables say").

``--write DIR`` builds instead colour-faithful camera tables, a what-if for ``litterlab episode
--tables DIR`` and ``litterlab compare --tables DIR``: ``litterlab calibrate --sensor camera
--paint cycle --out DIR`` at ``--stride``, the k-th seed's target in its class's colour k mod 4,
so the shipped four seeds sweep each colour once (``meta["paint"]`` says so).
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np

from litterlab.detect.rules import FIXED_RULES
from litterlab.experiments.calibration import CALIBRATION_SEEDS, calibrate, output_paths, run_sweeps
from litterlab.mapping.calibrate import Sweep, sweep_path
from litterlab.mapping.sensor_models import SensorModel
from litterlab.world import worlds
from litterlab.world.scene import N_COLOURS

#: Range bands of the printed rates (m, slant range from the camera).
BANDS = (0.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)
COLOUR_NAMES = (("red cube", "orange sphere"), ("blue cube", "white sphere"))
COLOUR_NAMES += (("yellow cube", "pink sphere"), ("green cube", "cyan sphere"))


def present_hits(sweep: Sweep, world) -> tuple[np.ndarray, np.ndarray]:
    """Range and detection of ``sweep``'s target-present frames under ``world``'s rule at its T
    (``"validated"`` at the shipped camera tables' threshold)."""
    rule = worlds.get(world).rule
    threshold = None if rule in FIXED_RULES else SensorModel.load("camera", world=world).meta["threshold"]
    s = sweep.at(rule=rule, threshold=threshold)
    return s.ranges[s.present], s.detected[s.present]


def band_rates(r: np.ndarray, hit: np.ndarray) -> list[float]:
    """Detection rate per band of :data:`BANDS` (NaN where a band has no frame)."""
    out = []
    for lo, hi in itertools.pairwise(BANDS):
        k = (r >= lo) & (r < hi)
        out.append(float(hit[k].mean()) if k.any() else float("nan"))
    return out


def main(argv: list[str] | None = None) -> dict[str, list[float]]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="paper", choices=worlds.names())
    ap.add_argument("--stride", type=int, default=2, help="every stride-th stand-off distance (1: all)")
    ap.add_argument("--seeds", default=",".join(map(str, CALIBRATION_SEEDS)), help="the sweeps' seeds")
    ap.add_argument("--write", default=None, metavar="DIR", help="write colour-faithful camera tables into DIR")
    a = ap.parse_args(argv)
    if a.stride < 1:
        ap.error("--stride must be at least 1")
    try:
        seeds = [int(s) for s in a.seeds.split(",") if s]
    except ValueError:
        ap.error(f"--seeds {a.seeds!r}: comma-separated integers")
    if a.write:
        models = calibrate("camera", seeds, stride=a.stride, world=a.world, out=a.write, paint="cycle")
        for rule in models:
            print(f"  {rule}: {output_paths('camera', a.world, a.write)['tables'][rule]}")
        return {}
    out: dict[str, list[float]] = {}
    r_all, h_all = [], []
    for k in range(N_COLOURS):
        sweep = run_sweeps("camera", seeds=seeds, stride=a.stride, world=a.world, progress=False, paint=k)
        r, h = present_hits(sweep, a.world)
        out[" / ".join(COLOUR_NAMES[k])] = band_rates(r, h)
        r_all.append(r)
        h_all.append(h)
    out["the four pooled"] = band_rates(np.concatenate(r_all), np.concatenate(h_all))
    out["shipped record"] = band_rates(*present_hits(Sweep.load(sweep_path("camera", a.world)), a.world))
    head = "  ".join(f"{lo:g}-{hi:g} m" for lo, hi in itertools.pairwise(BANDS))
    print(f"{a.world} camera sweeps, target-present frames detected (stride {a.stride}), by range: {head}")
    for name, rates in out.items():
        print(f"  {name:<28}" + "  ".join(f"{100 * x:6.0f} %" for x in rates))
    return out


if __name__ == "__main__":
    main()
