"""Shared helpers of the study: progress bar, timing, fits, figures."""

from __future__ import annotations

import math
import os
import statistics
import sys
import time
from typing import Any, Callable, Optional, Sequence, Tuple

import numpy as np

DPI = 90
PAPER_H = 0.125


# --------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------


class _Progress:
    def __init__(self, total: int, enabled: bool) -> None:
        self.bar = None
        self.n = 0
        self.total = total
        self.enabled = enabled
        if enabled:
            try:
                from tqdm import tqdm  # optional

                self.bar = tqdm(total=total, unit="step", file=sys.stderr)
            except ImportError:
                self.bar = None

    def set(self, label: str) -> None:
        if self.bar is not None:
            self.bar.set_description(label)
        elif self.enabled:
            print(f"[study] {label}", file=sys.stderr, flush=True)

    def tick(self, k: int = 1) -> None:
        self.n += k
        if self.bar is not None:
            self.bar.update(k)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _timed(f: Callable[[], Any], repeat: int) -> Tuple[float, Any]:
    times, out = [], None
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def _richardson(hs: Sequence[float], ps: Sequence[float]) -> Tuple[float, float]:
    """Extrapolated value and observed order from the last three values on halving grids."""
    p1, p2, p3 = ps[-3], ps[-2], ps[-1]
    d1, d2 = p2 - p1, p3 - p2
    order = 2.0
    if d1 * d2 > 0:
        obs = math.log2(d1 / d2)
        if 0.5 <= obs <= 4:
            order = obs
    return p3 + d2 / (2**order - 1), order


def _fit_exponent(n: Sequence[float], t: Sequence[float]) -> float:
    n, t = np.log(np.asarray(n, float)), np.log(np.asarray(t, float))
    return float(np.polyfit(n, t, 1)[0])


def hertz_force(delta: float, a0: float) -> float:
    """Hertz, circular paraboloid ``a0 r^2`` on the half-space, the paper's
    dimensionless units (``Int q / R dS = delta - a0 r^2``, i.e. ``E* = 1/pi``):
    ``P = (4 / (3 pi)) sqrt(R) delta^(3/2)``, ``R = 1 / (2 a0)``."""
    return 4.0 / (3.0 * math.pi) * math.sqrt(1.0 / (2.0 * a0)) * delta**1.5


def _fig(nrows: int = 1, ncols: int = 1, w: float = 6.4, hgt: float = 4.4):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(nrows, ncols, figsize=(w, hgt), dpi=DPI, squeeze=False)
    return plt, fig, ax


def _save(plt, fig, out: str, name: str) -> str:
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return name


def _find_scripts() -> Optional[str]:
    here = os.path.dirname(os.path.abspath(__file__))
    for cand in (
        os.path.join(here, "..", "..", "..", "scripts"),
        os.path.join(os.getcwd(), "scripts"),
    ):
        if os.path.isfile(os.path.join(cand, "bench_bessel.py")):
            return os.path.abspath(cand)
    return None


def _load_script(path: str) -> Any:
    """A script of ``scripts/`` as a module, loaded from its file (``sys.path`` untouched)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(os.path.splitext(os.path.basename(path))[0], path)
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot load {path}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
