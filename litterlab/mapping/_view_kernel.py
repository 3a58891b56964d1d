"""The lattice field-of-view query compiled with numba: one pass over the window's columns and
their voxels, no temporaries.

It computes what :meth:`LatticeView.query_reference` computes with numpy, operation for
operation and in the same precisions (the float32 lattice, float64 level frame, float32 products
of the pitch with the float32 heights), so the voxels in view and their order are the same. The
one step done differently is the bearing bin: in view ``x > 0``, where ``atan2(y, x)`` rises with
``y / x``, so the bin is found by comparing ``y / x`` with the tangents of the bin edges instead
of scaling an arctangent. The two can disagree only for a voxel within rounding (about 1e-16
rad) of a bin edge; ``tests/test_sensors.py`` compares them on many poses of a sloping,
cluttered survey floor, and rerun cached episodes equal their records.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def view_kernel(
    xs,  # (nx,) float32 column x of the lattice
    ys,  # (ny,) float32 row y
    zflat,  # (layers, ny * nx) float32 voxel z
    window,  # (4,) int64: r0, r1, c0, c1
    frame,  # (6,) float64: ox, oy, cos yaw, sin yaw, cos pitch, sin pitch
    oz32,  # float32 sensor height, as the heights' float32 offset
    cull,  # (3,) float64: reach^2, max(-sin(pitch) dz) over the lattice's heights, tan(hfov / 2)
    fov,  # (5,) float64: sonar flag, tan(hfov/2), tan(vfov/2) (camera) or its square (sonar), max^2, min^2
    reach2,  # float64 of the float32 reach^2
    edges,  # (4,) float64: first range edge, range scale, first bearing edge, bearing scale
    shape,  # (3,) int64: range bins, bearing bins, with_bins flag
    keep,  # (n_flat,) bool per flat bin, or (0,) for all
    tan_edges,  # (nb + 1,) float64 tan of the bearing edges
):
    r0, r1, c0, c1 = window[0], window[1], window[2], window[3]
    ox, oy, c, s, cb, sb = frame[0], frame[1], frame[2], frame[3], frame[4], frame[5]
    reach_sq, dz_term, tan_hc = cull[0], cull[1], cull[2]
    sonar, tan_h, tan_v, rmax2, rmin2 = fov[0] != 0.0, fov[1], fov[2], fov[3], fov[4]
    nr, nb, with_bins = shape[0], shape[1], shape[2] != 0
    nx = xs.size
    cb32, sb32 = np.float32(cb), np.float32(sb)
    # columns: level frame and the conservative 2-D cull (Sensor.level_frame, Sensor.column_cull)
    n_win = max(r1 - r0, 0) * max(c1 - c0, 0)
    gcol = np.empty(n_win, dtype=np.int64)
    fwd = np.empty(n_win)
    lat = np.empty(n_win)
    n = 0
    for r in range(r0, r1):
        dy = np.float64(ys[r]) - oy
        for col in range(c0, c1):
            dx = np.float64(xs[col]) - ox
            f = c * dx + s * dy
            lt = c * dy - s * dx
            xs_max = cb * f + dz_term
            if f * f + lt * lt <= reach_sq and abs(lt) <= tan_hc * xs_max and xs_max > 0:
                gcol[n], fwd[n], lat[n] = r * nx + col, f, lt
                n += 1
    layers = zflat.shape[0]
    idx = np.empty(layers * n, dtype=np.int64)
    bins = np.empty(layers * n if with_bins else 0, dtype=np.int32)
    m = 0
    for k in range(layers):
        for q in range(n):
            # Sensor.pitch_frame: float32 products of the pitch with the float32 height offset
            dz = zflat[k, gcol[q]] - oz32
            x = cb * fwd[q] - np.float64(sb32 * dz)
            y = lat[q]
            z = sb * fwd[q] + np.float64(cb32 * dz)
            # Sensor.fov_local and the reach
            if sonar:
                h2 = x * x + y * y
                r2 = h2 + z * z
                inside = x > 0 and abs(y) <= tan_h * x and z * z <= tan_v * h2
            else:
                r2 = x * x + y * y + z * z
                inside = x > 0 and abs(y) <= tan_h * x and abs(z) <= tan_v * x
            if not (inside and r2 <= rmax2 and r2 >= rmin2 and r2 <= reach2):
                continue
            if with_bins:
                # SensorModel.bins_finite on (sqrt(r2), atan2(y, x))
                fi = (math.sqrt(r2) - edges[0]) * edges[1]
                t = y / x
                if fi < 0 or fi >= nr or t < tan_edges[0] or t >= tan_edges[nb]:
                    b = nr * nb
                else:
                    lo, hi = 0, nb  # tan_edges[lo] <= t < tan_edges[hi]
                    while hi - lo > 1:
                        mid = (lo + hi) >> 1
                        if t >= tan_edges[mid]:
                            lo = mid
                        else:
                            hi = mid
                    b = np.int32(fi) * nb + lo
                if keep.size and not keep[b]:
                    continue
                bins[m] = b
            idx[m] = k * (zflat.shape[1]) + gcol[q]
            m += 1
    return idx[:m], bins[:m]
