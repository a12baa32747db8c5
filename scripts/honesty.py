#!/usr/bin/env python3
"""Honesty of the error estimate: does ``solve(scene, tol)`` keep its promise?

    python3 scripts/honesty.py refs [--only NAME ...]   # references (slow: grids to h = 1/256)
    python3 scripts/honesty.py run  [--only NAME ...]   # the study: docs/study/honesty.{md,json}
    python3 scripts/honesty.py budget                   # Table 1 time: kernel tol from tol vs 1e-10

For each scene of ``SCENES`` (every face; bare, thin coating ``A <= 0.1``, stiff
coating ``A <= 3e-4`` and coated; ``lam`` close to ``eps``; apertures other than 90 degrees) and each
``tol`` in 1e-3, 3e-4, 1e-4, ``run`` calls ``wc.solve(scene, tol=tol)`` and
reports ``actual / tol`` and ``estimate / actual``, ``actual`` being the
relative error of the returned ``P`` against the scene's reference. The goal:
``actual <= tol`` in every case and ``estimate >= actual / 2``. A
``ToleranceError`` (tol out of reach) is reported with its ``best`` solution.

References, independent of the estimator under test:

* closed forms where there is one (``EXACT``: Hertz, Boussinesq, Love; under
  force control the value compared is ``delta``), with uncertainty 0 or, for a
  coating too stiff to matter, the bound ``1.5 A q_max^beta / delta`` of its
  effect on ``P``;
* otherwise (``refs``) a fixed-``h`` solve at ``h = 1/FINEST`` (``kernel_tol =
  1e-10``; ``--finest``, default 128, 256 where affordable) giving the values on
  ``4h, 2h, h``. No order is assumed: with same-sign differences shrinking at
  least twofold (any order >= 1) the limit lies between the finest value and
  the finest value plus its last difference, so the reference is the midpoint
  and its uncertainty half that difference; otherwise the value of the finest
  grid with the larger difference as uncertainty.

A row is conclusive only where the reference's finest grid is finer than the
grid the solve stopped on and its uncertainty is below ``actual / 2`` or
``tol / 10``; others are marked. Grid references are cached in
``docs/study/honesty_refs.json`` (committed: tests and CI read them).
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys
import time
from typing import Any, Dict, List, Tuple

import wedgecontact as wc

ROOT = pathlib.Path(__file__).resolve().parents[1]
REFS = ROOT / "docs" / "study" / "honesty_refs.json"
OUT_JSON = ROOT / "docs" / "study" / "honesty.json"
OUT_MD = ROOT / "docs" / "study" / "honesty.md"
TOLS = (1e-3, 3e-4, 1e-4)
FLAT_TOLS = (1e-2, 3e-3, 1e-3)
PI = math.pi
INF = math.inf

# name -> Scene keyword arguments (Table 1 defaults otherwise).
SCENES: Dict[str, Dict[str, Any]] = {
    "A bare": dict(face="sliding", compliance=0.0),
    "A thin 0.05": dict(face="sliding", compliance=0.05),
    "A coated 0.3": dict(face="sliding", compliance=0.3),
    "B bare": dict(face="clamped", compliance=0.0),
    "B thin 0.05": dict(face="clamped", compliance=0.05),
    "B coated 0.5": dict(face="clamped", compliance=0.5),
    "C bare": dict(face="free", compliance=0.0),
    "C thin 0.1": dict(face="free", compliance=0.1),
    "C coated 0.3": dict(face="free", compliance=0.3),
    # stiff coatings: P within O(A) of the bare P, bare-like edges at these h
    "A stiff 1e-5": dict(face="sliding", compliance=1e-5),
    "B stiff 3e-4": dict(face="clamped", compliance=3e-4),
    "C bare 120deg lam 0.75": dict(
        face="free", compliance=0.0, alpha=2 * PI / 3, lam=0.75, delta=0.03
    ),
    "A coated 60deg lam 0.55": dict(face="sliding", compliance=0.3, alpha=PI / 3, lam=0.55),
    "B bare 120deg lam 0.6": dict(
        face="clamped", compliance=0.0, alpha=2 * PI / 3, lam=0.6, delta=0.03
    ),
    "C thin 135deg lam 0.6": dict(face="free", compliance=0.05, alpha=3 * PI / 4, lam=0.6),
    "A bare 60deg lam 0.55": dict(
        face="sliding", compliance=0.0, alpha=PI / 3, lam=0.55, delta=0.03
    ),
    # half-space paraboloids against Hertz: a resolved and a small contact, coatings
    # too stiff to matter, and force control (the value compared is then delta)
    "half-space Hertz 0.08": dict(lam=INF, compliance=0.0, a0=0.3, b0=0.3, delta=0.08),
    "half-space Hertz small 0.02": dict(lam=INF, compliance=0.0, a0=0.3, b0=0.3, delta=0.02),
    "half-space stiff 1e-300": dict(lam=INF, compliance=1e-300, a0=0.3, b0=0.3, delta=0.08),
    "half-space stiff 1e-9": dict(lam=INF, compliance=1e-9, a0=0.3, b0=0.3, delta=0.08),
    # the coating from too stiff to matter to smooth (refs on finer half-space grids)
    **{
        f"half-space A {a:g}": dict(lam=INF, compliance=a, a0=0.3, b0=0.3, delta=0.08)
        for a in (1e-6, 1e-3, 1e-2, 0.1, 1.0)
    },
    "half-space Hertz force 0.01": dict(lam=INF, compliance=0.0, a0=0.3, b0=0.3, force=0.01),
    "half-space flat circle 0.3 force": dict(
        lam=INF, compliance=0.0, force=0.01, punch={"flat_circle": {"radius": 0.3}}
    ),
    # punch shapes (``punch`` in Punch.from_dict form); flat ones are rim-corrected
    # and first order, so they get the looser FLAT_TOLS
    "half-space flat circle 0.3": dict(
        lam=INF, compliance=0.0, delta=0.05, punch={"flat_circle": {"radius": 0.3}}
    ),
    "half-space cone 0.2": dict(lam=INF, compliance=0.0, delta=0.1, punch={"cone": {"slope": 0.2}}),
    "B bare flat circle 0.2 at x0 -0.2": dict(
        face="clamped", compliance=0.0, punch={"flat_circle": {"radius": 0.2, "x0": -0.2}}
    ),
}


def _hertz_p(delta: float, a0: float = 0.3) -> float:
    """Hertz on the half-space, E* = 1/pi, R = 1/(2 a0): P = 4/(3 pi) sqrt(R) delta^1.5."""
    return 4 / (3 * PI) * math.sqrt(1 / (2 * a0)) * delta**1.5


def _hertz_delta(force: float, a0: float = 0.3) -> float:
    return (3 * PI * force / (4 * math.sqrt(1 / (2 * a0)))) ** (2 / 3)


def _stiff_unc(compliance: float, beta: float, delta: float) -> float:
    """Bound of a stiff coating's effect on Hertz's P: the coating adds at most
    A q_max^beta to the displacement, q_max = (2/pi) sqrt(delta) / R (Hertz)."""
    q_max = 2 / PI * math.sqrt(0.6 * delta)
    return 1.5 * compliance * q_max**beta / delta


# Closed-form references on the half-space (E* = 1/pi): (label, value, uncertainty,
# quantity compared: "P" under displacement control, "delta" under force control).
EXACT: Dict[str, Any] = {
    "half-space Hertz 0.08": ("Hertz 4/(3 pi) sqrt(R) delta^1.5", _hertz_p(0.08), 0.0, "P"),
    "half-space Hertz small 0.02": ("Hertz", _hertz_p(0.02), 0.0, "P"),
    "half-space stiff 1e-300": ("Hertz", _hertz_p(0.08), _stiff_unc(1e-300, 0.4, 0.08), "P"),
    "half-space stiff 1e-9": ("Hertz", _hertz_p(0.08), _stiff_unc(1e-9, 0.4, 0.08), "P"),
    "half-space Hertz force 0.01": (
        "Hertz delta = (3 pi P / (4 sqrt R))^(2/3)",
        _hertz_delta(0.01),
        0.0,
        "delta",
    ),
    "half-space flat circle 0.3 force": (
        "Boussinesq delta = pi P / (2 a)",
        PI * 0.01 / 0.6,
        0.0,
        "delta",
    ),
    "half-space flat circle 0.3": ("Boussinesq 2 a delta / pi", 2 * 0.3 * 0.05 / PI, 0.0, "P"),
    "half-space cone 0.2": ("Love 2 delta^2 / (pi^2 k)", 2 * 0.1**2 / (PI**2 * 0.2), 0.0, "P"),
}


def is_flat(name: str) -> bool:
    punch = SCENES[name].get("punch", {})
    return any(k.startswith("flat_") for k in punch)


def tols_of(name: str) -> Tuple[float, ...]:
    return FLAT_TOLS if is_flat(name) else TOLS


def scene_of(name: str) -> wc.Scene:
    kw = dict(SCENES[name])
    if "punch" in kw:
        kw["punch"] = wc.Punch.from_dict(kw["punch"])
    return wc.Scene(**kw)


def _load_refs() -> Dict[str, Any]:
    refs: Dict[str, Any] = dict(json.loads(REFS.read_text())) if REFS.exists() else {}
    for name in EXACT:  # closed forms are not cached: always the formula
        refs[name] = reference(name, 0)
    for r in refs.values():  # grid references: always the rule of from_levels
        if "levels" in r:
            r["force"], r["uncertainty"] = from_levels(r["levels"])
            r.pop("order", None)
    return refs


def from_levels(levels: List[List[float]]) -> Tuple[float, float]:
    """Reference value and relative uncertainty from a grid sequence, no order
    assumed: with same-sign differences shrinking at least twofold (order >= 1),
    the limit lies within the last difference beyond the finest value."""
    v = [lv[1] for lv in levels]
    d1, d2 = v[-2] - v[-3], v[-1] - v[-2]
    if d1 * d2 > 0 and abs(d2) <= abs(d1) / 2:
        ref, unc = v[-1] + d2 / 2, abs(d2) / 2
    else:
        ref, unc = v[-1], max(abs(d1), abs(d2))
    return ref, unc / abs(ref)


def reference(name: str, finest: int) -> Dict[str, Any]:
    """Values on h = 4/finest, 2/finest, 1/finest and the reference with its
    uncertainty (``from_levels``), or the closed form where there is one."""
    if name in EXACT:
        label, value, unc, quantity = EXACT[name]
        return {
            "scene": SCENES[name],
            "closed_form": label,
            "force": value,
            "uncertainty": unc,
            "quantity": quantity,
        }
    scene = scene_of(name)
    t0 = time.perf_counter()
    sol = wc.solve(scene, h=1 / finest, kernel_tol=1e-10)
    levels = [list(lv) for lv in sol.levels]
    force, unc = from_levels(levels)
    return {
        "scene": SCENES[name],
        "levels": levels,
        "force": force,
        "uncertainty": unc,
        "quantity": "P",
        "seconds": time.perf_counter() - t0,
    }


def cmd_refs(only: List[str], finest: int, tols: List[float]) -> None:
    refs = _load_refs()
    for name in only or list(SCENES):
        print(f"reference {name} ...", flush=True)
        refs[name] = reference(name, finest)
        r = refs[name]
        print(
            f"  P = {r['force']:.10g} (+- {r['uncertainty']:.1e} rel), {r.get('seconds', 0.0):.0f} s",
            flush=True,
        )
        REFS.write_text(json.dumps(refs, indent=1, sort_keys=True) + "\n")


def case(name: str, tol: float, ref: Dict[str, Any]) -> Dict[str, Any]:
    scene = scene_of(name)
    t0 = time.perf_counter()
    row: Dict[str, Any] = {"scene": name, "tol": tol}
    try:
        sol = wc.solve(scene, tol=tol)
        row["outcome"] = "solved"
    except wc.ToleranceError as e:
        sol = e.best
        row["outcome"] = "ToleranceError"
    row["seconds"] = time.perf_counter() - t0
    value = sol.delta if ref.get("quantity") == "delta" else sol.force
    actual = abs(value / ref["force"] - 1.0)
    ref_h = ref["levels"][-1][0] if "levels" in ref else 0.0
    row.update(
        h=sol.h,
        quantity=ref.get("quantity", "P"),
        value=value,
        ref_h=ref_h,
        estimate=sol.error_estimate,
        rule=sol.estimate_rule,
        order=sol.estimate_order,
        actual=actual,
        ref_uncertainty=ref["uncertainty"],
        actual_over_tol=actual / tol,
        estimate_over_actual=sol.error_estimate / actual if actual > 0 else math.inf,
    )
    # conclusive: a reference on a finer grid than the solve's, and good to well
    # below what it measures
    row["conclusive"] = bool(
        ref_h < sol.h * (1 - 1e-9) and ref["uncertainty"] <= max(actual / 2, tol / 10)
    )
    row["ok"] = bool(row["outcome"] == "solved" and actual <= tol and sol.error_estimate >= actual)
    return row


def _fmt(v: float) -> str:
    if isinstance(v, float) and (math.isinf(v) or math.isnan(v)):
        return str(v)
    return f"{v:.2g}" if abs(v) < 100 else f"{v:.0f}"


def markdown(rows: List[Dict[str, Any]], refs: Dict[str, Any]) -> str:
    solved = [r for r in rows if r["outcome"] == "solved"]
    conclusive = [r for r in solved if r["conclusive"]]
    worst_at = max((r["actual_over_tol"] for r in conclusive), default=math.nan)
    worst_ea = min((r["estimate_over_actual"] for r in conclusive), default=math.nan)
    worst_all = min((r["estimate_over_actual"] for r in solved), default=math.nan)
    lines = [
        "# Honesty of the error estimate",
        "",
        "Written by `python3 scripts/honesty.py run` (no hand-edited numbers). Each",
        "scene (Table 1 defaults unless stated) is solved with `wc.solve(scene, tol=tol)`;",
        "`actual` is the relative error of the returned `P` (of `delta` under force",
        "control, column `of`) against a reference independent of the estimator: a closed",
        "form (Hertz, Boussinesq, Love; `ref h` -), or grids down to `ref h` with no order",
        "assumed (the limit within the last difference beyond the finest value; `ref unc.`",
        "is half that difference, relative). Flat punches (rim-corrected `P`, first order)",
        "use tol 1e-2, 3e-3, 1e-3. Goal: actual/tol <= 1 and estimate/actual >= 1.",
        "",
        f"Cases: {len(rows)}, solved: {len(solved)}, conclusive (reference finer than the",
        "solve's grid and good to max(actual/2, tol/10)): "
        f"{len(conclusive)}, meeting both goals: {sum(r['ok'] for r in rows)} of all. "
        f"Conclusive rows: worst actual/tol {_fmt(worst_at)}, worst estimate/actual "
        f"{_fmt(worst_ea)} (all solved rows: {_fmt(worst_all)}).",
        "",
        "| scene | of | tol | outcome | h | ref h | actual/tol | estimate/actual | rule | order | ref unc. | s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        mark = "" if r["conclusive"] else " *"
        ref_h = f"1/{round(1 / r['ref_h'])}" if r["ref_h"] > 0 else "-"
        lines.append(
            f"| {r['scene']} | {r['quantity']} | {r['tol']:.0e} | {r['outcome']} | "
            f"1/{round(1 / r['h'])} | {ref_h} | "
            f"{_fmt(r['actual_over_tol'])}{mark} | {_fmt(r['estimate_over_actual'])} | {r['rule']} | "
            f"{_fmt(r['order'])} | {r['ref_uncertainty']:.0e} | {r['seconds']:.1f} |"
        )
    lines += [
        "",
        "`*`: not conclusive: the reference's grid is not finer than the solve's, or its",
        "uncertainty exceeds both actual/2 and tol/10, so the ratios are indicative only",
        "(grids finer than 1/256 are out of reach for the wedge scenes on the shared",
        "machine). A ToleranceError row reports the error's `best` solution: tol was out of",
        "reach of the 4 GiB budget even at the fastest rate the sequence showed.",
        "",
        "Scenes:",
        "",
    ]
    for name, kw in SCENES.items():
        if name in refs:
            r = refs[name]
            src = r.get("closed_form") or f"h = 1/{round(1 / r['levels'][-1][0])}"
            q = r.get("quantity", "P")
            lines.append(f"- {name}: `{kw}`; reference {q} = {r['force']:.8g} from {src}")
    return "\n".join(lines) + "\n"


def cmd_run(only: List[str], finest: int, tols: List[float]) -> None:
    """Solve every case; rows are merged into docs/study/honesty.json by (scene, tol)."""
    refs = _load_refs()
    names = only or list(SCENES)
    missing = [n for n in names if n not in refs]
    if missing:
        sys.exit(f"no reference for {missing}: run `python3 scripts/honesty.py refs` first")
    old = json.loads(OUT_JSON.read_text()) if OUT_JSON.exists() else []
    done = {(r["scene"], r["tol"]): r for r in old if r["scene"] in SCENES and "conclusive" in r}
    for name in names:
        for tol in tols or tols_of(name):
            r = case(name, tol, refs[name])
            print(
                f"{name:28s} tol {tol:.0e}: {r['outcome']:14s} h = 1/{round(1 / r['h']):<4d} "
                f"actual/tol {r['actual_over_tol']:.2f} est/actual {r['estimate_over_actual']:.2f} "
                f"{r['rule']} ({r['seconds']:.1f} s)",
                flush=True,
            )
            done[(name, tol)] = r
            rows = [done[(n, t)] for n in SCENES for t in tols_of(n) if (n, t) in done]
            OUT_JSON.write_text(json.dumps(rows, indent=1) + "\n")
            OUT_MD.write_text(markdown(rows, refs))


_TABLE1 = """
import json, sys, time
import wedgecontact as wc
kt = None if sys.argv[1] == "budget" else float(sys.argv[1])
t0 = time.perf_counter()
out = []
for face in ("sliding", "clamped", "free"):
    for a in (0.0, 0.3, 0.5):
        try:
            s = wc.solve(wc.Scene(face=face, compliance=a), tol=1e-4, kernel_tol=kt)
            out.append([face, a, s.force, s.h, s.timings["kernel"]])
        except wc.ToleranceError as e:
            out.append([face, a, e.best.force, e.best.h, e.best.timings["kernel"]])
print(json.dumps({"seconds": time.perf_counter() - t0, "rows": out}))
"""


def cmd_budget(only: List[str], finest: int, tols: List[float]) -> None:
    """Wall time of the nine Table 1 scenes at tol 1e-4, each setting in a fresh process."""
    import subprocess

    res = {}
    for kt in ("budget", "1e-10"):
        runs = []
        for _ in range(2):
            p = subprocess.run(
                [sys.executable, "-c", _TABLE1, kt], capture_output=True, text=True, check=True
            )
            runs.append(json.loads(p.stdout))
        res[kt] = runs
        secs = [r["seconds"] for r in runs]
        kern = [sum(row[4] for row in r["rows"]) for r in runs]
        print(
            f"kernel tol {kt:>6s}: wall {min(secs):.1f} s (runs {secs}), K_* tables {min(kern):.1f} s",
            flush=True,
        )
    forces = [[row[2] for row in res[k][0]["rows"]] for k in res]
    worst = max(abs(a / b - 1) for a, b in zip(*forces))
    print(f"largest relative change of P between the two: {worst:.1e}")
    (ROOT / "docs" / "study" / "budget.json").write_text(json.dumps(res, indent=1) + "\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("command", choices=["refs", "run", "budget"])
    ap.add_argument("--only", nargs="*", default=[], choices=list(SCENES), metavar="NAME")
    ap.add_argument("--finest", type=int, default=128, help="1/h of the finest reference grid")
    ap.add_argument(
        "--tols", nargs="*", type=float, default=[], help="run: only these of 1e-3, 3e-4, 1e-4"
    )
    args = ap.parse_args()
    {"refs": cmd_refs, "run": cmd_run, "budget": cmd_budget}[args.command](
        args.only, args.finest, args.tols
    )


if __name__ == "__main__":
    main()
