"""The T fit's pipeline stage at other camera temperatures: is T_camera = 4 the pipeline's choice
too, or only the model stage's?

    .venv/bin/python scripts/camera_t_probe.py [--t-camera 1,2,5,6] [--t-sonar 18] [--workers 2]
        [--store logs/camera_t_probe.jsonl]

The declared fit (``litterlab infer-t``, :mod:`litterlab.experiments.temperature`) holds
T_camera at the model stage's choice in its pipeline stage and varies T_sonar only. This runs
that stage itself (:func:`~litterlab.experiments.temperature._stage`: the fit's curves, seeds, cap
and loss, on rendered frames, the detectors at each T and the tables calibrated at it) at other
T_camera, and prints each pair's medians, residuals and loss beside the fit's own row at that
T_sonar. It writes only its resumable episode log (``--store``); the fit and the shipped T are
left alone. About 15 min per two T_camera here (2 cores), plus the sonar-alone curve once per
T_sonar.
"""

from __future__ import annotations

import argparse

from litterlab.experiments import temperature as tf
from litterlab.experiments.runner import JsonLines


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


def probe(
    t_cameras: list[float], t_sonar: float, store: str | None = None, workers: int = 1, progress: bool = True
) -> list[dict]:
    """The fit's pipeline stage at ``(T_camera, t_sonar)`` for each of ``t_cameras``: its table
    rows (``T_camera``, ``T_sonar``, ``medians``, ``residuals``, ``loss``)."""
    pairs = [(t, t_sonar) for t in t_cameras]
    log = JsonLines(store) if store else None
    return tf._stage(pairs, tf.PIPELINE_MEASUREMENT, log, workers, progress, "camera T probe")["table"]


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-camera", type=_floats, default=[1.0, 2.0, 5.0, 6.0], help="comma-separated T_camera")
    ap.add_argument("--t-sonar", type=float, default=18.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--store", default=None, help="a JSON-lines episode log to resume from")
    a = ap.parse_args(argv)
    try:
        own = fit_row(a.t_sonar)
    except ValueError as e:
        ap.error(str(e))
    rows = probe(a.t_camera, a.t_sonar, a.store, a.workers)
    for row in [*rows, own]:
        d = {k: v["distance"] for k, v in row["medians"].items()}
        tag = "  (the fit's own row)" if row is own else ""
        print(f"T_camera {row['T_camera']:g}, T_sonar {row['T_sonar']:g}: loss {row['loss']:.3f}{tag}")
        print("   medians (m; 300 = never):", ", ".join(f"{k} {v:g}" for k, v in d.items()))
        print("   residuals:", ", ".join(f"{k} {v:+.3f}" for k, v in row["residuals"].items()))
    return rows


if __name__ == "__main__":
    main()
