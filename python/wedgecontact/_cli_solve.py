"""``wedgecontact solve scene.json``: solve a scene file (dimensionless or SI units)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from . import _core
from ._errors import ConvergenceError

__all__ = ["add_solve_parser", "add_solve_options", "load_scene"]

# Keys that only a scene in physical units has (Rust's serde keys): they select PhysicalScene.
_PHYSICAL_KEYS = sorted(set(_core.PhysicalScene.fields) - set(_core.Scene.fields))
_KEYS_TEXT = ", ".join(_PHYSICAL_KEYS)
# Options that replace a scene file's key of the same name (both scene forms have them).
_OVERRIDES = ("--friction", "--motion")


class SceneFileError(ValueError):
    """The scene file cannot be read or is invalid (exit code 2)."""


def load_scene(path: str, overrides: dict | None = None) -> Any:
    """A :class:`Scene` or :class:`PhysicalScene` from a JSON file: physical
    when it has any key that only ``PhysicalScene`` has (G, R1, R2, a, A, b, c, P, H).
    ``overrides`` (keys of the serde form, e.g. ``friction``) replace the file's values."""
    from ._physical import PhysicalScene
    from ._solver import Scene

    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as exc:
        raise SceneFileError(f"cannot read {path}: {exc.strerror or exc}") from None
    try:
        d = json.loads(text)
    except json.JSONDecodeError as exc:
        raise SceneFileError(f"{path}: not JSON: {exc}") from None
    if not isinstance(d, dict):
        raise SceneFileError(f"{path}: expected a JSON object of scene parameters")
    if overrides:
        d.update(overrides)
        text = json.dumps(d)
    try:
        if set(_PHYSICAL_KEYS) & set(d):
            return PhysicalScene.from_dict(d)
        return Scene.from_json(text)
    except (ValueError, TypeError) as exc:
        raise SceneFileError(f"{path}: {exc}") from None


def _g(v: float) -> str:
    return "nan" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.6g}"


def _solve(args: argparse.Namespace) -> int:
    from ._solver import solve

    try:
        overrides = {
            flag[2:]: v for flag in _OVERRIDES if (v := getattr(args, flag[2:])) is not None
        }
        scene = load_scene(args.scene, overrides)
    except SceneFileError as exc:
        print(f"wedgecontact: error: {exc}", file=sys.stderr)
        return 2
    try:
        sol: Any = solve(scene, **solve_options(args))
    except ConvergenceError as exc:
        print(f"wedgecontact: error: {exc}", file=sys.stderr)
        return 1
    except (ValueError, TypeError) as exc:
        print(f"wedgecontact: error: {exc}", file=sys.stderr)
        return 2
    physical = scene.units == "SI"
    d = sol.dimensionless if physical else sol
    print(f"scene          {args.scene} ({'SI units' if physical else 'dimensionless'})")
    if physical:
        print(f"force          P = {_g(sol.force)} N")
        print(f"centre         H = {_g(sol.center)} m from the edge")
        print(
            f"contact size   {_g(sol.contact_size[0])} m x {_g(sol.contact_size[1])} m"
            " (semi-axes along x, y)"
        )
        print(f"indentation    delta = {_g(sol.delta)} m, gamma = {_g(sol.gamma)} rad")
        print(f"max pressure   {_g(float(sol.pressure.max()))} Pa")
        print(
            "dimensionless  "
            f"P = {_g(d.force)}, H/b = {_g(d.center)}, delta = {_g(d.delta)}, "
            f"contact size = {_g(d.contact_size[0])} x {_g(d.contact_size[1])}"
        )
    else:
        print(f"force          P = {_g(d.force)}")
        print(f"centre         H/b = {_g(d.center)}")
        print(
            f"contact size   {_g(d.contact_size[0])} x {_g(d.contact_size[1])} (semi-axes along x, y)"
        )
        print(f"indentation    delta = {_g(d.delta)}, gamma = {_g(d.gamma)}")
    if d.tangential_force > 0:
        unit = " N" if physical else ""
        print(
            f"friction       mu = {_g(scene.friction)} ({scene.motion}), "
            f"tangential force = {_g(sol.tangential_force)}{unit}"
        )
    print(f"method         {d.method}, {d.iterations} iterations, h = {d.h:g}")
    force_control = scene.force_control
    print(
        f"error estimate {_g(d.error_estimate)} (relative, of {'delta' if force_control else 'P'})"
    )
    x_lo, x_hi, y_lo, y_hi = d.rectangle
    print(f"rectangle      x in [{x_lo:g}, {x_hi:g}], y in [{y_lo:g}, {y_hi:g}] (dimensionless)")
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            json.dump(sol.to_dict(), f, allow_nan=False)
            f.write("\n")
        print(f"wrote {args.out}")
    if args.plot:
        sol.plot(args.plot)
        print(f"wrote {args.plot}")
    return 0


def add_solve_options(
    p: argparse.ArgumentParser,
    d: Any = None,
    tol_help: str = "target relative error of P",
) -> None:
    """``--tol``, ``--h``, ``--method``, ``--domain``: choices and defaults from
    Rust (those of ``d``, a ``SolveOptions``; default ``_core.SolveOptions()``)."""
    if d is None:
        d = _core.SolveOptions()
    p.add_argument("--tol", type=float, default=d.tol, help=f"{tol_help} (default {d.tol:g})")
    p.add_argument("--h", type=float, default=d.h, help="fixed node spacing instead of --tol")
    p.add_argument("--method", default=d.method, choices=_core.Method.names)
    p.add_argument(
        "--domain",
        default=d.domain,
        choices=_core.Domain.names,
        help="rectangle: chosen from the scene (auto) or the paper's S (fixed)",
    )


def solve_options(args: argparse.Namespace) -> dict:
    """The solve options a parser of :func:`add_solve_options` read."""
    return {k: getattr(args, k) for k in ("tol", "h", "method", "domain")}


def add_solve_parser(sub: Any) -> None:
    """Register ``solve`` on the CLI's subparsers."""
    p = sub.add_parser(
        "solve",
        help=f"solve a scene JSON file (dimensionless, or SI units with keys {_KEYS_TEXT})",
        description="Solve the scene in a JSON file and print force, centre, contact size, "
        f"method and error estimate. A scene with any of the keys {_KEYS_TEXT} "
        "is in SI units (wedgecontact.PhysicalScene), otherwise dimensionless (wedgecontact.Scene). "
        "Exit code 2 for an invalid scene (also: a contact reaching the rectangle with "
        "--domain fixed), 1 if the solver does not converge.",
    )
    p.add_argument("scene", help="scene JSON file")
    p.add_argument(
        "--out", metavar="RESULT.json", help="write the full result (pressure grid included)"
    )
    p.add_argument("--plot", metavar="PNG", help="draw the pressure (needs matplotlib)")
    p.add_argument(
        _OVERRIDES[0],
        type=float,
        metavar="MU",
        help="Coulomb friction coefficient of the sliding punch (overrides the scene file)",
    )
    p.add_argument(
        _OVERRIDES[1],
        metavar="DIR",
        help="direction of sliding, away from the edge or toward it (overrides the scene file)",
    )
    add_solve_options(p)
    p.set_defaults(func=_solve)
