#!/usr/bin/env python3
"""Cost of scenes near the wedge's edge (issue 19 item 1): wall time and peak
RSS of ``wc.solve(wc.Scene(face=F, compliance=0, lam=0.5 + gap), h=H, domain=D)``, each
in a fresh subprocess (peak RSS from ``/usr/bin/time -v``),
for the three faces and ``lam - eps`` = 1e-3, 1e-5, 1e-7, 1e-9.

    python3 scripts/bench_edge.py [--h 0.0625] [--gaps 1e-3,1e-5,1e-7,1e-9] [--domain fixed]

``domain="fixed"`` (the paper's S, reaching to ``lam - eps`` from the edge) is
the case that grows; the automatic rectangle snaps to the contact.

Prints a markdown table: the outcome (the force, or the typed error), the
seconds and the peak RSS; a refusal shows the need it reported
(``Operator::bytes_for``).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

CHILD = """
import json, sys, wedgecontact as wc
face, gap, h, domain = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
try:
    s = wc.solve(wc.Scene(face=face, compliance=0, lam=0.5 + gap), h=h, domain=domain)
    out = {"outcome": f"P = {s.force:.6e}"}
except (MemoryError, ValueError) as e:
    out = {"outcome": type(e).__name__, "message": str(e)}
print(json.dumps(out))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--h", type=float, default=1 / 16)
    ap.add_argument("--gaps", default="1e-9,1e-7,1e-5,1e-3")
    ap.add_argument("--domain", default="fixed")
    args = ap.parse_args()
    gaps = [float(g) for g in args.gaps.split(",")]
    print(f"load: {os.getloadavg()[0]:.1f}, h = {args.h}, domain = {args.domain}")
    print("| face | lam - eps | outcome | s | peak RSS MiB |")
    print("|---|---|---|---|---|")
    for face in ("sliding", "clamped", "free"):
        for gap in gaps:
            row = timed(face, gap, args.h, args.domain)
            msg = str(row.get("message", ""))
            need = msg.split("needs ")[1].split(",")[0] if "needs " in msg else ""
            outcome = f"{row['outcome']} ({need})" if need else row["outcome"]
            peak = row["peak_mib"]
            peak_s = f"{peak:.0f}" if isinstance(peak, float) else "-"
            print(f"| {face} | {gap:g} | {outcome} | {row['seconds']:.1f} | {peak_s} |")
            sys.stdout.flush()


def timed(face: str, gap: float, h: float, domain: str) -> dict[str, object]:
    """One solve in a fresh process under ``/usr/bin/time -v`` (its peak RSS)."""
    t0 = time.perf_counter()
    p = subprocess.run(
        ["/usr/bin/time", "-v", sys.executable, "-c", CHILD, face, repr(gap), repr(h), domain],
        capture_output=True,
        text=True,
        timeout=900,
    )
    seconds = time.perf_counter() - t0
    row: dict[str, object] = {"face": face, "gap": gap, "seconds": seconds, "peak_mib": None}
    for line in p.stderr.splitlines():
        if "Maximum resident set size" in line:
            row["peak_mib"] = int(line.split(":")[1]) / 1024
    lines = p.stdout.strip().splitlines()
    if lines and lines[-1].startswith("{"):
        row.update(json.loads(lines[-1]))
    else:
        tail = [ln for ln in p.stderr.splitlines() if "Command" not in ln][:2]
        row["outcome"] = f"died: {' '.join(tail)[-160:]}"
    return row


if __name__ == "__main__":
    main()
