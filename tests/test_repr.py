"""Jupyter reprs (python/wedgecontact/_repr.py): key figures and a valid picture."""

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import wedgecontact as wc
from wedgecontact import _repr


@pytest.fixture(scope="module")
def sol():
    return wc.solve(wc.Scene(compliance=0.5), h=1 / 8)


def svgs(html):
    found = re.findall(r"<svg.*?</svg>", html, flags=re.S)
    assert found, "no picture"
    return [ET.fromstring(s) for s in found]  # each picture is well-formed XML


def test_solution_repr_shows_the_key_figures_and_the_pressure(sol):
    html = sol._repr_html_()
    assert f"{sol.force:.6g}" in html and f"{sol.center:.6g}" in html
    assert f"{sol.x.size} x {sol.y.size} nodes" in html and sol.method in html
    (svg,) = svgs(html)
    cells = [r for r in svg.iter("{http://www.w3.org/2000/svg}rect") if r.get("fill") != "white"]
    # One coloured cell per (averaged) node with pressure, none elsewhere.
    assert len(cells) == int(np.count_nonzero(sol.pressure))
    brightest = max(cells, key=lambda r: r.get("fill"))
    assert brightest.get("fill") == "#fde725"  # the maximum takes the top colour


def test_pressure_picture_is_averaged_down_on_fine_grids():
    q = np.zeros((257, 129))
    q[100:150, 40:90] = 1.0
    svg = ET.fromstring(_repr.pressure_svg(q))
    cells = [r for r in svg.iter("{http://www.w3.org/2000/svg}rect") if r.get("fill") != "white"]
    assert 0 < len(cells) <= _repr.MAX_CELLS**2


def test_physical_solution_repr_is_in_si_units():
    ps = wc.PhysicalScene(
        G=80e9, R1=0.008, R2=0.05, a=0.005, b=0.005, c=0.0025, A=3e-8, delta=2.5e-4
    )
    psol = wc.solve(ps, h=0.125)
    html = psol._repr_html_()
    assert f"{psol.force:.6g} N" in html and " Pa" in html
    svgs(html)


def test_curve_repr_lists_every_point():
    c = wc.curve(wc.Scene(compliance=0.5), deltas=[0.03, 0.05], h=1 / 8)
    html = c._repr_html_()
    for p in c.force:
        assert f"{p:.6g}" in html
    (svg,) = svgs(html)
    assert len(list(svg.iter("{http://www.w3.org/2000/svg}circle"))) == 2


def test_fit_repr_shows_both_parameters_with_errors(sol):
    fit = wc.CoatingFit(
        compliance=0.41,
        beta=0.44,
        stderr=(0.012, 0.007),
        covariance=np.eye(2),
        residuals=np.array([0.001, -0.002, 0.001]),
        forces_fitted=np.array([1.0, 2.0, 3.1]),
        iterations=5,
        scene=wc.Scene(),
        deltas=np.array([0.02, 0.03, 0.04]),
        forces=np.array([1.0, 2.1, 3.0]),
        h=0.125,
        error_estimate=float("nan"),
        residual_std=0.002,
        units="dimensionless",
    )
    html = fit._repr_html_()
    assert "0.41 &plusmn; 0.012" in html and "0.44 &plusmn; 0.007" in html
    assert "n/a" in html  # a NaN estimate is said, not printed as nan
    (svg,) = svgs(html)
    assert len(list(svg.iter("{http://www.w3.org/2000/svg}circle"))) == 6  # data and fit
