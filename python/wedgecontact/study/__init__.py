"""Speed against accuracy, and stability where the methods fail.

    python -m wedgecontact.study --out DIR [--quick] [--no-progress]
    wedgecontact study --out DIR [--quick]

Writes PNG charts and ``DIR/summary.md`` (plus ``DIR/summary.json`` with every
figure behind them). ``--quick`` (CI) runs a reduced study in well under two
minutes; the full study takes a few minutes. Sections (each is skipped, with
the reason in the summary, when an optional package is missing):

1. ``bessel_k_imag``: max error vs time per value for ours, the naive integral
   (``_core.bessel_k_imag_naive``), mpmath and python-flint on the points of
   ``scripts/bench_bessel.py`` (reused), and the error map of the naive
   integral over the ``(nu, x)`` plane.
2. ``K_*``: error vs time per value as the kernel tolerance tightens, per face.
3. Contact: relative error of ``P`` (against a Richardson-extrapolated
   reference) vs wall time, every method, ``h = 1/8 ... 1/64``.
4. Stability map over compliance x delta, per face: picard, newton, auto; the
   local contraction factor ``rho`` of Picard at the solution; every auto
   result re-checked by an operator assembled here in numpy.
5. Cost scaling: wall time and memory vs nodes, with fitted exponents.
6. Peers: the half-space Hertz problem against Tamaas (``PolonskyKeerRey``,
   non-periodic ``dcfft`` operator) at equal error in ``P``.

Every number in the summary comes from this run; time measurements are noisy
on a loaded machine, so peers are measured in the same run and medians quoted.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import time
from typing import Any, Dict, Optional, Sequence

import numpy as np

from .. import _core
from .checks import classify, independent_residual, operator_matrix, picard_rho, stability_sweep
from .common import _Progress, hertz_force
from .contact_sections import contact_section, stability_section
from .cost_sections import scaling_section, tamaas_section
from .kernel_sections import bessel_section, kstar_section
from .report import _summary

__all__ = [
    "main",
    "run",
    "operator_matrix",
    "independent_residual",
    "picard_rho",
    "classify",
    "stability_sweep",
    "hertz_force",
]


def _jsonable(v: Any) -> Any:
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.floating, np.integer)):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return _jsonable(dataclasses.asdict(v))
    if isinstance(v, _core.Attempt):  # a Rust class: its serde form
        return _jsonable(v.to_dict())
    return v


SECTIONS = (
    ("bessel", bessel_section, 2),
    ("kstar", kstar_section, 30),
    ("contact", contact_section, 20),
    ("stability", stability_section, 120),
    ("scaling", scaling_section, 14),
    ("tamaas", tamaas_section, 5),
)


def run(
    out: str,
    quick: bool = False,
    progress: bool = True,
    only: Optional[Sequence[str]] = None,
    command: str = "python -m wedgecontact.study",
) -> Dict[str, Any]:
    """Run the study, write the charts, ``summary.md`` and ``summary.json`` into ``out``."""
    os.makedirs(out, exist_ok=True)
    t0 = time.perf_counter()
    chosen = [s for s in SECTIONS if not only or s[0] in only]
    prog = _Progress(sum(s[2] for s in chosen), progress)
    res: Dict[str, Any] = {}
    for name, fn, _ in chosen:
        try:
            res[name] = fn(out, quick, prog)
        except ImportError as e:
            res[name] = {"skipped": f"missing package: {e}"}
    prog.close()
    try:
        load = ", ".join(f"{v:.1f}" for v in os.getloadavg())
    except OSError:
        load = "n/a"
    res["meta"] = {
        "quick": quick,
        "seconds": time.perf_counter() - t0,
        "cpus": os.cpu_count(),
        "load": load,
        "command": command + (" --quick" if quick else ""),
    }
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(_summary(res))
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(_jsonable(res), f, indent=1)
    return res


def main(argv: Optional[Sequence[str]] = None, prog: str = "python -m wedgecontact.study") -> int:
    ap = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n")[0])
    ap.add_argument(
        "--out", required=True, help="output directory (charts, summary.md, summary.json)"
    )
    ap.add_argument("--quick", action="store_true", help="reduced study for CI (under 2 minutes)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument(
        "--only", nargs="*", choices=[s[0] for s in SECTIONS], help="run only these sections"
    )
    args = ap.parse_args(argv)
    res = run(
        args.out, args.quick, not args.no_progress, args.only, command=f"{prog} --out {args.out}"
    )
    print(f"wrote {os.path.join(args.out, 'summary.md')} in {res['meta']['seconds']:.0f} s")
    return 0
