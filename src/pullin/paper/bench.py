"""``make bench``: every speed claim of the project, measured in one run and printed as ratios
against a baseline measured in the same run (these machines are shared and noisy).

1. ``scan`` against a plain numba RK4 loop, parallel over trajectories as the engine is, at
   equal accuracy per period (the worst one-period error over a sample of orbit points, both
   measured here against DOP853), and against SciPy's solve_ivp (DOP853) on a sample,
   extrapolated. Workload (issue 2): a 100 x 100 grid over Fig. 3's domain (-0.4, 0.55) x
   (-0.4, 0.4) at (alpha, Vd, f, omega, c) = (0.5, 0.01, 0.3, 1.3, 0), 500 periods.
2. The basin mapper with early termination against the full horizon (labels must agree), and
   the two-stage capture against capture in the inner ellipses only (the previous release's
   rule): wall time and the mean periods to capture.
3. The safety atlas on 1 and 2 dask workers (the scaling once written to figures/).
4. What a slider change costs in each explorer.
5. Fig. 3's map with the early termination of regular starts (``scan(stop_regular=True)``)
   against the full horizon: wall, CPU and trajectory-period ratios, the worst amplitude
   difference of a stopped start (must be <= 1e-3) and the fates (must all agree).
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time

import numba
import numpy as np

from ..basins import AttractorMapper
from ..fates import Fate, fate_rule
from ..integrate import scan
from ..model import Params
from ..reference import dop853_fate, dop853_sections, rk4_fates

FLOOR_RK4, FLOOR_SCIPY, FLOOR_FRACTION = 5.0, 1000.0, 0.005
SECTION4 = Params(alpha=0.5, Vd=0.01, f=0.3, omega=1.3, c=0.0)


def one_period_error(steps: int, rk4: bool, sample: int = 24) -> float:
    """The worst one-period error of the map, over ``sample`` points of section-4 orbits,
    against DOP853 at rtol 1e-13: for scan at ``steps`` per period, or the RK4 loop."""
    p = SECTION4
    starts = np.array([[0.1, 0.0], [0.3, 0.1], [-0.2, 0.2], [0.03, 0.0]])
    pts = np.concatenate([dop853_sections(p, x, v, sample // 4 - 1) for x, v in starts])
    ref = np.array([dop853_sections(p, x, v, 1, rtol=1e-13, atol=1e-15)[-1] for x, v in pts])
    if rk4:
        got = np.array([_rk4_state(p, x, v, steps) for x, v in pts])
    else:
        res = scan(p, pts[:, 0], pts[:, 1], 1, steps_per_period=steps)
        got = np.column_stack([res.x, res.v])
    return float(np.abs(got - ref).max())


def _rk4_state(p: Params, x: float, v: float, steps: int) -> tuple[float, float]:
    """One RK4 period from (x, v), in plain Python (the state, for the accuracy comparison)."""
    from ..reference import rhs

    field, h, z, t = rhs(p), p.period / steps, np.array([x, v]), 0.0
    for _ in range(steps):
        k1 = field(t, z)
        k2 = field(t + h / 2, z + h / 2 * k1)
        k3 = field(t + h / 2, z + h / 2 * k2)
        k4 = field(t + h, z + h * k3)
        z, t = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + h
    return float(z[0]), float(z[1])


def scan_bench(grid: int, periods: int, N: int, N_rk4: int, scipy_sample: int) -> bool:
    p = SECTION4
    xg, vg = np.meshgrid(np.linspace(-0.4, 0.55, grid), np.linspace(-0.4, 0.4, grid))
    x0, v0 = xg.ravel(), vg.ravel()
    n = x0.size
    rule = fate_rule(p).packed()
    args = (p.period, p.alpha, p.cubic, p.c, p.Vd, p.f, p.omega, rule)
    scan(p, x0[:4], v0[:4], 1, steps_per_period=N)  # compile (or load from cache)
    rk4_fates(x0[:2], v0[:2], 1, N_rk4, *args)
    err_scan, err_rk4 = one_period_error(N, False), one_period_error(N_rk4, True)

    t0 = time.perf_counter()
    res = scan(p, x0, v0, periods, steps_per_period=N, progress=False)
    t_scan = time.perf_counter() - t0
    t0 = time.perf_counter()
    rk_fate, rk_steps = rk4_fates(x0, v0, periods, N_rk4, *args)
    t_rk4 = time.perf_counter() - t0
    rng = np.random.default_rng(20261214)
    sample = rng.choice(n, size=scipy_sample, replace=False)
    rule_obj = fate_rule(p)
    t0 = time.perf_counter()
    sp_fate = np.array(
        [
            dop853_fate(p, x0[i], v0[i], periods, rule_obj.pull_in_x, rule_obj.escape_x)[0]
            for i in sample
        ]
    )
    t_scipy = (time.perf_counter() - t0) * n / sample.size

    frac_scan, frac_rk4 = res.bounded_fraction, float(np.mean(rk_fate == Fate.BOUNDED))
    work = n * periods * N
    print(
        f"1. workload: {grid}x{grid} grid, {periods} periods; {numba.get_num_threads()} threads "
        "for scan and for RK4 (parallel over trajectories), DOP853 serial"
    )
    print(
        f"   equal accuracy per period (worst one-period error over 24 orbit points, against "
        f"DOP853): scan N = {N}: {err_scan:.2e}; RK4 N = {N_rk4}: {err_rk4:.2e}"
    )
    print(f"   {'method':<36}{'wall s':>9}{'ns/traj-step':>14}{'bounded':>10}")
    for name, t, fr, steps in (
        (f"scan (s6 splitting, N = {N})", t_scan, frac_scan, N),
        (f"numba RK4 loop, parallel (N = {N_rk4})", t_rk4, frac_rk4, N_rk4),
        (
            f"scipy DOP853 (x{n // sample.size} from {sample.size})",
            t_scipy,
            np.mean(sp_fate == 0),
            N,
        ),
    ):
        print(f"   {name:<36}{t:>9.2f}{t / (n * periods * steps) * 1e9:>14.2f}{fr:>10.4f}")
    r_rk4, r_sp = t_rk4 / t_scan, t_scipy / t_scan
    print(
        f"   scan is {r_rk4:.1f}x the parallel RK4 loop at equal accuracy (floor {FLOOR_RK4:g}x) "
        f"and {r_sp:.0f}x scipy (floor {FLOOR_SCIPY:g}x); RK4 took "
        f"{rk_steps.sum() / (n * periods * N_rk4):.3f} of its full-horizon steps; "
        f"{work / t_scan / 1e9:.2f} G trajectory-steps/s"
    )
    print(f"   bounded fraction: scan {frac_scan:.4f}, RK4 {frac_rk4:.4f}")
    return (
        r_rk4 >= FLOOR_RK4
        and r_sp >= FLOOR_SCIPY
        and abs(frac_scan - frac_rk4) <= FLOOR_FRACTION
        and err_scan <= err_rk4
    )


def basin_bench(grid: int, periods: int, N: int) -> bool:
    """Fig. 7's workload (c = 1e-3): labels with early termination against the same mapper with
    every bounded trajectory run to the full horizon, and against capture in the inner
    ellipses only (outer radius = inner radius); the labels must agree."""
    p = SECTION4.replace(c=1e-3)
    early = AttractorMapper(p, periods, discover=0, steps_per_period=N)
    full = AttractorMapper(
        p, periods, attractors=early.attractors, discover=0, early=False, steps_per_period=N
    )
    inner = [dataclasses.replace(a, outer_radius=a.radius) for a in early.attractors]
    one_stage = AttractorMapper(p, periods, attractors=inner, discover=0, steps_per_period=N)
    xg, vg = np.meshgrid(np.linspace(-0.41, 0.55, grid), np.linspace(-0.41, 0.41, grid))
    early.basins_of_attraction(xg[:1, :4], vg[:1, :4])  # warm up
    t0 = time.perf_counter()
    a = early.basins_of_attraction(xg, vg, progress=False)
    t_early = time.perf_counter() - t0
    t0 = time.perf_counter()
    b = full.basins_of_attraction(xg, vg, progress=False)
    t_full = time.perf_counter() - t0
    t0 = time.perf_counter()
    o = one_stage.basins_of_attraction(xg, vg, progress=False)
    t_one = time.perf_counter() - t0
    agree = float(np.mean((a.label == b.label) & (a.label == o.label)))
    radii = ", ".join(f"{x.name} {x.radius:.2e}" for x in early.attractors)
    print(
        f"2. basins ({grid}x{grid}, {periods} periods, c = 1e-3, N = {N}; capture radii {radii}): "
        f"early termination {t_early:.2f} s, full horizon {t_full:.2f} s: {t_full / t_early:.2f}x, "
        f"{b.work_periods / a.work_periods:.2f}x fewer trajectory-periods\n"
        f"   capture: inner ellipses only {t_one:.2f} s, mean periods to capture "
        f"{o.mean_settle_period:.0f}; two-stage {t_early:.2f} s, {a.mean_settle_period:.0f}: "
        f"{t_one / t_early:.2f}x; labels agree (all three) {agree:.2%}"
    )
    return agree == 1.0 and t_full > t_early and t_one > t_early


def atlas_bench(tiles: int = 16) -> bool:
    """The dask atlas on 1 and 2 workers, with numba's default threads per task and with one."""
    from ..atlas import AtlasSpec, safety_atlas

    spec = AtlasSpec(0.5, 0.01, 0.0, (-0.41, 0.55), (-0.41, 0.41), 50, 500)
    omegas, fs = np.linspace(1.1, 1.45, 2), np.linspace(0.05, 0.45, tiles // 2)
    print(f"3. safety atlas, {tiles} tiles of 50^2 starts x 500 periods (cluster start included):")
    for threads in (None, 1):
        walls = []
        for workers in (1, 2):
            with tempfile.TemporaryDirectory() as tmp:
                t0 = time.perf_counter()
                safety_atlas(spec, omegas, fs, tmp, n_workers=workers, threads_per_task=threads)
                walls.append(time.perf_counter() - t0)
        label = "all" if threads is None else threads
        print(
            f"   numba threads per task {label}: 1 worker {walls[0]:.2f} s, 2 workers "
            f"{walls[1]:.2f} s, speed-up {walls[0] / walls[1]:.2f}x"
        )
    return True


def widget_bench(budget: float = 1.0) -> bool:
    """What a slider change costs in each explorer at its default sizes (``pullin.widgets``):
    the redraw (compute + artists) plus rendering the canvas, median and worst of five new
    values after the first draw; and a burst of ten slider events inside the debounce delay,
    which must cost one redraw."""
    import asyncio

    from ..widgets import DEBOUNCE_SECONDS, BoundsExplorer, MapExplorer, SectionExplorer

    p = SECTION4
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
    print(f"4. explorer redraw after a slider change (budget {budget:g} s; compute + render):")
    for name, make, control in cases:
        t0 = time.perf_counter()
        ex = make()
        first = time.perf_counter() - t0
        slider = ex.controls[control]
        costs = []
        for k in range(1, 6):
            t0 = time.perf_counter()
            step = getattr(slider, "step", 0.005) or 0.005
            slider.value = slider.value + (step * 2 if k % 2 else -step)
            ex.canvas.draw()
            costs.append(time.perf_counter() - t0)
        median, worst = float(np.median(costs)), max(costs)
        ok &= worst <= budget
        print(
            f"   {name:<40} first draw {first:5.2f} s, redraw median {median:5.3f} s, "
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
    print(f"   10 slider events within {DEBOUNCE_SECONDS} s: {bursts} redraw(s) (debounced)")
    return ok and bursts == 1


def early_bench(grid: int, periods: int, N: int) -> bool:
    """Fig. 3's workload (c = 0) with and without the early termination of regular starts."""
    from ..chaos import compare_early_termination

    compare_early_termination(SECTION4, 8, 300, steps_per_period=N)  # warm up
    check = compare_early_termination(SECTION4, grid, periods, steps_per_period=N)
    print(f"5. early termination of regular starts (Fig. 3's domain, N = {N}): {check.summary()}")
    return check.wrong_fates == 0 and check.over_tolerance == 0 and check.others_identical


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, default=100)
    ap.add_argument("--periods", type=int, default=500)
    ap.add_argument("--steps", type=int, default=64)
    ap.add_argument("--rk4-steps", type=int, default=100)
    ap.add_argument("--scipy-sample", type=int, default=16)
    ap.add_argument("--basin-periods", type=int, default=4000)
    ap.add_argument("--early-periods", type=int, default=5000)
    ap.add_argument(
        "--skip", nargs="*", default=[], choices=["scan", "basins", "atlas", "widgets", "early"]
    )
    args = ap.parse_args(argv)
    ok = True
    if "scan" not in args.skip:
        ok &= scan_bench(args.grid, args.periods, args.steps, args.rk4_steps, args.scipy_sample)
    if "basins" not in args.skip:
        ok &= basin_bench(args.grid, args.basin_periods, args.steps)
    if "early" not in args.skip:
        ok &= early_bench(args.grid, args.early_periods, args.steps)
    if "atlas" not in args.skip:
        ok &= atlas_bench()
    if "widgets" not in args.skip:
        ok &= widget_bench()
    print("bench floors met" if ok else "BENCH FLOORS NOT MET")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
