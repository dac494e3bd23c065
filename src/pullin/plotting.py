"""Figures: one style for every notebook, and byte-stable PNG and PDF output (no timestamps or
version strings in the metadata, written atomically so an interrupted run leaves no half
file)."""

from __future__ import annotations

import os
from pathlib import Path

from ._extras import require

require("paper", "matplotlib")  # (the [lab] extra brings it too)

import matplotlib as mpl  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

from .fates import Fate  # noqa: E402

# one colour per fate in every figure (pull-in and escape are told apart): fate maps, the
# amplitude map's unsafe starts, the basin maps' PULL_IN and ESCAPED, the explorers
FATE_COLORS = {Fate.BOUNDED: "#4c72b0", Fate.PULL_IN: "#dd8452", Fate.ESCAPED: "#8c8c8c"}

# basin maps: the central T orbit blue, the 3T orbit red, other attractors in EXTRA_COLORS
BASIN_COLORS = {
    "T": "#1f5fbf",
    "3T": "#d62728",
    "PULL_IN": FATE_COLORS[Fate.PULL_IN],
    "ESCAPED": FATE_COLORS[Fate.ESCAPED],
    "UNSETTLED": "#000000",
}
EXTRA_COLORS = ("#2ca02c", "#9467bd", "#17becf", "#8c564b")
# stable (elliptic, focus, node) and unstable (hyperbolic, saddle) orbits and branches
STABILITY_COLORS = {True: "#2a6f97", False: "#c0392b"}
# regular / chaotic maps (``pullin.chaos.Chaos`` by name): the fates keep their colours
CHAOS_COLORS = {
    "UNDECIDED": "#e3c16f",
    "REGULAR": "#4c72b0",
    "CHAOTIC": "#c44e52",
    "PULL_IN": FATE_COLORS[Fate.PULL_IN],
    "ESCAPED": FATE_COLORS[Fate.ESCAPED],
}
# the analytic curves of sections 2-3, the same in every figure
CURVE_COLORS = {"existence": "#1f3b73", "lemma": "k", "sknw19": "k", "small_c": "#8b3a0e"}


def basin_colors(names) -> list[str]:
    """One colour per label of a ``basins.BasinResult`` (its ``names``), in order."""
    return [BASIN_COLORS.get(n) or EXTRA_COLORS[i % len(EXTRA_COLORS)] for i, n in enumerate(names)]


STYLE = {
    "figure.dpi": 110,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.grid": False,
    "image.cmap": "viridis",
    "svg.hashsalt": "pullin",
    "pdf.compression": 6,
}

# matplotlib writes these unless told not to; None removes them
_PNG_METADATA = {"Software": None}
_PDF_METADATA = {"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None}


def apply_style() -> None:
    """Set the project's rcParams (call once at the top of a notebook)."""
    mpl.rcParams.update(STYLE)


def save_figure(fig: plt.Figure, stem: str | os.PathLike) -> list[Path]:
    """Write ``stem``.png and ``stem``.pdf without metadata that changes between runs, each
    to a temporary file first and renamed into place. Returns the two paths."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt, metadata in (("png", _PNG_METADATA), ("pdf", _PDF_METADATA)):
        path = stem.with_name(f"{stem.name}.{fmt}")
        tmp = path.with_name(f".{path.name}.tmp")
        fig.savefig(tmp, format=fmt, metadata=metadata)
        os.replace(tmp, path)
        paths.append(path)
    return paths
