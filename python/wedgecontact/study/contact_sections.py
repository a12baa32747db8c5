"""Sections 3 and 4 of the study: contact error against time, and the stability map."""

from __future__ import annotations

import functools
import math
from typing import Any, Dict, List, Tuple

import numpy as np

from .._errors import ConvergenceError
from .._solver import Scene, solve
from .checks import (
    classify,
    independent_residual,
    stability_sweep,
)
from .common import (
    PAPER_H,
    _fig,
    _Progress,
    _richardson,
    _save,
    _timed,
)


def contact_section(out: str, quick: bool, prog: _Progress) -> Dict[str, Any]:
    """Chart 3: error of P vs wall time for every method, grids 1/8 ... 1/64."""
    prog.set("contact error vs time")
    hs = [1 / 8, 1 / 16, 1 / 32] if quick else [1 / 8, 1 / 16, 1 / 32, 1 / 64]
    ref_hs = hs + ([1 / 64] if quick else [1 / 128])
    repeat = 1 if quick else 3
    scenes = {"coated (A = 0.3)": Scene(), "bare (A = 0)": Scene(compliance=0.0)}
    res: Dict[str, Any] = {
        "scene": "Table 1, Problem A (sliding), alpha = 90 deg, delta = 0.05",
        "panels": {},
    }
    plt, fig, ax = _fig(1, 2, 11, 4.4)
    for pi_, (label, scene) in enumerate(scenes.items()):
        refs = [solve(scene, h=h).force for h in ref_hs]
        pref, order = _richardson(ref_hs, refs)
        prog.tick()
        methods = ["picard", "newton", "auto"] if scene.compliance > 0 else ["newton", "auto"]
        panel: Dict[str, Any] = {
            "reference_force": pref,
            "observed_order": order,
            "reference_grids": ref_hs,
            "methods": {},
        }
        a = ax[0, pi_]
        for k, m in enumerate(methods):
            pts = []
            for h in hs:
                try:
                    t, sol = _timed(functools.partial(solve, scene, h=h, method=m), repeat)
                    pts.append(
                        {
                            "h": h,
                            "seconds": t,
                            "force": sol.force,
                            "rel_error": abs(sol.force - pref) / pref,
                            "iterations": sol.iterations,
                        }
                    )
                except ConvergenceError as e:
                    pts.append({"h": h, "failed": str(e.method)})
                prog.tick()
            panel["methods"][m] = pts
            ok = [p for p in pts if "seconds" in p]
            if ok:
                a.loglog(
                    [p["seconds"] for p in ok],
                    [max(p["rel_error"], 1e-12) for p in ok],
                    "o-",
                    color=f"C{k}",
                    label=m,
                    alpha=0.8,
                    ms=5 + 2 * (len(methods) - k),
                )
                for p in ok:
                    if p["h"] == PAPER_H:
                        a.scatter(
                            [p["seconds"]],
                            [max(p["rel_error"], 1e-12)],
                            s=180,
                            facecolors="none",
                            edgecolors="k",
                            zorder=5,
                        )
            for p in pts:
                if "failed" in p:
                    a.annotate(
                        f"{m} fails at h = 1/{round(1 / p['h'])}",
                        (0.03, 0.05 + 0.07 * k),
                        xycoords="axes fraction",
                        fontsize=7,
                        color=f"C{k}",
                    )
        p8 = panel["methods"]["auto"][0]
        panel["paper_grid"] = p8
        a.annotate(
            "h = 0.125 (paper)",
            (p8["seconds"], p8["rel_error"]),
            textcoords="offset points",
            xytext=(8, -12),
            fontsize=7,
        )
        a.set_xlabel("wall time of solve(h) [s] (includes the 2h estimate grid)")
        a.set_ylabel("|P - P_ref| / P_ref")
        a.set_title(
            f"{label}: P_ref by Richardson on h = 1/{round(1 / ref_hs[-3])}..1/{round(1 / ref_hs[-1])}",
            fontsize=9,
        )
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
        res["panels"][label] = panel
    res["chart"] = _save(plt, fig, out, "contact_error_vs_time.png")
    # Paper-grid accuracy, and accuracy at 1 s (auto, tolerance-driven sequence)
    for _label, panel in res["panels"].items():
        pts = [p for p in panel["methods"]["auto"] if "seconds" in p]
        e8 = pts[0]["rel_error"]
        within = [p for p in pts if p["seconds"] <= 1.0]
        best = min(within, key=lambda p: p["rel_error"]) if within else None
        panel["paper_accuracy_time"] = pts[0]["seconds"]
        panel["best_within_1s"] = best
        panel["gain_at_1s"] = e8 / best["rel_error"] if best and best["rel_error"] > 0 else math.inf
    return res


STATUS_CODE = {
    "converged": 0,
    "slow": 1,
    "max_iter": 2,
    "stagnated": 3,
    "diverged": 4,
    "invalid": 5,
    "wrong": 6,
}
STATUS_COLOR = ["#4caf50", "#c5e1a5", "#7e57c2", "#ff9800", "#e53935", "#bdbdbd", "#000000"]


def _code(rec: Dict[str, Any]) -> int:
    s = rec["status"]
    if s == "converged":
        chk = rec.get("check")
        if chk and (chk["residual"] > 1e-8 or chk["min_q"] < 0 or chk["force_mismatch"] > 1e-9):
            return STATUS_CODE["wrong"]
        return STATUS_CODE["slow"] if rec.get("iterations", 0) > 100 else STATUS_CODE["converged"]
    return STATUS_CODE.get(s, STATUS_CODE["wrong"])


def stability_section(out: str, quick: bool, prog: _Progress) -> Dict[str, Any]:
    """Chart 4: which methods converge over compliance x delta, per face; edge cases."""
    prog.set("stability map")
    from matplotlib.colors import ListedColormap

    faces = ["sliding"] if quick else ["sliding", "clamped", "free"]
    comps = [0.0, 0.01, 0.1, 0.3, 1.0]
    deltas = [0.01, 0.05, 0.1]  # the wedge faces cost seconds per solve (K_* table)
    methods = ("picard", "newton", "auto")
    res: Dict[str, Any] = {"h": PAPER_H, "compliances": comps, "deltas": deltas, "faces": {}}
    plt, fig, ax = _fig(len(faces), 3, 12, 3.6 * len(faces))
    cmap = ListedColormap(STATUS_COLOR)
    for fi, face in enumerate(faces):
        cells = stability_sweep(face, comps, deltas, PAPER_H, methods, tick=prog.tick)
        res["faces"][face] = cells
        for mi, m in enumerate(methods):
            a = ax[fi, mi]
            grid = np.zeros((len(comps), len(deltas)), int)
            for c in cells:
                i, j = comps.index(c["compliance"]), deltas.index(c["delta"])
                grid[i, j] = _code(c[m])
                rec = c[m]
                txt = {
                    "converged": str(rec.get("iterations", "")),
                    "diverged": "D",
                    "stagnated": "S",
                    "max_iter": "M",
                    "invalid": "n/a",
                }.get(rec["status"], "?")
                if m == "picard" and "rho" in c and math.isfinite(c["rho"]):
                    txt += f"\nrho {c['rho']:.2g}"
                a.text(j, i, txt, ha="center", va="center", fontsize=6)
            a.imshow(
                grid,
                cmap=cmap,
                vmin=-0.5,
                vmax=len(STATUS_COLOR) - 0.5,
                origin="lower",
                aspect="auto",
            )
            a.set_xticks(range(len(deltas)), [f"{d:g}" for d in deltas], fontsize=7)
            a.set_yticks(range(len(comps)), [f"{c:g}" for c in comps], fontsize=7)
            a.set_xlabel("delta", fontsize=8)
            a.set_ylabel("compliance A", fontsize=8)
            a.set_title(
                f"{face}: {m} (iterations; D/S/M = diverged/stagnated/max-iter)", fontsize=8
            )
    from matplotlib.patches import Patch

    fig.legend(
        handles=[Patch(color=STATUS_COLOR[v], label=k) for k, v in STATUS_CODE.items()],
        loc="lower center",
        ncol=7,
        fontsize=7,
    )
    fig.subplots_adjust(bottom=0.12)
    res["chart"] = _save(plt, fig, out, "stability_map.png")
    # Edge cases: lam -> eps and apertures near the ends of their ranges (auto)
    prog.set("edge cases")
    edges = []
    cases: List[Tuple[str, Scene]] = []
    for lam in [0.51, 0.6, math.inf] if quick else [0.501, 0.51, 0.55, 0.75, 2.0, math.inf]:
        for a_ in (0.0, 0.3):
            cases.append((f"sliding lam={lam:g} A={a_:g}", Scene(lam=lam, compliance=a_)))
    if not quick:
        for face, alphas in (
            ("sliding", [0.3, math.pi]),
            ("clamped", [0.3, math.pi]),
            ("free", [0.3, 2 * math.pi - 0.05]),
        ):
            for al in alphas:
                cases.append((f"{face} alpha={al:.3f} A=0.3", Scene(face=face, alpha=al)))
        cases.append(("clamped lam=0.51 A=0", Scene(face="clamped", lam=0.51, compliance=0.0)))
    for label, sc in cases:
        rec = classify(sc, PAPER_H, "auto")
        if rec["status"] == "converged":
            rec["check"] = independent_residual(sc, rec["solution"])
        rec.pop("solution", None)
        rec["case"] = label
        edges.append(rec)
        prog.tick()
    res["edges"] = edges
    return res
