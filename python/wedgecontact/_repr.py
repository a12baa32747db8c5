"""Jupyter reprs (``_repr_html_``) of the result classes: key figures and a small picture.

Each result class hooks in with one line (``_repr_html_ = _repr.solution_html``), so
the classes can move (into Rust, say) and keep the same picture. The pictures are
inline SVG built here from the arrays (no matplotlib needed): a pressure map for a
solution, ``P(delta)`` for a curve, data against fit for a coating fit.
"""

from __future__ import annotations

import html
import math
from typing import Any, Iterable, List, Sequence, Tuple

import numpy as np

__all__ = ["curve_html", "fit_html", "physical_solution_html", "solution_html"]

#: Largest number of cells of the pressure picture along each side.
MAX_CELLS = 48


def _num(v: Any) -> str:
    """A figure as the tables print it: 6 significant digits, NaN as n/a."""
    try:
        f = float(v)
    except (TypeError, ValueError):
        return html.escape(str(v))
    return "n/a" if not math.isfinite(f) else f"{f:.6g}"


def _table(title: str, rows: Iterable[Tuple[str, str]]) -> str:
    body = "".join(
        f"<tr><th style='text-align:left'>{html.escape(k)}</th><td style='text-align:left'>{v}</td></tr>"
        for k, v in rows
    )
    return f"<table><caption style='text-align:left'><b>{html.escape(title)}</b></caption>{body}</table>"


def _colour(t: float) -> str:
    """Viridis-like ramp, 0 -> dark blue, 1 -> yellow."""
    stops = [(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)]
    t = min(max(t, 0.0), 1.0) * (len(stops) - 1)
    k = min(int(t), len(stops) - 2)
    f = t - k
    r, g, b = (round(a + (c - a) * f) for a, c in zip(stops[k], stops[k + 1]))
    return f"#{r:02x}{g:02x}{b:02x}"


def pressure_svg(pressure: np.ndarray, width: int = 160) -> str:
    """The pressure grid (``pressure[j, i]``, y down the rows) as an SVG heat map,
    averaged down to at most ``MAX_CELLS`` cells a side; zero pressure is white."""
    q = np.asarray(pressure, dtype=float)
    ny, nx = q.shape
    fy, fx = max(1, math.ceil(ny / MAX_CELLS)), max(1, math.ceil(nx / MAX_CELLS))
    q = q[: ny - ny % fy or ny, : nx - nx % fx or nx]
    q = q.reshape(q.shape[0] // fy, fy, q.shape[1] // fx, fx).mean(axis=(1, 3))
    top = float(q.max()) if q.size and q.max() > 0 else 1.0
    cy, cx = q.shape
    cell = width / cx
    height = cell * cy
    rects: List[str] = []
    for j in range(cy):
        for i in range(cx):
            v = q[cy - 1 - j, i]  # y up
            if v > 0:
                rects.append(
                    f"<rect x='{i * cell:.2f}' y='{j * cell:.2f}' width='{cell + 0.05:.2f}' "
                    f"height='{cell + 0.05:.2f}' fill='{_colour(v / top)}'/>"
                )
    return (
        f"<svg xmlns='http://www.w3.org/2000/svg' width='{width}' height='{height:.0f}' "
        f"viewBox='0 0 {width} {height:.2f}' role='img'><title>pressure map</title>"
        f"<rect width='100%' height='100%' fill='white' stroke='#999'/>{''.join(rects)}</svg>"
    )


def line_svg(
    series: Sequence[Tuple[Sequence[float], Sequence[float], str, bool]],
    width: int = 200,
    height: int = 140,
) -> str:
    """A small plot of (x, y, colour, markers-only) series, axes from the data."""
    xs = np.concatenate([np.asarray(s[0], dtype=float) for s in series])
    ys = np.concatenate([np.asarray(s[1], dtype=float) for s in series])
    ok = np.isfinite(xs) & np.isfinite(ys)
    x0, x1 = (float(xs[ok].min()), float(xs[ok].max())) if ok.any() else (0.0, 1.0)
    y0, y1 = (0.0, float(ys[ok].max())) if ok.any() else (0.0, 1.0)
    x1, y1 = (x1 if x1 > x0 else x0 + 1.0), (y1 if y1 > y0 else y0 + 1.0)
    pad = 8

    def px(x: float, y: float) -> str:
        return (
            f"{pad + (x - x0) / (x1 - x0) * (width - 2 * pad):.1f},"
            f"{height - pad - (y - y0) / (y1 - y0) * (height - 2 * pad):.1f}"
        )

    parts = ["<rect width='100%' height='100%' fill='white' stroke='#999'/>"]
    for x, y, colour, markers in series:
        pts = [px(a, b) for a, b in zip(x, y) if math.isfinite(a) and math.isfinite(b)]
        if not markers and len(pts) > 1:
            parts.append(f"<polyline points='{' '.join(pts)}' fill='none' stroke='{colour}'/>")
        for p in pts:
            cx, cy = p.split(",")
            parts.append(f"<circle cx='{cx}' cy='{cy}' r='2.5' fill='{colour}'/>")
    return (
        f"<svg xmlns='http://www.w3.org/2000/svg' width='{width}' height='{height}' role='img'>"
        f"<title>plot</title>{''.join(parts)}</svg>"
    )


def _side_by_side(table: str, picture: str) -> str:
    return (
        "<div style='display:flex;gap:1.5em;align-items:flex-start'>"
        f"<div>{table}</div><div>{picture}</div></div>"
    )


def solution_html(sol: Any) -> str:
    """``Solution._repr_html_``: force, centre, contact size, grid, method, error estimate."""
    a, b = sol.contact_size
    rows = [
        ("force P", _num(sol.force)),
        ("centre H/b", _num(sol.center)),
        ("delta, gamma", f"{_num(sol.delta)}, {_num(sol.gamma)}"),
        ("contact semi-axes (x, y)", f"{_num(a)}, {_num(b)}"),
        ("max pressure", _num(np.max(sol.pressure)) if sol.pressure.size else "n/a"),
        ("grid", f"h = {sol.h:g}, {sol.x.size} x {sol.y.size} nodes"),
        ("method", f"{html.escape(str(sol.method))}, {sol.iterations} iterations"),
        ("error estimate", f"{_num(sol.error_estimate)} ({html.escape(str(sol.estimate_rule))})"),
    ]
    return _side_by_side(_table("Solution", rows), pressure_svg(sol.pressure))


def physical_solution_html(sol: Any) -> str:
    """``PhysicalSolution._repr_html_``: the same in SI units."""
    a, b = sol.contact_size
    rows = [
        ("force P", f"{_num(sol.force)} N"),
        ("centre H", f"{_num(sol.center)} m"),
        ("delta", f"{_num(sol.delta)} m"),
        ("contact semi-axes (x, y)", f"{_num(a)} m, {_num(b)} m"),
        ("max pressure", f"{_num(np.max(sol.pressure))} Pa" if sol.pressure.size else "n/a"),
        ("grid", f"h = {_num(sol.h)} m, {sol.x.size} x {sol.y.size} nodes"),
        ("method", f"{html.escape(str(sol.method))}, {sol.iterations} iterations"),
        ("error estimate", _num(sol.error_estimate)),
    ]
    return _side_by_side(_table("PhysicalSolution (SI)", rows), pressure_svg(sol.pressure))


def curve_html(c: Any) -> str:
    """``Curve._repr_html_``: the points as a table and ``P(delta)`` as a picture."""
    si = c.units == "SI"
    unit_d, unit_p = (" (m)", " (N)") if si else ("", "")
    head = (
        f"<tr><th>delta{unit_d}</th><th>force P{unit_p}</th><th>centre</th>"
        "<th>contact semi-axes</th><th>error estimate</th></tr>"
    )
    body = "".join(
        f"<tr><td>{_num(d)}</td><td>{_num(p)}</td><td>{_num(h)}</td>"
        f"<td>{_num(s[0])}, {_num(s[1])}</td><td>{_num(e)}</td></tr>"
        for d, p, h, s, e in zip(c.delta, c.force, c.center, c.contact_size, c.error_estimate)
    )
    table = (
        f"<table><caption style='text-align:left'><b>Curve</b>, {len(c)} points, "
        f"{html.escape(c.units)}</caption>{head}{body}</table>"
    )
    return _side_by_side(table, line_svg([(c.delta, c.force, "#1f77b4", False)]))


def fit_html(fit: Any) -> str:
    """``CoatingFit._repr_html_``: A and beta with their standard errors; data against fit."""
    unit = " m/Pa^beta" if fit.units == "SI" else ""
    rows = [
        ("A (compliance)", f"{_num(fit.compliance)} &plusmn; {_num(fit.stderr[0])}{unit}"),
        ("beta", f"{_num(fit.beta)} &plusmn; {_num(fit.stderr[1])}"),
        ("points", str(len(fit.deltas))),
        ("residual scatter", _num(fit.residual_std)),
        ("iterations", str(fit.iterations)),
        ("grid h, error estimate", f"{_num(fit.h)}, {_num(fit.error_estimate)}"),
    ]
    order = np.argsort(fit.deltas)
    picture = line_svg(
        [
            (fit.deltas, fit.forces, "#d62728", True),
            (fit.deltas[order], fit.forces_fitted[order], "#1f77b4", False),
        ]
    )
    return _side_by_side(_table("CoatingFit", rows), picture)
