"""Planning: where the UUV looks next.

- :mod:`.base`: the :class:`Planner` protocol, the candidate :func:`waypoint_grid` and the
  paper's planner settings (:data:`~.base.PAPER_ALPHA`, ``PAPER_SPACING``, ``PAPER_N_YAW``,
  ``LANE_SPACING``; the bounds are :data:`~litterlab.mapping.voxelmap.PAPER_BOUNDS`).
- :mod:`.active`: :class:`ActivePlanner`, the paper's eq. (6) next-best-view search.
- :mod:`.beam`: non-myopic beam search over waypoint sequences (beyond the paper).
- :mod:`.fov`: every candidate's field of view, run-length encoded (CSR) and cached.
- :mod:`.incremental`: eq. (6) kept up to date between decisions, bit for bit the full rescoring.
- :mod:`._kernels` (private): the compiled union of the sensors' views into runs.
- :mod:`.lawnmower`: :class:`Lawnmower`, the coverage pattern it is compared with.
- :mod:`.factory`: :func:`make_planner`, planners from names such as ``active-h3-relative``, and
  :func:`planner_name`, a planner's name from its ``describe()``.
"""

from ..mapping.voxelmap import PAPER_BOUNDS
from .active import TRAVEL, UTILITIES, ActivePlanner
from .base import LANE_SPACING, PAPER_ALPHA, PAPER_N_YAW, PAPER_SPACING, Planner, waypoint_grid
from .factory import PLANNERS, make_planner, planner_kwargs, planner_name
from .fov import RunLengthFOV, candidate_fov, clear_fov_cache, encode_runs
from .lawnmower import Lawnmower

__all__ = [
    "LANE_SPACING",
    "PAPER_ALPHA",
    "PAPER_BOUNDS",
    "PAPER_N_YAW",
    "PAPER_SPACING",
    "PLANNERS",
    "TRAVEL",
    "UTILITIES",
    "ActivePlanner",
    "Lawnmower",
    "Planner",
    "RunLengthFOV",
    "candidate_fov",
    "clear_fov_cache",
    "encode_runs",
    "make_planner",
    "planner_kwargs",
    "planner_name",
    "waypoint_grid",
]
