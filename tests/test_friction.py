"""Issue 23: sliding friction perpendicular to the edge (Python API, CLI, and the
sign of the tangential-load kernel from the Boussinesq field)."""

import json
import math

import mpmath as mp
import pytest

import wedgecontact as wc
from wedgecontact import cli

G, NU = 1.3, 0.27


def _boussinesq(x, y, z):
    """Boussinesq's displacement (z into the solid) under a unit force into the solid."""
    rho = mp.sqrt(x * x + y * y + z * z)
    c = 1 / (4 * mp.pi * G)
    a = 1 - 2 * NU
    return (
        c * (x * z / rho**3 - a * x / (rho * (rho + z))),
        c * (y * z / rho**3 - a * y / (rho * (rho + z))),
        c * (2 * (1 - NU) / rho + z * z / rho**3),
    )


def _stress(p):
    """The stress of the Boussinesq field at ``p`` by mpmath differentiation."""
    lam = 2 * G * NU / (1 - 2 * NU)
    grad = [
        [
            mp.diff(lambda *q, i=i: _boussinesq(*q)[i], p, tuple(int(k == j) for k in range(3)))
            for j in range(3)
        ]
        for i in range(3)
    ]
    div = sum(grad[i][i] for i in range(3))
    return [
        [lam * div * (i == j) + G * (grad[i][j] + grad[j][i]) for j in range(3)] for i in range(3)
    ]


def test_boussinesq_field_fixes_the_sign_of_the_friction_coupling():
    """The field is an elastic solution, free of traction on the surface, with
    the unit load into the solid as its resultant; its surface displacement
    points toward the load. By Betti's theorem the normal displacement under a
    tangential force is then ``+kappa1 (r - x) / rho^2`` (the surface ahead of the
    force sinks), the sign the kernel uses (spec section 7 prints the opposite)."""
    mp.mp.dps = 30
    p = (mp.mpf("0.3"), mp.mpf("-0.7"), mp.mpf("0.9"))
    lam = 2 * G * NU / (1 - 2 * NU)
    # Navier: G lap u + (lam + G) grad div u = 0, by a central difference of the stress
    h = mp.mpf("1e-8")
    for i in range(3):
        r = 0
        for j in range(3):
            e = [mp.mpf(0)] * 3
            e[j] = h
            plus = _stress(tuple(a + b for a, b in zip(p, e)))[i][j]
            minus = _stress(tuple(a - b for a, b in zip(p, e)))[i][j]
            r += (plus - minus) / (2 * h)
        assert abs(r) < 1e-6, (i, r)
    assert lam > 0
    s = _stress((mp.mpf("0.3"), mp.mpf("-0.7"), mp.mpf("1e-20")))
    assert all(abs(s[2][j]) < 1e-12 for j in range(3))
    # resultant of sigma_zz over the plane z = 1 (axisymmetric): -1
    res = mp.quad(
        lambda r: 2 * mp.pi * r * _stress((r, mp.mpf(0), mp.mpf(1)))[2][2], [0, 1, 10, mp.inf]
    )
    assert abs(res + 1) < 1e-8, res
    # the surface moves toward the load: u_x(1, 0, 0) = -(1 - 2 nu) / (4 pi G)
    ux = _boussinesq(mp.mpf(1), mp.mpf(0), mp.mpf(0))[0]
    assert abs(ux + (1 - 2 * NU) / (4 * math.pi * G)) < 1e-15
    # Betti: L = 2 pi theta u_t, theta = G / (1 - nu): +kappa1 / d behind the load point
    kappa1 = (1 - 2 * NU) / (2 * (1 - NU))
    theta = G / (1 - NU)
    assert abs(-2 * math.pi * theta * float(ux) - kappa1) < 1e-15


def test_scene_fields_defaults_and_errors():
    s = wc.Scene()
    assert s.friction == 0.0 and s.motion == "away"
    t = wc.Scene(friction=0.4, motion="toward", lam=math.inf)
    assert t.friction == 0.4 and t.motion == "toward"
    back = wc.Scene.from_json(t.to_json())
    assert back.friction == 0.4 and back.motion == "toward"
    with pytest.raises(ValueError, match="motion"):
        wc.Scene(motion="sideways")
    with pytest.raises(ValueError, match="friction"):
        wc.Scene(friction=-1.0)
    with pytest.raises(ValueError, match="L_\\*"):
        wc.solve(wc.Scene(face="clamped", friction=0.2), h=0.125)


def test_solution_carries_the_tangential_force_and_mu_zero_is_plain():
    plain = wc.solve(wc.Scene(), h=0.125)
    zero = wc.solve(wc.Scene(friction=0.0, motion="toward"), h=0.125)
    assert (plain.pressure == zero.pressure).all() and plain.force == zero.force
    assert zero.tangential_force == 0.0
    sol = wc.solve(wc.Scene(friction=0.5), h=0.125)
    assert sol.tangential_force == pytest.approx(0.5 * sol.force, rel=1e-15)
    assert sol.center < plain.center  # sliding away: the centre moves toward the edge


def test_physical_scene_friction(tmp_path):
    d = {
        "G": 1e9,
        "R1": 0.05,
        "R2": 0.05,
        "a": math.inf,
        "A": 0.0,
        "b": 0.002,
        "c": 0.001,
        "delta": 2e-5,
    }
    ps = wc.PhysicalScene(**d, friction=0.3)
    sol = wc.solve(ps, h=0.125)
    assert sol.tangential_force == pytest.approx(0.3 * sol.force, rel=1e-12)
    f = tmp_path / "s.json"
    f.write_text(json.dumps(d))
    assert (
        cli.main(["solve", str(f), "--h", "0.125", "--friction", "0.3", "--motion", "toward"]) == 0
    )


def test_cli_friction_from_the_scene_file(tmp_path, capsys):
    f = tmp_path / "s.json"
    f.write_text(json.dumps({"lam": "inf", "friction": 0.2}))
    assert cli.main(["solve", str(f), "--h", "0.125"]) == 0
    assert "tangential force" in capsys.readouterr().out
    f.write_text(json.dumps({"face": "clamped", "friction": 0.2}))
    assert cli.main(["solve", str(f), "--h", "0.125"]) == 2


def test_friction_past_the_splittings_reach_raises_convergence_error():
    """mu kappa1 = 2.5 (nu = 0, mu = 5): the mixed splitting does not settle and
    the bare call fails with the typed error; mu = 2 there converges (issue 23)."""
    with pytest.raises(wc.ConvergenceError, match="friction"):
        wc.solve(wc.Scene(lam=math.inf, nu=0.0, compliance=0.0, friction=5.0), h=0.125)
    sol = wc.solve(wc.Scene(lam=math.inf, nu=0.0, compliance=0.0, friction=2.0), h=0.125)
    assert sol.tangential_force == pytest.approx(2.0 * sol.force, rel=1e-15)
