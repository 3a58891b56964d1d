"""The two hot paths of an episode compiled with numba, each one pass without temporaries.

:func:`view_kernel` is the lattice field-of-view query (:meth:`LatticeView.query`). It computes
what :meth:`LatticeView.query_reference` computes with numpy, operation for operation and in the
same precisions (the float32 lattice, float64 level frame, float32 products of the pitch with
the float32 heights), so the voxels in view and their order are the same. The one step done
differently is the bearing bin: in view ``x > 0``, where ``atan2(y, x)`` rises with ``y / x``,
so the bin is found by comparing ``y / x`` with the tangents of the bin edges instead of
scaling an arctangent, except within 1e-12 of an edge's tangent, where the numpy query's own
formula decides (a voxel dead ahead of an axis-aligned UUV lies exactly on the 0 edge, and the
two roundings there differ). The two can then disagree only where the C library's and numpy's
arctangents round differently within about 1e-16 rad of an edge; ``tests/test_sensors.py``
compares them on random and axis-aligned poses of a sloping, cluttered survey floor, and rerun
cached episodes equal their records.

:func:`drawn_update` is model mode's draw and eq. (1) (:meth:`VoxelMap.add_drawn`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def view_kernel(
    xs,  # (nx,) float32 column x of the lattice (uniform, ``res`` apart)
    ys,  # (ny,) float32 row y
    zflat,  # (layers, ny * nx) float32 voxel z
    pose,  # (6,) float64: sensor origin x, y, z, cos yaw, sin yaw, reach
    consts,  # (14,) float64: see LatticeView._constants
    shape,  # (3,) int64: range bins, bearing bins, with_bins flag
    keep,  # (n_flat,) bool per flat bin, or (0,) for all
    tan_edges,  # (nb + 1,) float64 tan of the bearing edges
):
    ox, oy, oz, c, s, reach = pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]
    cb, sb, tan_h, z_lo, z_hi, res = consts[0], consts[1], consts[2], consts[3], consts[4], consts[5]
    sonar, tan_v, rmax2, rmin2 = consts[6] != 0.0, consts[7], consts[8], consts[9]
    edges = consts[10:14]  # first range edge, range scale, first bearing edge, bearing scale
    nr, nb, with_bins = shape[0], shape[1], shape[2] != 0
    nx = xs.size
    # LatticeView.window: the columns within reach in x and in y
    c0 = np.searchsorted(xs, ox - reach, side="left")
    c1 = np.searchsorted(xs, ox + reach, side="right")
    r0 = np.searchsorted(ys, oy - reach, side="left")
    r1 = np.searchsorted(ys, oy + reach, side="right")
    reach_sq = reach * reach
    reach2 = np.float64(np.float32(reach_sq))  # the numpy query compares with a float32 reach^2
    dz_lo, dz_hi = z_lo - oz, z_hi - oz
    dz_term = max(-sb * dz_lo, -sb * dz_hi)  # Sensor.column_cull's bound on -sin(pitch) dz
    oz32 = np.float32(oz)
    cb32, sb32 = np.float32(cb), np.float32(sb)
    # columns: level frame and the conservative 2-D cull (Sensor.level_frame, Sensor.column_cull)
    n_win = max(r1 - r0, 0) * max(c1 - c0, 0)
    gcol = np.empty(n_win, dtype=np.int64)
    fwd = np.empty(n_win)
    lat = np.empty(n_win)
    n = 0
    x0, inv_res = np.float64(xs[0]), 1.0 / res
    th = tan_h
    for r in range(r0, r1):
        dy = np.float64(ys[r]) - oy
        # The columns of this row that can pass the cull form one interval of dx (the disk and
        # three half-planes, each a * dx <= b): visit only those, and one more on each side, so
        # that rounding here never drops a column the exact test below would keep.
        # (a row of the window beyond the disk only by rounding keeps its middle column)
        rem = max(reach_sq - dy * dy, 0.0)
        lo, hi = -math.sqrt(rem), math.sqrt(rem)
        for a, b in (
            (-cb * c, cb * s * dy + dz_term),  # xs_max >= 0
            (-s - th * cb * c, th * (cb * s * dy + dz_term) - c * dy),  # lat <= tan_h xs_max
            (s - th * cb * c, th * (cb * s * dy + dz_term) + c * dy),  # -lat <= tan_h xs_max
        ):
            if a > 1e-12:
                hi = min(hi, b / a)
            elif a < -1e-12:
                lo = max(lo, b / a)
        if lo > hi + res:  # empty by more than a column (within one, its neighbours are tested)
            continue
        k_lo = max(c0, math.floor((ox + lo - x0) * inv_res) - 1)
        k_hi = min(c1, math.floor((ox + hi - x0) * inv_res) + 2)
        for col in range(k_lo, k_hi):
            dx = np.float64(xs[col]) - ox
            f = c * dx + s * dy
            lt = c * dy - s * dx
            xs_max = cb * f + dz_term
            if f * f + lt * lt <= reach_sq and abs(lt) <= tan_h * xs_max and xs_max > 0:
                gcol[n], fwd[n], lat[n] = r * nx + col, f, lt
                n += 1
    layers = zflat.shape[0]
    idx = np.empty(layers * n, dtype=np.int64)
    bins = np.empty(layers * n if with_bins else 0, dtype=np.int32)
    m = 0
    # "within rounding of an edge": far above the error of y / x and of the tangents (1e-16)
    tol = 1e-12 * (1.0 + max(abs(tan_edges[0]), abs(tan_edges[nb]))) if with_bins else 0.0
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
                # SensorModel.bins_finite on (sqrt(r2), atan2(y, x)); the bearing bin from y / x
                # against the edges' tangents, except within rounding of an edge (a voxel
                # dead ahead of an axis-aligned UUV sits on the 0 edge), where the numpy
                # query's own arithmetic decides
                fi = (math.sqrt(r2) - edges[0]) * edges[1]
                t = y / x
                jl = -1  # outside the table's bearings
                if tan_edges[0] <= t < tan_edges[nb]:
                    jl, jh = 0, nb  # tan_edges[jl] <= t < tan_edges[jh]
                    while jh - jl > 1:
                        mid = (jl + jh) >> 1
                        if t >= tan_edges[mid]:
                            jl = mid
                        else:
                            jh = mid
                    near = t - tan_edges[jl] <= tol or tan_edges[jl + 1] - t <= tol
                else:
                    near = tan_edges[0] - t <= tol or t - tan_edges[nb] <= tol
                if near:
                    fj = (math.atan2(y, x) - edges[2]) * edges[3]
                    jl = np.int64(fj) if 0 <= fj < nb else -1
                b = nr * nb if fi < 0 or fi >= nr or jl < 0 else np.int32(fi) * nb + jl
                if keep.size and not keep[b]:
                    continue
                bins[m] = b
            idx[m] = k * (zflat.shape[1]) + gcol[q]
            m += 1
    return idx[:m], bins[:m]


@njit(cache=True, nogil=True)
def drawn_update(logodds, idx, bins, u, occupied, p_detect, log_ratio, n_flat, lo, hi):
    """Model mode's measurement and eq. (1) in one pass: ``z = u < p_detect[bin + n_flat * m]``
    (``m``: the voxel is inside a true object), then ``logodds += log_ratio[bin + n_flat * z]``,
    clamped to ``[lo, hi]``. The arithmetic of the numpy steps it replaces (float32 draws and
    tables, float64 log-odds), so the same ``z`` and log-odds; returns ``z``."""
    z = np.empty(idx.size, dtype=np.bool_)
    for q in range(idx.size):
        i, b = idx[q], bins[q]
        zq = u[q] < p_detect[b + n_flat * occupied[i]]
        z[q] = zq
        cur = logodds[i] + np.float64(log_ratio[b + n_flat * zq])
        logodds[i] = min(max(cur, lo), hi)
    return z
