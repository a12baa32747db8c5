"""Stability of the methods at thin apertures: writes OUT/stability_thin.md.

    python scripts/study_thin.py [--out docs/study] [--quick]

The full run (B at alpha 0.1, 0.2; C at 0.2, 0.3) takes minutes; --quick
runs one case on two cells. See ``wedgecontact.study.thin_sections``.
"""

import argparse
import sys

from wedgecontact.study import thin_sections


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="docs/study", help="output directory (default docs/study)")
    p.add_argument("--quick", action="store_true", help="one case, two cells")
    args = p.parse_args()
    res = thin_sections.main(out=args.out, quick=args.quick)
    n = sum(len(c["cells"]) for c in res["cases"])
    print(f"wrote {args.out}/stability_thin.md ({len(res['cases'])} cases, {n} cells)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
