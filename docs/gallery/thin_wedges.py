"""Thin wedges
The force needed for the Table 1 indentation as the aperture `alpha` of a
clamped wedge closes: the wedge tends to a thin layer on a rigid base and
stiffens sharply (the kernel is computed on apertures down to `ALPHA_MIN`).
"""

import math

import matplotlib.pyplot as plt

import wedgecontact as wc

alphas = [0.3, 0.5, 0.8, 1.2, math.pi / 2]
rows = []
for alpha in alphas:
    sol = wc.solve(wc.Scene(face="clamped", alpha=alpha, compliance=0.3), h=1 / 8)
    rows.append(sol.force)
    print(f"alpha = {alpha:.3f} rad: P * 1e3 = {sol.force * 1e3:.4f}")
fig, ax = plt.subplots(figsize=(5.5, 3.8))
ax.plot(alphas, [p * 1e3 for p in rows], "o-")
ax.set_xlabel("aperture alpha (rad)")
ax.set_ylabel("P * 1e3 (clamped face, A = 0.3)")
fig.tight_layout()
