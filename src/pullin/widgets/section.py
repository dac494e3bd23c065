"""The Poincare section explorer (Figs. 2 and 4): sliders, click-to-launch, nT overlays."""

from __future__ import annotations

import html

import ipywidgets as widgets
import numpy as np

from ..fates import Fate
from ..integrate.ensemble import section_orbits
from ..model import Params
from ..orbits.shooting import (
    OrbitNotFound,
    PeriodicOrbit,
    equilibrium_guesses,
    find_orbit,
    find_orbits,
    recurrence_period,
)
from ..orbits.symmetric import symmetric_orbits
from .base import Explorer, Recent, model_sliders, orbit_marker, slider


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
        self._orbit_cache = Recent()
        controls = model_sliders(params, ranges)
        controls["periods"] = slider("periods", periods, 10, 3000, 10, integer=True)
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
                (line,) = self.ax.plot(*orbit.points.T, ls="none", zorder=4, **orbit_marker(orbit))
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
