"""The figure registry: every paper figure (and the ones beyond it) by name, drawn by one
function from the cached results.

- :mod:`.registry`: :data:`REGISTRY`, :func:`register`, :func:`show`.
- :mod:`.paper`: the experiment figures and sensor tables (paper Figs. 5-10).
- :mod:`.detection`: the segmenters' figures (paper Figs. 2-4).
- :mod:`.sensitivity`: the sweeps' figures.
- :mod:`.claims`: ``claims_map``, where the paper's findings hold over the worlds and T.
- :mod:`.temperature`: ``temperature_fit``, the paper's T inferred on scene 1.
- :mod:`.held_out`: ``held_out_layouts``, the paper world on random layouts the T fit never saw.
- :mod:`.make`: :func:`make_figures`, behind ``litterlab figures``.

``ll.figures.REGISTRY[name].draw()`` returns a matplotlib figure; ``litterlab figures``
writes ``figures/NAME.png`` and ``.pdf`` for each and ``figures/results.md``.
"""

# Importing a figure module registers its figures, in this order (the order `litterlab figures` draws).
from . import paper  # noqa: F401

# isort: split
from . import claims, detection, held_out, sensitivity, temperature  # noqa: F401
from .make import make_figures
from .registry import REGISTRY, FigureSpec, register, show

__all__ = ["REGISTRY", "FigureSpec", "make_figures", "register", "show"]
