"""Scenes named by a spec string — ``scene1``, ``scene2``, a JSON file, ``random:N``,
``random-SEED``, ``survey:AREA[:SEED]`` — as the CLI, sweeps and comparisons take them, and
:func:`check_scene`, which the API's entry points take a scene through."""

from __future__ import annotations

import math
import re
from pathlib import Path

from .scene import PAPER_BOUNDS_XY, PAPER_SCENES, Scene

#: What a scene spec may be, in words (help texts and messages).
SCENE_SPECS = "scene1, scene2, random:N, random-SEED, survey:AREA[:SEED] or a scene JSON file"
_ONE_LAYOUT = re.compile(r"random-(\d+)")  # random-SEED: one random layout, as results name it


def survey(area: int, seed: int = 0) -> Scene:
    """A survey-sized random scene: ``area`` times the paper's search area (a square number:
    1, 4, 16, 64), same aspect, three litter clusters per paper-sized patch."""
    k = math.isqrt(area)
    if k * k != area or not 1 <= k <= 8:
        raise ValueError(f"survey area must be a square number of paper areas from 1 to 64, got {area}")
    (x0, x1), (y0, y1) = PAPER_BOUNDS_XY
    bounds = ((x0, x0 + k * (x1 - x0)), (y0, y0 + k * (y1 - y0)))
    scene = Scene.random(seed=seed, bounds=bounds, n_clusters=3 * area)
    scene.name = f"survey-{area}-{seed}"  # what a progress bar and a result call it
    return scene


def names_a_file(spec: str) -> bool:
    """Whether ``spec`` is a scene file's path rather than one of the named forms.

    Parameters
    ----------
    spec : str
        A scene spec.
    """
    named = spec in PAPER_SCENES or spec.startswith(("random:", "survey:"))
    return not (named or _ONE_LAYOUT.fullmatch(spec))


def resolve_scene(spec: str) -> list[Scene]:
    """Scenes named by one spec: ``scene1``, ``scene2``, a JSON path, ``random:N`` (the random
    layouts with seeds 0..N-1), ``random-SEED`` (the one layout of that seed, as results name
    it: ``random-101``), or ``survey:AREA[:SEED]`` (:func:`survey`)."""
    if spec.startswith("survey:"):
        parts = spec.split(":")
        try:
            area, seed = int(parts[1]), int(parts[2]) if len(parts) > 2 else 0
        except (ValueError, IndexError):
            raise ValueError(f"scene must be survey:AREA or survey:AREA:SEED (integers), got {spec!r}") from None
        try:
            return [survey(area, seed)]
        except ValueError as e:
            raise ValueError(f"scene {spec}: {e}") from None
    if spec.startswith("random:"):
        try:
            n = int(spec.split(":", 1)[1])
        except ValueError:
            raise ValueError(f"scene must be random:N (an integer N), got {spec!r}") from None
        if not 1 <= n <= 1000:
            raise ValueError(f"scene random:N needs 1 <= N <= 1000, got {n}")
        return [Scene.random(seed=k) for k in range(n)]
    one = _ONE_LAYOUT.fullmatch(spec)
    if one:
        return [Scene.random(seed=int(one.group(1)))]
    if spec in PAPER_SCENES:
        return [Scene.paper(spec)]
    if not spec.lower().endswith(".json") and not Path(spec).is_file():  # a typo, not a missing file
        raise ValueError(f"scene must be {SCENE_SPECS}, got {spec!r}")
    return [Scene.from_json(spec)]


def one_scene(spec: str) -> Scene:
    """The one scene ``spec`` names (:func:`resolve_scene`; ``random:N`` with N > 1 names several).

    Parameters
    ----------
    spec : str
        One of :data:`SCENE_SPECS`.
    """
    scenes = resolve_scene(spec)
    if len(scenes) != 1:
        raise ValueError(f"scene names one scene; {spec!r} gives {len(scenes)}")
    return scenes[0]


def check_scene(scene: object) -> Scene:
    """``scene`` if it is a :class:`Scene`; anything else (a scene's name, say) is one
    ``ValueError`` saying how to get one."""
    if not isinstance(scene, Scene):
        got = repr(scene)[:80]
        raise ValueError(f"scene must be a Scene (Scene.paper('scene1'), Scene.from_json(path), ...), got {got}")
    return scene
