"""``make bench``: the same ensemble timed three ways in one run, reported as ratios, and the
basin workload with and without early termination.

Workload (issue 2): a 100 x 100 grid over (-0.4, 0.55) x (-0.4, 0.4) at (alpha, Vd, f, omega, c)
= (0.5, 0.01, 0.3, 1.3, 0) for 500 periods. ``scan`` (all cores) against a plain numba RK4 loop
(one trajectory at a time, cos() in the right-hand side, the same steps per period, the same
stopping rules) on the whole grid, and SciPy's solve_ivp DOP853 on a sample, extrapolated.
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

from ..basins import AttractorMapper
from ..fates import Fate, fate_rule
from ..integrate import DEFAULT_STEPS_PER_PERIOD, scan
from ..model import Params
from ..reference import dop853_fate, rk4_fates

FLOOR_RK4, FLOOR_SCIPY, FLOOR_FRACTION = 15.0, 1000.0, 0.005


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, default=100)
    ap.add_argument("--periods", type=int, default=500)
    ap.add_argument("--steps", type=int, default=DEFAULT_STEPS_PER_PERIOD)
    ap.add_argument("--scipy-sample", type=int, default=16)
    ap.add_argument("--basin-periods", type=int, default=4000)
    args = ap.parse_args(argv)
    p = Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3, c=0.0)
    xg, vg = np.meshgrid(np.linspace(-0.4, 0.55, args.grid), np.linspace(-0.4, 0.4, args.grid))
    x0, v0 = xg.ravel(), vg.ravel()
    n, P, N = x0.size, args.periods, args.steps
    pull_x, esc_x = fate_thresholds(p)
    work = n * P * N  # trajectory-steps of the grid at full horizon

    scan(p, x0[:4], v0[:4], 1, steps_per_period=N)  # compile (or load from cache)
    rk4_fates(
        x0[:2], v0[:2], 1, N, p.period, p.alpha, p.cubic, p.c, p.Vd, p.f, p.omega, pull_x, esc_x
    )

    t0 = time.perf_counter()
    res = scan(p, x0, v0, P, steps_per_period=N, progress=False)
    t_scan = time.perf_counter() - t0

    t0 = time.perf_counter()
    rk_fate, rk_steps = rk4_fates(
        x0, v0, P, N, p.period, p.alpha, p.cubic, p.c, p.Vd, p.f, p.omega, pull_x, esc_x
    )
    t_rk4 = time.perf_counter() - t0

    rng = np.random.default_rng(20261214)
    sample = rng.choice(n, size=args.scipy_sample, replace=False)
    t0 = time.perf_counter()
    sp_fate = np.array([dop853_fate(p, x0[i], v0[i], P, pull_x, esc_x)[0] for i in sample])
    t_scipy = (time.perf_counter() - t0) * n / sample.size

    frac_scan = res.bounded_fraction
    frac_rk4 = float(np.mean(rk_fate == Fate.BOUNDED))
    frac_sp = float(np.mean(sp_fate == Fate.BOUNDED))
    agree_sp = float(np.mean(sp_fate == res.fate.ravel()[sample]))
    r_rk4, r_sp = t_rk4 / t_scan, t_scipy / t_scan
    ok = r_rk4 >= FLOOR_RK4 and r_sp >= FLOOR_SCIPY and abs(frac_scan - frac_rk4) <= FLOOR_FRACTION

    print(
        f"workload: {args.grid}x{args.grid} grid, {P} periods, {N} steps/period, "
        f"{numba.get_num_threads()} threads for scan; RK4 and DOP853 serial"
    )
    print(f"{'method':<34}{'wall s':>10}{'ns/traj-step':>14}{'bounded':>10}")
    rows = [
        ("scan (bm4 splitting, tiles)", t_scan, frac_scan),
        ("plain numba RK4 loop", t_rk4, frac_rk4),
        (f"scipy DOP853 (x{n // sample.size} from {sample.size})", t_scipy, frac_sp),
    ]
    for name, t, fr in rows:
        print(f"{name:<34}{t:>10.2f}{t / work * 1e9:>14.2f}{fr:>10.4f}")
    print(
        f"steps actually taken: scan and RK4 stop at the fate; RK4 took "
        f"{rk_steps.sum() / work:.3f} of the full-horizon steps"
    )
    print(
        f"speed-up of scan: {r_rk4:.1f}x the RK4 loop (floor {FLOOR_RK4:g}x), "
        f"{r_sp:.0f}x scipy (floor {FLOOR_SCIPY:g}x)"
    )
    print(
        f"bounded fraction: scan {frac_scan:.4f}, RK4 {frac_rk4:.4f} (|diff| "
        f"{abs(frac_scan - frac_rk4):.4f}, floor {FLOOR_FRACTION}); labels on the scipy "
        f"sample agree {agree_sp:.1%}"
    )
    ok &= basin_bench(args.grid, args.basin_periods, N)
    ok &= widget_bench()
    print("bench floors met" if ok else "BENCH FLOORS NOT MET")
    return 0 if ok else 1


def basin_bench(grid: int, periods: int, N: int) -> bool:
    """Fig. 7's workload (c = 1e-3): labels with early termination against the same basins with
    every bounded trajectory run to the full horizon; the labels must agree."""

    p = Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3, c=1e-3)
    atts = [
        attractor("T", find_orbit(p, 1, (0.03, 0.0))),
        attractor("3T", find_orbit(p, 3, (-0.23, 0.0))),
    ]
    xg, vg = np.meshgrid(np.linspace(-0.41, 0.55, grid), np.linspace(-0.41, 0.41, grid))
    basins(p, xg[:1, :4], vg[:1, :4], atts, 5, steps_per_period=N)  # warm up
    t0 = time.perf_counter()
    early = basins(p, xg, vg, atts, periods, steps_per_period=N, progress=False)
    t_early = time.perf_counter() - t0
    t0 = time.perf_counter()
    full = basins(p, xg, vg, atts, periods, steps_per_period=N, early=False, progress=False)
    t_full = time.perf_counter() - t0
    agree = float(np.mean(early.label == full.label))
    print(
        f"basins ({grid}x{grid}, {periods} periods, c = 1e-3): early termination "
        f"{t_early:.2f} s, full horizon {t_full:.2f} s: {t_full / t_early:.2f}x, "
        f"{full.work_periods / early.work_periods:.2f}x fewer trajectory-periods; "
        f"labels agree {agree:.2%}; fractions {early.fractions()}"
    )
    return agree == 1.0 and t_full > t_early


def widget_bench(budget: float = 1.0) -> bool:
    """What a slider change costs in each explorer at its default sizes (``pullin.widgets``):
    the redraw (compute + artists) plus rendering the canvas, median and worst of five new
    values after the first draw; and a burst of ten slider events inside the debounce delay,
    which must cost one redraw."""
    import asyncio

    from .widgets import DEBOUNCE_SECONDS, BoundsExplorer, MapExplorer, SectionExplorer

    p = Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3, c=0.0)
    cases = [
        ("section (40 seeds, 300 periods)", lambda: SectionExplorer(p), "omega"),
        ("amplitude map (64^2, 200 periods)", lambda: MapExplorer(p), "omega"),
        (
            "basin map (64^2, 600 periods, c 0.005)",
            lambda: MapExplorer(p.replace(c=0.005), quantity="basins", periods=600),
            "omega",
        ),
        ("bounds (30 periods)", BoundsExplorer, "lambda"),
    ]
    ok = True
    print(f"explorer redraw after a slider change (budget {budget:g} s; compute + render):")
    for name, make, control in cases:
        t0 = time.perf_counter()
        ex = make()
        first = time.perf_counter() - t0
        slider = ex.controls[control]
        costs = []
        for k in range(1, 6):
            t0 = time.perf_counter()
            slider.value = slider.value + (slider.step * 2 if k % 2 else -slider.step)
            ex.canvas.draw()
            costs.append(time.perf_counter() - t0)
        median, worst = float(np.median(costs)), max(costs)
        ok &= worst <= budget
        print(
            f"  {name:<40} first draw {first:5.2f} s, redraw median {median:5.3f} s, "
            f"worst {worst:5.3f} s: {budget / worst:5.1f}x inside the budget"
        )

    ex = SectionExplorer(p)
    before = ex.redraws

    async def burst():
        for k in range(10):
            ex.controls["omega"].value = 1.3 + 0.005 * (k + 1)
            await asyncio.sleep(DEBOUNCE_SECONDS / 20)
        await asyncio.sleep(3 * DEBOUNCE_SECONDS + 1)

    asyncio.run(burst())
    bursts = ex.redraws - before
    print(f"  10 slider events within {DEBOUNCE_SECONDS} s: {bursts} redraw(s) (debounced)")
    return ok and bursts == 1


if __name__ == "__main__":
    raise SystemExit(main())
