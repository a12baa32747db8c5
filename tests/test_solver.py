"""wedgecontact.Scene / solve / Solution: API, Table 1 Problem A, errors, Ctrl-C."""

import json
import math
import os
import signal
import threading
import time
import typing

import numpy as np
import pytest

import wedgecontact as wc
from mirror_reference import PAPER_A, X_TABLE, row_at_table_nodes, solve_mirror

H_TABLE = 1.0 / 16  # nodes every 1/16 contain the table's abscissae


@pytest.fixture(scope="module")
def sol_a05():
    return wc.solve(wc.Scene(compliance=0.5), h=0.125)


# ---------------------------------------------------------------- Scene


def test_scene_defaults_are_table1():
    s = wc.Scene()
    assert (s.face, s.alpha, s.nu, s.lam, s.eps) == ("sliding", math.pi / 2, 0.3, 1.0, 0.5)
    assert (s.a0, s.b0, s.compliance, s.beta, s.delta, s.gamma) == (0.3, 0.05, 0.3, 0.4, 0.05, 0.0)
    assert s.force is None and s.center is None and not s.force_control
    assert s.problem == "A"


@pytest.mark.parametrize(
    "alias,face", [("A", "sliding"), ("b", "clamped"), ("C", "free"), ("Free", "free")]
)
def test_scene_face_aliases(alias, face):
    assert wc.Scene(face=alias, alpha=math.pi / 2).face == face


def test_scene_json_roundtrip():
    for s in [
        wc.Scene(),
        wc.Scene(face="C", compliance=0.0, delta=0.02, gamma=0.01),
        wc.Scene(lam=math.inf, force=0.002),
        wc.Scene(force=0.002, center=1.05),
    ]:
        text = s.to_json()
        json.loads(text)  # strict JSON (no Infinity)
        assert "Infinity" not in text
        back = wc.Scene.from_json(text)
        assert back == s
    assert wc.Scene(lam=math.inf).to_json().count('"inf"') == 1


def test_scene_reads_the_rust_json_form():
    rust = json.dumps(
        {
            "face": "clamped",
            "alpha": 1.2,
            "nu": 0.25,
            "lam": 1.5,
            "eps": 0.5,
            "a0": 0.3,
            "b0": 0.05,
            "compliance": 0.1,
            "beta": 0.5,
            "load": {"force": {"force": 0.003, "center": None}},
        }
    )
    s = wc.Scene.from_json(rust)
    assert s.face == "clamped" and s.force == 0.003 and s.center is None and s.nu == 0.25
    d = json.loads(rust)
    d["load"] = {"displacement": {"delta": 0.04, "gamma": 0.001}}
    s = wc.Scene.from_json(json.dumps(d))
    assert s.delta == 0.04 and s.gamma == 0.001 and s.force is None


@pytest.mark.parametrize("text", ["{", "[1]", '{"bogus": 1}', '{"load": {"spring": {}}}'])
def test_scene_from_bad_json(text):
    with pytest.raises(ValueError, match="scene JSON"):
        wc.Scene.from_json(text)


@pytest.mark.parametrize(
    "kwargs,name",
    [
        (dict(beta=1.5), "beta"),
        (dict(beta=0.0), "beta"),
        (dict(nu=0.6), "nu"),
        (dict(alpha=4.0), "alpha"),
        (dict(face="free", alpha=2 * math.pi), "alpha"),
        (dict(lam=0.5), "lam"),
        (dict(compliance=-0.1), "compliance"),
        (dict(eps=0.0), "eps"),
        (dict(delta=float("nan")), "delta"),
        (dict(force=-1.0), "force"),
        (dict(force=0.002, center=2.0), "center"),
        (dict(center=1.0), "center"),
        (dict(face="rough"), "face"),
    ],
)
def test_scene_invalid_values(kwargs, name):
    with pytest.raises(ValueError, match=rf"invalid {name}\b") as info:
        wc.Scene(**kwargs)
    if name not in ("center", "face"):
        assert "must be" in str(info.value)  # the valid range is stated


@pytest.mark.parametrize(
    "kwargs", [dict(beta="0.4"), dict(face=3), dict(force=[1.0]), dict(alpha=None)]
)
def test_scene_type_errors(kwargs):
    with pytest.raises(TypeError):
        wc.Scene(**kwargs)


def test_scene_replace_validates():
    s = wc.Scene()
    assert s.replace(compliance=0.5).compliance == 0.5
    with pytest.raises(ValueError, match="beta"):
        s.replace(beta=2.0)


# ---------------------------------------------------------------- Solution


def test_solution_api(sol_a05):
    s = sol_a05
    assert isinstance(s, wc.Solution)
    nx, ny = s.x.size, s.y.size
    assert s.x.ndim == 1 and s.y.ndim == 1 and s.x.dtype == np.float64
    assert s.h == 0.125 and nx == 9 and ny == 17
    np.testing.assert_allclose(s.x, np.linspace(-0.5, 0.5, nx), atol=1e-15)
    np.testing.assert_allclose(s.y, np.linspace(-1.0, 1.0, ny), atol=1e-15)
    assert s.pressure.shape == (ny, nx) and s.pressure.dtype == np.float64
    assert s.contact.shape == (ny, nx) and s.contact.dtype == np.bool_
    np.testing.assert_array_equal(s.contact, s.pressure > 0)
    assert (s.pressure >= 0).all()
    assert s.force == pytest.approx(s.pressure.sum() * s.h**2, rel=1e-12)
    assert isinstance(s.iterations, int) and s.iterations >= 1
    assert isinstance(s.residuals, np.ndarray) and s.residuals[-1] <= 1e-10
    assert s.method in ("picard", "newton")
    assert isinstance(s.attempts, list) and all(isinstance(a, wc.Attempt) for a in s.attempts)
    last = s.attempts[-1]
    assert last.termination == "converged" and last.h == s.h
    assert last.iterations == s.iterations and last.residual <= 1e-10
    assert s.solves == 1
    assert set(s.timings) >= {"kernel", "assembly", "iteration", "total"}
    assert all(isinstance(v, float) and v >= 0 for v in s.timings.values())
    assert s.no_contact is False
    assert s.delta == 0.05 and s.gamma == 0.0
    assert isinstance(s.error_estimate, float)
    assert "Solution(" in repr(s)


def test_pressure_at_nodes_equals_pressure(sol_a05):
    s = sol_a05
    xx, yy = np.meshgrid(s.x, s.y)
    np.testing.assert_array_equal(s.pressure_at(xx, yy), s.pressure)
    j, i = 8, 4
    assert s.pressure_at(float(s.x[i]), float(s.y[j])) == s.pressure[j, i]
    assert type(s.pressure_at(0.0, 0.0)) is float
    assert s.pressure_at(s.x[:, None], 0.0).shape == (s.x.size, 1)
    assert s.pressure_at(3.0, 0.0) == 0.0 and s.pressure_at(0.0, -1.5) == 0.0
    # bilinear between nodes: the midpoint of two nodes is their mean
    mid = s.pressure_at(0.5 * (s.x[3] + s.x[4]), s.y[8])
    assert mid == pytest.approx(0.5 * (s.pressure[8, 3] + s.pressure[8, 4]), rel=1e-12)
    with pytest.raises(ValueError):
        s.pressure_at(float("nan"), 0.0)


def test_solution_arrays_are_read_only(sol_a05):
    with pytest.raises(ValueError):
        sol_a05.pressure[0, 0] = 1.0


# ---------------------------------------------------------------- Table 1, Problem A


@pytest.mark.parametrize("compliance", [0.3, 0.5])
def test_table1_problem_a_coated_rows(compliance):
    sol = wc.solve(wc.Scene(compliance=compliance), h=H_TABLE, domain="fixed")
    row = [1e3 * sol.pressure_at(x, 0.0) for x in X_TABLE]
    paper_q, paper_p = PAPER_A[compliance]
    assert 1e3 * sol.force == pytest.approx(paper_p, rel=0.015)
    for ours, theirs in zip(row, paper_q):
        # tiny values at x = +-0.375 (1e-3 of the peak) are resolved worse by the paper's grid
        assert ours == pytest.approx(theirs, rel=0.015 if theirs > 0.1 else 0.10), (row, paper_q)
    # the independent numpy reference in mirror_reference.py, with the solver's
    # discretisation (midpoint rule for the mirror term): the same discrete problem
    x, y, q, force = solve_mirror(compliance, h=H_TABLE, mirror="midpoint")
    assert sol.force == pytest.approx(force, rel=1e-9)
    np.testing.assert_allclose(sol.pressure, q, rtol=1e-8, atol=1e-9 * q.max())
    assert row == pytest.approx([1e3 * v for v in row_at_table_nodes(x, y, q)], rel=1e-8, abs=1e-12)
    # integrating the mirror exactly per cell changes P by O(h^2) only
    *_, force_cell = solve_mirror(compliance, h=H_TABLE, mirror="cell")
    assert sol.force == pytest.approx(force_cell, rel=1e-3)


def test_table1_problem_a_bare_row():
    sol = wc.solve(wc.Scene(compliance=0.0), h=H_TABLE)
    paper_q, paper_p = PAPER_A[0.0]
    assert 1e3 * sol.force == pytest.approx(paper_p, rel=0.05)
    for x, theirs in zip(X_TABLE, paper_q):
        ours = 1e3 * sol.pressure_at(x, 0.0)
        if theirs is None:
            assert ours < 1.0  # a dash in the paper: outside (or at the rim of) the contact area
        elif theirs > 5:
            assert ours == pytest.approx(theirs, rel=0.05)


def test_force_control_reproduces_displacement_control(sol_a05):
    s = wc.solve(wc.Scene(compliance=0.5, force=sol_a05.force), h=0.125)
    assert s.force == pytest.approx(sol_a05.force, rel=1e-6)
    assert s.delta == pytest.approx(0.05, rel=1e-4)


# ---------------------------------------------------------------- errors


def test_convergence_error_for_picard_on_a_stiff_scene():
    scene = wc.Scene(compliance=1e-3, delta=0.2)
    with pytest.raises(wc.ConvergenceError) as info:
        wc.solve(scene, h=0.125, method="picard")
    e = info.value
    assert isinstance(e, RuntimeError)
    assert "picard" in e.method
    assert [a.method for a in e.attempts] == ["picard"]
    assert e.attempts[-1].termination in ("diverged", "stagnated", "max_iter")
    assert e.attempts[-1].h == 0.125 and e.attempts[-1].iterations == e.iterations
    assert isinstance(e.iterations, int) and e.iterations >= 0
    assert isinstance(e.residual, float) and e.residual > 0
    assert isinstance(e.hint, str) and e.hint


def test_convergence_error_pickles():
    import pickle

    run = wc.Attempt("picard", "diverged", 3, 0.5, 1.2, 0.125)
    e = wc.ConvergenceError("msg", "picard", 3, 0.5, "try newton", [run])
    back = pickle.loads(pickle.dumps(e))
    assert (str(back), back.method, back.iterations, back.residual, back.hint) == (
        "msg",
        "picard",
        3,
        0.5,
        "try newton",
    )
    assert back.attempts == [run]


@pytest.mark.parametrize(
    "kwargs,name",
    [
        (dict(tol=0.0), "tol"),
        (dict(tol=2.0), "tol"),
        (dict(tol=float("nan")), "tol"),
        (dict(h=-0.1), "h"),
        (dict(h=0.3), "h"),
        (dict(method="gauss"), "method"),
        (dict(max_iter=0), "max_iter"),
    ],
)
def test_solve_invalid_options(kwargs, name):
    with pytest.raises(ValueError, match=rf"invalid {name}\b"):
        wc.solve(wc.Scene(), **kwargs)


def test_solve_type_errors():
    with pytest.raises(TypeError):
        wc.solve({"compliance": 0.3})  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        wc.solve(wc.Scene(), tol="1e-4")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        wc.solve(wc.Scene(), method=1)  # type: ignore[arg-type]


# ---------------------------------------------------------------- GIL and Ctrl-C


def test_ctrl_c_interrupts_a_long_solve_within_a_second():
    scene = wc.Scene(compliance=0.5)
    fired = []

    def fire():
        fired.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    # Run from a shell's background job SIGINT is inherited as ignored: install
    # Python's default handler for this test and put the inherited one back after.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, fire)
    finished = False
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            wc.solve(scene, h=1.0 / 512)  # takes well over a second (1.8 s)
            finished = True
            time.sleep(10)  # the signal still arrives here if the solve was faster
        caught = time.monotonic()
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert not finished, "the solve ended before the interrupt: make it larger"
    assert caught - fired[0] < 1.0


def test_gil_is_released_during_solve():
    gaps = []
    done = threading.Event()

    def work():
        try:
            wc.solve(wc.Scene(compliance=0.5), h=1.0 / 64)
        finally:
            done.set()

    t = threading.Thread(target=work)
    last = time.monotonic()
    t.start()
    while not done.is_set():
        time.sleep(0.001)
        now = time.monotonic()
        gaps.append(now - last)
        last = now
    t.join()
    assert len(gaps) > 5
    assert max(gaps) < 0.25


def test_solution_fields_are_the_rust_serde_fields():
    sol = wc.solve(wc.Scene(compliance=0.5), h=0.25)
    rust = sol.to_serde()
    # one list in Rust (solution.rs), one typed list here; they must agree
    assert sol.fields == tuple(rust)
    assert set(typing.get_type_hints(wc.Solution)) == set(rust)
    assert sol.pressure.shape == (len(rust["y"]), len(rust["x"]))
    assert sol.pressure.ravel().tolist() == rust["pressure"]
    r = rust["rectangle"]
    assert sol.rectangle == (r["x_lo"], r["x_hi"], -r["y_half"], r["y_half"])
    assert not sol.pressure.flags.writeable
    d = sol.to_dict(arrays=False)
    assert set(rust) - set(d) == {"x", "y", "pressure", "contact", "residuals"}
    json.dumps(d, allow_nan=False)


def test_half_space_scene_round_trips_through_rust_serde():
    s = wc.Scene(lam=math.inf, force=0.002, center=0.1)
    text = s.to_json()
    d = json.loads(text)
    assert d["lam"] == "inf" and d["load"] == {"force": {"force": 0.002, "center": 0.1}}
    native = wc._core.Scene.from_json(text)  # Rust reads its own JSON back
    assert native.to_json() == text
    assert wc.Scene.from_json(text) == s
    with pytest.raises(ValueError, match="far"):
        wc._core.Scene.from_json(text.replace('"inf"', '"far"'))


def test_enums_cross_as_enums_and_names_still_work():
    assert wc.Scene(face=wc.Face.CLAMPED) == wc.Scene(face="clamped") == wc.Scene(face="B")
    assert wc.Wedge(1.2, face=wc.Face.FREE).face == "free"
    assert wc.PhysicalScene(G=1e9, a=0.03, b=0.02, c=0.01, R1=0.04, R2=0.1, delta=1e-4,
                            face=wc.Face.CLAMPED).face == "clamped"  # fmt: skip
    scene = wc.Scene(compliance=0.5)
    by_enum = wc.solve(scene, h=0.25, method=wc.Method.PICARD, domain=wc.Domain.FIXED)
    by_name = wc.solve(scene, h=0.25, method="picard", domain="fixed")
    assert by_enum.force == by_name.force and by_enum.method == "picard"
    assert str(wc.Method.NEWTON) == wc.Method.NEWTON.value == "newton"
    assert wc._core.solve(scene, h=0.25, method=wc.Method.PICARD).to_serde()["method"] == "picard"
    with pytest.raises(TypeError, match=r"wedgecontact\.Method"):
        wc.solve(scene, h=0.25, method=1)
    with pytest.raises(ValueError, match="invalid method"):
        wc.solve(scene, h=0.25, method="secant")
    with pytest.raises(TypeError, match=r"wedgecontact\.Face"):
        wc._core.Wedge(1.2, 0.3, 7)
