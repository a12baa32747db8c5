"""The error estimate's promise, the error budget and an unreachable tol.

Every reference is independent of the estimator it checks:

* closed forms on the half-space (Hertz, Boussinesq, Love), under displacement
  control (the estimate is of ``P``) and force control (of ``delta``);
* for wedge scenes, grids finer than the one the solve stopped on, from
  ``docs/study/honesty_refs.json`` (written by ``scripts/honesty.py refs``), with
  the uncertainty of ``scripts/honesty.py``'s ``from_levels`` (no order assumed),
  and the solution re-checked by the independent numpy operator of
  ``wedgecontact.study.checks``.
"""

from __future__ import annotations

import json
import math
import pathlib

import pytest

import wedgecontact as wc
from wedgecontact.study import checks

ROOT = pathlib.Path(__file__).resolve().parents[1]
REFS = json.loads((ROOT / "docs" / "study" / "honesty_refs.json").read_text())
PI = math.pi


def hertz_force(delta: float, a0: float = 0.3) -> float:
    """Hertz, E* = 1/pi, R = 1/(2 a0): P = 4/(3 pi) sqrt(R) delta^1.5."""
    return 4 / (3 * PI) * math.sqrt(1 / (2 * a0)) * delta**1.5


def hertz_delta(force: float, a0: float = 0.3) -> float:
    return (3 * PI * force / (4 * math.sqrt(1 / (2 * a0)))) ** (2 / 3)


def from_levels(levels):
    """As scripts/honesty.py: the limit within the last difference beyond the
    finest value when the differences shrink at least twofold."""
    v = [lv[1] for lv in levels]
    d1, d2 = v[-2] - v[-3], v[-1] - v[-2]
    if d1 * d2 > 0 and abs(d2) <= abs(d1) / 2:
        return v[-1] + d2 / 2, abs(d2) / 2 / abs(v[-1] + d2 / 2)
    return v[-1], max(abs(d1), abs(d2)) / abs(v[-1])


def half_space(**kw):
    return wc.Scene(lam=math.inf, a0=0.3, b0=0.3, **kw)


@pytest.mark.parametrize(
    "kw, tol",
    [
        (dict(compliance=0.0, delta=0.08), 3e-4),
        # issue 19: A = 1e-300 under-reported 3x with the coated order 2
        (dict(compliance=1e-300, delta=0.08), 3e-4),
        (dict(compliance=1e-300, delta=0.08), 1e-4),
        # issue 19: a small contact, pre-asymptotic on coarse grids, was refused at 1/32
        (dict(compliance=0.0, delta=0.02), 1e-4),
        (dict(compliance=0.0, delta=0.02), 3e-4),
    ],
)
def test_estimate_brackets_hertz_under_displacement_control(kw, tol):
    sol = wc.solve(half_space(**kw), tol=tol)
    actual = abs(sol.force / hertz_force(kw["delta"]) - 1)
    assert actual <= tol, (sol.levels, actual)
    assert actual <= sol.error_estimate < tol, (sol.levels, sol.error_estimate, actual)


def test_estimate_is_of_delta_under_force_control():
    force = 0.01
    sol = wc.solve(half_space(compliance=0.0, force=force), tol=3e-4)
    assert sol.force == pytest.approx(force, rel=1e-12)
    assert [lv[1] for lv in sol.levels][-1] == sol.delta
    actual = abs(sol.delta / hertz_delta(force) - 1)
    assert actual <= sol.error_estimate < 3e-4, (sol.levels, sol.error_estimate, actual)
    # the same scene under displacement control: an estimate of P, of about
    # 1.5 times that of delta (P ~ delta^1.5)
    disp = wc.solve(half_space(compliance=0.0, delta=sol.delta), tol=3e-4)
    assert abs(disp.force / hertz_force(sol.delta) - 1) <= disp.error_estimate


@pytest.mark.parametrize("load", ["delta", "force"])
def test_flat_punch_estimate_brackets_boussinesq(load):
    # Boussinesq: P = 2 a delta / pi on the half-space (E* = 1/pi)
    a, delta = 0.3, 0.05
    kw = {"delta": delta} if load == "delta" else {"force": 2 * a * delta / PI}
    scene = wc.Scene(lam=math.inf, compliance=0.0, punch=wc.Punch.flat_circle(a), **kw)
    sol = wc.solve(scene, tol=3e-3)
    actual = (
        abs(sol.force / (2 * a * delta / PI) - 1) if load == "delta" else abs(sol.delta / delta - 1)
    )
    assert actual <= sol.error_estimate < 3e-3, (sol.levels, sol.error_estimate, actual)


def test_cone_estimate_brackets_love():
    delta, k = 0.1, 0.2
    scene = wc.Scene(lam=math.inf, compliance=0.0, delta=delta, punch=wc.Punch.cone(k))
    sol = wc.solve(scene, tol=3e-4)
    actual = abs(sol.force / (2 * delta**2 / (PI**2 * k)) - 1)
    assert actual <= sol.error_estimate < 3e-4, (sol.levels, sol.error_estimate, actual)


@pytest.mark.parametrize(
    "name, tol",
    [("A coated 0.3", 1e-3), ("B coated 0.5", 1e-3), ("C thin 0.1", 1e-3), ("B thin 0.05", 1e-3)],
)
def test_estimate_brackets_finer_grids(name, tol):
    ref = REFS[name]
    sol = wc.solve(wc.Scene(**ref["scene"]), tol=tol)
    force, unc = from_levels(ref["levels"])
    # the reference is on a grid finer than the solve's, and good to well below
    # the error it measures
    assert ref["levels"][-1][0] < sol.h
    actual = abs(sol.force / force - 1)
    assert unc <= actual / 4, (unc, actual)
    assert actual + unc <= tol, (sol.levels, actual)
    assert sol.error_estimate >= actual, (sol.levels, sol.error_estimate, actual, unc)
    assert sol.error_estimate < tol
    assert len(sol.levels) >= 3
    assert sol.force_value == "finest_grid"
    assert sol.force == sol.levels[-1][1]


def test_returned_grid_solves_the_independent_operator():
    # the grids the estimate comes from solve the discrete problem of a numpy
    # operator built from the public kernel (not the solver's tables)
    scene = wc.Scene(face="free", compliance=0.3)
    for h in (1 / 8, 1 / 16):
        sol = wc.solve(scene, h=h, kernel_tol=1e-10)
        r = checks.independent_residual(scene, sol)
        assert r["min_q"] >= 0
        assert r["force_mismatch"] < 1e-12
        assert r["residual"] < 1e-7, (h, r)


def test_solution_reports_the_rule_and_the_budget():
    sol = wc.solve(wc.Scene(compliance=0.5), tol=1e-3)
    assert sol.estimate_rule in {"fitted", "clipped", "preasymptotic", "oscillating"}
    assert sol.kernel_tol == pytest.approx(1e-5)
    assert sol.residual_tol == 1e-10
    assert sol.residuals[-1] <= sol.residual_tol
    # 9 contact cells across at h = 1/8: not resolved (RESOLVED_CELLS = 10), so
    # the three grids 1/16 ... 1/64 decide
    assert [h for h, _ in sol.levels] == [0.125, 0.0625, 0.03125, 0.015625]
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
    assert e.best.h == 1 / 64  # decided once three grids resolve the contact
    assert e.estimate == e.best.error_estimate > 1e-9
    assert "tol = 1e-9 cannot be reached" in str(e)
    assert "best" in e.hint


@pytest.mark.parametrize("bad", [0.0, -1e-6, 2e-3, math.nan, math.inf])
def test_bad_kernel_tol_is_a_value_error_naming_it(bad):
    with pytest.raises(ValueError, match="kernel_tol"):
        wc.solve(wc.Scene(), h=0.25, kernel_tol=bad)
