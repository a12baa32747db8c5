"""The error estimate's promise, the error budget and an unreachable tol.

References come from ``docs/study/honesty_refs.json`` (grids down to h = 1/256,
written by ``scripts/honesty.py refs``); the cases here are the cheap ones of
``scripts/honesty.py run``.
"""

from __future__ import annotations

import json
import math
import pathlib

import pytest

import wedgecontact as wc

REFS = json.loads(
    (
        pathlib.Path(__file__).resolve().parents[1] / "docs" / "study" / "honesty_refs.json"
    ).read_text()
)


@pytest.mark.parametrize(
    "name, tol",
    [("A coated 0.3", 1e-4), ("A bare", 1e-3), ("A thin 0.05", 3e-4)],
)
def test_estimate_brackets_the_actual_error(name, tol):
    ref = REFS[name]
    sol = wc.solve(wc.Scene(**ref["scene"]), tol=tol)
    actual = abs(sol.force / ref["force"] - 1.0)
    # the reference is good to well below the tolerance
    assert ref["uncertainty"] < tol / 10
    assert actual <= tol, (sol.levels, actual)
    assert sol.error_estimate < tol
    assert sol.error_estimate >= actual / 2, (sol.levels, sol.error_estimate, actual)
    assert len(sol.levels) >= 3
    assert sol.force_value == "finest_grid"
    assert sol.force == sol.levels[-1][1]


@pytest.mark.parametrize(
    "name, tol", [("half-space flat circle 0.3", 3e-3), ("half-space cone 0.2", 3e-4)]
)
def test_punch_estimates_bracket_the_closed_forms(name, tol):
    ref = REFS[name]
    assert ref["uncertainty"] == 0.0  # Boussinesq, Love
    kw = dict(ref["scene"], punch=wc.Punch.from_dict(ref["scene"]["punch"]))
    sol = wc.solve(wc.Scene(**kw), tol=tol)
    actual = abs(sol.force / ref["force"] - 1.0)
    assert actual <= tol, (sol.levels, actual)
    assert actual / 2 <= sol.error_estimate < tol, (sol.levels, sol.error_estimate, actual)


def test_solution_reports_the_rule_and_the_budget():
    sol = wc.solve(wc.Scene(compliance=0.5), tol=1e-3)
    assert sol.estimate_rule in {"fitted", "clipped", "preasymptotic", "oscillating"}
    assert sol.kernel_tol == pytest.approx(1e-5)
    assert sol.residual_tol == 1e-10
    assert sol.residuals[-1] <= sol.residual_tol
    assert [h for h, _ in sol.levels] == [0.125, 0.0625, 0.03125][: len(sol.levels)]
    fixed = wc.solve(wc.Scene(compliance=0.5), h=1 / 16, kernel_tol=1e-9)
    assert fixed.kernel_tol == 1e-9
    assert [h for h, _ in fixed.levels] == [0.125, 0.0625]  # never coarser than 1/8
    assert math.isfinite(fixed.error_estimate)


def test_unreachable_tol_raises_tolerance_error_with_best():
    scene = wc.Scene(compliance=0.5)
    with pytest.raises(wc.ToleranceError) as info:
        wc.solve(scene, tol=1e-9)
    e = info.value
    assert isinstance(e, wc.ConvergenceError)
    assert e.tol == 1e-9
    assert isinstance(e.best, wc.Solution)
    assert e.best.h == 1 / 32  # decided after three small grids
    assert e.estimate == e.best.error_estimate > 1e-9
    assert "tol = 1e-9 cannot be reached" in str(e)
    assert "best" in e.hint


@pytest.mark.parametrize("bad", [0.0, -1e-6, 2e-3, math.nan, math.inf])
def test_bad_kernel_tol_is_a_value_error_naming_it(bad):
    with pytest.raises(ValueError, match="kernel_tol"):
        wc.solve(wc.Scene(), h=0.25, kernel_tol=bad)
