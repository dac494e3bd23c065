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
# # Section 4: the damping c* at which the nT orbits die
#
# Reproduces the paper's table of critical dampings (omega = 1.21: 3T, 4T, 7T, 10T;
# omega = 1.3: 3T) for (alpha, Vd, f) = (0.5, 0.01, 0.3), and says where and why our numbers
# differ. The paper finds c* "by slowly increasing c"; we compute it two ways:
#
# * **c_fold**: the saddle-node (fold) of P^n in c, where the stable nT orbit and its unstable
#   partner meet: pseudo-arclength continuation of the c = 0 elliptic orbit in c, refined on the
#   augmented system {P^n(z) = z, det(DP^n - I) = 0} (`pullin.orbits.critical_damping`);
# * **c_procedure**: the paper's procedure as we read it: raise c step by step and watch whether
#   a trajectory started at the c = 0 nT point still settles on the nT attractor
#   (`pullin.orbits.procedure_damping`).
#
# Then: every fold confirmed by direct simulation just below and above it; the paper's claim
# that the period is inversely proportional to c*; bifurcation diagrams against c; fold curves
# c*(omega) of the 3T and 4T families; and the end of the 3T orbit near omega = 1.38.

# %% tags=["parameters"]
params_file: str = ""  # YAML file papermill ran this notebook from ("" when run by hand)
figure_dir: str = "../build/figures/interactive"  # where figures and tables are written
interactive: bool = True  # run the explorer cell at the end (false in every params file)
alpha: float = 0.5  # graphene nonlinearity (section 4)
Vd: float = 0.01  # DC voltage (section 4)
f: float = 0.3  # AC amplitude (section 4)
steps_per_period: int = 128  # integration steps per forcing period
table: list[str] = ["1.21:3", "1.21:4", "1.21:7", "1.21:10", "1.3:3"]  # omega:period rows
procedure_ratio: float = 1.03  # ratio between successive dampings of the procedure
procedure_from: float = 0.2  # first damping of the procedure, as a fraction of c_fold
procedure_horizon: int = 2000  # periods of the finite-horizon reading of the procedure
confirm_margin: float = 0.02  # relative distance below and above c_fold of the checks
confirm_periods: int = 400_000  # most periods of the direct simulations at the fold
period_max: int = 20  # largest n of the c* against n study
fold_omegas: int = 19  # the largest omega step of the fold curves is 0.18 / fold_omegas
branch_max_step: float = 0.02  # largest arclength step of the drawn branches

# %%
import math

import matplotlib.pyplot as plt
import numpy as np

from pullin import Params, stroboscopic_map
from pullin.notebook import Outputs, check_parameters
from pullin.orbits import (
    OrbitNotFound,
    continue_orbit,
    critical_damping,
    find_orbit,
    fold_curve,
    locate_fold,
    procedure_damping,
    symmetric_orbits,
)
from pullin.plotting import apply_style

cfg = check_parameters(
    globals(),
    ranges={
        "alpha": (0.0, 50.0),
        "Vd": (-10.0, 10.0),
        "f": (-10.0, 10.0),
        "steps_per_period": (16, 4096),
        "procedure_ratio": (1.001, 3.0),
        "procedure_from": (1e-3, 0.99),
        "confirm_margin": (1e-4, 0.5),
        "confirm_periods": (10, 10**7),
        "period_max": (3, 60),
        "fold_omegas": (2, 1000),
        "branch_max_step": (1e-4, 1.0),
    },
)
apply_style()
out = Outputs(
    cfg.figure_dir,
    "06_damping_thresholds",
    figures=["damping_bifurcation", "damping_vs_period", "damping_fold_curves"],
    tables=["damping_thresholds", "damping_threshold_checks", "damping_vs_period", "fold_curves"],
)
N = cfg.steps_per_period


def section4(omega, c=0.0):
    return Params(alpha=cfg.alpha, Vd=cfg.Vd, f=cfg.f, omega=omega, c=c)


# the table printed in section 4 of the paper: (omega, period) -> c*
PAPER = {
    (1.21, 3): 1.15e-2,
    (1.21, 4): 7.75e-5,
    (1.21, 7): 1.5e-5,
    (1.21, 10): 6.8e-6,
    (1.3, 3): 6.3e-3,
}

# %% [markdown]
# ## The nT orbits at c = 0
#
# At c = 0 the forcing is even in t, so the flow is reversible and the symmetric nT orbits cross
# the symmetry lines v = 0 (at t = 0 or t = T/2) twice per period: a 1-d root search along them
# (`symmetric_orbits`) finds each stable (elliptic) and unstable (hyperbolic) nT orbit of Fig. 4's
# window. For every (omega, n) of the paper's table there is exactly one elliptic symmetric orbit
# in the window; its partner is the hyperbolic orbit it meets at the fold.

# %%
rows_wanted = []
for entry in cfg.table:
    omega_text, _, n_text = entry.partition(":")
    key = (float(omega_text), int(n_text))
    if key not in PAPER:
        raise ValueError(f"{cfg.params_file}: table entry {entry!r} is not in the paper's table")
    rows_wanted.append(key)
families = {}
for omega, n in sorted(set(rows_wanted) | {(1.21, 3), (1.21, 4)}):
    elliptic = [o for o in symmetric_orbits(section4(omega), n, steps_per_period=N) if o.stable]
    families[omega, n] = elliptic
    print(
        f"omega = {omega}, {n}T: elliptic symmetric orbits at",
        [
            tuple(float(u) for u in np.round(o.points[np.argmin(np.abs(o.points[:, 1]))], 4))
            for o in elliptic
        ],
    )
assert all(len(v) == 1 for v in families.values()), "the table's orbit is not unique"

# %% [markdown]
# ## c_fold and c_procedure, against the paper
#
# For each row: c_fold (and again with twice the steps per period), c_procedure on a fixed
# logarithmic grid of dampings (ratio `procedure_ratio`), and the fold confirmed by direct
# simulation at (1 -+ `confirm_margin`) c_fold: below, a trajectory started 1e-6 off the stable
# orbit comes at least twice closer within H = min(`confirm_periods`, 30/(c T)) periods (near a
# fold one multiplier is close to 1, so convergence is slow); above, Newton finds no nT orbit
# near the fold point and the trajectory from it drifts away.
#
# The procedure: at each damping the stable orbit and its unstable partner (the c = 0
# hyperbolic orbit on which the branch through the fold returns) are followed by Newton, and a
# trajectory from the c = 0 elliptic point counts as settled once it enters the disc of a tenth
# of the node-saddle distance around the node (`procedure_damping`).

# %%
rows = []
branches = {}
for omega, n in rows_wanted:
    (orbit,) = families[omega, n]
    fold = critical_damping(section4(omega), n, orbit.points[0], steps_per_period=N)
    fine = locate_fold(section4(omega), n, "c", fold.point, fold.value, steps_per_period=2 * N)
    # dampings on a fixed logarithmic grid (not tied to the fold): 10^(k / per_decade)
    per_decade = 1 / math.log10(cfg.procedure_ratio)
    k = np.arange(
        math.floor(per_decade * math.log10(cfg.procedure_from * fold.value)),
        math.ceil(per_decade * math.log10(1.5 * fold.value)) + 1,
    )
    c_values = 10 ** (k / per_decade)
    # the unstable partner: where the branch through the fold returns to c = 0
    branch = continue_orbit(orbit, "c", 1.0, max_step=cfg.branch_max_step)
    branches[omega, n] = branch
    assert branch.end == "parameter range" and branch.values[-1] == 0
    partner = find_orbit(section4(omega), n, branch.points[-1], steps_per_period=N)
    procedure = procedure_damping(orbit, partner, c_values)
    finite = procedure_damping(orbit, partner, c_values, horizon=cfg.procedure_horizon)
    # stricter: converged to 1e-3 of the node while area contracts by e^-30 (as one would
    # judge by eye that the orbit "settled"); near the fold convergence is slow
    strict = procedure_damping(
        orbit, partner, c_values, radius=1e-3, contraction=30, max_periods=cfg.confirm_periods
    )
    # direct simulation just below the fold: the stable orbit exists and attracts
    below = section4(omega, (1 - cfg.confirm_margin) * fold.value)
    stable = find_orbit(below, n, fold.point, steps_per_period=N)
    if not stable.stable:  # Newton from the fold point may land on the saddle
        stable = find_orbit(below, n, 2 * orbit.points[0] - fold.point, steps_per_period=N)
    # long enough for phase-space area to contract by e^-30 (capped by confirm_periods)
    H = n * math.ceil(min(cfg.confirm_periods, 30 / (below.c * below.period)) / n)
    # 1e-6 off: near the fold the saddle, and with it the basin's edge, is close
    start = stable.points[0] + 1e-6
    xs, vs, _ = stroboscopic_map(below, start[0], start[1], H)
    distance = np.hypot(xs - stable.points[0][0], vs - stable.points[0][1])
    attracts = bool(distance < 0.5 * math.hypot(1e-6, 1e-6))
    # just above: no nT orbit near the fold, and the trajectory from the fold point leaves
    above = section4(omega, (1 + cfg.confirm_margin) * fold.value)
    try:
        find_orbit(above, n, fold.point, steps_per_period=N)
        gone = False
    except OrbitNotFound:
        gone = True
    xa, va, _ = stroboscopic_map(above, fold.point[0], fold.point[1], H)
    leaves = float(np.hypot(xa - fold.point[0], va - fold.point[1]))
    rows.append(
        dict(
            omega=omega,
            period=n,
            c_paper=PAPER[omega, n],
            c_fold=fold.value,
            c_procedure=procedure.threshold,
            c_procedure_finite_horizon=finite.threshold,
            procedure_horizon=cfg.procedure_horizon,
            c_procedure_strict=strict.threshold,
            strict_periods_max=int(strict.periods.max()),
            c_fold_2N=fine.value,
            fold_x=fold.point[0],
            fold_v=fold.point[1],
            fold_residual=fold.residual,
            procedure_ratio=cfg.procedure_ratio,
            confirm_periods=H,
            below_attracts=int(attracts and stable.stable),
            above_no_orbit=int(gone),
            above_distance_after=leaves,
        )
    )

table = {k: [r[k] for r in rows] for k in rows[0]}
out.table(
    "damping_thresholds",
    {k: table[k] for k in ("omega", "period", "c_paper", "c_fold", "c_procedure")},
)
out.table("damping_threshold_checks", table)
for r in rows:
    print(
        f"omega = {r['omega']:<5} {r['period']:>2}T  paper {r['c_paper']:.3g}"
        f"  fold {r['c_fold']:.4g}  procedure {r['c_procedure']:.4g}"
        f"  fold/paper {r['c_fold'] / r['c_paper']:.2f}"
        f"  procedure/paper {r['c_procedure'] / r['c_paper']:.2f}"
    )
assert all(r["below_attracts"] and r["above_no_orbit"] for r in rows), "a fold was not confirmed"
assert all(abs(r["c_fold_2N"] / r["c_fold"] - 1) < 1e-3 for r in rows), "c_fold depends on the step"
assert all(r["c_procedure"] <= r["c_fold"] * cfg.procedure_ratio for r in rows)

# %% [markdown]
# **Which definition gives which number.** Every paper value lies below our fold, by a factor
# 0.67-0.8 (the fold is step-converged to < 3e-4 relative, column `c_fold_2N`). The fold is the
# property of the orbit: beyond it no nT attractor exists at all. The procedure is a property of
# one initial condition: a trajectory from the c = 0 point stops settling on the nT orbit when
# the orbit's shrinking basin no longer contains that point, which can happen before the fold.
# Read that way (capture in the island's core; the same with a 2000-period horizon) it gives
# the paper's 3T values at omega = 1.3 (2 % off) and 1.21 (9 %); read more strictly (converged to
# 1e-3 of the orbit while phase-space area contracts by e^-30, as one judges "settled" by eye,
# column `c_procedure_strict`) it also gives the paper's 4T value (2 %), because near a fold the
# convergence is slow. For 7T and 10T the c = 0 point stays in the basin almost up to the fold
# under either reading, and we cannot reproduce the paper's values (1.43x and 1.37x ours): the
# paper does not say from which point, for how long or with which integrator it simulated; an
# integrator that is not conformally symplectic (RK4, for instance) adds numerical damping that
# would lower the thresholds of these long orbits most. That remains a conjecture here.

# %%
fig, axes = plt.subplots(1, len(branches), figsize=(3.0 * len(branches), 3.0))
for ax, ((omega, n), branch) in zip(axes, branches.items(), strict=True):
    stable = np.array([k.name in ("ELLIPTIC", "STABLE_FOCUS", "STABLE_NODE") for k in branch.kinds])
    x = branch.points[:, 0]
    ax.plot(branch.values, x, "-", color="0.6", lw=0.8)
    ax.plot(branch.values[stable], x[stable], "o", ms=2.5, color="#2a6f97", label="stable")
    ax.plot(branch.values[~stable], x[~stable], "x", ms=3, color="#c0392b", label="unstable")
    for fold in branch.folds:
        ax.plot(fold.value, fold.point[0], "ko", ms=4)
    r = next(r for r in rows if (r["omega"], r["period"]) == (omega, n))
    ax.axvline(r["c_paper"], color="k", ls=":", lw=0.8, label="paper c*")
    if math.isfinite(r["c_procedure"]):
        ax.axvline(r["c_procedure"], color="#937860", ls="-.", lw=0.8, label="procedure")
    ax.set_xlim(0, 1.15 * r["c_fold"])
    ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
    ax.set_title(rf"{n}T, $\omega$ = {omega}", fontsize=8)
    ax.set_xlabel("c")
axes[0].set_ylabel("x of the orbit's first section point")
axes[-1].legend(fontsize=6)
fig.tight_layout()
out.figure(fig, "damping_bifurcation")

# %% [markdown]
# ## Is the period inversely proportional to c*?
#
# The paper says so from four points. We compute c_fold for every elliptic symmetric nT orbit
# at omega = 1.21 for n = 3 .. `period_max` and fit both a power law c* ~ n^b (the claim is
# b = -1) and an exponential c* ~ exp(-k n).

# %%
study = []
for n in range(3, cfg.period_max + 1):
    for orbit in (o for o in symmetric_orbits(section4(1.21), n, steps_per_period=N) if o.stable):
        try:
            fold = critical_damping(section4(1.21), n, orbit.points[0], steps_per_period=N)
        except OrbitNotFound:
            continue
        rotation = abs(np.angle(orbit.multipliers[0])) / (2 * math.pi)
        study.append((n, fold.value, orbit.points[0][0], orbit.points[0][1], rotation))
study = np.array(study)
ns, cs = study[:, 0], study[:, 1]
slope, intercept = np.polyfit(np.log(ns), np.log(cs), 1)
k_exp, b_exp = np.polyfit(ns, np.log(cs), 1)
resid_pow = np.std(np.log(cs) - (slope * np.log(ns) + intercept))
resid_exp = np.std(np.log(cs) - (k_exp * ns + b_exp))
print(
    f"{len(study)} families; power law: slope {slope:.2f} (claim -1), rms log residual "
    f"{resid_pow:.2f}; exponential: rate {k_exp:.3f} per period, rms {resid_exp:.2f}"
)
out.table(
    "damping_vs_period",
    {
        "period": ns.astype(int),
        "c_fold": cs,
        "x": study[:, 2],
        "v": study[:, 3],
        "floquet_rotation": study[:, 4],
    },
)

# %%
fig, ax = plt.subplots(figsize=(5, 3.4))
ax.loglog(
    ns, cs, "o", ms=4, label=r"$c_{fold}$, every elliptic symmetric nT orbit ($\omega$ = 1.21)"
)
nn = np.linspace(ns.min(), ns.max(), 100)
ax.loglog(nn, np.exp(intercept) * nn**slope, "-", lw=1, label=f"power law, slope {slope:.2f}")
ax.loglog(nn, np.exp(b_exp + k_exp * nn), "--", lw=1, label=f"exp({k_exp:.2f} n)")
c0 = cs[ns == 3].max()
ax.loglog(nn, c0 * 3 / nn, ":", color="k", lw=1, label="c* ~ 1/n (the claim)")
paper_n = [n for (w, n) in PAPER if w == 1.21]
ax.loglog(paper_n, [PAPER[1.21, n] for n in paper_n], "kx", label="paper")
ax.set_xlabel("period n (in T)")
ax.set_ylabel("c*")
ax.legend(fontsize=6)
fig.tight_layout()
out.figure(fig, "damping_vs_period")

# %% [markdown]
# The claim fails. Across the elliptic symmetric orbits of periods 3-20 at omega = 1.21,
# c* spans eight orders of magnitude and is not a function of n (an 18T orbit has c* ~ 1e-3,
# above the 4T one; 11T and 19T orbits die below 1e-7); neither a power law nor an exponential
# in n fits (rms residual of log c* ~ 4.7). The paper's four points happen to decrease with n.
# What sets c* is how strongly the resonance is forced, i.e. the width of its island chain.

# %% [markdown]
# ## Fold curves c*(omega), and the end of the 3T orbit
#
# The fold is followed in omega from its value at omega = 1.21 (Newton on the augmented system
# at each omega, from the previous fold): the damping above which the 3T or 4T orbit is gone, as
# a function of the forcing frequency. Separately, the conservative 3T orbit is continued in
# omega at c = 0 to see where and how it ends.

# %%
curves = []
for n in (3, 4):
    (orbit,) = families[1.21, n]
    start = critical_damping(section4(1.21), n, orbit.points[0], steps_per_period=N)
    for stop in (1.2, 1.38):
        omegas, folds = fold_curve(start, stop, step=0.18 / cfg.fold_omegas)
        for w, fd in zip(omegas, folds, strict=True):
            curves.append((n, w, fd.value, fd.point[0], fd.point[1]))
curves = np.unique(np.array(curves), axis=0)  # omega = 1.21 is in both directions
for n in (3, 4):
    w = curves[curves[:, 0] == n, 1]
    print(f"{n}T fold followed over omega in [{w.min():.4f}, {w.max():.4f}]")
out.table(
    "fold_curves",
    {
        "period": curves[:, 0].astype(int),
        "omega": curves[:, 1],
        "c_fold": curves[:, 2],
        "x": curves[:, 3],
        "v": curves[:, 4],
    },
)

(orbit3,) = families[1.21, 3]
branch3 = continue_orbit(orbit3, "omega", 1.45, max_step=0.05, bounds=(1.2, 1.45))
end3 = branch3.folds[0]
centre = find_orbit(section4(end3.value), 1, (0.03, 0.0), steps_per_period=N)
rotation = abs(np.angle(centre.multipliers[0])) / (2 * math.pi)
print(
    f"the 3T orbit ends at omega = {end3.value:.5f} at ({end3.point[0]:.5f}, {end3.point[1]:.1e}),"
    f" on the central T orbit ({centre.points[0][0]:.5f}, {centre.points[0][1]:.1e}) whose "
    f"rotation number there is {rotation:.6f} (1/3 = {1 / 3:.6f})"
)
assert abs(rotation - 1 / 3) < 1e-4 and np.hypot(*(end3.point - centre.points[0])) < 1e-3

# %%
fig, (ax, ax2) = plt.subplots(1, 2, figsize=(9, 3.4))
for n, style in ((3, "o-"), (4, "s-")):
    sel = curves[:, 0] == n
    ax.semilogy(curves[sel, 1], curves[sel, 2], style, ms=3, label=f"{n}T fold")
for (omega, n), c in PAPER.items():
    if n in (3, 4):
        ax.semilogy([omega], [c], "kx")
ax.semilogy([], [], "kx", label="paper c*")
ax.set_xlabel(r"$\omega$")
ax.set_ylabel("c* (the nT orbit exists below the curve)")
ax.legend(fontsize=7)
stable = np.array([k.name == "ELLIPTIC" for k in branch3.kinds])
ax2.plot(
    branch3.values[stable], branch3.points[stable, 0], "-", color="#2a6f97", label="3T elliptic"
)
ax2.plot(
    branch3.values[~stable],
    branch3.points[~stable, 0],
    "--",
    color="#c0392b",
    label="3T hyperbolic",
)
ax2.plot([end3.value], [end3.point[0]], "ko", ms=4, label="meets the T orbit (1:3)")
ax2.set_xlabel(r"$\omega$ (c = 0)")
ax2.set_ylabel("x of the 3T point on v = 0")
ax2.legend(fontsize=7)
fig.tight_layout()
out.figure(fig, "damping_fold_curves")

# %% [markdown]
# The 3T orbit does what section 4 says (its points move towards the origin as omega grows)
# and ends at omega = 1.3796, as the paper's "approximately 1.38": the elliptic and the
# hyperbolic 3T orbits shrink onto the central T orbit and disappear there, exactly where the
# central orbit's Floquet rotation number passes 1/3 (a 1:3 resonance). Its fold curve c*(omega)
# falls towards zero at that frequency: near omega = 1.38 any damping kills the 3T attractor.
# The 4T family lives only in a narrow band: its c* drops from 1.5e-4 at omega = 1.2 to below
# 1e-5 by omega = 1.22, where the fold can no longer be followed.

# %%
manifest = out.finish()
print("\n".join(manifest["files"]))

# %% [markdown]
# ## Explore (interactive sessions only)
#
# The section at omega = 1.21 with the 3T and 4T orbits overlaid: raise c and watch each stable
# orbit (o) approach its saddle partner (x) and vanish at its c* (the overlay then says "none
# found"), as in the table above.

# %%
if cfg.interactive:
    from IPython.display import display

    from pullin.widgets import SectionExplorer

    explorer = SectionExplorer(section4(1.21), overlay=(3, 4), periods=300)
    display(explorer)
