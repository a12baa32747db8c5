"""Time ``Wedge.k_star`` on the Table 1 grid from Python (pointwise vs grid path),
or, with ``edge``, solves near the wedge's edge.

The grid: radii ``1 + x_i`` for the 33 nodes ``x_i`` every 1/32 on [-0.5, 0.5]
(``r`` and ``x``), and the 65 offsets ``dz = k/32``. "pointwise" passes the
33 x 33 x 65 points as equal-shape arrays; "broadcast" passes
``r[:, None, None], x[None, :, None], dz[None, None, :]`` (the grid path).
Each repetition builds a fresh ``Wedge`` (no cached Bessel rows). Prints a
markdown table of medians and checks that both paths give the same numbers.

    python3 scripts/bench_kstar.py [--repeat 3]
    python3 scripts/bench_kstar.py edge [--repeat 3]

``edge``: the bare clamped Table 1 scene at ``h = 1/16`` (fixed rectangle)
with its centre at ``lam = eps + gap``, ``gap = lam - eps`` = 0.5, 0.1,
0.01; prints the median solve time and its ratio to ``gap = 0.5``
(``lam = 1``). The s-nodes of the ``K_*`` grid at each gap, before and after
the softplus map, come from the Rust example
``cargo run --release --example edge_grid -- GAP 1e-6`` (the solve's kernel
tol at ``tol = 1e-4``).
"""

from __future__ import annotations

import argparse
import math
import statistics
import subprocess
import sys
import time

import numpy as np

import wedgecontact as wc

FACES = (("sliding", 1.5), ("clamped", math.pi / 2), ("free", math.pi / 2))


def edge_one(gap: float) -> None:
    """One near-edge solve in this (fresh) process: prints its time and ``P``."""
    scene = wc.Scene(face="clamped", alpha=math.pi / 2, lam=0.5 + gap, compliance=0.0)
    t0 = time.perf_counter()
    sol = wc.solve(scene, h=1 / 16, domain="fixed")
    print(time.perf_counter() - t0, sol.force)


def edge(repeat: int) -> None:
    """Near-edge series: solve time against the gap ``lam - eps``, each solve
    in a fresh process (the kernel caches would make repeats free)."""
    print("| lam - eps | lam | solve [s] | ratio to lam = 1 | P |")
    print("|---|---|---|---|---|")
    ref = None
    for gap in (0.5, 0.1, 0.01):
        runs = []
        for _ in range(repeat):
            cmd = [sys.executable, __file__, "edge-one", "--gap", repr(gap)]
            out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
            runs.append(tuple(float(v) for v in out.split()))
        t = statistics.median(r[0] for r in runs)
        ref = t if ref is None else ref
        print(f"| {gap:g} | {0.5 + gap:g} | {t:.3g} | {t / ref:.1f} | {runs[0][1]:.6g} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", nargs="?", choices=("grid", "edge", "edge-one"), default="grid")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--gap", type=float, default=0.01, help="lam - eps (edge-one)")
    args = ap.parse_args()
    if args.what == "edge":
        edge(args.repeat)
        return
    if args.what == "edge-one":
        edge_one(args.gap)
        return
    r = 1.0 + np.linspace(-0.5, 0.5, 33)
    dz = np.arange(65) / 32.0
    rr, xx, zz = (a.reshape(-1).copy() for a in np.meshgrid(r, r, dz, indexing="ij"))
    print("| face | alpha | pointwise [s] | broadcast (grid path) [s] | ratio | same bits |")
    print("|---|---|---|---|---|---|")
    for face, alpha in FACES:
        times: dict[str, list[float]] = {"pointwise": [], "broadcast": []}
        out = {}
        for _ in range(args.repeat):
            for name, spent in times.items():
                w = wc.Wedge(alpha, 0.3, face)
                t0 = time.perf_counter()
                if name == "pointwise":
                    v = np.asarray(w.k_star(rr, xx, zz)).reshape(33, 33, 65)
                else:
                    v = np.asarray(w.k_star(r[:, None, None], r[None, :, None], dz))
                spent.append(time.perf_counter() - t0)
                out[name] = v
        p, g = (statistics.median(times[k]) for k in ("pointwise", "broadcast"))
        same = bool(np.array_equal(out["pointwise"], out["broadcast"]))
        print(f"| {face} | {alpha:.4g} | {p:.3g} | {g:.3g} | {p / g:.1f} | {same} |")


if __name__ == "__main__":
    main()
