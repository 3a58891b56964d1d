"""Forward-looking sonar images by ray casting, with ground-truth instance masks.

By default the echoes follow the sonar equation (:mod:`.acoustics`, ``physics=DEFAULT_PHYSICS``).
The simpler model below (``physics=None``) came first and is kept for comparison:

Each of the sonar's beams (across the 120 deg fan) is sampled by a few hundred rays across the
60 deg vertical aperture (see ``_ray_dirs``); the first hit of every ray returns an echo

    e = reflectivity * (cos^2(incidence) + roughness) * exp(-2 alpha r)

(MARUS's cos^2 incidence term, a small diffuse term for rough sand, two-way absorption),
weighted so that the sum over the rays returning into a (range bin, beam) cell estimates the
echo integrated over the beam's elevation. A time-varied gain ``(r / r0)^2`` then evens out the
seafloor's fall-off with range, as real FLS apply. Because only the first hit per ray returns,
the seafloor behind an object receives no rays: acoustic shadows fall out. Then multiplicative
speckle (gamma-distributed intensity), an additive noise floor, gain and log compression to 8
bits, as real FLS images look.

Instance masks come from the hit ids: a cell belongs to object ``j`` if rays that hit ``j``
return into it; small gaps between sampled rays are closed per object (the paper used the
convex hull of each object's hit points instead).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .._util import validate as v
from .._util.arrays import argmax_rows
from ..world.scene import Scene
from ..world.sensors import Pose, Sonar
from .acoustics import DEFAULT_PHYSICS, DISPLAY_SCALE, MATERIALS, SonarPhysics
from .world import world

N_UNIFORM = 40  # rays per beam stratified over the vertical aperture (plus one per range bin)
ALPHA = 0.02  # absorption (1/m), a few hundred kHz
R0 = 5.0
REFLECTIVITY_FLOOR = 0.25
REFLECTIVITY_OBJECT = 1.0
#: Natural clutter by material: rock echoes between sand and litter; shell and gravel patches
#: more strongly than sand (rougher, harder).
REFLECTIVITY_CLUTTER = {"rock": 0.6, "shell": 0.45}
ROUGHNESS = 0.08  # diffuse backscatter of a rough seabed, beside the cos^2 specular-like term
TVG_POWER = 2.0
SPECKLE_SHAPE = 1.6  # gamma shape of the intensity speckle (1 = fully developed Rayleigh)
NOISE_FLOOR = 1.5e-4
GAIN = 2000.0


@dataclass
class SonarFrame:
    """One FLS frame in polar form: ``image`` (range bins x beams) uint8, near range first, port
    beam first; ``instance``/``label`` in the same shape; ``ranges`` (m) and ``bearings`` (rad,
    + port) of the bin centres; ``echo`` the linear intensity before noise; the pose."""

    image: np.ndarray
    instance: np.ndarray
    label: np.ndarray
    ranges: np.ndarray
    bearings: np.ndarray
    echo: np.ndarray
    pose: Pose
    #: range bins x beams int: the clutter item returning most into each cell (-1 elsewhere), for
    #: analysis only; clutter is never an instance of ``instance``.
    clutter: np.ndarray | None = None


def _ray_dirs(son: Sonar, height: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sensor-frame unit ray directions, their beam index and their weight.

    Per beam, ``N_UNIFORM`` rays are stratified uniformly over the elevation aperture and one ray
    per range bin is stratified uniformly in seafloor range (for a flat floor ``height`` below the
    sonar), so that far range bins, which a thin sliver of elevation covers, are sampled as well
    as near ones. Each ray's weight ``1 / (N q(elevation))`` makes the per-cell sum an unbiased
    estimate of the echo integrated over elevation. Strata and azimuths within the beam are
    jittered per frame.
    """
    nb, nu = son.n_beams, N_UNIFORM
    lo, hi = -son.vfov / 2, son.vfov / 2
    el_u = lo + (hi - lo) * (np.arange(nu) + rng.uniform(0, 1, (nb, nu))) / nu
    # floor-range strata: world elevation psi = el - pitch satisfies sin(-psi) = height / r
    r_a = max(son.min_range, height / math.sin(min(math.pi / 2, son.pitch - lo)))
    top = son.pitch - hi  # shallowest downward angle in the aperture
    r_b = son.max_range if top <= 0 else min(son.max_range, height / max(math.sin(top), 1e-6))
    nr = son.n_ranges if r_b > r_a else 0
    r = r_a + (r_b - r_a) * (np.arange(nr) + rng.uniform(0, 1, (nb, nr))) / max(nr, 1)
    el_r = son.pitch - np.arcsin(np.clip(height / r, -1, 1))
    el = np.concatenate([el_u, el_r], axis=-1)
    n = nu + nr
    q = np.full(el.shape, (nu / n) / (hi - lo))
    if nr:
        psi = el - son.pitch
        rr = height / np.maximum(np.sin(-psi), 1e-9)
        in_band = (psi < 0) & (rr >= r_a) & (rr <= r_b)
        q = q + (nr / n) * np.where(in_band, rr * rr * np.cos(psi) / height / (r_b - r_a), 0.0)
    weight = 1.0 / (n * q)
    az = son.bearings[:, None] + son.bearing_res * (rng.uniform(0, 1, el.shape) - 0.5)
    cos_el = np.cos(el)
    d = np.stack([cos_el * np.cos(az), cos_el * np.sin(az), np.sin(el)], axis=-1)
    beam = np.broadcast_to(np.arange(nb)[:, None], el.shape)
    return d.reshape(-1, 3), beam.reshape(-1), weight.reshape(-1)


def render_sonar(
    scene: Scene,
    pose: Pose,
    seed: int = 0,
    sonar: Sonar | None = None,
    gain: float = GAIN,
    physics: SonarPhysics | None = DEFAULT_PHYSICS,
) -> SonarFrame:
    """Render a forward-looking sonar frame from UUV pose ``pose``.

    Parameters
    ----------
    scene, pose
        The world and the UUV's pose (the sonar sits at its mount on the UUV).
    seed : int
        Seeds the ray jitter, speckle and noise: same seed, same frame.
    sonar : Sonar, optional
        Geometry and bins; default ``Sonar.paper()`` (200 range bins x 96 beams).
    gain : float
        Display gain before log compression.
    physics : SonarPhysics or None
        Echoes from the sonar equation (:mod:`.acoustics`: spreading, absorption at the sonar's
        frequency, per-material backscatter, beam-pattern side lobes, K-distributed reverberation,
        TVG). The default, :data:`~.acoustics.DEFAULT_PHYSICS` (900 kHz), is what the shipped
        detectors and tables were made with. ``None``: the simpler echo model of the module
        docstring (0.02 /m absorption, gamma speckle), kept for comparison.
    """
    son = sonar or Sonar.paper()
    seed = v.positive_int("seed", seed, 0, 2**63 - 1)
    gain = v.finite("gain", gain, 0.0, 1e6, lo_open=True)
    rng = np.random.default_rng(seed)
    w = world(scene)
    origin, rot = son.mount(pose)
    height = max(0.5, float(origin[2] - scene.height(origin[0], origin[1])))
    local, beam, weight = _ray_dirs(son, height, rng)
    dirs = (local @ rot.T).astype(np.float32)
    t, obj, normals, rock = w.cast(origin.astype(np.float32), dirs)
    ok = np.isfinite(t) & (t >= son.min_range) & (t < son.max_range)
    t, obj, beam, normals, dirs, weight, rock = t[ok], obj[ok], beam[ok], normals[ok], dirs[ok], weight[ok], rock[ok]
    cos_i = np.abs((normals * dirs).sum(axis=-1))
    rbin = np.minimum(((t - son.min_range) / son.range_res).astype(np.int64), son.n_ranges - 1)
    cell = rbin * son.n_beams + beam
    shape = (son.n_ranges, son.n_beams)
    if physics is not None:
        reverb = _physics_energy(physics, scene, son, t, obj, rock, cos_i, weight, cell, shape, rng)
        return _frame(w, son, pose, gain, reverb + rng.exponential(NOISE_FLOOR, shape), reverb, cell, obj, rock, shape)
    refl = np.where(obj >= 0, REFLECTIVITY_OBJECT, REFLECTIVITY_FLOOR)
    if scene.clutter:
        per_item = np.array([REFLECTIVITY_CLUTTER[c.material] for c in scene.clutter])
        refl = np.where(rock >= 0, per_item[np.maximum(rock, 0)], refl)
    echo = refl * (cos_i**2 + ROUGHNESS) * np.exp(-2 * ALPHA * t) * weight
    # float32 ranges just under max_range can round up to the last edge: rbin keeps them in the last bin
    energy: np.ndarray = np.bincount(cell, weights=echo, minlength=shape[0] * shape[1]).reshape(shape)
    energy *= (son.ranges[:, None] / R0) ** TVG_POWER  # time-varied gain
    speckle = rng.gamma(SPECKLE_SHAPE, 1.0 / SPECKLE_SHAPE, shape)
    noisy = energy * speckle + rng.exponential(NOISE_FLOOR, shape)
    return _frame(w, son, pose, gain, noisy, energy, cell, obj, rock, shape)


def _physics_energy(physics, scene, son, t, obj, rock, cos_i, weight, cell, shape, rng) -> np.ndarray:
    """Per cell, the sonar equation's TVG-corrected energy with reverberation (:mod:`.acoustics`),
    scaled for display by :data:`~.acoustics.DISPLAY_SCALE`."""
    names = [physics.floor, *sorted(set(physics.litter.values()) | {c.material for c in scene.clutter})]
    code = np.zeros(t.size, dtype=np.int64)  # material of each ray: index into names (0: floor)
    if scene.objects:
        per_obj = np.array([names.index(physics.litter[o.cls]) for o in scene.objects])
        code = np.where(obj >= 0, per_obj[np.maximum(obj, 0)], code)
    if scene.clutter:
        per_item = np.array([names.index(c.material) for c in scene.clutter])
        code = np.where(rock >= 0, per_item[np.maximum(rock, 0)], code)
    sigma = np.zeros(t.size)
    for k, name in enumerate(names):
        sel = code == k
        sigma[sel] = physics.backscatter(name, cos_i[sel])
    echo = weight * sigma * physics.transmission(t.astype(float))
    n = shape[0] * shape[1]
    energy = np.bincount(cell, weights=echo, minlength=n).reshape(shape)
    energy = physics.smear(energy) * physics.tvg(son.ranges)[:, None] * DISPLAY_SCALE
    # reverberation: the K shape of the material returning most into each cell (sand where none)
    nus = np.array([MATERIALS[nm].nu for nm in names])
    counts = np.bincount(code * n + cell, minlength=len(names) * n).reshape(len(names), n)
    most, top = argmax_rows(counts)
    nu = np.where(top > 0, nus[most], MATERIALS[physics.floor].nu).reshape(shape)
    return energy * physics.reverberation(nu, rng)


def _frame(w, son, pose, gain, noisy, energy, cell, obj, rock, shape) -> SonarFrame:
    img = np.log1p(gain * noisy) / math.log1p(gain * 0.1)
    instance = _instance_mask(cell, obj, shape)
    label = w.label_of_object[np.where(instance >= 0, instance, -1)].astype(np.uint8)
    return SonarFrame(
        image=(np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8),
        instance=instance,
        label=label,
        ranges=son.ranges,
        bearings=son.bearings,
        echo=energy.astype(np.float32),
        pose=pose,
        clutter=_majority(cell, rock, shape),
    )


def _majority(cell: np.ndarray, owner: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Per cell, the owner (object or clutter index) with the most hits returning there; -1 where
    no ray of any owner returns."""
    on = owner >= 0
    if not on.any():
        return np.full(shape, -1, dtype=np.int32)
    ids = np.unique(owner[on])
    n = shape[0] * shape[1]
    counts = np.bincount(np.searchsorted(ids, owner[on]) * n + cell[on], minlength=ids.size * n).reshape(ids.size, n)
    best, top = argmax_rows(counts)
    return np.where(top > 0, ids[best], -1).reshape(shape).astype(np.int32)


def _instance_mask(cell: np.ndarray, obj: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Per cell, the object with the most hits returning there; gaps closed per object."""
    inst = np.full(shape, -1, dtype=np.int32)
    flat = _majority(cell, obj, shape)
    for j in np.unique(flat[flat >= 0]):
        m = flat == j
        rows, cols = np.nonzero(m)
        r0, r1, c0, c1 = rows.min(), rows.max() + 1, cols.min(), cols.max() + 1
        closed = ndimage.binary_closing(np.pad(m[r0:r1, c0:c1], 1), structure=np.ones((3, 3)))[1:-1, 1:-1]
        region = inst[r0:r1, c0:c1]
        region[closed & (region < 0)] = j
    return inst


def fan_image(
    frame: SonarFrame, sonar: Sonar | None = None, width: int = 480, values: np.ndarray | None = None
) -> tuple[np.ndarray, tuple[float, float, float, float]]:
    """The frame (or ``values`` of its shape, e.g. ``frame.instance``) as a Cartesian fan; see
    :meth:`Sonar.to_fan`."""
    return (sonar or Sonar.paper()).to_fan(frame.image if values is None else values, width)
