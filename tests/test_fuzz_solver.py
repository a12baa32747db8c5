"""Issue 19, item 8: property-based fuzzing of ``solve`` over the whole accepted
scene space (every face and aperture down to its limit, ``lam - eps`` down to
``LAM_GAP_MIN``, coatings ``A`` from 0 to 1e300 and any ``beta``, both load
modes, every punch kind and offset, ``tol`` and ``h``).

Every case either returns a solution that is checked *independently* of the
solver - its pressure against a dense numpy operator assembled here
(:func:`wedgecontact.study.checks.operator_matrix`, exact cell integrals of
``1/R`` plus ``K_*``) and a gap computed here from the scene: ``q >= 0``,
``w = A q^beta + C q - g >= 0`` where ``q = 0``, ``w = 0`` where ``q > 0``,
``P = sum q h^2`` (times the rim factor ``sqrt(A / A_h)`` for a bare flat
punch), the prescribed force and centre - or raises a typed error
(``ValueError`` with its ``DomainError``, ``ConvergenceError`` with its
``ToleranceError``, or ``MemoryError``), within a deadline.

Profiles: the default runs in about half a minute (bounded ``max_examples``,
``h >= 1/8``, ``tol >= 0.05``, and contacts of moderate size: curvatures
``>= 0.05``, ``delta <= 0.5``, ``force <= 0.1``, since a large contact on a
sharp wedge costs tens of seconds). ``WEDGECONTACT_FUZZ=deep`` runs ten times
the examples over the whole range (curvatures 0, 1e-3 and negative,
``delta`` to 50, ``force`` to 1e6, ``h = 1/16``, ``tol`` down to 1e-4) with a
120 s deadline a solve (60 s by default); ``WEDGECONTACT_FUZZ_EXAMPLES=N`` sets the number of
examples explicitly.
"""

from __future__ import annotations

import math
import os
import signal
import time
from datetime import timedelta
from typing import Any, Dict, Optional

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import wedgecontact as wc
from wedgecontact.study.checks import operator_matrix

# The smallest gap lam - eps drawn: the bottom of the accepted range. Scenes
# whose Psi line would not fit the memory budget raise ValueError naming
# lam - eps (issue 19 item 1) before anything is allocated.
LAM_GAP_MIN = 1e-9

DEEP = os.environ.get("WEDGECONTACT_FUZZ", "") == "deep"
EXAMPLES = int(os.environ.get("WEDGECONTACT_FUZZ_EXAMPLES", "0")) or (400 if DEEP else 30)
# The default profile's bounds on the size of the contact (see the docstring).
CURV_MIN = -0.1 if DEEP else 0.05
DELTA_MAX = 50.0 if DEEP else 0.5
FORCE_MAX = 1e6 if DEEP else 0.1


def curvatures(typical: float) -> st.SearchStrategy[float]:
    special = [typical, 0.0, 1e-3] if DEEP else [typical]
    return st.one_of(st.sampled_from(special), st.floats(CURV_MIN, 2.0))


# A solve that takes longer than this fails (issue 19: an accepted scene
# answers within about a minute; wall time on a shared machine). The dense
# check after it is not timed: its first K_* table on a sharp wedge costs
# seconds of the test's own.
DEADLINE = timedelta(seconds=120 if DEEP else 60)

TYPED = (ValueError, wc.ConvergenceError, MemoryError)

# Largest grid checked against the dense operator (n^2 doubles).
DENSE_MAX_NODES = 2500


def log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats spread evenly in ``log10`` between ``lo`` and ``hi`` (> 0)."""
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: min(max(10.0**e, lo), hi))


def apertures(face: str) -> st.SearchStrategy[float]:
    if face == "free":
        lo, hi = wc.FREE_ALPHA_MIN, math.nextafter(2 * math.pi, 0.0)
    else:
        lo, hi = wc.ALPHA_MIN, math.pi
    return st.one_of(st.sampled_from([lo, hi, math.pi / 2]), st.floats(lo, hi))


@st.composite
def punches(draw: Any, eps: float) -> Optional[wc.Punch]:
    """Every punch kind, with offsets; flat bases mostly inside ``S`` (some not)."""
    kind = draw(
        st.sampled_from(
            [None, "paraboloid", "flat_circle", "flat_rectangle", "cone", "sphere", "height_map"]
        )
    )
    if kind is None:
        return None
    x0 = draw(st.one_of(st.just(0.0), st.floats(-0.6 * eps, 0.6 * eps)))
    y0 = draw(st.one_of(st.just(0.0), st.floats(-0.6, 0.6)))
    if kind == "paraboloid":
        return wc.Punch.paraboloid(draw(curvatures(0.3)), draw(curvatures(0.05)), x0=x0, y0=y0)
    if kind == "flat_circle":
        return wc.Punch.flat_circle(draw(st.floats(0.05, 0.6)) * eps, x0=x0, y0=y0)
    if kind == "flat_rectangle":
        return wc.Punch.flat_rectangle(
            draw(st.floats(0.05, 0.6)) * eps, draw(st.floats(0.05, 0.6)), x0=x0, y0=y0
        )
    if kind == "cone":
        return wc.Punch.cone(draw(log_uniform(1e-3, 10.0)), x0=x0, y0=y0)
    if kind == "sphere":
        return wc.Punch.sphere(draw(log_uniform(0.05, 100.0)), x0=x0, y0=y0)
    n = draw(st.integers(2, 5))
    xs = np.linspace(-0.8 * eps, 0.8 * eps, n)
    ys = np.linspace(-0.8, 0.8, n + 1)
    f = draw(st.floats(0.0, 1.0)) * (xs[None, :] ** 2 + 0.2 * ys[:, None] ** 2)
    return wc.Punch.height_map(xs, ys, f, x0=x0, y0=y0)


@st.composite
def scenes(draw: Any) -> Dict[str, Any]:
    """Keyword arguments of :class:`wedgecontact.Scene` over the accepted space."""
    face = draw(st.sampled_from(["sliding", "clamped", "free"]))
    eps = draw(st.sampled_from([0.5, 0.25, 1.0]))
    kw: Dict[str, Any] = {
        "face": face,
        "alpha": draw(apertures(face)),
        "nu": draw(st.one_of(st.sampled_from([-0.999, 0.0, 0.5]), st.floats(-0.99, 0.5))),
        "eps": eps,
        "lam": draw(
            st.one_of(
                st.just(math.inf),
                log_uniform(LAM_GAP_MIN, 10.0).map(lambda gap: eps + gap),
            )
        ),
        "compliance": draw(
            st.one_of(st.just(0.0), log_uniform(1e-300, 1e300), log_uniform(1e-3, 10.0))
        ),
        "beta": draw(st.one_of(st.sampled_from([1e-6, 0.4, 1.0 - 1e-9]), st.floats(0.01, 0.99))),
        "a0": draw(curvatures(0.3)),
        "b0": draw(curvatures(0.05)),
        "punch": draw(punches(eps)),
    }
    if draw(st.booleans()):
        kw["delta"] = draw(st.one_of(st.floats(-0.05, 0.3), log_uniform(1e-12, DELTA_MAX)))
        kw["gamma"] = draw(st.one_of(st.just(0.0), st.floats(-0.1, 0.1)))
    else:
        kw["force"] = draw(log_uniform(1e-12, FORCE_MAX))
        if draw(st.booleans()):
            mid = 0.0 if math.isinf(kw["lam"]) else kw["lam"]
            kw["center"] = mid + draw(st.floats(-0.9, 0.9)) * eps
    return kw


def options() -> st.SearchStrategy[Dict[str, Any]]:
    hs = [0.25, 0.125, 0.0625] if DEEP else [0.25, 0.125]
    tols = log_uniform(1e-4 if DEEP else 5e-2, 0.5)
    return st.one_of(
        st.sampled_from(hs).map(lambda h: {"h": h}),
        tols.map(lambda t: {"tol": t}),
    )


# --------------------------------------------------------------------------
# The independent check of a returned solution
# --------------------------------------------------------------------------


def heights(scene: wc.Scene, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """The punch's ``f`` at the nodes, from the scene's parameters (``inf`` off a bounded base)."""
    p = scene.punch
    if p is None:
        return scene.a0 * X**2 + scene.b0 * Y**2
    x0, y0 = p.offset
    dx, dy = X - x0, Y - y0
    rho = np.hypot(dx, dy)
    v = p.params
    if p.kind == "paraboloid":
        return v["a0"] * dx**2 + v["b0"] * dy**2
    if p.kind == "cone":
        return v["slope"] * rho
    if p.kind == "flat_circle":
        return np.where(rho <= v["radius"], 0.0, math.inf)
    if p.kind == "flat_rectangle":
        inside = (np.abs(dx) <= v["half_x"]) & (np.abs(dy) <= v["half_y"])
        return np.where(inside, 0.0, math.inf)
    if p.kind == "sphere":
        R = v["radius"]
        with np.errstate(invalid="ignore"):
            f = R - np.sqrt(np.maximum(R * R - rho * rho, 0.0))
        return np.where(rho <= R, f, math.inf)
    assert p.kind == "height_map"
    ax, ay, fv = np.asarray(v["x"]), np.asarray(v["y"]), np.asarray(v["f"])
    inside = (dx >= ax[0]) & (dx <= ax[-1]) & (dy >= ay[0]) & (dy <= ay[-1])
    out = np.full(X.shape, math.inf)
    for k in np.flatnonzero(inside):
        i = min(np.searchsorted(ax, dx[k], side="right") - 1, ax.size - 2)
        j = min(np.searchsorted(ay, dy[k], side="right") - 1, ay.size - 2)
        tx = (dx[k] - ax[i]) / (ax[i + 1] - ax[i])
        ty = (dy[k] - ay[j]) / (ay[j + 1] - ay[j])
        lo = fv[j, i] + tx * (fv[j, i + 1] - fv[j, i])
        hi = fv[j + 1, i] + tx * (fv[j + 1, i + 1] - fv[j + 1, i])
        out[k] = lo + ty * (hi - lo)
    return out


def base_area(scene: wc.Scene) -> Optional[float]:
    p = scene.punch
    if p is None or p.kind not in ("flat_circle", "flat_rectangle"):
        return None
    v = p.params
    if p.kind == "flat_circle":
        return math.pi * v["radius"] ** 2
    return 4.0 * v["half_x"] * v["half_y"]


def check_solution(scene: wc.Scene, sol: Any, given_h: Optional[float]) -> None:
    """Complementarity and equilibrium of ``sol`` re-derived from the scene."""
    q = np.asarray(sol.pressure, float).ravel()
    x, y, h = np.asarray(sol.x, float), np.asarray(sol.y, float), float(sol.h)
    assert math.isfinite(h) and h > 0
    if given_h is not None:
        assert h == given_h
    assert np.allclose(np.diff(x), h, rtol=1e-9, atol=0) and np.allclose(np.diff(y), h, rtol=1e-9)
    assert np.all(np.isfinite(q)) and np.all(q >= 0.0), "pressure must be finite and >= 0"
    assert np.array_equal(np.asarray(sol.contact).ravel(), q > 0)
    for v in (sol.force, sol.delta, sol.gamma):
        assert math.isfinite(v)
    X, Y = np.tile(x, y.size), np.repeat(y, x.size)
    mid = 0.0 if math.isinf(scene.lam) else scene.lam
    # Pressure only inside the wedge, and not on the rectangle's boundary.
    assert np.all(X[q > 0] > -scene.lam)
    qq = q.reshape(y.size, x.size)
    assert not (qq[0].any() or qq[-1].any() or qq[:, 0].any() or qq[:, -1].any()), (
        "pressure on the rectangle's boundary: the contact is cut off"
    )
    # Equilibrium: P = sum q h^2, times the rim factor sqrt(A / A_h) for a bare
    # flat punch (under force control the factor divides delta instead).
    psum = float(q.sum()) * h * h
    delta_grid = sol.delta
    if sol.force_value == "rim_corrected":
        area = base_area(scene)
        assert area is not None
        n_base = int(np.count_nonzero(np.isfinite(heights(scene, X, Y))))
        factor = math.sqrt(area / (n_base * h * h))
        if scene.force is None:
            psum *= factor
        else:
            delta_grid = sol.delta * factor
    else:
        assert sol.force_value == "finest_grid"
    assert abs(psum - sol.force) <= 1e-12 * max(psum, sol.force) + 1e-300, (psum, sol.force)
    rot = sol.gamma * (X if math.isinf(scene.lam) else scene.lam + X)
    g = delta_grid + rot - heights(scene, X, Y)
    allowed = np.isfinite(g)
    if scene.force is not None:
        # Force control promises P to 1e-9 (a solve that cannot meet it raises:
        # test_force_control_never_returns_a_missed_force below).
        gate = 1e-9 + 4e-16
        assert abs(sol.force / scene.force - 1.0) <= gate, (sol.force, scene.force, gate)
        if scene.center is not None:
            H = mid + float((X * q).sum() / q.sum())
            assert abs(H - scene.center) <= 1e-7 * max(1.0, abs(scene.center)), (H, scene.center)
            assert abs(sol.center - scene.center) <= 1e-7 * max(1.0, abs(scene.center))
    else:
        assert sol.delta == scene.delta and sol.gamma == scene.gamma
    # The gap, from the scene: g = delta + gamma (lam + x) - f (gamma x for lam = inf).
    if sol.no_contact:
        assert sol.force == 0.0 and not q.any()
        # No node may have a gap above the iteration's tolerance (relative to
        # max |g| over the rectangle, so delta = 1e-12 may give no contact).
        tol_g = sol.residual_tol * float(np.max(np.abs(g[allowed])))
        assert np.all(g[allowed] <= tol_g) or scene.force is not None
        return
    if q.size > DENSE_MAX_NODES:
        return
    C = operator_matrix(scene, x, y)
    coat = np.where(q > 0, scene.compliance * np.power(q, scene.beta), 0.0)
    cq = C @ q
    # Nodes within rounding of a base's rim may be on or off it in the solver:
    # only their sign conditions are checked.
    rim = np.zeros_like(allowed)
    if scene.punch is not None and scene.punch.kind != "paraboloid":
        rim = np.isfinite(heights(scene, X * (1 + 1e-12), Y * (1 + 1e-12))) != allowed
        rim |= np.isfinite(heights(scene, X * (1 - 1e-12), Y * (1 - 1e-12))) != allowed
    assert not np.any(q[~allowed & ~rim] > 0), "pressure off the punch's base"
    w = coat + cq - np.where(allowed, g, 0.0)
    scale = max(float(np.max(np.abs(g[allowed]))), 1e-300)
    diag = np.diag(C)
    phi = np.where(allowed & ~rim, np.minimum(w, diag * q), 0.0)
    # The solver's K_* is accurate to kernel_tol relative to 1/(r + x): the
    # dense operator here may differ from its by that much of C q.
    gate = 1e-9 + 30.0 * sol.kernel_tol * max(1.0, float(np.max(np.abs(cq))) / scale)
    worst = float(np.max(np.abs(phi))) / scale
    assert worst <= gate, f"independent complementarity residual {worst:.3e} > {gate:.1e}"


class Overtime(Exception):
    """Raised by the alarm in :func:`run_case`: the solve took too long."""


def _alarm(signum: int, frame: Any) -> None:
    raise Overtime


def run_case(kw: Dict[str, Any], opts: Dict[str, Any]) -> str:
    """Build the scene and solve it; check what comes back. Returns the outcome's name.

    The solve runs under an alarm of ``DEADLINE``: the solver polls for
    signals, so an exception from the handler stops it (as Ctrl-C would)
    and the case fails as overtime instead of hanging the suite."""
    try:
        scene = wc.Scene(**kw)
    except ValueError as e:
        # Refused at construction: the message names a field of the scene.
        assert str(e).startswith("invalid "), str(e)
        return "invalid scene"
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, DEADLINE.total_seconds())
    t0 = time.perf_counter()
    try:
        sol = wc.solve(scene, **opts)
    except TYPED as e:
        message = str(e)
        assert message and "= nan:" not in message.lower(), message
        return type(e).__name__
    except Overtime:
        pytest.fail(f"solve took over {DEADLINE.total_seconds()} s: {scene!r}, {opts}")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)
    assert time.perf_counter() - t0 < DEADLINE.total_seconds()
    check_solution(scene, sol, opts.get("h"))
    return "solved"


@pytest.mark.filterwarnings("ignore::hypothesis.errors.NonInteractiveExampleWarning")
@settings(
    max_examples=EXAMPLES,
    deadline=None,
    # The default suite draws the same cases on every run (CI must not flake);
    # the deep profile explores afresh.
    derandomize=not DEEP,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    print_blob=True,
)
@given(kw=scenes(), opts=options())
# What the fuzzing found, kept as explicit cases:
# a tilted paraboloid punch nearly flat along the edge: S0 was grown from S
# pass by pass (12 re-solves, then a DomainError, minutes with tol); now S0's
# closed form gives a typed error naming the load at once
@example(
    kw={
        "face": "sliding",
        "alpha": 0.5568902619560866,
        "nu": 0.5,
        "eps": 0.5,
        "lam": 1.5,
        "compliance": 0.007873850953128226,
        "beta": 0.999999999,
        "punch": wc.Punch.paraboloid(a0=1.9, b0=1.4855007564880387e-65, y0=-0.0888515),
        "delta": 0.036971800764184964,
        "gamma": 0.003060288172060166,
    },
    opts={"tol": 0.31622776601683794},
)
# a bare flat punch under force control: the rim factor divides delta (P is
# the prescribed force), which the documentation of force_value did not say
@example(
    kw={
        "nu": 0.0,
        "eps": 1.0,
        "lam": 2.0,
        "compliance": 0.0,
        "punch": wc.Punch.flat_rectangle(half_x=0.08231774535767886, half_y=0.44220452346288724),
        "force": 0.31622776601683794,
    },
    opts={"tol": 0.31622776601683794},
)
# one node in contact under a cone with a coating of beta ~ 1 (the known
# force-control accuracy bug above, within its slack)
@example(
    kw={
        "nu": 0.45,
        "eps": 1.0,
        "lam": 2.0,
        "compliance": 1.0758131224546937e-06,
        "beta": 0.999999999,
        "punch": wc.Punch.cone(slope=1.0),
        "force": 1.0758131224546937e-06,
    },
    opts={"h": 0.25},
)
# an indentation below the iteration's tolerance gives no contact
@example(
    kw={"alpha": 0.05, "nu": -0.999, "lam": math.inf, "compliance": 0.0, "delta": 1e-12},
    opts={"h": 0.25},
)
# a load too large for the memory budget (issue 19 item 6)
@example(kw={"force": 1e12}, opts={})
def test_solve_returns_a_checked_solution_or_a_typed_error(kw, opts):
    run_case(kw, opts)


# Reproductions of issue 19 (item 6) and of what the fuzzing found, kept as
# explicit cases: each must give its typed error naming its cause.
REGRESSIONS = [
    # a load too large for the memory budget names the load, not h/tol
    ({"force": 1e12}, {}, ValueError, "invalid force = 1000000000000"),
    ({"force": 1e12, "lam": math.inf}, {"h": 0.125}, ValueError, "invalid force"),
    ({"delta": 1e8, "lam": math.inf}, {}, ValueError, "invalid delta"),
    ({"b0": 1e-12, "lam": math.inf}, {}, ValueError, "b0 = 0.000000000001"),
]


@pytest.mark.parametrize("kw,opts,exc,fragment", REGRESSIONS)
def test_regressions(kw, opts, exc, fragment):
    with pytest.raises(exc) as info:
        wc.solve(wc.Scene(**kw), **opts)
    assert fragment in str(info.value)


def test_force_control_never_returns_a_missed_force():
    # Found by the fuzzing: one node in contact under a cone, a coating with
    # beta ~ 1. The iteration's residual is relative to max |g| = 1.4 (the
    # cone's height at the rectangle's corners), not to the indentation 1.5e-5
    # at the apex, so the bracket on delta collapsed with P 7.8e-6 off and that
    # P was returned (1e-9 promised). Now such a solve raises.
    scene = wc.Scene(
        nu=0.45,
        eps=1.0,
        lam=2.0,
        compliance=1.0758131224546937e-06,
        beta=0.999999999,
        punch=wc.Punch.cone(slope=1.0),
        force=1.0758131224546937e-06,
    )
    try:
        sol = wc.solve(scene, h=0.25)
    except wc.ConvergenceError as e:
        assert e.method == "force control (delta)"
        assert "misses the given force" in e.hint
    else:
        assert abs(sol.force / scene.force - 1.0) <= 1e-9


def test_the_check_can_fail():
    # The independent check rejects a solution whose pressure is perturbed.
    scene = wc.Scene(lam=math.inf)
    sol = wc.solve(scene, h=0.125)
    check_solution(scene, sol, 0.125)
    bad = wc.solve(scene, h=0.125)
    p = np.array(bad.pressure)
    j, i = np.unravel_index(np.argmax(p), p.shape)
    p[j, i] *= 1.01
    bad.pressure = p
    bad.force = float(p.sum()) * bad.h**2
    with pytest.raises(AssertionError, match="complementarity"):
        check_solution(scene, bad, 0.125)
