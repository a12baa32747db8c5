"""The study's stability map at thin apertures: which method converges.

For Problem B (clamped) at ``alpha = 0.1, 0.2`` and Problem C (free) at
``alpha = 0.2, 0.3``, over a small compliance x delta grid, every method
(picard, newton, auto) is run by the study's :func:`~wedgecontact.study.classify`
through :func:`~wedgecontact.study.stability_sweep`, and each converged
solution is re-checked by the study's independent numpy operator
(:func:`~wedgecontact.study.independent_residual`).

The grid is finer where the wedge is thinner: the clamped layer under the
punch is ``alpha * lam`` thick and the kernel ``1/R + K_*`` concentrates
within that distance, so B at ``alpha = 0.1`` is solved at ``h = 1/16`` (at
``1/8`` no method converges there).

    python scripts/study_thin.py [--out docs/study] [--quick]

writes ``stability_thin.md`` (and ``stability_thin.json``).
"""

from __future__ import annotations

import json
import math
import os
import time
from typing import Any, Callable, Dict, Optional, Sequence, Tuple

from .._solver import Scene
from .checks import stability_sweep

__all__ = ["THIN_CASES", "stability_thin", "render_markdown", "main"]

#: (face, alpha, h) of the thin-aperture stability map.
THIN_CASES: Tuple[Tuple[str, float, float], ...] = (
    ("clamped", 0.1, 1 / 16),
    ("clamped", 0.2, 1 / 8),
    ("free", 0.2, 1 / 8),
    ("free", 0.3, 1 / 8),
)
COMPLIANCES = (0.0, 0.1, 1.0)
DELTAS = (0.01, 0.05)
METHODS = ("picard", "newton", "auto")

# A converged solution counts as verified when the numpy re-check holds it to
# the same bounds as the study's stability map.
RESIDUAL_MAX = 1e-8
FORCE_MISMATCH_MAX = 1e-9


def _verified(rec: Dict[str, Any]) -> Optional[bool]:
    chk = rec.get("check")
    if rec.get("status") != "converged" or not chk:
        return None
    return bool(
        chk["residual"] <= RESIDUAL_MAX
        and chk["min_q"] >= 0
        and chk["force_mismatch"] <= FORCE_MISMATCH_MAX
    )


def stability_thin(
    cases: Sequence[Tuple[str, float, float]] = THIN_CASES,
    compliances: Sequence[float] = COMPLIANCES,
    deltas: Sequence[float] = DELTAS,
    methods: Sequence[str] = METHODS,
    tick: Callable[[], None] = lambda: None,
) -> Dict[str, Any]:
    """Run the stability sweep at each thin ``(face, alpha, h)``; plain data
    (JSON-safe) with one entry per case: its cells as returned by
    ``stability_sweep`` plus a ``verified`` flag per converged method."""
    out: Dict[str, Any] = {
        "compliances": list(compliances),
        "deltas": list(deltas),
        "methods": list(methods),
        "residual_max": RESIDUAL_MAX,
        "cases": [],
    }
    for face, alpha, h in cases:
        t0 = time.perf_counter()
        base = Scene(face=face, alpha=alpha)
        cells = stability_sweep(face, compliances, deltas, h, methods, tick=tick, base=base)
        for c in cells:
            for m in methods:
                c[m]["verified"] = _verified(c[m])
        out["cases"].append(
            {
                "face": face,
                "alpha": alpha,
                "h": h,
                "seconds": time.perf_counter() - t0,
                "cells": cells,
            }
        )
    return out


def _cell_text(rec: Dict[str, Any]) -> str:
    s = rec["status"]
    if s == "converged":
        chk = rec.get("check") or {}
        res = chk.get("residual", math.nan)
        mark = "" if rec.get("verified") else " **unverified**"
        return f"ok {rec.get('iterations', '?')} it, res {res:.1e}{mark}"
    if s == "invalid":
        return "n/a"
    return s


def render_markdown(res: Dict[str, Any]) -> str:
    """The markdown page of :func:`stability_thin`'s result."""
    lines = [
        "# Stability at thin apertures",
        "",
        "Written by `scripts/study_thin.py` (`wedgecontact.study.thin_sections`); every number",
        "below is from that run. Each cell: the method's outcome at that",
        "(compliance A, delta) on the Table 1 scene (nu 0.3, beta 0.4, lam 1, eps 0.5,",
        "a0 0.3, b0 0.05) with the given face and aperture, at fixed h; for a converged",
        "solve, its iterations and the complementarity residual",
        "`max |min(w, c_pp q)| / max |g|` of the study's independent numpy operator",
        f"(verified when <= {res['residual_max']:g}, q >= 0 and the force matches).",
        "`n/a`: picard is not defined at A = 0 (ValueError).",
        "",
    ]
    methods = res["methods"]
    total = {m: [0, 0] for m in methods}
    for case in res["cases"]:
        lines += [
            f"## {case['face']}, alpha = {case['alpha']:g}, h = 1/{round(1 / case['h'])}",
            "",
            f"({case['seconds']:.0f} s for the {len(case['cells'])} cells x "
            f"{len(methods)} methods)",
            "",
            "| A | delta | P (auto) | rho (picard) | " + " | ".join(methods) + " |",
            "|---|---|---|---|" + "---|" * len(methods),
        ]
        for c in case["cells"]:
            auto = c.get("auto", {})
            p = auto.get("force")
            rho = c.get("rho")
            row = [
                f"{c['compliance']:g}",
                f"{c['delta']:g}",
                f"{p:.4g}" if p is not None else "-",
                f"{rho:.2g}" if rho is not None and math.isfinite(rho) else "-",
            ]
            for m in methods:
                row.append(_cell_text(c[m]))
                if c[m]["status"] != "invalid":
                    total[m][1] += 1
                    total[m][0] += bool(c[m].get("verified"))
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    lines += ["## Summary", ""]
    for m in methods:
        ok, n = total[m]
        lines.append(f"- {m}: {ok} of {n} applicable cells converged and verified")
    if "picard" in methods:
        conv = [c for c in _all_cells(res) if c["picard"]["status"] == "converged"]
        fail = [c for c in _all_cells(res) if c["picard"]["status"] not in ("converged", "invalid")]
        rho = [c.get("rho", math.nan) for c in conv], [c.get("rho", math.nan) for c in fail]
        lines.append(
            f"- picard's local contraction factor rho at the solution: {len(conv)} converged "
            f"cells, rho <= {max(rho[0], default=math.nan):.2g}; {len(fail)} failed cells, "
            f"rho >= {min(rho[1], default=math.nan):.2g} (spec section 5: rho > 1 repels)"
        )
    wrong = [
        (case["face"], case["alpha"], c["compliance"], c["delta"], m)
        for case in res["cases"]
        for c in case["cells"]
        for m in methods
        if (c[m]["status"] == "converged" and not c[m].get("verified")) or c[m]["status"] == "error"
    ]
    lines.append(
        "- converged but failing the independent check, or an unexpected error: "
        + (", ".join(f"{f} {a:g} A={A:g} delta={d:g} {m}" for f, a, A, d, m in wrong) or "none")
    )
    lines.append("")
    return "\n".join(lines)


def _all_cells(res: Dict[str, Any]) -> list:
    return [c for case in res["cases"] for c in case["cells"]]


def _jsonable(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def main(out: str = "docs/study", quick: bool = False) -> Dict[str, Any]:
    """Run the study (``quick``: one case, two cells) and write
    ``OUT/stability_thin.md`` and ``OUT/stability_thin.json``."""
    if quick:
        res = stability_thin(cases=THIN_CASES[2:3], compliances=(0.1,), deltas=DELTAS)
    else:
        res = stability_thin()
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "stability_thin.md"), "w", encoding="utf-8") as f:
        f.write(render_markdown(res))
    with open(os.path.join(out, "stability_thin.json"), "w", encoding="utf-8") as f:
        json.dump(_jsonable(res), f, indent=1, allow_nan=False)
        f.write("\n")
    return res
