"""The sonar equation behind :func:`~litterlab.sim.render_sonar` (its default, :data:`DEFAULT_PHYSICS`).

Each ray that returns from range ``r`` off a surface of material ``M`` at incidence ``theta``
(from the surface normal) carries, in intensity,

    I = w * sigma_M(theta) / r^2 * 10^(-2 alpha r / 10)

``w`` the ray's share of the beam's solid angle; ``r^-2`` is two-way spherical spreading
(``r^-4``) times the patch a fixed solid angle covers (``r^2``); ``alpha`` the seawater
absorption at the sonar's frequency (Francois & Garrison 1982, :func:`francois_garrison`). The
backscatter ``sigma_M`` has a diffuse Lambert part and, for hard smooth faces, a narrow
quasi-specular part scaled by the reflection coefficient from the impedance contrast:

    sigma_M(theta) = mu_M cos^2(theta) + R_M^2 cos^n(theta),   R_M = (Z_M - Z_w) / (Z_M + Z_w)

Energy per (range bin, beam) cell is then spread across neighbouring beams by the beam pattern
(a uniform line array: ``sinc^2`` side lobes, the first at -13.3 dB), multiplied by K-distributed
reverberation (gamma texture of shape ``nu_M`` times exponential speckle; the smaller ``nu``, the
heavier the tail: rock and shell beds are spikier than sand; Abraham & Lyons 2002), and evened
out by the time-varied gain real sonars apply, ``r^2 10^(2 alpha r / 10)`` ("20 log r + 2 alpha r").

The numbers and their sources are in :data:`MATERIALS`; they are physical values, not tuned to any
scene.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

#: Acoustic impedance of seawater (MRayl): 1025 kg/m3 x 1500 m/s.
Z_WATER = 1.54
#: Display scale (not physics): puts the TVG-corrected echo of sand seen from 3 m altitude at
#: 15 m range (about 8e-5 of the beam's solid-angle weight) at the grey level the simpler echo
#: model gives it (about 0.15), so that both models share the 8-bit display mapping.
DISPLAY_SCALE = 0.15 / 8e-5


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


@dataclass(frozen=True)
class SonarPhysics:
    """The sonar equation's settings (module docstring). ``SonarPhysics()`` is a 900 kHz FLS in
    15 C, 35 ppt water (the paper's 120 x 60 deg, 30 m fan keeps its geometry)."""

    frequency_khz: float = 900.0
    temperature: float = 15.0
    salinity: float = 35.0
    depth: float = 20.0
    specular_power: float = 8.0  # n of the cos^n quasi-specular lobe
    side_lobes: int = 3
    floor: str = "sand"
    litter: dict[str, str] = field(default_factory=lambda: {"cube": "plastic", "sphere": "plastic"})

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

    def tvg(self, r: np.ndarray) -> np.ndarray:
        """Time-varied gain: ``r^2 10^(2 alpha r / 10)``, the inverse of :meth:`transmission`."""
        return r**2 * 10.0 ** (2.0 * self.absorption_db_m * r / 10.0)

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


#: The sonar every shipped artifact is made with: the paper's 120 x 60 deg, 30 m fan at 900 kHz.
DEFAULT_PHYSICS = SonarPhysics()
