"""Issue 6, section 1: every bad input gets a clear error naming the parameter,
never a crash, a NaN or a silently wrong number. One table lists every case."""

import math

import numpy as np
import pytest

import wedgecontact as wc

NAN, INF = math.nan, math.inf


def scene(**kw):
    return wc.Scene(**kw)


def solve(h=0.125, **kw):
    return wc.solve(wc.Scene(), h=h, **kw)


# (label, thunk, exception type, fragment the message must contain)
CASES = [
    # NaN or infinite values anywhere
    ("bessel nu NaN", lambda: wc.bessel_k_imag(NAN, 1.0), ValueError, "nu"),
    ("bessel x inf", lambda: wc.bessel_k_imag(1.0, INF), ValueError, "x"),
    ("bessel x NaN in array", lambda: wc.bessel_k_imag(1.0, np.array([1.0, NAN])), ValueError, "x"),
    ("wedge alpha NaN", lambda: wc.Wedge(NAN), ValueError, "alpha"),
    ("wedge nu inf", lambda: wc.Wedge(1.0, INF), ValueError, "nu"),
    ("k_star dz NaN", lambda: wc.Wedge(1.0, face="B").k_star(1.0, 1.0, NAN), ValueError, "dz"),
    ("scene delta NaN", lambda: scene(delta=NAN), ValueError, "delta"),
    ("scene a0 inf", lambda: scene(a0=INF), ValueError, "a0"),
    ("scene gamma NaN", lambda: scene(gamma=NAN), ValueError, "gamma"),
    # x <= 0 or r <= 0 where a radius is needed
    ("bessel x = 0", lambda: wc.bessel_k_imag(1.0, 0.0), ValueError, "x"),
    ("bessel x < 0", lambda: wc.bessel_k_imag(1.0, -2.0), ValueError, "x"),
    ("k_star r = 0", lambda: wc.Wedge(1.0, face="B").k_star(0.0, 1.0, 0.0), ValueError, "r"),
    ("k_star x < 0", lambda: wc.Wedge(1.0, face="B").k_star(1.0, -1.0, 0.0), ValueError, "x"),
    # alpha outside its range for the face
    ("alpha > pi sliding", lambda: wc.Wedge(3.5, face="sliding"), ValueError, "alpha"),
    ("alpha > pi clamped", lambda: wc.Wedge(3.2, face="B"), ValueError, "alpha"),
    ("alpha = 2 pi free", lambda: wc.Wedge(2 * math.pi, face="C"), ValueError, "alpha"),
    ("alpha = 0", lambda: wc.Wedge(0.0, face="C"), ValueError, "alpha"),
    ("scene alpha < 0", lambda: scene(alpha=-1.0), ValueError, "alpha"),
    # nu outside (-1, 0.5]
    ("nu = 0.6", lambda: wc.Wedge(1.0, 0.6), ValueError, "nu"),
    ("nu = -1", lambda: wc.Wedge(1.0, -1.0), ValueError, "nu"),
    ("scene nu", lambda: scene(nu=0.51), ValueError, "nu"),
    # beta outside (0, 1)
    ("beta = 0", lambda: scene(beta=0.0), ValueError, "beta"),
    ("beta = 1", lambda: scene(beta=1.0), ValueError, "beta"),
    # negative compliance
    ("compliance < 0", lambda: scene(compliance=-0.1), ValueError, "compliance"),
    # lam <= eps: the rectangle reaches the edge
    ("lam = eps", lambda: scene(lam=0.5, eps=0.5), ValueError, "lam"),
    ("lam < eps", lambda: scene(lam=0.3), ValueError, "lam"),
    # eps <= 0
    ("eps = 0", lambda: scene(eps=0.0), ValueError, "eps"),
    ("eps < 0", lambda: scene(eps=-0.5), ValueError, "eps"),
    # h that does not fit S, or too small for memory (says how much)
    ("h does not fit", lambda: solve(h=0.3), ValueError, "h"),
    ("h <= 0", lambda: solve(h=0.0), ValueError, "h"),
    ("h too small for memory", lambda: solve(h=1.0 / 4096), ValueError, "GiB"),
    # tol <= 0
    ("tol = 0", lambda: wc.solve(wc.Scene(), tol=0.0), ValueError, "tol"),
    ("tol < 0", lambda: wc.solve(wc.Scene(), tol=-1e-3), ValueError, "tol"),
    ("wedge tol", lambda: wc.Wedge(1.0, tol=0.0), ValueError, "tol"),
    # unknown face or method
    ("unknown face (wedge)", lambda: wc.Wedge(1.0, face="glued"), ValueError, "face"),
    ("unknown face (scene)", lambda: scene(face="D"), ValueError, "face"),
    ("unknown method", lambda: solve(method="gauss"), ValueError, "method"),
    # arrays of incompatible shapes
    ("bessel shapes", lambda: wc.bessel_k_imag(np.ones(3), np.ones(4)), ValueError, "shape"),
    ("k_star shapes", lambda: wc.Wedge().k_star(np.ones(2), np.ones(3), 0.0), ValueError, "shape"),
    # a force-controlled scene with a non-positive force
    ("force = 0", lambda: scene(force=0.0), ValueError, "force"),
    ("force < 0", lambda: scene(force=-1e-3), ValueError, "force"),
    # wrong types
    ("alpha str", lambda: wc.Wedge("1.0"), TypeError, "alpha"),
    ("face int", lambda: wc.Wedge(1.0, face=2), TypeError, "face"),
    ("scene not a Scene", lambda: wc.solve({"delta": 0.05}), TypeError, "scene"),
    # apertures the kernel does not support yet are refused, not approximated
    (
        "free wedge too sharp",
        lambda: wc.Wedge(0.9 * wc.FREE_ALPHA_MIN, face="free"),
        ValueError,
        f"[{wc.FREE_ALPHA_MIN}, 2 pi)",
    ),
    (
        "free scene too sharp",
        lambda: scene(face="free", alpha=0.9 * wc.FREE_ALPHA_MIN),
        ValueError,
        f"below {wc.FREE_ALPHA_MIN} rad",
    ),
    (
        "clamped wedge too sharp",
        lambda: wc.Wedge(0.9 * wc.ALPHA_MIN, face="clamped"),
        ValueError,
        f"[{wc.ALPHA_MIN}, pi]",
    ),
    (
        "sliding scene too sharp",
        lambda: scene(alpha=0.5 * wc.ALPHA_MIN),
        ValueError,
        f"below {wc.ALPHA_MIN} rad",
    ),
]


@pytest.mark.parametrize("label,thunk,exc,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_a_clear_error(label, thunk, exc, fragment):
    with pytest.raises(exc) as info:
        thunk()
    assert fragment in str(info.value), f"{label}: {info.value}"


def test_case_count():
    # The closing note quotes this number.
    assert len(CASES) >= 40


def test_no_contact_is_valid_and_says_so():
    # delta below the initial gap everywhere: the punch does not touch.
    sol = wc.solve(wc.Scene(delta=-0.01), h=0.125)
    assert sol.no_contact
    assert sol.force == 0.0
    assert not np.any(sol.contact)
    assert np.all(sol.pressure == 0.0)


# Issue 19, item 6: the message names the cause - the parameter that is wrong,
# not the one where the failure was noticed - and reads as a sentence.
CAUSES = [
    # a load whose contact region needs more than the memory budget names the load
    # (the budget counts the factored K_*, 16 doubles a node: S0 must be huge)
    (
        "force too large",
        lambda: wc.solve(wc.Scene(force=1e12)),
        ValueError,
        "invalid force = 1000000000000",
    ),
    (
        "force too large, half-space, h",
        lambda: wc.solve(wc.Scene(force=1e12, lam=INF), h=0.125),
        ValueError,
        "invalid force",
    ),
    (
        "delta too large, half-space",
        lambda: wc.solve(wc.Scene(delta=1e8, lam=INF)),
        ValueError,
        "invalid delta = 100000000",
    ),
    # ... and shows the curvature that makes S0 long
    ("b0 tiny", lambda: wc.solve(wc.Scene(b0=1e-12, lam=INF)), ValueError, "b0 = 0.000000000001"),
    # ... by its SI key in a physical scene
    (
        "physical P too large",
        lambda: wc.solve(
            wc.PhysicalScene(G=7e9, nu=0.25, R1=0.04, R2=0.1, a=0.03, b=0.02, c=0.01, P=1e14)
        ),
        ValueError,
        "invalid P = 1e14 N: must be small enough for the contact to fit the memory budget",
    ),
    # a rectangle too large even on its coarsest grid names eps
    ("eps too large", lambda: wc.solve(wc.Scene(eps=1e6, lam=INF)), ValueError, "invalid eps"),
    ("eps too large, h", lambda: wc.solve(wc.Scene(eps=1e6, lam=INF), h=0.125), ValueError, "eps"),
    # a given h too small names h
    ("h too small", lambda: solve(h=1.0 / 4096), ValueError, "invalid h: grid of"),
    # a coated flat punch with tol: what is not available, why, what to pass
    (
        "coated flat punch, tol",
        lambda: wc.solve(wc.Scene(punch=wc.Punch.flat_circle(0.2)), tol=1e-3),
        ValueError,
        "is not available for this flat punch: a coated flat punch",
    ),
]


@pytest.mark.parametrize("label,thunk,exc,fragment", CAUSES, ids=[c[0] for c in CAUSES])
def test_the_message_names_the_cause(label, thunk, exc, fragment):
    with pytest.raises(exc) as info:
        thunk()
    message = str(info.value)
    assert fragment in message, f"{label}: {message}"
    for garbled in ("h/tol", "must be not", "= NaN", "= nan"):
        assert garbled not in message, f"{label}: {message}"


def test_a_coated_flat_punch_solves_with_h():
    sol = wc.solve(wc.Scene(punch=wc.Punch.flat_circle(0.2)), h=0.125)
    assert sol.force > 0 and math.isnan(sol.error_estimate)


@pytest.mark.parametrize(
    "text,line,fragment",
    [
        ("delta,force\n0.01,1e-4\n0.02,3e-4,7\n", 3, "expected 2 columns (delta,force), got 3"),
        ("delta,force\n0.01,1e-4\n\n0.02\n", 4, "expected 2 columns (delta,force), got 1"),
        ("delta,force\n0.01,1e-4\n0.02,x\n", 3, "expected two numbers"),
        ("delta,force\n0.01,nan\n", 2, "finite"),
    ],
)
def test_cli_fit_rejects_a_bad_row_naming_its_line(tmp_path, capsys, text, line, fragment):
    from wedgecontact import cli

    curve = tmp_path / "curve.csv"
    curve.write_text(text)
    scene = tmp_path / "scene.json"
    scene.write_text(wc.Scene().to_json())
    assert cli.main(["fit", str(curve), "--scene", str(scene), "--h", "0.125"]) == 2
    err = capsys.readouterr().err
    assert f"line {line}: " in err and fragment in err, err
