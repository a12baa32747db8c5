"""Physical units (spec section 4): PhysicalScene <-> Scene, solutions in SI."""

import json
import math

import numpy as np
import pytest

import wedgecontact as wc

BASE = dict(
    G=7.0e9,
    nu=0.25,
    R1=0.04,
    R2=0.1,
    a=0.03,
    A=2.0e-6,
    beta=0.5,
    b=0.02,
    c=0.01,
    delta=1.0e-4,
    gamma=0.001,
    face="clamped",
    alpha=1.2,
)


def test_hand_computed_case():
    s = wc.PhysicalScene(**BASE).to_scene()
    two_pi_theta = 2 * math.pi * 7.0e9 / 0.75  # theta = G / (1 - nu)
    assert s.face == "clamped" and s.alpha == 1.2 and s.nu == 0.25
    assert s.lam == pytest.approx(1.5, rel=1e-15)  # a / b
    assert s.eps == pytest.approx(0.5, rel=1e-15)  # c / b
    assert s.a0 == pytest.approx(0.25, rel=1e-15)  # b / (2 R1)
    assert s.b0 == pytest.approx(0.1, rel=1e-15)  # b / (2 R2)
    assert s.compliance == pytest.approx(2.0e-6 * two_pi_theta**0.5 / 0.02, rel=1e-14)
    assert s.compliance == pytest.approx(24.2163297936, rel=1e-10)
    assert s.delta == pytest.approx(0.005, rel=1e-15) and s.gamma == 0.001
    f = wc.PhysicalScene(
        **{**BASE, "delta": None, "gamma": 0.0, "P": 1000.0, "H": 0.031}
    ).to_scene()
    assert f.force == pytest.approx(1000.0 / (two_pi_theta * 0.02**2), rel=1e-14)
    assert f.force == pytest.approx(4.26307883e-5, rel=1e-8)
    assert f.center == pytest.approx(1.55, rel=1e-14)  # H / b


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"delta": None, "gamma": 0.0, "P": 12.5, "H": 0.028},
        {"delta": None, "gamma": 0.0, "P": 12.5, "a": math.inf, "H": -0.002, "R2": math.inf},
    ],
)
def test_round_trip(changes):
    ps = wc.PhysicalScene(**{**BASE, **changes})
    scene = ps.to_scene()
    back = wc.PhysicalScene.from_scene(scene, G=ps.G, b=ps.b)
    for k, v in ps.to_dict().items():
        w = getattr(back, k)
        if isinstance(v, float):
            assert w == pytest.approx(v, rel=1e-13), k
        else:
            assert w == v, k
    assert wc.PhysicalScene.from_json(ps.to_json()) == ps
    for k, v in back.to_scene().to_dict().items():
        w = scene.to_dict()[k]
        assert (v == pytest.approx(w, rel=1e-13)) if isinstance(w, float) else v == w, k
    # the JSON is the Rust crate's serde form: infinite lengths as "inf"
    d = json.loads(ps.to_json())
    assert set(d) <= {f for f in ps.to_dict()}
    if math.isinf(ps.a):
        assert d["a"] == "inf" and d["R2"] == "inf"


@pytest.mark.parametrize(
    "key,value,fragment",
    [
        ("G", -1.0, "invalid G"),
        ("R2", 0.01, "invalid R2"),
        ("a", 0.005, "invalid a"),
        ("A", -1.0, "invalid A"),
        ("beta", 1.5, "invalid beta"),
        ("P", 3.0, "invalid P"),
        ("nu", 0.7, "invalid nu"),
    ],
)
def test_errors_name_the_key(key, value, fragment):
    with pytest.raises(ValueError, match=fragment):
        wc.PhysicalScene(**{**BASE, key: value})


def test_unknown_and_missing_keys():
    d = json.loads(wc.PhysicalScene(**BASE).to_json())
    with pytest.raises(ValueError, match=r"unknown key.*Rone"):
        wc.PhysicalScene.from_json(json.dumps({**d, "Rone": 1.0}))
    del d["G"]
    with pytest.raises(ValueError, match=r"missing key.*G"):
        wc.PhysicalScene.from_json(json.dumps(d))
    with pytest.raises(TypeError, match="G must be a real number"):
        wc.PhysicalScene(**{**BASE, "G": "steel"})


def test_solution_in_si():
    ps = wc.PhysicalScene(**BASE)
    sol = wc.solve(ps, h=0.125)
    assert isinstance(sol, wc.PhysicalSolution)
    d = sol.dimensionless
    q = 2 * math.pi * ps.theta
    assert ps.theta == pytest.approx(7.0e9 / 0.75)
    assert sol.force == pytest.approx(d.force * q * ps.b**2, rel=1e-14)
    assert sol.center == pytest.approx(d.center * ps.b, rel=1e-14)
    assert sol.delta == pytest.approx(1.0e-4, rel=1e-14)
    np.testing.assert_allclose(sol.x, ps.a + ps.b * d.x, rtol=1e-14)
    np.testing.assert_allclose(sol.y, ps.b * d.y, rtol=1e-14)
    np.testing.assert_allclose(sol.pressure, q * d.pressure, rtol=1e-14)
    assert sol.pressure.shape == d.pressure.shape == sol.contact.shape
    assert sol.contact_size == pytest.approx((d.contact_size[0] * ps.b, d.contact_size[1] * ps.b))
    j, i = sol.y.size // 2, sol.x.size // 2
    assert sol.pressure_at(sol.x[i], sol.y[j]) == pytest.approx(sol.pressure[j, i], rel=1e-12)
    # same numbers as solving the dimensionless scene directly
    assert wc.solve(ps.to_scene(), h=0.125).force == d.force
    out = sol.to_dict()
    assert out["si"]["force"] == sol.force and len(out["si"]["pressure"]) == len(sol.y)
    json.dumps(out, allow_nan=False)


def test_contact_size_of_the_table1_scene():
    sol = wc.solve(wc.Scene(compliance=0.5), h=0.125)
    sx, sy = sol.contact_size
    xs = sol.x[sol.contact.any(axis=0)]
    ys = sol.y[sol.contact.any(axis=1)]
    assert sx == pytest.approx((xs.max() - xs.min() + sol.h) / 2)
    assert sy == pytest.approx((ys.max() - ys.min() + sol.h) / 2)
    assert 0 < sx <= 0.5 + sol.h / 2 and 0 < sy <= 1 + sol.h / 2
    assert wc.solve(wc.Scene(delta=-0.1), h=0.125).contact_size == (0.0, 0.0)


def test_half_space_solution_in_si():
    ps = wc.PhysicalScene(**{**BASE, "a": math.inf})
    assert math.isinf(ps.to_scene().lam)
    sol = wc.solve(ps, h=0.25)
    d = sol.dimensionless
    # x from the punch axis: the origin rule of units.rs
    assert sol.x_origin == 0.0 and sol.half_space and sol.edge == -math.inf
    np.testing.assert_allclose(sol.x, ps.b * d.x, rtol=1e-15)
    j, i = d.y.size // 2, d.x.size // 3
    q = d.pressure[j, i] * 2 * math.pi * ps.theta
    assert sol.pressure_at(ps.b * d.x[i], ps.b * d.y[j]) == pytest.approx(q, rel=1e-14)
    assert set(sol.fields) <= set(sol.to_dict()["si"])
