"""Experiments: the paper's, comparisons, parameter sweeps, their statistics and caches.
Computation only; :mod:`litterlab.viz` draws.

- :mod:`.paper`: the paper's §IV experiments, resumable runs, cached results.
- :mod:`.caches`: :class:`Caches`, one drawing run's view of every cached result.
- :mod:`.compare`: planners side by side over scenes and seeds (``litterlab compare``).
- :mod:`.sweep` and :mod:`.presets`: grids of settings as resumable CSV tables (``litterlab sweep``;
  the runner is :func:`litterlab.experiments.sweep.sweep`).
- :mod:`.sensitivity`: summaries of the preset sweeps.
- :mod:`.stats`: the one convention for "never", quartiles and ratios.
- :mod:`.results`: the paper's numbers beside ours (``figures/results.md``).
- :mod:`.detection`: the detectors' cached test-split evaluation.
- :mod:`.claims`: where the paper's findings hold, over clutter density x temperature.
- :mod:`.settings`: :data:`MAX_DISTANCE`, :data:`N_SEEDS`.
"""

from .caches import Caches
from .compare import STRATEGIES, Row, compare, ratio_table, summarise
from .paper import EXPERIMENTS, Experiment, Results, Run, load_results, run_experiment
from .presets import PRESETS, preset_path, preset_rows
from .results import PAPER, beside_rows, results_markdown, results_rows
from .settings import MAX_DISTANCE, N_SEEDS
from .stats import found_by, found_quantiles, found_stats, quartiles, ratio
from .sweep import Job, SweepSpec, expand, read_rows, run_job

__all__ = [
    "EXPERIMENTS",
    "MAX_DISTANCE",
    "N_SEEDS",
    "PAPER",
    "PRESETS",
    "STRATEGIES",
    "Caches",
    "Experiment",
    "Job",
    "Results",
    "Row",
    "Run",
    "SweepSpec",
    "beside_rows",
    "compare",
    "expand",
    "found_by",
    "found_quantiles",
    "found_stats",
    "load_results",
    "preset_path",
    "preset_rows",
    "quartiles",
    "ratio",
    "ratio_table",
    "read_rows",
    "results_markdown",
    "results_rows",
    "run_experiment",
    "run_job",
    "summarise",
]
