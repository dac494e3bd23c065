"""The numbers the prose states (README.md and the notebooks' narrative) against the committed
tables they come from: a sentence that says "0.73" must agree with figures/, so a rerun that
moves a number fails here until the text is fixed too."""

import re
from pathlib import Path

import numpy as np
import pytest

from pullin.paper.notebook import read_table

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def table(name: str) -> dict:
    return read_table(ROOT / "figures" / f"{name}.csv")


def row(t: dict, **match) -> int:
    (i,) = [
        k
        for k in range(len(next(iter(t.values()))))
        if all(np.isclose(t[key][k], value) for key, value in match.items())
    ]
    return i


def damping(omega: float, n: int) -> dict:
    t = table("damping_threshold_checks")
    i = row(t, omega=omega, period=n)
    return {k: v[i] for k, v in t.items()}


def test_the_paper_over_ours_ratios_of_notebook_06():
    """'paper/ours = 0.67 (fold and procedure) to 0.70 (strict) for 7T, and 0.73 for 10T'."""
    text = (ROOT / "notebooks" / "06_damping_thresholds.py").read_text()
    assert (
        "paper/ours = 0.67 (fold and\n# procedure) to 0.70 (strict) for 7T, and 0.73 for 10T"
        in text
    )
    seven, ten = damping(1.21, 7), damping(1.21, 10)
    for key in ("c_fold", "c_procedure"):
        assert round(seven["c_paper"] / seven[key], 2) == 0.67
    assert round(seven["c_paper"] / seven["c_procedure_strict"], 2) == 0.70
    for key in ("c_fold", "c_procedure", "c_procedure_strict"):
        assert round(ten["c_paper"] / ten[key], 2) == 0.73


def test_the_damping_table_of_the_readme():
    """Every value of the README's table of c* equals the committed one to its printed digits."""
    section = README[README.index("| omega | orbit | paper c*") :]
    lines = [line for line in section.splitlines()[2:] if line.startswith("| 1.")]
    assert len(lines) == 5
    for line in lines:
        cells = [c.strip() for c in line.strip("|").split("|")]
        omega, n = float(cells[0]), int(cells[1].rstrip("T"))
        d = damping(omega, n)
        for text, key in zip(
            cells[2:6], ("c_paper", "c_fold", "c_procedure", "c_procedure_strict"), strict=True
        ):
            printed = float(text)
            digits = len(text.split("e")[0].replace(".", "").lstrip("0"))
            assert d[key] == pytest.approx(printed, rel=0.6 * 10 ** (1 - digits)), (line, key)


def test_the_paper_values_lie_below_the_fold():
    """'The paper's values ... lie 20-33 % below the fold' (paper/fold = 0.67-0.80)."""
    t = table("damping_thresholds")
    ratios = t["c_paper"] / t["c_fold"]
    assert "20-33 % below the fold" in README
    assert round(1 - ratios.max(), 2) >= 0.19 and round(1 - ratios.min(), 2) <= 0.34


def test_the_pull_in_lemma_ratio():
    """The README's 'its voltage is 3.8-36x the simulated pull-in voltage'."""
    t = table("pull_in_lemma")
    ratio = t["lam_sufficient"] / t["lam_pull_in_c0"]
    assert "3.8-36x the simulated pull-in voltage" in README
    assert round(ratio.min(), 1) == 3.8 and round(ratio.max()) == 36


def test_the_dynamic_over_static_ratio():
    """'dynamic pull-in is 0.80-0.84 of the static A_alpha'."""
    t = table("sknw19_pull_in")
    ratio = t["lambda2_sknw19"] / t["A_alpha_static"]
    assert "0.80-0.84 of the static A_alpha" in README
    assert round(ratio.min(), 2) == 0.80 and round(ratio.max(), 2) == 0.84


def test_the_lemma_3_3_counterexample():
    """The README's counterexample to the printed Lemma 3.3 (swing 0.536 against 0.0372) is the
    one test_pins recomputes."""
    assert re.search(r"swing 0\.536 vs\.? (the printed )?bound 0\.0372", README)
