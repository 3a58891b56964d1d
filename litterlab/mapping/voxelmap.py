"""The occupancy map: a band of voxels over the known seafloor, updated by eq. (1).

Voxels are 0.2 m cubes on a global lattice (voxel ``(ix, iy, kz)`` has its centre at
``((ix + .5) r, (iy + .5) r, (kz + .5) r)``, the layout OctoMap uses), so the map exports to an
OctoMap tree key for key. Because the seafloor is known (the paper's bathymetry), only the
band just above it can hold litter: for every column the map keeps the ``n_layers`` voxels
whose centres lie in ``(floor, floor + n_layers r]``. Voxels are stored layer-major,
``i = k * ny * nx + iy * nx + ix``, which lets the planner treat the map as a
``(n_layers, ny, nx)`` array.

Occupancy is stored as log-odds ``l = log(b / (1 - b))``. Eq. (1) in log-odds form is an
addition, ``l += log(P(z | m=1) / P(z | m=0))``, exact and cheap. Log-odds are clamped to
``[-L, L]`` with ``L = log(0.999 / 0.001)``, so no probability ever reaches 0 or 1 and a voxel
can always be talked out of a wrong belief (OctoMap clamps for the same reason, at the much
tighter [0.12, 0.97]; ours is wide enough not to bias eq. (2)'s entropy).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .._util import validate as v
from ..world.scene import BAND_LAYERS, VOXEL_SIZE, Scene, band_cells_inside
from ..world.specs import check_scene

if TYPE_CHECKING:
    from .sensor_models import SensorModel

#: Default probability limits of the clamp (see module docstring).
CLAMP = (0.001, 0.999)
#: Measurement probabilities are clipped to [EPS, 1 - EPS] inside :meth:`VoxelMap.update`, so a
#: table entry of exactly 0 or 1 gives a large but finite step instead of an infinite one.
EPS = 1e-6
#: The paper's exploitation interval ``[b_lo, b_hi]`` of eq. (6) (§IV); ``b_hi`` is also its
#: "object found" threshold, so an episode whose planner has no bounds of its own finds at 0.95.
#: The one place these numbers are written: the planners, the episode, sweeps and the CLI read them.
PAPER_BOUNDS = (0.7, 0.95)
#: The paper's "found" threshold, ``b_hi`` (:meth:`VoxelMap.found`).
FOUND_THRESHOLD = PAPER_BOUNDS[1]
#: Voxels per block of :meth:`VoxelMap.blockwise` (0.5 MiB of float64 per temporary).
BLOCK = 1 << 16


def logit(p: ArrayLike) -> np.ndarray:
    """``log(p / (1 - p))``, the log-odds of a probability.

    Parameters
    ----------
    p : array_like
        Probabilities in (0, 1).
    """
    p = np.asarray(p, float)
    return np.log(p) - np.log1p(-p)


def probability(logodds: np.ndarray) -> np.ndarray:
    """``1 / (1 + exp(-l))``, the probability of log-odds ``l`` (the inverse of :func:`logit`):
    elementwise, so a subset of a map's voxels gets the numbers the whole map would."""
    return 1.0 / (1.0 + np.exp(-logodds))


def binary_entropy(b: np.ndarray) -> np.ndarray:
    """Eq. (2), in nats: the entropy of a Bernoulli belief ``b`` (elementwise, 0 < b < 1).

    h(b) = -(b log b + (1 - b) log(1 - b))

    Parameters
    ----------
    b : array
        Beliefs, each in (0, 1).
    """
    return -(b * np.log(b) + (1.0 - b) * np.log1p(-b))


class VoxelMap:
    """Bayesian occupancy map of the seafloor band (paper §III-C).

    Build one with :meth:`from_scene`. ``centers`` is (N, 3), ``b`` the (N,) occupancy
    probabilities, ``logodds`` the stored state.

    Parameters
    ----------
    ix0, iy0 : int
        Global lattice index of the band's first column (x, y).
    nx, ny : int
        Columns of the band along x and y.
    kz0 : (ny, nx) int
        Per column, the lattice layer of its lowest voxel (the first centre above the floor).
    n_layers : int
        Voxels per column (the band's height over the floor, in voxels).
    res : float
        Voxel edge (m; the paper's 0.2).
    prior : float
        Every voxel's occupancy before any measurement (0.5).
    clamp : (float, float)
        Probability limits the log-odds are clamped to (:data:`CLAMP`).
    """

    def __init__(
        self,
        ix0: int,
        iy0: int,
        nx: int,
        ny: int,
        kz0: np.ndarray,
        n_layers: int = BAND_LAYERS,
        res: float = VOXEL_SIZE,
        prior: float = 0.5,
        clamp: tuple[float, float] = CLAMP,
    ):
        self.res = v.finite("res", res, 0.01, 10.0)
        self.ix0, self.iy0, self.nx, self.ny = int(ix0), int(iy0), int(nx), int(ny)
        self.kz0 = np.asarray(kz0, dtype=np.int64).reshape(ny, nx)
        lo, hi = v.bounds_pair("clamp", clamp)
        prior = v.finite("prior", prior, lo, hi)
        self.clamp = (lo, hi)
        self._l_lo, self._l_hi = float(logit(lo)), float(logit(hi))
        self.n_layers = v.positive_int("n_layers", n_layers, 1, 50)
        self.prior = prior
        self.logodds = np.full(self.size, float(logit(prior)))
        self.object_voxels: list[np.ndarray] = []
        self.occupied = np.zeros(self.size, dtype=bool)
        self._obj_flat: np.ndarray | None = None
        self._obj_start: np.ndarray | None = None

    @classmethod
    def from_scene(
        cls,
        scene: Scene,
        res: float = VOXEL_SIZE,
        n_layers: int = BAND_LAYERS,
        prior: float = 0.5,
        clamp: tuple[float, float] = CLAMP,
    ) -> VoxelMap:
        """The seafloor band of ``scene``: ``n_layers`` voxels of edge ``res`` above the known floor.

        Also records which voxels lie inside each true object (for the "object found" rule
        and model-mode measurements); every object must contain at least one voxel centre.

        Parameters
        ----------
        scene : Scene
            The scene whose known seafloor the band follows.
        res : float
            Voxel edge (m).
        n_layers : int
            Voxels per column.
        prior : float
            Every voxel's occupancy before any measurement.
        clamp : (float, float)
            Probability limits of the log-odds clamp.
        """
        res = v.finite("res", res, 0.01, 10.0)
        (x0, x1), (y0, y1) = check_scene(scene).bounds
        ix0, iy0 = math.floor(x0 / res + 1e-9), math.floor(y0 / res + 1e-9)
        nx = math.ceil(x1 / res - 1e-9) - ix0
        ny = math.ceil(y1 / res - 1e-9) - iy0
        xs = (np.arange(nx) + ix0 + 0.5) * res
        ys = (np.arange(ny) + iy0 + 0.5) * res
        floor = scene.height(xs[None, :], ys[:, None])
        # First lattice centre strictly above the floor.
        kz0 = np.floor(floor / res - 0.5 + 1e-9).astype(np.int64) + 1
        m = cls(ix0, iy0, nx, ny, kz0, n_layers=n_layers, res=res, prior=prior, clamp=clamp)
        m._mark_objects(scene)
        return m

    # ----------------------------------------------------------------- geometry
    @property
    def size(self) -> int:
        return self.n_layers * self.ny * self.nx

    @property
    def shape(self) -> tuple[int, int, int]:
        """Array shape of the band, ``(n_layers, ny, nx)``."""
        return self.n_layers, self.ny, self.nx

    @property
    def xs(self) -> np.ndarray:
        """Column centre x coordinates, (nx,)."""
        return (np.arange(self.nx) + self.ix0 + 0.5) * self.res

    @property
    def ys(self) -> np.ndarray:
        """Column centre y coordinates, (ny,)."""
        return (np.arange(self.ny) + self.iy0 + 0.5) * self.res

    @property
    def zs(self) -> np.ndarray:
        """Voxel centre z coordinates, ``(n_layers, ny, nx)``."""
        k = np.arange(self.n_layers)[:, None, None]
        return (self.kz0[None] + k + 0.5) * self.res

    @property
    def centers(self) -> np.ndarray:
        """Voxel centres, (N, 3), in storage order."""
        shape = self.shape
        x = np.broadcast_to(self.xs[None, None, :], shape)
        y = np.broadcast_to(self.ys[None, :, None], shape)
        return np.stack([x.ravel(), y.ravel(), self.zs.ravel()], axis=1)

    def keys(self) -> np.ndarray:
        """Integer lattice keys ``(ix, iy, kz)`` of every voxel, (N, 3)."""
        shape = self.shape
        ix = np.broadcast_to(np.arange(self.nx)[None, None, :] + self.ix0, shape)
        iy = np.broadcast_to(np.arange(self.ny)[None, :, None] + self.iy0, shape)
        kz = self.kz0[None] + np.arange(self.n_layers)[:, None, None]
        return np.stack([ix.ravel(), iy.ravel(), kz.ravel()], axis=1)

    def _mark_objects(self, scene: Scene) -> None:
        self.occupied = np.zeros(self.size, dtype=bool)
        self.object_voxels = []
        self._obj_flat = self._obj_start = None
        for j, o in enumerate(scene.objects):
            ix, iy, k = band_cells_inside(o, scene.seafloor, self.res, self.n_layers)
            if ix.size == 0:
                raise ValueError(
                    f"objects[{j}] contains no voxel centre of the {self.res:g} m map; "
                    f"make it larger or rest it on the seafloor"
                )
            idx = np.ravel_multi_index((k, iy - self.iy0, ix - self.ix0), self.shape)
            self.object_voxels.append(np.sort(idx))
            self.occupied[idx] = True

    # ----------------------------------------------------------------- state
    @property
    def b(self) -> np.ndarray:
        """Occupancy probabilities, (N,): ``b = 1 / (1 + exp(-l))``."""
        return self.blockwise(None)

    def entropy(self) -> np.ndarray:
        """Eq. (2): per-voxel entropy in nats, (N,) (:func:`binary_entropy` of ``b``)."""
        return self.blockwise(binary_entropy)

    def blockwise(self, fn: Callable[[np.ndarray], np.ndarray] | None) -> np.ndarray:
        """``fn(b)`` for an elementwise ``fn``, as one (N,) float array computed
        :data:`BLOCK` voxels at a time: the same numbers as ``fn(self.b)`` with a few blocks of
        temporaries instead of a few maps' worth (a survey-sized map has millions of voxels).

        Parameters
        ----------
        fn : callable or None
            Elementwise function of ``b``; None gives ``b`` itself.
        """
        out = np.empty(self.size)
        lo = self.logodds
        for s in range(0, lo.size, BLOCK):
            b = probability(lo[s : s + BLOCK])
            out[s : s + BLOCK] = b if fn is None else fn(b)
        return out

    def update(self, idx: ArrayLike, z: ArrayLike, tp: ArrayLike, fp: ArrayLike) -> None:
        """Eq. (1) on voxels ``idx`` given measurements ``z`` and per-voxel probabilities.

        Parameters
        ----------
        idx : (M,) int
            Voxel indices. An index that appears more than once gets one eq. (1) update per
            appearance, in the order given (each clamped as it lands), exactly as if the
            measurements had arrived in separate calls.
        z : (M,) bool
            Measurements, 1 = "litter seen here".
        tp, fp : (M,) float
            ``P(z=1 | m=1)`` and ``P(z=1 | m=0)`` for each voxel in [0, 1], clipped to
            ``[EPS, 1-EPS]``; an index outside the map or a value outside [0, 1] is a ValueError.

        Notes
        -----
        In log-odds, eq. (1) is an addition::

            l' = l + log(tp / fp)               where z = 1
            l' = l + log((1 - tp) / (1 - fp))   where z = 0

        An episode applies this same addition with the log ratios precomputed once per table
        bin (:attr:`SensorModel.log_ratio`): :meth:`~litterlab.mapping.observe.SensorUpdate.update`
        calls :meth:`add_logodds` (pipeline mode), and model mode's :meth:`add_drawn` draws ``z``
        and adds in one compiled pass; ``tests/test_episode.py`` checks they agree with this
        reference.
        """
        ix = v.indices("idx", idx, self.size)
        zz = np.asarray(z, dtype=bool)
        t = np.clip(v.probabilities("tp", tp), EPS, 1 - EPS)
        f = np.clip(v.probabilities("fp", fp), EPS, 1 - EPS)
        if not (ix.shape == zz.shape == np.broadcast(t, f, ix).shape):
            raise ValueError(f"idx, z, tp and fp must have one shape, got {ix.shape}, {zz.shape}, {t.shape}, {f.shape}")
        step = np.where(zz, np.log(t) - np.log(f), np.log1p(-t) - np.log1p(-f))
        order = np.argsort(ix, kind="stable")
        sidx = ix[order]
        first = np.r_[True, sidx[1:] != sidx[:-1]] if sidx.size else np.zeros(0, dtype=bool)
        if first.all():
            self.add_logodds(ix, step)
            return
        # The k-th appearance of every index forms one batch of unique indices; batches in order.
        starts = np.flatnonzero(first)
        rank = np.arange(sidx.size) - np.repeat(starts, np.diff(np.r_[starts, sidx.size]))
        sstep = step[order]
        for k in range(int(rank.max()) + 1):
            sel = rank == k
            self.add_logodds(sidx[sel], sstep[sel])

    def add_logodds(self, idx: np.ndarray, step: np.ndarray) -> None:
        """Add log-likelihood ratios ``step`` to voxels ``idx``, then clamp.

        The hot path of the episode loop: ``idx`` must be unique (a field-of-view query's voxels
        are); :meth:`update` takes repeated indices.

        Parameters
        ----------
        idx : (M,) int
            Unique voxel indices.
        step : (M,) float
            Log-likelihood ratios to add.
        """
        cur = self.logodds[idx] + step
        np.clip(cur, self._l_lo, self._l_hi, out=cur)
        self.logodds[idx] = cur

    def add_drawn(self, idx: np.ndarray, bins: np.ndarray, u: np.ndarray, model: SensorModel) -> np.ndarray:
        """Model mode's sample in one compiled pass: ``z = u < P(z=1 | m)`` from ``model``'s
        tables at each voxel's bin (``m``: inside a true object), then :meth:`add_logodds` of
        eq. (1)'s ``log(P(z | m=1) / P(z | m=0))``; returns ``z``. The same numbers as those numpy
        steps, one by one (``tests/test_episode.py``).

        Parameters
        ----------
        idx : (M,) int
            Unique voxel indices (a view query's).
        bins : (M,) int
            Each voxel's flat table bin.
        u : (M,) float32
            Uniform draws, one per voxel.
        model : SensorModel
            The sensor's tables.
        """
        from ._kernels import drawn_update

        tables = (model.p_detect, model.log_ratio, model.n_flat)
        return drawn_update(self.logodds, idx, bins, u, self.occupied, *tables, self._l_lo, self._l_hi)

    def reset(self) -> None:
        """Back to the prior everywhere."""
        self.logodds[:] = float(logit(self.prior))

    def copy(self) -> VoxelMap:
        other = object.__new__(VoxelMap)
        other.__dict__.update(self.__dict__)
        other.logodds = self.logodds.copy()
        return other

    def object_logodds(self) -> np.ndarray:
        """Each object's largest voxel log-odds, (objects,): ``max_{i in object j} l_i``, one
        pass over the objects' voxels (what :meth:`found` thresholds)."""
        if not self.object_voxels:
            return np.zeros(0, dtype=self.logodds.dtype)
        if self._obj_flat is None or self._obj_start is None:
            self._obj_flat = np.concatenate(self.object_voxels)
            self._obj_start = np.cumsum([0] + [len(ix) for ix in self.object_voxels[:-1]], dtype=np.int64)
        return np.maximum.reduceat(self.logodds[self._obj_flat], self._obj_start)

    def found(self, threshold: float = FOUND_THRESHOLD) -> np.ndarray:
        """The paper's "object found" rule (§IV), the one every episode applies: per object, does
        some voxel whose centre lies inside it have ``b > threshold``? (The paper's threshold is
        ``b_hi`` of the run's exploitation interval, :data:`FOUND_THRESHOLD`.)

        found_j = max_{i in object j} b_i > threshold   (compared in log-odds, one pass)

        Parameters
        ----------
        threshold : float
            The found threshold, in (0, 1).
        """
        threshold = v.finite("threshold", threshold, 0.0, 1.0, lo_open=True, hi_open=True)
        l_thr = math.log(threshold / (1 - threshold))
        return self.object_logodds() > l_thr

    def false_finds(self, threshold: float = FOUND_THRESHOLD, clutter: Sequence[Any] = ()) -> int:
        """Places the map would report as litter that hold none (beyond the paper): connected
        groups (26-neighbours on the voxel lattice) of voxels with ``b > threshold`` that touch
        no object — none of their voxels lies inside, or next to, a true object's voxels. Groups
        over one clutter item (``clutter``: items with a ``center`` and a ``size`` across, e.g.
        ``scene.clutter``) count once: a diver sent to a rock is sent there once.

        A search that reports everything past ``b_hi`` as litter sends a diver to each of these.

        Parameters
        ----------
        threshold : float
            The found threshold (the paper's ``b_hi``).
        clutter : sequence
            Clutter items (each with ``center`` and ``size``), e.g. ``scene.clutter``.
        """
        from .finds import false_finds

        return false_finds(self, threshold, clutter)

    # ----------------------------------------------------------------- export
    def to_pointcloud(self, threshold: float = 0.5) -> Any:
        """Voxels with ``b > threshold`` as an open3d point cloud coloured by occupancy.

        Parameters
        ----------
        threshold : float
            Voxels with ``b`` above this are kept.
        """
        from .export import pointcloud

        return pointcloud(self.centers, self.b, threshold)

    def to_voxelgrid(self, threshold: float = 0.5) -> Any:
        """Voxels with ``b > threshold`` as an open3d ``VoxelGrid`` of edge ``res``.

        Parameters
        ----------
        threshold : float
            Voxels with ``b`` above this are kept.
        """
        from .._util.o3d import open3d as o3d

        return o3d.geometry.VoxelGrid.create_from_point_cloud(self.to_pointcloud(threshold), voxel_size=self.res)

    def to_octomap(self, path: str | Path) -> Path:
        """Write the map as an OctoMap file through the OctoMap library (pyoctomap).

        ``.ot`` keeps every voxel's log-odds (full probabilities, readable with
        ``OcTree.read``); ``.bt`` is OctoMap's pruned maximum-likelihood format for viewers such as
        octovis. The lattice is OctoMap's own (key = floor(coord / res) + 2^15), so every voxel
        lands in its own leaf. The binding has no insert of per-voxel values, so this loops over
        voxels (export only; about 0.1 s for the paper's map).

        Parameters
        ----------
        path : str or Path
            An ``.ot`` (probabilities) or ``.bt`` (binary) file.
        """
        from .export import octomap

        return octomap(Path(path), self.centers, self.logodds, self.res, self.clamp)

    def __repr__(self) -> str:
        return f"VoxelMap({self.n_layers}x{self.ny}x{self.nx} = {self.size} voxels of {self.res:g} m)"
