"""A sweep's result table: its columns, and reading, appending and trimming its CSV.

One row per episode (:data:`COLUMNS`), appended and flushed as each finishes, so a killed sweep
loses no finished row (:class:`CsvRows`, the runner's store); a torn last line is dropped on
reading (:func:`read_rows`). A table written before the rate, evidence or false-finds columns
existed (:data:`LATE_COLUMNS`) reads back at the paper's rates and evidence with its false finds
uncounted (None), and gains the columns when a sweep first appends a row to it (:func:`_upgrade`).
:mod:`.sweep` re-exports the public names.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Iterable
from pathlib import Path

from .._util.io import atomic_write_text
from ..mapping.observe import DEFAULT_EVIDENCE
from ..world.sensors import PAPER_RATES

#: Columns of the result table, in order.
COLUMNS = (
    "job",
    "scene",
    "planner",
    "alpha",
    "b_lo",
    "b_hi",
    "spacing",
    "n_yaw",
    "sensors",
    "measurement",
    "rule",
    "world",
    "sonar_reach",
    "camera_rate",
    "sonar_rate",
    "evidence",
    "seed",
    "n_objects",
    "n_found",
    "distance_all_found",
    "distance",
    "end_reason",
    "found_at",
    "false_finds",
    "wall_time_s",
)


#: The columns that hold a row's settings (all but its job, its seed and its results).
SETTING_COLUMNS = COLUMNS[1 : COLUMNS.index("seed")]

#: The rate columns (the sweep's rate axis).
RATE_COLUMNS = tuple(f"{n}_rate" for n in PAPER_RATES)
#: The columns added after the first tables were written, with the cell an older row reads back
#: with: the paper's rates (before the rate axis), its evidence, ``frame`` (before the evidence
#: axis), and an empty ``false_finds`` (not counted: rows from before the column).
LATE_COLUMNS = {
    **{f"{n}_rate": str(hz) for n, hz in PAPER_RATES.items()},
    "evidence": DEFAULT_EVIDENCE,
    "false_finds": "",
}


def _missing_late(names: Iterable[str]) -> dict[str, str] | None:
    """The late columns a table with columns ``names`` lacks, and their cells, where it is one of
    this table's earlier layouts ({} for today's); None for a foreign table."""
    names = set(names)
    missing = set(COLUMNS) - names
    if names - set(COLUMNS) or not missing <= set(LATE_COLUMNS):
        return None
    return {k: cell for k, cell in LATE_COLUMNS.items() if k in missing}


def read_rows(path) -> list[dict]:
    """Rows of a sweep CSV, typed; a torn last line (a killed write) is dropped. A table written
    before the rate, evidence or false-finds columns (without some :data:`LATE_COLUMNS`) reads
    back at the paper's rates and evidence, its false finds None."""
    path = Path(path)
    if not path.is_file():
        return []
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if None in r.values():
                continue  # torn line
            late = _missing_late(r)
            if late is None:
                continue  # foreign line
            r.update(late)
            try:
                rows.append(_typed(r))
            except (ValueError, json.JSONDecodeError):
                continue
    return rows


def keep_only(path, jobs: Iterable[str]) -> int:
    """Drop from a sweep CSV every row whose job is not in ``jobs`` — rows of settings that have
    since changed, such as tables recalibrated for a retrained detector, whose job ids no longer
    match — and rewrite it atomically, the kept rows byte for byte. Returns how many were dropped
    (0 leaves the file untouched)."""
    path, keep = Path(path), set(jobs)
    if not path.is_file():
        return 0
    with open(path, newline="") as f:
        lines = f.read().splitlines(keepends=True)
    if not lines:
        return 0
    header, body, col = lines[0], lines[1:], COLUMNS.index("job")

    def job(line: str) -> str | None:
        cells = next(csv.reader([line]), [])
        return cells[col] if len(cells) > col else None

    kept = [line for line in body if job(line) in keep]
    dropped = len(body) - len(kept)
    if dropped:
        atomic_write_text(path, header + "".join(kept))
    return dropped


def _typed(r: dict) -> dict:
    out = dict(r)
    for k in ("alpha", "b_lo", "b_hi", "sonar_reach", *RATE_COLUMNS, "distance", "wall_time_s"):
        out[k] = float(r[k])
    out["spacing"] = None if r["spacing"] in ("", "None") else float(r["spacing"])
    d = r["distance_all_found"]
    out["distance_all_found"] = float(d) if d not in ("", "nan") else math.nan
    for k in ("n_yaw", "seed", "n_objects", "n_found"):
        out[k] = int(r[k])
    out["false_finds"] = None if r["false_finds"] in ("", "None") else int(r["false_finds"])
    out["found_at"] = json.loads(r["found_at"])
    return out


def _upgrade(path: Path) -> None:
    """Give a table written before the rate, evidence or false-finds columns the
    :data:`LATE_COLUMNS` it lacks (each old row at the paper's rates and evidence, its false finds
    empty; every other cell as it was), rewritten
    atomically, so new rows (of any setting) can be appended. Any other table is left as it is."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        late = _missing_late(reader.fieldnames or ())
        if not late:
            return
        old = [r for r in reader if None not in r.values()]  # a torn last line is dropped
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS)
    w.writeheader()
    for r in old:
        w.writerow({**r, **late})
    atomic_write_text(path, buf.getvalue())


def _append(path: Path, row: dict) -> None:
    new = not path.is_file() or path.stat().st_size == 0
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a", newline="") as f:
        if not new:
            # A killed run may leave a torn last line; start ours on a fresh one.
            with open(path, "rb") as g:
                g.seek(-1, os.SEEK_END)
                if g.read(1) != b"\n":
                    f.write("\n")
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        if new:
            w.writeheader()
        w.writerow(_cells(row))
        f.flush()


def _cells(row: dict) -> dict:
    """A row as the strings the CSV holds."""
    return {k: ("" if row[k] is None else str(row[k])) for k in COLUMNS}


class CsvRows:
    """A sweep's result table as a runner store (:class:`~.runner.Store`): rows by job id, each
    appended as it finishes (a torn last line from a kill is dropped on reading). ``rows`` holds
    every row read or added, typed as it reads back."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.rows: dict[str, dict] = {}
        self._upgraded = False  # the table's columns are checked once, before its first new row

    def done(self) -> dict[str, dict]:
        self.rows = {r["job"]: r for r in read_rows(self.path)}
        return self.rows

    def add(self, key: str, result: dict) -> None:
        if not self._upgraded:
            if self.path.is_file() and self.path.stat().st_size:
                _upgrade(self.path)
            self._upgraded = True
        _append(self.path, result)
        self.rows[key] = _typed(_cells(result))  # as the table reads it back
