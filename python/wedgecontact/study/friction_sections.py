"""Study section (issue 23): sliding friction perpendicular to the edge.

``P``, ``H`` and the pressure's shift against the friction coefficient
``mu in [0, 0.6]`` for the wedges whose tangential-load kernel ``L_*`` is
derived and verified (Problem A at 90 degrees, near the edge, ``lam = 1``, and
the half-space), both directions of sliding, on the paper's Table 1 scene
(coated ``A = 0.3`` and bare). Faces B and C at 90 degrees have no verified
``L_*`` and are refused by the solver; the section records that.

``python -m wedgecontact.study.friction_sections --out docs/study`` writes
``friction.json`` and ``friction.png``.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
from typing import Any, Dict, List

MUS = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
H = 1.0 / 32.0


def _case(face: str, lam: float, compliance: float, mu: float, motion: str) -> Dict[str, Any]:
    import wedgecontact as wc

    scene = wc.Scene(face=face, lam=lam, compliance=compliance, friction=mu, motion=motion)
    sol = wc.solve(scene, h=H)
    nx = len(sol.x)
    row = sol.pressure.reshape(len(sol.y), nx)[len(sol.y) // 2]
    peak = float(sol.x[int(row.argmax())])
    mid = 0.0 if math.isinf(lam) else lam
    return {
        "face": face,
        "lam": "inf" if math.isinf(lam) else lam,
        "compliance": compliance,
        "mu": mu,
        "motion": motion,
        "force": float(sol.force),
        "tangential_force": float(sol.tangential_force),
        "center_shift": float(sol.center - mid),
        "peak_x": peak,
        "h": float(sol.h),
    }


def run() -> Dict[str, Any]:
    import wedgecontact as wc

    rows: List[Dict[str, Any]] = []
    for face, lam in (("sliding", 1.0), ("sliding", math.inf)):
        for compliance in (0.3, 0.0):
            for motion in ("away", "toward"):
                for mu in MUS:
                    rows.append(_case(face, lam, compliance, mu, motion))
    refused = {}
    for face in ("clamped", "free"):
        try:
            wc.solve(wc.Scene(face=face, friction=0.1), h=0.125)
            refused[face] = "solved"
        except ValueError as exc:
            refused[face] = str(exc)
    return {"h": H, "mus": MUS, "rows": rows, "refused": refused}


def plot(data: Dict[str, Any], path: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for (lam, compliance), style in {
        (1.0, 0.3): "-",
        (1.0, 0.0): "--",
        ("inf", 0.3): ":",
        ("inf", 0.0): "-.",
    }.items():
        for motion, color in (("away", "C0"), ("toward", "C3")):
            rs = [
                r
                for r in data["rows"]
                if r["lam"] == lam and r["compliance"] == compliance and r["motion"] == motion
            ]
            rs.sort(key=lambda r: r["mu"])
            p0 = rs[0]["force"]
            mus = [r["mu"] for r in rs]
            label = f"lam={lam}, A={compliance}, {motion}"
            axes[0].plot(mus, [r["force"] / p0 for r in rs], style, color=color, label=label)
            axes[1].plot(mus, [r["center_shift"] for r in rs], style, color=color, label=label)
    axes[0].set_xlabel("friction coefficient mu")
    axes[0].set_ylabel("P(mu) / P(0) at fixed delta")
    axes[1].set_xlabel("friction coefficient mu")
    axes[1].set_ylabel("(H - a) / b: centre shift (negative: toward the edge)")
    axes[1].legend(fontsize=7)
    fig.suptitle("Problem A at 90 deg (lam = 1) and the half-space, Table 1 scene, h = 1/32")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    out = pathlib.Path(args.out)
    data = run()
    (out / "friction.json").write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    plot(data, out / "friction.png")


if __name__ == "__main__":
    main()
