"""The one local process pool behind experiment recomputes and parameter sweeps."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator


def init_worker() -> None:
    # One torch thread per process: the workers share the cores instead of fighting over them.
    import torch

    torch.set_num_threads(1)


def map_unordered(fn: Callable, items: Iterable, workers: int) -> Iterator[tuple[object, object]]:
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
