"""Why was this object found late? One object's evidence in one search, leg by leg and sensor by
sensor, and in pipeline mode what the camera's network made of the frames that showed it.

    .venv/bin/python scripts/object_evidence.py [--world paper|seabed] [--scene scene1|scene2|random-SEED]
        [--seed 0] [--object J] [--measurement pipeline|model] [--planner NAME] [--spacing 6]
        [--sensors camera,sonar] [--max-distance 150] [--sonar-rate 20] [--all] [--t-camera T]
        [--camera-weights PATH]

Runs the world's search (as ``scripts/decision_scores.py`` does) and follows object ``J`` (an
index into ``scene.objects``; by default the one found last, or one never found). After every
sensor sample it reads the object's largest voxel log-odds, ``l = log(b / (1 - b))``, which
eq. (1) moves by

    log[t_hat / f_hat]              on a detection,
    log[(1 - t_hat) / (1 - f_hat)]  on a miss,

and is clamped to ``[-6.9, 6.9]`` (b in [0.001, 0.999]). Per leg (the path to one waypoint) it
prints, for each sensor, how many samples moved ``l`` and by how much up and down, over what
range of distance to the object; in pipeline mode, for the camera, in how many frames the object
is in the image, in how many the network segmented it (its largest instance score there) and in
how many the rule kept it (the paper's: score at least 0.8). Then ``l`` at the leg's start and end
and its extremes.

``--all`` prints instead one line per object over the whole search: where it was found, the
camera frames that showed it (how near), segmented it (the scores' range and median) and kept it.
``--t-camera T`` runs the camera's detector at temperature T with the tables its shipped sweep
record gives at T (:func:`~litterlab.mapping.calibrate.tables_at`; T one of the recorded
:data:`~litterlab.mapping.calibrate.SWEEP_TEMPERATURES`), instead of the world's: a what-if beyond
the shipped fit. ``--camera-weights PATH`` runs another camera network (a what-if's, such as
``scripts/colour_whatif.py`` writes) at the world's T, or at ``--t-camera``, judged by the same
tables. A diagnosis: it writes nothing.
"""

from __future__ import annotations

import argparse
import math
from collections import defaultdict

import numpy as np
from _search import add_search_args, planner_of, run_search, sensors_of

from litterlab.experiments.our_runs import experiment_scene
from litterlab.mapping import SensorModel


class Evidence:
    """An episode observer that records, per sensor sample, every object's largest log-odds and,
    for camera frames, which objects were shown, segmented (best score) and kept by the rule."""

    seconds = 0.0

    def __init__(self) -> None:
        self.vmap = None
        self.leg = 0
        self.rows: list[dict] = []  # one per sample
        self.found_leg: dict[int, int] = {}
        self.waypoints: dict[int, tuple[float, float]] = {}

    def start(self, scene, *_a) -> None:
        self.scene = scene
        self.centers = np.array([o.center[:2] for o in scene.objects])
        self.prev = np.zeros(len(scene.objects))

    def map(self, tick, vmap) -> None:
        self.vmap = vmap

    def decision(self, tick, waypoint, score) -> None:
        self.leg += 1
        self.waypoints[self.leg] = (waypoint.x, waypoint.y)

    def found(self, tick, objects, distance, n_found) -> None:
        for j in np.asarray(objects, int):
            self.found_leg[int(j)] = self.leg

    def close(self, *_a) -> None: ...

    def sample(self, name, sensor, tick, pose, last) -> None:
        if self.vmap is None:  # the map is handed over at the first second's end
            return
        logodds = self.vmap.object_logodds()
        row = {
            "sensor": name,
            "leg": self.leg,
            "range": np.hypot(*(self.centers - (pose.x, pose.y)).T),
            "delta": logodds - self.prev,
            "logodds": logodds.copy(),
        }
        self.prev = row["logodds"]
        if "frame" in last and name == "camera":
            n = len(self.scene.objects)
            ids = last["frame"].instance
            row["shown"] = np.bincount(ids[ids >= 0], minlength=n)
            score = np.full(n, np.nan)
            for inst in last["instances"]:
                for j in np.unique(ids[inst.mask & (ids >= 0)]):
                    score[j] = np.fmax(score[j], inst.score)
            row["score"] = score
            kept = last["mask"]
            row["kept"] = np.bincount(ids[(ids >= 0) & kept], minlength=n) if kept is not None else np.zeros(n, int)
        self.rows.append(row)


def _span(values, digits: int = 1) -> str:
    return f"{min(values):.{digits}f}-{max(values):.{digits}f}"


def _camera_frames(rows: list[dict], j: int) -> dict:
    """Over the samples ``rows``: the camera frames that showed object ``j`` (how many, their
    distances), its scores in those that segmented it, and how many the rule kept it in."""
    shown = [r for r in rows if "shown" in r and r["shown"][j] > 0]
    scores = [float(r["score"][j]) for r in shown if np.isfinite(r["score"][j])]
    return {
        "shown": len(shown),
        "ranges": [float(r["range"][j]) for r in shown],
        "segmented": len(scores),
        "scores": scores,
        "kept": sum(int(r["kept"][j] > 0) for r in shown),
    }


def legs(ev: Evidence, j: int) -> list[dict]:
    """Object ``j``'s evidence per leg: for each sensor the samples that moved its log-odds (how
    many, total raise and lowering, their distances), the camera frames that showed it, and its
    log-odds at the leg's start and end and extremes."""
    by_leg: dict[int, list[dict]] = defaultdict(list)
    for r in ev.rows:
        by_leg[r["leg"]].append(r)
    out = []
    for leg, rows in sorted(by_leg.items()):
        d = {"leg": leg, "to": ev.waypoints.get(leg), "sensors": {}, "camera_frames": None}
        for name in dict.fromkeys(r["sensor"] for r in rows):
            moved = [r for r in rows if r["sensor"] == name and r["delta"][j] != 0]
            steps = np.array([r["delta"][j] for r in moved])
            d["sensors"][name] = {
                "moved": len(moved),
                "up": float(steps[steps > 0].sum()),
                "down": float(steps[steps < 0].sum()),
                "ranges": [float(r["range"][j]) for r in moved],
            }
        frames = _camera_frames(rows, j)
        d["camera_frames"] = frames if frames["shown"] else None
        ls = [float(r["logodds"][j]) for r in rows]
        d["logodds"] = (ls[0] - float(rows[0]["delta"][j]), ls[-1], min(ls), max(ls))
        out.append(d)
    return out


def report(ev: Evidence, j: int, found_at: float) -> list[dict]:
    """Print object ``j``'s evidence per leg (module docstring) and return it."""
    o = ev.scene.objects[j]
    when = f"found at {found_at:.1f} m on leg {ev.found_leg[j]}" if math.isfinite(found_at) else "never found"
    print(f"object {j}, a {o.cls} at ({o.center[0]:g}, {o.center[1]:g}): {when}")
    out = legs(ev, j)
    for d in out:
        if d["to"] is not None:
            print(f"  leg {d['leg']}: to ({d['to'][0]:g}, {d['to'][1]:g})")
        for name, s in d["sensors"].items():
            if s["moved"]:
                print(
                    f"  leg {d['leg']} {name}: {s['moved']} samples moved it, {s['up']:+.1f} / {s['down']:+.1f}, "
                    f"at {_span(s['ranges'])} m"
                )
        if (c := d["camera_frames"]) is not None:
            scores = f", scores {_span(c['scores'], 2)}" if c["scores"] else ""
            print(
                f"  leg {d['leg']} camera frames: shown in {c['shown']} (at {_span(c['ranges'])} m), segmented in "
                f"{c['segmented']}{scores}, kept by the rule in {c['kept']}"
            )
        start, end, lo, hi = d["logodds"]
        print(f"  leg {d['leg']} log-odds: {start:+.1f} -> {end:+.1f} (between {lo:+.1f} and {hi:+.1f})")
    return out


def per_object(ev: Evidence, found_at: np.ndarray) -> list[dict]:
    """Per object over the whole search (``--all``): its find, and the camera frames that showed,
    segmented and kept it (pipeline mode; none in model mode)."""
    frames = [r for r in ev.rows if "shown" in r]
    out = []
    for j, o in enumerate(ev.scene.objects):
        c = _camera_frames(frames, j)
        nearest = min(c["ranges"], default=math.nan)
        out.append(
            {
                "object": j,
                "cls": o.cls,
                "found_at": float(found_at[j]),
                "shown": c["shown"],
                "nearest": nearest,
                "scores": c["scores"],
                "kept": c["kept"],
            }
        )
    for d in out:
        when = f"found at {d['found_at']:.1f} m" if math.isfinite(d["found_at"]) else "never found"
        seen = f", from {d['nearest']:.1f} m" if d["shown"] else ""
        scores = f" at {_span(d['scores'], 2)} (median {np.median(d['scores']):.2f})" if d["scores"] else ""
        print(
            f"object {d['object']} ({d['cls']}): {when}; camera frames: shown in {d['shown']}{seen}, "
            f"segmented in {len(d['scores'])}{scores}, kept in {d['kept']}"
        )
    return out


def _camera_what_if(a: argparse.Namespace, sensors: tuple[str, ...]) -> tuple[dict | None, dict | None]:
    """``--t-camera`` and ``--camera-weights``: the camera's tables at that temperature (else the
    world's) and its detector, from those weights (else the shipped ones) at that temperature."""
    if a.t_camera is None and a.camera_weights is None:
        return None, None
    from litterlab.detect import load_detector
    from litterlab.mapping.calibrate import tables_at

    models = None
    if a.t_camera is not None:
        models = {"camera": tables_at("camera", a.t_camera, world=a.world)}
        if "sonar" in sensors:
            models["sonar"] = SensorModel.load("sonar", world=a.world)
    return models, {"camera": load_detector("camera", temperature=a.t_camera, path=a.camera_weights, world=a.world)}


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_search_args(ap, max_distance=150.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--object", type=int, default=None, help="object index (default: the last found)")
    ap.add_argument("--all", action="store_true", help="one line per object over the whole search")
    ap.add_argument("--t-camera", type=float, default=None, help="the camera's detector and tables at this T")
    ap.add_argument("--camera-weights", default=None, help="another camera network (.pt), judged by the same tables")
    a = ap.parse_args(argv)
    sensors = sensors_of(ap, a)
    for flag, value in (("--t-camera", a.t_camera), ("--camera-weights", a.camera_weights)):
        if value is not None and (a.measurement != "pipeline" or "camera" not in sensors):
            ap.error(f"{flag} needs --measurement pipeline and the camera among --sensors")
    try:  # a T the sweep records do not hold is refused by the sweep itself (Sweep.at)
        models, detectors = _camera_what_if(a, sensors)
    except ValueError as e:
        ap.error(str(e))
    n = len(experiment_scene(a.scene).objects)
    if a.object is not None and not 0 <= a.object < n:
        ap.error(f"--object {a.object}: the scene has objects 0-{n - 1}")
    ev = Evidence()
    res = run_search(a, sensors, planner_of(a), a.seed, ev, models=models, detectors=detectors)
    if a.all:
        return per_object(ev, res.found_at)
    j = a.object if a.object is not None else int(np.argmax(np.nan_to_num(res.found_at, nan=np.inf)))
    return report(ev, j, float(res.found_at[j]))


if __name__ == "__main__":
    main()
