"""Sections 1 and 2 of the study: ``bessel_k_imag`` and ``K_*``, error against time."""

from __future__ import annotations

import os
from typing import Any, Dict

import numpy as np

from .._kernel import Wedge
from .common import (
    _fig,
    _find_scripts,
    _load_script,
    _Progress,
    _save,
    _timed,
)

# --------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------


def bessel_section(out: str, quick: bool, prog: _Progress) -> Dict[str, Any]:
    """Chart 1: error vs time per value, and the naive integral's error map."""
    prog.set("bessel")
    scripts = _find_scripts()
    if scripts is None:
        return {"skipped": "scripts/bench_bessel.py not found (run from the source tree)"}
    try:
        import flint  # noqa: F401
        import mpmath
    except ImportError as exc:
        return {"skipped": f"needs mpmath and python-flint ({exc})"}
    # reused: points, flint reference, error metric, timers
    bb = _load_script(os.path.join(scripts, "bench_bessel.py"))
    import mpmath

    from .. import _core
    from .._kernel import bessel_k_imag

    n = 10 if quick else 20
    nu, x = bb.grid(n, n)
    ref = bb.reference(nu, x)
    rows = []
    t, v = _timed(lambda: bessel_k_imag(nu, x), 7)
    rows.append(("wedgecontact.bessel_k_imag", t / nu.size, v))
    t, v = _timed(lambda: _core.bessel_k_imag_naive(nu, x), 7)
    rows.append(("naive integral", t / nu.size, v))
    mpmath.mp.dps = 15
    tt, v = bb.per_point_times(bb.mpmath_k, nu, x)
    rows.append(("mpmath besselk dps 15", float(np.median(tt)), v))
    tt, v = bb.per_point_times(lambda a, b: bb.flint_k(a, b, 53), nu, x)
    rows.append(("python-flint 53 bits", float(np.median(tt)), v))
    prog.tick()
    res = []
    for name, t, v in rows:
        err = bb.error_metric(np.asarray(v, float), ref, nu, x)
        res.append(
            {
                "method": name,
                "seconds_per_value": t,
                "max_error": float(np.max(err)),
                "median_error": float(np.median(err)),
            }
        )
    plt, fig, ax = _fig(1, 2, 11, 4.4)
    a = ax[0, 0]
    for k, r in enumerate(res):
        e = min(max(r["max_error"], 1e-17), 1e3)
        a.scatter([r["seconds_per_value"] * 1e6], [e], s=60, color=f"C{k}", label=r["method"])
        a.annotate(
            f"{r['max_error']:.1e}",
            (r["seconds_per_value"] * 1e6, e),
            textcoords="offset points",
            xytext=(6, 4),
            fontsize=7,
        )
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel("median time per value [us]")
    a.set_ylabel("max error vs flint 300 bits")
    a.set_title(f"K_{{i nu}}(x), {nu.size} points (scripts/bench_bessel.py grid)", fontsize=9)
    a.legend(fontsize=7)
    a.grid(alpha=0.3)
    # Error map of the naive integral (and ours) over (nu, x)
    m = 24 if quick else 48
    nus = np.linspace(0, 60, m)
    xs = np.geomspace(0.01, 60, m)
    NN, XX = np.meshgrid(nus, xs, indexing="ij")
    nn, xx = NN.ravel(), XX.ravel()
    refm = bb.reference(nn, xx)
    emap = {
        "ours": bb.error_metric(np.asarray(bessel_k_imag(nn, xx)), refm, nn, xx),
        "naive": bb.error_metric(np.asarray(_core.bessel_k_imag_naive(nn, xx)), refm, nn, xx),
    }
    prog.tick()
    a = ax[0, 1]
    em = emap["naive"].reshape(m, m)
    im = a.pcolormesh(
        XX, NN, np.log10(np.clip(em, 1e-17, 1e3)), shading="auto", cmap="magma_r", vmin=-17, vmax=3
    )
    a.plot(xs, xs, "w--", lw=1)
    a.set_xscale("log")
    a.set_xlabel("x")
    a.set_ylabel("nu")
    a.set_title("log10 error of the naive integral (dashed: x = nu)", fontsize=9)
    fig.colorbar(im, ax=a)
    name = _save(plt, fig, out, "bessel.png")
    fail = {}
    for region, emk in emap.items():
        bad = emk.reshape(m, m) > 1e-8
        fail[region] = {
            "fraction_above_1e-8": float(bad.mean()),
            "max_error": float(emk.max()),
            "fraction_above_1e-8_where_x_lt_nu": float(bad[XX < NN].mean()),
            "fraction_above_1e-8_where_x_ge_nu": float(bad[XX >= NN].mean()),
        }
    return {
        "chart": name,
        "points": int(nu.size),
        "rows": res,
        "map": fail,
        "map_points": int(nn.size),
    }


def kstar_section(out: str, quick: bool, prog: _Progress) -> Dict[str, Any]:
    """Chart 2: K_* error vs time per value as tol tightens (alpha = 1.2, not a special angle)."""
    prog.set("K_* tolerance")
    try:
        Wedge(1.2, 0.3, "clamped", tol=1e-6)
    except TypeError:
        return {"skipped": "this build's Wedge has no tol argument"}
    rng = np.random.default_rng(4)
    npts = 30 if quick else 60
    r = rng.uniform(0.5, 1.5, npts)
    x = rng.uniform(0.5, 1.5, npts)
    dz = rng.uniform(0.0, 2.0, npts)
    scale = 1.0 / (r + x)
    # evaluation cost per value rises steeply below tol ~ 1e-8 (seconds per value on a loaded machine)
    tols = [1e-3, 1e-5, 1e-7] if quick else [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]
    ref_tol = 1e-10 if quick else 1e-11
    res: Dict[str, Any] = {
        "alpha": 1.2,
        "nu": 0.3,
        "points": npts,
        "reference_tol": ref_tol,
        "faces": {},
    }
    plt, fig, ax = _fig(1, 1, 6.4, 4.4)
    a = ax[0, 0]
    for k, face in enumerate(("sliding", "clamped", "free")):
        ref = np.asarray(Wedge(1.2, 0.3, face, tol=ref_tol).k_star(r, x, dz))
        rows = []
        for tol in tols:

            def build_eval(tol=tol, face=face):
                w = Wedge(1.2, 0.3, face, tol=tol)
                return np.asarray(w.k_star(r, x, dz))

            t, v = _timed(build_eval, 1)
            err = float(np.max(np.abs(v - ref) * (r + x)))
            rows.append({"tol": tol, "seconds_per_value": t / npts, "max_error": err})
            prog.tick()
        res["faces"][face] = rows
        a.loglog(
            [q["seconds_per_value"] * 1e6 for q in rows],
            [max(q["max_error"], 1e-16) for q in rows],
            "o-",
            color=f"C{k}",
            label=face,
        )
        for q in rows[:: max(1, len(rows) // 4)]:
            a.annotate(
                f"tol {q['tol']:.0e}",
                (q["seconds_per_value"] * 1e6, max(q["max_error"], 1e-16)),
                fontsize=6,
                textcoords="offset points",
                xytext=(4, 2),
            )
    del scale
    a.set_xlabel("time per value [us] (construction + batch of points, median of 3)")
    a.set_ylabel(f"max |K_* - K_*(tol {ref_tol:.0e})| (r + x)")
    a.set_title("K_* at alpha = 1.2, nu = 0.3: error vs time as tol tightens", fontsize=9)
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    res["chart"] = _save(plt, fig, out, "kstar_tol.png")
    return res
