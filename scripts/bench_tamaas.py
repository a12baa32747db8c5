#!/usr/bin/env python3
"""Half-space Hertz: wedgecontact against Tamaas on the same grid and the same force.

    python3 scripts/bench_tamaas.py [--h 64 128] [--repeat 5] [--domain auto|fixed]

Scene: ``lam = inf`` (half-space), ``A = 0`` (bare), ``a0 = b0 = 0.3``,
``delta = 0.05``, solved by ``wedgecontact.solve(scene, h=h)`` (one fixed
grid, its automatic rectangle, or with ``--domain fixed`` the paper's 1 x 2).
Tamaas 2.9 ``PolonskyKeerRey`` with the non-periodic DC-FFT operator
(``registerNonPeriodic(model, "dcfft")``) is then given the same nodes (one
cell of side ``h`` centred on each of our nodes, so the rectangle is ``nx h``
by ``ny h``), the same surface ``-a0 x^2 - b0 y^2`` at those nodes and the
same total force. ``E = 1/pi``, ``nu = 0``: the paper's
dimensionless units (``E* = 1/pi``, checked below by a unit cell load).

Two comparisons, interleaved run by run (same load on both), medians of
``--repeat`` runs:

* ``delta``: ours under displacement control (its natural mode) against
  Tamaas at our computed force;
* ``force``: ours under force control (``Scene(force=P)``, delta solved for)
  against Tamaas at the same ``P``.

A fixed-``h`` solve also solves the grids ``2 h`` and ``4 h`` (for its error
estimate); the column "finest grid only" is ``t(h) - t(2 h)`` of the same
round (``t(2 h)`` covers ``2 h``, ``4 h``, ``8 h``), the cost of the one grid
Tamaas solves.

Both codes then solve the same discrete problem (piecewise-constant
pressure on the cells, exact cell integrals of ``1/R``, collocation at the
cell centres), so the pressures must agree to the iterations' tolerances:
the script prints the largest pressure difference over the largest pressure,
the contact nodes that differ, and Tamaas's approach (mean gap closure over
its contact nodes) against our ``delta``. Prints a markdown table. Exits
with a message (status 0) when Tamaas is not installed.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import sys
import time
from typing import Any, Dict, List, Tuple

import numpy as np

import wedgecontact as wc

A0 = 0.3
DELTA = 0.05


def hertz_force(delta: float, a0: float) -> float:
    """Hertz force of the paraboloid ``a0 r^2`` in the paper's units (``E* = 1/pi``)."""
    return 4.0 / (3.0 * math.pi) * math.sqrt(1.0 / (2.0 * a0)) * delta**1.5


DOMAIN = "auto"


def ours(h: float, force: float | None) -> wc.Solution:
    scene = wc.Scene(lam=math.inf, compliance=0.0, a0=A0, b0=A0, delta=DELTA, force=force)
    return wc.solve(scene, h=h, domain=DOMAIN)


def smooth_size(n: int) -> int:
    """The least ``m >= n`` whose prime factors are 2, 3 and 5 (a fast FFT length)."""
    m = n
    while True:
        k = m
        for p in (2, 3, 5):
            while k % p == 0:
                k //= p
        if k == 1:
            return m
        m += 1


def tamaas_solve(
    x: np.ndarray, y: np.ndarray, h: float, force: float, pad: bool = False
) -> Tuple[np.ndarray, float]:
    """Tamaas's pressure on the nodes ``x`` (first index) by ``y``, and its approach.

    ``pad``: add nodes beyond the last ones up to 5-smooth sizes (FFTW is
    slow on lengths with large prime factors). The added nodes lie outside
    the contact, where the pressure is 0 either way, so the discrete problem
    is the same; the pressure returned is that on the original nodes."""
    import tamaas as tm

    n0x, n0y = x.size, y.size
    if pad:
        x = x[0] + h * np.arange(smooth_size(n0x))
        y = y[0] + h * np.arange(smooth_size(n0y))
    nx, ny = x.size, y.size
    model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [nx * h, ny * h], [nx, ny])
    model.E, model.nu = 1.0 / math.pi, 0.0
    tm.ModelFactory.registerNonPeriodic(model, "dcfft")
    X, Y = np.meshgrid(x, y, indexing="ij")
    surf = np.ascontiguousarray(-A0 * (X**2 + Y**2))
    solver = tm.PolonskyKeerRey(model, surf, 1e-12)
    solver.setIntegralOperator("dcfft")
    solver.max_iter = 20000
    solver.solve(force / (nx * h * ny * h))
    p = np.array(model.traction).reshape(nx, ny)
    d = np.zeros_like(p)
    model.operators["dcfft"](p, d)
    c = p > 0
    return p[:n0x, :n0y], float(np.mean((d - surf)[c]))


def unit_cell_check() -> float:
    """Tamaas's displacement at the centre of a unit pressure on one cell, over
    the exact integral of ``1 / (pi E* R) = 1 / R`` over the cell (Love)."""
    import tamaas as tm

    n = 16
    m = tm.ModelFactory.createModel(tm.model_type.basic_2d, [1.0, 1.0], [n, n])
    m.E, m.nu = 1.0 / math.pi, 0.0
    tm.ModelFactory.registerNonPeriodic(m, "dcfft")
    tr = np.zeros((n, n))
    tr[n // 2, n // 2] = 1.0
    d = np.zeros_like(tr)
    m.operators["dcfft"](tr, d)
    a = 0.5 / n  # half side: the integral of 1/r over a square of side 2a is 8 a asinh(1)
    exact = 8.0 * a * math.asinh(1.0)
    return float(d[n // 2, n // 2] / exact)


def measure(h: float, repeat: int) -> Dict[str, Any]:
    ref = ours(h, None)
    x, y = np.asarray(ref.x), np.asarray(ref.y)
    p_ours = np.asarray(ref.pressure).T  # [i, j] at (x[i], y[j])
    force = ref.force
    t_delta: List[float] = []
    t_force: List[float] = []
    t_tm: List[float] = []
    t_tm_h: List[float] = []
    t_coarse: List[float] = []
    t_pad: List[float] = []
    sol_f = None
    p_tm = np.empty(0)
    app = math.nan
    p_tm_h = np.empty(0)
    p_pad = np.empty(0)
    for _ in range(repeat):  # interleaved: each round runs all four once
        t0 = time.perf_counter()
        ours(h, None)
        t_delta.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ours(2 * h, None)
        t_coarse.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        p_tm, app = tamaas_solve(x, y, h, force)
        t_tm.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        p_pad, _ = tamaas_solve(x, y, h, force, pad=True)
        t_pad.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        sol_f = ours(h, hertz_force(DELTA, A0))
        t_force.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        p_tm_h, _ = tamaas_solve(
            np.asarray(sol_f.x), np.asarray(sol_f.y), h, hertz_force(DELTA, A0)
        )
        t_tm_h.append(time.perf_counter() - t0)
    assert sol_f is not None
    pmax = float(np.max(p_ours))
    diff = float(np.max(np.abs(p_tm - p_ours))) / pmax
    flips = int(np.sum((p_tm > 0) != (p_ours > 0)))
    pf = np.asarray(sol_f.pressure).T
    diff_f = float(np.max(np.abs(p_tm_h - pf))) / float(np.max(pf))
    return {
        "h": h,
        "nodes": x.size * y.size,
        "grid": f"{x.size} x {y.size}",
        "levels": len(ref.levels),
        "iterations": ref.iterations,
        "timings": dict(ref.timings),
        "ours_delta": statistics.median(t_delta),
        "ours_finest": statistics.median(a - b for a, b in zip(t_delta, t_coarse)),
        "tamaas_delta": statistics.median(t_tm),
        "tamaas_padded": statistics.median(t_pad),
        "padded_grid": f"{smooth_size(x.size)} x {smooth_size(y.size)}",
        "pressure_diff_padded": float(np.max(np.abs(p_pad - p_ours))) / float(np.max(p_ours)),
        "ours_force": statistics.median(t_force),
        "tamaas_force": statistics.median(t_tm_h),
        "iterations_force": sol_f.iterations,
        "pressure_diff": diff,
        "pressure_diff_force": diff_f,
        "contact_flips": flips,
        "approach": app,
        "delta": ref.delta,
        "force": force,
        "hertz_error": abs(force / hertz_force(DELTA, A0) - 1.0),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--h", type=int, nargs="+", default=[64, 128], help="1/h values")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument(
        "--domain",
        choices=["auto", "fixed"],
        default="auto",
        help="our rectangle: the bounding box of S0 (auto) or the paper's 1 x 2 (fixed)",
    )
    args = ap.parse_args()
    global DOMAIN
    DOMAIN = args.domain
    try:
        import tamaas
    except ImportError as exc:
        print(f"Tamaas not installed ({exc}); `pip install tamaas` to run this comparison.")
        return
    tamaas.set_log_level(tamaas.LogLevel.error)
    calib = unit_cell_check()
    rows = [measure(1.0 / k, args.repeat) for k in args.h]
    print(
        f"Half-space Hertz (lam = inf, A = 0, a0 = b0 = {A0}, delta = {DELTA}); "
        f"wedgecontact {wc.__version__}, Tamaas {tamaas.__version__}, "
        f"Python {platform.python_version()}; domain {DOMAIN!r}; "
        f"medians of {args.repeat} interleaved runs, load average {os.getloadavg()[0]:.1f}. "
        f"Tamaas unit-cell influence / exact = {calib:.9f}."
    )
    print()
    print(
        "| h | grid | ours, delta given [s] | finest grid only [s] | Tamaas, our P [s] | ratio "
        "| ratio, finest only | Tamaas padded: grid, time [s], ratio | ours, force given [s] | Tamaas, same force [s] | ratio "
        "| ours: grids, iterations (delta; force) | ours: kernel + assembly, iteration [s] "
        "| max dp / max p (delta; force; padded) | contact nodes differing | Tamaas approach - delta |"
    )
    print("|" + "---|" * 16)
    for r in rows:
        t = r["timings"]
        print(
            f"| 1/{round(1 / r['h'])} | {r['grid']} | {r['ours_delta']:.3g} | {r['ours_finest']:.3g} "
            f"| {r['tamaas_delta']:.3g} | {r['ours_delta'] / r['tamaas_delta']:.2f} "
            f"| {r['ours_finest'] / r['tamaas_delta']:.2f} | {r['padded_grid']}, "
            f"{r['tamaas_padded']:.3g}, {r['ours_delta'] / r['tamaas_padded']:.2f} "
            f"| {r['ours_force']:.3g} "
            f"| {r['tamaas_force']:.3g} | {r['ours_force'] / r['tamaas_force']:.2f} "
            f"| {r['levels']}, {r['iterations']}; {r['iterations_force']} "
            f"| {t['kernel'] + t['assembly']:.3g}, {t['iteration']:.3g} "
            f"| {r['pressure_diff']:.1e}; {r['pressure_diff_force']:.1e}; padded "
            f"{r['pressure_diff_padded']:.1e} | {r['contact_flips']} "
            f"| {r['approach'] - r['delta']:.1e} |"
        )
    sys.stdout.flush()


if __name__ == "__main__":
    main()
