"""The one experiment runner: jobs with cache keys, resumable stores, one progress bar, on a local
process pool or a Dask cluster.

Every experiment of the package runs through :func:`run_jobs`: the paper's experiments
(:mod:`.our_runs`), the claims grid (:mod:`.claims`), parameter sweeps (:mod:`.sweep`) and
``litterlab compare`` (:mod:`.compare`). A job is a frozen dataclass whose fields are every
setting that changes its result; its :func:`job_key` hashes them (and a digest of what it reads
besides its settings: the scene's content, the sensor tables, the detector weights), so a job
run under other settings or inputs is never taken for a finished one.

* :func:`run_jobs` skips the jobs its ``store`` already holds, runs the rest (each job's result
  depends only on the job, so the order and the executor do not change it), adds each result to
  the store as it finishes and returns the results in the jobs' order.
* A store is anything with ``done() -> {key: result}`` and ``add(key, result)``:
  :class:`JsonLines` appends one JSON line per finished job (a torn last line from a kill is
  skipped, so an interrupted run resumes where it stopped); the sweeps' CSV table is another.
* :func:`execute` runs a function over items in this process (``workers=1``), in a local
  process pool, or on Dask (``dask="local"`` starts a ``LocalCluster`` of ``workers`` workers;
  an address connects to a running scheduler).
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import asdict, fields, is_dataclass
from pathlib import Path
from typing import Any, Protocol, TypeVar

from .._util import validate as v
from .._util.parallel import map_unordered

J = TypeVar("J")
R = TypeVar("R")


def check_workers(workers: object) -> int:
    """``workers`` as a count of processes or Dask workers in [1, 1024], or one ``ValueError``
    (every runner of experiments, sweeps, comparisons and the T fit takes this one range)."""
    return v.positive_int("workers", workers, 1, 1024)


class Store(Protocol):
    """Where a run keeps finished results by job key (:class:`JsonLines`, a sweep's CSV)."""

    def done(self) -> dict[str, Any]: ...

    def add(self, key: str, result: Any) -> None: ...


#: A field's ``metadata["key"]`` for a setting added after results were cached: it enters the
#: key only where it differs from its default, so a job at the default keys as it did before
#: the field existed and its cached result stays valid.
WHEN_SET = "when-set"


def job_key(job: Any, length: int = 16) -> str:
    """A job's cache key: the hex SHA-1 of its keyed fields as sorted JSON (fields declared with
    ``metadata={"key": False}`` are left out: they must be covered by a digest field instead;
    those with ``metadata={"key": WHEN_SET}`` count only where set, :data:`WHEN_SET`)."""
    if not is_dataclass(job) or isinstance(job, type):
        raise TypeError(f"a job is a dataclass instance, got {type(job).__name__}")
    d = {}
    for f in fields(job):
        keyed = f.metadata.get("key", True)
        val = getattr(job, f.name)
        if keyed == WHEN_SET and val == f.default:
            continue
        if keyed:
            d[f.name] = asdict(val) if is_dataclass(val) and not isinstance(val, type) else val
    return hashlib.sha1(json.dumps(d, sort_keys=True).encode()).hexdigest()[:length]


class JsonLines:
    """A resumable store: one line ``{"key": ..., "result": ...}`` per finished job, appended and
    flushed as each finishes. Lines under another key scheme, or torn by a kill, are skipped."""

    def __init__(self, path: str | Path):
        self.path = Path(path)

    def done(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if not self.path.is_file():
            return out
        for line in self.path.read_text().splitlines():
            try:
                d = json.loads(line)
                out[str(d["key"])] = d["result"]
            except (json.JSONDecodeError, KeyError, TypeError):
                continue
        return out

    def add(self, key: str, result: Any) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        torn = False
        if self.path.is_file() and self.path.stat().st_size > 0:
            with open(self.path, "rb") as g:
                g.seek(-1, 2)
                torn = g.read(1) != b"\n"
        with open(self.path, "a") as f:
            if torn:  # a killed run left half a line: start ours on a fresh one
                f.write("\n")
            f.write(json.dumps({"key": key, "result": result}, separators=(",", ":")) + "\n")
            f.flush()

    def remove(self) -> None:
        """Drop the log (once its results are in a finished cache)."""
        self.path.unlink(missing_ok=True)


def run_jobs(
    jobs: Sequence[J],
    fn: Callable[[J], R],
    *,
    key: Callable[[J], str] = job_key,
    store: Store | None = None,
    workers: int = 1,
    dask: str | None = None,
    progress: bool = True,
    desc: str = "episodes",
    unit: str = "ep",
) -> list[R]:
    """``fn(job)`` for every job, in the jobs' order: from ``store`` where it holds the job's
    key, else run (``workers`` local processes, or on ``dask``) and added to ``store``.

    One progress bar over all the jobs (those already done count from the start). Jobs with the
    same key run once.
    """
    workers = check_workers(workers)
    done: dict[str, Any] = dict(store.done()) if store is not None else {}
    keys = [key(j) for j in jobs]
    todo = list({k: j for k, j in zip(keys, jobs, strict=True) if k not in done}.items())
    bar = None
    if progress and todo:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(set(keys)), initial=len(set(keys)) - len(todo), desc=desc, unit=unit, file=sys.stderr)
    try:
        for (k, _job), result in execute(_Call(fn), todo, workers, dask):
            done[k] = result
            if store is not None:
                store.add(k, result)
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return [done[k] for k in keys]


class _Call:
    """``fn`` applied to the job of a ``(key, job)`` pair (picklable for a pool or Dask)."""

    def __init__(self, fn: Callable[[Any], Any]):
        self.fn = fn

    def __call__(self, item: tuple[str, Any]) -> Any:
        return self.fn(item[1])


def execute(
    fn: Callable[[J], R], items: Iterable[J], workers: int = 1, dask: str | None = None
) -> Iterator[tuple[J, R]]:
    """``(item, fn(item))`` as each finishes: locally (:func:`~litterlab._util.parallel.map_unordered`)
    or on a Dask cluster (``dask``: a scheduler address, or ``"local"``)."""
    items = list(items)
    if not items:
        return
    if dask:
        yield from _execute_dask(fn, items, workers, dask)
    else:
        yield from map_unordered(fn, items, workers)


def local_cluster(workers: int) -> Any:
    """The ``LocalCluster`` that ``dask="local"`` starts: ``workers`` processes of one thread.

    Its dashboard takes a free port: ``dashboard_address=None`` still binds 8787
    (dask/distributed#8136), so a second cluster at once (another sweep, a notebook's) failed
    with "Port 8787 is already in use".
    """
    from dask.distributed import LocalCluster

    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")


def _execute_dask(fn: Callable[[J], R], items: list[J], workers: int, address: str) -> Iterator[tuple[J, R]]:
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise ValueError("--dask needs dask.distributed: pip install distributed") from None
    cluster = None
    if address == "local":
        cluster = local_cluster(workers)
        client = Client(cluster)
    else:
        try:
            client = Client(address, timeout="10s")
        except OSError as e:
            raise ValueError(f"cannot reach the Dask scheduler at {address!r}: {e}") from None
    try:
        futures = client.map(fn, items, pure=False)
        index = {f.key: k for k, f in enumerate(futures)}
        for fut in as_completed(futures):
            yield items[index[fut.key]], fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
