"""``wedgecontact fit curve.csv --scene scene.json``: identify the coating from a curve."""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from typing import Any

from . import _core
from ._cli_solve import _KEYS_TEXT, SceneFileError, add_solve_options, load_scene, solve_options
from ._errors import ConvergenceError

__all__ = ["add_fit_parser", "read_curve"]


def read_curve(path: str) -> tuple[list[float], list[float]]:
    """``(deltas, forces)`` from a CSV file with the columns ``delta,force`` (a
    header row naming them; other named columns are ignored). Every data row
    must have one finite number per column of the header: a row with a missing
    or an extra column is an error naming its line (blank lines are skipped)."""
    try:
        with open(path, encoding="utf-8", newline="") as f:
            reader = csv.reader(f)
            # (line number of the row's start, row): the reader counts lines itself,
            # so blank lines and quoted line breaks keep the numbers right.
            rows = []
            start = 1
            for r in reader:
                if r and any(c.strip() for c in r):
                    rows.append((start, r))
                start = reader.line_num + 1
    except OSError as exc:
        raise SceneFileError(f"cannot read {path}: {exc.strerror or exc}") from None
    except (csv.Error, UnicodeDecodeError) as exc:
        raise SceneFileError(f"{path}: not a CSV file: {exc}") from None
    header = [c.strip().lower() for c in rows[0][1]] if rows else []
    if "delta" not in header or "force" not in header:
        raise SceneFileError(f"{path}: expected a header row with the columns delta,force")
    i, j = header.index("delta"), header.index("force")
    columns = ",".join(header)
    deltas, forces = [], []
    for n, r in rows[1:]:
        if len(r) != len(header):
            raise SceneFileError(
                f"{path}, line {n}: expected {len(header)} columns ({columns}), got {len(r)}"
            )
        try:
            d, p = float(r[i]), float(r[j])
        except ValueError:
            raise SceneFileError(f"{path}, line {n}: expected two numbers delta,force") from None
        if not (math.isfinite(d) and math.isfinite(p)):
            raise SceneFileError(f"{path}, line {n}: delta and force must be finite numbers")
        deltas.append(d)
        forces.append(p)
    return deltas, forces


def _fit(args: argparse.Namespace) -> int:
    from ._fit import fit_coating
    from ._physical import PhysicalScene

    try:
        scene = load_scene(args.scene)
        deltas, forces = read_curve(args.curve)
    except SceneFileError as exc:
        print(f"wedgecontact: error: {exc}", file=sys.stderr)
        return 2
    # Rust's default parameters, less beta with --fix-beta.
    which: Any = _core.FIT_OPTIONS["params"][:1] if args.fix_beta else None
    try:
        res = fit_coating(scene, deltas, forces, fit=which, **solve_options(args))
    except ConvergenceError as exc:
        print(f"wedgecontact: error: {exc}", file=sys.stderr)
        return 1
    except (ValueError, TypeError) as exc:
        print(f"wedgecontact: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        json.dump(res.to_dict(), sys.stdout, indent=2, allow_nan=False)
        print()
    else:
        si = isinstance(scene, PhysicalScene)
        unit = " m/Pa^beta" if si else ""
        print(
            f"curve          {args.curve}: {len(deltas)} points ({'SI units' if si else 'dimensionless'})"
        )
        print(f"compliance     A = {res.compliance:.6g} +- {res.stderr[0]:.2g}{unit}")
        fixed = " (fixed)" if args.fix_beta else ""
        print(f"exponent       beta = {res.beta:.6g} +- {res.stderr[1]:.2g}{fixed}")
        c = res.covariance
        rho = (
            c[0, 1] / math.sqrt(c[0, 0] * c[1, 1]) if c[0, 0] > 0 and c[1, 1] > 0 else float("nan")
        )
        print(f"correlation    {rho:.4f}")
        print(f"scatter        {100 * res.residual_std:.3g} % (relative residuals)")
        print(
            f"grid           h = {res.h:g}, error estimate {res.error_estimate:.2g}, "
            f"{res.iterations} iterations"
        )
        print(f"{'delta':>14} {'force':>14} {'fitted':>14} {'residual':>9}")
        for d, p, q, r in zip(res.deltas, res.forces, res.forces_fitted, res.residuals):
            print(f"{d:14.6g} {p:14.6g} {q:14.6g} {100 * r:8.3f}%")
    if args.plot:
        import matplotlib.pyplot as plt

        plt.close(res.plot(args.plot))
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0


def add_fit_parser(sub: Any) -> None:
    """Register ``fit`` on the CLI's subparsers."""
    p = sub.add_parser(
        "fit",
        help="identify the coating (A, beta) from a measured curve (CSV delta,force)",
        description="Fit the coating law u = A q^beta to a measured force-indentation curve. "
        "The scene file gives the geometry and the starting values of A and beta "
        f"(SI units when it has any of the keys {_KEYS_TEXT}: then delta in m, "
        "force in N). Exit code 2 for invalid input or data that do not determine the "
        "coating, 1 if the fit does not converge.",
    )
    p.add_argument("curve", help="CSV file with the columns delta,force")
    p.add_argument("--scene", required=True, help="scene JSON file (geometry and starting values)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="PNG", help="draw data against fit (needs matplotlib)")
    p.add_argument("--fix-beta", action="store_true", help="keep the scene's beta, fit A only")
    add_solve_options(p, _core.FIT_OPTIONS["solve"], "relative accuracy of the model forces")
    p.set_defaults(func=_fit)
