"""Write crates/kernel/tests/data/plane_strain.csv: the plane-strain limit of the
wedge kernels (issue 23, check 4) by the Mellin transform.

Each row is ``D(r) - D(1)`` for a line load at ``x = 1`` on the face
``phi = alpha`` (uniform along the edge), ``D`` the 2-D wedge's normal
displacement of the loaded face minus the half-plane's, in the units of the
3-D kernel integrated over ``dz``: the plane-strain limit of
``Int K_* dz`` (load "normal") or ``Int L_* dz`` (load "tangential"), up to a
constant. ``python/wedgecontact/study/plane_strain.py`` has the method; the
kernel crate's test ``plane_strain.rs`` compares every shipped ``L_*`` with the
tangential rows (and checks that the rest are still refused), and
``tests/test_plane_strain.py`` the shipped ``K_*`` with normal rows.

Run: ``python scripts/gen_plane_strain.py`` (about a second).
"""

from __future__ import annotations

import importlib.util
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
# the module needs only numpy: load it by path, without the compiled package
_SPEC = importlib.util.spec_from_file_location(
    "plane_strain", os.path.join(HERE, "..", "python", "wedgecontact", "study", "plane_strain.py")
)
assert _SPEC is not None and _SPEC.loader is not None
_PS = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(_PS)
integrated_difference = _PS.integrated_difference

OUT = os.path.join(HERE, "..", "crates", "kernel", "tests", "data", "plane_strain.csv")

ALPHAS = {
    "sliding": [0.5, 1.0, math.pi / 2, 2.0, 2.5, math.pi],
    "clamped": [0.5, 1.0, math.pi / 2, 2.0, 2.5, math.pi],
    "free": [0.5, 1.0, math.pi / 2, 2.0, 2.5, math.pi, 4.0, 5.5],
}
NUS = [0.0, 0.3, 0.45]
RADII = [0.25, 0.5, 2.0, 4.0]


def main() -> None:
    lines = ["face,alpha,nu,load,r,d"]
    for face, alphas in ALPHAS.items():
        for alpha in alphas:
            for nu in NUS:
                for load in ("normal", "tangential"):
                    for r in RADII:
                        d = integrated_difference(r, 1.0, alpha, nu, face, load)
                        lines.append(f"{face},{alpha!r},{nu!r},{load},{r!r},{d!r}")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {len(lines) - 1} rows to {os.path.relpath(OUT)}")


if __name__ == "__main__":
    main()
