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
# # Section 4, Fig. 3: the amplitude map at omega = 1.3, c = 0
#
# The amplitude max |x(t)| of the solution from each initial condition of an equally spaced
# grid over (-0.4, 0.55) x (-0.4, 0.4) (500 x 500 in the paper profile), at
# (alpha, Vd, f, omega, c) = (0.5, 0.01, 0.3, 1.3, 0); initial conditions whose solution leaves
# (pulls in, or escapes) are left white, the T-periodic point and the 3T chain are marked. Beside
# it, a convergence study: the bounded fraction against the horizon and against the step, so a
# reader knows what the picture depends on.
#
# The paper says the white points "run away to infinity". They do not: on this domain every
# solution that leaves does so by **pull-in** (x -> 1); none escapes to x -> -inf (the
# fate labels tell the two apart, and the table below counts both).

# %% tags=["parameters"]
params_file: str = ""  # YAML file papermill ran this notebook from ("" when run by hand)
figure_dir: str = "../build/figures/interactive"  # where figures and tables are written
interactive: bool = True  # run the explorer cell at the end (false in every params file)
alpha: float = 0.5  # graphene nonlinearity (section 4)
Vd: float = 0.01  # DC voltage (section 4)
f: float = 0.3  # AC amplitude (section 4)
omega: float = 1.3  # forcing frequency of Fig. 3
grid: int = 500  # initial conditions per axis
x_range: list[float] = [-0.4, 0.55]  # x0 interval of Fig. 3
v_range: list[float] = [-0.4, 0.4]  # v0 interval of Fig. 3
periods: int = 5000  # horizon of the map, in forcing periods
horizons: list[int] = [100, 200, 500, 1000, 2000, 5000]  # horizons of the convergence study
step_grid: int = 150  # initial conditions per axis of the step study
step_periods: int = 1000  # horizon of the step study
steps: list[int] = [64, 128, 256]  # steps per period of the step study
steps_per_period: int = 128  # steps per period of the map

# %%
import time

import matplotlib.pyplot as plt
import numpy as np

from pullin import Fate, Params, find_orbit, scan
from pullin.cache import cached
from pullin.notebook import Outputs, check_parameters
from pullin.orbits import symmetric_orbits
from pullin.plotting import apply_style

cfg = check_parameters(
    globals(),
    ranges={
        "alpha": (0.0, 50.0),
        "Vd": (-10.0, 10.0),
        "f": (-10.0, 10.0),
        "omega": (0.05, 20.0),
        "grid": (2, 4000),
        "x_range": (-10.0, 0.999),
        "v_range": (-10.0, 10.0),
        "periods": (1, 10**6),
        "horizons": (1, 10**6),
        "step_grid": (2, 4000),
        "step_periods": (1, 10**6),
        "steps": (8, 4096),
        "steps_per_period": (8, 4096),
    },
    intervals=("x_range", "v_range"),
)
if max(cfg.horizons) > cfg.periods:
    raise ValueError(f"{cfg.params_file}: horizons = {cfg.horizons} must not exceed periods")
apply_style()
out = Outputs(
    cfg.figure_dir,
    "04_amplitudes",
    figures=["amplitude_map", "amplitude_convergence"],
    tables=["amplitude_convergence", "amplitude_fates"],
)
p = Params(alpha=cfg.alpha, Vd=cfg.Vd, f=cfg.f, omega=cfg.omega)
xs = np.linspace(*cfg.x_range, cfg.grid)
vs = np.linspace(*cfg.v_range, cfg.grid)
X0, V0 = np.meshgrid(xs, vs)

# %% [markdown]
# ## The map (cached on disk under its parameters and the code version)


# %%
def amplitude_scan(params, X, V, periods, N):
    def compute():
        res = scan(params, X, V, periods, steps_per_period=N, progress=True)
        return {"fate": res.fate, "exit_period": res.exit_period, "amplitude": res.amplitude}

    inputs = {"params": params, "x0": X, "v0": V, "periods": periods, "N": N}
    return cached("amplitude", inputs, compute)


started = time.perf_counter()
amp = amplitude_scan(p, X0, V0, cfg.periods, cfg.steps_per_period)
wall = time.perf_counter() - started
fate = amp["fate"]
print(f"{cfg.grid}^2 initial conditions x {cfg.periods} periods: {wall:.1f} s (0 if cached)")
fractions = {f.name: float(np.mean(fate == f)) for f in Fate}
print("fractions:", fractions)
assert fractions["ESCAPED"] == 0.0, "a trajectory escaped to -inf on Fig. 3's domain"

# %%
T = find_orbit(p, 1, (0.03, 0.0), steps_per_period=cfg.steps_per_period)
three = symmetric_orbits(p, 3, tuple(cfg.x_range), steps_per_period=cfg.steps_per_period)
shown = np.where(fate == Fate.BOUNDED, amp["amplitude"], np.nan)
fig, ax = plt.subplots(figsize=(6.2, 5))
mesh = ax.pcolormesh(xs, vs, shown, cmap="viridis", shading="nearest", rasterized=True)
fig.colorbar(mesh, ax=ax, label=r"amplitude $\max_t |x(t)|$")
ax.plot(*T.points[0], "P", ms=9, color="w", mec="k", label="T-periodic point")
for o in three:
    ax.plot(
        o.points[:, 0],
        o.points[:, 1],
        "o" if o.stable else "x",
        ms=5,
        color="r",
        mfc="none",
        mew=1.2,
        label=f"3T {'elliptic' if o.stable else 'hyperbolic'}",
    )
ax.set_xlabel("x(0)")
ax.set_ylabel("x'(0)")
ax.set_title(
    rf"$\omega$ = {cfg.omega}, c = 0, {cfg.grid}$^2$ ICs, {cfg.periods} periods; "
    "white: pull-in",
    fontsize=8,
)
ax.legend(fontsize=7, loc="lower left")
fig.tight_layout()
out.figure(fig, "amplitude_map")

# %% [markdown]
# ## What the picture depends on
#
# The bounded fraction against the horizon comes from the same scan (a trajectory that pulls in
# during period k is bounded at every horizon below k). Against the step: the same question on a
# coarser grid at a shorter horizon with N = 64, 128, 256 steps per period.

# %%
exit_period = amp["exit_period"]
rows = []
for H in cfg.horizons:
    bounded_at_H = np.mean((exit_period == -1) | (exit_period > H))
    rows.append(("horizon", H, cfg.steps_per_period, cfg.grid, float(bounded_at_H)))
Xs, Vs = np.meshgrid(
    np.linspace(*cfg.x_range, cfg.step_grid), np.linspace(*cfg.v_range, cfg.step_grid)
)
labels = {}
for N in cfg.steps:
    res = amplitude_scan(p, Xs, Vs, cfg.step_periods, N)
    labels[N] = res["fate"]
    rows.append(
        ("step", cfg.step_periods, N, cfg.step_grid, float(np.mean(res["fate"] == Fate.BOUNDED)))
    )
reference = labels[max(cfg.steps)]
flips = {N: float(np.mean(labels[N] != reference)) for N in cfg.steps}
print(
    "bounded fraction against the horizon:",
    [(r[1], round(r[4], 4)) for r in rows if r[0] == "horizon"],
)
print(
    "against the step:",
    [(r[2], round(r[4], 4)) for r in rows if r[0] == "step"],
    "; labels differing from the finest step:",
    flips,
)
out.table(
    "amplitude_convergence",
    {
        "study": [r[0] for r in rows],
        "periods": [r[1] for r in rows],
        "steps_per_period": [r[2] for r in rows],
        "grid": [r[3] for r in rows],
        "bounded_fraction": [r[4] for r in rows],
        "labels_differing_from_finest_step": [
            flips.get(r[2], 0.0) if r[0] == "step" else 0.0 for r in rows
        ],
    },
)
out.table(
    "amplitude_fates",
    {
        "fate": list(fractions),
        "fraction": list(fractions.values()),
        "grid": [cfg.grid] * len(fractions),
        "periods": [cfg.periods] * len(fractions),
    },
)

# %%
fig, (ax, ax2) = plt.subplots(1, 2, figsize=(8.5, 3.2))
hz = [r for r in rows if r[0] == "horizon"]
ax.semilogx([r[1] for r in hz], [r[4] for r in hz], "o-")
ax.set_xlabel("horizon (periods)")
ax.set_ylabel("bounded fraction")
ax.set_title(f"{cfg.grid}$^2$ grid, N = {cfg.steps_per_period}")
st = [r for r in rows if r[0] == "step"]
ax2.semilogx([r[2] for r in st], [r[4] for r in st], "s-", base=2)
ax2.set_xlabel("steps per period N")
ax2.set_title(f"{cfg.step_grid}$^2$ grid, {cfg.step_periods} periods")
fig.tight_layout()
out.figure(fig, "amplitude_convergence")

# %% [markdown]
# The bounded set shrinks slowly with the horizon (chaotic layers at the edge of the islands leak
# for a long time) and is insensitive to the step: the few labels that change with N lie in the
# chaotic layer, where the fate at a finite horizon flips under any perturbation.

# %%
manifest = out.finish()
print("\n".join(manifest["files"]))

# %% [markdown]
# ## Explore (interactive sessions only)
#
# The amplitude map at low resolution for any parameters; drag a box on it to recompute that
# region at a higher resolution ("full view" returns).

# %%
if cfg.interactive:
    from IPython.display import display

    from pullin.widgets import MapExplorer

    explorer = MapExplorer(p, x_range=cfg.x_range, v_range=cfg.v_range, quantity="amplitude")
    display(explorer)
