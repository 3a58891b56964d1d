"""The figure registry: every figure by name, with a caption and the one function that draws it.

A figure function takes a :class:`~litterlab.experiments.Caches` (the cached results it draws
from, loaded once per drawing run) and returns a matplotlib figure. ``REGISTRY[name].draw()``
runs it with fresh caches; ``litterlab figures`` runs every figure with one shared set.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from matplotlib.figure import Figure

from ...experiments.caches import Caches
from ...world.worlds import DEFAULT_WORLD

FigureFn = Callable[[Caches], Figure]


@dataclass(frozen=True)
class FigureSpec:
    """A registered figure: its name, caption, drawing function and the worlds it is drawn for
    (the paper's figures in both; the sweeps beyond the paper, and ``claims_map``, which spans
    both worlds itself, in the paper's)."""

    name: str
    caption: str
    fn: FigureFn
    worlds: tuple[str, ...] = ("paper", "seabed")

    def draw(
        self, recompute: bool = False, progress: bool = True, workers: int = 1, world: str = DEFAULT_WORLD
    ) -> Figure:
        """The figure of ``world`` (:mod:`litterlab.world.worlds`), from its caches (or
        recomputed, with ``recompute``, in ``workers`` processes)."""
        return self.fn(Caches(recompute=recompute, progress=progress, workers=workers, world=world))


class _Registry(dict[str, FigureSpec]):
    """The registered figures by name; an unknown name's KeyError lists the known ones."""

    def __missing__(self, name: str) -> FigureSpec:
        raise KeyError(self.unknown(name))

    def unknown(self, name: str) -> str:
        """What an unknown figure name is told."""
        return f"unknown figure {name!r}; registered: {', '.join(self)}"


REGISTRY: _Registry = _Registry()


def register(name: str, caption: str, worlds: tuple[str, ...] = ("paper", "seabed")) -> Callable[[FigureFn], FigureFn]:
    """Decorator: register ``fn`` as figure ``name``, drawn for ``worlds``."""

    def deco(fn: FigureFn) -> FigureFn:
        if name in REGISTRY:
            raise ValueError(f"figure {name!r} is registered twice")
        REGISTRY[name] = FigureSpec(name, caption, fn, tuple(worlds))
        return fn

    return deco


def show(name: str, world: str = DEFAULT_WORLD) -> None:
    """Draw registered figure ``name`` of ``world`` in a notebook, from the caches, without
    progress bars.

    Returns nothing, so the inline backend shows the figure once (returning it as well would
    embed the same image twice).
    """
    if name not in REGISTRY:
        raise ValueError(REGISTRY.unknown(name))
    REGISTRY[name].draw(recompute=False, progress=False, world=world)
