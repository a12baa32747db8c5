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

References (``refs``): a fixed-``h`` solve at ``h = 1/FINEST`` (``kernel_tol
= 1e-10``; ``--finest``, default 128, 256 where affordable) gives ``P`` on
``4h, 2h, h``; the reference is the Richardson extrapolation of the last two
with the theoretical order (1.5 bare, 2 coated), and its uncertainty is taken
as the size of that correction (reported per case: a case is only conclusive
where it is well below ``tol``). They are cached in ``docs/study/honesty_refs.json`` (committed:
tests and CI read them and need not recompute them).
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

# Closed-form references on the half-space (E* = 1/pi): Boussinesq, Love / Sneddon.
EXACT: Dict[str, Any] = {
    "half-space flat circle 0.3": ("Boussinesq 2 a delta / pi", 2 * 0.3 * 0.05 / PI),
    "half-space cone 0.2": ("Love 2 delta^2 / (pi^2 k)", 2 * 0.1**2 / (PI**2 * 0.2)),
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
    if REFS.exists():
        return dict(json.loads(REFS.read_text()))
    return {}


def reference(name: str, finest: int) -> Dict[str, Any]:
    """P on h = 4/finest, 2/finest, 1/finest and the extrapolated reference with its
    uncertainty, or the closed form where there is one."""
    if name in EXACT:
        label, force = EXACT[name]
        return {"scene": SCENES[name], "closed_form": label, "force": force, "uncertainty": 0.0}
    scene = scene_of(name)
    t0 = time.perf_counter()
    sol = wc.solve(scene, h=1 / finest, kernel_tol=1e-10)
    levels = [list(lv) for lv in sol.levels]
    # rim-corrected flat punches converge at first order (wedgecontact_solver::rim)
    p = 1.0 if is_flat(name) else 1.5 if scene.compliance == 0 else 2.0
    (_, p1), (_, p2) = levels[-2], levels[-1]
    correction = (p2 - p1) / (2**p - 1)
    return {
        "scene": SCENES[name],
        "levels": levels,
        "order": p,
        "force": p2 + correction,
        "uncertainty": abs(correction) / abs(p2 + correction),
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
    actual = abs(sol.force / ref["force"] - 1.0)
    row.update(
        h=sol.h,
        force=sol.force,
        estimate=sol.error_estimate,
        rule=sol.estimate_rule,
        order=sol.estimate_order,
        actual=actual,
        ref_uncertainty=ref["uncertainty"],
        actual_over_tol=actual / tol,
        estimate_over_actual=sol.error_estimate / actual if actual > 0 else math.inf,
    )
    row["ok"] = bool(
        row["outcome"] == "solved" and actual <= tol and sol.error_estimate >= actual / 2
    )
    return row


def _fmt(v: float) -> str:
    if isinstance(v, float) and (math.isinf(v) or math.isnan(v)):
        return str(v)
    return f"{v:.2g}" if abs(v) < 100 else f"{v:.0f}"


def markdown(rows: List[Dict[str, Any]], refs: Dict[str, Any]) -> str:
    solved = [r for r in rows if r["outcome"] == "solved"]
    worst_at = max((r["actual_over_tol"] for r in solved), default=math.nan)
    worst_ea = min((r["estimate_over_actual"] for r in solved), default=math.nan)
    lines = [
        "# Honesty of the error estimate",
        "",
        "Written by `python3 scripts/honesty.py run` (no hand-edited numbers). Each",
        "scene (Table 1 defaults unless stated) is solved with `wc.solve(scene, tol=tol)`;",
        "`actual` is the relative error of the returned `P` against a reference from",
        "grids down to h = 1/128 (Richardson with the theoretical order; `ref unc.` is",
        "the size of that correction, relative), or the closed form on the half-space",
        "(`ref unc.` 0). Flat punches (rim-corrected `P`, first order) use tol 1e-2,",
        "3e-3, 1e-3. Goal: actual/tol <= 1 and estimate/actual >= 0.5.",
        "",
        f"Cases: {len(rows)}, solved: {len(solved)}, meeting both goals: "
        f"{sum(r['ok'] for r in rows)}. Worst actual/tol {_fmt(worst_at)}, "
        f"worst estimate/actual {_fmt(worst_ea)}.",
        "",
        "| scene | tol | outcome | h | actual/tol | estimate/actual | rule | ref unc. | s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        mark = " *" if r["ref_uncertainty"] > r["tol"] / 10 else ""
        lines.append(
            f"| {r['scene']} | {r['tol']:.0e} | {r['outcome']} | 1/{round(1 / r['h'])} | "
            f"{_fmt(r['actual_over_tol'])}{mark} | {_fmt(r['estimate_over_actual'])} | {r['rule']} | "
            f"{r['ref_uncertainty']:.0e} | {r['seconds']:.1f} |"
        )
    lines += [
        "",
        "`*`: the reference's uncertainty exceeds tol/10, so the ratios are indicative only",
        "(grids finer than 1/128 took minutes per scene on the shared machine). A",
        "ToleranceError row reports the error's `best` solution: tol was out of reach of",
        "the 4 GiB budget at the theoretical rate, and the solve stopped there.",
        "",
        "Scenes:",
        "",
    ]
    for name, kw in SCENES.items():
        if name in refs:
            r = refs[name]
            src = r.get("closed_form") or f"h = 1/{round(1 / r['levels'][-1][0])}"
            lines.append(f"- {name}: `{kw}`; reference P = {r['force']:.8g} from {src}")
    return "\n".join(lines) + "\n"


def cmd_run(only: List[str], finest: int, tols: List[float]) -> None:
    """Solve every case; rows are merged into docs/study/honesty.json by (scene, tol)."""
    refs = _load_refs()
    names = only or list(SCENES)
    missing = [n for n in names if n not in refs]
    if missing:
        sys.exit(f"no reference for {missing}: run `python3 scripts/honesty.py refs` first")
    old = json.loads(OUT_JSON.read_text()) if OUT_JSON.exists() else []
    done = {(r["scene"], r["tol"]): r for r in old if r["scene"] in SCENES}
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
