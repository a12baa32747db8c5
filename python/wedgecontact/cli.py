"""The ``wedgecontact`` console command.

wedgecontact table1 [--json] [--plot PNG]   Table 1 of the paper, computed, beside the paper's values
wedgecontact solve SCENE.json [--out RESULT.json] [--plot PNG]   solve a scene file
wedgecontact fit CURVE.csv --scene SCENE.json [--json] [--plot PNG]   identify the coating (A, beta)
wedgecontact kernel            a few values of K_{i nu}(x) and K_*(r, x, dz)
wedgecontact study --out DIR   speed/accuracy and stability study (charts, DIR/summary.md)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any, Dict, List, Optional, Sequence, Union

from . import __version__
from ._kernel import Wedge, bessel_k_imag


def _kernel(_args: argparse.Namespace) -> int:
    print("K_{i nu}(x), the Macdonald function of imaginary order")
    print(f"{'nu':>6} {'x':>6} {'K_{i nu}(x)':>24} {'e^{pi nu/2} K_{i nu}(x)':>26}")
    for nu, x in [(0.0, 1.0), (1.0, 1.0), (2.0, 1.5), (5.0, 2.0), (10.0, 10.0), (30.0, 5.0)]:
        k = bessel_k_imag(nu, x)
        ks = bessel_k_imag(nu, x, scaled=True)
        print(f"{nu:6g} {x:6g} {k:24.16e} {ks:26.16e}")
    print()
    print("K_*(r, x, dz), regular part of the wedge kernel, alpha = pi/2, nu = 0.3")
    print(f"{'r':>5} {'x':>5} {'dz':>5} {'A (sliding)':>14} {'B (clamped)':>14} {'C (free)':>14}")
    wedges: Dict[str, Union[Wedge, Exception]] = {}
    for face in ("sliding", "clamped", "free"):
        try:
            wedges[face] = Wedge(math.pi / 2, 0.3, face)
        except RuntimeError as exc:
            wedges[face] = exc
    for r, x, dz in [(1.0, 1.0, 0.0), (0.6, 1.4, 0.5), (0.5, 1.5, 2.0)]:
        cells: List[str] = []
        for face in ("sliding", "clamped", "free"):
            w = wedges[face]
            if isinstance(w, Wedge):
                cells.append(f"{w.k_star(r, x, dz):14.8f}")
            else:
                cells.append(f"{'n/a':>14}")
        print(f"{r:5g} {x:5g} {dz:5g} " + " ".join(cells))
    missing = [f for f, w in wedges.items() if not isinstance(w, Wedge)]
    if missing:
        print(f"(not available in this build: {', '.join(missing)}: {wedges[missing[0]]})")
    return 0


def _fmt(v: Optional[float]) -> str:
    if v is None or v == 0:
        return "-"  # outside the contact area
    return f"{v:.3g}"


def _clean(v: Any) -> Any:
    """JSON-safe copy: NaN and infinities become None."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    return v


def _table1(args: argparse.Namespace) -> int:
    from ._cli_solve import solve_options
    from ._solver import table1

    rows = table1(**solve_options(args))
    failed = [r for r in rows if r.get("error")]
    if getattr(args, "plot", None):
        from ._plot import plot_table1

        plot_table1(rows, args.plot)
        print(f"wrote {args.plot}", file=sys.stderr)
    if args.json:
        json.dump(_clean(rows), sys.stdout, indent=2, allow_nan=False)
        print()
        return 1 if failed else 0
    xs = rows[0]["x"] if rows else []
    print("Table 1 of Aleksandrov & Pozharskii (2008): q(x, 0) * 1e3 and P * 1e3")
    print("nu = 0.3, beta = 0.4, gamma = 0, B0 = 0.05, eps = 0.5, alpha = 90 deg, delta = 0.05,")
    grid = f"h = {args.h:g}" if args.h is not None else f"h chosen for tol = {args.tol:g}"
    print(f"A0 = 0.3, lambda = 1; '-' = outside the contact area; {grid}")
    print()
    print(
        f"{'':4} {'A':>4} {'':5} "
        + " ".join(f"{x:>9g}" for x in xs)
        + f" {'P':>9}   h       method"
    )
    worst = worst_main = 0.0
    for row in rows:
        paper = list(row["paper_q"]) + [row["paper_force"]]
        label = f"{row['problem']:4} {row['compliance']:4g}"
        print(f"{label} {'paper':5} " + " ".join(f"{_fmt(v):>9}" for v in paper))
        if row.get("error"):
            print(f"{'':9} {'ours':5} not computed: {row['error']}")
            continue
        ours = list(row["q"]) + [row["force"]]
        print(
            f"{'':9} {'ours':5} "
            + " ".join(f"{_fmt(v):>9}" for v in ours)
            + f"   {row['h']:<7g} {row['method']}"
        )
        diffs = []
        for k, (o, p) in enumerate(zip(ours, paper)):
            if p is None or p == 0:
                diffs.append("")
            elif o == 0:
                diffs.append("(out)")  # the paper has contact here, we do not
            else:
                d = o / p - 1.0
                if row["compliance"] > 0:
                    worst = max(worst, abs(d))
                    if k == len(ours) - 1 or p > 0.1:
                        worst_main = max(worst_main, abs(d))
                diffs.append(f"{100 * d:+.1f}%")
        print(f"{'':9} {'diff':5} " + " ".join(f"{d:>9}" for d in diffs))
    print()
    print("largest relative difference on the coated rows (A > 0):")
    print(f"  P and every q(x, 0) * 1e3 > 0.1: {100 * worst_main:.1f} %")
    print(f"  all values, including the tiny ones at x = +-0.375: {100 * worst:.1f} %")
    if failed:
        print(f"{len(failed)} row(s) not computed", file=sys.stderr)
        return 1
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="wedgecontact",
        description="Contact of a rigid elliptic punch with a coated elastic wedge.",
    )
    parser.add_argument("--version", action="version", version=f"wedgecontact {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("table1", help="compute Table 1 of the paper and compare")
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--plot", metavar="PNG", help="also draw ours vs the paper (needs matplotlib)")
    from ._cli_solve import add_solve_options

    add_solve_options(p)
    p.set_defaults(func=_table1)
    p = sub.add_parser("kernel", help="print a few K_{i nu} and K_* values")
    p.set_defaults(func=_kernel)
    p = sub.add_parser(
        "study", help="speed/accuracy and stability study: charts and DIR/summary.md"
    )
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quick", action="store_true", help="reduced study (CI, under 2 minutes)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(
        func=lambda a: __import__("wedgecontact.study", fromlist=["main"]).main(
            ["--out", a.out] + ["--quick"] * a.quick + ["--no-progress"] * a.no_progress,
            prog="wedgecontact study",
        )
    )
    from ._cli_solve import add_solve_parser

    add_solve_parser(sub)
    from ._cli_fit import add_fit_parser

    add_fit_parser(sub)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except (ValueError, RuntimeError) as exc:
        print(f"wedgecontact: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
