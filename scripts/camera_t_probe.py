"""The T fit's pipeline stage at other camera temperatures: is T_camera = 4 the pipeline's choice
too, or only the model stage's?

    .venv/bin/python scripts/camera_t_probe.py [--t-camera 1,2,5,6] [--t-sonar 18] [--workers 2]
        [--store logs/camera_t_probe.jsonl]

The declared fit (``litterlab infer-t``, :mod:`litterlab.experiments.temperature`) holds
T_camera at the model stage's choice in its pipeline stage and varies T_sonar only. This runs
the same stage — the fit's curves, seeds, cap and loss, on rendered frames, the detectors at
each T and the tables calibrated at it (:func:`~litterlab.experiments.temperature._jobs`) — at
other T_camera, and prints each pair's medians, residuals and loss beside the fit's own row at
that T_sonar. The sonar-alone curve does not depend on T_camera, so its median is the fit's. It
writes only its resumable episode log (``--store``); the fit and the shipped T are left alone.
About 15 min per two T_camera here (2 cores).
"""

from __future__ import annotations

import argparse
import json

from litterlab.experiments import temperature as tf
from litterlab.experiments.runner import JsonLines, run_jobs


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",") if v.strip()]


def probe(
    t_cameras: list[float], t_sonar: float, store: str | None = None, workers: int = 1, progress: bool = True
) -> list[dict]:
    """Per T_camera, the fit's pipeline-stage row at ``(T_camera, t_sonar)``: ``T_camera``,
    ``T_sonar``, ``medians``, ``residuals``, ``loss`` and each curve's per-seed records."""
    fit = json.loads(tf.fit_path().read_text())
    own = [r for r in fit["pipeline"]["table"] if r["T_sonar"] == t_sonar]
    if not own:
        have = sorted({r["T_sonar"] for r in fit["pipeline"]["table"]})
        raise ValueError(f"the fit's pipeline stage has no row at T_sonar {t_sonar:g}; it has {have}")
    sonar = own[0]["medians"]["sonar"]
    pairs = [(t, t_sonar) for t in t_cameras]
    items = [it for it in tf._jobs(pairs, tf.PIPELINE_MEASUREMENT) if it[0] != "sonar"]
    recs = run_jobs(
        [job for *_, job in items],
        tf._summary,
        store=JsonLines(store) if store else None,
        workers=workers,
        progress=progress,
        desc="camera T probe",
    )
    by: dict[tuple[str, float], list[dict]] = {}
    for (label, (tc, _ts), _seed, _job), rec in zip(items, recs, strict=True):
        by.setdefault((label, tc), []).append(rec)
    rows = []
    for tc, ts in pairs:
        labels = [lab for lab in tf.CURVES if lab != "sonar"]
        m = {
            lab: {"distance": tf._median_distance(by[lab, tc]), "by_27": tf._median_count(by[lab, tc])}
            for lab in labels
        }
        m["sonar"] = sonar
        r = tf.residuals(m)
        rows.append(
            {
                "T_camera": tc,
                "T_sonar": ts,
                "medians": m,
                "residuals": r,
                "loss": sum(x * x for x in r.values()),
                "episodes": {lab: by[lab, tc] for lab in labels},
            }
        )
    return rows


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-camera", type=_floats, default=[1.0, 2.0, 5.0, 6.0], help="comma-separated T_camera")
    ap.add_argument("--t-sonar", type=float, default=18.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--store", default=None, help="a JSON-lines episode log to resume from")
    a = ap.parse_args(argv)
    try:
        rows = probe(a.t_camera, a.t_sonar, a.store, a.workers)
    except ValueError as e:
        ap.error(str(e))
    fit = json.loads(tf.fit_path().read_text())
    own = next(r for r in fit["pipeline"]["table"] if r["T_sonar"] == a.t_sonar)
    for row in [*rows, {**own, "episodes": None}]:
        d = {k: v["distance"] for k, v in row["medians"].items()}
        tag = "" if row["episodes"] is not None else "  (the fit's own row)"
        print(f"T_camera {row['T_camera']:g}, T_sonar {row['T_sonar']:g}: loss {row['loss']:.3f}{tag}")
        print("   medians (m; 300 = never):", ", ".join(f"{k} {v:g}" for k, v in d.items()))
        print("   residuals:", ", ".join(f"{k} {v:+.3f}" for k, v in row["residuals"].items()))
    return rows


if __name__ == "__main__":
    main()
