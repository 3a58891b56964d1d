"""What the planner weighed at each decision of one search: the best candidates' scores,
split into their terms, where the chosen view's value lies, and the best view from chosen spots.

    .venv/bin/python scripts/decision_scores.py [--world paper|seabed] [--scene scene1|scene2|random-SEED] [--seed 0]
        [--measurement pipeline|model] [--planner active-paper|active|active-gain|active-h2]
        [--spacing 6] [--sensors camera,sonar] [--max-distance 64] [--top 6] [--at 11,24 --at 5,24]
        [--light-sweep] [--sonar-rate 20]

Runs the world's active search on scene 1 (6 m grid, both sensors: as ``scene1_active_vs_lawnmower``
runs it; ``--spacing 3`` and ``--sensors`` as ``scene1_sensor_sets``; ``--scene random-101`` on a
held-out layout, as ``held_out_101`` runs it) and, after each waypoint
choice, prints the ``--top`` candidates by score with its terms: for eq. (6) (``active-paper``,
``active``)

    score = sum over the view of [ h(b_i) + alpha I(b_lo <= b_i <= b_hi) ]   (eq. 6)

as its two sums, for ``active-gain`` the exploitation sum and each sensor's expected entropy
reduction over its own informative view. Then the chosen view's value split by where it lies (on or
next to litter, on clutter, elsewhere), the belief of each object the map does not hold past b_hi
now (its voxels' largest b; one found and since forgotten included), and, for each ``--at x,y``,
the best heading from there. A planner of horizon 2 or more (``active-h2``) is scored by the best
sequence starting at each candidate (:func:`~litterlab.planning.beam.sequence_scores`): each of the
top candidates by its first step also shows that sequence total, and the chosen one its rank by the
first step. ``--light-sweep`` runs on the tables the ``claims_map`` grid learns from its light
sweeps (:class:`~litterlab.experiments.claims.SweepJob`, the world's first clutter setting there)
at the world's T under its rule, in model mode, instead of the shipped ones. Writes nothing.

The README's traces: the seabed's empty second leg, ``--world seabed --seed 0``; the
``active-gain`` stall on the 3 m grid, ``--world seabed --planner active-gain --spacing 3
--max-distance 40``; the horizon-2 lag, ``--world paper --measurement model --planner active-h2
--max-distance 40``; the claims grid's stall at the paper's T, ``--world paper --measurement model
--light-sweep --max-distance 150``; the held-out layouts' corner-to-corner searches, ``--world
paper --scene random-101 --max-distance 150`` (and ``random-105``).
"""

from __future__ import annotations

import argparse

import numpy as np
from _search import add_search_args, planner_of, run_search, sensors_of

from litterlab.mapping.voxelmap import binary_entropy, probability
from litterlab.planning.beam import sequence_scores
from litterlab.world import worlds

#: Where a view's value can lie (:meth:`DecisionLog.places`).
PLACES = ("litter", "clutter", "elsewhere")


class DecisionLog:
    """An episode observer that prints the planner's score terms at every decision of ``planner``."""

    seconds = 0.0

    def __init__(self, planner, top: int = 6, at: tuple[tuple[float, float], ...] = ()):
        self.planner, self.top, self.at = planner, top, at
        self.vmap = None
        self.scene = None
        self.rows: list[dict] = []

    def start(self, scene, *_a) -> None:
        self.scene = scene

    def sample(self, *_a) -> None: ...

    def found(self, *_a) -> None: ...

    def close(self, *_a) -> None: ...

    def map(self, tick, vmap) -> None:
        self.vmap = vmap

    def terms(self) -> list[tuple[str, object, np.ndarray]]:
        """Per candidate, the score's terms on the map now, as ``(name, view, per-voxel value)``;
        each term's per-candidate sum is ``view.scores(value)`` and the terms add up to the score.

        Eq. (6) (utilities ``paper``, ``informative``): the entropy and the exploitation, the
        latter the planner's own per-voxel value (:meth:`ActivePlanner.values`) less the entropy.
        ``gain``: the exploitation (its ``values``) and, per sensor, the expected entropy
        reduction over that sensor's informative view."""
        pl, vmap = self.planner, self.vmap
        values = pl.values(vmap)
        if pl.utility == "gain":
            gains = [
                (f"gain {name}", own, vmap.blockwise(lambda b, look=look: pl.gain_values(b, look)))
                for name, (own, look) in pl.gain_views.items()
            ]
            return [("exploitation", pl.fov, values), *gains]
        entropy = vmap.blockwise(binary_entropy)
        return [("entropy", pl.fov, entropy), ("exploitation", pl.fov, values - entropy)]

    def places(self) -> dict[str, np.ndarray]:
        """Per voxel, where it lies: ``litter`` (inside or next to an object's voxels), ``clutter``
        (over a clutter item's footprint, not litter), ``elsewhere``."""
        from scipy import ndimage

        vmap = self.vmap
        litter = ndimage.binary_dilation(vmap.occupied.reshape(vmap.shape), structure=np.ones((3, 3, 3), bool))
        gx, gy = np.meshgrid(vmap.xs, vmap.ys)
        under = np.zeros(gx.shape, dtype=bool)
        for item in self.scene.clutter:
            under |= np.hypot(gx - item.center[0], gy - item.center[1]) <= item.size / 2 + vmap.res
        clutter = np.broadcast_to(under, vmap.shape) & ~litter
        litter, clutter = litter.ravel(), clutter.ravel()
        return {"litter": litter, "clutter": clutter, "elsewhere": ~(litter | clutter)}

    def decision(self, tick, wp, score) -> None:
        s, c = self.planner.last_scores, self.planner.candidates
        terms = self.terms()
        sums = {name: view.scores(value) for name, view, value in terms}
        seq = None
        if self.planner.horizon > 1:  # what the planner chose by: the best sequence from each candidate
            seq = sequence_scores(self.planner, self.vmap, self.planner.values(self.vmap), s)
        row = {"tick": tick, "chosen": (wp.x, wp.y, wp.yaw), "top": [], "at": [], "places": {}, "unfound": {}}
        print(f"decision {len(self.rows) + 1} (tick {tick}): to ({wp.x:g}, {wp.y:g}), yaw {wp.yaw:.2f}")
        names = " + ".join(sums)
        for i in np.argsort(-s)[: self.top]:
            parts = {n: float(v[i]) for n, v in sums.items()}
            row["top"].append((tuple(c[i]), float(s[i]), parts))
            after = ""
            if seq is not None:  # aligned with "top": the best sequence from each (-inf: none left in the beam)
                row.setdefault("sequences", []).append(float(seq[i]))
                after = "; no sequence from here left in the beam"
                if np.isfinite(seq[i]):
                    after = f"; best sequence from here {seq[i]:.0f}"
            print(
                f"   ({c[i, 0]:g}, {c[i, 1]:g}, {c[i, 2]:.2f}): {s[i]:.0f} = "
                + " + ".join(f"{v:.0f}" for v in parts.values())
                + after
            )
        chosen = int(np.argmin(np.abs(c - np.array([wp.x, wp.y, wp.yaw])).sum(axis=1)))
        if seq is not None:
            row["chosen_rank"] = int((s > s[chosen]).sum()) + 1
            row["chosen_sequence"] = float(seq[chosen])
            print(
                f"   chosen: {row['chosen_rank']} by its first step ({s[chosen]:.0f}), "
                f"its best sequence {seq[chosen]:.0f}"
            )
        where = self.places()
        for name, view, value in terms:
            m = view.members(chosen)
            row["places"][name] = {p: float(value[m][where[p][m]].sum()) for p in PLACES}
        print(
            f"   chosen view's {names} by place: "
            + "; ".join(f"{n}: " + ", ".join(f"{p} {v:.0f}" for p, v in d.items()) for n, d in row["places"].items())
        )
        top = probability(self.vmap.object_logodds())  # each object's largest b
        found = self.vmap.found(self.planner.bounds[1])
        for j in np.flatnonzero(~found):
            row["unfound"][int(j)] = float(top[j])
        if row["unfound"]:
            beliefs = ", ".join(f"{j}: {v:.3f}" for j, v in row["unfound"].items())
            print(f"   not past b_hi on the map now, found and forgotten ones included (object: largest b): {beliefs}")
        for x, y in self.at:
            here = np.flatnonzero((np.abs(c[:, 0] - x) < 1e-6) & (np.abs(c[:, 1] - y) < 1e-6))
            if here.size:
                j = here[np.argmax(s[here])]
                row["at"].append(((x, y), float(s[j])))
                print(
                    f"   best from ({x:g}, {y:g}): yaw {c[j, 2]:.2f}, {s[j]:.0f} = "
                    + " + ".join(f"{v[j]:.0f}" for v in sums.values())
                )
        self.rows.append(row)


def light_sweep_tables(world: str, sensors: tuple[str, ...]) -> dict:
    """The tables the ``claims_map`` grid runs ``world``'s shipped-T cell with: its light sweep of
    each sensor (the world's first clutter density there), read at the world's T under its rule
    (a fixed rule; a world whose rule is validated is read under the paper's, as the grid does)."""
    from litterlab.detect.rules import FIXED_RULES
    from litterlab.experiments.claims import SETTINGS, SweepJob, cell_tables

    w = worlds.get(world)
    density = next(d for name, d in SETTINGS if name == w.name)
    rule = w.rule if w.rule in FIXED_RULES else "paper"
    per = {s: float(w.temperature[s]) for s in sensors}
    out = cell_tables({s: SweepJob(w.name, density, s).run() for s in sensors}, per, rule)
    for s in sensors:
        print(f"{s}: the claims grid's light sweep at T = {per[s]:g}, rule {rule}: {out[s]}")
    return out


def _point(text: str) -> tuple[float, float]:
    x, y = (float(v) for v in text.split(","))
    return x, y


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_search_args(ap, max_distance=64.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--top", type=int, default=6)
    ap.add_argument("--at", type=_point, action="append", default=[], help="x,y: also print the best view from here")
    ap.add_argument("--light-sweep", action="store_true", help="the claims grid's light-sweep tables (model mode)")
    a = ap.parse_args(argv)
    sensors = sensors_of(ap, a)
    planner = planner_of(a)
    if not hasattr(planner, "utility"):
        ap.error(f"{a.planner!r}: an active planner is needed (a lawnmower has no scores)")
    if planner.travel != "none":
        ap.error(f"{a.planner!r}: a planner without travel cost is needed (its score is its terms' sum)")
    if a.light_sweep and a.measurement != "model":
        ap.error("--light-sweep: the claims grid's tables are read in model mode (--measurement model)")
    models = light_sweep_tables(a.world, sensors) if a.light_sweep else None
    log = DecisionLog(planner, a.top, tuple(a.at))
    res = run_search(a, sensors, planner, a.seed, log, models=models)
    print("found at (m):", ", ".join("-" if not np.isfinite(d) else f"{d:.1f}" for d in res.found_at))
    return log.rows


if __name__ == "__main__":
    main()
