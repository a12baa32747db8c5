"""Fail on import cycles between the files of each crate's src/, and on Rust files over 800 lines.

A file's module path comes from its place (a/b.rs or a/b/mod.rs -> a::b). Every `crate::`, `super::`
and `self::` path in a file (its `#[cfg(test)]` module excluded) is resolved to the file of the
longest module path it names, following `pub use` re-exports (so `crate::Scene` counts as an edge to
the file that defines `Scene`, not to lib.rs). Edges from a parent module (lib.rs, mod.rs) to its own
children are dropped: they are the facade's re-exports. Exit status 1 when any cycle or long file
is found. Usage: check_cycles.py [CRATE_SRC_DIR ...] (default: crates/*/src).
"""

from __future__ import annotations

import re
import sys
from collections import defaultdict
from pathlib import Path

MAX_LINES = 800

Mod = tuple[str, ...]


def modules(src: Path) -> dict[Mod, Path]:
    mods: dict[Mod, Path] = {}
    for path in sorted(src.rglob("*.rs")):
        rel = path.relative_to(src).with_suffix("").parts
        if rel[-1] in ("mod", "lib", "main"):
            rel = rel[:-1]
        mods[tuple(rel)] = path
    return mods


def body(path: Path) -> str:
    """The file without its test module and comments."""
    text = path.read_text(encoding="utf-8")
    text = re.split(r"#\[cfg\(test\)\]\s*(?:pub\s+)?mod\s+\w+", text)[0]
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(re.sub(r"//.*", "", line) for line in text.splitlines())


def expand(tree: str) -> list[str]:
    """`a::{b, c::{d, e as f}}` -> ['a::b', 'a::c::d', 'a::c::e'] (aliases dropped)."""
    tree = re.sub(r"\s+", "", tree)
    brace = tree.find("{")
    if brace < 0:
        return [re.sub(r"as\w+$", "", tree.split(" as ")[0])] if tree else []
    prefix, inner = tree[:brace], tree[brace + 1 : tree.rindex("}")]
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(inner):
        depth += ch == "{"
        depth -= ch == "}"
        if ch == "," and depth == 0:
            parts.append(inner[start:i])
            start = i + 1
    parts.append(inner[start:])
    return [prefix + q for p in parts if p for q in expand(p)]


def absolute(path: str, here: Mod) -> Mod | None:
    """A `crate::`/`super::`/`self::` path as a module path from the crate root."""
    segs = [s for s in path.split("::") if s]
    if not segs:
        return None
    if segs[0] == "crate":
        base: list[str] = []
    elif segs[0] in ("super", "self"):
        base = list(here)
        while segs and segs[0] in ("super", "self"):
            if segs.pop(0) == "super":
                if not base:
                    return None
                base.pop()
        return tuple(base + segs)
    else:
        return None
    return tuple(base + segs[1:])


def uses(text: str, here: Mod) -> tuple[set[Mod], dict[str, Mod]]:
    """The paths a file names, and the names it re-exports (`pub use`) with their targets."""
    out: set[Mod] = set()
    reexports: dict[str, Mod] = {}
    for m in re.finditer(r"\b(pub(?:\([^)]*\))?\s+)?use\s+([^;]+);", text):
        for p in expand(m.group(2)):
            alias = re.search(r"\bas\s*(\w+)$", p)
            clean = re.sub(r"\s*\bas\s*\w+$", "", p)
            first = clean.split("::")[0]
            if first not in ("crate", "super", "self"):
                # a child module of this one (`pub use driver::Outcome`)
                clean = "self::" + clean
            a = absolute(clean, here)
            if a is None:
                continue
            out.add(a)
            if m.group(1) and a[-1] != "*":
                reexports[alias.group(1) if alias else a[-1]] = a
    for m in re.finditer(r"\b((?:crate|super|self)(?:::\w+)+)", text):
        a = absolute(m.group(1), here)
        if a is not None:
            out.add(a)
    return out, reexports


def graph(src: Path) -> tuple[dict[Mod, Path], dict[Mod, set[Mod]]]:
    mods = modules(src)
    named: dict[Mod, set[Mod]] = {}
    reexp: dict[Mod, dict[str, Mod]] = {}
    for mod, path in mods.items():
        named[mod], reexp[mod] = uses(body(path), mod)

    def resolve(p: Mod, depth: int = 0) -> Mod | None:
        for k in range(len(p), -1, -1):
            if p[:k] in mods:
                rest = p[k:]
                target = reexp[p[:k]].get(rest[0]) if rest else None
                if target is not None and depth < 20 and target != p:
                    return resolve(target + rest[1:], depth + 1)
                return p[:k]
        return None

    g: dict[Mod, set[Mod]] = defaultdict(set)
    for mod in mods:
        for p in named[mod]:
            t = resolve(p)
            if t is None or t == mod:
                continue
            if t[: len(mod)] == mod:
                continue  # a parent naming its own child: the facade's re-export
            g[mod].add(t)
    return mods, g


def cycles(nodes: list[Mod], g: dict[Mod, set[Mod]]) -> list[list[Mod]]:
    """Strongly connected components of more than one file (Tarjan, iterative)."""
    index: dict[Mod, int] = {}
    low: dict[Mod, int] = {}
    stack: list[Mod] = []
    on: set[Mod] = set()
    out: list[list[Mod]] = []
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(sorted(g[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(g[w]))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


def name(m: Mod) -> str:
    return "::".join(m) or "lib"


def check(srcs: list[Path]) -> list[str]:
    problems = []
    for src in srcs:
        mods, g = graph(src)
        for comp in cycles(list(mods), g):
            inside = set(comp)
            edges = sorted(f"{name(a)} -> {name(b)}" for a in comp for b in g[a] if b in inside)
            problems.append(
                f"{src}: import cycle of {len(comp)} files: "
                + ", ".join(name(c) for c in comp)
                + "\n    edges: "
                + "; ".join(edges)
            )
        for path in mods.values():
            n = len(path.read_text(encoding="utf-8").splitlines())
            if n > MAX_LINES:
                problems.append(f"{path}: {n} lines (at most {MAX_LINES})")
    return problems


def main(argv: list[str]) -> int:
    root = Path(__file__).resolve().parent.parent
    srcs = [Path(a) for a in argv] or sorted(root.glob("crates/*/src"))
    problems = check(srcs)
    for p in problems:
        print(p)
    print(f"check_cycles: {len(problems)} problem(s) in {len(srcs)} crate(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
