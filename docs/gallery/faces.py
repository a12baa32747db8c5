"""Pressure on the three faces
The Table 1 scene (coated, A = 0.3) on a sliding, a clamped and a free face: the
clamped face stiffens the wedge (more force for the same indentation), the free one
softens it. The edge of the wedge is to the left of each map (x = -lam).
"""

import matplotlib.pyplot as plt

import wedgecontact as wc

fig, axes = plt.subplots(1, 3, figsize=(11, 3.8), sharey=True, constrained_layout=True)
for ax, face in zip(axes, ["sliding", "clamped", "free"]):
    sol = wc.solve(wc.Scene(face=face, compliance=0.3), h=1 / 16)
    im = ax.pcolormesh(sol.x, sol.y, sol.pressure * 1e3, shading="auto", vmax=7)
    ax.set_title(f"{face}: P = {sol.force * 1e3:.3f}e-3")
    ax.set_xlabel("x (edge at x = -1)")
    print(
        f"{face:8s} P * 1e3 = {sol.force * 1e3:.4f}, q(0, 0) * 1e3 = {sol.pressure_at(0, 0) * 1e3:.3f}"
    )
axes[0].set_ylabel("y (along the edge)")
fig.colorbar(im, ax=axes, label="q * 1e3")
