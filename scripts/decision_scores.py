"""What eq. (6) weighed at each decision of one scene-1 search: the best candidates' scores,
split into the frustum's entropy and the exploitation term, and the best view from chosen spots.

    .venv/bin/python scripts/decision_scores.py [--world paper|seabed] [--seed 0]
        [--measurement pipeline|model] [--planner active-paper] [--max-distance 64] [--top 6]
        [--at 11,24 --at 5,24]

Runs the world's active search on scene 1 (6 m grid, both sensors; as ``scene1_active_vs_lawnmower``
runs it) and, after each waypoint choice, prints the ``--top`` candidates by score with

    score = sum over the view of [ h(b_i) + alpha I(b_lo <= b_i <= b_hi) ]   (eq. 6)

as its two sums, then, for each ``--at x,y``, the best heading from there. Writes nothing. The
README's trace of the seabed's empty second leg is ``--world seabed --seed 0``.
"""

from __future__ import annotations

import argparse

import numpy as np

from litterlab.episode import run_episode
from litterlab.mapping.voxelmap import binary_entropy
from litterlab.planning import make_planner
from litterlab.world import worlds
from litterlab.world.scene import Scene


class DecisionLog:
    """An episode observer that prints eq. (6)'s terms at every decision of ``planner``."""

    seconds = 0.0

    def __init__(self, planner, top: int = 6, at: tuple[tuple[float, float], ...] = ()):
        self.planner, self.top, self.at = planner, top, at
        self.vmap = None
        self.rows: list[dict] = []

    def start(self, *_a) -> None: ...

    def sample(self, *_a) -> None: ...

    def found(self, *_a) -> None: ...

    def close(self, *_a) -> None: ...

    def map(self, tick, vmap) -> None:
        self.vmap = vmap

    def terms(self) -> tuple[np.ndarray, np.ndarray]:
        """Per candidate, eq. (6)'s entropy sum and exploitation sum over its view, on the map now:
        the planner's own per-voxel value (:meth:`ActivePlanner.values`) less its entropy."""
        pl = self.planner
        entropy = pl.fov.scores(self.vmap.blockwise(binary_entropy))
        return entropy, pl.fov.scores(pl.values(self.vmap)) - entropy

    def decision(self, tick, wp, score) -> None:
        s, c = self.planner.last_scores, self.planner.candidates
        entropy, exploit = self.terms()
        row = {"tick": tick, "chosen": (wp.x, wp.y, wp.yaw), "top": [], "at": []}
        print(f"decision {len(self.rows) + 1} (tick {tick}): to ({wp.x:g}, {wp.y:g}), yaw {wp.yaw:.2f}")
        for i in np.argsort(-s)[: self.top]:
            row["top"].append((tuple(c[i]), float(s[i]), float(entropy[i]), float(exploit[i])))
            print(f"   ({c[i, 0]:g}, {c[i, 1]:g}, {c[i, 2]:.2f}): {s[i]:.0f} = {entropy[i]:.0f} + {exploit[i]:.0f}")
        for x, y in self.at:
            here = np.flatnonzero((np.abs(c[:, 0] - x) < 1e-6) & (np.abs(c[:, 1] - y) < 1e-6))
            if here.size:
                j = here[np.argmax(s[here])]
                row["at"].append(((x, y), float(s[j])))
                print(
                    f"   best from ({x:g}, {y:g}): yaw {c[j, 2]:.2f}, {s[j]:.0f} = {entropy[j]:.0f} + {exploit[j]:.0f}"
                )
        self.rows.append(row)


def _point(text: str) -> tuple[float, float]:
    x, y = (float(v) for v in text.split(","))
    return x, y


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="seabed", choices=worlds.names())
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--measurement", default="pipeline", choices=("pipeline", "model"))
    ap.add_argument("--planner", default=None, help="a planner name (default: the world's)")
    ap.add_argument("--max-distance", type=float, default=64.0)
    ap.add_argument("--top", type=int, default=6)
    ap.add_argument("--at", type=_point, action="append", default=[], help="x,y: also print the best view from here")
    a = ap.parse_args(argv)
    planner = make_planner(a.planner or worlds.get(a.world).planner)
    if getattr(planner, "utility", "gain") == "gain":  # a lawnmower, or a score beyond eq. (6)'s two terms
        ap.error(f"{a.planner!r}: an eq. (6) planner is needed (utility 'paper' or 'informative')")
    log = DecisionLog(planner, a.top, tuple(a.at))
    res = run_episode(
        Scene.paper("scene1"),
        planner,
        measurement=a.measurement,
        seed=a.seed,
        observer=log,
        world=a.world,
        max_distance=a.max_distance,
        keep_map=False,
    )
    print("found at (m):", ", ".join("-" if not np.isfinite(d) else f"{d:.1f}" for d in res.found_at))
    return log.rows


if __name__ == "__main__":
    main()
