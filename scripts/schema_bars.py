"""Issue 20's schema bars, counted over the sources (run: python3 scripts/schema_bars.py).

- ``tol_default``: the default tolerance ``1e-4`` written in ``python/wedgecontact``
  (outside ``study/``) and in ``crates/py/src``.
- ``scene_fields_quoted``: the serde field names of ``Scene`` and ``Load``'s
  variants (read from the Rust structs) written as quoted strings in
  ``python/wedgecontact`` outside ``study/`` (the issue's measure); also
  reported, ``physical_fields_quoted`` with ``PhysicalScene``'s keys added.
- ``py_import``: ``py.import`` in the binding.

``--check`` fails unless the bars hold (tol at most 2 on the Python side, field
names at most 30, no ``py.import``); ``tests/test_schema.py`` runs it.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BARS = {"tol_default_python": 2, "scene_fields_quoted": 30, "py_import": 0}


def _block(src: str, head: str) -> str:
    """The text of the braces that follow ``head`` (a struct or enum)."""
    i = src.index(head)
    i = src.index("{", i)
    depth, j = 0, i
    while True:
        if src[j] == "{":
            depth += 1
        elif src[j] == "}":
            depth -= 1
            if depth == 0:
                return src[i + 1 : j]
        j += 1


def _serde_names(block: str) -> set[str]:
    """Field names of a struct/enum body, serde renames applied."""
    names = set()
    rename = None
    for line in block.splitlines():
        m = re.search(r'rename\s*=\s*"(\w+)"', line)
        if m:
            rename = m.group(1)
        m = re.match(r"\s*(?:pub\s+)?(\w+)\s*:\s*\S", line)
        if m and not line.strip().startswith(("//", "#")):
            names.add(rename or m.group(1))
            rename = None
    return names


def scene_field_names(heads=("pub struct Scene {", "pub enum Load {")) -> set[str]:
    names: set[str] = set()
    for path in sorted((ROOT / "crates/solver/src").rglob("*.rs")):
        src = path.read_text(encoding="utf-8")
        for head in heads:
            if head in src:
                names |= _serde_names(_block(src, head))
    return names


def python_files() -> list[pathlib.Path]:
    pkg = ROOT / "python/wedgecontact"
    return [p for p in sorted(pkg.rglob("*.py")) if "study" not in p.relative_to(pkg).parts]


def _quoted(names: set[str]) -> re.Pattern[str]:
    return re.compile(r"""(["'])(%s)\1""" % "|".join(sorted(names)))


def measure() -> dict[str, int]:
    names = scene_field_names()
    quoted = _quoted(names)
    physical = _quoted(names | scene_field_names(("pub struct PhysicalScene {",)))
    tol = re.compile(r"\b1e-4\b")
    py_tol = py_fields = py_physical = 0
    for p in python_files():
        text = p.read_text(encoding="utf-8")
        py_tol += len(tol.findall(text))
        py_fields += len(quoted.findall(text))
        py_physical += len(physical.findall(text))
    rs = [p.read_text(encoding="utf-8") for p in sorted((ROOT / "crates/py/src").rglob("*.rs"))]
    return {
        "tol_default_python": py_tol,
        "tol_default_binding": sum(len(tol.findall(t)) for t in rs),
        "scene_fields_quoted": py_fields,
        "physical_fields_quoted": py_physical,
        "py_import": sum(len(re.findall(r"\bpy\s*\.import\(", t)) for t in rs),
        "scene_field_names": len(names),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 when a bar is missed")
    ap.add_argument("--root", help="measure another checkout (e.g. the main branch)")
    args = ap.parse_args()
    if args.root:
        global ROOT
        ROOT = pathlib.Path(args.root).resolve()
    m = measure()
    print(json.dumps(m, indent=1))
    missed = [k for k, bar in BARS.items() if m[k] > bar]
    if args.check and missed:
        print(f"bars missed: {', '.join(missed)} (bars: {BARS})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
