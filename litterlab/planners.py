"""Planners: the paper's next-best-view search, eq. (6), and the lawnmower it is compared with.

Both follow one small protocol::

    planner.reset(scene, vmap, sensors, models)   # once per episode
    planner.next_waypoint(vmap, pose) -> Pose | None   # None: nothing more to do

Eq. (6) scores a waypoint ``w`` by ``sum_{i in phi(w)} h_i + alpha * I(b_lo <= b_i <= b_hi)``.
``phi(w)`` depends on the map's geometry only, never on its beliefs, so it is computed once per
map. Stored as a dense candidate x voxel matrix it would be huge (the sonar sees most of the
map from everywhere), so each candidate's ``phi(w)`` is run-length encoded along x: within one
row of one layer the voxels in view form a few contiguous runs. The score of every candidate is
then a gather from the row-wise prefix sums of the voxel values, ``P[end] - P[start]``, summed
per candidate: exact, and one pass over a few hundred thousand runs instead of tens of millions
of matrix entries.
"""

from __future__ import annotations

import hashlib
import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from . import _validate as v
from .fov import LatticeView
from .scene import Scene
from .sensor_models import SensorModel
from .sensors import Pose, Sensor
from .voxelmap import VoxelMap

UTILITIES = ("paper", "informative")
#: How the gain of eq. (6) is traded against the straight-line distance ``d`` (m) to a candidate:
#: ``"none"`` (the paper), ``"exp"``: gain * exp(-lambda d) (nbvplanner's RRT value),
#: ``"relative"``: gain / (d + d0) (mav_active_3d_planning's relative gain).
TRAVEL = ("none", "exp", "relative")


@dataclass
class RunLengthFOV:
    """Every candidate's field of view as runs ``[start, end)`` along x, in prefix-sum indices."""

    start: np.ndarray  # flat index into the (layers, ny, nx + 1) prefix-sum array
    end: np.ndarray
    owner: np.ndarray  # candidate of each run
    n_candidates: int
    shape: tuple[int, int, int]

    @property
    def counts(self) -> np.ndarray:
        """Voxels in each candidate's field of view."""
        return np.bincount(self.owner, weights=(self.end - self.start).astype(float), minlength=self.n_candidates)

    def scores(self, values: np.ndarray) -> np.ndarray:
        """``sum_{i in phi(w)} values[i]`` for every candidate ``w``."""
        layers, ny, nx = self.shape
        prefix = np.zeros((layers, ny, nx + 1))
        np.cumsum(values.reshape(self.shape), axis=-1, out=prefix[..., 1:])
        flat = prefix.ravel()
        out = np.bincount(self.owner, weights=flat[self.end] - flat[self.start], minlength=self.n_candidates)
        return out.astype(float)  # bincount of no runs at all is integer

    def members(self, candidate: int) -> np.ndarray:
        """Map-storage indices of the voxels in one candidate's field of view."""
        _layers, _ny, nx = self.shape
        sel = self.owner == candidate
        out = []
        for s, e in zip(self.start[sel], self.end[sel], strict=True):
            row, col = divmod(int(s), nx + 1)
            out.append(row * nx + np.arange(col, col + int(e - s)))
        return np.concatenate(out) if out else np.zeros(0, dtype=np.int64)


def encode_runs(masks: np.ndarray, first: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run-length encode ``masks`` (C, layers, ny, nx) along x; returns ``(start, end, owner)``."""
    c, layers, ny, nx = masks.shape
    padded = np.zeros((c, layers, ny, nx + 2), dtype=np.int8)
    padded[..., 1:-1] = masks
    d = np.diff(padded, axis=-1)  # +1 where a run starts, -1 one past where it ends
    cs, ks, ys, xs = np.nonzero(d == 1)
    _, ke, ye, xe = np.nonzero(d == -1)
    row_s = (ks * ny + ys) * (nx + 1)
    row_e = (ke * ny + ye) * (nx + 1)
    return row_s + xs, row_e + xe, cs + first


def waypoint_grid(scene: Scene, spacing: float, n_yaw: int) -> np.ndarray:
    """Candidate waypoints ``(x, y, yaw)``: a ``spacing`` grid over the area times ``n_yaw`` yaws."""
    (x0, x1), (y0, y1) = scene.bounds
    gx = x0 + spacing * np.arange(math.floor((x1 - x0) / spacing + 1e-9) + 1)
    gy = y0 + spacing * np.arange(math.floor((y1 - y0) / spacing + 1e-9) + 1)
    yaw = 2 * math.pi * np.arange(n_yaw) / n_yaw
    X, Y, Q = np.meshgrid(gx, gy, yaw, indexing="ij")
    return np.stack([X.ravel(), Y.ravel(), Q.ravel()], axis=1)


class Planner:
    """The protocol shared by every planner."""

    name = "planner"

    def reset(self, scene: Scene, vmap: VoxelMap, sensors: dict[str, Sensor], models: dict[str, SensorModel]) -> None:
        raise NotImplementedError

    def next_waypoint(self, vmap: VoxelMap, pose: Pose) -> Pose | None:
        raise NotImplementedError

    def describe(self) -> dict:
        return {"planner": self.name}


class ActivePlanner(Planner):
    """Next-best-view search by enumeration, eq. (6).

    Parameters
    ----------
    alpha : float
        Weight of the exploitation term (>= 0).
    bounds : (float, float)
        Exploitation interval ``[b_lo, b_hi]``, ``0 < b_lo < b_hi < 1``.
    spacing : float
        Waypoint grid spacing (m).
    n_yaw : int
        Yaws per grid point, ``2 pi / n_yaw`` apart.
    utility : {"informative", "paper"}
        ``"paper"``: ``phi(w)`` holds every voxel whose centre lies in a used sensor's frustum,
        as eq. (6) is written. ``"informative"`` (default): only voxels where the sensor's tables
        can tell litter from seafloor (``t_hat - f_hat > informative_threshold``); a voxel beyond
        what any sensor resolves from ``w`` cannot gain from visiting ``w``. In pipeline mode on
        scene 1 the paper's version shuttled between two waypoints for 100 m on one seed of three;
        this one did not (README, "Results so far").
    informative_threshold : float
        See ``utility``.
    min_gain : float
        Stop (return None) once the best score falls below this fraction of the first step's.
    travel : {"none", "exp", "relative"}
        Distance-aware utility (beyond the paper, which ignores travel cost): the eq. (6) score
        ``g`` of a candidate at distance ``d`` becomes ``g * exp(-travel_lambda * d)`` or
        ``g / (d + travel_d0)``; ``"none"`` (default) is eq. (6) as written.
    travel_lambda, travel_d0 : float
        The rate (1/m) and the offset (m) of the two distance-aware utilities.
    horizon, beam : int
        Non-myopic planning (beyond the paper): with ``horizon > 1``, sequences of that many
        waypoints are scored by the expected value gathered along them — after each waypoint
        the voxels in its view take their *expected* value after one look (:meth:`expected_values`,
        from the map's current beliefs and the strongest sensor's typical ``t_hat``/``f_hat``,
        never the true map) — by beam search keeping the ``beam`` best partial sequences per
        level; the UUV goes to the first waypoint of the best sequence and replans there.
        ``horizon=1`` (default) is eq. (6).
    """

    name = "active"

    def __init__(
        self,
        alpha: float = 5.0,
        bounds=(0.7, 0.95),
        spacing: float = 6.0,
        n_yaw: int = 8,
        utility: str = "informative",
        informative_threshold: float = 0.05,
        min_gain: float = 0.01,
        travel: str = "none",
        travel_lambda: float = 0.05,
        travel_d0: float = 5.0,
        horizon: int = 1,
        beam: int = 6,
    ):
        self.alpha = v.finite("alpha", alpha, 0.0, 1e6)
        self.bounds = v.bounds_pair("bounds", bounds)
        self.spacing = v.finite("spacing", spacing, 0.2, 1000.0)
        self.n_yaw = v.positive_int("n_yaw", n_yaw, 1, 360)
        if utility not in UTILITIES:
            raise ValueError(f"utility must be one of {UTILITIES}, got {utility!r}")
        self.utility = utility
        self.informative_threshold = v.finite("informative_threshold", informative_threshold, 0.0, 1.0, hi_open=True)
        self.min_gain = v.finite("min_gain", min_gain, 0.0, 1.0)
        if travel not in TRAVEL:
            raise ValueError(f"travel must be one of {TRAVEL}, got {travel!r}")
        self.travel = travel
        self.travel_lambda = v.finite("travel_lambda", travel_lambda, 0.0, 100.0)
        self.travel_d0 = v.finite("travel_d0", travel_d0, 0.0, 1e4, lo_open=True)
        self.horizon = v.positive_int("horizon", horizon, 1, 5)
        self.beam = v.positive_int("beam", beam, 1, 64)
        self._look = (0.9, 0.01)
        self.candidates: np.ndarray | None = None
        self.fov: RunLengthFOV | None = None
        self._first_best: float | None = None
        self.last_scores: np.ndarray | None = None

    def describe(self) -> dict:
        return {
            "planner": self.name,
            "alpha": self.alpha,
            "bounds": list(self.bounds),
            "spacing": self.spacing,
            "n_yaw": self.n_yaw,
            "utility": self.utility,
            # only when used, so that the paper's planner keeps its description (and caches)
            **(
                {"travel": self.travel, "travel_lambda": self.travel_lambda, "travel_d0": self.travel_d0}
                if self.travel != "none"
                else {}
            ),
            **({"horizon": self.horizon, "beam": self.beam} if self.horizon > 1 else {}),
        }

    def reset(self, scene, vmap, sensors, models) -> None:
        self.depth = scene.depth
        self.candidates = waypoint_grid(scene, self.spacing, self.n_yaw)
        self.fov = candidate_fov(
            vmap, self.candidates, scene.depth, sensors, models, self.utility, self.informative_threshold
        )
        self._first_best = None
        # The look assumed by the non-myopic expected update: the median informative bin of the
        # sensor with the largest median t_hat - f_hat.
        looks = []
        for m in models.values():
            info = m.tp_table - m.fp_table > self.informative_threshold
            if info.any():
                looks.append((float(np.median(m.tp_table[info])), float(np.median(m.fp_table[info]))))
        if looks:
            self._look = max(looks, key=lambda tf: tf[0] - tf[1])

    def values(self, vmap: VoxelMap) -> np.ndarray:
        """Per-voxel value of eq. (6): entropy plus ``alpha`` inside the exploitation interval."""
        b = vmap.b
        h = -(b * np.log(b) + (1.0 - b) * np.log1p(-b))
        lo, hi = self.bounds
        return h + self.alpha * ((b >= lo) & (b <= hi))

    def scores(self, vmap: VoxelMap) -> np.ndarray:
        """Eq. (6)'s objective for every candidate."""
        return self.fov.scores(self.values(vmap))

    def expected_values(self, b: np.ndarray) -> np.ndarray:
        """Per voxel, the expected eq. (6) value after one more look with ``t, f = self._look``:
        ``sum_z P(z) [h(b | z) + alpha I(b | z in [b_lo, b_hi])]``."""
        t, f = self._look
        lo, hi = self.bounds
        p1 = b * t + (1.0 - b) * f
        out = np.zeros_like(b)
        for pz, post in ((p1, b * t / p1), (1.0 - p1, b * (1.0 - t) / (1.0 - p1))):
            post = np.clip(post, 1e-12, 1.0 - 1e-12)
            h = -(post * np.log(post) + (1.0 - post) * np.log1p(-post))
            out += pz * (h + self.alpha * ((post >= lo) & (post <= hi)))
        return out

    def _sequence_scores(self, vmap: VoxelMap, v0: np.ndarray, first: np.ndarray) -> np.ndarray:
        """Beam search: for every candidate, the best expected value of a ``horizon``-long
        sequence starting there (``-inf`` for candidates outside the first beam); ``v0`` are the
        per-voxel values :meth:`values` of ``vmap``."""
        after = self.expected_values(vmap.b)
        out = np.full(len(first), -np.inf)
        order = np.argsort(-first, kind="stable")[: self.beam]
        # a partial sequence: (first candidate, last candidate, total, values with its views looked at)
        level = []
        for c in order:
            if not np.isfinite(first[c]):
                continue
            vals = v0.copy()
            idx = self.fov.members(int(c))
            vals[idx] = after[idx]
            level.append((int(c), int(c), float(first[c]), vals))
        for _ in range(self.horizon - 1):
            nxt = []
            for c0, last, total, vals in level:
                s = self.fov.scores(vals)
                if self.travel != "none":
                    x, y, yaw = self.candidates[last]
                    s = s * self.travel_weight(Pose(float(x), float(y), self.depth, float(yaw)))
                s[last] = -np.inf
                for c in np.argsort(-s, kind="stable")[: self.beam]:
                    nxt.append((c0, int(c), total + float(s[c]), vals, int(c)))
            nxt.sort(key=lambda q: -q[2])
            level = []
            for c0, last, total, vals, c in nxt[: self.beam]:
                vals = vals.copy()
                idx = self.fov.members(c)
                vals[idx] = after[idx]
                level.append((c0, last, total, vals))
        for c0, _last, total, _vals in level:
            out[c0] = max(out[c0], total)
        return out

    def travel_weight(self, pose: Pose) -> np.ndarray:
        """Per candidate, the factor the distance-aware utility puts on eq. (6)'s gain."""
        d = np.hypot(self.candidates[:, 0] - pose.x, self.candidates[:, 1] - pose.y)
        if self.travel == "exp":
            return np.exp(-self.travel_lambda * d)
        if self.travel == "relative":
            return 1.0 / (d + self.travel_d0)
        return np.ones(len(d))

    def next_waypoint(self, vmap, pose):
        values = self.values(vmap)
        s = self.fov.scores(values)
        if self.travel != "none":
            s = s * self.travel_weight(pose)
        # The waypoint the UUV is already at would not move it, and so would not change the map.
        here = (
            (np.abs(self.candidates[:, 0] - pose.x) < 1e-6)
            & (np.abs(self.candidates[:, 1] - pose.y) < 1e-6)
            & (np.abs(_wrap(self.candidates[:, 2] - pose.yaw)) < 1e-6)
        )
        s[here] = -np.inf
        self.last_scores = s
        best = float(s.max())
        if self._first_best is None:
            self._first_best = best
        if not np.isfinite(best) or best <= self.min_gain * self._first_best:
            return None
        if self.horizon > 1:
            s = self._sequence_scores(vmap, values, s)
            best = float(s.max())
        # Ties (equal scores up to rounding) go to the nearest candidate, then the lowest index.
        tied = np.flatnonzero(s >= best - 1e-9 * max(1.0, abs(best)))
        d = np.hypot(self.candidates[tied, 0] - pose.x, self.candidates[tied, 1] - pose.y)
        x, y, yaw = self.candidates[tied[int(np.argmin(d))]]
        return Pose(float(x), float(y), self.depth, float(yaw))


class Lawnmower(Planner):
    """Coverage pattern: lanes along x, ``spacing`` apart, from the start corner (paper: 12 m, 3 passes).

    The UUV runs each lane facing along it, turns in place at its end to face the next lane,
    moves across, and turns again.
    """

    name = "lawnmower"

    def __init__(self, spacing: float = 12.0):
        self.spacing = v.finite("spacing", spacing, 0.2, 1000.0)
        self.waypoints: list[Pose] = []
        self._k = 0

    def describe(self) -> dict:
        return {"planner": self.name, "spacing": self.spacing}

    def reset(self, scene, vmap, sensors, models) -> None:
        (x0, x1), (y0, y1) = scene.bounds
        n = math.floor((y1 - y0) / self.spacing + 1e-9)
        lanes = list(y0 + self.spacing * np.arange(n + 1))
        if y1 - lanes[-1] > 1e-6:
            lanes.append(y1)  # cover the far edge too
        z = scene.depth
        wps: list[Pose] = []
        for k, y in enumerate(lanes):
            forward = k % 2 == 0
            xa, xb = (x0, x1) if forward else (x1, x0)
            yaw = 0.0 if forward else math.pi
            if k > 0:
                wps += [Pose(xa, float(y), z, yaw)]
            wps += [Pose(xb, float(y), z, yaw)]
            if k + 1 < len(lanes):
                wps += [Pose(xb, float(y), z, math.pi / 2), Pose(xb, float(lanes[k + 1]), z, math.pi / 2)]
        self.waypoints = wps
        self._k = 0

    def next_waypoint(self, vmap, pose):
        if self._k >= len(self.waypoints):
            return None
        self._k += 1
        return self.waypoints[self._k - 1]


def make_planner(name: str, **kw) -> Planner:
    """``"active"`` or ``"lawnmower"``, with the keyword arguments that planner takes."""
    if name == "active":
        return ActivePlanner(**kw)
    if name == "lawnmower":
        return Lawnmower(**{k: kw[k] for k in ("spacing",) if k in kw})
    raise ValueError(f"planner must be 'active' or 'lawnmower', got {name!r}")


# --------------------------------------------------------------------------- fields of view
_FOV_CACHE: OrderedDict[str, RunLengthFOV] = OrderedDict()
_FOV_CACHE_SIZE = 8


def candidate_fov(
    vmap: VoxelMap,
    candidates: np.ndarray,
    depth: float,
    sensors: dict[str, Sensor],
    models: dict[str, SensorModel],
    utility: str = "paper",
    threshold: float = 0.05,
    chunk: int = 32,
) -> RunLengthFOV:
    """``phi(w)`` of every candidate: union over ``sensors``, run-length encoded, cached per map.

    With ``utility="informative"`` a voxel counts only where that sensor's table is informative.
    """
    key = _fov_key(vmap, candidates, depth, sensors, models, utility, threshold)
    if key in _FOV_CACHE:
        _FOV_CACHE.move_to_end(key)
        return _FOV_CACHE[key]
    view = LatticeView(vmap)
    starts, ends, owners = [], [], []
    for first in range(0, len(candidates), chunk):
        block = candidates[first : first + chunk]
        masks = np.zeros((len(block), *vmap.shape), dtype=bool)
        for j, (x, y, yaw) in enumerate(block):
            pose = Pose(float(x), float(y), depth, float(yaw))
            for name, sensor in sensors.items():
                model = models[name] if utility == "informative" else None
                info = model.informative(threshold) if model is not None else None
                reach = model.reach(threshold) if model is not None else None
                idx, _ = view.query(sensor, pose, reach, model, info)
                masks[j].reshape(-1)[idx] = True
        s, e, o = encode_runs(masks, first)
        starts.append(s)
        ends.append(e)
        owners.append(o)
    fov = RunLengthFOV(
        np.concatenate(starts), np.concatenate(ends), np.concatenate(owners), len(candidates), vmap.shape
    )
    _FOV_CACHE[key] = fov
    while len(_FOV_CACHE) > _FOV_CACHE_SIZE:
        _FOV_CACHE.popitem(last=False)
    return fov


def _fov_key(vmap, candidates, depth, sensors, models, utility, threshold) -> str:
    h = hashlib.sha1()
    h.update(repr((vmap.ix0, vmap.iy0, vmap.nx, vmap.ny, vmap.n_layers, vmap.res, depth, utility, threshold)).encode())
    h.update(vmap.kz0.tobytes())
    h.update(np.ascontiguousarray(candidates).tobytes())
    for name in sorted(sensors):
        h.update(repr(sensors[name].describe()).encode())
        if utility == "informative":
            h.update(models[name].flat_tp.tobytes())
            h.update(models[name].flat_fp.tobytes())
    return h.hexdigest()


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi
