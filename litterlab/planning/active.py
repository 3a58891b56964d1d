"""The paper's next-best-view search: eq. (6) by enumeration over a waypoint grid.

Eq. (6) picks

    w_{k+1} in argmax_{w in W} sum_{i in phi(w)} ( h_i + alpha * I(b_i in [b_lo, b_hi]) )

with ``h_i`` eq. (2)'s entropy. The candidates ``W`` are :func:`~.base.waypoint_grid`; every
``phi(w)`` is precomputed once per map (:mod:`.fov`), so a decision is one prefix-sum gather.
Beyond the paper, the gain can be weighed against travel (``travel``) and sequences of
waypoints scored by beam search (``horizon``, :mod:`.beam`).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial

import numpy as np

from .._util import validate as v
from .._util.angles import wrap_angle
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import PAPER_BOUNDS, VoxelMap, binary_entropy
from ..world.scene import Scene
from ..world.sensors import Pose, Sensor
from .base import PAPER_ALPHA, PAPER_N_YAW, PAPER_SPACING, waypoint_grid
from .beam import sequence_scores
from .fov import RunLengthFOV, candidate_fov
from .incremental import IncrementalScores

UTILITIES = ("paper", "informative", "gain")
#: How the gain of eq. (6) is traded against the straight-line distance ``d`` (m) to a candidate:
#: ``"none"`` (the paper), ``"exp"``: gain * exp(-lambda d) (nbvplanner's RRT value),
#: ``"relative"``: gain / (d + d0) (mav_active_3d_planning's relative gain).
TRAVEL = ("none", "exp", "relative")
#: Their defaults: lambda (1/m) of ``"exp"`` and d0 (m) of ``"relative"``.
TRAVEL_LAMBDA = 0.05
TRAVEL_D0 = 5.0


class ActivePlanner:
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
    utility : {"informative", "paper", "gain"}
        ``"paper"``: ``phi(w)`` holds every voxel whose centre lies in a used sensor's frustum,
        as eq. (6) is written. ``"informative"`` (default): only voxels where the sensor's tables
        can tell litter from seafloor (``t_hat - f_hat > informative_threshold``); a voxel beyond
        what any sensor resolves from ``w`` cannot gain from visiting ``w``. In pipeline mode on
        scene 1 the paper's version shuttled between two waypoints for 100 m on one seed of three;
        this one did not (README, "Results so far"). ``"gain"`` (beyond the paper): the
        exploration term is what each sensor's look is expected to teach, summed per sensor
        over its own informative view (:meth:`gain_values`), so an uninformative voxel counts for
        nothing and a voxel two sensors resolve counts for both; the exploitation term
        ``alpha I(b in [b_lo, b_hi])`` stays, over the union of the informative views.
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
    incremental : bool
        Keep eq. (6)'s scores up to date from the voxels that changed since the last decision
        (:mod:`.incremental`; the same scores, bit for bit) rather than rescoring the whole map.
        ``False`` rescores fully at every decision (the reference the tests compare against).
    """

    name = "active"
    end_reason = "no_gain"

    def __init__(
        self,
        alpha: float = PAPER_ALPHA,
        bounds: tuple[float, float] = PAPER_BOUNDS,
        spacing: float = PAPER_SPACING,
        n_yaw: int = PAPER_N_YAW,
        utility: str = "informative",
        informative_threshold: float = 0.05,
        min_gain: float = 0.01,
        travel: str = "none",
        travel_lambda: float = TRAVEL_LAMBDA,
        travel_d0: float = TRAVEL_D0,
        horizon: int = 1,
        beam: int = 6,
        incremental: bool = True,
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
        if utility == "gain" and self.horizon > 1:
            raise ValueError("utility 'gain' plans one waypoint ahead: horizon must be 1")
        self.beam = v.positive_int("beam", beam, 1, 64)
        self.incremental = bool(incremental)
        self._look = (0.9, 0.01)
        self.depth = 0.0
        self.candidates = np.zeros((0, 3))
        self.fov = RunLengthFOV.empty()
        self._scorer = IncrementalScores(self.fov, self.voxel_values)
        self._first_best: float | None = None
        self.last_scores: np.ndarray | None = None
        #: utility "gain": per sensor with an informative table, its name, its informative view,
        #: its typical look (t_hat, f_hat) and the incremental scorer of its gain
        self._gain_terms: list[tuple[str, RunLengthFOV, tuple[float, float], IncrementalScores]] = []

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

    def reset(self, scene: Scene, vmap: VoxelMap, sensors: dict[str, Sensor], models: dict[str, SensorModel]) -> None:
        self.depth = scene.depth
        self.candidates = waypoint_grid(scene, self.spacing, self.n_yaw)
        # the gain utility's exploitation term counts over the union of the informative views
        view = "informative" if self.utility == "gain" else self.utility
        self.fov = candidate_fov(vmap, self.candidates, scene.depth, sensors, models, view, self.informative_threshold)
        self._first_best = None
        self._scorer = IncrementalScores(self.fov, self.voxel_values)
        self._gain_terms = []
        if self.utility == "gain":
            for name, sensor in sensors.items():
                look = typical_look(models[name], self.informative_threshold)
                if look is not None:
                    own = candidate_fov(
                        vmap,
                        self.candidates,
                        scene.depth,
                        {name: sensor},
                        {name: models[name]},
                        "informative",
                        self.informative_threshold,
                    )
                    self._gain_terms.append((name, own, look, IncrementalScores(own, self._gain_fn(look))))
        # The look assumed by the non-myopic expected update: the median informative bin of the
        # sensor with the largest median t_hat - f_hat.
        looks = [tf for m in models.values() if (tf := typical_look(m, self.informative_threshold)) is not None]
        if looks:
            self._look = max(looks, key=lambda tf: tf[0] - tf[1])

    def voxel_values(self, b: np.ndarray) -> np.ndarray:
        """Per-voxel value of eq. (6) from beliefs ``b``: ``h(b) + alpha I(b_lo <= b <= b_hi)``
        (utility ``"gain"``: the exploitation term alone; :meth:`gain_values` is its exploration).

        Parameters
        ----------
        b : (N,) float
            Occupancy beliefs.
        """
        lo, hi = self.bounds
        exploit = self.alpha * ((b >= lo) & (b <= hi))
        return exploit.astype(float) if self.utility == "gain" else binary_entropy(b) + exploit

    @staticmethod
    def gain_values(b: np.ndarray, look: tuple[float, float]) -> np.ndarray:
        """Expected entropy reduction of one look with ``(t, f) = look`` at beliefs ``b``:

            g(b) = h(b) - sum_z P(z) h(b | z)
            P(z=1) = b t + (1 - b) f,   b | z=1 = b t / P(z=1),   b | z=0 = b (1 - t) / P(z=0)

        Zero where ``t = f`` (the look teaches nothing); at most ``h(b)``.

        Parameters
        ----------
        b : (N,) float
            Occupancy beliefs.
        look : (float, float)
            The look's ``(t_hat, f_hat)``.
        """
        after = np.zeros_like(b)
        for pz, post in look_outcomes(b, look):
            after += pz * binary_entropy(post)
        return np.maximum(binary_entropy(b) - after, 0.0)

    def _gain_fn(self, look: tuple[float, float]) -> Callable[[np.ndarray], np.ndarray]:
        return partial(self.gain_values, look=look)

    def values(self, vmap: VoxelMap) -> np.ndarray:
        """Per-voxel value of eq. (6) on ``vmap``: entropy plus ``alpha`` inside the exploitation interval.

        Parameters
        ----------
        vmap : VoxelMap
            The map, as it is now.
        """
        return vmap.blockwise(self.voxel_values)

    def scores(self, vmap: VoxelMap) -> np.ndarray:
        """Eq. (6)'s objective for every candidate (utility ``"gain"``: plus each sensor's
        expected gain over its own informative view).

        Parameters
        ----------
        vmap : VoxelMap
            The map the planner was reset on, as it is now.
        """
        s = self.fov.scores(self.values(vmap))
        for own, look in self.gain_views.values():
            s = s + own.scores(vmap.blockwise(self._gain_fn(look)))
        return s

    @property
    def gain_views(self) -> dict[str, tuple[RunLengthFOV, tuple[float, float]]]:
        """Utility ``"gain"``: per sensor with an informative table, its informative view and its
        typical look ``(t_hat, f_hat)`` (empty for the other utilities, and before a reset)."""
        return {name: (own, look) for name, own, look, _ in self._gain_terms}

    def expected_values(self, b: np.ndarray) -> np.ndarray:
        """Per voxel, the expected eq. (6) value after one more look with ``t, f = self._look``
        (the non-myopic planner's model of a visit; never the true map):

            E[v] = sum_z P(z) [ h(b | z) + alpha I(b | z in [b_lo, b_hi]) ]
            P(z=1) = b t + (1 - b) f,   b | z=1 = b t / P(z=1),   b | z=0 = b (1 - t) / P(z=0)

        Parameters
        ----------
        b : (N,) float
            Occupancy beliefs.
        """
        lo, hi = self.bounds
        out = np.zeros_like(b)
        for pz, post in look_outcomes(b, self._look):
            out += pz * (binary_entropy(post) + self.alpha * ((post >= lo) & (post <= hi)))
        return out

    def travel_weight(self, pose: Pose) -> np.ndarray:
        """Per candidate, the factor the distance-aware utility puts on eq. (6)'s gain.

        Parameters
        ----------
        pose : Pose
            Where the UUV is.
        """
        d = np.hypot(self.candidates[:, 0] - pose.x, self.candidates[:, 1] - pose.y)
        if self.travel == "exp":
            return np.exp(-self.travel_lambda * d)
        if self.travel == "relative":
            return 1.0 / (d + self.travel_d0)
        return np.ones(len(d))

    def next_waypoint(self, vmap: VoxelMap, pose: Pose) -> Pose | None:
        if self.incremental:
            if self._scorer.fov is not self.fov:  # fields of view set since (a reset does this too)
                self._scorer = IncrementalScores(self.fov, self.voxel_values)
            s = self._scorer.update(vmap).copy()
            values = self._scorer.values
            for *_, scorer in self._gain_terms:
                s += scorer.update(vmap)
        else:
            values = self.values(vmap)
            s = self.scores(vmap)
        if self.travel != "none":
            s = s * self.travel_weight(pose)
        # The waypoint the UUV is already at would not move it, and so would not change the map.
        here = (
            (np.abs(self.candidates[:, 0] - pose.x) < 1e-6)
            & (np.abs(self.candidates[:, 1] - pose.y) < 1e-6)
            & (np.abs(wrap_angle(self.candidates[:, 2] - pose.yaw)) < 1e-6)
        )
        s[here] = -np.inf
        self.last_scores = s
        best = float(s.max())
        if self._first_best is None:
            self._first_best = best
        if not np.isfinite(best) or best <= self.min_gain * self._first_best:
            return None
        if self.horizon > 1:
            s = sequence_scores(self, vmap, values, s)
            best = float(s.max())
        # Ties (equal scores up to rounding) go to the nearest candidate, then the lowest index.
        tied = np.flatnonzero(s >= best - 1e-9 * max(1.0, abs(best)))
        d = np.hypot(self.candidates[tied, 0] - pose.x, self.candidates[tied, 1] - pose.y)
        x, y, yaw = self.candidates[tied[int(np.argmin(d))]]
        return Pose(float(x), float(y), self.depth, float(yaw))


def typical_look(model: SensorModel, threshold: float = 0.05) -> tuple[float, float] | None:
    """A sensor's typical informative look, ``(t_hat, f_hat)``: the medians over the bins of its
    table where ``t_hat - f_hat > threshold``; None where no bin is informative."""
    info = model.tp_table - model.fp_table > threshold
    if not info.any():
        return None
    return float(np.median(model.tp_table[info])), float(np.median(model.fp_table[info]))


def look_outcomes(b: np.ndarray, look: tuple[float, float]) -> list[tuple[np.ndarray, np.ndarray]]:
    """The two outcomes of one look with ``(t, f) = look`` at beliefs ``b``: ``(P(z), b | z)``
    for ``z = 1`` and ``z = 0`` (eq. 1), the posteriors kept inside ``[1e-12, 1 - 1e-12]``.

        P(z=1) = b t + (1 - b) f,   b | z=1 = b t / P(z=1),   b | z=0 = b (1 - t) / P(z=0)

    Parameters
    ----------
    b : (N,) float
        Occupancy beliefs.
    look : (float, float)
        The look's ``(t_hat, f_hat)``.
    """
    t, f = look
    p1 = b * t + (1.0 - b) * f
    return [
        (pz, np.clip(post, 1e-12, 1.0 - 1e-12))
        for pz, post in ((p1, b * t / p1), (1.0 - p1, b * (1.0 - t) / (1.0 - p1)))
    ]
