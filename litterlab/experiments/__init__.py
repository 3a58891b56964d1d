"""Experiments: our runs of the paper's, comparisons, parameter sweeps, their statistics and
caches, all through one runner. Computation only; :mod:`litterlab.viz` draws.

- :mod:`.runner`: the one experiment runner: jobs and their cache keys (:func:`job_key`),
  resumable stores (:class:`JsonLines`), one progress bar, a local process pool or Dask.
- :mod:`.episodes`: :class:`EpisodeJob`, one episode as a runner job.
- :mod:`.our_runs`: our runs of the paper's §IV experiments: definitions, resumable runs,
  cached results.
- :mod:`.paper_numbers`: the paper's own numbers, beside ours (``figures/results.md``).
- :mod:`.caches`: :class:`Caches`, one drawing run's view of every cached result.
- :mod:`.comparison`: :func:`compare`, planners side by side over scenes and seeds
  (``litterlab compare``). (Not ``compare.py``: a submodule of a function's name would shadow
  the function once imported.)
- :mod:`.sweep` and :mod:`.presets`: grids of settings as resumable CSV tables (``litterlab sweep``);
  :mod:`.sweep_table` the table's columns and its CSV.
- :mod:`.sensitivity`: summaries of the preset sweeps.
- :mod:`.claims`: where the paper's findings hold, over clutter density x temperature.
- :mod:`.held_out`: the paper world on held-out random layouts (predictions of the fitted T).
- :mod:`.temperature`: the paper's T, inferred once on scene 1.
- :mod:`.calibration`: the §III-B sweeps that record what the tables are estimated from
  (``litterlab calibrate``).
- :mod:`.detection`: the detectors' cached test-split evaluation, and :func:`object_view_scores`
  (every object through the camera from the same views).
- :mod:`.stats`: the one convention for "never", quartiles and ratios.
- :mod:`.settings`: :data:`MAX_DISTANCE`, :data:`N_SEEDS`, the held-out layouts and their seeds.

Where a new experiment goes: a module here that builds its jobs (an :class:`EpisodeJob` per
episode, or a frozen dataclass of its own whose fields are every setting that changes its
result), hands them to :func:`run_jobs` with a store (a :class:`JsonLines` log under
``data/worlds/WORLD/results/`` makes it resumable) and writes its cache atomically under a key
made from the jobs' keys, as :func:`~.our_runs.load_results` does; a method on :class:`Caches`
so figures load it once; a figure in :mod:`litterlab.viz.figures` that draws from it.
``workers`` and ``dask`` then work for it as for every other.

The names below load on first use, so ``litterlab --help`` does not pay for all of them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .._util.lazy import lazy_names, public_dir

if TYPE_CHECKING:
    from .caches import Caches
    from .comparison import STRATEGIES, Row, compare, ratio_table, summarise
    from .detection import object_view_scores
    from .episodes import EpisodeJob
    from .held_out import LayoutRatios, held_out_ratios
    from .our_runs import EXPERIMENTS, Experiment, Results, Run, load_results, run_experiment
    from .paper_numbers import PAPER, results_markdown, results_rows
    from .presets import PRESETS, preset_path, preset_rows
    from .runner import JsonLines, job_key, run_jobs
    from .settings import HELD_OUT_LAYOUTS, HELD_OUT_SEEDS, MAX_DISTANCE, N_SEEDS
    from .stats import found_by, found_quantiles, found_stats, quartiles, ratio
    from .sweep import Job, SweepSpec, expand, read_rows, run_job

_LAZY = {
    ".caches": ("Caches",),
    ".comparison": ("STRATEGIES", "Row", "compare", "ratio_table", "summarise"),
    ".detection": ("object_view_scores",),
    ".episodes": ("EpisodeJob",),
    ".held_out": ("LayoutRatios", "held_out_ratios"),
    ".our_runs": ("EXPERIMENTS", "Experiment", "Results", "Run", "load_results", "run_experiment"),
    ".paper_numbers": ("PAPER", "results_markdown", "results_rows"),
    ".presets": ("PRESETS", "preset_path", "preset_rows"),
    ".runner": ("JsonLines", "job_key", "run_jobs"),
    ".settings": ("HELD_OUT_LAYOUTS", "HELD_OUT_SEEDS", "MAX_DISTANCE", "N_SEEDS"),
    ".stats": ("found_by", "found_quantiles", "found_stats", "quartiles", "ratio"),
    ".sweep": ("Job", "SweepSpec", "expand", "read_rows", "run_job"),
}
_WHERE = {name: module for module, names in _LAZY.items() for name in names}

__all__ = [
    "EXPERIMENTS",
    "HELD_OUT_LAYOUTS",
    "HELD_OUT_SEEDS",
    "MAX_DISTANCE",
    "N_SEEDS",
    "PAPER",
    "PRESETS",
    "STRATEGIES",
    "Caches",
    "EpisodeJob",
    "Experiment",
    "Job",
    "JsonLines",
    "LayoutRatios",
    "Results",
    "Row",
    "Run",
    "SweepSpec",
    "compare",
    "expand",
    "found_by",
    "found_quantiles",
    "found_stats",
    "held_out_ratios",
    "job_key",
    "load_results",
    "object_view_scores",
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
    "run_jobs",
    "summarise",
]


_load = lazy_names(__name__, _WHERE)


def __getattr__(name: str) -> Any:
    return _load(name, globals())


__dir__ = public_dir(__name__, __all__)
