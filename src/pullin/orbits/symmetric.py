"""Symmetric periodic orbits of the conservative map (c = 0), found by 1-d root finding on the
symmetry lines of the reversible flow instead of a 2-d search."""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from ..fates import fate_rule
from ..integrate.flow import segment_flow
from ..integrate.schemes import DEFAULT_SCHEME, DEFAULT_STEPS_PER_PERIOD, check_int, tables
from ..model import Params
from .shooting import PeriodicOrbit, find_orbits


def symmetric_orbits(
    params: Params,
    period: int,
    x_range: tuple[float, float] = (-0.45, 0.6),
    *,
    samples: int = 400,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    scheme: str = DEFAULT_SCHEME,
) -> list[PeriodicOrbit]:
    """The symmetric nT orbits of the conservative map (c = 0) crossing v = 0 with x in
    ``x_range``, elliptic and hyperbolic.

    V(t) is even in t and in t - T/2, so the flow is reversible under (x, v, t) -> (x, -v, -t)
    and a symmetric orbit has v = 0 at t = 0 or at t = T/2 and again half its period later.
    Along each symmetry line v(t_0 + nT/2) is a function of x alone: its sign changes
    (``samples`` points, Brent to 1e-14), polished by ``find_orbit``, are the orbits. This finds
    every symmetric orbit crossing the lines in ``x_range``, without a 2-d search.


    Parameters
    ----------
    params : Params
        c must be 0.
    period : int
        n.
    x_range : (float, float)
        Where the orbits cross the symmetry lines.
    samples : int
        Sample points per symmetry line.
    steps_per_period, scheme
        The discretisation (N even).

    Returns
    -------
    list of PeriodicOrbit
        Distinct orbits, in the order found.
    """
    if params.c != 0:
        raise ValueError(f"params.c = {params.c}: symmetric orbits need c = 0 (reversibility)")
    n = check_int("period", period, 1)
    samples = check_int("samples", samples, 2)
    N = steps_per_period
    if N % 2:
        raise ValueError(f"steps_per_period = {N} must be even (half periods)")
    tab = tables(params, N, scheme)
    rule = fate_rule(params)
    halves = (tab.segment(0, N // 2), tab.segment(N // 2, N))
    xs = np.linspace(*x_range, samples)
    candidates = []
    for start in (0, 1):  # t_0 = 0 or T/2
        sequence = [halves[(start + k) % 2] for k in range(n)]

        def v_end(x, sequence=sequence):
            z = np.array([x, 0.0])
            for piece in sequence:
                z, _ = segment_flow(params, piece, z[0], z[1], rule)
            return z[1]

        values = np.full(samples, np.nan)
        for i, x in enumerate(xs):
            try:
                values[i] = v_end(x)
            except ValueError:
                pass
        ok = np.isfinite(values[:-1]) & np.isfinite(values[1:])
        for i in np.flatnonzero(ok & (values[:-1] * values[1:] < 0)):
            try:
                x0 = brentq(v_end, xs[i], xs[i + 1], xtol=1e-14)
            except ValueError:  # a pull-in between the samples
                continue
            z = np.array([x0, 0.0])
            if start == 1:  # carry the state at t = T/2 on to the section t = T
                z, _ = segment_flow(params, halves[1], z[0], z[1], rule)
            candidates.append(z)
    return find_orbits(params, n, candidates, steps_per_period=N, scheme=scheme)
