"""What do the looks on an object say? Under ``--evidence look``, every finished look of each
sensor on a voxel inside an object: its frames, its outcome (the fraction that detected) and what
it added to the voxel's log-odds, pooled over the seeds.

    .venv/bin/python scripts/look_outcomes.py [--world paper|seabed] [--scene scene1|scene2|random-SEED]
        [--seeds 0,1,2] [--measurement pipeline|model] [--planner NAME] [--spacing 3]
        [--sensors camera,sonar] [--max-distance 150] [--sonar-rate 20]

A look of ``k`` hits in ``n`` frames from table bin ``c`` adds the mean of its frames' ratios,

    m = (k/n) log[t_hat_c / f_hat_c] + (1 - k/n) log[(1 - t_hat_c) / (1 - f_hat_c)],

so its outcome is ``k/n = (m - log_miss) / (log_hit - log_miss)``. Plain model mode draws every
frame of every voxel afresh at the table's ``t_hat``, so a long look's outcome sits near ``t_hat``
and adds about ``KL(t_hat || f_hat)``; a pipeline voxel is hit where the detector's mask covers
it, much alike frame after frame from one geometry. Per sensor this prints how many looks, their
frames (median), how their outcomes split (0, below ``t_hat`` of their bin, at or above it, 1),
and the log-odds they added, summed and per look; then the same for the looks on each object's
best voxel alone (its largest log-odds at the end of the search, the one the found rule reads).
Last, frame by frame, how often an object in view was hit on any of its voxels, and its best
voxel on itself, each beside the mean ``t_hat`` of their bins: the tables count an object
detected when any instance lies on it, and the map asks it of each voxel. A look ends when its
voxel leaves its bin or a sample misses it; looks still open at the end of the search count as
they stand. A diagnosis (README, "Counting looks, not frames"): it writes nothing, and runs with
``--evidence look`` always.
"""

from __future__ import annotations

import argparse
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

from litterlab.mapping.observe import SensorUpdate


class LookLog:
    """Collects each sensor's finished looks on object voxels: ``(n, outcome, t_hat, mean,
    best)``, ``best`` 1 on the voxel of its object's largest log-odds at the end of its search."""

    def __init__(self) -> None:
        self.looks: dict[str, list[np.ndarray]] = defaultdict(list)
        self.frames: dict[str, list[np.ndarray]] = defaultdict(list)  # this search's object frames
        self.hits: dict[str, list[np.ndarray]] = defaultdict(list)  # per search: hit rates, t_hat
        self._original = SensorUpdate.update

    def _record(self, su: SensorUpdate, idx: np.ndarray) -> None:
        """The looks of ``idx`` (object voxels whose look has frames) as they stand."""
        m = su.model
        c = su._bin[idx]
        miss, hit = m.log_ratio[c], m.log_ratio[c + m.n_flat]
        keep = (su._n[idx] > 0) & (hit != miss)  # a bin where t_hat = f_hat adds nothing either way
        if not keep.any():
            return
        idx, c, miss, hit = idx[keep], c[keep], miss[keep], hit[keep]
        outcome = (su._mean[idx] - miss) / (hit - miss)
        t_hat = m.flat_tp[c]
        name = type(su.sensor).__name__
        self.looks[name].append(np.stack([su._n[idx], outcome, t_hat, su._mean[idx], idx], axis=1))

    def __enter__(self) -> LookLog:
        log = self

        def update(su: SensorUpdate, idx: np.ndarray, bins: np.ndarray, z: np.ndarray) -> None:
            ids = object_ids(su.vmap)[idx]
            sel = ids >= 0
            obj = idx[sel]
            # a look ends where its voxel comes in another bin or after a sample that missed it
            ended = obj[(su._bin[obj] != bins[sel]) | (su._seen[obj] != su._sample - 1)]
            log._record(su, ended)
            m = su.model
            informative = m.log_ratio[bins] != m.log_ratio[bins + m.n_flat]
            k = sel & informative
            if k.any():  # this frame's object voxels: (frame, voxel, object, z, t_hat)
                log._frame += 1
                cols = [np.full(int(k.sum()), log._frame), idx[k], ids[k], z[k], m.flat_tp[bins[k]]]
                log.frames[type(su.sensor).__name__].append(np.stack(cols, axis=1).astype(float))
            log._original(su, idx, bins, z)
            log._live[id(su)] = su

        self._live: dict[int, SensorUpdate] = {}
        self._frame = 0
        self.best: set[int] = set()
        self._marked: dict[str, int] = {}
        SensorUpdate.update = update  # type: ignore[method-assign]
        return self

    def flush(self) -> None:
        """Count the looks still open (call after each search)."""
        for su in self._live.values():
            self._record(su, np.flatnonzero(object_ids(su.vmap) >= 0))
            # each object's voxel of the largest log-odds at the end: the one its found rule reads
            lo = su.vmap.logodds
            self.best.update(int(ix[np.argmax(lo[ix])]) for ix in su.vmap.object_voxels)
        for name, parts in self.looks.items():  # mark this search's looks on those voxels
            for k in range(self._marked.get(name, 0), len(parts)):
                parts[k] = np.column_stack([parts[k][:, :4], np.isin(parts[k][:, 4], list(self.best))])
            self._marked[name] = len(parts)
        for name, parts in self.frames.items():
            self.hits[name].append(hit_rates(np.concatenate(parts), self.best))
        self.frames.clear()
        self.best.clear()
        self._live.clear()

    def __exit__(self, *exc) -> None:
        SensorUpdate.update = self._original  # type: ignore[method-assign]


def hit_rates(frames: np.ndarray, best: set[int]) -> np.ndarray:
    """Over one search's frames ``(frame, voxel, object, z, t_hat)`` of object voxels in
    informative bins: per frame and object in view, was any of its voxels hit (and the mean
    ``t_hat`` of those voxels), and per frame that saw an object's best voxel, was that voxel hit
    (and its ``t_hat``). Returns ``[[object hits, their t_hat sum, count], [best voxel ...]]``."""
    _f, v, _j, z, t = frames.T
    key = np.unique(frames[:, [0, 2]], axis=0, return_inverse=True)[1].ravel()  # one per (frame, object)
    n = np.bincount(key)
    any_hit = np.bincount(key, weights=z) > 0
    t_obj = np.bincount(key, weights=t) / n
    on_best = np.isin(v, list(best))
    return np.array(
        [[any_hit.sum(), t_obj.sum(), n.size], [z[on_best].sum(), t[on_best].sum(), on_best.sum()]], dtype=float
    )


def summary(rows: np.ndarray) -> str:
    """One sensor's looks in a line."""
    n, outcome, t_hat, mean = rows[:, :4].T
    zero, one = outcome < 1e-9, outcome > 1 - 1e-9
    below = ~zero & ~one & (outcome < t_hat)
    above = ~zero & ~one & ~below
    parts = (("0", zero), ("<t", below), (">=t", above), ("1", one))
    split = ", ".join(f"{lab} {100 * k.mean():.0f} %" for lab, k in parts)
    return (
        f"{len(n)} looks, {np.median(n):.0f} frames each (median); outcome {split}; t_hat median "
        f"{np.median(t_hat):.2f}; added {mean.sum():+.0f} nats in all, {np.median(mean):+.2f} per look (median), "
        f"{mean[mean > 0].sum():+.0f} up and {mean[mean < 0].sum():+.0f} down"
    )


def main(argv: list[str] | None = None) -> dict[str, np.ndarray]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_search_args(ap, max_distance=150.0)
    ap.add_argument("--seeds", default="0,1,2", help="comma-separated episode seeds")
    a = ap.parse_args(argv)
    a.evidence = "look"
    sensors = sensors_of(ap, a)
    done = []
    with LookLog() as log:
        for seed in seeds_of(ap, a):
            res = run_search(a, sensors, planner_of(a), seed, None)
            log.flush()
            done.append(all_found_text(res))
    print(f"{a.world} {a.measurement} {planner_name(a)} {'+'.join(sensors)}, all found at: {', '.join(done)}")
    out = {name: np.concatenate(parts) for name, parts in log.looks.items()}
    for name, rows in out.items():
        print(f"  {name}: {summary(rows)}")
        best = rows[rows[:, 4] == 1]
        if len(best):
            print(f"  {name}, each object's best voxel only: {summary(best)}")
        h = np.sum(log.hits[name], axis=0)
        print(
            f"  {name}, per frame in view: the object hit (any voxel) in {100 * h[0, 0] / h[0, 2]:.0f} % of "
            f"{h[0, 2]:.0f} (its voxels' t_hat {100 * h[0, 1] / h[0, 2]:.0f} %), its best voxel in "
            f"{100 * h[1, 0] / h[1, 2]:.0f} % of {h[1, 2]:.0f} (t_hat {100 * h[1, 1] / h[1, 2]:.0f} %)"
        )
    return out


if __name__ == "__main__":
    main()
