"""Why does a search see its objects less often than the tables say? The gap split frame by frame.

    .venv/bin/python scripts/view_gap.py [--world paper|seabed] [--scene scene1|scene2|random-SEED]
        [--seeds 0,1,2] [--planner NAME] [--spacing 3] [--sensors camera,sonar]
        [--max-distance 150] [--sonar-rate 20] [--evidence frame|look]

``scripts/look_outcomes.py`` measured that in a pipeline search an object in view is hit on some
voxel less often than its voxels' ``t_hat`` (the paper world's sonar 8 % against 14 %). The
tables and the search ask two different questions. A calibration frame (:mod:`litterlab
.experiments.calibration`) counts only where the target's *centre* is in view and inside the
tables, and is a hit when a kept mask *overlaps the target's ground truth*; the map reads each
voxel, ``z = 1`` where its *centre* projects inside a kept mask, on every frame some voxel of the
object is in view in an informative bin. This runs the world's search in pipeline mode and, for
every sensor frame and every object with a voxel in view, records

* ``centre``: the object's centre in view and inside the tables (the sweeps' condition);
* ``shown``: the object has ground-truth pixels or cells in the frame at all;
* ``overlap``: a kept mask overlaps them (the sweeps' hit);
* ``voxel``: a voxel of the object in view is hit (the map's hit);
* ``t_centre``: ``t_hat`` of the bin of the object's centre where ``centre`` holds (NaN
  elsewhere), the sweeps' prediction of ``overlap``; and ``t_voxel``, the mean ``t_hat`` of the
  bins of its voxels in view.

Per sensor it prints these rates over all such frames, over those with the centre in view and
over those without, and the frames with the centre in view by range band: so the gap splits into
frames the sweeps never count (partial views), a search's geometries against the sweeps' (overlap
against ``t_centre``) and the map's per-voxel reading against the sweeps' overlap (voxel against
overlap). A diagnosis: it writes nothing, unless ``--save PATH`` asks for the records (with the
poses they were taken from) in an ``.npz``, for ``scripts/scene_factors.py --poses PATH``.
"""

from __future__ import annotations

import argparse
import itertools
from collections import defaultdict

import numpy as np
from _search import (
    add_search_args,
    all_found_text,
    object_ids,
    planner_name,
    planner_of,
    run_search,
    seeds_of,
    sensors_of,
)

from litterlab.episode.measurement import PipelineMeasurement
from litterlab.mapping.calibrate import table_extent
from litterlab.mapping.observe import mask_measurements

#: Columns of a record: frame, object, centre in view, shown, overlap, voxel hit, t_centre,
#: t_voxel, range of the centre (m), and the UUV's pose (x, y, z in m, yaw in rad), which
#: ``scripts/scene_factors.py --poses`` renders again.
COLUMNS = (
    *("frame", "object", "centre", "shown", "overlap", "voxel", "t_centre", "t_voxel", "range"),
    *("x", "y", "z", "yaw"),
)


class GapLog:
    """Collects, per sensor, one record (:data:`COLUMNS`) per pipeline frame and object in view."""

    def __init__(self) -> None:
        self.rows: dict[str, list[np.ndarray]] = defaultdict(list)
        self._frame = 0
        self._original = PipelineMeasurement.__call__

    def record(self, m: PipelineMeasurement, pose) -> None:
        """The records of ``m``'s last frame, taken from ``pose`` (nothing if no object in view)."""
        # the voxels this frame informed: the same query as in_view's, without counting a sample
        idx, bins = m.view.query(m.sensor, pose, m.reach, m.model, m._in_table)
        oid = object_ids(m.vmap)[idx]
        sel = oid >= 0
        if not sel.any():
            return
        self._frame += 1
        frame, mask = m.last["frame"], m.last["mask"]
        idx, bins, oid = idx[sel], bins[sel], oid[sel]
        z = mask_measurements(m.sensor, pose, m.centers[idx], mask)
        t_vox = m.model.flat_tp[bins]
        objs, inv = np.unique(oid, return_inverse=True)
        n = np.bincount(inv)
        voxel = np.bincount(inv, weights=z) > 0
        t_voxel = np.bincount(inv, weights=t_vox) / n
        centres = m.scene.object_centers()[objs]
        r, th = m.sensor.range_bearing(pose, centres)
        r_max, b_max = table_extent(m.sensor.name)
        centre = m.sensor.in_view(pose, centres) & (r <= r_max) & (np.abs(th) <= b_max)
        c_bin = np.minimum(m.model.bin_index(r, th), m.model.flat_tp.size - 1)
        t_centre = np.where(centre, m.model.flat_tp[c_bin], np.nan)
        truth = frame.instance[None] == objs[:, None, None]
        shown = truth.any(axis=(1, 2))
        overlap = (truth & mask[None]).any(axis=(1, 2)) if mask is not None else np.zeros(objs.size, bool)
        cols = [np.full(objs.size, self._frame), objs, centre, shown, overlap, voxel, t_centre, t_voxel, r]
        cols += [np.full(objs.size, pose.x), np.full(objs.size, pose.y), np.full(objs.size, pose.z)]
        cols.append(np.full(objs.size, pose.yaw))
        self.rows[m.sensor.name].append(np.stack(cols, axis=1).astype(float))

    def __enter__(self) -> GapLog:
        log = self

        def call(m: PipelineMeasurement, pose, rng: np.random.Generator) -> int:
            n = log._original(m, pose, rng)
            if n:
                log.record(m, pose)
            return n

        PipelineMeasurement.__call__ = call  # type: ignore[method-assign]
        return self

    def __exit__(self, *exc) -> None:
        PipelineMeasurement.__call__ = self._original  # type: ignore[method-assign]

    def table(self, name: str) -> np.ndarray:
        """All of ``name``'s records, (N, len(COLUMNS))."""
        return np.concatenate(self.rows[name]) if self.rows[name] else np.zeros((0, len(COLUMNS)))


def rates(rows: np.ndarray) -> dict[str, float]:
    """Over records ``rows``: their count and the shares shown, overlapped and hit on a voxel,
    beside the mean ``t_centre`` and ``t_voxel``."""
    c = {k: rows[:, i] for i, k in enumerate(COLUMNS)}
    if not len(rows):
        return {"n": 0}
    return {
        "n": len(rows),
        "shown": c["shown"].mean(),
        "overlap": c["overlap"].mean(),
        "voxel": c["voxel"].mean(),
        "t_centre": np.nanmean(c["t_centre"]) if np.isfinite(c["t_centre"]).any() else np.nan,
        "t_voxel": c["t_voxel"].mean(),
    }


def line(label: str, r: dict[str, float]) -> str:
    """One row of the printed table."""
    if not r["n"]:
        return f"    {label:<22} no frames"
    pct = "  ".join(f"{k} {100 * r[k]:5.1f} %" for k in ("shown", "overlap", "voxel", "t_centre", "t_voxel"))
    return f"    {label:<22} {r['n']:7.0f}  {pct}"


def main(argv: list[str] | None = None) -> dict[str, np.ndarray]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_search_args(ap, max_distance=150.0)
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated episode seeds")
    ap.add_argument("--save", default=None, help="write the records to this .npz (one array per sensor)")
    a = ap.parse_args(argv)
    a.measurement = "pipeline"
    sensors = sensors_of(ap, a)
    done = []
    with GapLog() as log:
        for seed in seeds_of(ap, a):
            res = run_search(a, sensors, planner_of(a), seed, None)
            done.append(all_found_text(res))
    print(f"{a.world} pipeline {planner_name(a)} {'+'.join(sensors)} ({a.evidence}), all found at: {', '.join(done)}")
    out = {}
    for name in sensors:
        rows = out[name] = log.table(name)
        centre = rows[:, 2] == 1
        print(f"  {name}: frame x object in view (informative voxel)")
        print(line("all", rates(rows)))
        print(line("centre in view", rates(rows[centre])))
        print(line("centre not in view", rates(rows[~centre])))
        r = rows[:, 8]
        edges = (0, 2, 4, 8, 12, 20, 30) if name == "sonar" else (0, 2, 3, 4, 5, 6, 8)
        for lo, hi in itertools.pairwise(edges):
            k = centre & (r >= lo) & (r < hi)
            print(line(f"centre in, {lo}-{hi} m", rates(rows[k])))
    if a.save:
        np.savez_compressed(a.save, columns=np.array(COLUMNS), world=a.world, scene=a.scene, **out)
        print(f"  records written to {a.save}")
    return out


if __name__ == "__main__":
    main()
