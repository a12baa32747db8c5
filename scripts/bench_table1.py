#!/usr/bin/env python3
"""Table 1 of the paper at a tight tolerance, in fresh processes.

    python3 scripts/bench_table1.py [--tol 1e-5] [--repeat 3] [--out docs/study]

Each run is ``wedgecontact table1 --tol TOL --json`` in a fresh child process
(all nine rows: three faces, A = 0, 0.3, 0.5), timed from the parent (the
process's start, import and every solve). Records every run's wall time, the
load average before and after it, and per row the spacing reached, the error
estimate (which must be below ``tol``: the script fails otherwise) and the
solver's own seconds. Writes ``OUT/table1_tol.json`` and ``OUT/table1_tol.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from typing import Any, Dict, List


def run(tol: float) -> Dict[str, Any]:
    exe = shutil.which("wedgecontact")
    cmd = [exe] if exe else [sys.executable, "-m", "wedgecontact"]
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    out = subprocess.run(
        [*cmd, "table1", "--tol", repr(tol), "--json"], capture_output=True, text=True, check=True
    )
    wall = time.perf_counter() - t0
    rows = json.loads(out.stdout)
    rows = rows if isinstance(rows, list) else rows["rows"]
    return {
        "wall": wall,
        "load_before": load0,
        "load_after": os.getloadavg()[0],
        "rows": [
            {
                "face": r["face"],
                "compliance": r["compliance"],
                "force": r["force"],
                "h": r["h"],
                "error_estimate": r["error_estimate"],
                "seconds": r["timings"]["total"],
            }
            for r in rows
        ],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, default=1e-5)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default="docs/study")
    a = ap.parse_args()
    runs: List[Dict[str, Any]] = [run(a.tol) for _ in range(a.repeat)]
    for r in runs:
        worst = max(row["error_estimate"] for row in r["rows"])
        if not worst < a.tol:
            sys.exit(f"an error estimate {worst:.2e} is not below tol = {a.tol:.0e}")
    walls = [r["wall"] for r in runs]
    res = {"tol": a.tol, "median_wall": statistics.median(walls), "runs": runs}
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "table1_tol.json"), "w") as f:
        json.dump(res, f, indent=1)
    last = runs[-1]["rows"]
    lines = [
        f"Table 1, all nine rows at tol = {a.tol:.0e}, fresh process "
        f"(`scripts/bench_table1.py`, {len(runs)} runs)",
        "",
        f"Median wall time {res['median_wall']:.1f} s (runs: "
        + ", ".join(f"{w:.1f}" for w in walls)
        + "; load average before the runs: "
        + ", ".join(f"{r['load_before']:.1f}" for r in runs)
        + ").",
        "",
        "| face | A | P | h | error estimate | solver s |",
        "|---|---|---|---|---|---|",
    ]
    for r in last:
        lines.append(
            f"| {r['face']} | {r['compliance']} | {r['force']:.6f} | 1/{round(1 / r['h'])} "
            f"| {r['error_estimate']:.1e} | {r['seconds']:.2f} |"
        )
    with open(os.path.join(a.out, "table1_tol.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
