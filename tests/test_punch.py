"""Punch shapes from Python: closed forms on the half-space (``lam = inf``,
``A = 0``: ``Int q / R dS = g``, so ``E* = 1/pi``), JSON round trips, SI
units, scene files, plots and bad input. The grids are coarse on purpose;
crates/solver/tests/punch.rs holds the finer checks."""

import json
import math

import numpy as np
import pytest

import wedgecontact as wc

INF = math.inf


def half_space(punch, delta, compliance=0.0):
    return wc.Scene(lam=INF, compliance=compliance, delta=delta, punch=punch)


def test_flat_circle_boussinesq():
    a, delta = 0.3, 0.05
    sol = wc.solve(half_space(wc.Punch.flat_circle(a), delta), h=1 / 32)
    exact = 2 * a * delta / math.pi
    assert abs(sol.force / exact - 1) < 1.5e-2  # measured -1.30e-2 (rim-corrected, first order)
    X, Y = np.meshgrid(sol.x, sol.y)
    assert np.all(sol.pressure[np.hypot(X, Y) > a] == 0.0)


def test_flat_circle_by_tolerance_is_rim_corrected_and_honest():
    a, delta = 0.3, 0.05
    exact = 2 * a * delta / math.pi
    sol = wc.solve(half_space(wc.Punch.flat_circle(a), delta), tol=1e-2)
    actual = abs(sol.force / exact - 1)
    assert sol.force_value == "rim_corrected"
    assert actual <= 1e-2 and sol.error_estimate >= actual / 2  # measured 5.5e-3, 7.7e-3
    # the raw Int q dS of the pressure is the force over sqrt(A / A_h)
    X, Y = np.meshgrid(sol.x, sol.y)
    area_h = np.count_nonzero(np.hypot(X, Y) <= a) * sol.h**2
    raw = sol.pressure.sum() * sol.h**2
    assert sol.force == pytest.approx(raw * math.sqrt(math.pi * a * a / area_h), rel=1e-12)
    # a coated flat punch has no such correction: tol is refused, naming why
    with pytest.raises(ValueError, match="coated"):
        wc.solve(half_space(wc.Punch.flat_circle(a), delta, compliance=0.3), tol=1e-2)


def test_cone_love_sneddon():
    k, delta = 0.2, 0.1
    sol = wc.solve(half_space(wc.Punch.cone(k), delta), h=1 / 32)
    assert abs(sol.force / (2 * delta**2 / (math.pi**2 * k)) - 1) < 1e-3  # measured 4.5e-4
    assert abs(sol.contact_size[0] - 2 * delta / (math.pi * k)) <= sol.h


def test_sphere_exact_not_paraboloid():
    # Segedin's exact sphere: contact radius a = 0.35 on R = 0.5 (Hertz is 6.5 % off)
    R, a = 0.5, 0.35
    ln = math.log((R + a) / (R - a))
    delta = 0.5 * a * ln
    exact = ((a * a + R * R) * ln - 2 * a * R) / (2 * math.pi)
    sphere = wc.solve(half_space(wc.Punch.sphere(R), delta), h=1 / 32)
    assert abs(sphere.force / exact - 1) < 5e-3  # measured 4.3e-4
    hertz = 4 / (3 * math.pi) * math.sqrt(R) * delta**1.5
    assert hertz / exact - 1 > 0.05


def test_height_map_matches_paraboloid_and_round_trips():
    plain = wc.Scene(lam=INF, compliance=0.3)
    x = np.linspace(-0.5, 0.5, 101)
    y = np.linspace(-1.0, 1.0, 201)
    f = plain.a0 * x[None, :] ** 2 + plain.b0 * y[:, None] ** 2  # f[j, i] at (x[i], y[j])
    mapped = plain.replace(punch=wc.Punch.height_map(x, y, f))
    p0 = wc.solve(plain, h=1 / 16).force
    p1 = wc.solve(mapped, h=1 / 16).force
    assert abs(p1 / p0 - 1) < 1e-3  # measured -2.9e-4
    back = wc.Scene.from_json(mapped.to_json())
    assert back == mapped
    assert wc.solve(back, h=1 / 16).force == p1


def test_offset_and_json_forms():
    p = wc.Punch.flat_rectangle(0.1, 0.3, x0=0.2, y0=-0.1)
    s = wc.Scene(face="B", punch=p)
    d = json.loads(s.to_json())
    assert d["punch"] == {"flat_rectangle": {"half_x": 0.1, "half_y": 0.3, "x0": 0.2, "y0": -0.1}}
    assert wc.Scene.from_json(s.to_json()) == s
    # the Rust serde form reads back too
    native = wc._core.Scene.to_json(s)
    assert wc.Scene.from_json(native) == s
    # no punch: the JSON is the same as before punches existed
    assert "punch" not in json.loads(wc.Scene().to_json())
    sol = wc.solve(s, h=1 / 16)
    X, Y = np.meshgrid(sol.x, sol.y)
    inside = (np.abs(X - 0.2) <= 0.1) & (np.abs(Y + 0.1) <= 0.3)
    assert sol.pressure[inside].min() > 0 and np.all(sol.pressure[~inside] == 0)


def test_physical_scene_with_a_punch():
    # a flat circle of radius 1 mm, 0.5 mm off the axis, on a steel-like wedge, in metres
    ps = wc.PhysicalScene(
        G=80e9,
        a=0.005,
        b=0.005,
        c=0.0025,
        A=3e-8,
        delta=2e-5,
        punch=wc.Punch.flat_circle(0.001, x0=-0.0005),
    )
    s = ps.to_scene()
    assert s.punch.kind == "flat_circle"
    assert s.punch.params == pytest.approx({"radius": 0.2, "x0": -0.1, "y0": 0.0}, rel=1e-15)
    assert wc.PhysicalScene.from_json(ps.to_json()) == ps
    back = wc.PhysicalScene.from_scene(s, G=80e9, b=0.005)
    assert back.R1 is None and back.punch.params == pytest.approx(ps.punch.params, rel=1e-15)
    sol = wc.solve(ps, h=1 / 16)
    assert sol.force > 0 and sol.pressure[~sol.contact].max() == 0.0
    rho = np.hypot(sol.x[None, :] - 0.005 + 0.0005, sol.y[:, None])
    assert np.all(sol.pressure[rho > 0.001 * (1 + 1e-12)] == 0)


def test_cli_solves_a_scene_file_with_a_punch(tmp_path, capsys):
    from wedgecontact.cli import main

    path = tmp_path / "flat.json"
    path.write_text(
        wc.Scene(face="clamped", compliance=0.3, punch=wc.Punch.flat_circle(0.2, x0=-0.2)).to_json()
    )
    assert main(["solve", str(path), "--h", "0.0625", "--out", str(tmp_path / "r.json")]) == 0
    out = json.loads((tmp_path / "r.json").read_text())
    assert out["scene"]["punch"]["flat_circle"]["radius"] == 0.2
    bad = tmp_path / "bad.json"
    bad.write_text('{"punch": {"flat_circle": {"radius": -1}}}')
    assert main(["solve", str(bad)]) == 2
    assert "punch.radius" in capsys.readouterr().err


def test_plot_draws_the_base(tmp_path):
    pytest.importorskip("matplotlib")
    sol = wc.solve(wc.Scene(compliance=0.3, punch=wc.Punch.flat_circle(0.2, x0=-0.1)), h=1 / 16)
    fig = sol.plot(str(tmp_path / "p.png"))
    lines = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == "punch base"]
    assert len(lines) == 1
    xs = lines[0].get_xdata()
    assert abs(xs.min() + 0.3) < 1e-3 and abs(xs.max() - 0.1) < 1e-3


BAD = [
    ("radius <= 0", lambda: wc.Scene(punch=wc.Punch.flat_circle(0.0)), "punch.radius"),
    ("radius NaN", lambda: wc.Punch.flat_circle(math.nan), "punch.radius"),
    ("sphere inf", lambda: wc.Punch.sphere(INF), "punch.radius"),
    ("slope < 0", lambda: wc.Scene(punch=wc.Punch.cone(-1.0)), "punch.slope"),
    (
        "half_y = 0",
        lambda: wc.Scene(punch=wc.Punch.flat_rectangle(0.1, 0.0)),
        "punch.half_y",
    ),
    ("x0 NaN", lambda: wc.Punch.cone(1.0, x0=math.nan), "punch.x0"),
    (
        "heights NaN",
        lambda: wc.Punch.height_map([0, 1], [0, 1], [[0, 1], [math.nan, 0]]),
        "punch.f",
    ),
    (
        "x not increasing",
        lambda: wc.Scene(punch=wc.Punch.height_map([0, 0, 1], [0, 1], np.zeros((2, 3)))),
        "punch.x",
    ),
    (
        "y decreasing",
        lambda: wc.Scene(punch=wc.Punch.height_map([0, 1], [1, 0], np.zeros((2, 2)))),
        "punch.y",
    ),
    (
        "shape mismatch",
        lambda: wc.Scene(punch=wc.Punch.height_map([0, 1, 2], [0, 1], np.zeros((3, 2)))),
        "punch.f",
    ),
    ("f not 2-D", lambda: wc.Punch.height_map([0, 1], [0, 1], [0, 1]), "punch.f"),
    (
        "base reaches the edge",
        lambda: wc.Scene(punch=wc.Punch.height_map([-1.5, 0.3], [-1, 1], np.zeros((2, 2)))),
        "punch",
    ),
    (
        "flat base leaves S",
        lambda: wc.Scene(punch=wc.Punch.flat_circle(0.3, x0=0.3)),
        "punch",
    ),
    (
        "R1 with a punch",
        lambda: wc.PhysicalScene(
            G=1e9,
            R1=0.01,
            R2=0.01,
            a=0.01,
            b=0.005,
            c=0.0025,
            delta=1e-5,
            punch=wc.Punch.cone(0.1),
        ),
        "R1",
    ),
    (
        "no R1, no punch",
        lambda: wc.PhysicalScene(G=1e9, a=0.01, b=0.005, c=0.0025, delta=1e-5),
        "R1",
    ),
    (
        "tol with a flat punch",
        lambda: wc.solve(wc.Scene(punch=wc.Punch.flat_circle(0.2)), tol=1e-3),
        "tol",
    ),
    ("unknown kind", lambda: wc.Punch.from_dict({"pyramid": {"slope": 1}}), "pyramid"),
    ("unknown field", lambda: wc.Punch.from_dict({"cone": {"slop": 1}}), "slop"),
]


@pytest.mark.parametrize("label, thunk, fragment", BAD, ids=[b[0] for b in BAD])
def test_bad_punch_raises_value_error_naming_the_field(label, thunk, fragment):
    with pytest.raises(ValueError, match=fragment):
        thunk()


def test_punch_type_errors():
    with pytest.raises(TypeError, match="punch"):
        wc.Scene(punch={"cone": {"slope": 1.0}})
    with pytest.raises(TypeError, match=r"punch\.radius"):
        wc.Punch.flat_circle("big")
