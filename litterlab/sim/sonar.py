"""Forward-looking sonar images by ray casting, with ground-truth instance masks.

Each of the sonar's beams (across the 120 deg fan) is sampled by a few hundred rays across the
60 deg vertical aperture (see ``_ray_dirs``); the first hit of every ray returns an echo, weighted
so that the sum over the rays returning into a (range bin, beam) cell estimates the echo
integrated over the beam's elevation. The echo follows the sonar equation and the echo chain of
:mod:`.acoustics` (spreading, absorption, per-material backscatter, side lobes, K-distributed
reverberation, receiver noise, the partial TVG and a dB display window). Because only the first
hit per ray returns, the seafloor behind an object receives no rays: acoustic shadows fall out.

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
from ..world import worlds
from ..world.scene import Scene
from ..world.sensors import Pose, Sonar
from ..world.worlds import DEFAULT_WORLD, World
from .acoustics import MATERIALS, SonarPhysics, physics_for
from .raycast import raycast_scene

N_UNIFORM = 40  # rays per beam stratified over the vertical aperture (plus one per range bin)


@dataclass
class SonarFrame:
    """One FLS frame in polar form: ``image`` (range bins x beams) uint8, near range first, port
    beam first; ``instance``/``label`` in the same shape; ``ranges`` (m) and ``bearings`` (rad,
    + port) of the bin centres; ``echo`` the echo intensity at the receiver before noise and
    gain (uPa^2); the pose."""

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
    physics: SonarPhysics | None = None,
    world: str | World = DEFAULT_WORLD,
) -> SonarFrame:
    """Render a forward-looking sonar frame from UUV pose ``pose``.

    Parameters
    ----------
    scene, pose
        The scene and the UUV's pose, a :class:`Pose` or ``(x, y, z[, yaw])`` (the sonar sits at
        its mount on the UUV).
    seed : int
        Seeds the ray jitter, speckle and noise: same seed, same frame.
    sonar : Sonar, optional
        Geometry and bins; default ``Sonar.paper()`` (200 range bins x 96 beams).
    physics : SonarPhysics, optional
        The sonar equation and echo chain (:mod:`.acoustics`); default the world's
        (:func:`~.acoustics.physics_for`: :data:`~.acoustics.DEFAULT_PHYSICS` with the world's
        litter materials).
    world : str or World
        The world (:mod:`litterlab.world.worlds`): its clutter or none, its litter materials.
    """
    son = sonar or Sonar.paper()
    wld = worlds.get(world)
    scene, pose = wld.scene(scene), Pose.of(pose)
    physics = physics_for(wld) if physics is None else physics
    seed = v.positive_int("seed", seed, 0, 2**63 - 1)
    rng = np.random.default_rng(seed)
    w = raycast_scene(scene)
    origin, rot = son.mount(pose)
    height = max(0.5, float(origin[2] - scene.height(origin[0], origin[1])))
    local, beam, weight = _ray_dirs(son, height, rng)
    dirs = (local @ rot.T).astype(np.float32)
    t, obj, normals, rock = w.cast(origin.astype(np.float32), dirs)
    ok = np.isfinite(t) & (t >= son.min_range) & (t < son.max_range)
    t, obj, beam, normals, dirs, weight, rock = t[ok], obj[ok], beam[ok], normals[ok], dirs[ok], weight[ok], rock[ok]
    cos_i = np.abs((normals * dirs).sum(axis=-1))
    # float32 ranges just under max_range can round up to the last edge: rbin keeps them in the last bin
    rbin = np.minimum(((t - son.min_range) / son.range_res).astype(np.int64), son.n_ranges - 1)
    cell = rbin * son.n_beams + beam
    shape = (son.n_ranges, son.n_beams)
    return _physics_frame(physics, w, scene, son, pose, t, obj, rock, cos_i, weight, cell, shape, rng)


def _physics_frame(physics, w, scene, son, pose, t, obj, rock, cos_i, weight, cell, shape, rng) -> SonarFrame:
    """The echo chain of :mod:`.acoustics`: echo level (dB re 1 uPa^2) per cell with
    reverberation, receiver noise, the partial TVG and the dB display window."""
    rel = _physics_energy(physics, scene, son, t, obj, rock, cos_i, weight, cell, shape, rng)
    echo = 10.0 ** (physics.source_level_db / 10.0) * rel
    noise = 10.0 ** (physics.noise_db(son.range_res, son.bearing_res, son.vfov) / 10.0)
    received = echo + rng.exponential(noise, shape)
    level = 10.0 * np.log10(received) + physics.tvg_db(son.ranges)[:, None]
    return _pack(w, son, pose, physics.display(level), echo, cell, obj, rock, shape)


def _physics_energy(physics, scene, son, t, obj, rock, cos_i, weight, cell, shape, rng) -> np.ndarray:
    """Per cell, the echo intensity relative to the source level, ``I / SL``, with the beam
    pattern and reverberation (:mod:`.acoustics`)."""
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
    # the ray's weight integrates over elevation; the beam's width in bearing makes it a solid angle
    echo = weight * son.bearing_res * sigma * physics.transmission(t.astype(float))
    n = shape[0] * shape[1]
    energy = physics.smear(np.bincount(cell, weights=echo, minlength=n).reshape(shape))
    # reverberation: the K shape of the material returning most into each cell (sand where none)
    nus = np.array([MATERIALS[nm].nu for nm in names])
    counts = np.bincount(code * n + cell, minlength=len(names) * n).reshape(len(names), n)
    most, top = argmax_rows(counts)
    nu = np.where(top > 0, nus[most], MATERIALS[physics.floor].nu).reshape(shape)
    return energy * physics.reverberation(nu, rng)


def _pack(w, son, pose, image, energy, cell, obj, rock, shape) -> SonarFrame:
    instance = _instance_mask(cell, obj, shape)
    label = w.label_of_object[np.where(instance >= 0, instance, -1)].astype(np.uint8)
    return SonarFrame(
        image=image,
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


def echo_vs_range(
    ranges, klass: str = "cube", size: float = 0.5, seeds: int = 3, world: str | World = DEFAULT_WORLD
) -> dict[str, np.ndarray]:
    """A ``size`` m litter object of ``klass`` straight ahead of the sonar at each horizontal
    distance of ``ranges`` (m), on a flat sand floor 3 m below: per distance, the mean over
    ``seeds`` frames of its brightest cell's echo level (``level_db``, dB re 1 uPa^2, before the
    gain), the receiver's noise in a cell (``noise_db``), their difference (``snr_db``), the
    displayed level after the TVG (``shown_db``) and the 8-bit grey it is drawn at (``grey``).
    What notebook 02 plots; the echo chain is :mod:`.acoustics`'."""
    son = Sonar.paper()
    wld = worlds.get(world)
    physics = physics_for(wld)
    noise = physics.noise_db(son.range_res, son.bearing_res, son.vfov)
    out: dict[str, list] = {"level_db": [], "shown_db": [], "grey": []}
    for d in np.asarray(ranges, dtype=float):
        scene = Scene.from_dict(
            {
                "bounds": [[-5.0, d + 10.0], [-10.0, 10.0]],
                "depth": -18.0,
                "seafloor": {"z": -21.0, "relief": 0.0, "seed": 1},
                "objects": [{"class": klass, "center": [float(d), 0.0], "size": size}],
            }
        )
        lv, shown, grey = [], [], []
        for seed in range(seeds):
            f = render_sonar(scene, Pose(0.0, 0.0, -18.0, 0.0), seed=seed, world=wld)
            on = f.instance >= 0
            k = np.argmax(np.where(on, f.echo, -np.inf))
            row = np.unravel_index(k, on.shape)[0]
            lv.append(10 * math.log10(float(f.echo.flat[k])))
            shown.append(lv[-1] + float(physics.tvg_db(f.ranges[row])))
            grey.append(int(f.image[on].max()))
        out["level_db"].append(np.mean(lv))
        out["shown_db"].append(np.mean(shown))
        out["grey"].append(np.mean(grey))
    res = {k: np.asarray(x) for k, x in out.items()}
    res["noise_db"] = np.full(len(res["level_db"]), noise)
    res["snr_db"] = res["level_db"] - noise
    return res
