"""A coating fit with error bars
A synthetic measured curve (the model at A = 0.4, beta = 0.45, with 1 % noise)
and the coating identified from it, with the standard errors of `A` and `beta`.
"""

import numpy as np

import wedgecontact as wc

truth = wc.Scene(face="sliding", compliance=0.4, beta=0.45)
deltas = np.linspace(0.02, 0.05, 6)
rng = np.random.default_rng(1)
forces = wc.curve(truth, deltas=deltas, h=1 / 8).force * (1 + 0.01 * rng.standard_normal(6))
fit = wc.fit_coating(truth.replace(compliance=0.3, beta=0.4), deltas, forces, h=1 / 8)
print(f"A    = {fit.compliance:.4f} +- {fit.stderr[0]:.4f}   (true 0.4)")
print(f"beta = {fit.beta:.4f} +- {fit.stderr[1]:.4f}   (true 0.45)")
print("residuals ln(P_fit / P_data):", np.array2string(fit.residuals, precision=4))
fit.plot()
