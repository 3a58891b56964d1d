"""Underwater camera images by ray casting, with ground-truth instance masks.

Image formation follows the revised underwater model of Akkaynak & Treibitz (CVPR 2018):

    I_c = J_c * E_c * exp(-beta_D,c * d) + B_inf,c * (1 - exp(-beta_B,c * d))

with ``J`` the surface albedo (a procedural sand texture on the seafloor, a per-object colour
on the litter, mottled stone on rocks), ``d`` the ray length and ``E`` the irradiance, in water
of beam attenuation ``c`` (``beam_attenuation``, 1/m at 532 nm; by default the world's:
clear ocean 0.13 in the paper's world, coastal 0.35 on the seabed):

    E_c = DAYLIGHT_c * (1 + n_z) / 2 + LAMP * cos(i) / d^2 * exp(-beta_D,c * d)
    beta_D = WATER_D + c_p,   beta_B = WATER_B + 0.85 c_p,   c_p = c - WATER_D,green

downwelling daylight at the floor (an isotropic sky over the upper hemisphere lights a face of
normal ``n`` by ``(1 + n_z) / 2``; its hue is the veil's, red long absorbed above 18 m) plus the
lamp, in seawater whose particles add a spectrally flat ``c_p``; ``turbidity`` multiplies ``c``.
Daylight carries the image and an object's contrast against the sand falls about as
``exp(-c d)`` (Duntley's law). In coastal water a red 0.5 m cube keeps 12 grey levels from the
sand at 3.7 m slant range, 6 at 5.7 m and 2 at 8 m; at a turbid harbour's 0.58 /m it is lost by
about 5 m.

Rays that miss everything see pure veiling light ``B_inf``. Shot and read noise follow, then a
gamma curve and 8-bit quantisation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._util import validate as v
from ..world import worlds
from ..world.scene import N_COLOURS, Scene
from ..world.sensors import Camera, Pose
from ..world.worlds import DEFAULT_WORLD, World
from .raycast import raycast_scene

#: Per-channel (R, G, B) attenuation and backscatter (1/m) of particle-free seawater in the
#: beam-attenuation model, and of the earlier clear water at turbidity 1: red hardest (pure
#: water absorbs about 0.34 /m at 650 nm and 0.06 at 550 nm, Pope & Fry 1997; the blue value and
#: the backscatter are ours).
WATER_D = np.array([0.35, 0.07, 0.10], dtype=np.float32)
WATER_B = np.array([0.25, 0.06, 0.08], dtype=np.float32)
#: Backscatter of the particles per unit of their beam attenuation (ours; the clear-water ratio).
PARTICLE_BACKSCATTER = 0.85
B_INF = np.array([0.03, 0.15, 0.20], dtype=np.float32)
LAMP = 12.0  # lamp strength: irradiance at 1 m, head-on
#: Downwelling daylight on a level floor at 18-21 m, in the veil's hue: it puts the sand's mean
#: linear brightness at the veil's (0.15 in green), where a camera's auto exposure keeps the
#: frame's mean; a face tilted by ``n_z`` gets ``(1 + n_z) / 2`` of it.
DAYLIGHT = B_INF * (0.15 / 0.55 / float(B_INF[1]))
SAND = np.array([0.62, 0.55, 0.40], dtype=np.float32)
#: Natural clutter by material: grey-brown rock, pale shell and gravel; both mottled by texture,
#: so that up close a rock reads as stone, not as a plastic crate's flat colour.
CLUTTER_ALBEDO = {"rock": np.array([0.36, 0.34, 0.30], np.float32), "shell": np.array([0.78, 0.74, 0.66], np.float32)}
#: Litter colours: plastic crates and buoys, :data:`~litterlab.world.scene.N_COLOURS` per class,
#: picked per object by its ``colour`` or else from its index (:func:`object_albedo`).
CUBE_COLOURS = np.array([[0.85, 0.20, 0.15], [0.15, 0.35, 0.80], [0.90, 0.80, 0.20], [0.20, 0.65, 0.30]], np.float32)
SPHERE_COLOURS = np.array([[0.95, 0.55, 0.10], [0.92, 0.92, 0.88], [0.85, 0.25, 0.55], [0.30, 0.75, 0.80]], np.float32)
assert len(CUBE_COLOURS) == len(SPHERE_COLOURS) == N_COLOURS
READ_NOISE, SHOT_NOISE = 0.012, 0.02


@dataclass
class CameraFrame:
    """One camera frame: ``image`` (H, W, 3) uint8, ``instance`` (H, W) int (-1 background, else
    the object's index in ``scene.objects``), ``label`` (H, W) uint8 (0 background, 1 cube,
    2 sphere), ``depth`` (H, W) ray length (m, inf on a miss) and the pose it was taken from."""

    image: np.ndarray
    instance: np.ndarray
    label: np.ndarray
    depth: np.ndarray | None
    pose: Pose | None
    #: (H, W) int: the clutter item seen at each pixel (-1 elsewhere), for analysis only; clutter
    #: is never an instance of ``instance``.
    clutter: np.ndarray | None = None


def sand_texture(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Procedural sand: ripples plus two octaves of hashed value noise, in [0, 1]."""
    ripples = 0.5 + 0.5 * np.sin(2.3 * x + 0.8 * np.sin(0.35 * y) + 0.4 * y)
    fine = _value_noise(x * 4.0, y * 4.0)
    grain = _value_noise(x * 15.0 + 17.0, y * 15.0 - 5.0)
    return (0.45 * ripples**2 + 0.3 * fine + 0.25 * grain).astype(np.float32)


def _value_noise(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Value noise: a hash per integer lattice point, blended smoothly between the four lattice
    points around each of ``(x, y)``."""
    xi, yi = np.floor(x), np.floor(y)
    fx, fy = x - xi, y - yi
    fx, fy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)
    h00, h10, h01, h11 = _corner_hashes(xi, yi)
    top = h00 * (1 - fx) + h10 * fx
    bottom = h01 * (1 - fx) + h11 * fx
    return top * (1 - fy) + bottom * fy


def _hash(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Value noise's hash of the lattice point ``(a, b)``, in [0, 1)."""
    n = np.sin(a * 127.1 + b * 311.7) * 43758.5453
    return n - np.floor(n)


def _corner_hashes(xi: np.ndarray, yi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The hash at ``(xi, yi)``, ``(xi + 1, yi)``, ``(xi, yi + 1)`` and ``(xi + 1, yi + 1)``.

    Neighbouring pixels share lattice points: a frame's floor spans a few hundred of them at
    the fine octave and a few thousand at the grain, against four lookups for each of up to
    19 200 pixels. So the hash is evaluated once per lattice point of the span and gathered
    whenever that table is the smaller: the same floats at the same lattice coordinates, hence
    the same values bit for bit as evaluating it per pixel.
    """
    finite = xi.size > 0 and bool(np.isfinite(xi).all() and np.isfinite(yi).all())
    if finite:
        x0, y0 = xi.min(), yi.min()
        nx, ny = int(xi.max() - x0) + 2, int(yi.max() - y0) + 2
    if not finite or nx * ny >= 4 * xi.size:
        return _hash(xi, yi), _hash(xi + 1, yi), _hash(xi, yi + 1), _hash(xi + 1, yi + 1)
    gx = (x0 + np.arange(nx)).astype(xi.dtype)  # integers: exact, as xi + 1 is
    gy = (y0 + np.arange(ny)).astype(yi.dtype)
    table = _hash(gx[:, None], gy[None, :])
    i, j = (xi - x0).astype(np.intp), (yi - y0).astype(np.intp)
    return table[i, j], table[i + 1, j], table[i, j + 1], table[i + 1, j + 1]


def object_albedo(scene: Scene) -> np.ndarray:
    """(n_objects + 1, 3) albedo per object, last row unused (background): an object's own
    ``colour`` of its class's palette, or by its index in the scene (``index % N_COLOURS``)."""
    rows = [
        (CUBE_COLOURS if o.cls == "cube" else SPHERE_COLOURS)[j % N_COLOURS if o.colour is None else o.colour]
        for j, o in enumerate(scene.objects)
    ]
    return np.array([*rows, SAND], dtype=np.float32).reshape(-1, 3)


def clutter_albedo(scene: Scene, item: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Albedo (N, 3) of clutter items ``item`` at hit points ``p``: the material's colour mottled
    by value noise at about 5 and 20 cycles per metre."""
    base = np.stack([CLUTTER_ALBEDO[scene.clutter[k].material] for k in range(len(scene.clutter))])[item]
    mottle = 0.6 * _value_noise(p[:, 0] * 5.0 + p[:, 2] * 3.0, p[:, 1] * 5.0) + 0.4 * _value_noise(
        p[:, 0] * 20.0 - 11.0, p[:, 1] * 20.0 + p[:, 2] * 20.0
    )
    return (base * (0.65 + 0.7 * mottle[:, None])).astype(np.float32)


def attenuation(beam_attenuation: float) -> tuple[np.ndarray, np.ndarray]:
    """Per-channel ``(beta_D, beta_B)`` (1/m) of water of beam attenuation ``c`` at 532 nm:
    seawater's own plus the particles' ``c_p = c - WATER_D[green]`` (none below clear water)."""
    cp = max(float(beam_attenuation) - float(WATER_D[1]), 0.0)
    return WATER_D + np.float32(cp), WATER_B + np.float32(PARTICLE_BACKSCATTER * cp)


def render_camera(
    scene: Scene,
    pose: Pose,
    seed: int = 0,
    turbidity: float = 1.0,
    camera: Camera | None = None,
    beam_attenuation: float | None = None,
    world: str | World = DEFAULT_WORLD,
) -> CameraFrame:
    """Render what the camera sees from UUV pose ``pose``.

    Parameters
    ----------
    scene, pose
        The scene and the UUV's pose, a :class:`Pose` or ``(x, y, z[, yaw])`` (the camera sits at
        its mount on the UUV).
    seed : int
        Seeds the sensor noise: same seed, same image.
    turbidity : float
        Multiplies the beam attenuation ``c`` (1: the world's water; 0.5 clearer, 2 murkier).
    camera : Camera, optional
        Geometry and resolution; default ``Camera.paper()`` (160 x 120).
    beam_attenuation : float, optional
        Water of this beam attenuation ``c`` (1/m, 532 nm), lit by daylight (module docstring);
        default the world's (:attr:`~litterlab.world.worlds.World.beam_attenuation`: paper
        0.13, clear ocean; seabed 0.35, coastal).
    world : str or World
        The world (:mod:`litterlab.world.worlds`): its water, and its clutter or none.
    """
    cam = camera or Camera.paper()
    wld = worlds.get(world)
    scene, pose = wld.scene(scene), Pose.of(pose)
    turbidity = v.finite("turbidity", turbidity, 0.0, 20.0)
    c = wld.beam_attenuation if beam_attenuation is None else beam_attenuation
    c = v.finite("beam_attenuation", c, 0.0, 20.0, lo_open=True)
    seed = v.positive_int("seed", seed, 0, 2**63 - 1)
    w = raycast_scene(scene)
    origin, rot = cam.mount(pose)
    dirs = (cam.pixel_rays() @ rot.T).astype(np.float32)
    t, obj, normals, rock = w.cast(origin.astype(np.float32), dirs)
    hit = np.isfinite(t)
    d = np.where(hit, t, 0.0).astype(np.float32)
    p = origin + dirs * d[..., None]

    albedo = object_albedo(scene)[obj]  # obj == -1 picks the sand row
    floor = hit & (obj < 0) & (rock < 0)
    if floor.any():
        tex = sand_texture(p[floor, 0], p[floor, 1])
        albedo[floor] = SAND * (0.6 + 0.8 * tex[:, None])
    if (rock >= 0).any():
        albedo[rock >= 0] = clutter_albedo(scene, rock[rock >= 0], p[rock >= 0])
    cos_i = np.clip(-(normals * dirs).sum(axis=-1), 0.0, 1.0)[..., None]
    bd, bb = attenuation(c * turbidity)  # daylight from the upper hemisphere
    ambient = DAYLIGHT * (0.5 * (1.0 + np.clip(normals[..., 2:3], -1.0, 1.0)))
    # E: the lamp rides on the camera, so its light is attenuated on the way out as well.
    fall = np.exp(-bd * d[..., None])
    irradiance = LAMP * cos_i / np.maximum(d, 0.3)[..., None] ** 2 * fall + ambient
    direct = albedo * irradiance * fall
    veil = B_INF * (1.0 - np.exp(-bb * np.where(hit, d, np.inf)[..., None]))
    img = np.where(hit[..., None], direct, 0.0) + veil

    rng = np.random.default_rng(seed)
    img = img + rng.normal(0.0, 1.0, img.shape).astype(np.float32) * (READ_NOISE + SHOT_NOISE * np.sqrt(img))
    img = np.clip(img, 0.0, 1.0) ** (1 / 2.2)
    instance = np.where(hit, obj, -1)
    label = w.label_of_object[np.where(instance >= 0, instance, -1)].astype(np.uint8)
    return CameraFrame(
        image=(img * 255 + 0.5).astype(np.uint8),
        instance=instance.astype(np.int32),
        label=label,
        depth=np.where(hit, t, np.inf).astype(np.float32),
        pose=pose,
        clutter=np.where(hit, rock, -1).astype(np.int32),
    )
