"""Issue 19 items 1, 2 and 8 (the RLIMIT_AS test): near the edge and at extreme
scales the library answers with a number or a typed error, never a dead
process or a NaN.

The subprocess runs under a hard address-space limit (``RLIMIT_AS``): an
allocation beyond it aborts the process (SIGABRT, what issue 19 saw at 58 GB),
so exit 0 with the exception's name printed shows that the oversized need was
refused before it was allocated.
"""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import pytest

import wedgecontact as wc

resource = pytest.importorskip("resource")

#: The child's address-space limit: room for Python, numpy, the extension and
#: its threads' stacks, far below what the refused scenes would allocate.
LIMIT = 3 << 30

CHILD = textwrap.dedent(
    """
    import math, resource, sys
    resource.setrlimit(resource.RLIMIT_AS, ({limit}, {limit}))
    import wedgecontact as wc

    def attempt(name, f):
        try:
            f()
        except (MemoryError, ValueError) as e:
            print(name, type(e).__name__, str(e).replace("\\n", " "))
        else:
            print(name, "returned")
        sys.stdout.flush()

    attempt("issue", lambda: wc.solve(
        wc.Scene(face="clamped", compliance=0, lam=0.5 + 1e-9), h=1 / 16))
    attempt("solve", lambda: wc.solve(
        wc.Scene(face="clamped", compliance=0, lam=0.5 + 1e-9), h=1 / 16, domain="fixed"))
    attempt("k_star", lambda: wc.Wedge(math.pi / 2, 0.3, "clamped").k_star(1e-9, 1e-9, 2.0))
    attempt("grid", lambda: wc.Wedge(1.2, 0.3, "free").k_star_grid(
        [1e-9 + i / 16 for i in range(17)], [1e-9], [k / 16 for k in range(33)]))
    """
)


def test_oversized_near_edge_scene_raises_under_rlimit_as() -> None:
    """The paper's rectangle 1e-9 from the edge (``domain="fixed"``; the
    automatic one snaps to the contact at h = 1/16 but not on the estimate's
    coarser grid). Before the fix the first call died with "memory allocation of
    58811643264 bytes failed" (SIGABRT); each must now raise at once."""
    run = subprocess.run(
        [sys.executable, "-c", CHILD.format(limit=LIMIT)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, (run.returncode, run.stdout, run.stderr[-2000:])
    lines = {ln.split(" ", 1)[0]: ln for ln in run.stdout.splitlines()}
    assert set(lines) == {"issue", "solve", "k_star", "grid"}, run.stdout
    # issue 19's own call: the automatic rectangle at h = 1/16 is 1/16 from
    # the edge and solves; its coarser estimate grid would reach the edge and
    # is left out (refused), so it answers without an estimate.
    assert lines["issue"] == "issue returned", lines["issue"]
    assert lines["solve"].startswith("solve ValueError"), lines["solve"]
    assert "lam - eps = 1.000e-9" in lines["solve"] and "GiB" in lines["solve"]
    for name in ("k_star", "grid"):
        assert lines[name].startswith(f"{name} ValueError"), lines[name]
        assert "min(r, x)" in lines[name], lines[name]


def test_near_edge_refusal_names_what_fits() -> None:
    """The message gives the smallest lam - eps that fits at this h, and that
    scene is then accepted by the predictor (its need is within the budget)."""
    with pytest.raises(ValueError, match=r"lam - eps = 1\.000e-9") as info:
        wc.solve(wc.Scene(face="clamped", compliance=0, lam=0.5 + 1e-9), h=1 / 16, domain="fixed")
    text = str(info.value)
    fits = float(text.split("fits from lam - eps = ")[1].split(" ")[0])
    assert 1e-6 < fits < 1e-3, text


@pytest.mark.parametrize("face", ["sliding", "clamped", "free"])
def test_kernel_is_finite_at_extreme_scales(face: str) -> None:
    """Homogeneity: ``K_*(t r, t x, t dz) = K_*(r, x, dz) / t`` from 1e-300 to 1e300."""
    w = wc.Wedge(math.pi / 2, 0.3, face)
    r, x, dz = 0.6, 1.4, 0.5
    one = float(w.k_star(r, x, dz))
    g1 = float(w.green(r, x, dz))
    for t in (1e-299, 1e-200, 1e-20, 1e20, 1e200, 1e299):
        k = float(w.k_star(r * t, x * t, dz * t))
        assert math.isfinite(k) and abs(k * t - one) < 1e-10 / (r + x), (t, k)
        g = float(w.green(r * t, x * t, dz * t))
        assert abs(g * t - g1) < 1e-10 / (r + x), (t, g)
        grid = w.k_star_grid([r * t, x * t], [x * t], [0.0, dz * t])
        assert abs(float(grid[0, 0, 1]) * t - one) < 1e-10 / (r + x), (t, grid)


def test_issue_19_point() -> None:
    k = float(wc.Wedge(math.pi / 2, 0.3, "clamped").k_star(1e-200, 1e-200, 0))
    assert k == pytest.approx(-5.9379395e199, rel=1e-7)


def test_kernel_range_errors_name_the_range() -> None:
    w = wc.Wedge(math.pi / 2, 0.3, "clamped")
    with pytest.raises(ValueError, match=r"1e-300"):
        w.k_star(1e-310, 1.0, 0.0)
    with pytest.raises(ValueError, match=r"min\(r, x\)"):
        w.k_star(1e-250, 1.0, 0.0)
