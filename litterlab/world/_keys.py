"""The checks of a scene's JSON that :mod:`.scene` does not spell out itself: the key check every
section shares, the bounds, and the first pair of objects that overlap."""

from __future__ import annotations

import numpy as np

from .._util import validate as v

#: Largest search area (m^2): a survey 64x the paper's (264 x 192 m, 3.8 M voxels; the band < 4.5 M).
MAX_AREA = 60_000.0


def check_keys(where: str, d: dict, allowed: set, required: tuple) -> None:
    """Raise a one-line ``ValueError`` for unknown keys in ``d`` or missing ``required`` ones."""
    unknown = set(d) - allowed
    if unknown:
        raise ValueError(f"{where} has unknown keys {sorted(unknown)}; allowed: {sorted(allowed)}")
    for key in required:
        if key not in d:
            raise ValueError(f"{where} lacks the required key {key!r}")


def parse_bounds(b) -> tuple[tuple[float, float], tuple[float, float]]:
    """A scene's ``bounds``, ``[[x_min, x_max], [y_min, y_max]]``, checked: finite, at least 2 m
    each way, at most :data:`MAX_AREA`."""
    try:
        (x0, x1), (y0, y1) = b
    except (TypeError, ValueError):
        raise ValueError(f"bounds must be [[x_min, x_max], [y_min, y_max]], got {b!r}") from None
    x0, x1 = v.finite("bounds x_min", x0, -1e6, 1e6), v.finite("bounds x_max", x1, -1e6, 1e6)
    y0, y1 = v.finite("bounds y_min", y0, -1e6, 1e6), v.finite("bounds y_max", y1, -1e6, 1e6)
    if not (x1 - x0 >= 2.0 and y1 - y0 >= 2.0):
        raise ValueError(f"bounds must span at least 2 m each way with min < max, got {b!r}")
    if (x1 - x0) * (y1 - y0) > MAX_AREA:
        raise ValueError(f"bounds cover {(x1 - x0) * (y1 - y0):.0f} m^2; at most {MAX_AREA:.0f} m^2 is supported")
    return (x0, x1), (y0, y1)


def overlapping_pair(objects: list) -> tuple[int, int] | None:
    """First overlapping pair (i > j) of a scene's objects (its ``LitterObject`` list), vectorised:
    bounding boxes, exact for two spheres."""
    if len(objects) < 2:
        return None
    c = np.array([o.center for o in objects])
    s = np.array([o.size for o in objects])
    sphere = np.array([o.cls == "sphere" for o in objects])
    reach = (s[:, None] + s[None, :]) / 2
    d = np.abs(c[:, None, :] - c[None, :, :])
    hit = (d < reach[..., None]).all(axis=-1)
    both = sphere[:, None] & sphere[None, :]
    hit &= ~both | (np.sqrt((d * d).sum(axis=-1)) < reach)
    hit &= np.tri(len(objects), k=-1, dtype=bool)
    if not hit.any():
        return None
    i, j = np.argwhere(hit)[0]
    return int(i), int(j)
