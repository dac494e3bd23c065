"""One trajectory at a time: P^n with its Jacobian DP^n (``map_jacobian``), the flow map of a
piece of a period (multiple shooting), and the states at every step (``trajectory``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fates import Fate, FateRule, fate_rule
from ..model import Params
from ._kernels import tangent_kernel
from .ensemble import initial_conditions
from .schemes import DEFAULT_SCHEME, DEFAULT_STEPS_PER_PERIOD, Tables, check_int, tables


@dataclass(frozen=True)
class MapJacobian:
    """P^n at a point and its Jacobian: ``image`` = (x_n, v_n), ``jacobian`` = DP^n (2 x 2,
    the tangent map of the same splitting), after n = ``periods`` periods of ``params``."""

    params: Params
    periods: int
    image: np.ndarray
    jacobian: np.ndarray
    steps_per_period: int
    scheme: str


@dataclass(frozen=True)
class Trajectory:
    """The states at t = 0 and at every step end t = k h (h = T/N) up to the step at which the
    fate was decided (``fate``; BOUNDED: the whole horizon)."""

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    fate: Fate


def _model(params: Params) -> tuple[float, float]:
    return (params.alpha, params.cubic)


def map_jacobian(
    params: Params,
    x0: float,
    v0: float,
    periods: int = 1,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    scheme: str = DEFAULT_SCHEME,
    rule: FateRule | None = None,
) -> MapJacobian:
    """P^n(x0, v0) and the Jacobian DP^n (n = ``periods``) from the variational equations of
    the same scheme.


    Parameters
    ----------
    params : Params
    x0, v0 : float
        The point.
    periods : int
        n, the power of the stroboscopic map.
    steps_per_period, scheme
        The discretisation (as for ``scan``).
    rule : FateRule, optional
        The fate rule (default ``fate_rule(params)``).

    Returns
    -------
    MapJacobian
        ``image`` and ``jacobian``; det(jacobian) = exp(-c n T) (Liouville).

    Raises
    ------
    ValueError
        When the trajectory pulls in or escapes before t = nT, where P^n is undefined.
    """
    n = check_int("periods", periods, 1)
    (x,), (v,) = initial_conditions([x0], [v0])
    tab = tables(params, steps_per_period, scheme)
    rule = rule or fate_rule(params)
    xn, vn, jac, code = tangent_kernel(
        float(x), float(v), n, tab.packed(), _model(params), rule.packed(), np.empty((0, 2))
    )
    if code != 0:
        raise ValueError(
            f"P^{n} is undefined at (x, v) = ({x0}, {v0}): the trajectory "
            f"{Fate(code).name} before t = {n} T"
        )
    return MapJacobian(params, n, np.array([xn, vn]), jac, tab.steps, scheme)


def segment_flow(params: Params, tab: Tables, x: float, v: float, rule: FateRule):
    """The flow map of the table segment ``tab`` (``Tables.segment``) and its Jacobian at
    (x, v), as ((x', v'), J); raises ``ValueError`` if the trajectory pulls in or escapes."""
    xn, vn, jac, code = tangent_kernel(
        float(x), float(v), 1, tab.packed(), _model(params), rule.packed(), np.empty((0, 2))
    )
    if code != 0:
        raise ValueError(f"the flow from ({x}, {v}) {Fate(code).name} within the segment")
    return np.array([xn, vn]), jac


def segment_path(params: Params, tab: Tables, x: float, v: float, rule: FateRule) -> np.ndarray:
    """The states (x, v) at the step ends of the segment ``tab`` from (x, v) (first row: the
    start); raises ``ValueError`` if the trajectory pulls in or escapes."""
    rows = np.empty((tab.steps + 1, 2))
    *_, code = tangent_kernel(
        float(x), float(v), 1, tab.packed(), _model(params), rule.packed(), rows
    )
    if code != 0:
        raise ValueError(f"the flow from ({x}, {v}) {Fate(code).name} within the segment")
    return rows


def trajectory(
    params: Params,
    x0: float,
    v0: float,
    periods: int = 1,
    *,
    steps_per_period: int = DEFAULT_STEPS_PER_PERIOD,
    scheme: str = DEFAULT_SCHEME,
) -> Trajectory:
    """The state at t = 0 and at every step end t = k h, h = T/N, over ``periods`` periods
    from (x0, v0), up to the step at which the trajectory pulls in or escapes. Meant for the
    extrema and norms of periodic solutions (the amplitude lemmas); an extremum between two
    steps is missed by at most h^2 max|x''| / 8.

    Parameters
    ----------
    params : Params
        The model.
    x0, v0 : float
        The start.
    periods : int
        Periods.
    steps_per_period, scheme
        The discretisation.

    Returns
    -------
    Trajectory
        t, x(t), v(t) and the fate.
    """
    periods = check_int("periods", periods, 1)
    (x,), (v,) = initial_conditions([x0], [v0])
    tab = tables(params, steps_per_period, scheme)
    path = np.full((periods * tab.steps + 1, 2), np.nan)
    *_, code = tangent_kernel(
        float(x), float(v), periods, tab.packed(), _model(params), fate_rule(params).packed(), path
    )
    last = int(np.flatnonzero(np.isfinite(path[:, 0]))[-1])
    t = np.arange(last + 1) * (params.period / tab.steps)
    return Trajectory(t, path[: last + 1, 0].copy(), path[: last + 1, 1].copy(), Fate(code))
