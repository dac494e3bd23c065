"""The frequency-response explorer (notebook 09): click a point of the response curve to see
that T orbit's x(t), its Floquet multipliers against the unit circle, and its basin."""

from __future__ import annotations

import numpy as np
from ipywidgets import widgets

from ..basins import AttractorMapper, attractor
from ..integrate.flow import trajectory
from ..orbits.response import FrequencyResponse
from ..orbits.shooting import find_orbit
from ..plotting import STABILITY_COLORS
from .base import Explorer, slider


class ResponseExplorer(Explorer):
    """Per damping (a toggle) the frequency response |X_1|(omega) of ``responses`` (the
    ``frequency_response`` results by c, as notebook 09 computes them); a click picks the
    branch point nearest the cursor (in omega and log |X_1|): its orbit x(t) over one period,
    its multipliers with the unit circle, and, if it is stable, its basin on a
    ``resolution``^2 grid over ``periods`` periods (the ``AttractorMapper`` with this orbit
    alone)."""

    def __init__(
        self,
        responses: dict[float, FrequencyResponse],
        *,
        steps_per_period: int = 128,
        x_range: tuple[float, float] = (-0.8, 0.8),
        v_range: tuple[float, float] = (-0.8, 0.8),
        resolution: int = 24,
        periods: int = 300,
        delay: float | None = None,
    ) -> None:
        if not responses:
            raise ValueError("responses is empty: give {c: FrequencyResponse}")
        self.responses = dict(responses)
        self.N = int(steps_per_period)
        self.x_range, self.v_range = tuple(x_range), tuple(v_range)
        self.picked: tuple[int, int] | None = None
        controls = {
            "c": widgets.ToggleButtons(
                options=[(f"c = {c:g}", c) for c in self.responses], description="damping"
            ),
            "resolution": slider("resolution", resolution, 8, 128, 8, integer=True),
            "periods": slider("periods", periods, 10, 5000, 10, integer=True),
        }
        super().__init__(controls, (10.0, 6.0), delay=delay)
        self.figure.clf()  # the frame's one axes replaced by a curve over three panels
        grid = self.figure.add_gridspec(2, 3)
        self.curve_ax = self.figure.add_subplot(grid[0, :])
        self.orbit_ax = self.figure.add_subplot(grid[1, 0])
        self.mult_ax = self.figure.add_subplot(grid[1, 1])
        self.basin_ax = self.figure.add_subplot(grid[1, 2])
        self.canvas.mpl_connect("button_press_event", self._on_click)
        self.refresh()

    def _points(self):
        fr = self.responses[self.value("c")]
        return [(i, j, b) for i, b in enumerate(fr.branches) for j in range(len(b.branch))]

    def _on_click(self, event) -> None:
        if event.inaxes is not self.curve_ax or event.xdata is None:
            return
        self.pick(event.xdata, event.ydata)

    def pick(self, omega: float, harmonic: float) -> None:
        """Select the branch point nearest (omega, |X_1|) and redraw."""
        fr = self.responses[self.value("c")]
        best, dist = None, np.inf
        for i, b in enumerate(fr.branches):
            d = np.hypot(
                (b.branch.values - omega) / 0.05, np.log10(np.maximum(b.harmonic, 1e-12) / harmonic)
            )
            j = int(np.argmin(d))
            if d[j] < dist:
                best, dist = (i, j), d[j]
        self.picked = best
        self.refresh()

    def draw(self) -> str:
        fr = self.responses[self.value("c")]
        ax = self.curve_ax
        ax.clear()
        for b in fr.branches:
            st = b.branch.stable
            for on, style in ((True, "-"), (False, "--")):
                ax.plot(b.branch.values, np.where(st == on, b.harmonic, np.nan), style,
                        color=STABILITY_COLORS[on], lw=1.0)  # fmt: skip
        for e in fr.events:
            ax.axvline(e.value, color="#d62728" if e.kind == "PD" else "#1f77b4", lw=0.5)
        ax.set_yscale("log")
        ax.set_xlabel(r"$\omega$")
        ax.set_ylabel(r"$|X_1|$")
        for a in (self.orbit_ax, self.mult_ax, self.basin_ax):
            a.clear()
        theta = np.linspace(0, 2 * np.pi, 200)
        self.mult_ax.plot(np.cos(theta), np.sin(theta), "k-", lw=0.5)
        self.mult_ax.set_aspect("equal")
        self.mult_ax.set_title("multipliers", fontsize=8)
        if self.picked is None or self.picked[0] >= len(fr.branches):
            return "click a point of the curve"
        i, j = self.picked
        b = fr.branches[i]
        br = b.branch
        params = br.params_at(j)
        ax.plot(br.values[j], b.harmonic[j], "o", color="#d62728", ms=6)
        path = trajectory(params, *br.points[j], 1, steps_per_period=self.N)
        self.orbit_ax.plot(path.t, path.x, "k-", lw=0.8)
        self.orbit_ax.set_xlabel("t")
        self.orbit_ax.set_ylabel("x")
        mu = br.multipliers[j]
        self.mult_ax.plot(mu.real, mu.imag, "x", color="#d62728", ms=7)
        text = (
            f"branch {i}, omega = {br.values[j]:.6f}, |X1| = {b.harmonic[j]:.4g}, "
            f"{br.kinds[j].name.lower()}, multipliers {np.round(mu, 5).tolist()}"
        )
        if not br.stable[j]:
            self.basin_ax.set_title("unstable: no basin", fontsize=8)
            return text
        orbit = find_orbit(params, 1, br.points[j], steps_per_period=self.N)
        mapper = AttractorMapper(
            params, int(self.value("periods")), attractors=[attractor("T", orbit)], discover=0,
            steps_per_period=self.N,
        )  # fmt: skip
        n = int(self.value("resolution"))
        X, V = np.meshgrid(np.linspace(*self.x_range, n), np.linspace(*self.v_range, n))
        res = mapper.basins_of_attraction(X, V)
        self.basin_ax.imshow(
            res.mask("T"), origin="lower", extent=(*self.x_range, *self.v_range), aspect="auto",
            cmap="Greens",
        )  # fmt: skip
        self.basin_ax.plot(*orbit.points[0], "ko", ms=4)
        self.basin_ax.set_title(f"T basin: {res.mask('T').mean():.2f} of the grid", fontsize=8)
        return text
