#!/usr/bin/env python3
"""Reference table for K_{i nu}(x) (Macdonald function of imaginary order).

Writes crates/kernel/tests/data/bessel_reference.csv with columns

    nu, x, ks, m

* nu, x : the doubles evaluated at, written with repr(float) (exact round trip);
* ks    : the scaled value e^{pi nu/2} K_{i nu}(x), 20 significant digits (it may
          be below the double range, e.g. 2.6e-653 at nu = 0.5, x = 1500: it then
          parses to 0 or a subnormal, and the tests' metric floors the scale);
* m     : the envelope scale of the error metric, sqrt(2 pi) (nu^2 - x^2 +
          nu^(4/3))^(-1/4) for x < nu, and 0 for x >= nu (pure relative error).

Values come from python-flint (Arb): acb(x).bessel_k(acb(0, nu)), with ctx.prec
raised until the ball's relative radius is < 1e-20 (or, at points extremely close
to a zero of the oscillating function, until the radius is < 1e-20 * m, i.e. the
metric's own scale).

The points cover nu in [0, 1500], x in [1e-10, 1500] (TOMS 831's domain): a
grid, the turning band x ~ nu, tiny x at large nu, x >> nu, and random points;
plus x below 1e-10 down to 5e-324.

Usage: python3 scripts/gen_bessel_reference.py
       python3 scripts/gen_bessel_reference.py --dense 4000 --seed 7 \
           --out crates/kernel/tests/data/bessel_dense.csv
           (the committed dense table of crates/kernel/tests/bessel_dense.rs and
           bessel_saddle.rs, run by default)
       python3 scripts/gen_bessel_reference.py --dense 60000 --seed 7 --out /tmp/dense.csv
           (a larger one for their ignored variants, BESSEL_DENSE_CSV, not committed)
"""

import argparse
import math
import os
import random

from flint import acb, arb, ctx

OUT = os.path.join(
    os.path.dirname(__file__),
    "..",
    "crates",
    "kernel",
    "tests",
    "data",
    "bessel_reference.csv",
)


def envelope(nu, x):
    if x >= nu:
        return 0.0
    return math.sqrt(2 * math.pi) * (nu * nu - x * x + nu ** (4.0 / 3.0)) ** -0.25


def reference(nu, x):
    m = envelope(nu, x)
    prec = 128
    while True:
        ctx.prec = prec
        k = acb(arb(x)).bessel_k(acb(0, arb(nu)))
        s = (arb.pi() * arb(nu) / 2).exp() * k.real
        # Compared as arbs: below x ~ nu + 708 the value underflows a double.
        mid = abs(s.mid())
        rad = s.rad()
        if s.is_finite() and (
            (mid > 0 and rad < arb(1e-20) * mid) or (m > 0 and rad < arb(1e-20 * m))
        ):
            ctx.prec = 128
            return s.str(20, radius=False, more=True), m
        prec *= 2
        if prec > 1 << 16:
            raise RuntimeError(f"no convergence at nu={nu!r}, x={x!r}")


def logspace(a, b, n):
    la, lb = math.log10(a), math.log10(b)
    inner = [10 ** (la + (lb - la) * i / (n - 1)) for i in range(1, n - 1)]
    return [a] + inner + [b]  # exact end points


# The domain (TOMS 831's): nu in [0, NU_MAX], x in [X_MIN, X_MAX]; the crate's
# extends to every x > 0, so a few points lie below X_MIN.
NU_MAX = 1500.0
X_MIN = 1e-10
X_MAX = 1500.0


def dedupe(pts):
    """Round to doubles, drop x <= 0 and repeats, keep order."""
    seen = set()
    out = []
    for n, x in pts:
        n, x = float(n), float(x)
        if x <= 0 or (n, x) in seen:
            continue
        seen.add((n, x))
        out.append((n, x))
    return out


def points():
    pts = []
    xs = logspace(X_MIN, X_MAX, 26)
    nus = [0.0] + logspace(1e-2, NU_MAX, 19)
    pts += [(n, x) for n in nus for x in xs]
    # Turning-point band |x - nu| ~ nu^(1/3).
    for n in [
        1.0,
        3.0,
        7.5,
        10.0,
        20.0,
        30.0,
        45.0,
        60.0,
        100.0,
        150.0,
        200.0,
        350.0,
        500.0,
        700.0,
        900.0,
        1100.0,
        1300.0,
        1500.0,
    ]:
        for c in [
            -6.0,
            -4.0,
            -2.5,
            -1.5,
            -1.0,
            -0.5,
            -0.2,
            0.0,
            0.2,
            0.5,
            1.0,
            2.0,
            4.0,
        ]:
            x = n + c * n ** (1.0 / 3.0)
            if 0 < x <= X_MAX:
                pts.append((n, x))
        pts.append((n, n))
    # Deep oscillation: nu >= 100, x <= 1.
    for n in [100.0, 137.5, 200.0, 300.0, 420.0, 500.0, 750.0, 1000.0, 1234.5, 1500.0]:
        for x in [1e-10, 1e-7, 1e-4, 1e-2, 0.1, 0.37, 1.0]:
            pts.append((n, x))
    # Tiny x.
    for x in [1e-10, 3e-10, 1e-9, 1e-8]:
        for n in [0.0, 1e-6, 1e-3, 0.5, 5.0, 30.0, 250.0, 800.0, 1500.0]:
            pts.append((n, x))
    # x below X_MIN, down to the smallest subnormal (the series holds there too).
    for x in [5e-324, 1e-310, 1e-300, 1e-200, 1e-100, 1e-50, 1e-20]:
        for n in [0.0, 1e-6, 0.5, 7.5, 100.0, 1000.0, NU_MAX]:
            pts.append((n, x))
    # nu = 0 exactly, small nu.
    for n in [0.0, 1e-6, 1e-3]:
        for x in logspace(X_MIN, X_MAX, 19):
            pts.append((n, x))
    # x >> nu up to X_MAX, and the series/saddle boundary x^2 ~ 12 nu at large nu.
    for n in [0.5, 5.0, 50.0, 200.0, 400.0]:
        for x in [800.0, 1000.0, 1250.0, 1499.0, X_MAX]:
            pts.append((n, x))
    for n in [600.0, 1000.0, 1500.0]:
        for f in [8.0, 11.0, 12.0, 13.0, 16.0, 25.0]:
            pts.append((n, math.sqrt(f * n)))
    rng = random.Random(20240611)
    # Hot path of the wedge kernel: nu in [0, 30], x in [1e-8, 80]; and nu, x <= 60.
    for _ in range(80):
        pts.append((rng.uniform(0, 30), 10 ** rng.uniform(-8, math.log10(80))))
    for _ in range(80):
        pts.append((rng.uniform(0, 60), rng.uniform(0, 60) + 1e-3))
    for _ in range(40):
        n = rng.uniform(0, 500)
        pts.append((n, n * rng.uniform(0.5, 1.2)))
    for _ in range(40):
        pts.append((rng.uniform(0, 500), rng.uniform(1e-3, 600)))
    # The extension to nu, x <= 1500.
    for _ in range(60):
        n = rng.uniform(500, NU_MAX)
        pts.append((n, n * rng.uniform(0.5, 1.2)))
    for _ in range(60):
        pts.append((rng.uniform(0, NU_MAX), 10 ** rng.uniform(-10, math.log10(X_MAX))))
    for _ in range(40):
        n = rng.uniform(500, NU_MAX)
        pts.append((n, n + rng.uniform(-6, 6) * n ** (1.0 / 3.0)))
    return dedupe([(n, x) for n, x in pts if x <= X_MAX])


def dense_points(count, seed):
    """Random points over the whole domain, a quarter in each of: (nu, x)
    uniform / log-uniform; x ~ nu (0.5 to 1.5); the turning band; nu, x <= 60."""
    rng = random.Random(seed)
    pts = []
    lx = (math.log10(X_MIN), math.log10(X_MAX))
    for i in range(count):
        kind = i % 4
        if kind == 0:
            pts.append((rng.uniform(0, NU_MAX), 10 ** rng.uniform(*lx)))
        elif kind == 1:
            n = rng.uniform(0, NU_MAX)
            pts.append((n, n * rng.uniform(0.5, 1.5) + 1e-3))
        elif kind == 2:
            n = rng.uniform(1, NU_MAX)
            pts.append((n, n + rng.uniform(-6, 6) * n ** (1.0 / 3.0)))
        else:
            pts.append((rng.uniform(0, 60), rng.uniform(1e-3, 60)))
    return dedupe([(n, min(x, X_MAX)) for n, x in pts])


def write(path, pts):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write(
            "# e^{pi nu/2} K_{i nu}(x) by python-flint (Arb); generated by "
            "scripts/gen_bessel_reference.py\n"
        )
        f.write("nu,x,ks,m\n")
        for n, x in pts:
            ks, m = reference(n, x)
            f.write(f"{n!r},{x!r},{ks},{m!r}\n")
    print(f"wrote {len(pts)} rows to {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--dense",
        type=int,
        metavar="N",
        help="instead of the committed table, write N random points (dense check)",
    )
    ap.add_argument("--seed", type=int, default=1, help="seed of the dense points")
    ap.add_argument("--out", help="output path (default: the committed table)")
    a = ap.parse_args()
    if a.dense:
        write(a.out or "bessel_dense.csv", dense_points(a.dense, a.seed))
    else:
        write(a.out or OUT, points())


if __name__ == "__main__":
    main()
