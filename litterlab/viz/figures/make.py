"""``litterlab figures``: draw registered figures to PNG and PDF, and the results table."""

from __future__ import annotations

from functools import partial
from pathlib import Path

from matplotlib.figure import Figure

from ..._util.io import atomic_write, atomic_write_text
from ...experiments.caches import Caches
from ...experiments.paper_numbers import results_markdown
from ...world import worlds
from ...world.worlds import DEFAULT_WORLD
from .registry import REGISTRY


def _save(fig: Figure, ext: str, path: Path) -> None:
    # No creation date in PDFs: a redraw of the same figure is byte-identical.
    fig.savefig(path, format=ext, metadata={"CreationDate": None} if ext == "pdf" else None)


def make_figures(
    only: list[str] | None = None,
    recompute: bool = False,
    out: Path | str | None = None,
    progress: bool = True,
    workers: int = 1,
    dask: str | None = None,
    world: str | None = None,
) -> list[Path]:
    """Draw the registered figures (all, or ``only``) as PNG and PDF for each world (``world``:
    just that one), into the world's folder (:attr:`~litterlab.world.worlds.World.figures`:
    ``figures/`` for the paper's, ``figures/seabed/``) or ``out`` (a ``seabed/`` folder inside
    it for the seabed's); experiments that are recomputed run their episodes in ``workers``
    processes (or on the Dask cluster ``dask``: an address, or ``"local"``), each at most once.
    The whole set of both worlds writes ``results.md`` too: the paper's numbers beside both
    worlds'."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = only if only else list(REGISTRY)
    unknown = [n for n in names if n not in REGISTRY]
    if unknown:
        raise ValueError(f"unknown figure(s) {', '.join(unknown)} (litterlab figures --list names them all)")
    chosen = worlds.names() if world is None else (worlds.get(world).name,)
    caches = {w: Caches(recompute=recompute, progress=progress, workers=workers, dask=dask, world=w) for w in chosen}
    written = []
    for w, cache in caches.items():
        folder = _folder(w, out)
        for name in names:
            if w not in REGISTRY[name].worlds:
                continue
            fig = REGISTRY[name].fn(cache)
            for ext in ("png", "pdf"):
                written.append(atomic_write(folder / f"{name}.{ext}", partial(_save, fig, ext)))
            plt.close(fig)
    if not only and world is None:  # the whole set: the results table goes with it
        written.append(atomic_write_text(_folder(DEFAULT_WORLD, out) / "results.md", results_markdown(caches)))
    return written


def _folder(world: str, out: Path | str | None) -> Path:
    """Where ``world``'s figures go: its own folder, or under ``out``."""
    if out is None:
        return worlds.get(world).figures
    return Path(out) if world == DEFAULT_WORLD else Path(out) / world
