"""Stiff coatings (compliance A -> 0): every A converges, P(A) is monotone and
tends to the bare P linearly in A (theory: P(0) - P(A) = s_0 A + O(A^2) at
fixed h; crates/solver/tests/stiff.rs checks s_0 against an independent CG)."""

import pytest

import wedgecontact as wc


def test_clamped_sweep_of_the_user_report():
    # The compliance sweep that failed (ConvergenceError from A = 3e-4 down):
    # tol-driven, the answers lie between A = 3e-3 and the bare scene.
    p = {}
    for a in (3e-3, 3e-4, 3e-5, 0.0):
        sol = wc.solve(wc.Scene(face="clamped", compliance=a, beta=0.4), tol=1e-4)
        assert sol.error_estimate <= 1e-4
        assert sol.attempts[-1].termination == "converged"
        p[a] = sol.force
        if 0 < a < 1e-3:
            assert any(r.method == "bare_start" for r in sol.attempts)
    assert p[3e-3] < p[3e-4] < p[3e-5] < p[0.0]
    assert p[3e-3] == pytest.approx(0.01227, abs=1e-5)
    assert p[0.0] == pytest.approx(0.01247, abs=1e-5)


def test_fixed_h_sweep_is_monotone_and_linear_at_zero():
    h = 1.0 / 16
    comps = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
    p0 = wc.solve(wc.Scene(face="sliding", compliance=0.0), h=h).force
    p = [wc.solve(wc.Scene(face="sliding", compliance=a), h=h).force for a in comps]
    assert all(x < y for x, y in zip(p, p[1:] + [p0]))
    slopes = [(p0 - x) / a for x, a in zip(p, comps)]
    # the slope settles linearly: its change per decade falls about tenfold
    # once the contact set holds
    assert abs(slopes[4] / slopes[3] - 1) < 1e-3
    assert abs(slopes[4] / slopes[3] - 1) < abs(slopes[3] / slopes[2] - 1)


def test_force_control_with_a_stiff_coating():
    bare = wc.solve(wc.Scene(face="sliding", compliance=0.0), h=1.0 / 16)
    sol = wc.solve(wc.Scene(face="sliding", compliance=1e-5, force=bare.force), h=1.0 / 16)
    assert sol.force == pytest.approx(bare.force, rel=1e-9)
    assert 0.05 < sol.delta < 0.05 + 1e-4


def test_a_compliance_whose_pressures_underflow_is_a_value_error():
    with pytest.raises(ValueError, match="compliance"):
        wc.solve(wc.Scene(compliance=1e300), h=0.125)
