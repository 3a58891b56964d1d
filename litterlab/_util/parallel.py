"""The one local process pool behind experiment recomputes and parameter sweeps."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable, Iterator
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")

#: Threads each worker process may use for BLAS/OpenMP (and torch, where a worker loads it).
WORKER_THREADS = 1


def local_threads() -> int:
    """Threads this process may use for its own parallel loops: ``OMP_NUM_THREADS`` where set
    (a pool's workers set it to :data:`WORKER_THREADS`), else the cores it may run on."""
    env = os.environ.get("OMP_NUM_THREADS", "")
    if env.isdigit() and int(env) > 0:
        return int(env)
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def init_worker() -> None:
    """Pin each worker to :data:`WORKER_THREADS` thread(s) so the workers share the cores
    instead of fighting over them.

    torch is not imported here: a model-mode worker never needs it. The environment variables
    make a torch (or OpenMP) loaded later in the worker start with one thread; a torch that the
    parent had already imported (a forked worker inherits it) is set directly.
    """
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(WORKER_THREADS)
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(WORKER_THREADS)


def map_unordered(fn: Callable[[T], R], items: Iterable[T], workers: int) -> Iterator[tuple[T, R]]:
    """``(item, fn(item))`` for every item, as each finishes: in this process when ``workers``
    is 1 (or there is at most one item), else in up to ``workers`` processes."""
    items = list(items)
    if workers <= 1 or len(items) <= 1:
        for item in items:
            yield item, fn(item)
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(min(workers, len(items)), initializer=init_worker) as pool:
        futures = {pool.submit(fn, item): item for item in items}
        for fut in as_completed(futures):
            yield futures[fut], fut.result()
