"""The tolerances of the pinned numbers: how far each headline number of a notebook may move.
tests/test_pins.py recomputes every pinned number on a small case and compares it with its
committed value within these tolerances; the notebooks' own step checks use them too, to show
that their steps per period are fine enough (halving the step moves no published number by
more than its pin).

Each tolerance says why it holds: it is set by what the published digits claim and by the
discretisation error measured at N = 128 ("d128": the difference between N = 128 and 256),
never by the code compared with itself."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Tolerance:
    """An absolute tolerance, or relative to the pinned value if ``relative``; and why."""

    tolerance: float
    why: str
    relative: bool = False

    def allows(self, value: float, reference: float) -> bool:
        """Whether ``value`` is within the tolerance of ``reference``."""
        scale = abs(reference) if self.relative else 1.0
        return abs(value - reference) <= self.tolerance * scale


TOLERANCES: dict[str, Tolerance] = {
    # sections 2-3
    "free_period": Tolerance(1e-11, "Gauss-Legendre quadrature, converged to 1e-13", True),
    "pull_in_voltage": Tolerance(1e-6, "a fate from rest flips at one voltage; d128 1e-9", True),
    "sknw19_bisection": Tolerance(1e-8, "bisection to 1e-11 on fates from rest; d128 1e-11", True),
    "swing": Tolerance(5e-4, "a difference of extrema sampled at the steps; d128 = 5e-5"),
    # section 4: periodic orbits
    "T_point": Tolerance(1e-8, "d128 = 5e-11"),
    "T_rotation": Tolerance(1e-7, "d128 = 2e-11"),
    "3T_point": Tolerance(1e-7, "d128 = 2e-9; 1e-7 is below every plotted or tabulated digit"),
    "3T_rotation": Tolerance(3e-5, "d128 = 5e-6: the tangent map loses order at the kink"),
    "3T_multiplier": Tolerance(1e-3, "d128 = 3e-5 relative", True),
    "fold": Tolerance(2e-4, "4 significant digits published; d128 7e-8 to 9e-5", True),
    # the published c* of section 4's table: the fold at 2N, whose step-error estimate
    # |c(N) - c(2N)| (column c_fold_error) N = 2048 confirms with a margin of 6 or more
    "fold_2N": Tolerance(
        3e-4, "c* at 2N: its step-error estimate is 7e-8 (3T) to 2.7e-4 (10T) relative", True
    ),
    "orbit_end": Tolerance(
        1e-5,
        "the 3T fold in omega moves by 5e-13 from N = 128 to 1024 (DOP853: 5e-13); a fold "
        "point in c is reproducible to 1e-9 (its step error, 3e-6 to 3e-4, is the map's at N)",
    ),
    # section 4: ensembles (labels in the chaotic layer flip under any perturbation)
    "bounded_fraction_40": Tolerance(5 / 1600, "N = 128 -> 256 flips 3 of 1600 labels"),
    "basin_fraction_30": Tolerance(3 / 900, "N 128 -> 256 moves no label; N = 64 one"),
    "atlas_safe_fraction": Tolerance(6 / 2500, "N = 128 -> 256 moves 4 of 2500 labels"),
    "atlas_integrity_radius": Tolerance(0.96 / 49, "one grid spacing"),
    # beyond the paper: the frequency response (notebook 09; N = 256, d256 from its step check)
    "response_bifurcation": Tolerance(
        3e-5, "a located LP or PD: d256 1e-10 to 3e-8 (LP), up to 2e-5 (PD at omega = 0.26)", True
    ),
    "response_point": Tolerance(1e-4, "the orbit's point at a located bifurcation"),
    "response_amplitude": Tolerance(1e-4, "|X_1| of a stable T orbit", True),
    # beyond the paper: regular / chaotic labels (N = 64 moves 38 of 1600: N = 128 is needed)
    "regular_fraction": Tolerance(8 / 1600, "N = 128 -> 256 moves 4 of 1600 labels"),
    "atlas_regular_fraction": Tolerance(6 / 2500, "6 of 2500 labels, as the safe fraction"),
}


@dataclass(frozen=True)
class StepCheck:
    """A notebook's own check that its steps per period are fine enough: each quantity at N
    and at 2N, and whether they agree within its pinned tolerance."""

    steps_per_period: int
    quantity: tuple[str, ...]
    tolerance_name: tuple[str, ...]
    at_N: tuple[float, ...]
    at_2N: tuple[float, ...]

    @property
    def passes(self) -> tuple[bool, ...]:
        return tuple(
            TOLERANCES[t].allows(a, b)
            for t, a, b in zip(self.tolerance_name, self.at_N, self.at_2N, strict=True)
        )

    def table(self) -> dict[str, list]:
        """The check as columns for ``Outputs.table``."""
        tol = [TOLERANCES[t] for t in self.tolerance_name]
        return {
            "quantity": list(self.quantity),
            "steps_per_period": [self.steps_per_period] * len(self.quantity),
            "at_N": list(self.at_N),
            "at_2N": list(self.at_2N),
            "difference": [abs(a - b) for a, b in zip(self.at_N, self.at_2N, strict=True)],
            "tolerance": [
                t.tolerance * (abs(b) if t.relative else 1.0)
                for t, b in zip(tol, self.at_2N, strict=True)
            ],
            "within": [int(p) for p in self.passes],
        }


def step_check(compute, steps_per_period: int, tolerances: dict[str, str]) -> StepCheck:
    """Run ``compute(N)`` (a dict of named numbers) at N = ``steps_per_period`` and at 2N, and
    compare each number named in ``tolerances`` (quantity -> a key of TOLERANCES)."""
    a, b = compute(steps_per_period), compute(2 * steps_per_period)
    names = tuple(tolerances)
    return StepCheck(
        steps_per_period,
        names,
        tuple(tolerances[n] for n in names),
        tuple(float(a[n]) for n in names),
        tuple(float(b[n]) for n in names),
    )
