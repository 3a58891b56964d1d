"""What the benchmark scripts share: a Markdown table in the README between two markers.

``benchmarks/run.py`` and ``benchmarks/pipeline_episodes.py`` each write their table there, and
the tests read it back. Not a benchmark itself (the leading underscore): the scripts import it
from their own folder.
"""

from __future__ import annotations

from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def write_table(start: str, end: str, table: str) -> None:
    """Put ``table`` into README.md between the marker lines ``start`` and ``end``."""
    text = README.read_text()
    a, b = text.index(start) + len(start), text.index(end)
    README.write_text(text[:a] + "\n" + table + "\n" + text[b:])


def table_rows(start: str, end: str) -> list[str]:
    """The table rows (lines starting with ``|``) in README.md between ``start`` and ``end``."""
    text = README.read_text()
    block = text[text.index(start) + len(start) : text.index(end)]
    return [line for line in block.splitlines() if line.startswith("|")]
