"""Pictures (matplotlib is optional: ``pip install wedgecontact[plot]``).

Figures are made with ``matplotlib.figure.Figure`` directly (no pyplot state,
no backend needed to save a file); Jupyter displays them as they are returned.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

__all__ = ["plot_solution", "plot_table1", "plot_curve"]


def _figure(figsize: Any) -> Any:
    try:
        from matplotlib.figure import Figure
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError(
            "plotting needs matplotlib: pip install 'wedgecontact[plot]' (or matplotlib)"
        ) from None
    return Figure(figsize=figsize, layout="constrained")


def _finish(fig: Any, path: Optional[str]) -> Any:
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def plot_solution(sol: Any, path: Optional[str] = None, figsize: Any = (11, 4.8)) -> Any:
    """Pressure over ``S`` with the contact boundary and the direction of the
    wedge edge, and the profiles ``q(x, 0)`` and ``q(0, y)``; ``sol`` is a
    :class:`Solution` or a :class:`PhysicalSolution`. Returns the Figure."""
    physical = hasattr(sol, "dimensionless")
    x, y, q = np.asarray(sol.x), np.asarray(sol.y), np.asarray(sol.pressure)
    h = sol.h
    if physical:
        xl, yl, ql = "x (m from the edge)", "y (m, along the edge)", "q (Pa)"
        if sol.half_space:
            xl = "x (m from the punch axis)"
        x_axis = sol.x_origin
        edge: Optional[float] = None if sol.half_space else sol.edge
        title = f"P = {sol.force:.4g} N, H = {sol.center:.4g} m"
    else:
        xl, yl, ql = "x", "y (along the edge)", "q"
        x_axis = 0.0
        scene = getattr(sol, "scene", None)
        lam = scene.lam if scene is not None else math.nan
        edge = -lam if math.isfinite(lam) else None
        title = f"P = {sol.force:.4g}, H/b = {sol.center:.4g}"
    fig = _figure(figsize)
    grid = fig.add_gridspec(2, 2, width_ratios=[1.1, 1.0])
    ax = fig.add_subplot(grid[:, 0])
    xe = np.concatenate([x - h / 2, [x[-1] + h / 2]])
    ye = np.concatenate([y - h / 2, [y[-1] + h / 2]])
    mesh = ax.pcolormesh(xe, ye, q, cmap="viridis", shading="flat")
    fig.colorbar(mesh, ax=ax, label=ql)
    contact = np.asarray(sol.contact, dtype=float)
    if contact.any() and not contact.all() and min(contact.shape) >= 2:
        ax.contour(x, y, contact, levels=[0.5], colors="white", linewidths=1.2)
    punch = getattr(getattr(sol, "scene", None), "punch", None)
    outline = punch.base_outline(shift=x_axis) if punch is not None else None
    if outline is not None:
        ax.plot(outline[0], outline[1], color="orange", lw=1.2, ls="--", label="punch base")
        ax.set_xlim(xe[0], xe[-1])
        ax.set_ylim(ye[0], ye[-1])
    ax.set_aspect("equal")
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    base = "; orange: punch base" if outline is not None else ""
    ax.set_title(f"pressure; white: contact boundary{base}\n{title}", fontsize=10)
    where = f"edge at x = {edge:g}" if edge is not None else "half-space: no edge"
    ax.annotate(
        "",
        xy=(0.02, -0.16),
        xytext=(0.32, -0.16),
        xycoords="axes fraction",
        arrowprops=dict(arrowstyle="->", color="crimson", lw=1.5),
        annotation_clip=False,
    )
    ax.text(
        0.34,
        -0.16,
        f"towards the wedge edge ({where})",
        transform=ax.transAxes,
        va="center",
        fontsize=8,
        color="crimson",
    )
    xs = np.linspace(x[0], x[-1], 8 * len(x))
    ys = np.linspace(y[0], y[-1], 8 * len(y))
    ax1 = fig.add_subplot(grid[0, 1])
    ax1.plot(xs, sol.pressure_at(xs, 0.0), color="C0")
    ax1.set_xlabel(xl)
    ax1.set_ylabel("q(x, 0)")
    ax1.axvline(x_axis, color="0.7", lw=0.8)
    ax1.set_title("across the edge (x decreasing towards it)", fontsize=9)
    ax2 = fig.add_subplot(grid[1, 1])
    ax2.plot(ys, sol.pressure_at(x_axis, ys), color="C1")
    ax2.set_xlabel(yl)
    ax2.set_ylabel("q(0, y)" if not physical else "q(a, y)")
    ax2.set_title("along the edge", fontsize=9)
    return _finish(fig, path)


def plot_table1(
    rows: Sequence[Dict[str, Any]], path: Optional[str] = None, figsize: Any = (12, 4)
) -> Any:
    """Table 1: ``q(x, 0) * 1e3`` ours (lines) and the paper's (markers), one
    panel per problem; ``P * 1e3`` in the legend. Returns the Figure."""
    fig = _figure(figsize)
    problems: List[str] = sorted({r["problem"] for r in rows})
    axes = fig.subplots(1, len(problems), sharey=True, squeeze=False)[0]
    for ax, prob in zip(axes, problems):
        for k, row in enumerate(r for r in rows if r["problem"] == prob):
            xs = np.asarray(row["x"], dtype=float)
            paper = np.array([np.nan if v in (None, 0) else v for v in row["paper_q"]], dtype=float)
            color = f"C{k}"
            pf = row.get("paper_force")
            ax.plot(
                xs,
                paper,
                "o",
                color=color,
                mfc="none",
                label=f"paper A={row['compliance']:g}" + (f", P={pf:.3g}" if pf else ""),
            )
            if row.get("q") is not None:
                ours = np.array([np.nan if v in (None, 0) else v for v in row["q"]], dtype=float)
                ax.plot(
                    xs,
                    ours,
                    "-",
                    color=color,
                    label=f"ours A={row['compliance']:g}, P={row['force']:.3g}",
                )
        ax.set_title(f"Problem {prob}")
        ax.set_xlabel("x")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("q(x, 0) * 1e3")
    fig.suptitle("Table 1 of Aleksandrov & Pozharskii (2008): ours vs the paper", fontsize=10)
    return _finish(fig, path)


def plot_curve(curve: Any, path: Optional[str] = None, figsize: Any = (12, 3.8)) -> Any:
    """Force-indentation curve, contact semi-axes and centre against the force."""
    u = curve.units
    fl, dl, ll = ("P (N)", "delta (m)", "(m)") if u == "SI" else ("P", "delta", "")
    fig = _figure(figsize)
    a1, a2, a3 = fig.subplots(1, 3)
    a1.plot(curve.delta, curve.force, "o-")
    a1.set_xlabel(dl)
    a1.set_ylabel(fl)
    a1.set_title("force vs indentation", fontsize=9)
    a2.plot(curve.force, curve.contact_size[:, 0], "o-", label="along x (across the edge)")
    a2.plot(curve.force, curve.contact_size[:, 1], "s-", label="along y (along the edge)")
    a2.set_xlabel(fl)
    a2.set_ylabel(f"contact semi-axis {ll}".strip())
    a2.legend(fontsize=7)
    a2.set_title("contact size", fontsize=9)
    a3.plot(curve.force, curve.center, "o-")
    a3.set_xlabel(fl)
    a3.set_ylabel("H (m)" if u == "SI" else "H / b")
    a3.set_title("centre of pressure", fontsize=9)
    return _finish(fig, path)
