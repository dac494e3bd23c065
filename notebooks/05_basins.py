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
# # Section 4, Fig. 7: basins of attraction of the T and 3T orbits at c = 1e-3, omega = 1.3
#
# Every initial condition of a grid over (-0.41, 0.55) x (-0.41, 0.41) (500 x 500 in the paper
# profile) is labelled by the attractor it settles on (the central T orbit blue, the 3T orbit
# red, any other attractor found by the fallback in its own colour), or by pull-in (white),
# escape to -inf, or UNSETTLED at the horizon (black). A trajectory stops as soon as its fate
# is certain: when it pulls in or escapes (proved traps, issue 2) or when it enters a capture
# ellipse around a stable orbit, which P^n maps into itself while contracting
# (`pullin.basins`). Beyond the paper: how the 3T basin shrinks as c approaches the 3T fold.

# %% tags=["parameters"]
params_file: str = ""  # YAML file papermill ran this notebook from ("" when run by hand)
figure_dir: str = "../build/figures/interactive"  # where figures and tables are written
interactive: bool = True  # run the explorer cell at the end (false in every params file)
alpha: float = 0.5  # graphene nonlinearity (section 4)
Vd: float = 0.01  # DC voltage (section 4)
f: float = 0.3  # AC amplitude (section 4)
omega: float = 1.3  # forcing frequency of Fig. 7
c: float = 0.001  # damping of Fig. 7
grid: int = 500  # initial conditions per axis
x_range: list[float] = [-0.41, 0.55]  # x0 interval of Fig. 7
v_range: list[float] = [-0.41, 0.41]  # v0 interval of Fig. 7
periods: int = 4000  # horizon at c 0.001 (scaled as 1/c in the damping sweep)
discover_samples: int = 30  # unsettled trajectories examined for unknown attractors
sweep_dampings: list[float] = [0.00025, 0.0005, 0.001, 0.002, 0.004, 0.006, 0.0075]  # c values
sweep_grid: int = 150  # initial conditions per axis of the damping sweep
steps_per_period: int = 128  # integration steps per forcing period

# %%
import time

import matplotlib.pyplot as plt
import numpy as np

from pullin import Params, find_orbit
from pullin.basins import attractor, basins, discover
from pullin.cache import cached
from pullin.notebook import Outputs, check_parameters
from pullin.plotting import BASIN_COLORS, apply_style, basin_colors

cfg = check_parameters(
    globals(),
    ranges={
        "alpha": (0.0, 50.0),
        "Vd": (-10.0, 10.0),
        "f": (-10.0, 10.0),
        "omega": (0.05, 20.0),
        "c": (1e-6, 1.0),
        "grid": (2, 4000),
        "x_range": (-10.0, 0.999),
        "v_range": (-10.0, 10.0),
        "periods": (10, 10**7),
        "discover_samples": (0, 10_000),
        "sweep_dampings": (1e-6, 1.0),
        "sweep_grid": (2, 4000),
        "steps_per_period": (16, 4096),
    },
    intervals=("x_range", "v_range"),
)
apply_style()
out = Outputs(
    cfg.figure_dir,
    "05_basins",
    figures=["basins_fig7", "basins_vs_damping"],
    tables=["basin_fractions", "basin_fraction_errors", "basins_vs_damping"],
)
N = cfg.steps_per_period


def model(c):
    return Params(alpha=cfg.alpha, Vd=cfg.Vd, f=cfg.f, omega=cfg.omega, c=c)


def grid_of(n):
    return np.meshgrid(np.linspace(*cfg.x_range, n), np.linspace(*cfg.v_range, n))


def labelled(p, atts, n, periods):
    """Basins on an n x n grid, with the fallback: unknown attractors found among the
    unsettled trajectories are added and those trajectories labelled again (cached)."""
    X, V = grid_of(n)

    def compute():
        res = basins(p, X, V, atts, periods, steps_per_period=N, progress=True)
        found = discover(p, res, atts, samples=cfg.discover_samples) if cfg.discover_samples else []
        names, label = list(res.names), res.label.copy()
        if found:
            unsettled = label == names.index("UNSETTLED")
            again = basins(p, X[unsettled], V[unsettled], atts + found, periods, steps_per_period=N)
            names = list(again.names)
            label = np.where(unsettled, -1, label)
            # old labels keep their names; map them into the new list
            old = np.array([names.index(name) for name in res.names])
            label[~unsettled] = old[res.label[~unsettled]]
            label[unsettled] = again.label
        return {
            "label": label,
            "names": np.array(names),
            "settle": res.settle_period,
            "centres": np.concatenate([a.centres for a in atts + found]),
            "centre_names": np.array([a.name for a in atts + found for _ in a.centres]),
        }

    inputs = {
        "params": p,
        "x0": X,
        "v0": V,
        "periods": periods,
        "N": N,
        "attractors": [(a.name, a.centres, a.radius) for a in atts],
        "discover": cfg.discover_samples,
    }
    return cached("basins", inputs, compute)


# %% [markdown]
# ## Fig. 7

# %%
p = model(cfg.c)
T = attractor("T", find_orbit(p, 1, (0.03, 0.0), steps_per_period=N))
three = attractor("3T", find_orbit(p, 3, (-0.23, 0.0), steps_per_period=N))
print(
    f"capture radii: T {T.radius:.2e} (contraction {T.contraction:.5f} per period), "
    f"3T {three.radius:.2e} ({three.contraction:.5f} per 3 periods)"
)
started = time.perf_counter()
result = labelled(p, [T, three], cfg.grid, cfg.periods)
print(
    f"{cfg.grid}^2 initial conditions, horizon {cfg.periods}: {time.perf_counter() - started:.1f} s"
    " (0 if cached)"
)
names = [str(s) for s in result["names"]]
label = result["label"]
fractions = {name: float(np.mean(label == i)) for i, name in enumerate(names)}
half = label[::2, ::2]
fractions_half = {name: float(np.mean(half == i)) for i, name in enumerate(names)}
unsettled = fractions["UNSETTLED"]
print("fractions:", {k: round(v, 4) for k, v in fractions.items()})

# %%
colors = basin_colors(names)
cmap = plt.matplotlib.colors.ListedColormap(colors)
X, V = grid_of(cfg.grid)
fig, ax = plt.subplots(figsize=(6.2, 5.4))
ax.pcolormesh(
    X[0],
    V[:, 0],
    label,
    cmap=cmap,
    vmin=-0.5,
    vmax=len(names) - 0.5,
    shading="nearest",
    rasterized=True,
)
for name, marker in zip(result["centre_names"], result["centres"], strict=True):
    ax.plot(*marker, "o", ms=5, mfc="none", mec="k" if name in ("T", "3T") else "w", mew=1.3)
handles = [plt.Rectangle((0, 0), 1, 1, fc=col, ec="k", lw=0.5) for col in colors]
ax.legend(handles, [f"{n} ({fractions[n]:.3f})" for n in names], fontsize=7, loc="lower left")
ax.set_xlabel("x(0)")
ax.set_ylabel("x'(0)")
ax.set_title(
    rf"c = {cfg.c:g}, $\omega$ = {cfg.omega}: basins, {cfg.grid}$^2$ ICs, "
    f"horizon {cfg.periods}",
    fontsize=8,
)
fig.tight_layout()
out.figure(fig, "basins_fig7")

# %% [markdown]
# **Error estimate.** Labels of attractors, pull-in and escape are certain (capture ellipses and
# proved traps), so the horizon can only leave trajectories UNSETTLED: each attractor's true
# fraction lies in [f, f + f_UNSETTLED]. The grid error is estimated by the same fractions on
# the half-resolution subgrid.

# %%
out.table("basin_fractions", {"attractor": names, "fraction": [fractions[n] for n in names]})
out.table(
    "basin_fraction_errors",
    {
        "attractor": names,
        "fraction": [fractions[n] for n in names],
        "fraction_half_grid": [fractions_half[n] for n in names],
        "grid_error": [abs(fractions[n] - fractions_half[n]) for n in names],
        "horizon_error_bound": [
            unsettled if n not in ("PULL_IN", "ESCAPED", "UNSETTLED") else 0.0 for n in names
        ],
    },
)
assert fractions["ESCAPED"] == 0.0

# %% [markdown]
# ## Beyond the paper: the 3T basin as c approaches the 3T fold (c* = 7.89e-3)

# %%
rows = []
guess = (-0.23, 0.0)
for c in sorted(cfg.sweep_dampings):
    q = model(c)
    orbit3 = find_orbit(q, 3, guess, steps_per_period=N)
    guess = orbit3.points[0]
    atts = [
        attractor("T", find_orbit(q, 1, (0.03, 0.0), steps_per_period=N)),
        attractor("3T", orbit3),
    ]
    horizon = int(cfg.periods * cfg.c / c)
    res = labelled(q, atts, cfg.sweep_grid, max(horizon, 200))
    nm = [str(s) for s in res["names"]]
    fr = {name: float(np.mean(res["label"] == i)) for i, name in enumerate(nm)}
    rows.append(
        (
            c,
            horizon,
            fr.get("T", 0.0),
            fr.get("3T", 0.0),
            fr["PULL_IN"],
            fr["UNSETTLED"],
            1.0 - sum(fr.get(k, 0.0) for k in ("T", "3T", "PULL_IN", "ESCAPED", "UNSETTLED")),
        )
    )
rows = np.array(rows)
out.table(
    "basins_vs_damping",
    {
        "c": rows[:, 0],
        "horizon": rows[:, 1].astype(int),
        "T": rows[:, 2],
        "3T": rows[:, 3],
        "PULL_IN": rows[:, 4],
        "UNSETTLED": rows[:, 5],
        "other_attractors": rows[:, 6],
    },
)
print(np.round(rows, 4))

# %%
fig, ax = plt.subplots(figsize=(5.2, 3.4))
ax.semilogx(rows[:, 0], rows[:, 2], "o-", color=BASIN_COLORS["T"], label="T basin")
ax.semilogx(rows[:, 0], rows[:, 3], "s-", color=BASIN_COLORS["3T"], label="3T basin")
ax.semilogx(rows[:, 0], rows[:, 4], "^-", color="#dd8452", label="pull-in")
ax.axvline(7.889648569e-3, color="k", ls=":", lw=0.8)
ax.text(7.9e-3, 0.5, " 3T fold", fontsize=7)
ax.set_xlabel("c")
ax.set_ylabel(f"fraction of the {cfg.sweep_grid}$^2$ grid")
ax.legend(fontsize=7)
fig.tight_layout()
out.figure(fig, "basins_vs_damping")

# %%
manifest = out.finish()
print("\n".join(manifest["files"]))

# %% [markdown]
# ## Explore (interactive sessions only)
#
# The basin map at low resolution: the attractors are found afresh for each parameter set (the
# stable T orbit, and the 3T or any other orbit up to 20T by the fallback). It starts at c = 0.005,
# where 600 periods settle nearly every trajectory; at smaller c raise `periods` (the settling
# time grows as 1/c). Drag a box to zoom.

# %%
if cfg.interactive:
    from IPython.display import display

    from pullin.widgets import MapExplorer

    explorer = MapExplorer(
        model(0.005), x_range=cfg.x_range, v_range=cfg.v_range, quantity="basins", periods=600
    )
    display(explorer)
