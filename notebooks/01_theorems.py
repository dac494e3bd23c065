# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python (pullin)
#     language: python
#     name: pullin
# ---

# %% [markdown]
# # Section 2 and 3.2: Theorem 2.1 for three restoring forces, the lemma T >= pi, the pull-in lemma
#
# Reproduces the analytic half of Kadyrov et al. for a general spring and checks each statement
# with the engine:
#
# * **Theorem 2.1** (existence / non-existence of T-periodic solutions of
#   x'' + C x' + h(x) = V(t)^2/(1-x)^2) for a linear spring h = x, the graphene spring
#   h = x(1 - alpha|x|) and a hardening cubic h = x + k x^3, over a sweep of the voltage
#   V = lambda (1 + delta cos omega t). Where a solution must exist we find T-periodic orbits by
#   shooting (Newton on P(z) = z); where none can, we check that every initial condition pulls in.
# * **Lemma (eq. T_pi)**: a positive periodic solution from rest has period T >= pi.
# * **Pull-in lemma**: lambda > sqrt(1 + alpha)/(1 - delta) forces pull-in, drawn against the
#   pull-in voltage found by simulation from rest.

# %% tags=["parameters"]
params_file: str = ""  # YAML file papermill ran this notebook from ("" when run by hand)
figure_dir: str = "../build/figures/interactive"  # where figures and tables are written
interactive: bool = True  # run the explorer cell at the end (false in every params file)
omega: float = 1.3  # forcing frequency omega of V(t), lambda (1 + delta cos omega t)
delta: float = 0.3  # V_ac / V_dc in the Theorem 2.1 sweep
alpha: float = 0.5  # graphene nonlinearity alpha in h(x), x (1 - alpha |x|)
cubic: float = 1.0  # hardening coefficient k in h(x), x + k x^3
lam_max: float = 0.8  # largest lambda of the Theorem 2.1 sweep
lam_points: int = 24  # voltages per restoring force in the sweep
grid_points: int = 21  # initial conditions per axis for the pull-in checks
periods: int = 200  # simulation horizon in forcing periods
orbit_guesses: int = 25  # Newton starting points (x0, 0) for T-periodic orbits
alphas_period: list[float] = [0.0, 0.5, 3.0]  # alpha values of the period-lemma figure
period_points: int = 40  # voltages per alpha in the period-lemma figure
deltas: list[float] = [0.0, 0.2, 0.4, 0.6, 0.8]  # delta values of the pull-in lemma figure
c_small: float = 0.01  # the small damping of the simulated pull-in voltage

# %%
import math

import matplotlib.pyplot as plt
import numpy as np

import pullin
from pullin import Fate, Params, scan
from pullin.bounds import (
    Verdict,
    a_alpha,
    free_period,
    pull_in_sufficient_lambda,
    sknw19_lambda_squared,
    theorem_2_1,
)
from pullin.integrate import stroboscopic_map
from pullin.notebook import Outputs, check_parameters
from pullin.orbits import equilibrium_guesses, find_orbits
from pullin.plotting import FATE_COLORS, apply_style
from pullin.thresholds import pull_in_voltage

cfg = check_parameters(
    globals(),
    ranges={
        "omega": (0.05, 20.0),
        "delta": (0.0, 0.99),
        "alpha": (0.0, 50.0),
        "cubic": (0.0, 100.0),
        "lam_max": (0.01, 5.0),
        "lam_points": (2, 2000),
        "grid_points": (2, 500),
        "periods": (1, 100_000),
        "orbit_guesses": (1, 1000),
        "alphas_period": (0.0, 50.0),
        "period_points": (2, 2000),
        "deltas": (0.0, 0.99),
        "c_small": (1e-6, 1.0),
    },
)
apply_style()
out = Outputs(
    cfg.figure_dir,
    "01_theorems",
    figures=["theorem21_verdicts", "free_period_lemma", "pull_in_lemma"],
    tables=["theorem21_checks", "free_period_lemma", "pull_in_lemma"],
)
print("pullin", pullin.__version__, "| params:", cfg.params_file or "defaults")

# %% [markdown]
# ## Theorem 2.1 on three restoring forces
#
# For each force and voltage the theorem gives a verdict from the roots of
# h(x)(1-x)^2 = V_M^2 on [0, 1) (the constant *lower solutions* x_l) and of
# h(x)(1-x)^2 = V_m^2 on (-inf, 1) (the constant *upper solutions* x_u >= x_l). Its proof
# (De Coster-Habets) places a T-periodic solution between x_l and x_u. We search T-periodic
# orbits by Newton from `orbit_guesses` points on v = 0, record each one's range of x(t), and
# check whether one lies in [x_l, x_u]; Newton also starts from the equilibria of the averaged
# field (`equilibrium_guesses`), from which the T orbits continue, and uses multiple shooting, so
# that it converges to the strongly unstable orbit near the hilltop of the potential (Floquet
# multipliers up to ~1e5). Where the theorem says *none*, every initial condition of
# a grid over (-0.5, 0.9) x (-0.5, 0.5) must pull in.

# %%
forces = {
    "linear": dict(alpha=0.0, cubic=0.0),
    "graphene": dict(alpha=cfg.alpha, cubic=0.0),
    "hardening cubic": dict(alpha=0.0, cubic=cfg.cubic),
}
lams = np.linspace(cfg.lam_max / cfg.lam_points, cfg.lam_max, cfg.lam_points)
X0, V0 = np.meshgrid(
    np.linspace(-0.5, 0.9, cfg.grid_points), np.linspace(-0.5, 0.5, cfg.grid_points)
)
rows = []
for name, spring in forces.items():
    for lam in lams:
        p = Params.from_lambda_delta(lam=lam, delta=cfg.delta, omega=cfg.omega, **spring)
        th = theorem_2_1(p.restoring_force, p.V_min, p.V_max)
        grid_guesses = np.column_stack(
            [np.linspace(-0.5, 0.98, cfg.orbit_guesses), np.zeros(cfg.orbit_guesses)]
        )
        guesses = np.vstack([equilibrium_guesses(p), grid_guesses])
        orbits = find_orbits(p, 1, guesses)
        # the theorem's interval: smallest lower solution, first upper solution above it
        x_l = th.upper_roots[0] if th.upper_roots.size else math.nan
        above = th.lower_roots[th.lower_roots >= x_l] if th.upper_roots.size else []
        x_u = above[0] if len(above) else math.nan

        def in_interval(found, x_l=x_l, x_u=x_u):
            out = []
            for o in found:
                _, xt, _ = o.path()
                out.append((xt.min(), xt.max(), o.kind.name, o.steps_per_period))
            return out, [r for r in out if x_l - 1e-9 <= r[0] and r[1] <= x_u + 1e-9]

        ranges, inside = in_interval(orbits)
        if th.verdict is Verdict.EXISTS and not inside:
            # a hilltop saddle within ~3 % of the plate (multipliers 1e20-1e40) needs finer
            # steps and segments: retry from the averaged equilibria at N = 1024
            fine = find_orbits(
                p, 1, equilibrium_guesses(p), steps_per_period=1024, segments_per_period=128
            )
            more, inside = in_interval(fine)
            ranges += [r for r in more if r in inside]
        pulled = scan(p, X0, V0, cfg.periods).fraction(Fate.PULL_IN)
        rows.append(
            dict(
                force=name,
                lam=lam,
                verdict=th.verdict.name,
                x_lower=x_l,
                x_upper=x_u,
                orbits=len(ranges),
                orbit_in_interval=inside[0] if inside else None,
                ranges=ranges,
                pull_in_fraction=pulled,
            )
        )

# %% [markdown]
# The checks the theorem implies, over the whole sweep:

# %%
exists = [r for r in rows if r["verdict"] == "EXISTS"]
none = [r for r in rows if r["verdict"] == "NONE"]
inconclusive = [r for r in rows if r["verdict"] == "INCONCLUSIVE"]
print(
    f"EXISTS: {len(exists)} cases, a T-periodic orbit found in every one: "
    f"{all(r['orbits'] > 0 for r in exists)}; one inside [x_l, x_u]: "
    f"{sum(r['orbit_in_interval'] is not None for r in exists)} of {len(exists)}"
)
print(
    f"NONE: {len(none)} cases, smallest pull-in fraction "
    f"{min((r['pull_in_fraction'] for r in none), default=math.nan):.3f}, "
    f"T-periodic orbits found: {sum(r['orbits'] for r in none)}"
)
print(
    f"INCONCLUSIVE: {len(inconclusive)} cases, of which "
    f"{sum(r['orbits'] > 0 for r in inconclusive)} still have a T-periodic orbit"
)
assert all(r["orbit_in_interval"] is not None for r in exists), "no orbit in [x_l, x_u]"
assert all(r["orbits"] == 0 and r["pull_in_fraction"] == 1.0 for r in none)


# %%
def _fmt(v):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else v


out.table(
    "theorem21_checks",
    {
        "force": [r["force"] for r in rows],
        "lam": [r["lam"] for r in rows],
        "delta": [cfg.delta] * len(rows),
        "verdict": [r["verdict"] for r in rows],
        "x_lower": [_fmt(r["x_lower"]) for r in rows],
        "x_upper": [_fmt(r["x_upper"]) for r in rows],
        "T_orbits_found": [r["orbits"] for r in rows],
        "orbit_in_interval_min_x": [
            _fmt(r["orbit_in_interval"] and r["orbit_in_interval"][0]) for r in rows
        ],
        "orbit_in_interval_max_x": [
            _fmt(r["orbit_in_interval"] and r["orbit_in_interval"][1]) for r in rows
        ],
        "orbit_in_interval_steps_per_period": [
            _fmt(r["orbit_in_interval"] and r["orbit_in_interval"][3]) for r in rows
        ],
        "orbit_in_interval_kind": [
            _fmt(r["orbit_in_interval"] and r["orbit_in_interval"][2]) for r in rows
        ],
        "pull_in_fraction": [r["pull_in_fraction"] for r in rows],
    },
)

# %%
verdict_colors = {"EXISTS": "#c6e5c0", "NONE": "#f4c1b0", "INCONCLUSIVE": "#e6e6e6"}
fig, axes = plt.subplots(2, 3, figsize=(10, 5.6), sharex=True, height_ratios=[2, 1])
for col, name in enumerate(forces):
    sub = [r for r in rows if r["force"] == name]
    ax, axp = axes[0, col], axes[1, col]
    step = lams[1] - lams[0]
    for r in sub:
        for a in (ax, axp):
            a.axvspan(
                r["lam"] - step / 2, r["lam"] + step / 2, color=verdict_colors[r["verdict"]], lw=0
            )
    ax.plot(lams, [r["x_lower"] for r in sub], "k-", lw=1.2, label="$x_l$ (root with $V_M$)")
    ax.plot(lams, [r["x_upper"] for r in sub], "k--", lw=1.2, label="$x_u$ (root with $V_m$)")
    for r in sub:
        for lo, hi, kind, _ in r["ranges"]:
            ax.plot(
                [r["lam"]] * 2,
                [lo, hi],
                "-",
                lw=3,
                color="#2a6f97" if kind == "ELLIPTIC" else "#c0392b",
                solid_capstyle="butt",
            )
    ax.set_ylim(-0.6, 1.0)
    ax.set_title(
        f"{name}: h = "
        + {
            "linear": "x",
            "graphene": f"x(1 - {cfg.alpha:g}|x|)",
            "hardening cubic": f"x + {cfg.cubic:g} x$^3$",
        }[name]
    )
    axp.plot(
        lams, [r["pull_in_fraction"] for r in sub], "o-", ms=3, color=FATE_COLORS[Fate.PULL_IN]
    )
    axp.set_xlabel(rf"$\lambda$  ($\delta$ = {cfg.delta:g}, $\omega$ = {cfg.omega:g})")
    axp.set_ylim(-0.05, 1.05)
axes[0, 0].set_ylabel("x of T-periodic orbits\n(blue elliptic, red hyperbolic)")
axes[1, 0].set_ylabel(f"pull-in fraction\n({cfg.grid_points}$^2$ ICs, {cfg.periods} T)")
handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in verdict_colors.values()]
axes[0, 2].legend(
    handles + axes[0, 0].get_legend_handles_labels()[0],
    [f"Theorem 2.1: {k.lower()}" for k in verdict_colors] + ["$x_l$", "$x_u$"],
    loc="upper right",
    fontsize=7,
)
fig.tight_layout()
out.figure(fig, "theorem21_verdicts")

# %% [markdown]
# What the sweep shows:
#
# * **Existence** is confirmed wherever the theorem asserts it. The orbit that the proof's ordered
#   pair x_l <= x_u encloses is usually *not* the stable, elliptic orbit near the rest position
#   (which lies below x_l, the lower solution built with the largest voltage V_M) but the
#   hyperbolic one near the potential's saddle: the table's `orbit_in_interval_kind` says which.
# * **Non-existence** applies only to the linear spring, and there every initial condition pulls
#   in. For the graphene spring the second half of the theorem can never apply: for alpha > 0,
#   h(x)(1-x)^2 ~ alpha x^4 -> +inf as x -> -inf, so h(x)(1-x)^2 = V_m^2 always has a negative
#   root; the hardening cubic tends to -inf there and behaves like the linear spring.
# * Between the two curves the theorem is silent; the simulation shows T-periodic orbits
#   surviving well past the existence bound before every initial condition pulls in.

# %% [markdown]
# ## Lemma (eq. T_pi): positive periodic solutions from rest have T >= pi
#
# At constant voltage (delta = 0, c = 0) the motion from rest is periodic and positive for
# lambda^2 below the SKNW19 bound. Its period follows from the energy integral
# (`pullin.bounds.free_period`, Gauss-Legendre after x = x_max sin^2 theta). The engine checks it:
# with the forcing period set to that period, the stroboscopic map must return the rest state,
# P(0, 0) = (0, 0).

# %%
rows_T = []
for a in cfg.alphas_period:
    lam_top = math.sqrt(sknw19_lambda_squared(a))
    for frac in np.linspace(0.02, 0.995, cfg.period_points):
        lam = frac * lam_top
        T_free = free_period(a, lam)
        p = Params(alpha=a, Vd=lam, f=0.0, omega=2 * math.pi / T_free)
        xs, vs, _ = stroboscopic_map(p, 0.0, 0.0, 1, steps_per_period=512)
        rows_T.append((a, lam, lam / lam_top, T_free, float(np.hypot(xs, vs))))
rows_T = np.array(rows_T)
print(
    f"min period {rows_T[:, 3].min():.6f} (2 pi = {2 * math.pi:.6f}, pi = {math.pi:.6f}); "
    f"largest |P(0,0)| with omega = 2 pi / T: {rows_T[:, 4].max():.2e}"
)
assert rows_T[:, 3].min() >= 2 * math.pi - 1e-9
assert rows_T[:, 4].max() < 1e-6
out.table(
    "free_period_lemma",
    {
        "alpha": rows_T[:, 0],
        "lam": rows_T[:, 1],
        "lam_over_sknw19": rows_T[:, 2],
        "period": rows_T[:, 3],
        "engine_return_error": rows_T[:, 4],
    },
)

# %%
fig, ax = plt.subplots(figsize=(5.2, 3.4))
for a in cfg.alphas_period:
    sel = rows_T[:, 0] == a
    ax.plot(rows_T[sel, 2], rows_T[sel, 3], "-", label=rf"$\alpha$ = {a:g}")
ax.axhline(2 * math.pi, color="k", lw=0.8, ls="--")
ax.axhline(math.pi, color="k", lw=0.8, ls=":")
ax.text(0.02, 2 * math.pi + 0.2, r"$2\pi$ (small oscillations)", fontsize=7)
ax.text(0.02, math.pi + 0.2, r"$\pi$ (the lemma)", fontsize=7)
ax.set_xlabel(r"$\lambda / \lambda_{SKNW19}(\alpha)$")
ax.set_ylabel("period of the motion from rest")
ax.set_ylim(0, None)
ax.legend()
fig.tight_layout()
out.figure(fig, "free_period_lemma")

# %% [markdown]
# The lemma holds, with a factor 2 to spare: the periods start at 2 pi (the linear oscillator)
# and grow without bound at the pull-in voltage. Wirtinger's inequality on [0, T] with
# x(0) = x(T) = 0 is sharp for a half sine wave, but a positive periodic solution from rest
# touches zero tangentially once per period, which is a whole wave: the sharp constant is 2 pi
# for these oscillations.

# %% [markdown]
# ## Pull-in lemma: lambda > sqrt(1 + alpha)/(1 - delta) forces pull-in
#
# Drawn against the pull-in voltage found by simulation from rest (smallest lambda pulling in
# within `periods` periods, `pullin.thresholds.pull_in_voltage`) at c = 0 and c = `c_small`, and
# against Theorem 3.1's existence bound lambda <= sqrt(A_alpha)/(1 + delta). Just above the
# lemma's voltage we check its conclusion on a grid of x(0) >= 0, x'(0) >= 0.

# %%
rows_P = []
for d in cfg.deltas:
    lam_suff = pull_in_sufficient_lambda(cfg.alpha, d)
    sim0 = pull_in_voltage(cfg.alpha, d, cfg.omega, 0.0, periods=cfg.periods, lam_max=lam_suff)
    sim1 = pull_in_voltage(
        cfg.alpha, d, cfg.omega, cfg.c_small, periods=cfg.periods, lam_max=lam_suff
    )
    p = Params.from_lambda_delta(cfg.alpha, 1.001 * lam_suff, d, cfg.omega)
    Xp, Vp = np.meshgrid(np.linspace(0, 0.9, cfg.grid_points), np.linspace(0, 0.5, cfg.grid_points))
    above = scan(p, Xp, Vp, 5)
    rows_P.append(
        (
            d,
            lam_suff,
            sim0,
            sim1,
            math.sqrt(a_alpha(cfg.alpha)) / (1 + d),
            above.fraction(Fate.PULL_IN),
            int(above.exit_period.max()),
        )
    )
rows_P = np.array(rows_P)
assert np.all(rows_P[:, 5] == 1.0), "the pull-in lemma's conclusion failed"
assert np.all(rows_P[:, 2] <= rows_P[:, 1]), "simulated pull-in above the lemma's voltage"
out.table(
    "pull_in_lemma",
    {
        "delta": rows_P[:, 0],
        "lam_sufficient": rows_P[:, 1],
        "lam_pull_in_c0": rows_P[:, 2],
        f"lam_pull_in_c{cfg.c_small:g}": rows_P[:, 3],
        "lam_existence_A_alpha": rows_P[:, 4],
        "pull_in_fraction_above_sufficient": rows_P[:, 5],
        "latest_exit_period": rows_P[:, 6],
    },
)
print("lemma voltage / simulated pull-in voltage:", np.round(rows_P[:, 1] / rows_P[:, 2], 2))

# %%
fig, ax = plt.subplots(figsize=(5.2, 3.6))
dd = np.linspace(0, max(cfg.deltas), 200)
ax.plot(
    dd,
    [pull_in_sufficient_lambda(cfg.alpha, d) for d in dd],
    "k-",
    label=r"pull-in lemma: $\sqrt{1+\alpha}/(1-\delta)$",
)
ax.plot(rows_P[:, 0], rows_P[:, 2], "o-", color=FATE_COLORS[Fate.PULL_IN], label="simulated, c = 0")
ax.plot(
    rows_P[:, 0],
    rows_P[:, 3],
    "s--",
    color="#937860",
    ms=4,
    label=f"simulated, c = {cfg.c_small:g}",
)
ax.plot(
    dd,
    math.sqrt(a_alpha(cfg.alpha)) / (1 + dd),
    "-",
    color=FATE_COLORS[Fate.BOUNDED],
    label=r"Theorem 3.1: $\sqrt{A_\alpha}/(1+\delta)$",
)
ax.set_yscale("log")
ax.set_xlabel(r"$\delta$")
ax.set_ylabel(r"$\lambda$")
ax.set_title(rf"pull-in from rest, $\alpha$ = {cfg.alpha:g}, $\omega$ = {cfg.omega:g}")
ax.legend(fontsize=7)
fig.tight_layout()
out.figure(fig, "pull_in_lemma")

# %% [markdown]
# The lemma is true and far from sharp: it bounds the electrostatic force by its value at x = 0
# and the spring by its largest value on [0, 1], so its voltage lies a factor of several above
# the pull-in voltage that simulation finds from rest.

# %%
manifest = out.finish()
print("\n".join(manifest["files"]))

# %% [markdown]
# ## Explore (interactive sessions only)
#
# The bounds explorer: move lambda, delta and alpha (and omega, c and the initial condition) to
# see which theorem or lemma of sections 2-3 applies and what the simulation does. It runs only
# when `interactive` is true (every params file sets it false).

# %%
if cfg.interactive:
    from IPython.display import display

    from pullin.widgets import BoundsExplorer

    explorer = BoundsExplorer(alpha=cfg.alpha, delta=cfg.delta, omega=cfg.omega)
    display(explorer)
