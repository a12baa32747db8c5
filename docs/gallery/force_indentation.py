"""Force-indentation curves
`curve` solves one scene at many loads, each point warm-started from the last:
the bare wedge follows Hertz's `P ~ delta^(3/2)`, a coating makes it softer and
changes the exponent.
"""

import matplotlib.pyplot as plt
import numpy as np

import wedgecontact as wc

deltas = np.linspace(0.01, 0.05, 5)
fig, ax = plt.subplots(figsize=(6, 4))
for compliance in (0.0, 0.3, 0.5):
    c = wc.curve(wc.Scene(face="free", compliance=compliance), deltas=deltas, h=1 / 8)
    slope = np.polyfit(np.log(deltas), np.log(c.force), 1)[0]
    ax.loglog(deltas, c.force, "o-", label=f"A = {compliance:g}: P ~ delta^{slope:.2f}")
    print(f"A = {compliance:g}: P = {np.array2string(c.force, precision=5)}, exponent {slope:.3f}")
ax.set_xlabel("indentation delta")
ax.set_ylabel("force P")
ax.legend()
fig.tight_layout()
