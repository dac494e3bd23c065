"""The map explorer: the amplitude map (Fig. 3) or the basin map (Fig. 7), with a zoom box."""

from __future__ import annotations

import html

import ipywidgets as widgets
import numpy as np

from matplotlib import colormaps
from matplotlib.colors import ListedColormap
from matplotlib.widgets import RectangleSelector

from ..basins import AttractorMapper
from ..fates import Fate
from ..integrate.ensemble import scan
from ..model import Params
from ..paper.plotting import basin_colors
from .base import Explorer, Recent, model_sliders, slider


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
        self._attractor_cache = Recent()
        controls = model_sliders(params, ranges)
        controls["periods"] = slider("periods", periods, 10, 5000, 10, integer=True)
        controls["resolution"] = slider("resolution", resolution, 8, 256, 8, integer=True)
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

    def mapper(self, params: Params) -> AttractorMapper:
        """The basin mapper of ``params`` (cached): the central T orbit and any stable orbit up
        to 20T that discovery finds on a coarse 24^2 pass; no attractor at c = 0."""
        key = (params, self.value("periods"))
        if key not in self._attractor_cache:
            mapper = AttractorMapper(
                params,
                self.value("periods"),
                seed_periods=(),
                discover=12,
                steps_per_period=self.N,
            )
            if params.c > 0:
                (xl, xh), (vl, vh) = self.full
                X, V = np.meshgrid(np.linspace(xl, xh, 24), np.linspace(vl, vh, 24))
                mapper.basins_of_attraction(X, V)
            mapper.discover = 0
            self._attractor_cache[key] = mapper
        return self._attractor_cache[key]

    def attractors(self, params: Params) -> list:
        """The attractors of ``params`` for the basin map."""
        return self.mapper(params).attractors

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
            res = self.mapper(params).basins_of_attraction(X, V)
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
