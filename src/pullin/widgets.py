"""Explorers for JupyterLab: sliders, clicks and a zoom box over the package's own kernels.

Each explorer is an ipywidgets box (``.widget``; displaying the explorer displays it) around an
ipympl canvas, a live matplotlib figure whose clicks and drags reach matplotlib's event
handlers. A control change schedules a redraw through a ``Debouncer``: while the user keeps
moving a slider, each new value cancels the redraw still pending, and only the last one runs.
The numerics are the package's (``scan``, ``section_orbits``, ``basins``, ``orbits``,
``bounds``); numba compiles each kernel once per machine (its cache), so after the first draw a
redraw at the default sizes costs well under a second (``make bench`` prints it).

- ``SectionExplorer``: the Poincare section; a click launches an orbit, T and nT orbits overlay.
- ``MapExplorer``: amplitude or basin map at low resolution; a zoom box recomputes a sub-region.
- ``BoundsExplorer``: which theorem or lemma of sections 2-3 applies, and the simulated outcome.
"""

from __future__ import annotations

import asyncio
import html
import math
import time
import warnings
from collections import OrderedDict
from collections.abc import Callable

import ipywidgets as widgets
import matplotlib as mpl
import numpy as np
from matplotlib import colormaps
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.widgets import RectangleSelector

from . import bounds
from .basins import attractor, basins, discover
from .integrate import Fate, scan, section_orbits, trajectory
from .model import Params
from .orbits import (
    OrbitNotFound,
    PeriodicOrbit,
    equilibrium_guesses,
    find_orbit,
    find_orbits,
    recurrence_period,
    symmetric_orbits,
)
from .plotting import FATE_COLORS, STYLE, basin_colors

# importing ipympl switches pyplot to its backend; the explorers make their own canvases, so
# keep the user's (Agg in batch, inline in a notebook)
_backend = mpl.rcParams["backend"]
from ipympl.backend_nbagg import Canvas, FigureManager  # noqa: E402

mpl.use(_backend)

DEBOUNCE_SECONDS = 0.15  # quiet time after the last control change before a redraw
MODEL_RANGES = {  # slider (min, max, step) of each model parameter, in display order
    "omega": (0.8, 1.8, 0.005),
    "c": (0.0, 0.02, 0.0001),
    "alpha": (0.0, 3.0, 0.05),
    "Vd": (-0.6, 0.6, 0.005),
    "f": (0.0, 0.8, 0.005),
}


class _Recent(OrderedDict):
    """A dict that keeps only the ``size`` most recently stored entries (per-parameter caches
    of an explorer, which would otherwise grow with every slider value)."""

    def __init__(self, size: int = 32) -> None:
        super().__init__()
        self.size = size

    def __setitem__(self, key, value) -> None:
        super().__setitem__(key, value)
        self.move_to_end(key)
        while len(self) > self.size:
            self.popitem(last=False)


class Debouncer:
    """Calls ``action()`` once the calls have stopped for ``delay`` seconds.

    Inside a running asyncio loop (the Jupyter kernel) each call cancels the pending one and
    schedules a new one with ``loop.call_later``; slider events that queued up behind a long
    redraw therefore coalesce into one redraw. Without a running loop (scripts, tests) it calls
    at once. An exception in a scheduled call goes to ``on_error``, since nothing else would
    see it."""

    def __init__(self, action: Callable[[], None], delay: float, on_error: Callable) -> None:
        if not delay >= 0:
            raise ValueError(f"delay = {delay} is out of range: delay >= 0 seconds")
        self.action, self.delay, self.on_error = action, delay, on_error
        self._pending: asyncio.TimerHandle | None = None

    def __call__(self, *_) -> None:
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            self.action()
            return
        if self._pending is not None:
            self._pending.cancel()
        self._pending = loop.call_later(self.delay, self._fire)

    @property
    def pending(self) -> bool:
        return self._pending is not None

    def _fire(self) -> None:
        self._pending = None
        try:
            self.action()
        except Exception as err:  # a callback of the event loop: report, don't lose it
            self.on_error(err)


def _slider(name: str, value: float, low: float, high: float, step: float, integer=False):
    if not low <= value <= high:
        raise ValueError(
            f"{name} = {value} is out of range of its slider: {low} <= {name} <= {high}"
        )
    kind = widgets.IntSlider if integer else widgets.FloatSlider
    options = {} if integer else {"readout_format": ".4g"}
    slider = kind(
        value=value,
        min=low,
        max=high,
        step=step,
        description=name,
        continuous_update=False,
        style={"description_width": "5em"},
        layout=widgets.Layout(width="22em"),
        **options,
    )
    slider.add_class(f"pullin-{name}")
    return slider


def _model_sliders(params: Params, ranges: dict | None) -> dict:
    """A slider for each model parameter of ``MODEL_RANGES`` (``ranges`` overrides spans)."""
    spans = {**MODEL_RANGES, **(ranges or {})}
    return {n: _slider(n, getattr(params, n), *spans[n]) for n in MODEL_RANGES}


def _figure(figsize: tuple[float, float], ncols: int = 1):
    """A matplotlib figure on an ipympl canvas (a widget), in the project's style."""
    with warnings.catch_warnings():  # ipympl 0.10 passes traitlets an argument it deprecates
        warnings.filterwarnings(
            "ignore", r"Passing unrecognized arguments to super\(Toolbar\)", DeprecationWarning
        )
        fig = Figure(figsize=figsize, dpi=STYLE["figure.dpi"], layout="constrained")
        canvas = Canvas(fig)
        FigureManager(canvas, 0)
    canvas.header_visible = False
    canvas.toolbar_position = "left"
    axes = [fig.add_subplot(1, ncols, k + 1) for k in range(ncols)]
    return fig, canvas, axes


class Explorer:
    """The frame of an explorer: controls, a canvas, a status line and the redraw cycle.

    Subclasses implement ``draw() -> str`` (compute, update the artists, return the status
    text). ``refresh()`` runs it now; a control change runs it debounced. ``redraw_seconds`` is
    the cost of the last redraw, ``redraws`` counts them."""

    def __init__(self, controls: dict, figsize, *, ncols: int = 1, extra=(), delay=None) -> None:
        self.controls = controls
        self.figure, self.canvas, self.axes = _figure(figsize, ncols)
        self.status = widgets.HTML()
        self.status.add_class("pullin-status")
        self.redraws = 0
        self.redraw_seconds = math.nan
        self.error: str | None = None
        delay = DEBOUNCE_SECONDS if delay is None else delay
        self.debouncer = Debouncer(self.refresh, delay, self._show_error)
        for control in controls.values():
            control.observe(self.debouncer, names="value")
        rows = list(controls.values()) + list(extra)
        panel = widgets.GridBox(
            rows, layout=widgets.Layout(grid_template_columns="repeat(3, 23em)")
        )
        self.widget = widgets.VBox([panel, self.canvas, self.status])

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def value(self, name: str):
        return self.controls[name].value

    @property
    def params(self) -> Params:
        """The model parameters the sliders show."""
        return Params(**{name: self.value(name) for name in MODEL_RANGES})

    def draw(self) -> str:
        raise NotImplementedError

    def refresh(self) -> None:
        """Recompute and redraw now; a ValueError or OrbitNotFound (parameters the model
        rejects) is shown in the status line instead of the plot."""
        start = time.perf_counter()
        try:
            text = self.draw()
            self.error = None
        except (ValueError, OrbitNotFound) as err:
            self._show_error(err)
            return
        self.canvas.draw_idle()
        self.redraws += 1
        self.redraw_seconds = time.perf_counter() - start
        self.status.value = f"{text} <span style='color:#777'>· redraw #{self.redraws}: " + (
            f"{self.redraw_seconds:.2f} s</span>"
        )

    def _show_error(self, err: BaseException) -> None:
        self.error = f"{type(err).__name__}: {err}"
        self.status.value = f"<b style='color:#b00'>{html.escape(self.error)}</b>"


def _orbit_marker(orbit: PeriodicOrbit) -> dict:
    if orbit.stable:
        return {"marker": "o", "mfc": "k", "mec": "w", "ms": 6}
    return {"marker": "x", "mec": "k", "ms": 6, "mew": 1.5}


class SectionExplorer(Explorer):
    """The Poincare section t = 0 mod T (Figs. 2 and 4) for any model parameters.

    ``seeds`` initial conditions on v = 0 across ``x_range`` are iterated ``periods`` times;
    bounded orbits are drawn, pulled-in ones counted. A click on the section launches an orbit
    from that point (``launch``) and reports its fate and, when it has settled on a periodic
    orbit, that orbit's period and kind. The nT orbits chosen in "overlay" are found by
    ``orbits.symmetric_orbits`` at c = 0 and continued to c > 0 by Newton (``find_orbit``)."""

    def __init__(
        self,
        params: Params,
        *,
        x_range: tuple[float, float] = (-0.45, 0.6),
        seeds: int = 40,
        periods: int = 300,
        overlay: tuple[int, ...] = (1, 3),
        steps_per_period: int = 128,
        ranges: dict | None = None,
        max_launched: int = 4,
        delay: float | None = None,
    ) -> None:
        if not (x_range[0] < x_range[1] < 1):
            raise ValueError(f"x_range = {x_range} is out of range: x_min < x_max < 1")
        if seeds < 1 or max_launched < 1:
            raise ValueError(f"seeds = {seeds}, max_launched = {max_launched}: both >= 1")
        self.x_range, self.seeds, self.N = x_range, int(seeds), int(steps_per_period)
        self.max_launched = int(max_launched)
        self.launched: list[tuple[float, float]] = []
        self.launch_reports: list[str] = []
        self._orbit_cache = _Recent()
        controls = _model_sliders(params, ranges)
        controls["periods"] = _slider("periods", periods, 10, 3000, 10, integer=True)
        controls["overlay"] = widgets.SelectMultiple(
            options=list(range(1, 21)), value=tuple(overlay), description="overlay nT", rows=3
        )
        controls["overlay"].add_class("pullin-overlay")
        self.clear_button = widgets.Button(description="clear clicks")
        self.clear_button.on_click(lambda _: self.clear_launched())
        super().__init__(controls, (6.4, 5.0), extra=[self.clear_button], delay=delay)
        self.ax = self.axes[0]
        self.ax.set_xlabel("x")
        self.ax.set_ylabel("v = x'")
        self.cloud = self.ax.scatter([], [], s=1.5, linewidths=0, rasterized=True)
        self.launch_artists = self.ax.plot([], [], "o", ms=2.5, color="#d62728", zorder=3)[0]
        self.orbit_artists: list = []
        self.canvas.mpl_connect("button_press_event", self._on_click)
        self.refresh()

    def periodic_orbits(self, params: Params, n: int) -> list[PeriodicOrbit]:
        """The nT orbits near the section's x range (cached per parameters): for n = 1 from
        the averaged equilibria, for n > 1 the symmetric orbits of the c = 0 map, continued
        to ``params.c`` by Newton."""
        key = (params, n)
        if key not in self._orbit_cache:
            conservative = params.replace(c=0.0)
            if n == 1:
                guesses = equilibrium_guesses(params)
            else:
                guesses = [
                    o.points[0]
                    for o in symmetric_orbits(
                        conservative, n, self.x_range, samples=200, steps_per_period=self.N
                    )
                ]
            found = find_orbits(params, n, guesses, steps_per_period=self.N) if len(guesses) else []
            lo, hi = self.x_range
            self._orbit_cache[key] = [
                o for o in found if lo <= o.points[:, 0].max() and o.points[:, 0].min() <= hi
            ]
        return self._orbit_cache[key]

    def launch(self, x: float, v: float) -> None:
        """Launch an orbit from (x, v) (what a click does) and redraw."""
        self.launched = [*self.launched, (float(x), float(v))][-self.max_launched :]
        self.refresh()

    def clear_launched(self) -> None:
        self.launched = []
        self.refresh()

    def _on_click(self, event) -> None:
        mode = getattr(self.canvas.toolbar, "mode", "")
        if event.inaxes is self.ax and event.button == 1 and not str(mode):
            self.launch(event.xdata, event.ydata)

    def _describe(self, params: Params, start, orbit) -> str:
        x, v = start
        head = f"orbit from ({x:.4f}, {v:.4f}): {orbit.fate.name}"
        if orbit.fate != Fate.BOUNDED:
            return f"{head} in period {orbit.exit_period}"
        n = orbit.points.shape[0] - 1
        p = recurrence_period(orbit.points)
        try:
            if p is None:
                raise OrbitNotFound("no recurrence")
            po = find_orbit(params, p, orbit.points[-1], steps_per_period=self.N)
        except OrbitNotFound:
            return f"{head} for {n} periods, not near a periodic orbit of period <= 20"
        return f"{head} for {n} periods, ends near a {po.period}T orbit ({po.kind.name.lower()})"

    def draw(self) -> str:
        params, periods = self.params, self.value("periods")
        x0 = np.linspace(*self.x_range, self.seeds)
        orbits = section_orbits(params, x0, np.zeros_like(x0), periods, steps_per_period=self.N)
        bounded = [o for o in orbits if o.fate == Fate.BOUNDED]
        pts = np.concatenate([o.points for o in bounded]) if bounded else np.empty((0, 2))
        hue = (
            np.concatenate([np.full(len(o.points), i) for i, o in enumerate(bounded)])
            if bounded
            else np.empty(0)
        )
        self.section_points = pts
        self.cloud.set_offsets(pts)
        self.cloud.set_array(hue)
        self.cloud.set_cmap("viridis")
        self.cloud.set_clim(0, max(len(bounded) - 1, 1))
        for artist in self.orbit_artists:
            artist.remove()
        self.orbit_artists = []
        self.overlaid = {}
        for n in self.value("overlay"):
            self.overlaid[n] = self.periodic_orbits(params, n)
            for orbit in self.overlaid[n]:
                (line,) = self.ax.plot(*orbit.points.T, ls="none", zorder=4, **_orbit_marker(orbit))
                self.orbit_artists.append(line)
                self.orbit_artists.append(
                    self.ax.annotate(
                        f"{n}T",
                        orbit.points[0],
                        xytext=(4, 4),
                        textcoords="offset points",
                        fontsize=7,
                    )
                )
        launched = (
            section_orbits(
                params, *np.array(self.launched).reshape(-1, 2).T, periods, steps_per_period=self.N
            )
            if self.launched
            else []
        )
        self.launch_reports = [
            self._describe(params, s, o) for s, o in zip(self.launched, launched, strict=True)
        ]
        lp = np.concatenate([o.points for o in launched]) if launched else np.empty((0, 2))
        self.launch_artists.set_data(lp[:, 0], lp[:, 1])
        everything = np.concatenate([pts, lp]) if len(lp) else pts
        if len(everything):
            pad = 0.05 * (np.ptp(everything, axis=0) + 1e-3)
            self.ax.set_xlim(everything[:, 0].min() - pad[0], everything[:, 0].max() + pad[0])
            self.ax.set_ylim(everything[:, 1].min() - pad[1], everything[:, 1].max() + pad[1])
        self.ax.set_title(
            f"omega = {params.omega:.4g}, c = {params.c:.4g}: {len(bounded)} of {self.seeds} "
            f"seeds bounded for {periods} periods"
        )
        kinds = "; ".join(
            f"{n}T: " + (", ".join(o.kind.name.lower() for o in found) or "none found")
            for n, found in self.overlaid.items()
        )
        parts = [f"{len(bounded)}/{self.seeds} seeds bounded", kinds, *self.launch_reports[-1:]]
        return " · ".join(html.escape(p) for p in parts if p)


class MapExplorer(Explorer):
    """The amplitude map (Fig. 3: max |x| of each bounded trajectory) or the basin map (Fig. 7:
    the attractor each initial condition settles on) on a ``resolution``^2 grid.

    Drag a box on the map to recompute that sub-region at ``zoom_resolution``; "full view"
    returns. Basins need attractors: the stable T orbits continued from the averaged equilibria,
    plus any stable orbit up to 20T that ``basins.discover`` finds among the trajectories still
    unsettled on a coarse pass (cached per parameters). At c = 0 the map preserves area and has
    no attractor: every bounded trajectory stays UNSETTLED."""

    QUANTITIES = ("amplitude", "basins")

    def __init__(
        self,
        params: Params,
        *,
        x_range: tuple[float, float] = (-0.4, 0.55),
        v_range: tuple[float, float] = (-0.4, 0.4),
        resolution: int = 64,
        zoom_resolution: int = 96,
        periods: int = 200,
        quantity: str = "amplitude",
        steps_per_period: int = 128,
        ranges: dict | None = None,
        delay: float | None = None,
    ) -> None:
        if quantity not in self.QUANTITIES:
            raise ValueError(f"quantity = {quantity!r} is unknown: choose one of {self.QUANTITIES}")
        self._check_region(x_range, v_range)
        if not 8 <= zoom_resolution <= 512:
            raise ValueError(f"zoom_resolution = {zoom_resolution} is out of range: 8 to 512")
        self.full = (tuple(map(float, x_range)), tuple(map(float, v_range)))
        self.region = self.full
        self.zoom_resolution, self.N = int(zoom_resolution), int(steps_per_period)
        self._attractor_cache = _Recent()
        controls = _model_sliders(params, ranges)
        controls["periods"] = _slider("periods", periods, 10, 5000, 10, integer=True)
        controls["resolution"] = _slider("resolution", resolution, 8, 256, 8, integer=True)
        controls["quantity"] = widgets.ToggleButtons(options=self.QUANTITIES, value=quantity)
        controls["quantity"].add_class("pullin-quantity")
        self.reset_button = widgets.Button(description="full view")
        self.reset_button.on_click(lambda _: self.reset())
        super().__init__(controls, (6.4, 5.0), extra=[self.reset_button], delay=delay)
        self.ax = self.axes[0]
        self.ax.set_xlabel("x(0)")
        self.ax.set_ylabel("x'(0)")
        self.image = self.ax.imshow(
            np.zeros((2, 2)), origin="lower", aspect="auto", interpolation="nearest"
        )
        self.colorbar = self.figure.colorbar(self.image, ax=self.ax)
        self.selector = RectangleSelector(
            self.ax,
            self._on_select,
            button=[1],
            useblit=False,
            interactive=False,
            spancoords="data",
            props={"edgecolor": "#d62728", "fill": False, "linewidth": 1.2},
        )
        self.refresh()

    @staticmethod
    def _check_region(x_range, v_range) -> None:
        (x_lo, x_hi), (v_lo, v_hi) = x_range, v_range
        if not (x_lo < x_hi < 1 and v_lo < v_hi):
            raise ValueError(
                f"region x_range = {tuple(x_range)}, v_range = {tuple(v_range)} is out of range: "
                "x_min < x_max < 1 and v_min < v_max"
            )

    @property
    def resolution(self) -> int:
        return self.value("resolution") if self.region == self.full else self.zoom_resolution

    def zoom(self, x_range, v_range) -> None:
        """Recompute the sub-region x_range x v_range at ``zoom_resolution`` (what a box does)."""
        self._check_region(x_range, v_range)
        self.region = (tuple(map(float, x_range)), tuple(map(float, v_range)))
        self.refresh()

    def reset(self) -> None:
        self.region = self.full
        self.refresh()

    def _on_select(self, press, release) -> None:
        xs = sorted((press.xdata, release.xdata))
        vs = sorted((press.ydata, release.ydata))
        if xs[1] - xs[0] > 0 and vs[1] - vs[0] > 0:
            self.zoom(xs, vs)

    def attractors(self, params: Params) -> list:
        """The attractors of ``params`` for the basin map (cached)."""
        if params not in self._attractor_cache:
            found = []
            if params.c > 0:
                T_orbits = find_orbits(
                    params, 1, equilibrium_guesses(params), steps_per_period=self.N
                )
                found = [attractor("T", o) for o in T_orbits if o.stable][:1]
                (xl, xh), (vl, vh) = self.full
                X, V = np.meshgrid(np.linspace(xl, xh, 24), np.linspace(vl, vh, 24))
                coarse = basins(params, X, V, found, self.value("periods"), steps_per_period=self.N)
                found += discover(params, coarse, found, samples=12)
            self._attractor_cache[params] = found
        return self._attractor_cache[params]

    def draw(self) -> str:
        params, periods, n = self.params, self.value("periods"), self.resolution
        (xl, xh), (vl, vh) = self.region
        X, V = np.meshgrid(np.linspace(xl, xh, n), np.linspace(vl, vh, n))
        if self.value("quantity") == "amplitude":
            res = scan(params, X, V, periods, steps_per_period=self.N)
            data = np.where(res.fate == Fate.BOUNDED, res.amplitude, np.nan)
            self.fractions = {f.name: res.fraction(f) for f in Fate}
            self.image.set_cmap(colormaps["viridis"].with_extremes(bad="white"))
            finite = data[np.isfinite(data)]
            self.image.set_clim(*(finite.min(), finite.max()) if finite.size else (0, 1))
            self.colorbar.set_ticks(np.linspace(*self.image.get_clim(), 5))
            self.colorbar.set_label("max |x| (white: pulls in or escapes)")
            self.names = ()
        else:
            res = basins(params, X, V, self.attractors(params), periods, steps_per_period=self.N)
            data = res.label
            self.fractions = res.fractions()
            self.names = res.names
            self.image.set_cmap(ListedColormap(basin_colors(res.names)))
            self.image.set_clim(-0.5, len(res.names) - 0.5)
            self.colorbar.set_ticks(range(len(res.names)), labels=res.names)
            self.colorbar.set_label("settles on (white: pull-in)")
        self.data = data
        self.image.set_data(data)
        self.image.set_extent((xl, xh, vl, vh))
        self.ax.set_xlim(xl, xh)
        self.ax.set_ylim(vl, vh)
        zoomed = " (zoomed)" if self.region != self.full else ""
        self.ax.set_title(
            f"{self.value('quantity')}, omega = {params.omega:.4g}, c = {params.c:.4g}, "
            f"{periods} periods, {n}x{n}{zoomed}"
        )
        shares = ", ".join(f"{k} {v:.3f}" for k, v in self.fractions.items() if v > 0)
        return html.escape(
            f"x in [{xl:.4g}, {xh:.4g}], x' in [{vl:.4g}, {vh:.4g}], {n}x{n}: {shares}"
        )


class BoundsExplorer(Explorer):
    """Sections 2-3 at a glance for V = lambda (1 + delta cos omega t): which theorem or lemma
    applies (``bounds.findings``), the (alpha, lambda) plane at the current delta with the
    thresholds of Theorem 3.1 (V_M^2 = A_alpha), SKNW19 (delta = 0) and the pull-in lemma, and
    x(t) simulated from (x0, x'0) with its fate."""

    def __init__(
        self,
        *,
        alpha: float = 0.5,
        lam: float = 0.3,
        delta: float = 0.3,
        omega: float = 1.3,
        c: float = 0.0,
        x0: float = 0.0,
        v0: float = 0.0,
        periods: int = 30,
        alpha_max: float = 3.0,
        steps_per_period: int = 128,
        delay: float | None = None,
    ) -> None:
        controls = {
            "lambda": _slider("lambda", lam, 0.005, 1.5, 0.005),
            "delta": _slider("delta", delta, 0.0, 0.99, 0.01),
            "alpha": _slider("alpha", alpha, 0.0, alpha_max, 0.01),
            "omega": _slider("omega", omega, 0.1, 3.0, 0.01),
            "c": _slider("c", c, 0.0, 0.5, 0.001),
            "x0": _slider("x0", x0, -0.5, 0.99, 0.01),
            "v0": _slider("v0", v0, -0.5, 0.5, 0.01),
            "periods": _slider("periods", periods, 1, 500, 1, integer=True),
        }
        self.alpha_grid = np.linspace(0.0, alpha_max, 121)
        # the delta-free parts of the thresholds, once: sqrt(A_alpha) and SKNW19's lambda
        self._sqrt_a_alpha = np.sqrt([bounds.a_alpha(a) for a in self.alpha_grid])
        self._sknw19 = np.sqrt([bounds.sknw19_lambda_squared(a) for a in self.alpha_grid])
        self.N = int(steps_per_period)
        self.table = widgets.HTML()
        self.table.add_class("pullin-findings")
        super().__init__(controls, (9.0, 3.6), ncols=2, delay=delay)
        self.widget.children = (*self.widget.children, self.table)
        self.plane, self.motion = self.axes
        self.refresh()

    @property
    def params(self) -> Params:
        v = self.value
        return Params.from_lambda_delta(v("alpha"), v("lambda"), v("delta"), v("omega"), v("c"))

    def draw(self) -> str:
        p, x0, v0, periods = self.params, self.value("x0"), self.value("v0"), self.value("periods")
        delta = self.value("delta")
        self.findings = bounds.findings(p, x0, v0)
        fate = Fate(int(scan(p, [x0], [v0], periods, steps_per_period=self.N).fate[0]))
        self.fate = fate
        a = self.alpha_grid
        static = self._sqrt_a_alpha / (1 + delta)
        lemma = np.sqrt(1 + a) / (1 - delta)
        ax = self.plane
        ax.clear()
        ax.plot(a, static, color=FATE_COLORS[Fate.BOUNDED], label=r"Thm 3.1: $V_M^2 = A_\alpha$")
        ax.plot(a, self._sknw19, "--", color="#555", lw=1, label=r"SKNW19 ($\delta = 0$)")
        ax.plot(a, lemma, color=FATE_COLORS[Fate.PULL_IN], label="pull-in lemma")
        ax.plot([p.alpha], [p.lam], "o", ms=8, mec="k", color=FATE_COLORS[fate], label=fate.name)
        ax.set_ylim(0, max(1.15 * lemma[0], 1.1 * p.lam, 0.5))
        ax.set_xlabel(r"$\alpha$")
        ax.set_ylabel(r"$\lambda$")
        ax.set_title(rf"$\delta$ = {delta:.2f}: thresholds in the ($\alpha$, $\lambda$) plane")
        ax.legend(loc="best", fontsize=7)
        t, x, _ = trajectory(p, x0, v0, periods, steps_per_period=self.N)
        self.motion_data = (t, x)
        ax = self.motion
        ax.clear()
        ax.plot(t / p.period, x, lw=0.8, color=FATE_COLORS[fate])
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel("t / T")
        ax.set_ylabel("x(t)")
        ax.set_title(f"from ({x0:.2f}, {v0:.2f}): {fate.name} within {periods} periods")
        rows = "".join(
            f"<tr><td>{html.escape(f.result)}</td><td>{'applies' if f.applies else '-'}</td>"
            f"<td>{html.escape(f.conclusion)}</td></tr>"
            for f in self.findings
        )
        self.table.value = f"<table>{rows}</table>"
        applied = [f.result for f in self.findings if f.applies]
        return html.escape(
            f"simulated: {fate.name}; proved here: {', '.join(applied) or 'nothing'}"
        )
