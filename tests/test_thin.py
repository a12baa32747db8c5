"""Thin wedges: coated solves down near the supported limits, re-checked by the
study's independent numpy operator; the limits themselves come from the kernel."""

from pathlib import Path

import pytest

import wedgecontact as wc
from wedgecontact import study


# The clamped layer under the punch is alpha * lam = 0.1 thick: K = 1/R + K_*
# is concentrated within that distance, so the grid must be finer (at h = 1/8
# neither Newton nor Picard converges).
@pytest.mark.parametrize("face,alpha,h", [("clamped", 0.1, 1 / 16), ("free", 0.2, 1 / 8)])
def test_coated_solve_on_a_thin_wedge_verifies(face: str, alpha: float, h: float) -> None:
    scene = wc.Scene(face=face, alpha=alpha, compliance=0.3)
    sol = wc.solve(scene, h=h)
    res = study.independent_residual(scene, sol)
    assert sol.force > 0
    assert res["min_q"] >= 0.0
    assert res["force_mismatch"] < 1e-10
    assert res["residual"] <= 1e-8, res


def test_the_limits_are_the_kernels_constants() -> None:
    assert 0 < wc.ALPHA_MIN < wc.FREE_ALPHA_MIN < 1
    wc.Wedge(wc.FREE_ALPHA_MIN, 0.3, "free")
    wc.Scene(face="clamped", alpha=wc.ALPHA_MIN)
    with pytest.raises(ValueError, match=rf"in \[{wc.ALPHA_MIN}, pi\].*below {wc.ALPHA_MIN} rad"):
        wc.Scene(face="clamped", alpha=0.99 * wc.ALPHA_MIN)


# Force control, curve, sweep and the CLI on the same thin wedges (fixed h,
# as above): each must give back the displacement-controlled solve.
THIN = [("clamped", 0.1, 1 / 16), ("free", 0.2, 1 / 8)]


@pytest.mark.parametrize("face,alpha,h", THIN)
def test_force_control_and_curve_on_a_thin_wedge(face: str, alpha: float, h: float) -> None:
    scene = wc.Scene(face=face, alpha=alpha, compliance=0.3)
    sol = wc.solve(scene, h=h)
    # Force control at the displacement solve's force gives back its delta.
    back = wc.solve(wc.Scene(face=face, alpha=alpha, compliance=0.3, force=sol.force), h=h)
    assert back.delta == pytest.approx(sol.delta, rel=1e-6)
    c = wc.curve(scene, deltas=[0.5 * sol.delta, sol.delta], h=h)
    assert c.force[1] == pytest.approx(sol.force, rel=1e-9)
    assert 0 < c.force[0] < c.force[1]


def test_sweep_and_cli_on_thin_wedges(tmp_path: Path) -> None:
    from wedgecontact import cli

    scenes = [wc.Scene(face=f, alpha=a, compliance=0.3) for f, a, _ in THIN]
    res = wc.sweep(scenes[1:], progress=False, h=THIN[1][2])
    direct = wc.solve(scenes[1], h=THIN[1][2])
    assert res[0]["error"] is None
    assert res[0]["force"] == pytest.approx(direct.force, rel=1e-12)
    path = tmp_path / "thin.json"
    path.write_text(scenes[0].to_json())
    assert cli.main(["solve", str(path), "--h", str(THIN[0][2])]) == 0
