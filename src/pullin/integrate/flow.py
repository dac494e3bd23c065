"""One trajectory at a time: P^n with its Jacobian DP^n (``map_jacobian``), the flow map of a
piece of a period and those of all the segments of a shooting orbit in one call (multiple
shooting), and the states at every step (``trajectory``)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..fates import Fate, FateRule, fate_rule
from ..model import Params
from ._kernels import segments_kernel, tangent_kernel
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


def stack_segments(pieces: Sequence[Tables]) -> tuple:
    """The q pieces of one period (``Tables.segment``, in order) as the stacked tables that
    ``segment_flows`` takes: their start kicks' V^2, their kick tables as rows of (q, L) arrays
    (zero-padded to the longest piece) and each piece's length."""
    first = pieces[0]
    lengths = np.array([piece.kick_w.size for piece in pieces], dtype=np.int64)
    kick_w = np.zeros((len(pieces), int(lengths.max())))
    kick_V2 = np.zeros_like(kick_w)
    for r, piece in enumerate(pieces):
        kick_w[r, : lengths[r]] = piece.kick_w
        kick_V2[r, : lengths[r]] = piece.kick_V2
    start_V2 = np.array([piece.kick0_V2 for piece in pieces])
    return (first.kick0_w, start_V2, kick_w, kick_V2, lengths, first.drift_g, first.drift_e,
            first.stages)  # fmt: skip


def segment_flows(
    params: Params, stacked: tuple, Z: np.ndarray, rule: FateRule, *, chained: bool = False
) -> tuple[np.ndarray, np.ndarray, int]:
    """The flow maps and Jacobians of the m = len(Z) segments of a shooting orbit, segment j
    being piece j % q of ``stacked`` (``stack_segments``), from Z[j] (or, ``chained``, from
    segment j - 1's image: Z[0] carried forward), in one kernel call: (images (m, 2),
    Jacobians (m, 2, 2), the first segment that pulled in or escaped, -1 if none). Each
    segment's numbers are ``segment_flow``'s to the last bit."""
    start = np.ascontiguousarray(Z, dtype=float)
    return segments_kernel(start, chained, *stacked, _model(params), rule.packed())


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
