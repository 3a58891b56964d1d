"""The T fit's pipeline stage at other camera temperatures: is T_camera = 4 the pipeline's choice
too, or only the model stage's?

    .venv/bin/python scripts/camera_t_probe.py [--t-camera 1,2,5,6] [--t-sonar 18] [--workers 2]
        [--shipped] [--store logs/camera_t_probe.jsonl]

The declared fit (``litterlab infer-t``, :mod:`litterlab.experiments.temperature`) holds
T_camera at the model stage's choice in its pipeline stage and varies T_sonar only. This runs
that stage itself (:func:`~litterlab.experiments.temperature._stage`: the fit's curves, seeds, cap
and loss, on rendered frames, the detectors at each T and the tables calibrated at it) at other
T_camera, and prints each pair's medians, residuals and loss beside the fit's own row at that
T_sonar. It writes only its resumable episode log (``--store``); the fit and the shipped T are
left alone. About 15 min per two T_camera here (2 cores), plus the sonar-alone curve once per
T_sonar.

``--shipped`` runs the shipped experiments' seeds instead of the fit's three
(``scene1_active_vs_lawnmower`` and ``scene1_sensor_sets``, 10 seeds) and compares with *their*
row: the same medians, residuals and loss computed from their cached episodes, at the paper's T.
At the paper's T_sonar the sonar-alone curve, which does not depend on T_camera, is taken from
that row instead of rerun. About 45 min per T_camera here.
"""

from __future__ import annotations

import argparse

from litterlab.experiments import temperature as tf
from litterlab.experiments.our_runs import Results, current_results
from litterlab.experiments.runner import JsonLines
from litterlab.world import worlds

#: The shipped experiments that run the fit's five curves, and the curves each holds.
SHIPPED = {"scene1_active_vs_lawnmower": ("active", "lawnmower"), "scene1_sensor_sets": ("fused", "sonar", "camera")}


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",") if v.strip()]


def fit_row(t_sonar: float) -> dict:
    """The committed fit's pipeline-stage row at ``t_sonar``; a T_sonar it did not run is a
    ``ValueError`` naming those it did."""
    table = tf.load_fit()["pipeline"]["table"]
    for row in table:
        if row["T_sonar"] == t_sonar:
            return row
    have = sorted({r["T_sonar"] for r in table})
    raise ValueError(f"the fit's pipeline stage has no row at T_sonar {t_sonar:g}; it has {have}")


def row_of(results: dict[str, Results]) -> tuple[tuple[int, ...], dict]:
    """The fit's row (medians, residuals, loss) of the shipped experiments' cached episodes
    (``results[name]`` for each of :data:`SHIPPED`), at the paper world's T, and their seeds."""
    medians, seeds = {}, set()
    for name, labels in SHIPPED.items():
        res = results[name]
        seeds.add(tuple(res.experiment.seeds))
        for label in labels:
            medians[label] = tf.medians_of([tf.summary_of(r) for r in res.episodes[label]])
    if len(seeds) != 1:
        raise ValueError(f"the shipped experiments ran different seeds: {sorted(seeds)}")
    t = worlds.get(tf.WORLD).temperature
    return seeds.pop(), tf.scored(t["camera"], t["sonar"], medians)


def shipped_row() -> tuple[tuple[int, ...], dict]:
    """:func:`row_of` the shipped caches (read, never recomputed: a stale one is a ``ValueError``)."""
    results = {}
    for name in SHIPPED:
        res = current_results(name, tf.WORLD)
        if res is None:
            raise ValueError(f"the shipped cache {name} is missing or stale; `litterlab figures --recompute` first")
        results[name] = res
    return row_of(results)


def probe(
    t_cameras: list[float],
    t_sonar: float,
    store: str | None = None,
    workers: int = 1,
    progress: bool = True,
    seeds: tuple[int, ...] | None = None,
    given: dict[str, dict[str, float]] | None = None,
) -> list[dict]:
    """The fit's pipeline stage at ``(T_camera, t_sonar)`` for each of ``t_cameras``, over
    ``seeds`` (default the fit's), the curves in ``given`` taken as given: its table rows
    (``T_camera``, ``T_sonar``, ``medians``, ``residuals``, ``loss``)."""
    pairs = [(t, t_sonar) for t in t_cameras]
    log = JsonLines(store) if store else None
    return tf._stage(pairs, tf.PIPELINE_MEASUREMENT, log, workers, progress, "camera T probe", seeds, given)["table"]


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--t-camera", type=_floats, default=[1.0, 2.0, 5.0, 6.0], help="comma-separated T_camera")
    ap.add_argument("--t-sonar", type=float, default=18.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument(
        "--shipped", action="store_true", help="the shipped experiments' 10 seeds, compared with their own row"
    )
    ap.add_argument("--store", default=None, help="a JSON-lines episode log to resume from")
    a = ap.parse_args(argv)
    seeds, given = None, None
    try:
        if a.shipped:
            seeds, own = shipped_row()
            if a.t_sonar == own["T_sonar"]:
                given = {"sonar": own["medians"]["sonar"]}
        else:
            own = fit_row(a.t_sonar)
    except ValueError as e:
        ap.error(str(e))
    rows = probe(a.t_camera, a.t_sonar, a.store, a.workers, seeds=seeds, given=given)
    whose = "the shipped experiments' own row" if a.shipped else "the fit's own row"
    note = "; the sonar alone from the shipped row" if given else ""
    print(f"seeds {', '.join(map(str, seeds or tf.SEEDS))}{note}")
    for row in [*rows, own]:
        d = {k: v["distance"] for k, v in row["medians"].items()}
        tag = f"  ({whose})" if row is own else ""
        print(f"T_camera {row['T_camera']:g}, T_sonar {row['T_sonar']:g}: loss {row['loss']:.3f}{tag}")
        print("   medians (m; 300 = never):", ", ".join(f"{k} {v:g}" for k, v in d.items()))
        print("   by 27 m:", ", ".join(f"{k} {v['by_27']:g}" for k, v in row["medians"].items()))
        print("   residuals:", ", ".join(f"{k} {v:+.3f}" for k, v in row["residuals"].items()))
    return rows


if __name__ == "__main__":
    main()
