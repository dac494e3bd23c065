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
# # Section 4, Figs. 2 and 4: Poincare surfaces of section
#
# * **Fig. 2**: the stroboscopic sections t = kT for omega in {1.2, 1.25, 1.3, 1.35} at c = 0,
#   (alpha, Vd, f) = (0.5, 0.01, 0.3): the central T island, the island chains of higher
#   period, the chaotic layers and the last invariant curves. Orbits that pull in or escape are
#   not drawn.
# * **Fig. 4**: the section at omega = 1.21 with the 3T, 4T, 7T and 18T chains found by the
#   orbit finder (`symmetric_orbits`) and labelled from it, elliptic and hyperbolic points marked.
# * Section 4's remark that the 3T points move towards the origin as omega grows and vanish
#   near omega = 1.38: the 3T points followed in omega (pseudo-arclength continuation).

# %% tags=["parameters"]
params_file: str = ""  # YAML file papermill ran this notebook from ("" when run by hand)
figure_dir: str = "../build/figures/interactive"  # where figures and tables are written
interactive: bool = True  # run the explorer cell at the end (false in every params file)
alpha: float = 0.5  # graphene nonlinearity (section 4)
Vd: float = 0.01  # DC voltage (section 4)
f: float = 0.3  # AC amplitude (section 4)
omegas: list[float] = [1.2, 1.25, 1.3, 1.35]  # forcing frequencies of Fig. 2
x_min: float = -0.45  # left end of the line of initial conditions, on the axis v 0
x_max: float = 0.6  # right end of the line of initial conditions
orbits_per_line: int = 40  # initial conditions on that line
periods: int = 1000  # section points per orbit
chain_omega: float = 1.21  # forcing frequency of Fig. 4
chain_periods: list[int] = [3, 4, 7, 18]  # the chains Fig. 4 labels
steps_per_period: int = 128  # integration steps per forcing period
partner_multiplier: float = 50.0  # hyperbolic orbits drawn in Fig. 4 have |mu| below this

# %%
import matplotlib.pyplot as plt
import numpy as np

from pullin import Fate, Params, find_orbit, section_orbits
from pullin.cache import cached
from pullin.notebook import Outputs, check_parameters
from pullin.orbits import continue_orbit, symmetric_orbits
from pullin.plotting import apply_style

cfg = check_parameters(
    globals(),
    ranges={
        "alpha": (0.0, 50.0),
        "Vd": (-10.0, 10.0),
        "f": (-10.0, 10.0),
        "omegas": (0.05, 20.0),
        "x_min": (-5.0, 0.99),
        "x_max": (-5.0, 0.99),
        "orbits_per_line": (1, 10_000),
        "periods": (1, 10**6),
        "chain_omega": (0.05, 20.0),
        "chain_periods": (1, 200),
        "steps_per_period": (16, 4096),
        "partner_multiplier": (1.0, 1e300),
    },
)
if cfg.x_min >= cfg.x_max:
    raise ValueError(f"{cfg.params_file}: x_min = {cfg.x_min} must be below x_max = {cfg.x_max}")
apply_style()
out = Outputs(
    cfg.figure_dir,
    "03_pss",
    figures=["pss_fig2", "pss_fig4_chains", "pss_3T_drift"],
    tables=["pss_chains", "pss_3T_drift"],
)
N = cfg.steps_per_period


def section4(omega):
    return Params(alpha=cfg.alpha, Vd=cfg.Vd, f=cfg.f, omega=omega)


def section_points(omega):
    """The section points of the orbits from the line v = 0 (cached on disk)."""
    x0 = np.linspace(cfg.x_min, cfg.x_max, cfg.orbits_per_line)

    def compute():
        orbits = section_orbits(
            section4(omega), x0, np.zeros_like(x0), cfg.periods, steps_per_period=N
        )
        bounded = [o.points for o in orbits if o.fate == Fate.BOUNDED]
        labels = np.concatenate([np.full(len(p), i) for i, p in enumerate(bounded)])
        return {
            "points": np.concatenate(bounded),
            "orbit": labels,
            "bounded": np.array([o.fate == Fate.BOUNDED for o in orbits]),
        }

    return cached(
        "pss", {"params": section4(omega), "x0": x0, "periods": cfg.periods, "N": N}, compute
    )


# %% [markdown]
# ## Fig. 2: sections for four forcing frequencies

# %%
fig, axes = plt.subplots(2, 2, figsize=(8, 7), sharex=True, sharey=True)
for ax, omega in zip(axes.flat, cfg.omegas, strict=False):
    data = section_points(omega)
    pts = data["points"]
    ax.scatter(pts[:, 0], pts[:, 1], s=0.05, c=data["orbit"], cmap="tab20", lw=0, rasterized=True)
    T = find_orbit(section4(omega), 1, (0.03, 0.0), steps_per_period=N)
    ax.plot(*T.points[0], "k+", ms=8)
    three = symmetric_orbits(section4(omega), 3, steps_per_period=N)
    for o in three:
        ax.plot(
            o.points[:, 0], o.points[:, 1], "o" if o.stable else "x", ms=4, mfc="none", color="k"
        )
    ax.set_title(
        rf"$\omega$ = {omega}: {data['bounded'].sum()} of {data['bounded'].size} orbits bounded"
    )
for ax in axes[-1]:
    ax.set_xlabel("x")
for ax in axes[:, 0]:
    ax.set_ylabel("v")
fig.tight_layout()
out.figure(fig, "pss_fig2")

# %% [markdown]
# ## Fig. 4: the chains at omega = 1.21, found and labelled by the orbit finder

# %%
p21 = section4(cfg.chain_omega)
data = section_points(cfg.chain_omega)
chain_rows = []
fig, ax = plt.subplots(figsize=(6.5, 5.5))
pts = data["points"]
ax.scatter(pts[:, 0], pts[:, 1], s=0.05, color="0.55", lw=0, rasterized=True)
colors = plt.cm.tab10(np.arange(len(cfg.chain_periods)))
for color, n in zip(colors, cfg.chain_periods, strict=True):
    for o in symmetric_orbits(p21, n, (cfg.x_min, cfg.x_max), steps_per_period=N):
        mu = np.abs(o.multipliers[0])
        for x, v in o.points:
            chain_rows.append((n, o.kind.name, float(mu), x, v))
        if not o.stable and mu > cfg.partner_multiplier:
            continue  # strongly unstable: the chaotic edge, not an island chain's partner
        ax.plot(
            o.points[:, 0],
            o.points[:, 1],
            "o" if o.stable else "x",
            ms=4 if o.stable else 5,
            color=color,
            mfc=color if o.stable else "none",
        )
        if o.stable:
            far = o.points[np.argmax(np.hypot(*o.points.T))]
            ax.annotate(
                f"{n}T",
                far,
                xytext=(4, 4),
                textcoords="offset points",
                color=color,
                fontsize=8,
                fontweight="bold",
            )
        for x, v in o.points:
            chain_rows.append((n, o.kind.name, float(mu), x, v))
ax.plot([], [], "ko", ms=4, label="elliptic (stable)")
ax.plot([], [], "kx", ms=5, label=f"hyperbolic, |mu| < {cfg.partner_multiplier:g} (all in the CSV)")
ax.legend(loc="lower left", fontsize=7)
ax.set_xlabel("x")
ax.set_ylabel("v")
ax.set_title(rf"$\omega$ = {cfg.chain_omega}, c = 0: chains found by the orbit finder")
fig.tight_layout()
out.figure(fig, "pss_fig4_chains")
out.table(
    "pss_chains",
    {
        "period": [r[0] for r in chain_rows],
        "kind": [r[1] for r in chain_rows],
        "largest_multiplier_modulus": [r[2] for r in chain_rows],
        "x": [r[3] for r in chain_rows],
        "v": [r[4] for r in chain_rows],
    },
)
found = {r[0] for r in chain_rows if r[1] == "ELLIPTIC"}
print("elliptic chains found for periods", sorted(found))
assert found == set(cfg.chain_periods), "a chain of Fig. 4 was not found"

# %% [markdown]
# ## The 3T points move towards the origin and vanish near omega = 1.38
#
# The elliptic 3T orbit of omega = 1.2 continued in omega at c = 0: its three points drift
# towards the central T orbit and the branch turns back (as the hyperbolic 3T orbit) where the
# two meet the T orbit; notebook 06 shows that this happens where the T orbit's rotation
# number is 1/3.

# %%
start = next(
    o for o in symmetric_orbits(section4(min(cfg.omegas)), 3, steps_per_period=N) if o.stable
)
branch = continue_orbit(start, "omega", 1.45, max_step=0.02, bounds=(min(cfg.omegas) - 0.01, 1.45))
drift = []
for omega, z, kind in zip(branch.values, branch.points, branch.kinds, strict=True):
    orbit = find_orbit(section4(omega), 3, z, steps_per_period=N)
    for k, (x, v) in enumerate(orbit.points):
        drift.append((omega, k, kind.name, x, v, np.hypot(x, v)))
drift = np.array(drift, dtype=object)
out.table(
    "pss_3T_drift",
    {
        "omega": drift[:, 0].astype(float),
        "point": drift[:, 1].astype(int),
        "kind": list(drift[:, 2]),
        "x": drift[:, 3].astype(float),
        "v": drift[:, 4].astype(float),
        "distance_to_origin": drift[:, 5].astype(float),
    },
)
end = branch.folds[0] if branch.folds else None
print("3T branch ends" + (f" at omega = {end.value:.5f}" if end else f": {branch.end}"))

# %%
fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
data = section_points(1.3 if 1.3 in cfg.omegas else cfg.omegas[0])
ax.scatter(data["points"][:, 0], data["points"][:, 1], s=0.03, color="0.75", lw=0, rasterized=True)
ell = drift[:, 2] == "ELLIPTIC"
sc = ax.scatter(
    drift[ell, 3].astype(float),
    drift[ell, 4].astype(float),
    c=drift[ell, 0].astype(float),
    s=8,
    cmap="plasma",
)
ax.scatter(
    drift[~ell, 3].astype(float),
    drift[~ell, 4].astype(float),
    c=drift[~ell, 0].astype(float),
    s=8,
    marker="x",
    cmap="plasma",
)
fig.colorbar(sc, ax=ax, label=r"$\omega$")
ax.set_xlabel("x")
ax.set_ylabel("v")
ax.set_title(r"3T points against $\omega$ (o elliptic, x hyperbolic)")
for kind, style in (("ELLIPTIC", "o-"), ("HYPERBOLIC", "x--")):
    sel = drift[:, 2] == kind
    om = drift[sel, 0].astype(float)
    d = drift[sel, 5].astype(float)
    for k in range(3):
        kk = drift[sel, 1] == k
        ax2.plot(
            om[kk],
            d[kk],
            style,
            ms=3,
            lw=0.8,
            color=f"C{k}",
            label=f"{kind.lower()} point {k}" if kind == "ELLIPTIC" else None,
        )
if end:
    ax2.axvline(end.value, color="k", ls=":", lw=0.8)
    ax2.text(end.value, 0.02, f" {end.value:.4f}", fontsize=7)
ax2.set_xlabel(r"$\omega$ (c = 0)")
ax2.set_ylabel("distance of the 3T point to the origin")
ax2.legend(fontsize=7)
fig.tight_layout()
out.figure(fig, "pss_3T_drift")

# %%
manifest = out.finish()
print("\n".join(manifest["files"]))

# %% [markdown]
# ## Explore (interactive sessions only)
#
# The section explorer: sliders for omega, c, alpha, Vd, f and the number of periods; a click on
# the section launches an orbit from that point and reports its fate and period; "overlay nT"
# draws the T and nT orbits that the orbit finder returns (o elliptic or stable, x hyperbolic).

# %%
if cfg.interactive:
    from IPython.display import display

    from pullin.widgets import SectionExplorer

    explorer = SectionExplorer(
        section4(cfg.omegas[-1]),
        x_range=(cfg.x_min, cfg.x_max),
        seeds=cfg.orbits_per_line,
        periods=min(cfg.periods, 300),
    )
    display(explorer)
