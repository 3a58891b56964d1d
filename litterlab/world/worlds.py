"""The two worlds: what the sensors meet, so that the same scene and planner run in either.

``paper`` (the default) is the world the paper's experiment ran in: its scenes on a floor without
natural clutter, clear water, detectors trained on that world's frames (near-ideal at T = 1, as
the paper's were) and degraded by the paper's temperature. ``seabed`` puts the same method on a
real seabed: natural clutter (boulders, cobbles, shell patches), coastal water, its own detectors
and tables, at the same T.

Both share the method (found rule, planner settings) and the sonar's echo chain
(:class:`~litterlab.sim.acoustics.SonarPhysics`). The paper world keeps the paper's detection rule;
the seabed world, where at the paper's T that fixed 0.8 leaves its sonar silent, runs a threshold
chosen on its validation split and reports the paper's rule beside it (:attr:`World.twin_rule`).
A :class:`World` says only what differs, and
where each world's shipped artefacts live: ``data/worlds/NAME/models/SENSOR.pt`` (detector
weights and card), ``data/worlds/NAME/sensor_models/SENSOR[_RULE].npz`` (the t̂/f̂ tables),
``data/worlds/NAME/results/`` (sweep records and cached experiments) and ``figures/`` (paper) or
``figures/NAME/``.

>>> import litterlab as ll
>>> w = ll.worlds.get("paper")
>>> w.clutter, w.beam_attenuation
(False, 0.13)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from .._util.paths import data_dir, figures_dir, weights_path, world_dir
from .scene import Scene
from .specs import check_scene

__all__ = [
    "CLASSES",
    "DEFAULT_WORLD",
    "LITTER_MATERIALS",
    "PAPER_TEMPERATURE",
    "WORLDS",
    "World",
    "get",
    "names",
]

#: The temperature of eq. (3) per sensor: the paper's T, which the paper does not publish,
#: inferred once on scene 1 against the paper's scene-1 numbers (``litterlab infer-t``,
#: ``data/worlds/paper/results/temperature_fit.json``; README "The paper's T"): the least loss
#: of its pipeline stage (loss 0.79; T_camera from the model stage's 8 x 20 grid). The same in
#: both worlds.
PAPER_TEMPERATURE: Mapping[str, float] = MappingProxyType({"camera": 4.0, "sonar": 18.0})
#: The litter classes each sensor's detector resolves: the camera tells cubes from spheres; the
#: sonar, whose 1.25 deg beams put a 0.5 m object a few cells across, reports litter alone (its
#: network's litter confidence passes 0.8 on 96-99 % of target frames out to 25 m at T = 1 in the
#: paper's world, its class score on 40-86 %: README "The sonar resolves litter, not its class").
CLASSES: Mapping[str, tuple[str, ...]] = MappingProxyType({"camera": ("cube", "sphere"), "sonar": ("litter",)})
#: Litter materials (:data:`~litterlab.sim.acoustics.MATERIALS`): HDPE, what plastic crates and
#: buoys are made of (impedance 0.95 g/cm3 x 2.4 km/s).
LITTER_MATERIALS: Mapping[str, str] = MappingProxyType({"cube": "plastic", "sphere": "plastic"})


@dataclass(frozen=True)
class World:
    """What the sensors meet; a frozen record (module docstring).

    Parameters
    ----------
    name : str
        ``"paper"`` or ``"seabed"``.
    summary : str
        One line saying what the world is.
    clutter : bool
        Whether the floor carries natural clutter (a scene's own clutter spec is dropped where not).
    beam_attenuation : float
        The water's beam attenuation ``c`` (1/m at 532 nm) the camera sees through: clear ocean
        0.13, coastal 0.35 (measured values collected by Zaneveld & Pegau 2003; visibility of a
        large target about 4.6 / c).
    turbidity_range : (float, float)
        Range of the multiplier on ``c`` the training frames are drawn from.
    litter : mapping
        Litter class -> acoustic material.
    temperature : mapping
        Sensor -> T of eq. (3).
    classes : mapping
        Sensor -> the litter classes its detector resolves (:data:`CLASSES`).
    rule : str
        The detection rule (:data:`~litterlab.detect.rules.RULES`) detections and the shipped
        tables use: the paper's, "the target class detected above a fixed confidence threshold,
        chosen as 0.8".
    planner : str
        The planner a search runs when none is named (:data:`~litterlab.planning.PLANNERS`).
    twin_rule : str
        The other detection rule scene 1's experiments are run under beside :attr:`rule`, as
        their twins ``NAME_RULE`` (:mod:`litterlab.experiments.our_runs`), with that rule's
        tables drawn as ``SENSOR_heatmap_RULE``: the validated threshold beside a fixed 0.8.
    """

    name: str
    summary: str
    clutter: bool
    beam_attenuation: float
    turbidity_range: tuple[float, float]
    litter: Mapping[str, str] = field(default_factory=lambda: LITTER_MATERIALS)
    temperature: Mapping[str, float] = field(default_factory=lambda: PAPER_TEMPERATURE)
    classes: Mapping[str, tuple[str, ...]] = field(default_factory=lambda: CLASSES)
    rule: str = "paper"
    planner: str = "active-paper"
    twin_rule: str = "validated"

    def scene(self, scene: Scene) -> Scene:
        """``scene`` as this world has it: without its natural clutter where the world has none.

        Parameters
        ----------
        scene : Scene
            Any scene; anything else (a scene's name, say) is one ``ValueError`` saying how to get one.
        """
        scene = check_scene(scene)
        return scene if self.clutter else scene.without_clutter()

    def planner_for(self, name: str) -> str:
        """A planner name as this world runs it: ``"active"`` is the world's active planner
        (:attr:`planner`, eq. 6 as written), any other name itself.

        Parameters
        ----------
        name : str
            A :func:`~litterlab.planning.make_planner` name, or ``"active"``.
        """
        return self.planner if name == "active" else name

    @property
    def root(self) -> Path:
        """``data/worlds/NAME``: this world's shipped artefacts."""
        return world_dir(self.name)

    def weights_path(self, sensor: str) -> Path:
        """Where this world's ``sensor`` detector weights are shipped (their card beside them).

        Parameters
        ----------
        sensor : {"camera", "sonar"}
            Whose weights.
        """
        return weights_path(sensor, self.name)

    def tables_path(self, sensor: str, rule: str | None = None) -> Path:
        """Where this world's ``sensor`` tables under ``rule`` (default the world's) are shipped:
        ``sensor_models/SENSOR_RULE.npz``.

        Parameters
        ----------
        sensor : {"camera", "sonar"}
            Whose tables.
        rule : {"paper", "litter", "validated"}, optional
            Under which detection rule.
        """
        return self.root / "sensor_models" / f"{sensor}_{self.rule if rule is None else rule}.npz"

    @property
    def results(self) -> Path:
        """``data/worlds/NAME/results``: sweep records and cached experiments."""
        return self.root / "results"

    def evaluation_path(self, sensor: str) -> Path:
        """Where this world's ``sensor`` detector's test-split evaluation is cached (written by
        ``litterlab train``): ``results/detection_SENSOR.json``.

        Parameters
        ----------
        sensor : {"camera", "sonar"}
            Whose evaluation.
        """
        return self.results / f"detection_{sensor}.json"

    @property
    def figures(self) -> Path:
        """Where this world's figures are drawn: ``figures/`` for the paper's, ``figures/NAME/``."""
        return figures_dir() if self.name == DEFAULT_WORLD else figures_dir() / self.name

    @property
    def datasets(self) -> Path:
        """``data/datasets/NAME``: rendered training frames (not shipped; ``litterlab dataset``)."""
        return data_dir() / "datasets" / self.name


WORLDS: Mapping[str, World] = MappingProxyType(
    {
        "paper": World(
            "paper",
            "the paper's experiment: no natural clutter, clear water, near-ideal detectors degraded by the paper's T",
            clutter=False,
            beam_attenuation=0.13,
            turbidity_range=(1.0, 1.0),
        ),
        "seabed": World(
            "seabed",
            "a real seabed: natural clutter, coastal water, its own detectors at the paper's T",
            clutter=True,
            beam_attenuation=0.35,
            turbidity_range=(0.5, 2.0),
            # At the paper's T a fixed 0.8 leaves the seabed's sensors nothing to say: its
            # camera's class scores pass 0.8 on 1 % of its test detections (the paper rule's
            # table: t_hat = f_hat everywhere), and at T_sonar = 18 its sonar's litter confidence
            # passes 0.8 nowhere ahead (t_hat - f_hat <= 0.05 over 1-29 m under both fixed rules).
            # So the seabed world runs the validated threshold (chosen per sensor on its
            # validation split at that T) and its twins the paper's 0.8 on the litter confidence
            # (README "The paper's T", "The seabed world's rule"): what the paper's fixed rule does
            # on a real seabed.
            rule="validated",
            twin_rule="litter",
        ),
    }
)
#: The world every call runs in unless told another.
DEFAULT_WORLD = "paper"


def names() -> tuple[str, ...]:
    """The worlds' names: ``("paper", "seabed")``."""
    return tuple(WORLDS)


def get(name: str | World = DEFAULT_WORLD) -> World:
    """The :class:`World` called ``name`` (a :class:`World` passes through); an unknown name
    raises one ``ValueError`` naming the worlds there are.

    Parameters
    ----------
    name : str or World
        ``"paper"`` or ``"seabed"``.
    """
    if isinstance(name, World):
        return name
    if name not in WORLDS:
        raise ValueError(f"unknown world {name!r}; the worlds are {', '.join(WORLDS)}")
    return WORLDS[name]
