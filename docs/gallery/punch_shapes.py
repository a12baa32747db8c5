"""Punch shapes
Four punches pressed to the same depth into a clamped, coated wedge: the
paraboloid of the paper, a flat circle, a cone and a sphere. The profiles
`q(x, 0)` show the flat punch's rim peaks, softened by the coating.
"""

import matplotlib.pyplot as plt

import wedgecontact as wc

punches = {
    "paraboloid": wc.Punch.paraboloid(0.3, 0.05),
    "flat circle r = 0.25": wc.Punch.flat_circle(0.25),
    "cone slope 0.1": wc.Punch.cone(0.1),
    "sphere R = 2": wc.Punch.sphere(2.0),
}
fig, ax = plt.subplots(figsize=(6, 4))
for name, punch in punches.items():
    sol = wc.solve(wc.Scene(face="clamped", compliance=0.3, delta=0.03, punch=punch), h=1 / 16)
    j = len(sol.y) // 2
    ax.plot(sol.x, sol.pressure[j] * 1e3, marker=".", label=name)
    print(f"{name:22s} P * 1e3 = {sol.force * 1e3:.4f}, contact semi-axes {sol.contact_size}")
ax.set_xlabel("x")
ax.set_ylabel("q(x, 0) * 1e3")
ax.legend()
fig.tight_layout()
