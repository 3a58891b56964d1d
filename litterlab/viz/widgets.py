"""Live exploration of the planner's settings: sliders for alpha, the exploitation bounds, the
grid spacing, the sensor set, the sonar's reach and temperature, and the world (the paper's or
the seabed); every change reruns a model-mode episode of the world's planner (eq. 6 as the
paper writes it) and redraws.

Alpha moves on a roughly logarithmic scale: on this map (0.2 m voxels) a waypoint's field of view holds
thousands of voxels of entropy up to ln 2 each, against a few dozen candidate voxels in
``[b_lo, b_hi]``, so the paper's alpha = 5 barely registers and the search only changes from a
few hundred up (notebook 08 shows where).

Computation (:func:`explore_episode`) is separate from drawing (:class:`ExplorerView`, which
creates its artists once and then only updates their data, so an ipympl canvas redraws in
place without flicker) and from the controls (:class:`Explorer`, the ipywidgets around both).
In a notebook::

    %matplotlib widget
    ex = ll.widgets.Explorer("scene1")
    ex.widget            # sliders, a one-line summary and the live figure

``ex.set(alpha=2.0)`` does from code what moving a slider does; ``ex.latencies`` records how long
each change took (episode + redraw), in seconds. ``ex.play`` and ``ex.leg`` replay the current
episode leg by leg (map, trajectory and found curve as they stood), in the browser's own time.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, replace

import numpy as np

from ..episode.loop import run_episode
from ..episode.result import EpisodeResult
from ..experiments.settings import MAX_DISTANCE
from ..mapping.calibrate import SWEEP_TEMPERATURES, tables_at
from ..mapping.sensor_models import SensorModel
from ..mapping.voxelmap import PAPER_BOUNDS, VoxelMap
from ..planning.active import TRAVEL_D0, TRAVEL_LAMBDA
from ..planning.base import PAPER_ALPHA, PAPER_SPACING
from ..planning.factory import make_planner
from ..world import worlds
from ..world.scene import Scene
from ..world.sensors import SENSOR_SETS, SONAR_RANGE
from ..world.specs import check_scene, one_scene
from ..world.worlds import DEFAULT_WORLD
from . import plots

#: Alphas on the explorer's slider: roughly logarithmic, with the paper's 5 and with 0.
ALPHAS = (0.0, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0)
#: Sensor sets offered by the explorer, by label (the sets are :data:`~litterlab.world.SENSOR_SETS`).
SENSOR_LABELS = {name.replace("+", " + "): sensors for name, sensors in SENSOR_SETS.items()}


@dataclass(frozen=True)
class Settings:
    """One point of the explorer: eq. (6)'s ``alpha`` and ``(b_lo, b_hi)``, the waypoint grid
    spacing (m), the sensor set, how far the sonar resolves litter (m: its calibrated tables
    carry no information beyond), the travel cost and planning horizon of notebook 05's
    planners beyond the paper, and the episode's seed and distance cap (m)."""

    alpha: float = PAPER_ALPHA
    b_lo: float = PAPER_BOUNDS[0]
    b_hi: float = PAPER_BOUNDS[1]
    spacing: float = PAPER_SPACING
    sensors: tuple[str, ...] = ("camera", "sonar")
    sonar_reach: float = SONAR_RANGE
    #: The sonar detector's temperature: 0 for the shipped tables (at the paper's T, inferred),
    #: else one of the temperatures its sweep frames were scored at (tables rebuilt from the sweep).
    sonar_temperature: float = 0.0
    travel: str = "none"
    horizon: int = 1
    seed: int = 0
    max_distance: float = MAX_DISTANCE
    #: The world (:mod:`litterlab.world.worlds`): its tables, its clutter or none, its planner.
    world: str = DEFAULT_WORLD


@functools.lru_cache(maxsize=8)
def sonar_tables(temperature: float = 0.0, world: str = DEFAULT_WORLD) -> SensorModel:
    """``world``'s sonar tables as shipped (``temperature`` 0: at the world's T) or rebuilt from
    its sweep record at another recorded temperature."""
    if temperature == 0.0:
        return SensorModel.load("sonar", world=world)
    return tables_at("sonar", temperature, world=world)


def explore_episode(scene: Scene, s: Settings) -> EpisodeResult:
    """The model-mode active episode behind one point of the explorer: its final map kept, and in
    ``res.snapshots`` the map's top view (per column the highest ``b``, float16) after every leg,
    for the play control."""
    if not s.b_lo < s.b_hi:
        raise ValueError(f"need b_lo < b_hi, got b_lo={s.b_lo:g}, b_hi={s.b_hi:g}")
    planner = make_planner(
        worlds.get(s.world).planner,
        alpha=s.alpha,
        bounds=(s.b_lo, s.b_hi),
        spacing=s.spacing,
        travel=s.travel,
        horizon=s.horizon,
    )
    sonar = sonar_tables(s.sonar_temperature, s.world).truncated(s.sonar_reach)
    models = {"camera": SensorModel.load("camera", world=s.world), "sonar": sonar}
    res = run_episode(
        scene,
        planner,
        sensors=s.sensors,
        measurement="model",
        seed=s.seed,
        max_distance=s.max_distance,
        models=models,
        snapshot_every=1,
        world=s.world,
    )
    m = res.final_map
    if m is not None:
        res.snapshots = [b.reshape(m.shape).max(axis=0).astype(np.float16) for b in res.snapshots]
    return res


def summary(res: EpisodeResult) -> str:
    """One line: how many were found and by what distance."""
    if res.n_found == res.n_objects:
        return f"all {res.n_objects} found by {res.distance_all_found:.1f} m ({res.distance:.1f} m travelled)"
    return f"{res.n_found} of {res.n_objects} found after {res.distance:.1f} m ({res.end_reason})"


class ExplorerView:
    """Two panels drawn once: the final map's occupancy with the trajectory over it, and objects
    found against distance. :meth:`show` swaps the data of the same artists."""

    def __init__(self, scene: Scene, fig=None):
        import matplotlib.pyplot as plt

        plots.use_style()
        self.scene = scene
        if fig is None:
            with plt.ioff():  # the explorer places the canvas itself; no second copy below the cell
                fig = plt.figure(figsize=(9.6, 3.9), dpi=80, layout="constrained")
        self.fig = fig
        self.ax_map, self.ax_found = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.35, 1]})
        empty = VoxelMap.from_scene(scene)
        self.image = plots.plot_occupancy(self.ax_map, empty, colorbar=False)
        fig.colorbar(self.image, ax=self.ax_map, label="max occupancy b in column", shrink=0.85)
        plots.plot_scene(self.ax_map, scene, legend=False, filled=False)
        c = plots.COLORS["active"]
        (self.path,) = self.ax_map.plot([], [], color="w", lw=1.6, label="trajectory")
        (self.waypoints,) = self.ax_map.plot([], [], "o", ms=4, color=c, mec="w", mew=0.6, label="waypoints")
        self.ax_map.set_title("final map and trajectory")
        (self.found,) = self.ax_found.step([], [], where="post", color=c, lw=1.8)
        n = len(scene.objects)
        self.ax_found.set(
            xlabel="distance travelled (m)", ylabel="objects found", ylim=(-0.3, n + 0.5), title="objects found"
        )
        self.ax_found.set_xlim(0, 60)

    def show(self, res: EpisodeResult, leg: int | None = None) -> None:
        """Put one episode's map, path and found curve into the existing artists: at its end, or
        as they stood when leg ``leg`` (0-based) ended (``res.snapshots`` from :func:`explore_episode`)."""
        n_legs = len(res.leg_samples)
        if leg is None or not 0 <= leg < min(n_legs, len(res.snapshots)):
            m, k, dist = res.final_map, len(res.path), float(res.distance)
            if m is not None:
                self.image.set_data(np.asarray(m.b).reshape(m.shape).max(axis=0))
            wp = res.waypoints
            title = "final map and trajectory"
        else:
            self.image.set_data(np.asarray(res.snapshots[leg], dtype=np.float32))
            k, dist = int(res.leg_samples[leg]), float(res.leg_distance[leg])
            wp = res.waypoints[: leg + 1]
            title = f"after leg {leg + 1} of {n_legs} ({dist:.1f} m)"
        self.path.set_data(res.path[:k, 0], res.path[:k, 1])
        wp = wp[:, :2] if len(wp) else np.empty((0, 2))
        self.waypoints.set_data(wp[:, 0], wp[:, 1])
        found = np.sort(res.found_at[res.found_at <= dist])
        d = np.concatenate([[0.0], np.repeat(found, 2), [dist]])
        self.found.set_data(d, np.concatenate([[0], np.repeat(np.arange(len(found) + 1), 2)[1:]]))
        self.ax_map.set_title(title)
        self.ax_found.set_xlim(0, max(20.0, 1.05 * float(res.distance)))
        self.fig.canvas.draw_idle()


class Explorer:
    """Sliders and menus around :func:`explore_episode` and :class:`ExplorerView`, on ``scene``: a
    :class:`Scene` or a spec as ``--scene`` takes it (``"scene2"``, ``"my.json"``, ``"random:1"``)."""

    def __init__(self, scene: Scene | str = "scene1", settings: Settings | None = None, fig=None):
        import ipywidgets as w

        self.scene = one_scene(scene) if isinstance(scene, str) else check_scene(scene)  # a name, a JSON file, ...
        self.settings = settings or Settings()
        self.view = ExplorerView(self.scene, fig)
        self.latencies: list[float] = []
        self.result: EpisodeResult | None = None
        self._cache: dict[Settings, EpisodeResult] = {}  # settings already seen redraw at once
        self._syncing = False
        s, d = self.settings, Settings()  # the controls start at the defaults, then move to s
        style = {"description_width": "110px"}
        lay = w.Layout(width="340px")

        def menu(options, value, description):
            return w.Dropdown(options=options, value=value, description=description, style=style, layout=lay)

        def slider(value, lo, hi, step, label):
            return w.FloatSlider(value=value, min=lo, max=hi, step=step, description=label, style=style, layout=lay)

        self.controls = {
            "alpha": w.SelectionSlider(
                options=[(f"{x:g}", x) for x in sorted({*ALPHAS, s.alpha})],
                value=s.alpha,
                description="alpha",
                style=style,
                layout=lay,
            ),
            "b_lo": slider(d.b_lo, 0.5, 0.9, 0.05, "b_lo"),
            "b_hi": slider(d.b_hi, 0.8, 0.99, 0.01, "b_hi"),
            "spacing": menu([("3 m", 3.0), ("6 m", 6.0), ("9 m", 9.0)], d.spacing, "grid spacing"),
            "sensors": menu(list(SENSOR_LABELS.items()), d.sensors, "sensors"),
            "travel": menu(
                [
                    ("eq. (6)", "none"),
                    (f"gain x exp(-{TRAVEL_LAMBDA:g} d)", "exp"),
                    (f"gain / (d + {TRAVEL_D0:g} m)", "relative"),
                ],
                d.travel,
                "travel cost",
            ),
            "horizon": menu([("1 (eq. 6, myopic)", 1), ("2 waypoints", 2), ("3 waypoints", 3)], d.horizon, "horizon"),
            "sonar_reach": slider(d.sonar_reach, 4.0, SONAR_RANGE, 2.0, "sonar reach (m)"),
            "sonar_temperature": menu(
                [("the paper's", 0.0), *((f"T = {t:g}", t) for t in SWEEP_TEMPERATURES)], d.sonar_temperature, "sonar T"
            ),
            "world": menu([(name, name) for name in worlds.names()], d.world, "world"),
        }
        for name, c in self.controls.items():  # s checked as set() checks a change
            value = getattr(s, name)
            offered = _offered(c, value)
            if offered is not None:
                raise ValueError(f"settings.{name} must be {offered} (the explorer's control), got {value!r}")
            c.value = value
        self.status = w.HTML()
        for name, c in self.controls.items():
            c.observe(lambda ch, n=name: self._on_control(n, ch["new"]), names="value")
            c.add_class(f"litterlab-{name.replace('_', '-')}")
        self.status.add_class("litterlab-status")
        # Play the search: a slider over the episode's legs and a play button that steps it, so
        # a class watches the map fill in and the planner turn (jslink: it runs in the browser).
        self.leg = w.IntSlider(value=0, min=0, max=0, description="leg", style=style, layout=lay)
        self.play = w.Play(value=0, min=0, max=0, step=1, interval=600, description="play the search")
        w.jslink((self.play, "value"), (self.leg, "value"))
        self.leg.observe(lambda ch: self._show_leg(ch["new"]), names="value")
        self.leg.add_class("litterlab-leg")
        self.play.add_class("litterlab-play")
        canvas = self.view.fig.canvas
        # With ipympl (``%matplotlib widget``) the canvas is itself a widget and redraws live;
        # with the inline backend the figure is shown once, as it stood, below the cell.
        parts = [w.HBox([w.VBox([*self.controls.values(), w.HBox([self.play, self.leg])]), self.status])]
        if isinstance(canvas, w.DOMWidget):
            canvas.add_class("litterlab-figure")
            canvas.header_visible = False
            parts.append(canvas)
        self.widget = w.VBox(parts)
        self.result = self._run()

    def set(self, **changes) -> EpisodeResult | None:
        """Change settings as the controls would, and move the controls to match.

        A value no control offers (``alpha=-1``, a reach past the slider's end) raises one
        ``ValueError`` and changes nothing; settings the controls allow but the search refuses
        (``b_lo`` above ``b_hi``) are reported in the status line and return None.
        """
        for name, value in changes.items():
            offered = _offered(self.controls[name], value) if name in self.controls else None
            if offered is not None:
                raise ValueError(f"{name} must be {offered} (the explorer's {name} control), got {value!r}")
        self.settings = replace(self.settings, **changes)
        self._syncing = True
        try:
            for name, value in changes.items():
                if name in self.controls and self.controls[name].value != value:
                    self.controls[name].value = value
        finally:
            self._syncing = False
        return self._run()

    def _show_leg(self, leg: int) -> None:
        """Redraw the current episode as it stood after ``leg`` (the play control's frame)."""
        if not self._syncing and self.result is not None:
            self.view.show(self.result, leg)

    def _on_control(self, name: str, value) -> None:
        if not self._syncing:
            self.set(**{name: value})

    def _run(self) -> EpisodeResult | None:
        t = time.perf_counter()
        try:
            res = self._cache.get(self.settings) or explore_episode(self.scene, self.settings)
        except ValueError as e:
            self.status.value = f"<b style='color:#b00'>{e}</b>"
            return None
        self._cache[self.settings] = res
        t_ep = time.perf_counter() - t
        self.result = res
        last = max(len(res.leg_samples) - 1, 0)
        self._syncing = True  # move the replay controls to the end without drawing twice
        try:
            self.play.max = self.leg.max = last
            self.play.value = self.leg.value = last
        finally:
            self._syncing = False
        self.view.show(res)
        dt = time.perf_counter() - t
        self.latencies.append(dt)
        self.status.value = f"<b>{summary(res)}</b><br>episode {t_ep * 1e3:.0f} ms + redraw {(dt - t_ep) * 1e3:.0f} ms"
        self.result = res
        return res


def _offered(control, value) -> str | None:
    """What ``control`` offers, if ``value`` is not among it (None if it is): a menu's or a
    selection slider's values, a slider's range (which would silently clamp it)."""
    if hasattr(control, "options"):
        values = [v for _, v in control.options]
        return None if value in values else f"one of {values}"
    ok = isinstance(value, int | float) and control.min <= value <= control.max
    return None if ok else f"in [{control.min:g}, {control.max:g}]"
