"""Sweep throughput: the same 16 model-mode episodes in one process, in 2 local processes, and on
a 2-worker Dask LocalCluster, side by side in one run.

    .venv/bin/python benchmarks/sweep_scaling.py

Writes benchmarks/sweep_scaling.json: wall times, the speed-up of 2 processes over 1, and the
Dask overhead per episode against the local pool (start-up included, reported separately).
"""

import json
import tempfile
import time
from pathlib import Path

from litterlab.experiments.sweep import SweepSpec, expand, sweep

SPEC = SweepSpec(scene=["scene1", "scene2"], alpha=[0.0, 5.0, 500.0, 5000.0], sonar_reach=[30.0, 12.0], seeds=1)


def timed_sweep(workers: int, dask: str | None = None) -> float:
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        sweep(SPEC, Path(d) / "s.csv", workers=workers, dask=dask, progress=False)
        return time.perf_counter() - t


def dask_startup() -> float:
    from dask.distributed import Client

    from litterlab.experiments.runner import local_cluster

    t = time.perf_counter()
    with local_cluster(2) as c, Client(c):  # the cluster a sweep's --dask local starts
        pass
    return time.perf_counter() - t


def main() -> None:
    n = len(expand(SPEC))
    one, two, dsk = timed_sweep(1), timed_sweep(2), timed_sweep(2, "local")
    start = dask_startup()
    out = {
        "episodes": n,
        "one_process_s": one,
        "two_processes_s": two,
        "dask_local_2_workers_s": dsk,
        "speedup_2_vs_1": one / two,
        "dask_startup_s": start,
        "dask_overhead_per_episode_s": (dsk - start - two) / n,
    }
    Path(__file__).with_name("sweep_scaling.json").write_text(json.dumps(out, indent=1) + "\n")
    for k, v in out.items():
        print(f"{k:>30}: {v:.3f}" if isinstance(v, float) else f"{k:>30}: {v}")


if __name__ == "__main__":
    import argparse

    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args()
    main()
