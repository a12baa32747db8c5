#!/usr/bin/env python3
"""Cost against grid size, and 1 against 2 threads.

    python3 scripts/bench_scale.py scale [--max-k 128] [--out docs/study] [--from-json FILE]
    python3 scripts/bench_scale.py edge [--k 16]
    python3 scripts/bench_scale.py threads [--repeat 3]

``scale``: the bare Table 1 scenes (``A = 0``, alpha = 90 deg, delta = 0.05)
for the sliding, clamped and free faces at fixed ``h = 1/16 ... 1/max-k``
(``solve(scene, h=h)``, its automatic rectangle). Each point runs in
a fresh child process, which reports its wall time, the solver's timings
(kernel, assembly, iteration), the iterations and its peak RSS
(``ru_maxrss``); the RSS of a child that only imports wedgecontact is
subtracted. Exponents ``p`` of ``time ~ N^p`` and ``RSS ~ N^p`` are fitted on
the last three grids (and the last two). A fixed-``h`` solve also solves the
grids ``2 h`` and ``4 h`` for its error estimate: the wall time and the
solver's timings include them (about a third more than the finest grid
alone at ``N^1``). Writes ``OUT/scale.md``, ``OUT/scale.json`` (the rows) and
``OUT/scale.png``; ``--from-json OUT/scale.json`` re-renders them without
measuring.

``edge``: the bare clamped scene with the punch near the edge of the wedge,
``lam - eps = 0.5, 0.1, 0.01`` (``lam = 1, 0.6, 0.51``) at ``h = 1/k``: wall
time, its ratio to ``lam = 1``, kernel and iteration seconds, peak RSS.

``large``: the bare clamped Table 1 scene on the paper's rectangle
(``domain="fixed"``) at ``h = 1/16 ... 1/max-k`` (1/2048: 8.4 million
nodes), each run in a fresh child process (medians of ``--repeat`` runs up
to ``h = 1/512``, of ``min(repeat, 2)`` at 1/1024 and one at 1/2048), and the
coated (``A = 0.3``) clamped and the bare free scenes at ``h = 1/1024``. Each
child reports its wall time, the solver's timings, iterations, ``P``, the
error estimate and its peak memory (``VmHWM`` minus ``VmRSS`` before the
solve: ``ru_maxrss`` would hold the parent's RSS at the fork). The load
average is recorded before and after each run. Tamaas (the ``bench``
extra), when installed, solves the Hertz half-space on the same grids in the
same run, fresh processes, up to ``h = 1/--tamaas-max-k`` (default 512: its
solve grows faster than N, 11 s at 1/256).
Writes ``OUT/scale_large.json``, ``OUT/scale_large.md`` and
``OUT/scale_chart.png`` (time and memory against N with an ``N log N``
line); ``--from-json`` re-renders.

``pair --base DIR``: the bare clamped scene at ``h = 1/--k`` (default
1024) as in ``large``, alternating this checkout's build and the package
under ``DIR`` (put first on ``PYTHONPATH``: e.g. a copy of an older
``python/`` with its built ``_core``), ``--repeat`` runs each. Writes
``OUT/scale_pair.json`` and ``OUT/scale_pair.md``: the medians, their ratio
(the speed-up, measured under the same load) and whether ``P`` is the same.

``threads``: ``wedgecontact.table1()`` (tol 1e-4) in child processes with
``RAYON_NUM_THREADS=1`` and ``=2``, alternating, ``--repeat`` runs each;
prints the median wall times, their ratio, and whether every number of the
two runs (``q``, ``P``, ``h`` of each row, and the bytes of the pressure of
the coated sliding scene at ``h = 1/32``) is bit-identical.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import statistics
import subprocess
import sys
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

FACES = ("sliding", "clamped", "free")

CHILD_SOLVE = """
import json, math, resource, sys, time
import wedgecontact as wc
face, h, lam = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
scene = wc.Scene(face=face, compliance=0.0, lam=lam)
t0 = time.perf_counter()
sol = wc.solve(scene, h=h)
wall = time.perf_counter() - t0
print(json.dumps({"wall": wall, "nodes": int(sol.x.size * sol.y.size),
    "grid": [int(sol.x.size), int(sol.y.size)], "timings": dict(sol.timings),
    "iterations": int(sol.iterations), "levels": len(sol.levels), "force": sol.force,
    "rss_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}))
"""

CHILD_BASE = """
import json, resource
import wedgecontact as wc
print(json.dumps({"rss_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}))
"""

CHILD_TABLE1 = """
import hashlib, json, time
import wedgecontact as wc
t0, c0 = time.perf_counter(), time.process_time()
rows = wc.table1()
wall, cpu = time.perf_counter() - t0, time.process_time() - c0
sol = wc.solve(wc.Scene(), h=1 / 32)
digest = hashlib.sha256(sol.pressure.tobytes()).hexdigest()
nums = [[r["problem"], r["compliance"], r["h"], r["force"], r["q"]] for r in rows]
print(json.dumps({"wall": wall, "cpu": cpu, "rows": repr(nums), "pressure_sha256": digest}))
"""


CHILD_LARGE = """
import json, sys, time
import wedgecontact as wc
face, k, a = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
def status(key):
    with open("/proc/self/status") as f:
        return next(int(ln.split()[1]) for ln in f if ln.startswith(key + ":"))
scene = wc.Scene(face=face, compliance=a)
base = status("VmRSS")
t0 = time.perf_counter()
sol = wc.solve(scene, h=1 / k, domain="fixed")
wall = time.perf_counter() - t0
print(json.dumps({"wall": wall, "nodes": int(sol.x.size * sol.y.size),
    "grid": [int(sol.x.size), int(sol.y.size)], "timings": dict(sol.timings),
    "iterations": int(sol.iterations), "force": sol.force,
    "error_estimate": sol.error_estimate, "levels": [list(v) for v in sol.levels],
    "peak_mib": (status("VmHWM") - base) / 1024.0,
    "predicted_mib": wc.operator_bytes(scene, 1 / k, domain="fixed") / 2**20}))
"""

CHILD_TAMAAS = """
import json, math, sys, time
import numpy as np
import tamaas as tm
k = int(sys.argv[1])
def status(key):
    with open("/proc/self/status") as f:
        return next(int(ln.split()[1]) for ln in f if ln.startswith(key + ":"))
tm.set_log_level(tm.LogLevel.error)
h = 1.0 / k
nx, ny = k + 1, 2 * k + 1
base = status("VmRSS")
t0 = time.perf_counter()
model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [nx * h, ny * h], [nx, ny])
model.E, model.nu = 1.0 / math.pi, 0.0
tm.ModelFactory.registerNonPeriodic(model, "dcfft")
x = -0.5 + h * np.arange(nx)
y = -1.0 + h * np.arange(ny)
X, Y = np.meshgrid(x, y, indexing="ij")
surf = np.ascontiguousarray(-0.3 * (X**2 + Y**2))
solver = tm.PolonskyKeerRey(model, surf, 1e-10)
solver.setIntegralOperator("dcfft")
solver.max_iter = 20000
solver.solve(4.0 / (3.0 * math.pi) * math.sqrt(1.0 / 0.6) * 0.05**1.5 / (nx * h * ny * h))
print(json.dumps({"wall": time.perf_counter() - t0, "nodes": nx * ny,
    "peak_mib": (status("VmHWM") - base) / 1024.0}))
"""


def pyplot() -> Any:
    """matplotlib's pyplot on the Agg backend, or None when it is not installed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def child(code: str, args: List[str], env: Optional[Dict[str, str]] = None) -> Dict[str, Any]:
    out = subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        check=True,
        env=dict(os.environ, **(env or {})),
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def fit(n: Sequence[float], t: Sequence[float]) -> float:
    return float(np.polyfit(np.log(n), np.log(t), 1)[0])


def scale(max_k: int, out: str) -> None:
    ks = [k for k in (16, 32, 64, 128, 256) if k <= max_k]
    base = child(CHILD_BASE, [])["rss_kib"] / 1024.0
    series: Dict[str, List[Dict[str, Any]]] = {}
    for face in FACES:
        rows = []
        for k in ks:
            r = child(CHILD_SOLVE, [face, repr(1.0 / k), "1.0"])
            r["h"] = 1.0 / k
            r["rss_mib"] = r["rss_kib"] / 1024.0 - base
            rows.append(r)
            print(
                f"{face:8} h=1/{k:<4} N={r['nodes']:7d} wall {r['wall']:8.3f} s "
                f"(kernel {r['timings']['kernel']:.3f}, assembly {r['timings']['assembly']:.3f}, "
                f"iteration {r['timings']['iteration']:.3f}; {r['iterations']} it) "
                f"RSS {r['rss_mib']:.0f} MiB",
                file=sys.stderr,
            )
        series[face] = rows
    render(series, base, max_k, out)


def render(series: Dict[str, List[Dict[str, Any]]], base: float, max_k: int, out: str) -> None:
    """Write ``OUT/scale.md``, ``OUT/scale.json`` and ``OUT/scale.png`` from the rows."""
    lines = [
        "# Cost against grid size (bare Table 1 scenes)",
        "",
        "Written by `python3 scripts/bench_scale.py scale "
        f"--max-k {max_k}`: `solve(Scene(face=..., compliance=0), h=h)`, automatic "
        "rectangle, each point a fresh process; the times include the `2 h` and `4 h` "
        "grids of the error estimate (the solver's timings are summed over its grids; "
        "`iterations` is the finest grid's); peak RSS minus that of a "
        f"process that only imports wedgecontact ({base:.0f} MiB). Times are wall "
        "seconds on the shared 2-core machine (noisy: compare exponents, not digits).",
        "",
        "| face | h | nodes N | wall [s] | kernel [s] | assembly [s] | iteration [s] "
        "| iterations | s per iteration | peak RSS [MiB] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for face, rows in series.items():
        for r in rows:
            t = r["timings"]
            per = t["iteration"] / max(r["iterations"], 1)
            lines.append(
                f"| {face} | 1/{round(1 / r['h'])} | {r['nodes']} | {r['wall']:.3g} "
                f"| {t['kernel']:.3g} | {t['assembly']:.3g} | {t['iteration']:.3g} "
                f"| {r['iterations']} | {per:.3g} | {r['rss_mib']:.0f} |"
            )
    lines += [
        "",
        "Fitted exponents `p` of `~ N^p` on the last three grids (in brackets: "
        "between the last two):",
        "",
        "| face | wall | kernel + assembly | iteration | per iteration | iterations | peak RSS |",
        "|---|---|---|---|---|---|---|",
    ]
    for face, rows in series.items():

        def ex(key: Any, rows: List[Dict[str, Any]] = rows) -> str:
            p = [
                fit([r["nodes"] for r in tail], [max(key(r), 1e-6) for r in tail])
                for tail in (rows[-3:], rows[-2:])
            ]
            return f"{p[0]:.2f} ({p[1]:.2f})"

        lines.append(
            f"| {face} | {ex(lambda r: r['wall'])} "
            f"| {ex(lambda r: r['timings']['kernel'] + r['timings']['assembly'])} "
            f"| {ex(lambda r: r['timings']['iteration'])} "
            f"| {ex(lambda r: r['timings']['iteration'] / max(r['iterations'], 1))} "
            f"| {ex(lambda r: r['iterations'])} "
            f"| {ex(lambda r: r['rss_mib'])} |"
        )
    lines.append("")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "scale.md"), "w") as f:
        f.write("\n".join(lines))
    with open(os.path.join(out, "scale.json"), "w") as f:
        json.dump({"baseline_rss_mib": base, "max_k": max_k, "series": series}, f, indent=1)
    print("\n".join(lines))
    plt = pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.4))
    for c, (face, rows) in enumerate(series.items()):
        n = [r["nodes"] for r in rows]
        ax[0].loglog(n, [r["wall"] for r in rows], "o-", color=f"C{c}", label=f"{face}: wall")
        ax[0].loglog(
            n,
            [max(r["timings"]["iteration"], 1e-6) for r in rows],
            "s--",
            color=f"C{c}",
            label=f"{face}: iteration",
        )
        ax[1].loglog(n, [max(r["rss_mib"], 0.1) for r in rows], "o-", color=f"C{c}", label=face)
    for a, yl in zip(ax, ("seconds", "peak RSS above baseline [MiB]")):
        a.set_xlabel("grid nodes N")
        a.set_ylabel(yl)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    ax[0].set_title("bare Table 1 scenes, one grid each", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "scale.png"), dpi=110)


def edge(h: float) -> None:
    """Bare clamped scene near the edge: lam - eps = 0.5, 0.1, 0.01 at fixed h."""
    base = child(CHILD_BASE, [])["rss_kib"] / 1024.0
    print(
        f"Bare clamped Table 1 scene (eps = 0.5) at h = 1/{round(1 / h)}, fresh process per "
        f"point (load average {os.getloadavg()[0]:.1f}):"
    )
    print()
    print(
        "| lam - eps | wall [s] | ratio to lam = 1 | kernel [s] | iteration [s] | peak RSS [MiB] |"
    )
    print("|---|---|---|---|---|---|")
    ref = None
    for gap in (0.5, 0.1, 0.01):
        r = child(CHILD_SOLVE, ["clamped", repr(h), repr(0.5 + gap)])
        ref = ref or r["wall"]
        t = r["timings"]
        print(
            f"| {gap} | {r['wall']:.3g} | {r['wall'] / ref:.1f} | {t['kernel']:.3g} "
            f"| {t['iteration']:.3g} | {r['rss_kib'] / 1024.0 - base:.0f} |"
        )


def large(max_k: int, repeat: int, out: str, tamaas_max_k: int = 512) -> None:
    """The bare clamped scene on the paper's rectangle up to h = 1/max_k, fresh processes."""
    ks = [k for k in (16, 32, 64, 128, 256, 512, 1024, 2048) if k <= max_k]
    rows: List[Dict[str, Any]] = []

    def run(face: str, k: int, a: float, n: int) -> Dict[str, Any]:
        runs = []
        for _ in range(n):
            load0 = os.getloadavg()[0]
            r = child(CHILD_LARGE, [face, str(k), repr(a)])
            r["load"] = [load0, os.getloadavg()[0]]
            runs.append(r)
            print(
                f"{face:8} A={a} h=1/{k:<5} N={r['nodes']:8d} wall {r['wall']:8.2f} s "
                f"(kernel+assembly {r['timings']['kernel'] + r['timings']['assembly']:.2f}, "
                f"iteration {r['timings']['iteration']:.2f}; {r['iterations']} it) "
                f"peak {r['peak_mib']:.0f} MiB (predicted {r['predicted_mib']:.0f}) "
                f"P {r['force']:.10g} load {r['load'][0]:.1f}-{r['load'][1]:.1f}",
                file=sys.stderr,
            )
        best = sorted(runs, key=lambda r: r["wall"])[len(runs) // 2]
        return dict(
            best,
            face=face,
            compliance=a,
            k=k,
            walls=[r["wall"] for r in runs],
            wall=statistics.median(r["wall"] for r in runs),
            peak_mib=statistics.median(r["peak_mib"] for r in runs),
        )

    for k in ks:
        n = repeat if k <= 512 else (min(repeat, 2) if k <= 1024 else 1)
        rows.append(run("clamped", k, 0.0, n))
    extra = [run("clamped", 1024, 0.3, 1), run("free", 1024, 0.0, 1)] if max_k >= 1024 else []
    peer: Dict[str, Any] = {"installed": False, "rows": []}
    if importlib.util.find_spec("tamaas") is None:
        peer["reason"] = "no module named tamaas"
    else:
        peer["installed"] = True
        for k in (k for k in ks if k <= tamaas_max_k):
            load0 = os.getloadavg()[0]
            r = dict(child(CHILD_TAMAAS, [str(k)]), k=k, load=[load0, os.getloadavg()[0]])
            print(
                f"tamaas   h=1/{k:<5} N={r['nodes']:8d} wall {r['wall']:8.2f} s "
                f"peak {r['peak_mib']:.0f} MiB load {r['load'][0]:.1f}-{r['load'][1]:.1f}",
                file=sys.stderr,
            )
            peer["rows"].append(r)
    data = {
        "max_k": max_k,
        "repeat": repeat,
        "cpus": os.cpu_count(),
        "rows": rows,
        "extra": extra,
        "tamaas": peer,
    }
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "scale_large.json"), "w") as f:
        json.dump(data, f, indent=1)
    render_large(data, out)


def render_large(d: Dict[str, Any], out: str) -> None:
    """Write ``OUT/scale_large.md`` and ``OUT/scale_chart.png`` from the rows."""
    rows = d["rows"]
    ref = {r["k"]: r for r in rows}
    lines = [
        "# Millions of nodes: the bare clamped Table 1 scene on the paper's rectangle",
        "",
        f"Written by `python3 scripts/bench_scale.py large --max-k {d['max_k']} "
        f"--repeat {d['repeat']}`: `solve(Scene(face=..., compliance=A), h=h, "
        'domain="fixed")`, each run a fresh process; the wall time includes the `2 h` '
        "and `4 h` grids of the error estimate; peak memory is the process's `VmHWM` "
        "minus its RSS before the solve; `predicted` is `wc.operator_bytes(scene, h, "
        'domain="fixed")`. Medians over the runs listed; load average before and after '
        f"each run on a shared {d['cpus']}-core machine.",
        "",
        "| face | A | h | nodes N | wall [s] (runs) | kernel + assembly [s] | iteration [s] "
        "| iterations | peak [MiB] | predicted [MiB] | P | error estimate | load |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows + d["extra"]:
        t = r["timings"]
        walls = ", ".join(f"{w:.3g}" for w in r["walls"])
        lines.append(
            f"| {r['face']} | {r['compliance']} | 1/{r['k']} | {r['nodes']} | {r['wall']:.3g} "
            f"({walls}) | {t['kernel'] + t['assembly']:.3g} | {t['iteration']:.3g} "
            f"| {r['iterations']} | {r['peak_mib']:.0f} | {r['predicted_mib']:.0f} "
            f"| {r['force']:.10g} | {r['error_estimate']:.2g} "
            f"| {r['load'][0]:.1f}-{r['load'][1]:.1f} |"
        )
    lines.append("")
    if 512 in ref:
        p512 = ref[512]["force"]
        for k in (1024, 2048):
            if k in ref:
                r = ref[k]
                lines.append(
                    f"- h = 1/{k}: |P - P(1/512)| / P = {abs(r['force'] - p512) / p512:.2g}, "
                    f"error estimate at 1/512 {ref[512]['error_estimate']:.2g}."
                )
    tm = d["tamaas"]
    if not tm["installed"]:
        lines.append(f"- Tamaas: not installed on this machine ({tm.get('reason', '')}); skipped.")
    else:
        lines += [
            "",
            "Tamaas in the same run (`PolonskyKeerRey`, non-periodic `dcfft`, the Hertz "
            "half-space on the same grid, one solve, tolerance 1e-10), each a fresh process:",
            "",
            "| h | nodes N | Tamaas wall [s] | peak [MiB] | ours (3 grids) [s] | Tamaas / ours |",
            "|---|---|---|---|---|---|",
        ]
        for r in tm["rows"]:
            ours = ref.get(r["k"])
            ratio = f"{r['wall'] / ours['wall']:.3g}" if ours else "-"
            lines.append(
                f"| 1/{r['k']} | {r['nodes']} | {r['wall']:.3g} | {r['peak_mib']:.0f} "
                f"| {ours['wall']:.3g} | {ratio} |"
                if ours
                else f"| 1/{r['k']} | {r['nodes']} | {r['wall']:.3g} | {r['peak_mib']:.0f} | - | - |"
            )
    lines.append("")
    with open(os.path.join(out, "scale_large.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    plt = pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.4))
    n = np.array([r["nodes"] for r in rows], dtype=float)
    wall = np.array([r["wall"] for r in rows])
    it = np.array([max(r["timings"]["iteration"], 1e-6) for r in rows])
    mem = np.array([max(r["peak_mib"], 0.1) for r in rows])
    ax[0].loglog(n, wall, "o-", label="bare clamped: wall (3 grids)")
    ax[0].loglog(n, it, "s--", label="iteration")
    nlogn = n * np.log(n)
    ax[0].loglog(n, wall[-1] * nlogn / nlogn[-1], "k:", label="N log N (through the last point)")
    ax[1].loglog(n, mem, "o-", label="peak memory (measured)")
    ax[1].loglog(n, [r["predicted_mib"] for r in rows], "x--", label="wc.operator_bytes")
    ax[1].loglog(n, mem[-1] * n / n[-1], "k:", label="N (through the last point)")
    if tm["installed"] and tm["rows"]:
        tn = [r["nodes"] for r in tm["rows"]]
        ax[0].loglog(tn, [r["wall"] for r in tm["rows"]], "^-", label="Tamaas (half-space)")
        ax[1].loglog(tn, [r["peak_mib"] for r in tm["rows"]], "^-", label="Tamaas (half-space)")
    for a, yl in zip(ax, ("seconds", "MiB")):
        a.set_xlabel("grid nodes N")
        a.set_ylabel(yl)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    ax[0].set_title("bare clamped Table 1 scene, fixed h, fresh process", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "scale_chart.png"), dpi=110)


def threads(repeat: int) -> None:
    runs: Dict[str, List[Dict[str, Any]]] = {"1": [], "2": []}
    for _ in range(repeat):
        for n in ("1", "2"):
            runs[n].append(child(CHILD_TABLE1, [], {"RAYON_NUM_THREADS": n}))
    t1 = statistics.median(r["wall"] for r in runs["1"])
    t2 = statistics.median(r["wall"] for r in runs["2"])
    c1 = statistics.median(r["cpu"] for r in runs["1"])
    c2 = statistics.median(r["cpu"] for r in runs["2"])
    load = os.getloadavg()[0]
    keys = ("rows", "pressure_sha256")
    ident = all(r[k] == runs["1"][0][k] for rr in runs.values() for r in rr for k in keys)
    print(
        f"Table 1 (tol 1e-4), medians of {repeat} alternating fresh processes "
        f"(load average {load:.1f} at the end; on a machine with fewer free cores "
        "than threads the wall ratio understates the speed-up, CPU seconds show the overhead):"
    )
    print()
    print("| threads | wall [s] (median) | CPU [s] (median) | all runs, wall |")
    print("|---|---|---|---|")
    for n, t, c in (("1", t1, c1), ("2", t2, c2)):
        walls = ", ".join(f"{r['wall']:.3g}" for r in runs[n])
        print(f"| {n} | {t:.3g} | {c:.3g} | {walls} |")
    print()
    print(
        f"speed-up 1 -> 2 threads: {t1 / t2:.2f}x wall, CPU ratio {c2 / c1:.2f}; "
        f"bit-identical results: {ident}"
    )
    if not ident:
        sys.exit(1)


def pair(base: str, k: int, repeat: int, out: str) -> None:
    """This build against the one under ``base`` at h = 1/k, alternating."""
    runs: Dict[str, List[Dict[str, Any]]] = {"this": [], "base": []}
    for _ in range(repeat):
        for name, env in (("base", {"PYTHONPATH": base}), ("this", {})):
            load0 = os.getloadavg()[0]
            r = child(CHILD_LARGE, ["clamped", str(k), "0.0"], env)
            r["load"] = [load0, os.getloadavg()[0]]
            runs[name].append(r)
            print(
                f"{name:5} h=1/{k} wall {r['wall']:.2f} s peak {r['peak_mib']:.0f} MiB "
                f"P {r['force']:.12g} load {r['load'][0]:.1f}-{r['load'][1]:.1f}",
                file=sys.stderr,
            )
    med = {n: statistics.median(r["wall"] for r in rs) for n, rs in runs.items()}
    mib = {n: statistics.median(r["peak_mib"] for r in rs) for n, rs in runs.items()}
    loads = [x for rs in runs.values() for r in rs for x in r["load"]]
    d = {
        "k": k,
        "repeat": repeat,
        "base": base,
        "runs": runs,
        "wall": med,
        "peak_mib": mib,
        "speedup": med["base"] / med["this"],
        "load": [min(loads), max(loads)],
        "force": {n: [r["force"] for r in rs] for n, rs in runs.items()},
    }
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "scale_pair.json"), "w") as f:
        json.dump(d, f, indent=1)
    dp = abs(d["force"]["this"][0] / d["force"]["base"][0] - 1.0)

    def walls(rs: List[Dict[str, Any]]) -> str:
        return ", ".join(f"{r['wall']:.2f}" for r in rs)

    with open(os.path.join(out, "scale_pair.md"), "w") as f:
        f.write(
            f"# This build against an older one, same run\n\n"
            f"`python3 scripts/bench_scale.py pair --base {base} --k {k} --repeat {repeat}`: "
            f"the bare clamped Table 1 scene at h = 1/{k} on the paper's rectangle, fresh "
            f"processes, alternating. Load average {d['load'][0]:.1f}-{d['load'][1]:.1f} "
            f"(2 cores).\n\n"
            f"| build | median wall (s) | runs (s) | peak (MiB) |\n|---|---:|---|---:|\n"
            + "".join(
                f"| {n} | {med[n]:.2f} | {walls(runs[n])} | {mib[n]:.0f} |\n"
                for n in ("base", "this")
            )
            + f"\nSpeed-up {d['speedup']:.2f}x; `P` differs by {dp:.1e} (relative).\n"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("scale")
    s.add_argument("--max-k", type=int, default=128, help="finest grid 1/h (16..256)")
    s.add_argument("--out", default=os.path.join("docs", "study"))
    s.add_argument("--from-json", help="re-render OUT from a scale.json instead of measuring")
    e = sub.add_parser("edge")
    e.add_argument("--k", type=int, default=16, help="grid 1/h")
    g = sub.add_parser("large")
    g.add_argument("--max-k", type=int, default=2048, help="finest grid 1/h (16..2048)")
    g.add_argument("--repeat", type=int, default=3)
    g.add_argument("--out", default=os.path.join("docs", "study"))
    g.add_argument("--from-json", help="re-render OUT from a scale_large.json")
    g.add_argument(
        "--tamaas-max-k",
        type=int,
        default=512,
        help="Tamaas's finest grid (its solve took 11 s at 1/256 and grows faster than N)",
    )
    pa = sub.add_parser("pair")
    pa.add_argument("--base", required=True, help="directory put first on PYTHONPATH")
    pa.add_argument("--k", type=int, default=1024)
    pa.add_argument("--repeat", type=int, default=2)
    pa.add_argument("--out", default=os.path.join("docs", "study"))
    t = sub.add_parser("threads")
    t.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    if args.cmd == "scale":
        if args.from_json:
            with open(args.from_json) as f:
                d = json.load(f)
            render(d["series"], d["baseline_rss_mib"], d.get("max_k", args.max_k), args.out)
        else:
            scale(args.max_k, args.out)
    elif args.cmd == "large":
        if args.from_json:
            with open(args.from_json) as f:
                render_large(json.load(f), args.out)
        else:
            large(args.max_k, args.repeat, args.out, args.tamaas_max_k)
    elif args.cmd == "edge":
        edge(1.0 / args.k)
    elif args.cmd == "pair":
        pair(args.base, args.k, args.repeat, args.out)
    else:
        threads(args.repeat)


if __name__ == "__main__":
    main()
