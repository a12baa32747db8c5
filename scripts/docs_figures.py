"""Measured figures of the README and the documentation, read from generated files.

No page types a measured number: a docs page writes ``{{ fig.NAME }}`` (filled by
the mkdocs hook ``scripts/mkdocs_hooks.py``; an unknown name fails the build) and
the README writes ``<!--fig:NAME-->value<!--/fig-->`` (checked by
``tests/test_docs_figures.py``). Each NAME below is computed from a committed file
that a script writes:

- ``docs/study/honesty.json``   ``python3 scripts/honesty.py run``
- ``docs/study/summary.json``   ``python -m wedgecontact.study --out docs/study``
- ``docs/study/scale.json``     ``python3 scripts/bench_scale.py scale --max-k 256``
- ``docs/study/table1.json``    ``wedgecontact table1 --json > docs/study/table1.json``
- ``docs/study/scale_large.json`` ``python3 scripts/bench_scale.py large --max-k 2048``
- ``docs/study/scale_pair.json`` ``python3 scripts/bench_scale.py pair --base DIR --k 1024``
- ``docs/study/bessel_batch.json`` ``python3 scripts/bench_bessel.py --json docs/study/bessel_batch.json``
- ``docs/study/friction.json``  ``python -m wedgecontact.study.friction_sections --out docs/study``
- ``docs/study/table1_tol.json`` ``python3 scripts/bench_table1.py --tol 1e-5``

``python3 scripts/docs_figures.py`` prints every figure; ``--update-readme`` rewrites
the README's marked values from the files (run it after regenerating one).
"""

from __future__ import annotations

import json
import math
import pathlib
import re
import sys
from typing import Any, Callable, Dict, List

ROOT = pathlib.Path(__file__).resolve().parents[1]
STUDY = ROOT / "docs" / "study"
README_FIG = re.compile(r"<!--fig:([a-z0-9_]+)-->(.*?)<!--/fig-->")


def _load(name: str) -> Any:
    return json.loads((STUDY / name).read_text(encoding="utf-8"))


def g2(v: float) -> str:
    """Two significant digits, as the generated tables print them."""
    return f"{v:.2g}"


def g3(v: float) -> str:
    return f"{v:.3g}"


def frac(h: float) -> str:
    """A grid spacing ``1/2^k`` as ``1/N``."""
    n = round(1 / h)
    return f"1/{n}" if math.isclose(1 / n, h, rel_tol=1e-12) else f"{h:g}"


def _honesty() -> Dict[str, str]:
    rows: List[Dict[str, Any]] = _load("honesty.json")
    solved = [r for r in rows if r["outcome"] == "solved"]
    out = {
        "honesty_cases": str(len(rows)),
        "honesty_solved": str(len(solved)),
        "honesty_ok": str(sum(1 for r in rows if r.get("ok"))),
        "honesty_scenes": str(len({r["scene"] for r in rows})),
        "honesty_worst_actual_over_tol": g2(max(r["actual_over_tol"] for r in solved)),
        "honesty_worst_estimate_over_actual": g2(min(r["estimate_over_actual"] for r in solved)),
        "honesty_unsolved": str(len(rows) - len(solved)),
    }
    # The bare flat circle on the half-space at each of its tolerances: h and wall time.
    flat = [r for r in rows if r["scene"] == "half-space flat circle 0.3" and r in solved]
    for r in sorted(flat, key=lambda r: -r["tol"]):
        key = f"{r['tol']:.0e}".replace("-0", "m").replace("-", "m")
        out[f"flat_tol_{key}_h"] = frac(r["h"])
        out[f"flat_tol_{key}_s"] = g2(r["seconds"])
    return out


def _summary() -> Dict[str, str]:
    s = _load("summary.json")
    rows = {r["method"]: r for r in s["bessel"]["rows"]}
    ours = rows["wedgecontact.bessel_k_imag"]
    flint = next(r for m, r in rows.items() if m.startswith("python-flint"))
    mp = next(r for m, r in rows.items() if m.startswith("mpmath"))
    contact = s["contact"]["panels"]
    return {
        "bessel_points": str(s["bessel"]["points"]),
        "bessel_us": g3(ours["seconds_per_value"] * 1e6),
        "bessel_max_error": f"{ours['max_error']:.1e}",
        "bessel_flint_us": g3(flint["seconds_per_value"] * 1e6),
        "bessel_flint_ratio": f"{flint['seconds_per_value'] / ours['seconds_per_value']:.0f}",
        "bessel_mpmath_ratio": f"{mp['seconds_per_value'] / ours['seconds_per_value']:.0f}",
        "bessel_map_points": str(s["bessel"]["map_points"]),
        "bessel_map_max_error": f"{s['bessel']['map']['ours']['max_error']:.1e}",
        "contact_gain_coated": f"{contact['coated (A = 0.3)']['gain_at_1s']:.0f}",
        "contact_gain_bare": f"{contact['bare (A = 0)']['gain_at_1s']:.0f}",
        "tamaas_ratio_equal_error": f"{s['tamaas']['median_ratio_equal_error']:.2g}",
        "study_seconds": f"{s['meta']['seconds']:.0f}",
        "study_load": str(s["meta"]["load"]),
    }


def _bessel_batch() -> Dict[str, str]:
    s = _load("bessel_batch.json")
    b = s["batch"]
    rows = {r["method"]: r for r in s["rows"]}
    flint = next(r for m, r in rows.items() if m.startswith("python-flint"))
    return {
        "bessel_batch_points": f"{b['points']:,}".replace(",", " "),
        "bessel_batch_us": g3(b["seconds_per_value"] * 1e6),
        "bessel_batch_flint_us": g3(flint["seconds_per_value"] * 1e6),
        "bessel_batch_flint_ratio": f"{b['flint_ratio']:.0f}",
        "bessel_batch_best_us": g3(b["best_seconds_per_value"] * 1e6),
        "bessel_batch_flint_ratio_best": f"{b['flint_ratio_best']:.0f}",
        "bessel_batch_load": f"{s['load_before'][0]:.1f}-{s['load_after'][0]:.1f}",
        "bessel_batch_cpu_us": g3(b["cpu_seconds_per_value"] * 1e6),
        "bessel_batch_flint_ratio_cpu": f"{b['flint_ratio_cpu']:.0f}",
        "bessel_batch_threads": str(s["threads"]),
    }


def _scale() -> Dict[str, str]:
    s = _load("scale.json")
    out: Dict[str, str] = {}
    for face, rows in s["series"].items():
        last = max(rows, key=lambda r: r["nodes"])
        out[f"scale_{face}_nodes"] = f"{last['nodes']:,}".replace(",", " ")
        out[f"scale_{face}_h"] = frac(last["h"])
        out[f"scale_{face}_s"] = g3(last["wall"])
        out[f"scale_{face}_rss_mib"] = f"{last['rss_mib']:.0f}"
        out[f"scale_{face}_iterations"] = str(last["iterations"])
    return out


def _scale_large() -> Dict[str, str]:
    d = _load("scale_large.json")
    out: Dict[str, str] = {}
    by_k = {r["k"]: r for r in d["rows"]}
    p512 = by_k[512]["force"] if 512 in by_k else math.nan
    for r in d["rows"]:
        k = r["k"]
        out[f"large_{k}_nodes"] = f"{r['nodes']:,}".replace(",", " ")
        out[f"large_{k}_s"] = g3(r["wall"])
        out[f"large_{k}_mib"] = f"{r['peak_mib']:.0f}"
        out[f"large_{k}_predicted_mib"] = f"{r['predicted_mib']:.0f}"
        out[f"large_{k}_iterations"] = str(r["iterations"])
        out[f"large_{k}_load"] = f"{r['load'][0]:.1f}-{r['load'][1]:.1f}"
        out[f"large_{k}_dp_512"] = f"{abs(r['force'] - p512) / p512:.1g}"
    for r in d["extra"]:
        name = f"large_{r['face']}_{r['compliance']:g}".replace(".", "")
        out[f"{name}_s"] = g3(r["wall"])
        out[f"{name}_mib"] = f"{r['peak_mib']:.0f}"
        out[f"{name}_iterations"] = str(r["iterations"])
    tm = d["tamaas"]
    if tm["installed"] and tm["rows"]:
        last = max(tm["rows"], key=lambda r: r["k"])
        ours = by_k[last["k"]]
        out["large_tamaas"] = (
            f"at h = 1/{last['k']} ({last['nodes']:,} nodes) Tamaas's Hertz half-space took "
            f"{g3(last['wall'])} s against our {g3(ours['wall'])} s for the wedge "
            f"({g3(last['wall'] / ours['wall'])}x)"
        ).replace(",", " ")
    else:
        out["large_tamaas"] = "not installed (skipped)"
    return out


def _scale_pair() -> Dict[str, str]:
    d = _load("scale_pair.json")
    return {
        "pair_k": str(d["k"]),
        "pair_this_s": g3(d["wall"]["this"]),
        "pair_base_s": g3(d["wall"]["base"]),
        "pair_speedup": f"{d['speedup']:.1f}",
        "pair_load": f"{d['load'][0]:.1f}-{d['load'][1]:.1f}",
    }


def _table1_tol() -> Dict[str, str]:
    d = _load("table1_tol.json")
    runs = d["runs"]
    rows = runs[-1]["rows"]
    bare = [r for r in rows if r["compliance"] == 0.0]
    return {
        "table1_tol": f"{d['tol']:.0e}",
        "table1_tol_s": g3(d["median_wall"]),
        "table1_tol_runs": str(len(runs)),
        "table1_tol_load": ", ".join(f"{r['load_before']:.1f}" for r in runs),
        "table1_tol_worst": f"{max(r['error_estimate'] for r in rows):.1e}",
        "table1_tol_bare_h": frac(min(r["h"] for r in bare)),
    }


def _dp(row: Dict[str, Any]) -> float:
    """Relative difference of our P from the paper's."""
    return float(row["force"] / row["paper_force"] - 1.0)


def _table1() -> Dict[str, str]:
    rows = _load("table1.json")
    rel = [abs(_dp(r)) for r in rows]
    coated = [abs(_dp(r)) for r in rows if r["compliance"] > 0]
    return {
        "table1_rows": str(len(rows)),
        "table1_max_dp_percent": f"{100 * max(rel):.1f}",
        "table1_max_dp_coated_percent": f"{100 * max(coated):.1f}",
    }


def _friction() -> Dict[str, str]:
    """P and the centre shift at mu = 0.6 against mu = 0, bare and coated, near the edge."""
    rows = _load("friction.json")["rows"]

    def pick(lam: Any, a: float, motion: str, mu: float) -> Dict[str, Any]:
        return next(
            r
            for r in rows
            if r["lam"] == lam and r["compliance"] == a and r["motion"] == motion and r["mu"] == mu
        )

    out: Dict[str, str] = {}
    for a, tag in ((0.0, "bare"), (0.3, "coated")):
        for motion in ("away", "toward"):
            p0, p6 = pick(1.0, a, motion, 0.0), pick(1.0, a, motion, 0.6)
            out[f"friction_{tag}_{motion}_dp_percent"] = (
                f"{100 * (p6['force'] / p0['force'] - 1):+.1f}"
            )
            out[f"friction_{tag}_{motion}_shift"] = g2(p6["center_shift"] - p0["center_shift"])
        h0, h6 = pick("inf", a, "away", 0.0), pick("inf", a, "away", 0.6)
        out[f"friction_{tag}_half_space_dp_percent"] = (
            f"{100 * (h6['force'] / h0['force'] - 1):+.2f}"
        )
    return out


def _sources() -> Dict[str, str]:
    """Counts and gates read from committed test sources."""
    import ast

    tree = ast.parse((ROOT / "tests" / "test_bad_input.py").read_text(encoding="utf-8"))
    cases = next(
        len(n.value.elts)
        for n in tree.body
        if isinstance(n, ast.Assign)
        and isinstance(n.targets[0], ast.Name)
        and n.targets[0].id == "CASES"
        and isinstance(n.value, ast.List)
    )
    bessel = (ROOT / "crates" / "kernel" / "tests" / "bessel_reference.rs").read_text(
        encoding="utf-8"
    )
    m = re.search(r"const TARGET: f64 = ([0-9.e-]+);", bessel)
    if m is None:
        raise ValueError("crates/kernel/tests/bessel_reference.rs: no TARGET constant")
    return {"bad_input_cases": str(cases), "bessel_reference_target": m[1]}


SOURCES: List[Callable[[], Dict[str, str]]] = [
    _honesty,
    _summary,
    _bessel_batch,
    _scale,
    _scale_large,
    _scale_pair,
    _table1,
    _table1_tol,
    _friction,
    _sources,
]


def figures() -> Dict[str, str]:
    """Every named figure, as the pages print it."""
    out: Dict[str, str] = {}
    for source in SOURCES:
        out.update(source())
    return out


def table1_markdown() -> str:
    """Table 1 of the paper beside ours, from ``docs/study/table1.json``."""
    rows = _load("table1.json")
    xs = rows[0]["x"]
    head = "| row | " + " | ".join(f"{x:g}" for x in xs) + " | P | dP |"
    lines = [head, "|---" * (len(xs) + 3) + "|"]

    def cell(v: Any, digits: int) -> str:
        return "-" if v is None or v == 0 else f"{v:.{digits}g}"

    for r in rows:
        name = f"{r['problem']} {r['compliance']:g}"
        paper = [cell(v, 3) for v in r["paper_q"]]
        ours = [cell(v, 4) for v in r["q"]]
        lines.append(f"| {name} paper | " + " | ".join(paper) + f" | {r['paper_force']:g} | |")
        lines.append(
            f"| {name} ours | "
            + " | ".join(ours)
            + f" | {r['force']:.4g} | {100 * _dp(r):+.1f} % |"
        )
    return "\n".join(lines)


def readme_mismatches(text: str) -> List[str]:
    """README figures that differ from their generated source (or name none)."""
    known = figures()
    bad = []
    for name, value in README_FIG.findall(text):
        if name not in known:
            bad.append(f"{name}: no such figure")
        elif known[name] != value:
            bad.append(f"{name}: README says {value!r}, the generated file gives {known[name]!r}")
    return bad


def update_readme(path: pathlib.Path = ROOT / "README.md") -> None:
    known = figures()
    text = path.read_text(encoding="utf-8")
    path.write_text(
        README_FIG.sub(lambda m: f"<!--fig:{m[1]}-->{known[m[1]]}<!--/fig-->", text),
        encoding="utf-8",
    )


def main() -> None:
    if sys.argv[1:] == ["--update-readme"]:
        update_readme()
        return
    for name, value in sorted(figures().items()):
        print(f"{name} = {value}")


if __name__ == "__main__":
    main()
