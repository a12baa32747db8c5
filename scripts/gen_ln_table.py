#!/usr/bin/env python3
"""Print the table of `Dd::ln` (crates/kernel/src/bessel/dd.rs): for j = 0..127,
`r_j = f64(1 / c_j)` with `c_j = 1 + (j + 1/2) / 128` (the middle of the j-th
slice of [1, 2)), except `c_0 = 1` and `c_127 = 2` (so that `ln` keeps its
relative accuracy next to 1, on both sides), and `-ln(r_j)` of that double
exactly, as a double-double (mpmath, 300 bits).

    python3 scripts/gen_ln_table.py > /tmp/table.rs
"""

from __future__ import annotations

import mpmath

mpmath.mp.prec = 300


def main() -> None:
    print("const LN_TABLE: [(f64, f64, f64); 128] = [")
    for j in range(128):
        c = 1 + (mpmath.mpf(j) + mpmath.mpf(1) / 2) / 128
        if j in (0, 127):
            c = mpmath.mpf(1 + j // 127)
        r = float(1 / c)
        t = -mpmath.log(mpmath.mpf(r))
        hi = float(t)
        lo = float(t - mpmath.mpf(hi))
        print(f"    ({r!r}, {hi!r}, {lo!r}),")
    print("];")


if __name__ == "__main__":
    main()
