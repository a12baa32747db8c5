#!/usr/bin/env python3
"""Print the tables of `Dd::ln` and `sincos_dd` (crates/kernel/src/bessel/dd.rs),
from mpmath at 300 bits; each double-double is `(hi, lo)` with `hi = f64(v)`,
`lo = f64(v - hi)`.

* `LN_TABLE`, j = 0..127: `r_j = f64(1 / c_j)` with `c_j = 1 + (j + 1/2) / 128`
  (the middle of the j-th slice of [1, 2)), except `c_0 = 1` and `c_127 = 2`
  (so that `ln` keeps its relative accuracy next to 1, on both sides), and
  `-ln(r_j)` of that double exactly.
* `SINCOS_TABLE`, j = 0..101: `sin(j/64)` and `cos(j/64)` (`j/64` covers
  [0, pi/2] to within 1/128).

    python3 scripts/gen_dd_tables.py > /tmp/tables.rs
"""

from __future__ import annotations

import mpmath

mpmath.mp.prec = 300


def dd(v: mpmath.mpf) -> tuple[float, float]:
    hi = float(v)
    return hi, float(v - mpmath.mpf(hi))


def main() -> None:
    print("const LN_TABLE: [(f64, f64, f64); 128] = [")
    for j in range(128):
        c = 1 + (mpmath.mpf(j) + mpmath.mpf(1) / 2) / 128
        if j in (0, 127):
            c = mpmath.mpf(1 + j // 127)
        r = float(1 / c)
        hi, lo = dd(-mpmath.log(mpmath.mpf(r)))
        print(f"    ({r!r}, {hi!r}, {lo!r}),")
    print("];")
    print("const SINCOS_TABLE: [(f64, f64, f64, f64); 102] = [")
    for j in range(102):
        a = mpmath.mpf(j) / 64
        s, c = dd(mpmath.sin(a)), dd(mpmath.cos(a))
        print(f"    ({s[0]!r}, {s[1]!r}, {c[0]!r}, {c[1]!r}),")
    print("];")


if __name__ == "__main__":
    main()
