"""Settings shared by every experiment, sweep and the explorer: one place each."""

from ..episode.loop import MAX_DISTANCE

__all__ = ["HELD_OUT_LAYOUTS", "HELD_OUT_SEEDS", "MAX_DISTANCE", "N_SEEDS"]

#: Seeds per curve of the paper's experiments.
N_SEEDS = 10
#: ``Scene.random`` seeds of the held-out layouts the paper world's fitted T is checked on: chosen
#: on 2026-12-17 before the T fit first ran, never looked at during it (README "The paper's T").
HELD_OUT_LAYOUTS = (101, 102, 103, 104, 105)
#: Seeds per curve on each held-out layout.
HELD_OUT_SEEDS = (0, 1, 2)
