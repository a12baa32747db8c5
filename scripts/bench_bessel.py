#!/usr/bin/env python3
"""Time K_{i nu}(x): wedgecontact against python-flint and mpmath, same points, one run.

    python3 scripts/bench_bessel.py [--n-nu 24] [--n-x 24] [--repeat 15] [--cpu]
                                    [--batch-nu 400 --batch-x 500] [--json OUT]

Points: a grid of nu in [0, 60] and x in [0.01, 60] (log-spaced), covering
x < nu (oscillatory region) and x > nu. Timings per value:

* wedgecontact, vectorised: one call on all points, total time / points,
  median over --repeat calls;
* wedgecontact, scalar calls: one Python call per point (includes the Python
  call overhead), median over points;
* python-flint ``acb(x).bessel_k(acb(0, nu))`` at ctx.prec = 53, median over points;
* mpmath ``besselk(1j*nu, x)`` at mp.dps = 15, median over points;
* wedgecontact, the batch: one call on the same kind of grid with
  ``--batch-nu x --batch-x`` points (default 400 x 500 = 200 000, all threads),
  total time / points, median over --repeat calls; its ratio is python-flint's
  median per value above (same run) over it. Also the same calls' CPU time
  per value (``time.process_time``, all threads summed: the work, which on a
  loaded machine is the steadier figure; on an idle one with T threads the
  wall time approaches it over T). ``--batch-nu 0`` skips it.

``--json OUT`` also writes the rows, the batch and the machine's load average
(``os.getloadavg``, before and after) to OUT (docs/study/bessel_batch.json is
this script's output, read by scripts/docs_figures.py).

With ``--cpu`` every time is CPU time of this process (``time.process_time``)
instead of wall time: on a loaded machine other jobs' time slices then do not
count (run with ``RAYON_NUM_THREADS=1`` so that the vectorised row is the cost
of one thread; with two threads it sums both).

Also reports the largest error of each against flint at 300 bits (relative
where x >= nu; on the scaled value relative to its envelope where x < nu,
the metric of tests/test_bessel.py). Prints a markdown table.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import time

import mpmath
import numpy as np
from flint import acb, ctx

import wedgecontact as wc


def grid(n_nu: int, n_x: int):
    nu = np.linspace(0.0, 60.0, n_nu)
    n_small = max(2, n_x // 4)
    x = np.concatenate([np.geomspace(0.01, 1.0, n_small), np.linspace(2.0, 60.0, n_x - n_small)])
    nn, xx = np.meshgrid(nu, x, indexing="ij")
    return nn.ravel(), xx.ravel()


def flint_k(nu: float, x: float, prec: int) -> float:
    old = ctx.prec
    ctx.prec = prec
    try:
        return float(acb(x).bessel_k(acb(0, nu)).real.mid())
    finally:
        ctx.prec = old


def reference(nu: np.ndarray, x: np.ndarray) -> np.ndarray:
    """K_{i nu}(x) from flint at 300 bits (ball radius checked)."""
    out = np.empty_like(nu)
    old = ctx.prec
    ctx.prec = 300
    try:
        for i, (n, v) in enumerate(zip(nu, x)):
            k = acb(float(v)).bessel_k(acb(0, float(n))).real
            if not k.rad() <= abs(k.mid()) * 1e-20 + 1e-320:
                raise RuntimeError(f"reference not accurate at nu={n}, x={v}: {k}")
            out[i] = float(k.mid())
    finally:
        ctx.prec = old
    return out


def error_metric(value: np.ndarray, ref: np.ndarray, nu: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Relative error where x >= nu; scaled error over the envelope where x < nu."""
    osc = x < nu
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        scale = np.exp(np.pi * nu / 2)
        env = np.sqrt(2 * np.pi) * (nu * nu - x * x + nu ** (4.0 / 3.0)) ** -0.25
        rel = np.abs(value - ref) / np.abs(ref)
        envrel = np.abs(value - ref) * scale / env
    err = np.where(osc, envrel, rel)
    return np.where(np.isfinite(err), err, np.inf)


CLOCK = time.perf_counter


def per_point_times(func, nu: np.ndarray, x: np.ndarray, inner: int = 1):
    """Per-value time of func(nu_i, x_i) at each point (best of 3), and the values."""
    times, values = [], []
    for n, v in zip(nu.tolist(), x.tolist()):
        best = math.inf
        for _ in range(3):
            t0 = CLOCK()
            for _ in range(inner):
                r = func(n, v)
            best = min(best, (CLOCK() - t0) / inner)
        times.append(best)
        values.append(r)
    return np.array(times), np.array(values, dtype=float)


def mpmath_k(n: float, v: float) -> float:
    return float(mpmath.re(mpmath.besselk(1j * n, v)))


def batch_time(n_nu: int, n_x: int, repeat: int):
    """Median time per value of one vectorised call on grid(n_nu, n_x), all threads.

    Also the median CPU time per value of the same calls (``time.process_time``,
    summed over the threads: the work, which other jobs on a loaded machine
    disturb less than the wall time)."""
    nu, x = grid(n_nu, n_x)
    wc.bessel_k_imag(nu, x)  # warm-up (thread pool)
    times, cpu = [], []
    for _ in range(repeat):
        t0, c0 = CLOCK(), time.process_time()
        wc.bessel_k_imag(nu, x)
        times.append((CLOCK() - t0) / nu.size)
        cpu.append((time.process_time() - c0) / nu.size)
    return nu.size, statistics.median(times), min(times), statistics.median(cpu)


def measure(n_nu: int, n_x: int, repeat: int):
    nu, x = grid(n_nu, n_x)
    ref = reference(nu, x)
    rows = []

    # ours, vectorised
    wc.bessel_k_imag(nu, x)  # warm-up (thread pool)
    batch = []
    for _ in range(repeat):
        t0 = CLOCK()
        ours = wc.bessel_k_imag(nu, x)
        batch.append((CLOCK() - t0) / nu.size)
    rows.append(("wedgecontact (vectorised)", statistics.median(batch), ours))

    t, v = per_point_times(lambda n, s: wc.bessel_k_imag(n, s), nu, x, inner=20)
    rows.append(("wedgecontact (scalar calls)", float(np.median(t)), v))

    mpmath.mp.dps = 15
    t, v = per_point_times(mpmath_k, nu, x)
    rows.append(("mpmath besselk, dps 15", float(np.median(t)), v))

    t, v = per_point_times(lambda n, s: flint_k(n, s, 53), nu, x, inner=3)
    rows.append(("python-flint acb.bessel_k, 53 bits", float(np.median(t)), v))

    out = []
    for name, med, vals in rows:
        err = error_metric(vals, ref, nu, x)
        out.append((name, med, float(np.max(err)), float(np.median(err))))
    return nu.size, int(np.sum(x < nu)), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n-nu", type=int, default=24)
    ap.add_argument("--n-x", type=int, default=24)
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--cpu", action="store_true", help="CPU time of this process, not wall time")
    ap.add_argument("--batch-nu", type=int, default=400, help="batch grid: nu values (0: no batch)")
    ap.add_argument("--batch-x", type=int, default=500, help="batch grid: x values")
    ap.add_argument("--json", help="also write the results to this JSON file")
    args = ap.parse_args()
    global CLOCK
    if args.cpu:
        CLOCK = time.process_time
    load_before = os.getloadavg()
    n, n_osc, rows = measure(args.n_nu, args.n_x, args.repeat)
    batch = None
    if args.batch_nu > 0:
        batch = batch_time(args.batch_nu, args.batch_x, args.repeat)
    load_after = os.getloadavg()
    ours = rows[0][1]
    import flint

    print(
        f"K_{{i nu}}(x) on {n} points (nu in [0, 60], x in [0.01, 60], {n_osc} with x < nu); "
        f"{platform.python_implementation()} {platform.python_version()}, "
        f"mpmath {mpmath.__version__}, python-flint {flint.__version__}, wedgecontact {wc.__version__}"
    )
    print()
    print(f"Times: {'CPU time (time.process_time)' if args.cpu else 'wall time'}.")
    print()
    print(
        "| method | median time per value | ratio to wedgecontact (vectorised) | max error | median error |"
    )
    print("|---|---|---|---|---|")
    for name, med, emax, emed in rows:
        print(f"| {name} | {med * 1e6:.3g} us | {med / ours:.3g}x | {emax:.2e} | {emed:.2e} |")
    flint_t = rows[3][1]
    if batch is not None:
        bn, bmed, bbest, bcpu = batch
        print(
            f"| wedgecontact, batch of {bn} points (all threads) | {bmed * 1e6:.3g} us "
            f"(best {bbest * 1e6:.3g}) | python-flint / batch: {flint_t / bmed:.0f}x "
            f"(over the best call: {flint_t / bbest:.0f}x) | | |"
        )
        print(
            f"| the same calls' CPU time (all threads summed) | {bcpu * 1e6:.3g} us "
            f"| python-flint / CPU time: {flint_t / bcpu:.0f}x | | |"
        )
    print()
    print(f"Load average (1, 5, 15 min): before {load_before}, after {load_after}.")
    print()
    print(
        "Error against flint at 300 bits: relative where x >= nu; where x < nu, error of "
        "e^{pi nu/2} K over its envelope sqrt(2 pi)(nu^2 - x^2 + nu^(4/3))^(-1/4). "
        "python-flint returns a ball: its error column is that of the midpoint; where the "
        "midpoint is far off (x < nu at 53 bits) the ball's radius says so."
    )
    if args.json:
        out = {
            "points": n,
            "points_x_lt_nu": n_osc,
            "clock": "cpu" if args.cpu else "wall",
            "threads": os.cpu_count(),
            "load_before": list(load_before),
            "load_after": list(load_after),
            "rows": [
                {"method": name, "seconds_per_value": med, "max_error": emax, "median_error": emed}
                for name, med, emax, emed in rows
            ],
        }
        if batch is not None:
            out["batch"] = {
                "points": batch[0],
                "grid": [args.batch_nu, args.batch_x],
                "seconds_per_value": batch[1],
                "best_seconds_per_value": batch[2],
                "flint_ratio": flint_t / batch[1],
                "flint_ratio_best": flint_t / batch[2],
                "cpu_seconds_per_value": batch[3],
                "flint_ratio_cpu": flint_t / batch[3],
            }
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=1)
            fh.write("\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
