"""Where the friction splitting converges (issue 23): the scan behind the
"How it is solved" paragraph of docs/guide/friction.md.

Solves the Table 1 scene (Problem A at 90 degrees, ``lam = 1``) and the
half-space (``lam = inf``), bare and coated (``A = 0.3``), at ``h = 1/8``, for
``nu`` in {0, 0.2, 0.3, 0.49}, ``mu`` in {0.3, 0.6, 1, 1.5, 2, 3, 5} and both
directions, and writes docs/study/friction_range.json (each case: converged or
the error, the inner iterations) and docs/study/friction_range.md (the largest
``mu`` that converges per row).

Run: ``python scripts/friction_range.py`` (a few seconds; needs the built package).
"""

from __future__ import annotations

import json
import math
import os

import wedgecontact as wc

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "docs", "study")
NUS = [0.0, 0.2, 0.3, 0.49]
MUS = [0.3, 0.6, 1.0, 1.5, 2.0, 3.0, 5.0]


def main() -> None:
    rows = []
    for lam in (1.0, math.inf):
        for compliance in (0.0, 0.3):
            for nu in NUS:
                for motion in ("away", "toward"):
                    for mu in MUS:
                        scene = wc.Scene(
                            lam=lam, compliance=compliance, nu=nu, friction=mu, motion=motion
                        )
                        row = {"lam": "inf" if math.isinf(lam) else lam, "compliance": compliance}
                        row.update({"nu": nu, "motion": motion, "mu": mu})
                        try:
                            sol = wc.solve(scene, h=0.125)
                            row.update({"converged": True, "iterations": sol.iterations})
                        except wc.ConvergenceError as e:
                            row.update({"converged": False, "error": str(e).split(":")[0]})
                        rows.append(row)
    with open(os.path.join(OUT, "friction_range.json"), "w") as f:
        json.dump({"h": 0.125, "rows": rows}, f, indent=1)
        f.write("\n")
    lines = [
        "| scene | A | nu | largest mu converged (away / toward) | first failing mu |",
        "|---|---|---|---|---|",
    ]
    key = lambda r: (r["lam"], r["compliance"], r["nu"])  # noqa: E731
    for k in dict.fromkeys(key(r) for r in rows):
        grp = [r for r in rows if key(r) == k]
        best = []
        for motion in ("away", "toward"):
            ok = [r["mu"] for r in grp if r["motion"] == motion and r["converged"]]
            best.append(max(ok) if ok else "-")
        bad = [r["mu"] for r in grp if not r["converged"]]
        name = "half-space" if k[0] == "inf" else "A, 90 deg, lam = 1"
        lines.append(
            f"| {name} | {k[1]} | {k[2]} | {best[0]} / {best[1]} | {min(bad) if bad else 'none'} |"
        )
    with open(os.path.join(OUT, "friction_range.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
