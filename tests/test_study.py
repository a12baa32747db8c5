"""The study (issue 4) in reduced form: stability sweep, independent residual
check, Picard's failure where the contraction argument of spec section 5 says
it must, and the docs produced by the command."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

import wedgecontact as wc

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

try:
    from wedgecontact import study
except ImportError as exc:  # a stale install would test other code than this checkout
    raise ImportError(
        f"wedgecontact.study is missing from the installed package ({wc.__file__}): "
        "reinstall it from this checkout (pip install .)"
    ) from exc

H = 0.125
COMPLIANCES = [0.0, 0.01, 0.1, 0.3, 1.0]
DELTAS = [0.01, 0.05, 0.1]
FAILURES = ("diverged", "stagnated", "max_iter")


@pytest.fixture(scope="module")
def sweep():
    # Problem A at 90 degrees: K_* is the exact mirror image, so the sweep is fast.
    return study.stability_sweep("sliding", COMPLIANCES, DELTAS, H)


def test_operator_matches_exact_mirror_kernel():
    scene = wc.Scene()
    sol = wc.solve(scene, h=0.25)
    C = study.operator_matrix(scene, sol.x, sol.y)
    x, y, h = sol.x, sol.y, 0.25
    X, Y = np.tile(x, y.size), np.repeat(y, x.size)
    dx, dy = X[:, None] - X[None, :], Y[:, None] - Y[None, :]
    mirror = h * h / np.sqrt((2 * scene.lam + X[:, None] + X[None, :]) ** 2 + dy**2)
    # 1/R over a cell far away ~ h^2 / R; the self cell is 4 asinh(1) h
    assert abs(C[0, 0] - mirror[0, 0] - 4 * math.asinh(1.0) * h) < 1e-13
    far = (np.abs(dx) > 0.9) | (np.abs(dy) > 0.9)
    R = np.sqrt(dx**2 + dy**2)
    assert np.allclose(C[far], (mirror + h * h / np.where(R > 0, R, 1))[far], rtol=2e-3)


def test_auto_never_returns_a_wrong_result_and_fails_only_by_convergence_error(sweep):
    for cell in sweep:
        for m in ("picard", "newton", "auto"):
            rec = cell[m]
            assert rec["status"] != "error", (
                cell["compliance"],
                cell["delta"],
                m,
                rec,
            )
            if rec["status"] == "converged":
                chk = rec["check"]
                assert chk["min_q"] >= 0.0
                assert chk["force_mismatch"] <= 1e-12
                assert chk["residual"] <= 1e-8, (cell["compliance"], cell["delta"], m, chk)
                assert rec["rel_diff_force"] <= 1e-6
            elif rec["status"] == "invalid":
                assert m == "picard" and cell["compliance"] == 0.0
            else:
                assert rec["status"] in FAILURES  # a ConvergenceError
        assert cell["auto"]["status"] == "converged" or cell["auto"]["status"] in FAILURES


def test_picard_fails_where_the_contraction_argument_says_it_must(sweep):
    must_fail = 0
    for cell in sweep:
        rho = cell.get("rho")
        rec = cell["picard"]
        if cell["compliance"] == 0.0:
            assert rec["status"] == "invalid"
            continue
        assert rho is not None
        # the solver's a-priori bound L = ||C|| max q'(g) bounds the true local factor
        assert "L" in cell["auto"] and rho <= cell["auto"]["L"] * (1 + 1e-9)
        if rho > 1.05:  # the fixed point repels: successive approximations cannot reach it
            must_fail += 1
            assert rec["status"] in FAILURES, (cell["compliance"], cell["delta"], rho, rec)
        elif rho < 0.5:
            assert rec["status"] == "converged", (cell["compliance"], cell["delta"], rho, rec)
    assert must_fail >= 3  # not vacuous: small compliance, large delta
    by = {(c["compliance"], c["delta"]): c.get("rho") for c in sweep}
    for d in DELTAS:  # rho falls as A grows ...
        rhos = [by[(a, d)] for a in COMPLIANCES[1:]]
        assert all(r1 > r2 for r1, r2 in zip(rhos, rhos[1:])), rhos
    for a in COMPLIANCES[1:]:  # ... and grows with delta (spec section 5)
        rhos = [by[(a, d)] for d in DELTAS]
        assert all(r1 < r2 for r1, r2 in zip(rhos, rhos[1:])), rhos
    assert by[(0.01, 0.1)] > 1 and by[(1.0, 0.01)] < 0.5


def test_convergence_error_is_raised_not_returned():
    with pytest.raises(wc.ConvergenceError) as info:
        wc.solve(wc.Scene(compliance=0.01, delta=0.1), h=H, method="picard")
    assert info.value.iterations >= 1


def test_edge_lambda_close_to_eps_converges_and_verifies():
    for a in (0.0, 0.3):
        scene = wc.Scene(lam=0.505, compliance=a)
        sol = wc.solve(scene, h=H)
        assert study.independent_residual(scene, sol)["residual"] <= 1e-8


def test_hertz_half_space_error_shrinks():
    errs = []
    for h in (1 / 8, 1 / 16, 1 / 32):
        s = wc.solve(wc.Scene(lam=math.inf, compliance=0.0, a0=0.3, b0=0.3), h=h)
        errs.append(abs(s.force / study.hertz_force(0.05, 0.3) - 1))
    assert errs[0] > errs[1] > errs[2] and errs[2] < 2e-3


def test_contact_section_writes_summary(tmp_path):
    res = study.run(str(tmp_path), quick=True, progress=False, only=["contact"])
    text = (tmp_path / "summary.md").read_text()
    assert "## 3. Contact" in text and "paper's grid accuracy" in text
    assert (tmp_path / "contact_error_vs_time.png").stat().st_size > 1000
    assert (tmp_path / "summary.json").exists()
    assert res["contact"]["panels"]["coated (A = 0.3)"]["observed_order"] > 1


def test_docs_come_from_the_command():
    path = os.path.join(ROOT, "docs", "study", "summary.md")
    if not os.path.exists(path):
        pytest.skip("docs/study/summary.md not generated in this checkout")
    with open(path) as f:
        text = f.read()
    assert (
        text.startswith("# Study") and "Generated by `" in text and "study --out docs/study" in text
    )
    with open(os.path.join(ROOT, "README.md")) as f:
        readme = f.read()
    assert "docs/study/summary.md" in readme
