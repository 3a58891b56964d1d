"""What an episode did: :class:`EpisodeResult`, its JSON for the CLI and its cache record."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..mapping.observe import DEFAULT_EVIDENCE
from ..mapping.voxelmap import VoxelMap


@dataclass
class EpisodeResult:
    """What an episode did. ``found_at[j]`` is the distance (m) at which object ``j`` was first
    found, NaN if never, and ``found_at_time[j]`` the time (s, turns included) at which it was;
    ``distance`` and ``time`` are the episode's totals; ``path`` is (K, 3) ``x, y, yaw`` at every
    sensor sample. (Records written before times were kept load with NaN times.)

    Parameters
    ----------
    found_at : (n_objects,) float
        Distance (m) at which each object was first found; NaN if never.
    path : (K, 3) float
        ``x, y, yaw`` at every tick on which a sensor fired.
    distance : float
        Distance translated (m).
    end_reason : str
        Why the episode ended (:data:`~litterlab.episode.END_REASONS`).
    waypoints : (L, 3) float
        The waypoints the planner chose, in order.
    planner : dict
        The planner's ``describe()``.
    sensors : tuple of str
        The sensors used.
    measurement : str
        ``"model"`` or ``"pipeline"``.
    seed : int
        The episode's seed.
    n_samples : dict
        Samples taken per sensor.
    wall_time_s : float
        Computation time (s).
    leg_distance, leg_entropy : (L,) float
        Distance and total map entropy at the end of each leg.
    final_map : VoxelMap, optional
        The map at the end (when the episode kept it).
    snapshots : list of (N,) float32
        Occupancy every ``snapshot_every`` legs.
    timing : dict
        Pipeline mode: seconds spent rendering, segmenting, projecting, updating.
    found_at_time : (n_objects,) float
        Time (s, turns included) at which each object was first found; NaN if never.
    time : float
        The episode's total time (s).
    leg_samples : (L,) int
        Per leg, how many entries of ``path`` had been recorded when it ended.
    false_finds : int, optional
        Places past the found threshold that hold no litter (:meth:`VoxelMap.false_finds`).
    lifted_by : dict
        Per level (``"b_lo"``, ``"b_hi"``), which sensor's sample first lifted each object past it.
    world : str, optional
        The world the episode ran in (:mod:`litterlab.world.worlds`); None for records written
        before worlds existed.
    rule : str, optional
        The detection rule its measurements followed (:data:`~litterlab.detect.rules.RULES`);
        None for records written before the episode named it.
    rates : dict, optional
        ``{sensor: Hz}`` where the episode was told to sample at other rates than the paper's
        (``run_episode(rates=...)``); None: the paper's rates.
    evidence : str
        How eq. (1) counted the frames (``run_episode(evidence=...)``,
        :data:`~litterlab.mapping.observe.EVIDENCE`): ``"frame"``, the paper's, or ``"look"``.
    """

    found_at: np.ndarray
    path: np.ndarray
    distance: float
    end_reason: str
    waypoints: np.ndarray
    planner: dict
    sensors: tuple[str, ...]
    measurement: str
    seed: int
    n_samples: dict
    wall_time_s: float
    leg_distance: np.ndarray = field(default_factory=lambda: np.zeros(0))
    leg_entropy: np.ndarray = field(default_factory=lambda: np.zeros(0))
    final_map: VoxelMap | None = None
    snapshots: list = field(default_factory=list)
    timing: dict = field(default_factory=dict)  # pipeline mode: seconds in render/segment/project/update
    found_at_time: np.ndarray = field(default_factory=lambda: np.zeros(0))
    time: float = math.nan
    #: Per leg, how many entries of ``path`` had been recorded when it ended (for replays).
    leg_samples: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    #: Places past the found threshold that hold no litter at the end (:meth:`VoxelMap.false_finds`);
    #: None for records written before they were counted.
    false_finds: int | None = None
    #: Per level (``"b_lo"``, ``"b_hi"``), the sensor whose sample first lifted some voxel of each
    #: object past it (None: never); empty for records written before it was kept.
    lifted_by: dict[str, list[str | None]] = field(default_factory=dict)
    world: str | None = None
    rule: str | None = None
    rates: dict[str, float] | None = None
    evidence: str = DEFAULT_EVIDENCE

    def __post_init__(self) -> None:
        if self.found_at_time.size != self.found_at.size:
            self.found_at_time = np.full(self.found_at.size, np.nan)

    @property
    def n_objects(self) -> int:
        return int(self.found_at.size)

    @property
    def n_found(self) -> int:
        return int(np.isfinite(self.found_at).sum())

    @property
    def distance_all_found(self) -> float:
        """Distance at which the last object was found; NaN unless all were."""
        if self.n_objects == 0 or self.n_found < self.n_objects:
            return math.nan
        return float(np.max(self.found_at))

    @property
    def time_all_found(self) -> float:
        """Time (s) at which the last object was found; NaN unless all were."""
        if self.n_objects == 0 or self.n_found < self.n_objects:
            return math.nan
        return float(np.max(self.found_at_time))

    def found_curve(self, axis: str = "distance") -> tuple[np.ndarray, np.ndarray]:
        """Step curve ``(distance or time, objects found)`` from 0 to the episode's end.

        Parameters
        ----------
        axis : {"distance", "time"}
            What the curve runs over.
        """
        if axis not in ("distance", "time"):
            raise ValueError(f"axis must be 'distance' or 'time', got {axis!r}")
        at, end = (self.found_at, self.distance) if axis == "distance" else (self.found_at_time, self.time)
        f = np.sort(at[np.isfinite(at)])
        d = np.concatenate([[0.0], np.repeat(f, 2), [end]])
        n = np.concatenate([[0], np.repeat(np.arange(len(f) + 1), 2)[1:]])
        return d, n

    def to_dict(self) -> dict:
        """The CLI's JSON (``docs/design.md``) plus a few diagnostics."""

        def num(x):
            return None if not math.isfinite(x) else round(float(x), 3)

        return {
            "found_at": [num(x) for x in self.found_at],
            "n_found": self.n_found,
            "n_objects": self.n_objects,
            "distance_all_found": num(self.distance_all_found),
            "distance": round(float(self.distance), 3),
            "found_at_time": [num(x) for x in self.found_at_time],
            "time_all_found": num(self.time_all_found),
            "time": num(self.time),
            "end_reason": self.end_reason,
            "planner": self.planner,
            "sensors": list(self.sensors),
            "measurement": self.measurement,
            **({"rates_hz": dict(self.rates)} if self.rates else {}),
            **({"evidence": self.evidence} if self.evidence != DEFAULT_EVIDENCE else {}),
            **({"world": self.world} if self.world is not None else {}),
            **({"rule": self.rule} if self.rule is not None else {}),
            "seed": self.seed,
            "n_waypoints": len(self.waypoints),
            "n_samples": self.n_samples,
            "wall_time_s": round(self.wall_time_s, 3),
            **({"false_finds": self.false_finds} if self.false_finds is not None else {}),
            **({"lifted_by": self.lifted_by} if self.lifted_by else {}),
        }

    def to_record(self, path: bool = False) -> dict:
        """Plain-data record for caches, with the waypoints (rounded to 1 mm); with ``path``, the
        trajectory too. (The waypoints are always kept, so that a record read back and written
        again keeps its ``n_waypoints``.)

        Parameters
        ----------
        path : bool
            Keep the trajectory too.
        """
        rec = {
            **self.to_dict(),
            "found_at": [None if not math.isfinite(x) else float(x) for x in self.found_at],
            "distance": float(self.distance),
            "found_at_time": [None if not math.isfinite(x) else float(x) for x in self.found_at_time],
            "time": None if not math.isfinite(self.time) else float(self.time),
            "waypoints": np.round(self.waypoints, 3).tolist(),
        }
        if path:
            rec["path"] = np.round(self.path, 3).tolist()
        return rec

    @classmethod
    def from_record(cls, rec: dict) -> EpisodeResult:
        """Inverse of :meth:`to_record` (without the map).

        Parameters
        ----------
        rec : dict
            A record written by :meth:`to_record`.
        """

        def floats(xs: list) -> np.ndarray:
            return np.array([np.nan if x is None else x for x in xs], dtype=float)

        return cls(
            found_at=floats(rec["found_at"]),
            path=np.array(rec.get("path", []), dtype=float).reshape(-1, 3),
            distance=float(rec["distance"]),
            end_reason=rec["end_reason"],
            waypoints=np.array(rec.get("waypoints", []), dtype=float).reshape(-1, 3),
            planner=rec["planner"],
            sensors=tuple(rec["sensors"]),
            measurement=rec["measurement"],
            seed=int(rec["seed"]),
            n_samples=rec["n_samples"],
            wall_time_s=float(rec["wall_time_s"]),
            found_at_time=floats(rec.get("found_at_time", [])),
            time=math.nan if rec.get("time") is None else float(rec["time"]),
            false_finds=None if rec.get("false_finds") is None else int(rec["false_finds"]),
            lifted_by={k: list(v) for k, v in rec.get("lifted_by", {}).items()},
            world=rec.get("world"),
            rule=rec.get("rule"),
            rates=rec.get("rates_hz"),
            evidence=rec.get("evidence", DEFAULT_EVIDENCE),
        )
