"""Episodes: one search, from the start pose until everything is found or the cap is reached.

- :mod:`.loop`: :func:`run_episode`, the plan-fly-sense-update loop.
- :mod:`.motion`: the UUV's kinematics on the 60 Hz episode clock, :data:`START`, :data:`SPEED`.
- :mod:`.measurement`: model-mode and pipeline-mode measurements ``z_i`` and eq. (1), and
  :func:`make_measurements`, one per sensor in the mode an episode names.
- :mod:`.result`: :class:`EpisodeResult`, the found-vs-distance record.
- :mod:`.observer`: :class:`EpisodeObserver`, the hooks an episode calls on whoever watches it
  (a recorder, a live plot); the episode imports none.
"""

from .loop import END_REASONS, MAX_DISTANCE, run_episode
from .measurement import MEASUREMENTS, ModelMeasurement, PipelineMeasurement, make_measurements
from .motion import CLOCK_HZ, SPEED, START, YAW_RATE
from .observer import EpisodeObserver
from .result import EpisodeResult

__all__ = [
    "CLOCK_HZ",
    "END_REASONS",
    "MAX_DISTANCE",
    "MEASUREMENTS",
    "SPEED",
    "START",
    "YAW_RATE",
    "EpisodeObserver",
    "EpisodeResult",
    "ModelMeasurement",
    "PipelineMeasurement",
    "make_measurements",
    "run_episode",
]
