"""Issue 22 item 1: ``wc.operator_bytes(scene, h)`` says what a solve allocates.

Each size runs in a fresh child process: its resident set before the solve
(after the imports) is the baseline, its peak RSS after the solve (``VmHWM``;
``ru_maxrss`` would include the parent's RSS at the fork) minus that is what
the solve allocated and touched; the prediction must be within 10 %
of it. The child runs with glibc's mmap threshold fixed
(``MALLOC_MMAP_THRESHOLD_``): otherwise glibc raises the threshold after
the first frees and keeps freed blocks in its heap, so that RSS exceeds what
is live (measured at h = 1/1024: 427 MiB against 368 MiB with the threshold
fixed; both within the issue's 1 GiB). The default sizes keep the test to a
few seconds; ``WEDGECONTACT_MEMORY_LARGE=1`` adds h = 1/512 and 1/1024 on
the paper's rectangle (half a million and two million nodes).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest

import wedgecontact as wc

pytest.importorskip("resource")

CHILD = textwrap.dedent(
    """
    import json, resource, sys
    import wedgecontact as wc
    face, k, domain, a = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
    scene = wc.Scene(face=face, compliance=a)

    def status_kib(key):
        with open("/proc/self/status") as f:
            return next(int(ln.split()[1]) for ln in f if ln.startswith(key + ":"))

    base = status_kib("VmRSS")
    sol = wc.solve(scene, h=1 / k, domain=domain)
    # The peak of this process's own memory: ru_maxrss would also hold the
    # parent's RSS at the fork (Linux keeps it across exec).
    peak = status_kib("VmHWM")
    assert peak <= resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    # After the solve: the K_* parts are in the cache, so this builds nothing.
    pred = wc.operator_bytes(scene, 1 / k, domain=domain)
    print(json.dumps({"measured": (peak - base) * 1024, "predicted": pred,
                      "nodes": int(sol.x.size * sol.y.size)}))
    """
)

# (face, 1/h, domain, A): bare and coated (Newton holds more than the active set)
SIZES = [("free", 256, "auto", 0.0), ("clamped", 256, "fixed", 0.3), ("clamped", 384, "fixed", 0.0)]
pytestmark = pytest.mark.skipif(
    not os.path.exists("/proc/self/status"), reason="reads VmRSS from /proc"
)
if os.environ.get("WEDGECONTACT_MEMORY_LARGE"):
    SIZES += [("clamped", 512, "fixed", 0.3), ("clamped", 1024, "fixed", 0.0)]


@pytest.mark.parametrize(("face", "k", "domain", "a"), SIZES)
def test_operator_bytes_is_the_peak_rss_of_a_solve(
    face: str, k: int, domain: str, a: float
) -> None:
    run = subprocess.run(
        [sys.executable, "-c", CHILD, face, str(k), domain, repr(a)],
        env=dict(os.environ, MALLOC_MMAP_THRESHOLD_="65536"),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    r = json.loads(run.stdout.strip().splitlines()[-1])
    ratio = r["predicted"] / r["measured"]
    assert 0.9 <= ratio <= 1.1, r


def test_the_prediction_counts_the_factored_part_not_the_dense_bound() -> None:
    # h = 1/1024 on Table 1's rectangle: the dense K_* spectra alone would be
    # 8 nx^2 ny = 17 GB; the grid itself (C_R and the iteration, the int
    # form: the least a grid needs) fits the budget.
    nx, ny = 1025, 2049
    least = wc.operator_bytes(nx, ny)
    assert least < wc.MEMORY_BUDGET < 8 * nx * nx * ny
    with pytest.raises(ValueError, match="no options"):
        wc.operator_bytes(nx, ny, domain="fixed")
    with pytest.raises(ValueError, match=r"\(scene, h\)"):
        wc.operator_bytes("clamped", 0.5)


def test_the_half_space_needs_the_least() -> None:
    scene = wc.Scene(lam=float("inf"), compliance=0.0)
    b = wc.operator_bytes(scene, 1 / 64, domain="fixed")
    assert b == wc.operator_bytes(65, 129) + 16 * (33 * 65 + 17 * 33)
    assert json.dumps(b)  # a plain int
