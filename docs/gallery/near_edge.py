"""Near the edge
The bare punch on a clamped wedge moved towards the edge, `lam -> eps`: the
rectangle's side approaches the edge, the clamped face stiffens the contact and
the pressure leans away from it.
"""

import matplotlib.pyplot as plt

import wedgecontact as wc

fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
gaps = [0.5, 0.2, 0.05, 0.01]
forces = []
for gap in gaps:
    sol = wc.solve(wc.Scene(face="clamped", compliance=0.0, lam=0.5 + gap), h=1 / 16)
    forces.append(sol.force)
    j = len(sol.y) // 2
    left.plot(sol.x, sol.pressure[j] * 1e3, marker=".", label=f"lam - eps = {gap:g}")
    print(f"lam - eps = {gap:<5g} P * 1e3 = {sol.force * 1e3:.4f}, centre H/b = {sol.center:.4f}")
left.set_xlabel("x (the edge is at x = -lam)")
left.set_ylabel("q(x, 0) * 1e3")
left.legend()
right.semilogx(gaps, [f * 1e3 for f in forces], "o-")
right.set_xlabel("lam - eps")
right.set_ylabel("P * 1e3")
fig.tight_layout()
