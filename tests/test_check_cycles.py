"""The import-cycle and file-size check of scripts/check_cycles.py can fail (synthetic crates)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

_SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "check_cycles.py"
_spec = importlib.util.spec_from_file_location("check_cycles", _SCRIPT)
assert _spec is not None and _spec.loader is not None
check_cycles = importlib.util.module_from_spec(_spec)
sys.modules["check_cycles"] = check_cycles
_spec.loader.exec_module(check_cycles)


def _crate(root: Path, files: dict[str, str]) -> Path:
    src = root / "src"
    for rel, text in files.items():
        path = src / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return src


def test_finds_a_cycle_through_a_reexport(tmp_path: Path) -> None:
    # b -> a directly, a -> b through lib's `pub use b::B` and a grouped use tree.
    src = _crate(
        tmp_path,
        {
            "lib.rs": "pub mod a;\npub mod b;\npub use b::B;\n",
            "a.rs": "use crate::{B, b as _};\npub struct A;\n",
            "b.rs": "use crate::a::A;\npub struct B;\n",
        },
    )
    problems = check_cycles.check([src])
    assert len(problems) == 1 and "import cycle of 2 files: a, b" in problems[0]


def test_finds_sibling_cycle_through_super(tmp_path: Path) -> None:
    src = _crate(
        tmp_path,
        {
            "lib.rs": "pub mod m;\n",
            "m/mod.rs": "mod x;\nmod y;\npub use x::X;\n",
            "m/x.rs": "use super::y::Y;\npub struct X;\n",
            "m/y.rs": "pub struct Y;\nfn f() -> super::X { super::X }\n",
        },
    )
    problems = check_cycles.check([src])
    assert len(problems) == 1 and "m::x, m::y" in problems[0]


def test_layered_crate_passes(tmp_path: Path) -> None:
    # Parent -> child (facade re-exports), test modules and comments are not edges.
    src = _crate(
        tmp_path,
        {
            "lib.rs": "pub mod a;\npub mod b;\npub use a::A;\npub use b::B;\n",
            "a.rs": "// use crate::b::B;\npub struct A;\n#[cfg(test)]\nmod tests { use crate::B; }\n",
            "b.rs": "use crate::A;\npub struct B(A);\n",
        },
    )
    assert check_cycles.check([src]) == []


def test_long_file_fails(tmp_path: Path) -> None:
    src = _crate(tmp_path, {"lib.rs": "pub fn f() {}\n" * (check_cycles.MAX_LINES + 1)})
    problems = check_cycles.check([src])
    assert len(problems) == 1 and f"{check_cycles.MAX_LINES + 1} lines" in problems[0]
