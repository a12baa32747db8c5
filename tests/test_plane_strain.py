"""Issue 23, check 4: the plane-strain limit of the wedge kernels by the Mellin
transform (``wedgecontact.study.plane_strain``; the table it writes through
``scripts/gen_plane_strain.py`` is compared with the shipped ``L_*`` by the
kernel crate's ``tests/plane_strain.rs``)."""

import csv
import math
import os

import numpy as np
import pytest

import wedgecontact as wc
from wedgecontact.study import plane_strain as ps

ROOT = os.path.join(os.path.dirname(__file__), "..")
TABLE = os.path.join(ROOT, "crates", "kernel", "tests", "data", "plane_strain.csv")
# every aperture of the K_* comparison; by default the one that runs in seconds
ALL_APERTURES = os.environ.get("WEDGECONTACT_PLANE_STRAIN", "") == "all"
LAM = 0.3 + 1j * np.array([0.0, 0.7, 3.0, 11.0, 40.0])


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.49])
def test_half_plane_and_the_reflection_have_their_closed_forms(nu):
    """The Airy construction against Flamant and the tangential line load
    (``lam W = -(1 - nu) cot(pi lam)`` and ``(1 - 2 nu) / 2``: ahead of the
    tangential force the face moves into the solid, the sign of the shipped
    ``L``), and Problem A at 90 degrees (its image)."""
    for load in ("normal", "tangential"):
        hp = ps.half_plane_transform(LAM, nu, load)
        got = ps.transform(LAM, math.pi, nu, "free", load)
        # relative to the size 1 / |lam| of the terms (at nu -> 1/2 the
        # tangential value is a small difference of them)
        assert np.max(np.abs(got - hp) * np.abs(LAM)) < 1e-12
        a90 = ps.transform(LAM, math.pi / 2, nu, "sliding", load)
        want = hp if load == "tangential" else -(1 - nu) / (np.tan(math.pi * LAM / 2) * LAM)
        assert np.max(np.abs(a90 - want) * np.abs(LAM)) < 1e-12
    assert ps.half_plane_transform(0.5, 0.3, "tangential")[0].real > 0
    # Problem A at 90 degrees, normal load: the mirror image's -2 ln(r + 1)
    d = ps.integrated_difference(3.0, 1.0, math.pi / 2, nu, "sliding", "normal")
    assert abs(d - (-2 * math.log(4.0) + 2 * math.log(2.0))) < 1e-12


@pytest.mark.parametrize(("face", "alpha"), [("clamped", 1.3), ("free", 4.0), ("sliding", 0.7)])
def test_the_contour_can_move_inside_the_strip(face, alpha):
    """No pole between the two contours: the displacement is the one that
    vanishes at the edge, whatever the contour."""
    for load in ("normal", "tangential"):
        a = ps.integrated_difference(0.4, 1.0, alpha, 0.3, face, load, c=0.1)
        b = ps.integrated_difference(0.4, 1.0, alpha, 0.3, face, load, c=0.4)
        assert abs(a - b) < 1e-11 * max(1.0, abs(a))


def test_the_committed_table_is_what_the_method_gives():
    with open(TABLE) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 480
    for row in rows[::37]:
        d = ps.integrated_difference(
            float(row["r"]), 1.0, float(row["alpha"]), float(row["nu"]), row["face"], row["load"]
        )
        assert abs(d - float(row["d"])) < 1e-12 * max(1.0, abs(d)), row


def _integrated_k_star(w, r):
    """``Int [K_*(r, 1, dz) - K_*(1, 1, dz)] ddz`` by the trapezoid in
    ``dz = sinh(u)``, ``u < 10`` (the kernel accepts ``dz`` up to about
    ``1e5 min(r, x)``), with the tail of the power law the last unit of ``u``
    shows (the difference falls off like ``dz^(-1 - p)``, ``p`` set by the
    edge's first eigenvalue)."""
    du = 0.08
    u = np.arange(0.0, 10.0, du)
    k = w.k_star_grid(np.array([r, 1.0]), np.array([1.0]), np.sinh(u))
    f = (k[0, 0] - k[1, 0]) * np.cosh(u)
    j = round(1.0 / du)
    p = math.log(f[-1 - j] / f[-1]) / (u[-1] - u[-1 - j]) if f[-1] * f[-1 - j] > 0 else 0.0
    tail = f[-1] / p if p > 0 else 0.0
    return 2 * (du * (np.sum(f) - 0.5 * f[0] - 0.5 * f[-1]) + tail)


_APERTURES = [
    ("clamped", 1.0, 0.3),
    ("clamped", 2.5, 0.2),
    ("free", 2.0, 0.0),
    ("free", 4.0, 0.3),
    ("sliding", 2.5, 0.45),
]


@pytest.mark.parametrize(
    ("face", "alpha", "nu"), _APERTURES if ALL_APERTURES else [("clamped", 2.5, 0.2)]
)
def test_shipped_k_star_meets_the_plane_strain_wedge(face, alpha, nu):
    """The normal load: the shipped K_* (the paper's Kontorovich-Lebedev
    route, independent of this one) integrated along the edge against the
    2-D wedge at general apertures, where the Mellin route has no closed form
    to check it: so it is a fair target for ``L_*``. Measured: within 2e-5
    (the kernel's tolerance and the truncated tail in ``dz``)."""
    w = wc.Wedge(alpha, nu, face)
    for r in (0.5, 2.0) if ALL_APERTURES else (2.0,):
        got = _integrated_k_star(w, r)
        want = ps.integrated_difference(r, 1.0, alpha, nu, face, "normal")
        assert abs(got - want) < 1e-4, (r, got, want)
    # and the limit is not trivially small
    assert abs(want) > 0.05


def _spec_w(u, alpha, nu, face):
    """The paper's W functions (spec section 3): W_1, W_2 and (W_3 - W_4) / 2."""
    ch, sh = math.cosh, math.sinh
    kap = 3 - 4 * nu
    if face == "sliding":
        b = 2 * alpha
        return (ch(b * u) - math.cos(b)) / (sh(b * u) + u * math.sin(b))
    if face == "clamped":
        num = 2 * kap * sh(2 * alpha * u) - 2 * u * math.sin(2 * alpha)
        den = 2 * kap * ch(2 * alpha * u) + 2 * u * u - 2 * u * u * math.cos(2 * alpha) + kap**2 + 1
        return num / den
    w3 = (ch(alpha * u) - math.cos(alpha)) / (sh(alpha * u) + u * math.sin(alpha))
    w4 = -(ch(alpha * u) + math.cos(alpha)) / (sh(alpha * u) - u * math.sin(alpha))
    return (w3 - w4) / 2


@pytest.mark.parametrize(("face", "alpha"), [("sliding", 1.1), ("clamped", 0.8), ("free", 2.6)])
def test_on_the_imaginary_axis_the_normal_symbol_is_the_papers_w(face, alpha):
    """``lam W(i u) = i (1 - nu) W_m(u)``: the plane-strain symbol of the normal
    load is the paper's W of (3.1)/(3.4), from its printed formulas: the link
    that makes the Mellin symbols of the tangential load the plane-strain part
    of the Kontorovich-Lebedev symbol an ``L_*`` must have."""
    for nu in (0.0, 0.3):
        for u in (0.2, 1.0, 3.5):
            got = (1j * u * ps.transform(1j * u, alpha, nu, face, "normal"))[0]
            want = 1j * (1 - nu) * _spec_w(u, alpha, nu, face)
            assert abs(got - want) < 1e-13 * abs(want), (nu, u, got, want)


@pytest.mark.parametrize("face", ["sliding", "clamped", "free"])
def test_closed_forms_of_the_plane_strain_l_star(face):
    """The symbols of docs/friction_lstar.md against the numeric 4 x 4 solve,
    and their continuity at the special apertures (0 at A 90, C 180)."""
    for nu in (0.0, 0.3, 0.45):
        for alpha in (0.4, 1.1, 2.0, 3.0):
            hp = ps.half_plane_transform(LAM, nu, "tangential")
            got = LAM * (ps.transform(LAM, alpha, nu, face, "tangential") - hp)
            want = ps.l_star_symbol(LAM, alpha, nu, face)
            assert np.max(np.abs(got - want)) < 1e-11
    special = {"sliding": math.pi / 2, "free": math.pi}.get(face)
    if special is not None:
        assert np.max(np.abs(ps.l_star_symbol(LAM, special, 0.3, face))) < 1e-14
        near = ps.l_star_symbol(LAM, special + 1e-6, 0.3, face)
        assert 0 < np.max(np.abs(near)) < 1e-4
