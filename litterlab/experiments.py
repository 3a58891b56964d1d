"""Repeated episodes: several planners over several scenes and seeds, summarised by medians.

Used by ``litterlab compare``, the figures and the notebooks; computation only, no plotting.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .episode import run_episode
from .planners import ActivePlanner, Lawnmower, Planner
from .scene import Scene

#: The strategies compared by default: eq. (6) as written, eq. (6) on informative voxels, and
#: the paper's lawnmower.
STRATEGIES: dict[str, Callable[[], Planner]] = {
    "active-paper": lambda: ActivePlanner(utility="paper"),
    "active-informative": lambda: ActivePlanner(utility="informative"),
    "lawnmower": lambda: Lawnmower(spacing=12.0),
}


def resolve_scene(spec: str) -> list[Scene]:
    """``scene1``, ``scene2``, a JSON path, or ``random:N`` (layouts with seeds 0..N-1)."""
    if spec.startswith("random:"):
        try:
            n = int(spec.split(":", 1)[1])
        except ValueError:
            raise ValueError(f"random scenes are given as random:N, got {spec!r}") from None
        if not 1 <= n <= 1000:
            raise ValueError(f"random:N needs 1 <= N <= 1000, got {n}")
        return [Scene.random(seed=k) for k in range(n)]
    if spec in ("scene1", "scene2"):
        return [Scene.paper(spec)]
    return [Scene.from_json(spec)]


@dataclass
class Row:
    scene: str
    strategy: str
    seed: int
    distance_all_found: float
    n_found: int
    n_objects: int
    distance: float
    end_reason: str
    wall_time_s: float


def compare(
    scenes: Sequence[Scene],
    strategies: dict[str, Callable[[], Planner]] | None = None,
    seeds: Sequence[int] = range(10),
    sensors=("camera", "sonar"),
    progress: bool = True,
    **episode_kw,
) -> list[Row]:
    """Run every strategy on every scene with every seed (model mode unless told otherwise)."""
    strategies = strategies or STRATEGIES
    jobs = [(s, name, seed) for s in scenes for name in strategies for seed in seeds]
    it = jobs
    if progress:
        from tqdm.auto import tqdm

        it = tqdm(jobs, desc="episodes", unit="ep")
    rows = []
    for scene, name, seed in it:
        res = run_episode(scene, strategies[name](), sensors=sensors, seed=seed, keep_map=False, **episode_kw)
        rows.append(
            Row(
                scene.name,
                name,
                seed,
                res.distance_all_found,
                res.n_found,
                res.n_objects,
                res.distance,
                res.end_reason,
                res.wall_time_s,
            )
        )
    return rows


def summarise(rows: Sequence[Row]) -> list[dict]:
    """Per scene and strategy: median distance to find all (never-found counts as +inf), IQR,
    and how many episodes found everything."""
    out = []
    keys = list(dict.fromkeys((r.scene, r.strategy) for r in rows))
    for scene, strategy in keys:
        d = np.array(
            [
                r.distance_all_found if math.isfinite(r.distance_all_found) else np.inf
                for r in rows
                if r.scene == scene and r.strategy == strategy
            ]
        )
        q1, med, q3 = np.quantile(d, [0.25, 0.5, 0.75], method="inverted_cdf")
        out.append(
            {
                "scene": scene,
                "strategy": strategy,
                "n": int(d.size),
                "all_found": int(np.isfinite(d).sum()),
                "median": float(med),
                "q1": float(q1),
                "q3": float(q3),
            }
        )
    return out


def ratio_table(summary: Sequence[dict], baseline: str = "lawnmower") -> list[dict]:
    """Each strategy's median divided by the baseline's on the same scene (1 where both are 0 m:
    both found everything before moving, a tie)."""
    base = {s["scene"]: s["median"] for s in summary if s["strategy"] == baseline}

    def ratio(med: float, b: float | None) -> float:
        if b is None or not math.isfinite(b):
            return math.nan
        if b == 0.0:
            return 1.0 if med == 0.0 else math.inf
        return med / b

    return [{**s, "ratio": ratio(s["median"], base.get(s["scene"]))} for s in summary if s["strategy"] != baseline]
