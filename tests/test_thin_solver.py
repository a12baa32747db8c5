"""The whole solver on thin wedges: force control, ``curve``, ``sweep`` and the
CLI near the supported limits, each re-checked independently (numpy residual
of ``study``, equilibrium, monotonicity, agreement with single solves); and
just below the limits a ValueError naming ``alpha`` and its range from every
entry point.

Kept cheap: fixed ``h``, a small indentation (so the automatic rectangle, and
with it the ``K_*`` table, stays small)."""

import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any, Dict, Tuple

import numpy as np
import pytest

import wedgecontact as wc
from wedgecontact import cli, study

# The solver's stated accuracy of P (and of the centre, relative to eps)
# under force control (FORCE_TOL in crates/solver/src/equilibrium.rs).
FORCE_TOL = 1e-9

# (face, alpha, compliance, h). The clamped layer under the punch is only
# alpha * lam = 0.1 thick, so B needs h = 1/16 (at 1/8 no method converges).
THIN = [
    pytest.param("clamped", 0.1, 0.3, 1 / 16, id="B-0.1-coated"),
    pytest.param("free", 0.2, 0.3, 1 / 8, id="C-0.2-coated"),
    pytest.param("sliding", 0.1, 0.0, 1 / 8, id="A-0.1-bare"),
]
DELTA = 0.02


def _scene(face: str, alpha: float, compliance: float, **kw: Any) -> wc.Scene:
    return wc.Scene(face=face, alpha=alpha, compliance=compliance, delta=DELTA, **kw)


def _verified(scene: wc.Scene, sol: wc.Solution) -> Dict[str, float]:
    """The study's independent numpy check; returns it after asserting it."""
    res = study.independent_residual(scene, sol)
    assert res["min_q"] >= 0.0
    assert res["force_mismatch"] < 1e-10
    assert res["residual"] <= 1e-8, res
    return res


_SOLVED: Dict[Tuple[str, float, float, float], wc.Solution] = {}


def _reference(face: str, alpha: float, compliance: float, h: float) -> wc.Solution:
    """Displacement-controlled solve at ``DELTA`` (shared by the tests below)."""
    key = (face, alpha, compliance, h)
    if key not in _SOLVED:
        _SOLVED[key] = wc.solve(_scene(face, alpha, compliance), h=h)
    return _SOLVED[key]


@pytest.mark.parametrize("face,alpha,compliance,h", THIN)
def test_displacement_control_verifies(face: str, alpha: float, compliance: float, h: float):
    sol = _reference(face, alpha, compliance, h)
    assert sol.force > 0 and not sol.no_contact
    _verified(_scene(face, alpha, compliance), sol)


@pytest.mark.parametrize("face,alpha,compliance,h", THIN)
def test_force_control_meets_the_force_and_centre(
    face: str, alpha: float, compliance: float, h: float
):
    ref = _reference(face, alpha, compliance, h)
    # The force of the reference at its own centre: delta comes back.
    s1 = _scene(face, alpha, compliance, force=ref.force)
    sol = wc.solve(s1, h=h)
    assert abs(sol.force / ref.force - 1) <= FORCE_TOL
    assert sol.delta == pytest.approx(DELTA, rel=1e-6)
    _verified(s1, sol)
    # A centre off the reference's: gamma is solved for and the moment balances.
    center = ref.center + 0.05 * s1.eps
    s2 = _scene(face, alpha, compliance, force=ref.force, center=center)
    sol2 = wc.solve(s2, h=h)
    assert abs(sol2.force / ref.force - 1) <= FORCE_TOL
    assert abs(sol2.center - center) <= FORCE_TOL * s2.eps
    assert sol2.gamma != 0.0
    q = np.asarray(sol2.pressure, float).ravel()
    X = np.tile(sol2.x, sol2.y.size)
    moment = float((q * X).sum() / q.sum())  # centre of pressure, about x = 0
    assert s2.lam + moment == pytest.approx(center, abs=1e-9)
    _verified(s2.replace(force=None, center=None, delta=sol2.delta, gamma=sol2.gamma), sol2)


@pytest.mark.parametrize("face,alpha,compliance,h", THIN)
def test_curve_increases_with_delta(face: str, alpha: float, compliance: float, h: float):
    deltas = [0.5 * DELTA, DELTA, 1.5 * DELTA]
    c = wc.curve(_scene(face, alpha, compliance), deltas=deltas, h=h)
    np.testing.assert_array_equal(c.delta, deltas)
    assert np.all(np.diff(c.force) > 0), c.force
    # The contact size is counted in whole nodes: it cannot shrink.
    assert np.all(np.diff(c.contact_size[:, 1]) >= 0), c.contact_size
    # The middle point is the single solve at DELTA: to within the iteration's
    # tolerance from the previous point's warm start, bit for bit from scratch.
    ref = _reference(face, alpha, compliance, h).force
    assert c.force[1] == pytest.approx(ref, rel=1e-9)
    cold = wc.curve(_scene(face, alpha, compliance), deltas=deltas[:2], h=h, warm=False)
    assert cold.force[1] == ref


@pytest.mark.parametrize("face,alpha,compliance,h", THIN)
def test_sweep_equals_single_solves(face: str, alpha: float, compliance: float, h: float):
    first = _scene(face, alpha, compliance)
    scenes = [first, first.replace(delta=0.75 * DELTA)]
    rows = wc.sweep(scenes, progress=False, h=h)
    assert [r["error"] for r in rows] == [None, None]
    for scene, row in zip(scenes, rows):
        sol = _reference(face, alpha, compliance, h) if scene.delta == DELTA else None
        if sol is None:
            sol = wc.solve(scene, h=h)
        assert row["force"] == sol.force
        assert row["delta"] == sol.delta
        assert row["contact_size"] == list(sol.contact_size)
        assert row["iterations"] == sol.iterations


def test_cli_json_equals_the_api(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    scene = _scene("free", 0.2, 0.3)
    path = tmp_path / "thin.json"
    path.write_text(scene.to_json())
    out = tmp_path / "sol.json"
    assert cli.main(["solve", str(path), "--h", "0.125", "--out", str(out)]) == 0
    assert "force" in capsys.readouterr().out
    got = json.loads(out.read_text())
    sol = _reference("free", 0.2, 0.3, 1 / 8)
    want = sol.to_dict()
    for key in ("force", "delta", "gamma", "center", "h", "method", "iterations"):
        assert got[key] == want[key], key
    np.testing.assert_array_equal(np.asarray(got["pressure"]), np.asarray(want["pressure"]))


# ----------------------------------------------------- just below the limits


def _below(face: str) -> Tuple[float, str]:
    """An aperture 1% below the face's limit and the range the message must name."""
    if face == "free":
        return 0.99 * wc.FREE_ALPHA_MIN, rf"alpha.*\[{wc.FREE_ALPHA_MIN}, 2 pi\)"
    return 0.99 * wc.ALPHA_MIN, rf"alpha.*\[{wc.ALPHA_MIN}, pi\]"


FACES = ["sliding", "clamped", "free"]


@pytest.mark.parametrize("face", FACES)
def test_below_the_limit_wedge_and_scenes_raise(face: str):
    alpha, msg = _below(face)
    with pytest.raises(ValueError, match=msg):
        wc.Wedge(alpha, 0.3, face)
    with pytest.raises(ValueError, match=msg):
        wc.Scene(face=face, alpha=alpha)
    with pytest.raises(ValueError, match=msg):
        wc.Scene.from_json(json.dumps({"face": face, "alpha": alpha}))
    with pytest.raises(ValueError, match=msg):
        wc.PhysicalScene(G=1e9, a=1e-3, b=1e-3, c=5e-4, R1=1e-2, R2=1e-2, delta=1e-6,
                         face=face, alpha=alpha)  # fmt: skip
    # The limit itself is accepted.
    wc.Scene(face=face, alpha=alpha / 0.99)


@pytest.mark.parametrize("face", FACES)
def test_below_the_limit_the_cli_exits_with_the_message(face: str, tmp_path: Path):
    alpha, msg = _below(face)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"face": face, "alpha": alpha}))
    p = subprocess.run(
        [sys.executable, "-m", "wedgecontact.cli", "solve", str(path), "--h", "0.125"],
        capture_output=True,
        text=True,
    )
    assert p.returncode != 0
    assert re.search(msg, p.stderr), p.stderr


# ------------------------------------------------ the thin stability study


def test_study_thin_classifies_and_verifies_one_cell(tmp_path: Path):
    from wedgecontact.study import thin_sections

    res = thin_sections.stability_thin(
        cases=[("free", 0.2, 1 / 8)], compliances=[0.1], deltas=[0.01], methods=("newton", "auto")
    )
    (cell,) = res["cases"][0]["cells"]
    assert cell["auto"]["status"] == "converged" and cell["auto"]["verified"] is True
    assert cell["auto"]["check"]["residual"] <= thin_sections.RESIDUAL_MAX
    assert cell["newton"]["rel_diff_force"] < 1e-9
    md = thin_sections.render_markdown(res)
    assert "## free, alpha = 0.2, h = 1/8" in md
    assert f"res {cell['auto']['check']['residual']:.1e}" in md
    json.dumps(thin_sections._jsonable(res), allow_nan=False)  # the JSON the script writes
