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
# # Section 3.2: the graphene oscillator's bounds (Theorem 3.1, SKNW19, Lemmas 3.2-3.3)
#
# For x'' + c x' + x - alpha x|x| = V(t)^2/(1-x)^2 with V = lambda (1 + delta cos omega t):
#
# * **Theorem 3.1**: A_alpha (eq. 3.3) in closed form against a numerical maximisation of
#   (x - alpha x|x|)(1-x)^2, and its limit 4/27 as alpha -> 0+.
# * **SKNW19**: the constant-voltage dynamic pull-in bound quoted after it, against the pull-in
#   voltage from rest found by bisection on simulations.
# * **Lemmas 3.2 and 3.3** (upper and lower amplitude bounds) evaluated on computed T-periodic
#   solutions over a sweep of (lambda, delta). The printed Lemma 3.3 is not what its proof gives;
#   we show both and which one the computed solutions obey.
# * **Operational diagrams** in the (alpha, lambda) and (delta, lambda) planes: the existence
#   curve of Theorem 3.1, the SKNW19 curve, the pull-in lemma's curve and the simulated pull-in
#   boundary from rest at c = 0 and a small c.

# %% tags=["parameters"]
params_file: str = ""  # YAML file papermill ran this notebook from ("" when run by hand)
figure_dir: str = "../build/figures/interactive"  # where figures and tables are written
interactive: bool = True  # run the explorer cell at the end (false in every params file)
omega: float = 1.3  # forcing frequency omega of V(t)
alpha: float = 0.5  # graphene nonlinearity of the (delta, lambda) diagram and lemma sweep
alpha_points: int = 40  # alpha values of the A_alpha, SKNW19 and (alpha, lambda) figures
alpha_max: float = 3.0  # largest alpha of the (alpha, lambda) diagram
lemma_c: float = 0.05  # damping of the lemma sweep (Lemma 3.3 needs c > 0)
lemma_lams: int = 8  # voltages of the lemma sweep, up to the Theorem 3.1 bound
lemma_deltas: list[float] = [0.1, 0.3, 0.5, 0.7, 0.9]  # delta values of the lemma sweep
lemma_alphas: list[float] = [0.1, 0.2, 0.5, 1.5, 3.0]  # alpha values of the Lemma 3.3 check
diagram_delta: float = 0.3  # delta of the second (alpha, lambda) diagram
diagram_deltas: int = 30  # delta values of the (delta, lambda) diagram
diagram_lams: int = 60  # lambda values of the fate maps from rest
periods: int = 200  # simulation horizon in forcing periods
pull_in_grid: int = 120  # voltages of the first-pull-in search before bisection
c_small: float = 0.01  # the small damping of the simulated boundary

# %%
import math

import matplotlib.pyplot as plt
import numpy as np

from pullin import Fate, Params
from pullin.bounds import (
    a_alpha,
    pull_in_sufficient_lambda,
    range_bound,
    sknw19_lambda_squared,
    upper_amplitude_bound,
)
from pullin.notebook import Outputs, check_parameters
from pullin.orbits import OrbitNotFound, equilibrium_guesses, find_orbit
from pullin.plotting import FATE_COLORS, apply_style
from pullin.reference import max_graphene_product
from pullin.thresholds import fates_from_rest, pull_in_voltage

cfg = check_parameters(
    globals(),
    ranges={
        "omega": (0.05, 20.0),
        "alpha": (0.0, 50.0),
        "alpha_points": (2, 2000),
        "alpha_max": (0.01, 50.0),
        "lemma_c": (1e-4, 10.0),
        "lemma_lams": (1, 1000),
        "lemma_deltas": (0.0, 0.99),
        "lemma_alphas": (1e-3, 50.0),
        "diagram_delta": (0.0, 0.99),
        "diagram_deltas": (2, 1000),
        "diagram_lams": (2, 2000),
        "periods": (1, 100_000),
        "pull_in_grid": (2, 10_000),
        "c_small": (1e-6, 1.0),
    },
)
apply_style()
out = Outputs(
    cfg.figure_dir,
    "02_graphene_bounds",
    figures=["a_alpha", "sknw19_pull_in", "amplitude_lemmas", "operational_diagrams"],
    tables=["a_alpha", "sknw19_pull_in", "amplitude_lemmas", "operational_boundaries"],
)

# %% [markdown]
# ## Theorem 3.1: A_alpha
#
# `pullin.bounds.a_alpha` evaluates eq. (3.3) without its cancellations (the printed form divides
# by alpha^3 and loses all digits as alpha -> 0). The check is a bounded scalar maximisation of
# f(x) = (x - alpha x|x|)(1-x)^2 on [0, min(1, 1/alpha)] (`pullin.reference`).

# %%
alphas = np.concatenate([[0.0], np.geomspace(1e-4, 20.0, cfg.alpha_points)])
A_closed = np.array([a_alpha(a) for a in alphas])
A_numeric = np.array([max_graphene_product(a) for a in alphas])


def printed_a_alpha(a):
    """Eq. (3.3) exactly as printed."""
    mu = math.sqrt(4 * a * a - 4 * a + 9)
    return (2 * a + 3 - mu) * (5 - 2 * a + mu) * (6 * a - 3 + mu) ** 2 / (4096 * a**3)


A_printed = np.array([printed_a_alpha(a) if a > 0 else math.nan for a in alphas])
rel = np.abs(A_closed / A_numeric - 1)
print(f"closed form vs maximisation: largest relative difference {rel.max():.1e}")
print(f"alpha = 0: A = {A_closed[0]:.15f}, 4/27 = {4 / 27:.15f}")
assert rel.max() < 1e-9 and abs(A_closed[0] - 4 / 27) < 1e-15
out.table(
    "a_alpha",
    {
        "alpha": alphas,
        "A_alpha_closed_form": A_closed,
        "A_alpha_maximisation": A_numeric,
        "relative_difference": rel,
        "A_alpha_printed_eq_3_3": [("" if math.isnan(v) else v) for v in A_printed],
    },
    fmt=".15g",
)

# %%
fig, (ax, axr) = plt.subplots(1, 2, figsize=(8, 3.2))
ax.semilogx(alphas[1:], A_closed[1:], "-", label="closed form (eq. 3.3)")
ax.semilogx(alphas[1:], A_numeric[1:], ".", ms=4, label="numerical maximisation")
ax.axhline(4 / 27, color="k", ls=":", lw=0.8)
ax.text(2e-4, 4 / 27 + 0.003, "4/27 (linear spring)", fontsize=7)
ax.set_xlabel(r"$\alpha$")
ax.set_ylabel(r"$A_\alpha$")
ax.legend()
axr.loglog(alphas[1:], np.maximum(rel[1:], 1e-17), ".-", label="ours vs maximisation")
printed_rel = np.abs(A_printed[1:] / A_numeric[1:] - 1)
axr.loglog(alphas[1:], np.maximum(printed_rel, 1e-17), "x", ms=4, label="printed eq. 3.3")
axr.set_xlabel(r"$\alpha$")
axr.set_ylabel("relative difference")
axr.legend()
fig.tight_layout()
out.figure(fig, "a_alpha")

# %% [markdown]
# ## SKNW19: the dynamic pull-in voltage at constant voltage
#
# With delta = 0 and c = 0 the motion from rest stays bounded iff lambda^2 is below the SKNW19
# value, which is the largest q(x) = (x/2 - alpha x^2/3)(1 - x) (energy turning point). We find
# the same threshold by bisection on simulated fates from rest. Theorem 3.1's static bound
# A_alpha is larger: a static equilibrium exists there, but the plate released from rest
# overshoots it and pulls in.

# %%
alphas_s = np.linspace(0.0, cfg.alpha_max, cfg.alpha_points)
sknw = np.array([sknw19_lambda_squared(a) for a in alphas_s])
sim = np.array(
    [
        pull_in_voltage(a, 0.0, cfg.omega, periods=20, lam_max=0.6, grid=60, rtol=1e-11) ** 2
        for a in alphas_s
    ]
)
static = np.array([a_alpha(a) for a in alphas_s])
print(
    f"simulated vs SKNW19 lambda^2: largest relative difference {np.abs(sim / sknw - 1).max():.1e}"
)
print(f"dynamic / static: {np.min(sknw / static):.3f} .. {np.max(sknw / static):.3f}")
assert np.abs(sim / sknw - 1).max() < 1e-8
out.table(
    "sknw19_pull_in",
    {
        "alpha": alphas_s,
        "lambda2_sknw19": sknw,
        "lambda2_simulated": sim,
        "relative_difference": np.abs(sim / sknw - 1),
        "A_alpha_static": static,
    },
    fmt=".12g",
)

# %%
fig, ax = plt.subplots(figsize=(5, 3.3))
ax.plot(alphas_s, static, "-", color=FATE_COLORS[Fate.BOUNDED], label=r"static: $A_\alpha$")
ax.plot(alphas_s, sknw, "k-", label=r"dynamic: SKNW19 $\lambda^2$")
ax.plot(
    alphas_s,
    sim,
    "o",
    ms=3,
    mfc="none",
    color=FATE_COLORS[Fate.PULL_IN],
    label="dynamic: bisection on simulations",
)
ax.set_xlabel(r"$\alpha$")
ax.set_ylabel(r"$\lambda^2$ at pull-in ($\delta$ = 0)")
ax.legend()
fig.tight_layout()
out.figure(fig, "sknw19_pull_in")

# %% [markdown]
# ## Lemmas 3.2 and 3.3 on computed T-periodic solutions
#
# Over a sweep of (lambda, delta) inside Theorem 3.1's region (V_M^2 <= A_alpha) we compute the
# T-periodic solutions by multiple shooting (from the equilibria of the averaged field) at damping
# c = `lemma_c`, and evaluate along each one:
#
# * Lemma 3.2: max x <= min(1/alpha, 1 - 2 V_m sqrt(alpha)) when max x >= 0, else max x <= -1/alpha;
# * Lemma 3.3 as a bound on the swing max x - min x (its t_0 taken at the maximum): the proof gives
#   swing <= (sqrt T / 2) ||x'||_2 (eq. e7) and c ||x'||_2 <= V_M^2 ||(1 - x)^-2||_2 (eq. e4 with
#   Cauchy-Schwarz). Carried out, ||(1-x)^-2||_2 <= sqrt(T) max (1-x)^-2, so the bound is
#   (T / 2c) min{...}; the printed eqs. (e5)-(e6) drop the sqrt(T), and eq. (ine:4) keeps the term
#   (alpha V_M/(alpha - 1))^2 also for alpha < 1, where x <= 1/alpha says nothing about 1 - x.
#   `pullin.bounds.range_bound` gives both (printed=True for the paper's).

# %%
rows = []
lemma_alpha_list = sorted(set([cfg.alpha, *cfg.lemma_alphas]))
for a in lemma_alpha_list:
    for d in cfg.lemma_deltas:
        lam_top = math.sqrt(a_alpha(a)) / (1 + d)
        for lam in np.linspace(lam_top / cfg.lemma_lams, lam_top, cfg.lemma_lams):
            p = Params.from_lambda_delta(a, lam, d, cfg.omega, c=cfg.lemma_c)
            for guess in equilibrium_guesses(p):
                try:
                    orbit = find_orbit(p, 1, guess)
                except OrbitNotFound:
                    continue
                t, x, v = orbit.path()
                norm = math.sqrt(np.mean(v[:-1] ** 2) * p.period)
                near = x.max() >= 0
                rows.append(
                    dict(
                        alpha=a,
                        lam=lam,
                        delta=d,
                        branch="near" if near else "far",
                        kind=orbit.kind.name,
                        max_x=x.max(),
                        min_x=x.min(),
                        upper_bound=upper_amplitude_bound(a, p.V_min) if near else -1 / a,
                        swing=x.max() - x.min(),
                        e7_bound=math.sqrt(p.period) / 2 * norm,
                        range_bound=range_bound(a, p.V_min, p.V_max, p.period, p.c),
                        range_bound_printed=range_bound(
                            a, p.V_min, p.V_max, p.period, p.c, printed=True
                        ),
                    )
                )
cols = {k: np.array([r[k] for r in rows]) for k in rows[0]}
near = cols["branch"] == "near"
print(
    f"{len(rows)} T-periodic solutions ({near.sum()} with max x >= 0, "
    f"{(~near).sum()} with max x <= -1/alpha)"
)
assert np.all(cols["max_x"] <= cols["upper_bound"] + 1e-12), "Lemma 3.2 violated"
assert np.all(cols["swing"] <= cols["e7_bound"] + 1e-12), "eq. (e7) violated"
assert np.all(cols["swing"][near] <= cols["range_bound"][near]), "Lemma 3.3 (derived) violated"
printed_fails = near & (cols["swing"] > cols["range_bound_printed"])
print(
    "printed Lemma 3.3 violated for alpha =",
    sorted({float(a) for a in cols["alpha"][printed_fails]}),
    f"({printed_fails.sum()} solutions)",
)
far = ~near
print(
    f"far branch (ine:1) realised with oscillating V: {far.sum()} saddles, max x from "
    f"{cols['max_x'][far].min() if far.any() else math.nan:.4f} to "
    f"{cols['max_x'][far].max() if far.any() else math.nan:.4f}"
)
out.table(
    "amplitude_lemmas",
    {**cols, "printed_lemma_3_3_holds": (~printed_fails).astype(int)},
)

# %%
fig, axes = plt.subplots(1, 3, figsize=(11, 3.5))
ax = axes[0]
ax.plot(cols["upper_bound"][near], cols["max_x"][near], ".", ms=4)
lim = [0, 1]
ax.plot(lim, lim, "k:", lw=0.8)
ax.set_xlabel(r"Lemma 3.2 bound $\min(1/\alpha, 1 - 2V_m\sqrt{\alpha})$")
ax.set_ylabel(r"computed $\max x$")
ax.set_title("Lemma 3.2 (max x >= 0 branch)")
ax = axes[1]
for a in lemma_alpha_list:
    sel = near & (cols["alpha"] == a)
    ax.loglog(cols["range_bound"][sel], cols["swing"][sel], ".", ms=4, label=rf"$\alpha$ = {a:g}")
ax.set_xlabel(r"Lemma 3.3 as derived: $(T/2c)\,\min\{\dots\}$")
ax.set_ylabel("computed swing max x - min x")
ax.set_title("Lemma 3.3, corrected: every point below the diagonal")
ax = axes[2]
for a in lemma_alpha_list:
    sel = near & (cols["alpha"] == a)
    ax.loglog(
        cols["range_bound_printed"][sel], cols["swing"][sel], ".", ms=4, label=rf"$\alpha$ = {a:g}"
    )
ax.set_xlabel(r"Lemma 3.3 as printed (eq. ine:4)")
ax.set_title("Lemma 3.3 as printed: fails for small alpha")
ax.legend(fontsize=7)
for ax in axes[1:]:
    lo = min(ax.get_xlim()[0], ax.get_ylim()[0])
    hi = max(ax.get_xlim()[1], ax.get_ylim()[1])
    ax.plot([lo, hi], [lo, hi], "k:", lw=0.8)
fig.tight_layout()
out.figure(fig, "amplitude_lemmas")

# %% [markdown]
# What the sweep shows:
#
# * Lemma 3.2 holds on every computed solution, and the branch (ine:1) (max x <= -1/alpha) is
#   realised also when V oscillates: the saddle-type T-periodic orbit beyond x = -1/alpha, which
#   continues the constant-voltage equilibrium there. That answers the question the paper leaves
#   open after Lemma 3.2: (ine:1) cannot be avoided by an oscillating voltage.
# * Lemma 3.3 as derived holds, and is very loose (a factor 10^2-10^4). As printed it is violated
#   for alpha < 1 by the solutions plotted above the diagonal: the term (alpha V_M/(alpha-1))^2
#   must be dropped for alpha < 1 and sqrt(T) must read T.

# %% [markdown]
# ## Operational diagrams
#
# The pull-in from rest in the (alpha, lambda) plane at delta = 0 and delta = `diagram_delta`,
# and in the (delta, lambda) plane at alpha = `alpha`: the fate map from rest at c = 0 (orange:
# pull-in within `periods` periods) under the analytic curves: Theorem 3.1's existence bound
# lambda = sqrt(A_alpha)/(1 + delta), SKNW19 (delta = 0 only), the pull-in lemma's
# sqrt(1 + alpha)/(1 - delta), and the simulated first pull-in voltage from rest at c = 0 and
# c = `c_small` (`pullin.thresholds.pull_in_voltage`).

# %%
lam_top = 1.6
diagram_alphas = np.linspace(0.0, cfg.alpha_max, cfg.alpha_points)
diagram_delta_values = np.linspace(0.0, 0.95, cfg.diagram_deltas)
lam_axis = np.geomspace(0.15, lam_top, cfg.diagram_lams)


def fate_map(pairs):
    """Fates from rest for (alpha, delta, lambda) triples, reshaped by the caller."""
    params = [Params.from_lambda_delta(a, lam, d, cfg.omega) for a, d, lam in pairs]
    return fates_from_rest(params, cfg.periods)[0]


def boundary(a, d, c):
    return pull_in_voltage(
        a, d, cfg.omega, c, periods=cfg.periods, lam_max=lam_top, grid=cfg.pull_in_grid, rtol=1e-6
    )


panels = {
    "alpha_delta0": [(a, 0.0) for a in diagram_alphas],
    "alpha_delta": [(a, cfg.diagram_delta) for a in diagram_alphas],
    "delta": [(cfg.alpha, d) for d in diagram_delta_values],
}
maps, bounds_rows = {}, []
for name, points in panels.items():
    fates = fate_map([(a, d, lam) for lam in lam_axis for a, d in points])
    maps[name] = fates.reshape(lam_axis.size, len(points))
    for a, d in points:
        bounds_rows.append(
            dict(
                panel=name,
                alpha=a,
                delta=d,
                lam_existence=math.sqrt(a_alpha(a)) / (1 + d),
                lam_sknw19=math.sqrt(sknw19_lambda_squared(a)) if d == 0 else "",
                lam_pull_in_lemma=pull_in_sufficient_lambda(a, d),
                lam_pull_in_c0=boundary(a, d, 0.0),
                lam_pull_in_small_c=boundary(a, d, cfg.c_small),
            )
        )
table = {k: [r[k] for r in bounds_rows] for k in bounds_rows[0]}
for key in ("lam_pull_in_c0", "lam_pull_in_small_c"):
    # inf (nothing pulls in up to lam_top) is written as the search's upper end, flagged
    table[f"{key}_found"] = [int(math.isfinite(v)) for v in table[key]]
    table[key] = [v if math.isfinite(v) else lam_top for v in table[key]]
out.table("operational_boundaries", table)
exist_ok = all(r["lam_existence"] <= r["lam_pull_in_lemma"] for r in bounds_rows)
print("existence curve below the pull-in lemma's everywhere:", exist_ok)
below = np.array([r["lam_pull_in_c0"] <= r["lam_pull_in_lemma"] for r in bounds_rows])
assert below.all(), "simulated pull-in above the pull-in lemma's sufficient voltage"

# %%
fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), sharey=True)
titles = {
    "alpha_delta0": r"$\delta$ = 0",
    "alpha_delta": rf"$\delta$ = {cfg.diagram_delta:g}",
    "delta": rf"$\alpha$ = {cfg.alpha:g}",
}
cmap = plt.matplotlib.colors.ListedColormap(
    [FATE_COLORS[Fate.BOUNDED], FATE_COLORS[Fate.PULL_IN], FATE_COLORS[Fate.ESCAPED]]
)
for ax, (name, points) in zip(axes, panels.items(), strict=True):
    xs = np.array([d if name == "delta" else a for a, d in points])
    sub = [r for r in bounds_rows if r["panel"] == name]
    ax.pcolormesh(
        xs,
        lam_axis,
        maps[name],
        cmap=cmap,
        vmin=-0.5,
        vmax=2.5,
        alpha=0.35,
        shading="nearest",
        rasterized=True,
    )
    ax.plot(
        xs,
        [r["lam_existence"] for r in sub],
        "-",
        color="#1f3b73",
        lw=1.5,
        label=r"Thm 3.1: $\sqrt{A_\alpha}/(1+\delta)$",
    )
    if name != "delta":
        if name == "alpha_delta0":
            ax.plot(xs, [r["lam_sknw19"] for r in sub], "k--", lw=1.2, label="SKNW19")
    else:
        ax.plot([0.0], [math.sqrt(sknw19_lambda_squared(cfg.alpha))], "k*", ms=8, label="SKNW19")
    ax.plot(
        xs,
        [min(r["lam_pull_in_lemma"], 10) for r in sub],
        "k-",
        lw=1.2,
        label=r"pull-in lemma: $\sqrt{1+\alpha}/(1-\delta)$",
    )
    ax.plot(
        xs,
        [r["lam_pull_in_c0"] for r in sub],
        "-",
        color=FATE_COLORS[Fate.PULL_IN],
        lw=1.5,
        label="simulated, c = 0",
    )
    ax.plot(
        xs,
        [r["lam_pull_in_small_c"] for r in sub],
        ":",
        color="#8b3a0e",
        lw=1.5,
        label=f"simulated, c = {cfg.c_small:g}",
    )
    ax.set_yscale("log")
    ax.set_ylim(0.15, lam_top)
    ax.set_xlabel(r"$\delta$" if name == "delta" else r"$\alpha$")
    ax.set_title(titles[name] + rf", $\omega$ = {cfg.omega:g}, from rest")
axes[0].set_ylabel(r"$\lambda$")
axes[2].legend(fontsize=7, loc="upper left")
fig.tight_layout()
out.figure(fig, "operational_diagrams")

# %% [markdown]
# How tight each bound is: at delta = 0 the simulated boundary lies on SKNW19 (the same
# threshold, found independently), well below Theorem 3.1's static existence bound, and the
# pull-in lemma's voltage is several times higher. With AC (delta > 0) the existence bound
# falls as 1/(1 + delta) while the pull-in voltage from rest barely moves, and the lemma's
# voltage diverges as delta -> 1: between the curves the theorems say nothing, and simulation
# is the only guide. Small damping raises the boundary only slightly.

# %%
manifest = out.finish()
print("\n".join(manifest["files"]))

# %% [markdown]
# ## Explore (interactive sessions only)
#
# The bounds explorer at this notebook's alpha and omega: the (alpha, lambda) plane at the
# current delta with the thresholds of Theorem 3.1, SKNW19 and the pull-in lemma, the list of
# results that apply, and x(t) from the chosen initial condition.

# %%
if cfg.interactive:
    from IPython.display import display

    from pullin.widgets import BoundsExplorer

    explorer = BoundsExplorer(alpha=cfg.alpha, omega=cfg.omega, alpha_max=cfg.alpha_max)
    display(explorer)
