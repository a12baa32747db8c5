"""Speed against accuracy
The relative error of `P` against wall time as the grid is refined, for the
coated Table 1 scene, with the solver's own error estimate beside the actual
error (against a finer grid). Times are of this build's machine.
"""

import time

import matplotlib.pyplot as plt

import wedgecontact as wc

scene = wc.Scene(compliance=0.3)
ref = wc.solve(scene, h=1 / 128).force
rows = []
for k in (8, 16, 32, 64):
    t0 = time.perf_counter()
    sol = wc.solve(scene, h=1 / k)
    seconds = time.perf_counter() - t0
    actual = abs(sol.force / ref - 1)
    rows.append((seconds, actual, sol.error_estimate))
    print(f"h = 1/{k:<3d} {seconds:7.3f} s  actual {actual:.2e}  estimate {sol.error_estimate:.2e}")
fig, ax = plt.subplots(figsize=(6, 4))
ax.loglog([r[0] for r in rows], [r[1] for r in rows], "o-", label="actual error (vs h = 1/128)")
ax.loglog([r[0] for r in rows], [r[2] for r in rows], "s--", label="error estimate")
ax.set_xlabel("wall time (s)")
ax.set_ylabel("relative error of P")
ax.legend()
fig.tight_layout()
