"""Sections 5 and 6 of the study: cost scaling, and the Tamaas peer."""

from __future__ import annotations

import functools
import math
import os
import statistics
import subprocess
import sys
from typing import Any, Dict, Optional

import numpy as np

from .._core import operator_bytes
from .._solver import Scene, solve
from .checks import (
    _rect_integral,
)
from .common import (
    _fig,
    _fit_exponent,
    _Progress,
    _save,
    _timed,
    hertz_force,
)


def _rss_child(code: str) -> Optional[float]:
    """Peak RSS (MiB) of a child Python running ``code`` after importing wedgecontact."""
    prog = (
        "import resource, wedgecontact as wc, math\n"
        + code
        + "\nprint(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
    )
    try:
        outp = subprocess.run(
            [sys.executable, "-c", prog],
            capture_output=True,
            text=True,
            timeout=300,
            env=dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p)),
        )
        return float(outp.stdout.strip().splitlines()[-1]) / 1024.0
    except Exception:
        return None


def scaling_section(out: str, quick: bool, prog: _Progress) -> Dict[str, Any]:
    """Chart 5: time and memory vs nodes (log-log) with fitted exponents."""
    prog.set("scaling")
    hs = [1 / 8, 1 / 16, 1 / 32, 1 / 64] if quick else [1 / 8, 1 / 16, 1 / 32, 1 / 64, 1 / 128]
    series = {
        "sliding 90 deg (mirror K_*), A = 0.3": (Scene(), hs),
        "sliding 90 deg, A = 0 (bare)": (Scene(compliance=0.0), hs),
    }
    if not quick:
        series["clamped 90 deg, A = 0.3"] = (Scene(face="clamped"), [1 / 8, 1 / 16, 1 / 32])
    base_rss = _rss_child("pass")
    res: Dict[str, Any] = {"series": {}, "baseline_rss_mib": base_rss}
    plt, fig, ax = _fig(1, 2, 11, 4.4)
    for k, (label, (sc, hh)) in enumerate(series.items()):
        rows = []
        for h in hh:
            repeat = 3 if h >= 1 / 32 and not quick else 1
            t, sol = _timed(functools.partial(solve, sc, h=h), repeat)
            nodes = sol.x.size * sol.y.size
            rss = None
            if k == 0:
                rss = _rss_child(f"wc.solve(wc.Scene(), h={h!r})")
            rows.append(
                {
                    "h": h,
                    "nodes": nodes,
                    "wall": t,
                    "assembly": sol.timings["kernel"] + sol.timings["assembly"],
                    "kernel": sol.timings["kernel"],
                    "iteration": sol.timings["iteration"],
                    "estimate_mib": operator_bytes(sc, h) / 2**20,
                    "peak_rss_mib": rss,
                }
            )
            prog.tick()
        tail = rows[-3:]
        fit = {
            key: _fit_exponent([r["nodes"] for r in tail], [max(r[key], 1e-6) for r in tail])
            for key in ("wall", "assembly", "iteration")
        }
        res["series"][label] = {"rows": rows, "exponents_last3": fit}
        n = [r["nodes"] for r in rows]
        a = ax[0, 0]
        a.loglog(
            n,
            [max(r["assembly"], 1e-6) for r in rows],
            "s--",
            color=f"C{k}",
            label=f"{label}: assembly ~N^{fit['assembly']:.2f}",
        )
        a.loglog(
            n,
            [max(r["iteration"], 1e-6) for r in rows],
            "o-",
            color=f"C{k}",
            label=f"{label}: iteration ~N^{fit['iteration']:.2f}",
        )
        if k == 0:
            ax[0, 1].loglog(
                n, [r["estimate_mib"] for r in rows], "o-", label="solver estimate (operator bytes)"
            )
            rr = [
                (r["nodes"], r["peak_rss_mib"] - (base_rss or 0)) for r in rows if r["peak_rss_mib"]
            ]
            if rr:
                ax[0, 1].loglog(
                    [p[0] for p in rr],
                    [max(p[1], 0.1) for p in rr],
                    "s-",
                    label="peak RSS of a child process minus its baseline",
                )
    me = _fit_exponent(
        [r["nodes"] for r in res["series"][next(iter(series))]["rows"][-3:]],
        [r["estimate_mib"] for r in res["series"][next(iter(series))]["rows"][-3:]],
    )
    res["memory_exponent_estimate"] = me
    ax[0, 0].set_xlabel("grid nodes N")
    ax[0, 0].set_ylabel("seconds (grid h plus its 2h grid)")
    ax[0, 0].set_title("cost vs nodes (exponents fitted on the last 3 grids)", fontsize=9)
    ax[0, 0].legend(fontsize=6)
    ax[0, 0].grid(alpha=0.3)
    ax[0, 1].set_xlabel("grid nodes N")
    ax[0, 1].set_ylabel("MiB")
    ax[0, 1].set_title(f"memory (estimate ~N^{me:.2f})", fontsize=9)
    ax[0, 1].legend(fontsize=7)
    ax[0, 1].grid(alpha=0.3)
    res["chart"] = _save(plt, fig, out, "scaling.png")
    return res


def _tamaas_hertz(h: float, a0: float, delta: float):
    import tamaas as tm

    tm.set_log_level(tm.LogLevel.error)
    nx, ny = int(round(1 / h)), int(round(2 / h))
    model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [nx * h, ny * h], [nx, ny])
    model.E, model.nu = 1.0 / math.pi, 0.0  # E* = 1/pi: the paper's dimensionless pressure
    tm.ModelFactory.registerNonPeriodic(model, "dcfft")
    x = (np.arange(nx) - nx // 2) * h
    y = (np.arange(ny) - ny // 2) * h
    X, Y = np.meshgrid(x, y, indexing="ij")
    surf = np.ascontiguousarray(-a0 * (X**2 + Y**2))
    solver = tm.PolonskyKeerRey(model, surf, 1e-12)
    solver.setIntegralOperator("dcfft")
    solver.max_iter = 20000
    solver.solve(hertz_force(delta, a0) / (nx * h * ny * h))
    p = np.array(model.traction).reshape(nx, ny)
    d = np.zeros_like(p)
    model.operators["dcfft"](p, d)  # the non-periodic displacement
    c = p > 0
    approach = float(np.mean((d - surf)[c]))
    return float(p.sum() * h * h), approach, nx * ny


def tamaas_section(out: str, quick: bool, prog: _Progress) -> Dict[str, Any]:
    """Peers: half-space Hertz (lam = inf, A = 0, a0 = b0) against Tamaas, same run."""
    prog.set("tamaas")
    try:
        import tamaas  # noqa: F401
    except ImportError as exc:
        return {"skipped": f"tamaas not installed ({exc})"}
    a0, delta = 0.3, 0.05
    hs = [1 / 8, 1 / 16, 1 / 32, 1 / 64] if quick else [1 / 8, 1 / 16, 1 / 32, 1 / 64, 1 / 128]
    repeat = 1 if quick else 3
    scene = Scene(lam=math.inf, compliance=0.0, a0=a0, b0=a0, delta=delta)
    # Tamaas's operator convention, checked independently of Hertz: a unit
    # pressure on one cell must give the exact cell integral of 1/(pi E* R).
    import tamaas as tm

    m = tm.ModelFactory.createModel(tm.model_type.basic_2d, [1.0, 1.0], [16, 16])
    m.E, m.nu = 1.0 / math.pi, 0.0
    tm.ModelFactory.registerNonPeriodic(m, "dcfft")
    tr = np.zeros((16, 16))
    tr[8, 8] = 1.0
    dd = np.zeros_like(tr)
    m.operators["dcfft"](tr, dd)
    calib = float(dd[8, 8] / (_rect_integral(-0.5, 0.5, -0.5, 0.5) / 16))
    ours, theirs = [], []
    for h in hs:  # interleaved: same load on both
        t, sol = _timed(functools.partial(solve, scene, h=h), repeat)
        ours.append(
            {
                "h": h,
                "seconds": t,
                "nodes": sol.x.size * sol.y.size,
                "rel_error": abs(sol.force / hertz_force(delta, a0) - 1),
                "iterations": sol.iterations,
            }
        )
        t, (P, app, n) = _timed(functools.partial(_tamaas_hertz, h, a0, delta), repeat)
        theirs.append(
            {"h": h, "seconds": t, "nodes": n, "rel_error": abs(P / hertz_force(app, a0) - 1)}
        )
        prog.tick()
    # Equal error: interpolate Tamaas's log time at each of our errors (log-log, along h)
    le = np.log([p["rel_error"] for p in theirs])
    lt = np.log([p["seconds"] for p in theirs])
    pairs = []
    for p in ours:
        e = math.log(p["rel_error"])
        for i in range(len(le) - 1):
            lo, hi = sorted((le[i], le[i + 1]))
            if lo <= e <= hi and le[i] != le[i + 1]:
                f = (e - le[i]) / (le[i + 1] - le[i])
                tt = math.exp(lt[i] + f * (lt[i + 1] - lt[i]))
                pairs.append(
                    {
                        "h": p["h"],
                        "error": p["rel_error"],
                        "ours_s": p["seconds"],
                        "tamaas_s": tt,
                        "ratio": p["seconds"] / tt,
                    }
                )
                break
    same_grid = [
        {
            "h": a["h"],
            "ours_error": a["rel_error"],
            "tamaas_error": b["rel_error"],
            "ours_s": a["seconds"],
            "tamaas_s": b["seconds"],
            "ratio": a["seconds"] / b["seconds"],
        }
        for a, b in zip(ours, theirs)
    ]
    plt, fig, ax = _fig(1, 1, 6.4, 4.4)
    a = ax[0, 0]
    a.loglog(
        [p["seconds"] for p in ours],
        [p["rel_error"] for p in ours],
        "o-",
        label="wedgecontact solve(h)",
    )
    a.loglog(
        [p["seconds"] for p in theirs],
        [p["rel_error"] for p in theirs],
        "s-",
        label="Tamaas PolonskyKeerRey (dcfft, non-periodic)",
    )
    for p, _q in zip(ours, theirs):
        a.annotate(
            f"1/{round(1 / p['h'])}",
            (p["seconds"], p["rel_error"]),
            fontsize=7,
            textcoords="offset points",
            xytext=(4, 4),
        )
    a.set_xlabel("wall time [s] (median)")
    a.set_ylabel("|P / P_Hertz(delta) - 1|")
    a.set_title("half-space Hertz, a0 = b0 = 0.3, delta = 0.05: same run", fontsize=9)
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    chart = _save(plt, fig, out, "tamaas_hertz.png")
    ratios = [p["ratio"] for p in pairs]
    return {
        "chart": chart,
        "ours": ours,
        "tamaas": theirs,
        "equal_error": pairs,
        "same_grid": same_grid,
        "median_ratio_equal_error": statistics.median(ratios) if ratios else None,
        "tamaas_self_influence_over_exact": calib,
    }
