"""The sonar equation behind :func:`~litterlab.sim.render_sonar` (its default, :data:`DEFAULT_PHYSICS`).

Each ray that returns from range ``r`` off a surface of material ``M`` at incidence ``theta``
(from the surface normal) carries, relative to the source level, the intensity

    I / SL = w * sigma_M(theta) / r^2 * 10^(-2 alpha r / 10)

``w`` the ray's share of the beam's solid angle; ``r^-2`` is two-way spherical spreading
(``r^-4``) times the patch a fixed solid angle covers (``r^2``); ``alpha`` the seawater
absorption at the sonar's frequency (Francois & Garrison 1982, :func:`francois_garrison`). The
backscatter ``sigma_M`` has a diffuse Lambert part and, for hard smooth faces, a narrow
quasi-specular part scaled by the reflection coefficient from the impedance contrast:

    sigma_M(theta) = mu_M cos^2(theta) + R_M^2 cos^n(theta),   R_M = (Z_M - Z_w) / (Z_M + Z_w)

Energy per (range bin, beam) cell is then spread across neighbouring beams by the beam pattern
(a uniform line array: ``sinc^2`` side lobes, the first at -13.3 dB) and multiplied by
K-distributed reverberation (gamma texture of shape ``nu_M`` times exponential speckle; the
smaller ``nu``, the heavier the tail: rock and shell beds are spikier than sand; Abraham & Lyons
2002).

The echo chain after the water (:class:`SonarPhysics`), in decibels:

    EL = SL + 10 log10(I / SL)                        echo level at the receiver (dB re 1 uPa^2)
    NL = NL_th(f) + NF + 10 log10(B) - DI             receiver noise in one cell
    G(r) = k log10(r) + 2 alpha r                     the time-varied gain, k = 30 (partial)
    D = G(r) + 10 log10(10^(EL/10) + 10^(NL/10))      displayed level; 8 bits over [top - W, top]

``NL_th = -15 + 20 log10(f / kHz)`` is the sea's thermal noise (Mellen 1952, JASA 24: 478), ``NF``
the receiver's noise figure, ``B`` the bandwidth a range bin needs (``c / 2 dr``), ``DI`` the
receive beam's directivity index. ``k = 30`` is the spreading a multibeam's operator is advised
to start from (Teledyne Reson SeaBat 8101 operator's manual, 3.5.1; SeaBat Sonar UI user manual,
4.3.8: "an initial value of 30 dB is recommended"): it evens out the seafloor's area
reverberation, not a point target's ``40 log r``, so a small object's displayed echo falls by
``10 log r`` while the amplified receiver noise rises by ``30 log r + 2 alpha r``. The display
maps a fixed window of ``W`` dB below ``top``, ``top`` set with headroom above a plastic litter
item's echo (:data:`DISPLAY_TOP_DB`), so that litter does not clip while hard rock can.

The numbers and their sources are in :data:`MATERIALS` and on :class:`SonarPhysics`; they are
physical values, not tuned to any scene.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

#: Acoustic impedance of seawater (MRayl): 1025 kg/m3 x 1500 m/s.
Z_WATER = 1.54
#: Speed of sound (m/s) for the receiver bandwidth a range bin needs.
SOUND_SPEED = 1500.0
#: The displayed level (dB, after the TVG) that maps to 255: 6 dB of headroom above a 0.5 m HDPE
#: cube's brightest cell, measured at 158.5 dB from 4 m (155-157 dB from 8-25 m, 152 dB at
#: 29 m; a sphere's 158 -> 142 dB) on a sand floor 3 m below; rock (Lambert -15 dB, R^2 = 0.59
#: against plastic's 0.04) clips, plastic does not. Like an operator's gain, this is ours.
DISPLAY_TOP_DB = 164.0


@dataclass(frozen=True)
class Material:
    """Acoustic properties of a surface: impedance ``z`` (MRayl), Lambert coefficient
    ``lambert_db`` (dB, backscatter strength at normal incidence), and the K-distribution shape
    ``nu`` of its reverberation (large: close to Rayleigh)."""

    z: float
    lambert_db: float
    nu: float

    @property
    def reflection(self) -> float:
        """Normal-incidence reflection coefficient against seawater."""
        return (self.z - Z_WATER) / (self.z + Z_WATER)

    @property
    def lambert(self) -> float:
        return 10.0 ** (self.lambert_db / 10.0)


#: Materials of the seabed, the clutter and the litter. Impedances from density x sound speed:
#: sand 1.94 g/cm3 x 1.73 km/s (medium sand, APL-UW 1994 high-frequency model tables), rock
#: 2.6 x 4.5 (granite-like), shell hash 1.9 x 2.0, HDPE 0.95 x 2.4 (litter crates and buoys),
#: steel 7.85 x 5.9. Lambert coefficients: sand -27 dB (Mackenzie's coefficient, the classic fit
#: to ocean-bottom backscatter); shell and gravel -20 dB, rock -15 dB, plastic -22 dB, metal
#: -18 dB are ours, set above sand as gravel and rock measure, and to be checked against the
#: APL-UW 1994 high-frequency handbook before this model becomes the default. K shapes: sand 10
#: (near Rayleigh), shell 2, rock 0.8 — heavier tails over shell beds and rock (Lyons et al. 1998;
#: Abraham & Lyons 2002; Olson et al. 2019 for rock outcrops); the values themselves are ours.
MATERIALS: dict[str, Material] = {
    "sand": Material(3.36, -27.0, 10.0),
    "shell": Material(3.80, -20.0, 2.0),
    "rock": Material(11.7, -15.0, 0.8),
    "plastic": Material(2.28, -22.0, 5.0),
    "metal": Material(46.3, -18.0, 5.0),
}


def francois_garrison(
    f_khz: float, temperature: float = 15.0, salinity: float = 35.0, depth: float = 20.0, ph: float = 8.0
) -> float:
    """Seawater absorption (dB/m) at ``f_khz`` (Francois & Garrison 1982, JASA 72(6)): boric acid,
    magnesium sulphate and pure-water terms. 900 kHz at 15 C, 35 ppt, 20 m: about 0.28 dB/m."""
    t, s, d, f = temperature, salinity, depth, f_khz
    c = 1412.0 + 3.21 * t + 1.19 * s + 0.0167 * d
    f1 = 2.8 * math.sqrt(s / 35.0) * 10.0 ** (4.0 - 1245.0 / (273.0 + t))
    a1 = 8.86 / c * 10.0 ** (0.78 * ph - 5.0)
    f2 = 8.17 * 10.0 ** (8.0 - 1990.0 / (273.0 + t)) / (1.0 + 0.0018 * (s - 35.0))
    a2 = 21.44 * s / c * (1.0 + 0.025 * t)
    p2 = 1.0 - 1.37e-4 * d + 6.2e-9 * d * d
    if t <= 20.0:
        a3 = 4.937e-4 - 2.59e-5 * t + 9.11e-7 * t * t - 1.50e-8 * t**3
    else:
        a3 = 3.964e-4 - 1.146e-5 * t + 1.45e-7 * t * t - 6.5e-10 * t**3
    p3 = 1.0 - 3.83e-5 * d + 4.9e-10 * d * d
    db_per_km = a1 * f1 * f * f / (f1 * f1 + f * f) + a2 * p2 * f2 * f * f / (f2 * f2 + f * f) + a3 * p3 * f * f
    return db_per_km / 1000.0


def beam_kernel(n_side: int = 3) -> np.ndarray:
    """Power of a uniform line array's beam pattern at 0, +-1, ... +-n_side beam spacings:
    ``sinc^2`` evaluated half-way into each side lobe (first side lobe -13.3 dB)."""
    k = np.arange(-n_side, n_side + 1, dtype=float)
    u = np.where(k == 0, 0.0, np.abs(k) + 0.5)
    return np.sinc(u) ** 2


def thermal_noise_db(f_khz: float) -> float:
    """The sea's thermal noise spectrum level (dB re 1 uPa^2/Hz) at ``f_khz``: Mellen (1952),
    ``-15 + 20 log10 f``; above about 100 kHz it is the floor no quieter sea goes under."""
    return -15.0 + 20.0 * math.log10(f_khz)


@dataclass(frozen=True)
class SonarPhysics:
    """The sonar equation's settings (module docstring). ``SonarPhysics()`` is a 900 kHz FLS in
    15 C, 35 ppt water (the paper's 120 x 60 deg, 30 m fan keeps its geometry).

    Parameters
    ----------
    frequency_khz, temperature, salinity, depth
        The sonar's frequency and the water (absorption, :func:`francois_garrison`).
    specular_power, side_lobes
        ``n`` of the ``cos^n`` quasi-specular lobe; beams of side lobes each side.
    floor, litter
        The seafloor's material and each litter class's (:data:`MATERIALS`).
    source_level_db
        SL (dB re 1 uPa at 1 m). 190 dB is ours, at the low end of what compact imaging sonars
        transmit (hydrographic multibeams reach 220 dB; Lurton 2010, *An Introduction to
        Underwater Acoustics*, ch. 8).
    noise_figure_db
        The receiver's noise above the sea's thermal floor (:func:`thermal_noise_db`); 6 dB is
        ours, a typical low-noise preamplifier's figure.
    tvg_spreading
        ``k`` of the time-varied gain ``k log r + 2 alpha r`` (30: the manuals' recommended start).
    display_top_db, display_window_db
        The displayed level that maps to 255 and the window of decibels the 8 bits span below it
        (ours; :data:`DISPLAY_TOP_DB`).
    """

    frequency_khz: float = 900.0
    temperature: float = 15.0
    salinity: float = 35.0
    depth: float = 20.0
    specular_power: float = 8.0
    side_lobes: int = 3
    floor: str = "sand"
    litter: dict[str, str] = field(default_factory=lambda: {"cube": "plastic", "sphere": "plastic"})
    source_level_db: float = 190.0
    noise_figure_db: float = 6.0
    tvg_spreading: float = 30.0
    display_top_db: float = DISPLAY_TOP_DB
    display_window_db: float = 50.0

    @property
    def absorption_db_m(self) -> float:
        return francois_garrison(self.frequency_khz, self.temperature, self.salinity, self.depth)

    def backscatter(self, material: str, cos_i: np.ndarray) -> np.ndarray:
        """``sigma_M(theta)`` of ``material`` at the cosines of incidence ``cos_i``."""
        m = MATERIALS[material]
        return m.lambert * cos_i**2 + m.reflection**2 * cos_i**self.specular_power

    def transmission(self, r: np.ndarray) -> np.ndarray:
        """Two-way spreading and absorption of a patch echo: ``r^-2 10^(-2 alpha r / 10)``."""
        return r ** (-2.0) * 10.0 ** (-2.0 * self.absorption_db_m * r / 10.0)

    def tvg_db(self, r: np.ndarray) -> np.ndarray:
        """Time-varied gain (dB): ``k log10 r + 2 alpha r``; with ``k = 40`` it would undo
        :meth:`transmission` exactly, with the default 30 it evens out area reverberation only."""
        return self.tvg_spreading * np.log10(r) + 2.0 * self.absorption_db_m * r

    def noise_db(self, range_res: float, beam_width: float, beam_height: float) -> float:
        """Receiver noise in one (range bin, beam) cell (dB re 1 uPa^2): the thermal floor plus
        the noise figure, over the bandwidth ``c / (2 range_res)`` a bin needs, less the receive
        beam's directivity index ``10 log10(4 pi / (width x height))`` (rad)."""
        bandwidth = SOUND_SPEED / (2.0 * range_res)
        di = 10.0 * math.log10(4.0 * math.pi / (beam_width * beam_height))
        return thermal_noise_db(self.frequency_khz) + self.noise_figure_db + 10.0 * math.log10(bandwidth) - di

    def display(self, level_db: np.ndarray) -> np.ndarray:
        """Displayed levels (dB) to 8-bit grey: linear in dB over the window below the top."""
        lo = self.display_top_db - self.display_window_db
        return (np.clip((level_db - lo) / self.display_window_db, 0.0, 1.0) * 255 + 0.5).astype(np.uint8)

    def smear(self, energy: np.ndarray) -> np.ndarray:
        """Spread each cell's energy across neighbouring beams (axis 1) by the beam pattern."""
        kernel = beam_kernel(self.side_lobes)
        pad = len(kernel) // 2
        padded = np.pad(energy, ((0, 0), (pad, pad)))
        out = np.zeros_like(energy)
        for k, w in enumerate(kernel):
            out += w * padded[:, k : k + energy.shape[1]]
        return out

    def reverberation(self, nu: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """K-distributed intensity of unit mean per cell: gamma(nu) texture x exponential speckle."""
        texture = rng.gamma(nu, 1.0 / nu)
        return texture * rng.exponential(1.0, nu.shape)


#: The echo chain of both worlds: the paper's 120 x 60 deg, 30 m fan at 900 kHz.
DEFAULT_PHYSICS = SonarPhysics()


def physics_for(world) -> SonarPhysics:
    """:data:`DEFAULT_PHYSICS` with ``world``'s litter materials (a name or a
    :class:`~litterlab.world.worlds.World`)."""
    from ..world import worlds

    litter = dict(worlds.get(world).litter)
    return DEFAULT_PHYSICS if litter == DEFAULT_PHYSICS.litter else dataclasses.replace(DEFAULT_PHYSICS, litter=litter)
