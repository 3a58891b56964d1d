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
sweeps (every ``--stride``-th stand-off, the shipped seeds) once per colour, the target painted
in it (the albedo of object 0 swapped for the time of the sweep, as ``scene_factors.py`` paints),
and prints the target-present frames' detection rate per range band (the world's rule at its T
and, for ``"validated"``, at the shipped tables' threshold) for each colour, for the four pooled
(what the tables would be with the colours in the proportions of a scene that cycles through
them), and for the shipped sweep record. A what-if: it writes nothing, and the shipped tables stay
as they are (README "Why a search sees its objects less often than the tables").

``--write DIR`` builds instead colour-faithful camera tables, a what-if for ``litterlab episode
--tables DIR`` and ``litterlab compare --tables DIR``: the k-th seed's sweeps (both classes) with
the target painted in its class's colour k mod 4, so the shipped four seeds sweep each colour
once, merged into one sweep record; the tables under every rule at the world's T, as ``litterlab
calibrate --out DIR`` writes them (the validated ones at the shipped threshold, copied beside
them: it was chosen on the validation split, whose objects come in every colour), with
``meta["world"]`` and ``meta["what_if"]`` saying what they are.
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np
from scene_factors import painted

from litterlab._util.io import atomic_write_text, ensure_folder
from litterlab.detect.rules import FIXED_RULES
from litterlab.detect.thresholds import threshold_at, threshold_path
from litterlab.experiments.calibration import CALIBRATION_SEEDS, output_paths, run_sweeps
from litterlab.mapping.calibrate import Sweep, sweep_path, tables_from_sweep
from litterlab.mapping.sensor_models import SensorModel
from litterlab.sim.camera import CUBE_COLOURS, SPHERE_COLOURS
from litterlab.world import worlds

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


def class_colour(k: int):
    """Object 0 of a scene in colour ``k`` of its class (a :func:`painted` colour)."""

    def colour(scene):
        return (CUBE_COLOURS if scene.objects[0].cls == "cube" else SPHERE_COLOURS)[k % len(CUBE_COLOURS)]

    return colour


def merged(sweeps: list[Sweep]) -> Sweep:
    """One sweep record of several of one sensor, temperature and rule, frames in order."""
    first = sweeps[0]

    def cat(get):
        return np.concatenate([get(s) for s in sweeps])

    return Sweep(
        first.sensor,
        cat(lambda s: s.ranges),
        cat(lambda s: s.bearings),
        cat(lambda s: s.present),
        cat(lambda s: s.detected),
        [x for s in sweeps for x in s.seeds],
        first.temperature,
        {key: cat(lambda s, key=key: s.detected_at[key]) for key in first.detected_at},
        first.rule,
        {t: cat(lambda s, t=t: s.confidence_at[t]) for t in first.confidence_at},
        first.threshold,
    )


def write_tables(world: str, seeds: list[int], stride: int, out: str) -> dict[str, SensorModel]:
    """Colour-faithful camera tables for ``world`` in folder ``out`` (module docstring)."""
    w = worlds.get(world)
    t = float(w.temperature["camera"])
    files = output_paths("camera", w, out)
    ensure_folder(files["sweep"])
    parts = []
    for k, seed in enumerate(seeds):
        with painted(class_colour(k)):
            parts.append(run_sweeps("camera", seeds=(seed,), stride=stride, world=w, progress=True))
    sweep = merged(parts)
    models = {rule: tables_from_sweep(sweep.at(t, rule), t) for rule in FIXED_RULES}
    tau = threshold_at("camera", w, t)
    if tau is not None:
        models["validated"] = tables_from_sweep(sweep.at(t, "validated", tau), t)
        atomic_write_text(files["threshold"], threshold_path("camera", w).read_text())
    what = f"camera sweeps, seed k's target in its class's colour k mod 4 (scripts/sweep_colours.py), stride {stride}"
    sweep.save(files["sweep"])
    for rule, model in models.items():
        model.meta["world"] = w.name
        model.meta["what_if"] = what
        model.save(files["tables"][rule])
    return models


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
        models = write_tables(a.world, seeds, a.stride, a.write)
        for rule in models:
            print(f"  {rule}: {output_paths('camera', a.world, a.write)['tables'][rule]}")
        return {}
    out: dict[str, list[float]] = {}
    r_all, h_all = [], []
    for k in range(len(CUBE_COLOURS)):
        with painted(class_colour(k)):
            sweep = run_sweeps("camera", seeds=seeds, stride=a.stride, world=a.world, progress=False)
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
