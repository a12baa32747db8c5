"""wedgecontact.fit_coating: round trips (dimensionless and SI), fixed beta,
errors naming the argument, identifiability, the CLI and the plot. The
numerical checks (sensitivities against finite differences, every face,
standard errors against the spread over noise draws, the Winkler limit) are in
crates/solver/tests/fit.rs."""

import json
import math
import pickle

import numpy as np
import pytest

import wedgecontact as wc
from wedgecontact import _core, cli

H = 0.125
# up to 0.05: beyond it the contact of Table 1's scene reaches |y| = 1, the side of S
DELTAS = np.array([0.02, 0.0275, 0.035, 0.0425, 0.05])
TRUTH = wc.Scene(compliance=0.4, beta=0.45)
START = wc.Scene()  # compliance 0.3, beta 0.4


@pytest.fixture(scope="module")
def exact_forces():
    return wc.curve(TRUTH, deltas=DELTAS, h=H).force


def test_round_trip_with_noise(exact_forces):
    rng = np.random.default_rng(1)
    data = exact_forces * (1 + 0.005 * rng.standard_normal(DELTAS.size))
    f = wc.fit_coating(START, DELTAS, data, h=H)
    assert isinstance(f, wc.CoatingFit) and f.units == "dimensionless"
    assert abs(f.compliance - 0.4) <= 3 * f.stderr[0]
    assert abs(f.beta - 0.45) <= 3 * f.stderr[1]
    assert f.covariance.shape == (2, 2) and f.covariance[0, 1] == f.covariance[1, 0]
    assert math.isclose(math.sqrt(f.covariance[0, 0]), f.stderr[0], rel_tol=1e-12)
    assert f.residuals.shape == f.forces_fitted.shape == (5,)
    np.testing.assert_allclose(f.residuals, np.log(f.forces_fitted / data), atol=1e-15)
    assert 0.001 < f.residual_std < 0.01
    assert f.iterations >= 1 and f.h == H
    assert f.scene == START.replace(compliance=f.compliance, beta=f.beta)
    assert "CoatingFit(" in repr(f)
    json.dumps(f.to_dict(), allow_nan=False)


def test_exact_data_fixed_beta_and_weights(exact_forces):
    f = wc.fit_coating(
        START.replace(beta=0.45),
        DELTAS,
        exact_forces,
        fit=("compliance",),
        h=H,
        weights=[1, 2, 1, 2, 1],
    )
    assert f.beta == 0.45 and f.stderr[1] == 0.0 and f.covariance[1, 1] == 0.0
    assert math.isclose(f.compliance, 0.4, rel_tol=1e-4)
    only_beta = wc.fit_coating(
        START.replace(compliance=0.4), DELTAS, exact_forces, fit=("beta",), h=H
    )
    assert only_beta.compliance == 0.4 and math.isclose(only_beta.beta, 0.45, rel_tol=1e-4)


def test_physical_scene_in_si_units():
    ps = wc.PhysicalScene(
        G=80e9,
        nu=0.3,
        R1=0.008,
        R2=0.05,
        a=0.005,
        b=0.005,
        c=0.0025,
        A=4e-8,
        beta=0.45,
        delta=2.5e-4,
    )
    deltas = np.array([1.0e-4, 1.5e-4, 2.0e-4, 2.5e-4])
    forces = wc.curve(ps, deltas=deltas, h=H).force  # N
    f = wc.fit_coating(ps.replace(A=3e-8, beta=0.4), deltas, forces, h=H)
    assert f.units == "SI" and isinstance(f.scene, wc.PhysicalScene)
    # A in m/Pa^beta carries the error of beta ln(2 pi theta) = 27-fold (A* is fixed by the data)
    assert math.isclose(f.beta, 0.45, rel_tol=1e-4) and math.isclose(
        f.compliance, 4e-8, rel_tol=1e-3
    )
    assert f.scene.A == f.compliance and f.scene.beta == f.beta
    np.testing.assert_allclose(f.forces_fitted, forces, rtol=1e-4)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"forces": [1e-4, 2e-4]}, "forces"),
        ({"deltas": [0.02, -0.03, 0.04]}, "deltas"),
        ({"deltas": [0.02, math.nan, 0.04]}, "deltas"),
        ({"forces": [1e-4, math.inf, 3e-4]}, "forces"),
        ({"forces": [1e-4, 3e-4, 2e-4]}, "forces"),
        ({"fit": ("compliance", "thickness")}, "fit"),
        ({"fit": ()}, "fit"),
        ({"weights": [1.0, 1.0]}, "weights"),
        ({"weights": [1.0, -1.0, 1.0]}, "weights"),
        ({"tol": 0.0}, "tol"),
        ({"h": 0.3}, "h"),
        ({"scene": START.replace(compliance=0.0)}, "compliance"),
        ({"deltas": [[0.02, 0.03, 0.04]]}, "deltas"),
    ],
)
def test_bad_input_names_the_argument(kwargs, name):
    args = {
        "scene": START,
        "deltas": [0.02, 0.03, 0.04],
        "forces": [1e-4, 2e-4, 3e-4],
        "h": 0.25,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=rf"invalid {name}\b"):
        wc.fit_coating(args.pop("scene"), args.pop("deltas"), args.pop("forces"), **args)


def test_bad_types():
    with pytest.raises(TypeError, match="fit"):
        wc.fit_coating(START, [0.02, 0.03, 0.04], [1e-4, 2e-4, 3e-4], fit="compliance")
    with pytest.raises(TypeError, match="scene"):
        wc.fit_coating("scene", [0.02, 0.03, 0.04], [1e-4, 2e-4, 3e-4])


def test_too_few_points_is_not_identifiable():
    with pytest.raises(wc.IdentifiabilityError) as info:
        wc.fit_coating(START, [0.03, 0.05], [1e-4, 3e-4], h=0.25)
    e = info.value
    assert isinstance(e, ValueError) and "fix beta" in e.hint and "2 point(s)" in e.reason
    again = pickle.loads(pickle.dumps(e))
    assert again.hint == e.hint and str(again) == str(e)


def test_cli_fit(tmp_path, capsys, exact_forces):
    curve = tmp_path / "curve.csv"
    curve.write_text(
        "delta,force\n" + "".join(f"{d:.17g},{p:.17g}\n" for d, p in zip(DELTAS, exact_forces))
    )
    scene = tmp_path / "scene.json"
    scene.write_text(START.to_json())
    png = tmp_path / "fit.png"
    args = ["fit", str(curve), "--scene", str(scene), "--h", str(H)]
    assert cli.main(args + ["--json", "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert math.isclose(out["compliance"], 0.4, rel_tol=1e-4) and math.isclose(
        out["beta"], 0.45, rel_tol=1e-4
    )
    assert out["scene"]["compliance"] == out["compliance"] and len(out["forces_fitted"]) == 5
    assert png.stat().st_size > 1000
    assert cli.main(args + ["--fix-beta"]) == 0
    text = capsys.readouterr().out
    assert "beta = 0.4 +- 0 (fixed)" in text and "residual" in text
    curve.write_text("x,y\n1,2\n")
    assert cli.main(args) == 2
    assert "delta,force" in capsys.readouterr().err
    curve.write_text("delta,force\n0.02,1e-4\n0.03,2e-4\n")
    assert cli.main(args) == 2
    assert "not identifiable" in capsys.readouterr().err


def test_fit_takes_the_solve_options_with_its_own_defaults(exact_forces):
    # One SolveOptions: the fit's defaults are a SolveOptions from Rust's FitOptions,
    # differing from a solve's in tol and the rectangle only.
    d, s = _core.FIT_OPTIONS["solve"], wc.SolveOptions()
    assert isinstance(d, wc.SolveOptions) and d.domain == "fixed" and d.tol > s.tol
    assert {k for k in wc.SolveOptions.fields if getattr(d, k) != getattr(s, k)} == {
        "tol",
        "domain",
    }
    # Every solve option reaches the fit's contact solves (method, kernel_tol ...).
    a = wc.fit_coating(START, DELTAS, exact_forces, h=H, method="newton")
    b = wc.fit_coating(START, DELTAS, exact_forces, h=H, kernel_tol=1e-10)
    assert a.compliance == pytest.approx(0.4, rel=1e-4) and b.beta == pytest.approx(0.45, rel=1e-4)
    with pytest.raises(ValueError, match="invalid max_iter"):
        wc.fit_coating(START, DELTAS, exact_forces, h=H, max_iter=0)
    with pytest.raises(ValueError, match="domain"):
        wc.fit_coating(START, DELTAS, exact_forces, h=H, domain="auto")
    with pytest.raises(ValueError, match="tolerance"):
        wc.fit_coating(START, DELTAS, exact_forces, h=H, tolerance=1e-3)
