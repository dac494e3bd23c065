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
# # Beyond the paper: dynamical integrity and a pull-in safety atlas
#
# The MEMS literature (Lenci, Rega, Ruzziconi, Younis and co-workers) judges an operating point
# by the integrity of its safe basin, not by the mere existence of a stable orbit. For the
# section-4 device ((alpha, Vd) = (0.5, 0.01)):
#
# * **Erosion profiles**: the global integrity measure GIM (safe area), the integrity factor IF
#   (largest disc inside the safe basin) and the local measure LIM (largest disc centred on the
#   attractor) against the forcing amplitude f for several omega, at c = 0 (the bounded set) and
#   c = 1e-3 (the T basin and the 3T basin): GIM as a fraction of the grid's area, IF and LIM
#   as radii in phase-space units (divide by a reference of your choice, e.g. the unforced
#   value, as the literature does; `integrity_factor(..., reference_radius=...)`);
# * **A safety atlas**: the safe fraction and the integrity factor over the (omega, f) plane, with
#   Theorem 3.1's existence bound, computed as dask tasks, one per (omega, f), each cached.

# %% tags=["parameters"]
params_file: str = ""  # YAML file papermill ran this notebook from ("" when run by hand)
figure_dir: str = "../build/figures/interactive"  # where figures and tables are written
interactive: bool = True  # run the explorer cell at the end (false in every params file)
alpha: float = 0.5  # graphene nonlinearity (section 4)
Vd: float = 0.01  # DC voltage (section 4)
x_range: list[float] = [-0.41, 0.55]  # x0 interval of the grids
v_range: list[float] = [-0.41, 0.41]  # v0 interval of the grids
profile_omegas: list[float] = [1.2, 1.3, 1.35]  # omega values of the erosion profiles
profile_fs: list[float] = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4]  # forcing amplitudes
profile_grid: int = 80  # initial conditions per axis of the profiles
bounded_periods: int = 500  # horizon of the c 0 profiles
basin_c: float = 0.001  # damping of the basin profiles
basin_periods: int = 4000  # horizon of the basin profiles
atlas_omegas: int = 16  # omega values of the atlas over [1.1, 1.45]
atlas_fs: int = 16  # f values of the atlas over [0.05, 0.45]
atlas_grid: int = 50  # initial conditions per axis of each atlas tile
atlas_periods: int = 500  # horizon of each atlas tile
n_workers: int = 2  # dask workers of the LocalCluster
scheduler_address: str = ""  # an existing dask scheduler ("" starts a LocalCluster)
scaling_tiles: int = 8  # tiles timed on 1 and on 2 workers

# %%
import math
import tempfile
import time

import matplotlib.pyplot as plt
import numpy as np

from pullin import OrbitNotFound, Params, find_orbit, scan
from pullin.atlas import AtlasSpec, safety_atlas
from pullin.basins import attractor, basins
from pullin.bounds import a_alpha
from pullin.cache import cache_directory
from pullin.integrity import gim, integrity_factor, lim
from pullin.notebook import Outputs, check_parameters
from pullin.orbits import symmetric_orbits
from pullin.plotting import apply_style

cfg = check_parameters(
    globals(),
    ranges={
        "alpha": (0.0, 50.0),
        "Vd": (-10.0, 10.0),
        "x_range": (-10.0, 0.999),
        "v_range": (-10.0, 10.0),
        "profile_omegas": (0.05, 20.0),
        "profile_fs": (0.0, 10.0),
        "profile_grid": (4, 4000),
        "bounded_periods": (1, 10**6),
        "basin_c": (1e-6, 1.0),
        "basin_periods": (10, 10**7),
        "atlas_omegas": (2, 1000),
        "atlas_fs": (2, 1000),
        "atlas_grid": (4, 4000),
        "atlas_periods": (1, 10**6),
        "n_workers": (1, 256),
        "scaling_tiles": (1, 1000),
    },
    intervals=("x_range", "v_range"),
)
apply_style()
out = Outputs(
    cfg.figure_dir,
    "07_integrity",
    figures=["integrity_erosion", "safety_atlas"],
    tables=["integrity_erosion", "safety_atlas", "atlas_scaling"],
)
xs = np.linspace(*cfg.x_range, cfg.profile_grid)
vs = np.linspace(*cfg.v_range, cfg.profile_grid)
X, V = np.meshgrid(xs, vs)
f_exist = math.sqrt(a_alpha(cfg.alpha)) - abs(cfg.Vd)  # V_M^2 = (Vd + f)^2 <= A_alpha
print(
    f"Theorem 3.1 guarantees a T-periodic solution for f <= {f_exist:.4f}; the pull-in lemma "
    f"needs |delta| = f/Vd < 1, i.e. f < {abs(cfg.Vd)}: it says nothing here"
)

# %% [markdown]
# ## Erosion profiles

# %%
rows = []
for omega in cfg.profile_omegas:
    for f in cfg.profile_fs:
        p0 = Params(alpha=cfg.alpha, Vd=cfg.Vd, f=f, omega=omega)
        safe = scan(p0, X, V, cfg.bounded_periods).fate == 0
        try:
            centre0 = find_orbit(p0, 1, (0.03, 0.0)).points[0]
            lim0 = lim(safe, xs, vs, centre0) if xs[0] <= centre0[0] <= xs[-1] else 0.0
        except OrbitNotFound:
            lim0 = 0.0
        pc = p0.replace(c=cfg.basin_c)
        atts, lims = [], {}
        try:
            atts.append(attractor("T", find_orbit(pc, 1, (0.03, 0.0))))
        except (OrbitNotFound, ValueError):
            pass
        # the 3T attractor continues the elliptic symmetric 3T orbit of the conservative map
        for conservative in symmetric_orbits(p0, 3, tuple(cfg.x_range)):
            if not conservative.stable:
                continue
            try:
                atts.append(attractor("3T", find_orbit(pc, 3, conservative.points[0])))
                break
            except (OrbitNotFound, ValueError):
                continue
        measures = {}
        if atts:
            res = basins(pc, X, V, atts, cfg.basin_periods)
            for name in ("T", "3T"):
                if name in res.names and name in [a.name for a in atts]:
                    mask = res.label == res.names.index(name)
                    a = next(a for a in atts if a.name == name)
                    inside = [
                        z for z in a.centres if xs[0] <= z[0] <= xs[-1] and vs[0] <= z[1] <= vs[-1]
                    ]
                    measures[name] = (
                        gim(mask, xs, vs),
                        integrity_factor(mask, xs, vs),
                        min((lim(mask, xs, vs, z) for z in inside), default=0.0),
                    )
        rows.append(
            dict(
                omega=omega,
                f=f,
                gim_bounded=gim(safe, xs, vs),
                if_bounded=integrity_factor(safe, xs, vs),
                lim_bounded=lim0,
                gim_T=measures.get("T", (0, 0, 0))[0],
                if_T=measures.get("T", (0, 0, 0))[1],
                lim_T=measures.get("T", (0, 0, 0))[2],
                gim_3T=measures.get("3T", (0, 0, 0))[0],
                if_3T=measures.get("3T", (0, 0, 0))[1],
                lim_3T=measures.get("3T", (0, 0, 0))[2],
            )
        )
table = {k: np.array([r[k] for r in rows], dtype=float) for k in rows[0]}
out.table("integrity_erosion", table)

# %%
fig, axes = plt.subplots(1, 3, figsize=(12, 3.5), sharey=True)
keys = [
    ("bounded", "c = 0: bounded set"),
    ("T", f"c = {cfg.basin_c:g}: T basin"),
    ("3T", f"c = {cfg.basin_c:g}: 3T basin"),
]
for ax, (key, title) in zip(axes, keys, strict=True):
    for i, omega in enumerate(cfg.profile_omegas):
        sel = table["omega"] == omega
        for m, style in (("gim", "-"), ("if", "--"), ("lim", ":")):
            ax.plot(
                table["f"][sel],
                table[f"{m}_{key}"][sel],
                style,
                color=f"C{i}",
                label=f"{m.upper()}, $\\omega$ = {omega}" if key == "bounded" else None,
            )
    ax.axvline(f_exist, color="k", lw=0.8)
    ax.text(f_exist, 1.02, " Thm 3.1", fontsize=7)
    ax.set_title(title)
    ax.set_xlabel("forcing amplitude f")
axes[0].set_ylabel("GIM (fraction of the grid); IF, LIM (radius)")
axes[0].legend(fontsize=6, ncol=1)
fig.tight_layout()
out.figure(fig, "integrity_erosion")

# %% [markdown]
# ## The safety atlas (dask)

# %%
spec = AtlasSpec(
    alpha=cfg.alpha,
    Vd=cfg.Vd,
    c=0.0,
    x_range=tuple(cfg.x_range),
    v_range=tuple(cfg.v_range),
    grid=cfg.atlas_grid,
    periods=cfg.atlas_periods,
)
omegas = np.linspace(1.1, 1.45, cfg.atlas_omegas)
fs = np.linspace(0.05, 0.45, cfg.atlas_fs)
started = time.perf_counter()
atlas = safety_atlas(
    spec,
    omegas,
    fs,
    cache_directory() / "atlas",
    scheduler_address=cfg.scheduler_address or None,
    n_workers=cfg.n_workers,
)
atlas_wall = time.perf_counter() - started
print(
    f"atlas: {omegas.size} x {fs.size} tiles, {cfg.atlas_grid}^2 ICs x {cfg.atlas_periods} periods "
    f"each: {atlas_wall:.1f} s (0 if cached)"
)
W, F = np.meshgrid(omegas, fs, indexing="ij")
out.table(
    "safety_atlas", {"omega": W.ravel(), "f": F.ravel(), **{k: v.ravel() for k, v in atlas.items()}}
)

# %%
scaling = []
sub = [(w, f) for w in omegas[:2] for f in fs[: max(1, cfg.scaling_tiles // 2)]]
for threads in (None, 1):  # numba's default (all cores per task), or one thread per task
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            safety_atlas(
                spec,
                sorted({w for w, _ in sub}),
                sorted({f for _, f in sub}),
                tmp,
                n_workers=workers,
                threads_per_task=threads,
            )
            scaling.append((workers, threads or 0, len(sub), time.perf_counter() - t0))
for threads in (0, 1):
    one, two = (s[3] for s in scaling if s[1] == threads)
    print(
        f"numba threads per task {'all' if threads == 0 else threads}: 1 worker {one:.2f} s, "
        f"2 workers {two:.2f} s, speed-up {one / two:.2f}x (cluster start included)"
    )
out.table(
    "atlas_scaling",
    {
        "workers": [s[0] for s in scaling],
        "numba_threads_per_task": [s[1] for s in scaling],
        "tiles": [s[2] for s in scaling],
        "wall_s": [s[3] for s in scaling],
    },
)

# %%
fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
for ax, key, label in (
    (axes[0], "safe_fraction", "safe (bounded) fraction of the grid"),
    (axes[1], "integrity_radius", "integrity factor (radius)"),
):
    mesh = ax.pcolormesh(omegas, fs, atlas[key].T, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=label)
    ax.axhline(f_exist, color="w", lw=1.2, ls="--")
    ax.text(omegas[0], f_exist + 0.005, " Theorem 3.1 existence bound", color="w", fontsize=7)
    ax.set_xlabel(r"$\omega$")
axes[0].set_ylabel("f")
fig.suptitle(
    f"c = 0, from {cfg.atlas_grid}$^2$ initial conditions, {cfg.atlas_periods} periods", fontsize=8
)
fig.tight_layout()
out.figure(fig, "safety_atlas")

# %%
manifest = out.finish()
print("\n".join(manifest["files"]))

# %% [markdown]
# ## Explore (interactive sessions only)
#
# The safe basin (bounded initial conditions, coloured by amplitude) whose integrity this
# notebook measures, for any forcing; drag a box to zoom into its eroded edge.

# %%
if cfg.interactive:
    from IPython.display import display

    from pullin.widgets import MapExplorer

    explorer = MapExplorer(
        Params(alpha=cfg.alpha, Vd=cfg.Vd, f=0.3, omega=1.3),
        x_range=cfg.x_range,
        v_range=cfg.v_range,
        quantity="amplitude",
    )
    display(explorer)
