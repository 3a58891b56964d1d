"""The hot paths of an episode and of the planner's precompute, compiled with numba.

:func:`view_kernel` is the lattice field-of-view query (:meth:`LatticeView.query`). It computes
what :meth:`LatticeView.query_reference` computes with numpy, operation for operation and in the
same precisions (the float32 lattice, float64 level frame, float32 products of the pitch with
the float32 heights), so the voxels in view and their order are the same. It runs in three
steps: the columns that pass the 2-D cull (scalar, a few thousand); per layer, one straight
pass over those columns' voxels with no branch and no compaction, which the compiler
vectorises (the sensor-frame point, the field-of-view test, the range bin, and the bearing bin
as the number of bin edges with ``tan(edge) x <= y``, ``x > 0`` in view); then a
scalar pass that keeps the voxels in view, in order. The one step done differently from the
numpy query is that bearing bin, found by comparing with the tangents of the edges instead of
scaling an arctangent; within 1e-12 of an edge's tangent (and outside the table's bearings)
the numpy query's own formula decides in the scalar pass (a voxel dead ahead of an
axis-aligned UUV lies exactly on the 0 edge, and the two roundings there differ). The two can
then disagree only where the C library's and numpy's arctangents round differently within
about 1e-16 rad of an edge; ``tests/test_sensors.py`` compares them on random and
axis-aligned poses of a sloping, cluttered survey floor. A table of more than
:data:`MAX_BEARINGS` bearing bins takes the scalar formula for every voxel.

:func:`view_runs` is the same query giving the voxels in view as runs along x, the planner's
encoding of its candidates' fields of view (:meth:`LatticeView.query_runs`).

:func:`drawn_update` is model mode's draw and eq. (1) (:meth:`VoxelMap.add_drawn`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Bearing bins the vectorised pass resolves (the shipped tables have 8); more, and every voxel
#: takes the scalar arctangent. A fixed count lets the compiler unroll the edges' loop.
MAX_BEARINGS = 8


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
    """Map-storage indices of the voxels in view, in the reference's order, and their flat bins
    (empty without tables)."""
    gcol, fwd, lat, zc, geo, tabs, flag, guess = _prepare(xs, ys, zflat, pose, consts, shape, tan_edges)
    n, layers, with_bins = gcol.size, zflat.shape[0], shape[2] != 0
    idx = np.empty(layers * n, dtype=np.int64)
    bins = np.empty(layers * n if with_bins else 0, dtype=np.int32)
    m = 0
    for k in range(layers):
        _layer(zc[k], fwd, lat, geo, tabs, consts[6] != 0.0, with_bins, flag, guess)
        for q in range(n):
            if flag[q] == 0:
                continue
            if with_bins:
                b = guess[q] if flag[q] == 1 else _exact_bin(zc[k, q], fwd[q], lat[q], geo, tabs)
                if keep.size and not keep[b]:
                    continue
                bins[m] = b
            idx[m] = k * zflat.shape[1] + gcol[q]
            m += 1
    return idx[:m], bins[:m]


@njit(cache=True, nogil=True)
def view_runs(xs, ys, zflat, pose, consts, shape, keep, tan_edges):
    """The voxels :func:`view_kernel` returns, as runs ``[start, end)`` along x in prefix-sum
    indices (rows of ``nx + 1``), the encoding of the planner's fields of view: the same voxels,
    without the indices or the bins of each."""
    gcol, fwd, lat, zc, geo, tabs, flag, guess = _prepare(xs, ys, zflat, pose, consts, shape, tan_edges)
    n, layers, with_bins = gcol.size, zflat.shape[0], shape[2] != 0
    nx = xs.size
    ny = zflat.shape[1] // nx
    pcol = gcol + gcol // nx  # prefix-sum index of each column in its layer (rows of nx + 1)
    start = np.empty(layers * n, dtype=np.int64)
    end = np.empty(layers * n, dtype=np.int64)
    m = 0
    last = -2
    for k in range(layers):
        _layer(zc[k], fwd, lat, geo, tabs, consts[6] != 0.0, with_bins, flag, guess)
        base = k * ny * (nx + 1)
        for q in range(n):
            if flag[q] == 0:
                continue
            if with_bins and keep.size:
                b = guess[q] if flag[q] == 1 else _exact_bin(zc[k, q], fwd[q], lat[q], geo, tabs)
                if not keep[b]:
                    continue
            p = base + pcol[q]  # the next voxel of a row is p + 1; a row's end never meets the next row
            if p == last + 1:
                end[m - 1] = p + 1
            else:
                start[m], end[m] = p, p + 1
                m += 1
            last = p
    return start[:m], end[:m]


@njit(cache=True, nogil=True)
def _prepare(xs, ys, zflat, pose, consts, shape, tan_edges):
    """The columns that pass the cull, their voxel heights, and the constants of the voxel pass:
    ``geo`` (the frame and the field of view) and ``tabs`` (the table's bins)."""
    ox, oy, oz, c, s, reach = pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]
    cb, sb, tan_h, z_lo, z_hi, res = consts[0], consts[1], consts[2], consts[3], consts[4], consts[5]
    tan_v, rmax2, rmin2 = consts[7], consts[8], consts[9]
    nr, nb, with_bins = shape[0], shape[1], shape[2] != 0
    reach2 = np.float64(np.float32(reach * reach))  # the numpy query compares with a float32 reach^2
    dz_term = max(-sb * (z_lo - oz), -sb * (z_hi - oz))  # Sensor.column_cull's bound on -sin(pitch) dz
    gcol, fwd, lat = _columns(xs, ys, ox, oy, c, s, reach, cb, tan_h, dz_term, res)
    n, layers = gcol.size, zflat.shape[0]
    zc = np.empty((layers, n), dtype=np.float32)  # the columns' voxel heights, contiguous
    for k in range(layers):
        for q in range(n):
            zc[k, q] = zflat[k, gcol[q]]
    # "within rounding of an edge": far above the error of y / x and of the tangents (1e-16)
    tol = 1e-12 * (1.0 + max(abs(tan_edges[0]), abs(tan_edges[nb]))) if with_bins else 0.0
    tep = np.full(MAX_BEARINGS + 1, np.inf)  # the edges' tangents, padded with edges none passes
    tep[: min(nb, MAX_BEARINGS) + 1] = tan_edges[: MAX_BEARINGS + 1]
    geo = (np.float32(oz), cb, sb, np.float32(cb), np.float32(sb), tan_h, tan_v, rmax2, rmin2, reach2)
    tabs = (consts[10], consts[11], consts[12], consts[13], nr, nb, tep, tan_edges[nb], tol)
    flag = np.empty(n, dtype=np.uint8)  # per column of a layer: 0 out of view, 1 in view, 2 in view, bin by atan2
    guess = np.empty(n, dtype=np.int32)  # the bin, where the flag is 1
    return gcol, fwd, lat, zc, geo, tabs, flag, guess


@njit(cache=True, nogil=True)
def _layer(zc, fwd, lat, geo, tabs, sonar, with_bins, flag, guess):
    """The vectorised pass over one layer's voxels of the culled columns."""
    if not with_bins:
        if sonar:
            _pass_sonar(zc, fwd, lat, geo, flag)
        else:
            _pass_camera(zc, fwd, lat, geo, flag)
        return
    if sonar:
        _pass_sonar_bins(zc, fwd, lat, geo, tabs, guess, flag)
    else:
        _pass_camera_bins(zc, fwd, lat, geo, tabs, guess, flag)
    if tabs[5] > MAX_BEARINGS:  # the pass resolves MAX_BEARINGS bins: the arctangent for all
        for q in range(flag.size):
            flag[q] *= 2


@njit(cache=True, nogil=True)
def _exact_bin(zq, f, lt, geo, tabs):
    """SensorModel.bins_finite on (sqrt(r2), atan2(y, x)), with numpy's arithmetic."""
    oz32, cb, sb, cb32, sb32 = geo[0], geo[1], geo[2], geo[3], geo[4]
    r0, rscale, b0, bscale, nr, nb = tabs[0], tabs[1], tabs[2], tabs[3], tabs[4], tabs[5]
    x, y, z = _point(zq, f, lt, oz32, cb, sb, cb32, sb32)
    fi = (math.sqrt(x * x + y * y + z * z) - r0) * rscale
    fj = (math.atan2(y, x) - b0) * bscale
    jl = np.int64(fj) if 0 <= fj < nb else -1
    return np.int32(nr * nb) if fi < 0 or fi >= nr or jl < 0 else np.int32(np.int32(fi) * nb + jl)


@njit(cache=True, nogil=True)
def _columns(xs, ys, ox, oy, c, s, reach, cb, tan_h, dz_term, res):
    """LatticeView.window, Sensor.level_frame and the conservative Sensor.column_cull: the
    columns that can hold a voxel in view, with their level-frame forward and lateral offsets."""
    nx = xs.size
    c0 = np.searchsorted(xs, ox - reach, side="left")
    c1 = np.searchsorted(xs, ox + reach, side="right")
    r0 = np.searchsorted(ys, oy - reach, side="left")
    r1 = np.searchsorted(ys, oy + reach, side="right")
    reach_sq = reach * reach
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
    return gcol[:n], fwd[:n], lat[:n]


@njit(cache=True, inline="always")
def _point(zq, f, lt, oz32, cb, sb, cb32, sb32):
    """Sensor.pitch_frame: float32 products of the pitch with the float32 height offset."""
    dz = zq - oz32
    return cb * f - np.float64(sb32 * dz), lt, sb * f + np.float64(cb32 * dz)


@njit(cache=True, inline="always")
def _in_sonar(x, y, z, tan_h, tan_v, rmax2, rmin2, reach2):
    """Sonar.fov_local and the reach; also r^2."""
    h2 = x * x + y * y
    r2 = h2 + z * z
    return (x > 0) & (abs(y) <= tan_h * x) & (z * z <= tan_v * h2) & (r2 <= rmax2) & (r2 >= rmin2) & (r2 <= reach2), r2


@njit(cache=True, inline="always")
def _in_camera(x, y, z, tan_h, tan_v, rmax2, rmin2, reach2):
    """Camera.fov_local and the reach; also r^2."""
    r2 = x * x + y * y + z * z
    return (x > 0) & (abs(y) <= tan_h * x) & (abs(z) <= tan_v * x) & (r2 <= rmax2) & (r2 >= rmin2) & (r2 <= reach2), r2


@njit(cache=True, inline="always")
def _bin(x, y, r2, tabs):
    """The flat table bin of a point in view, and whether the scalar formula must decide it
    (within rounding of a bearing edge, or outside the table's bearings)."""
    r0, rscale, nr, nb, tep, t_hi, tol = tabs[0], tabs[1], tabs[4], tabs[5], tabs[6], tabs[7], tabs[8]
    fi = (math.sqrt(r2) - r0) * rscale
    tx = tol * x
    near = (y < tep[0] * x) | (y >= t_hi * x)
    j = np.int32(0)
    for e in range(MAX_BEARINGS + 1):
        te = tep[e]
        j += np.int32((e >= 1) & (y >= te * x))  # padded edges (inf) are never passed
        near |= abs(y - te * x) <= tx
    b = np.int32(fi) * nb + j if (fi >= 0) & (fi < nr) else np.int32(nr * nb)
    return b, near


# Four passes, one per field of view with and without bins, each a straight loop the compiler
# vectorises; one pass with the sensor as a flag inside the loop measured half as fast.


@njit(cache=True, nogil=True)
def _pass_sonar(zc, fwd, lat, geo, flag):
    oz32, cb, sb, cb32, sb32, tan_h, tan_v, rmax2, rmin2, reach2 = geo
    for q in range(zc.size):
        x, y, z = _point(zc[q], fwd[q], lat[q], oz32, cb, sb, cb32, sb32)
        inside, _ = _in_sonar(x, y, z, tan_h, tan_v, rmax2, rmin2, reach2)
        flag[q] = np.uint8(inside)


@njit(cache=True, nogil=True)
def _pass_camera(zc, fwd, lat, geo, flag):
    oz32, cb, sb, cb32, sb32, tan_h, tan_v, rmax2, rmin2, reach2 = geo
    for q in range(zc.size):
        x, y, z = _point(zc[q], fwd[q], lat[q], oz32, cb, sb, cb32, sb32)
        inside, _ = _in_camera(x, y, z, tan_h, tan_v, rmax2, rmin2, reach2)
        flag[q] = np.uint8(inside)


@njit(cache=True, nogil=True)
def _pass_sonar_bins(zc, fwd, lat, geo, tabs, guess, flag):
    oz32, cb, sb, cb32, sb32, tan_h, tan_v, rmax2, rmin2, reach2 = geo
    for q in range(zc.size):
        x, y, z = _point(zc[q], fwd[q], lat[q], oz32, cb, sb, cb32, sb32)
        inside, r2 = _in_sonar(x, y, z, tan_h, tan_v, rmax2, rmin2, reach2)
        b, near = _bin(x, y, r2, tabs)
        guess[q] = b
        flag[q] = np.uint8(inside) * (np.uint8(1) + np.uint8(near))


@njit(cache=True, nogil=True)
def _pass_camera_bins(zc, fwd, lat, geo, tabs, guess, flag):
    oz32, cb, sb, cb32, sb32, tan_h, tan_v, rmax2, rmin2, reach2 = geo
    for q in range(zc.size):
        x, y, z = _point(zc[q], fwd[q], lat[q], oz32, cb, sb, cb32, sb32)
        inside, r2 = _in_camera(x, y, z, tan_h, tan_v, rmax2, rmin2, reach2)
        b, near = _bin(x, y, r2, tabs)
        guess[q] = b
        flag[q] = np.uint8(inside) * (np.uint8(1) + np.uint8(near))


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
