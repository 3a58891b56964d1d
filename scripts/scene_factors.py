"""What in a scene makes its objects harder to see than the calibration sweeps' lone target? The
same views rendered with the scene's parts taken away one at a time.

    .venv/bin/python scripts/scene_factors.py [--world paper|seabed] [--scene scene1|scene2|random-SEED]
        [--sensor sonar|camera] [--ranges 4,12,20,30] [--views 8] [--seed 0] [--poses FILE.npz]

``scripts/view_gap.py`` measured that a search's frames overlap an object less often than the
``t_hat`` of the object centre's bin says, at the same range and bearing, and not because of the
map's per-voxel reading. A calibration sweep (:mod:`litterlab.experiments.calibration`) renders
one target alone, object 0 of its scene, on a floor of relief drawn in [0, 0.3] m (and, on the
seabed, natural clutter that keeps clear of it). A search renders eleven objects in clusters on
its scene's floor (scene 1: relief 0.3 m). Here, for every object of ``--scene`` and every range
band of ``--ranges`` (horizontal distance, m), ``--views`` poses at the scene's depth, the object
ahead at a bearing drawn within 80 % of the half fan (its centre in view and inside the tables),
and per pose one frame seed, each view is rendered in four versions of the scene:

* ``scene``: as the world has it (what a search sees);
* ``own colour``: the object without the others (no neighbour's echo, shadow or pixels), in the
  colour it has in the scene (its ``colour``, or the simulator's pick by its index there);
* ``alone``: the same, in the colour of object 0, as the shipped sweeps' lone target always is
  (the sonar's echo does not depend on the colour: for it the two are one);
* ``alone, flat``: and the floor's relief set to 0;
* ``alone, bare``: and, on a floor with clutter, the clutter taken away (relief kept).

Each frame is segmented by the world's detector; a view is a hit when a kept mask (the world's
rule at its tables' threshold, either litter class, as the pipeline keeps) overlaps the object's
ground truth, as the sweeps count it. Per band it prints each version's hit rate beside the mean
``t_hat`` of the views' centre bins, and then per object the ``scene`` and ``alone`` rates over
all bands, and each class's rates by aspect: the angle between the view and the nearest face
normal of an axis-aligned cube, 0 face-on to 45 corner-on (:func:`aspect`; a sphere, which has no
faces, is the control).

``--poses FILE`` takes the views from a search instead (``scripts/view_gap.py --save FILE``
records every frame and object in view with the pose): ``--views`` of its records with the
object's centre in view, per band of their range (slant, as the tables bin it), drawn at random
with ``--seed``; world and scene are the file's. So the search's own views are rendered again
alone and on a flat or bare floor, apart from the choice of views. A diagnosis: it writes nothing.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import math

import numpy as np
from _search import scene_name

from litterlab.detect import load_detector
from litterlab.detect.rules import FIXED_RULES, kept_mask
from litterlab.experiments.our_runs import experiment_scene
from litterlab.mapping.calibrate import table_extent
from litterlab.mapping.sensor_models import SensorModel
from litterlab.sim import render_camera, render_sonar
from litterlab.world import worlds
from litterlab.world.scene import N_COLOURS, Scene
from litterlab.world.sensors import Pose, make_sensor

#: The versions of the scene, in the order they are printed (module docstring).
VERSIONS = ("scene", "own colour", "alone", "alone, flat", "alone, bare")


def versions(scene: Scene, j: int) -> dict[str, Scene]:
    """Object ``j``'s versions of ``scene`` (:data:`VERSIONS`); a floor without clutter has no
    ``alone, bare`` of its own (it is ``alone``)."""
    obj = scene.objects[j]
    own = obj.colour if obj.colour is not None else j % N_COLOURS  # the simulator's pick in the scene
    alone = dataclasses.replace(scene, objects=[dataclasses.replace(obj, colour=None)])  # object 0's colour
    d = alone.to_dict()
    d["seafloor"] = {**d["seafloor"], "relief": 0.0}
    return {
        "scene": scene,
        "own colour": dataclasses.replace(scene, objects=[dataclasses.replace(obj, colour=own)]),
        "alone": alone,
        "alone, flat": Scene.from_dict(d),
        "alone, bare": alone.without_clutter(),
    }


def views(sensor, scene: Scene, j: int, lo: float, hi: float, n: int, rng: np.random.Generator) -> list[Pose]:
    """``n`` poses at ``scene``'s depth from which object ``j``'s centre lies ``lo``-``hi`` m away
    horizontally, in view and inside the tables, at a bearing within 80 % of the half fan."""
    centre = scene.object_centers()[j]
    r_max, b_max = table_extent(sensor.name)
    half = min(b_max, sensor.hfov / 2) * 0.8
    out: list[Pose] = []
    for _ in range(200 * n):
        if len(out) == n:
            break
        d, a, b = rng.uniform(lo, hi), rng.uniform(0, 2 * math.pi), rng.uniform(-half, half)
        pose = Pose(centre[0] - d * math.cos(a), centre[1] - d * math.sin(a), scene.depth, a - b)
        r, th = sensor.range_bearing(pose, centre[None])
        if r[0] <= r_max and abs(th[0]) <= b_max and sensor.in_view(pose, centre[None])[0]:
            out.append(pose)
    return out


def aspect(pose: Pose, centre: np.ndarray) -> float:
    """The angle (deg, 0-45) between the direction from an object's centre to the UUV and the
    nearest normal of a face of an axis-aligned cube there: 0 face-on, 45 corner-on."""
    az = math.degrees(math.atan2(pose.y - centre[1], pose.x - centre[0])) % 90.0
    return min(az, 90.0 - az)


#: Bands of :func:`aspect` (deg) the cubes' rates are printed by.
ASPECTS = (0.0, 15.0, 30.0, 45.01)


def search_views(path: str, sensor: str, edges: list[float], n: int, rng: np.random.Generator) -> dict:
    """From ``scripts/view_gap.py``'s records at ``path``: the world, the scene and, per band of
    range (slant) in ``edges``, up to ``n`` ``(object, pose)`` drawn from the records of
    ``sensor`` with the object's centre in view."""
    with np.load(path) as f:
        cols, rows = list(f["columns"]), f[sensor] if sensor in f else np.zeros((0, 13))
        world, scene = str(f["world"]), str(f["scene"])
    c = {k: rows[:, cols.index(k)] for k in cols}
    out = {}
    for b, (lo, hi) in enumerate(itertools.pairwise(edges)):
        k = np.flatnonzero((c["centre"] == 1) & (c["range"] >= lo) & (c["range"] < hi))
        pick = rng.choice(k, size=min(n, k.size), replace=False) if k.size else k
        out[b] = [(int(c["object"][i]), Pose(c["x"][i], c["y"][i], c["z"][i], c["yaw"][i])) for i in np.sort(pick)]
    return {"world": world, "scene": scene, "views": out}


def main(argv: list[str] | None = None) -> dict[str, np.ndarray]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", default="seabed", choices=worlds.names())
    ap.add_argument("--scene", type=scene_name, default="scene1", help="scene1, scene2 or random-SEED")
    ap.add_argument("--sensor", default="sonar", choices=("sonar", "camera"))
    ap.add_argument("--ranges", default=None, help="band edges, m (default sonar 4,12,20,30; camera 2,4,6,8)")
    ap.add_argument("--views", type=int, default=8, help="poses per object and band")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--poses", default=None, help="a search's records (scripts/view_gap.py --save) to take views from")
    a = ap.parse_args(argv)
    default = "4,12,20,30" if a.sensor == "sonar" else "2,4,6,8"
    try:
        edges = [float(x) for x in (a.ranges or default).split(",") if x]
    except ValueError:
        ap.error(f"--ranges {a.ranges!r}: comma-separated distances in m")
    if len(edges) < 2 or any(hi <= lo for lo, hi in itertools.pairwise(edges)):
        ap.error(f"--ranges {a.ranges!r}: at least two increasing distances")
    if a.views < 1:
        ap.error("--views must be at least 1")
    rng = np.random.default_rng(a.seed)
    taken = None
    if a.poses:
        try:
            taken = search_views(a.poses, a.sensor, edges, a.views, rng)
        except (OSError, KeyError, ValueError) as e:
            ap.error(f"--poses {a.poses!r}: not a scripts/view_gap.py --save file ({e})")
        a.world, a.scene = taken["world"], taken["scene"]
    w = worlds.get(a.world)
    scene = w.scene(experiment_scene(a.scene))
    sensor = make_sensor(a.sensor)
    det = load_detector(a.sensor, world=w)
    model = SensorModel.load(a.sensor, world=w)
    threshold = None if w.rule in FIXED_RULES else model.meta.get("threshold")  # as the pipeline's
    render = render_sonar if a.sensor == "sonar" else render_camera
    jobs = []  # band, object, pose
    for (b, (lo, hi)), j in itertools.product(enumerate(itertools.pairwise(edges)), range(len(scene.objects))):
        if taken is None:
            jobs += [(b, j, pose) for pose in views(sensor, scene, j, lo, hi, a.views, rng)]
        else:
            jobs += [(b, j, pose) for jj, pose in taken["views"][b] if jj == j]
    rows = []  # band, object, t_hat, a hit per version
    cached: dict[int, dict[str, Scene]] = {}
    for b, j, pose in jobs:
        scenes = cached.setdefault(j, versions(scene, j))
        seed = int(rng.integers(2**31))
        centre = scene.object_centers()[j]
        r, th = sensor.range_bearing(pose, centre[None])
        hits = []
        for name in VERSIONS:
            frame = render(scenes[name], pose, seed=seed, world=w)
            mask = kept_mask(det(frame.image), w.rule, threshold=threshold)
            own = 0 if name != "scene" else j  # the object's index in that version's scene
            hits.append(bool(mask is not None and (mask & (frame.instance == own)).any()))
        rows.append([b, j, float(model.tp(r, th)[0]), *hits, aspect(pose, centre)])
    out = np.array(rows, dtype=float).reshape(-1, 4 + len(VERSIONS))
    where = f"a search's views ({a.poses}), by range" if taken else "views by horizontal distance"
    print(f"{a.world} {a.scene} {a.sensor}: {where}, where a kept mask overlaps the object")
    print("    " + f"{'band':<10}{'views':>6}  " + "  ".join(f"{v:>11}" for v in VERSIONS) + f"  {'t_hat':>6}")
    for b, (lo, hi) in enumerate(itertools.pairwise(edges)):
        k = out[:, 0] == b
        if not k.any():
            print(f"    {lo:g}-{hi:g} m    no views")
            continue
        rates = "  ".join(f"{100 * out[k, 3 + i].mean():9.0f} %" for i in range(len(VERSIONS)))
        print(f"    {f'{lo:g}-{hi:g} m':<10}{k.sum():>6}  {rates}  {100 * out[k, 2].mean():4.0f} %")
    print("    per object, over all bands: scene / own colour / alone (t_hat)")
    for j, o in enumerate(scene.objects):
        k = out[:, 1] == j
        if k.any():
            s, c, al, t = (100 * out[k, i].mean() for i in (3, 4, 5, 2))
            print(f"      {j:2d} {o.cls:<6} {s:4.0f} % / {c:4.0f} % / {al:4.0f} %  ({t:.0f} %)")
    for cls in ("cube", "sphere"):
        of = np.array([scene.objects[int(j)].cls == cls for j in out[:, 1]], dtype=bool)
        if not of.any():
            continue
        print(f"    {cls}s by aspect (0 face-on, 45 corner-on), per band: share of views, scene / alone (t_hat)")
        for b, (lo, hi) in enumerate(itertools.pairwise(edges)):
            parts = []
            n = (of & (out[:, 0] == b)).sum()
            for a0, a1 in itertools.pairwise(ASPECTS):
                k = of & (out[:, 0] == b) & (out[:, -1] >= a0) & (out[:, -1] < a1)
                if k.any():
                    s, al, t = (100 * out[k, i].mean() for i in (3, 5, 2))
                    share = 100 * k.sum() / n
                    parts.append(f"{a0:.0f}-{a1:.0f} deg {share:3.0f} %: {s:3.0f} / {al:3.0f} % ({t:.0f} %)")
            if parts:
                print(f"      {f'{lo:g}-{hi:g} m':<9}" + "; ".join(parts))
    return {"rows": out}


if __name__ == "__main__":
    main()
