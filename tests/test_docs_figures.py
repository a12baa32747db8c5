"""The README's and the docs' measured figures come from the generated files.

The docs pages use ``{{ fig.NAME }}`` placeholders that the mkdocs hook fills from
``scripts/docs_figures.py`` (the build fails on an unknown name); the README marks
each figure as ``<!--fig:NAME-->value<!--/fig-->``; here they are checked against
the generated files, and the pages for figures typed by hand.
"""

import importlib.util
import json
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
SPEC = importlib.util.spec_from_file_location("docs_figures", ROOT / "scripts" / "docs_figures.py")
assert SPEC is not None and SPEC.loader is not None
figs = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(figs)

# Pages whose figures are all generated; history.md is a dated archive (its banner says so).
PAGES = sorted(
    p
    for p in (ROOT / "docs").rglob("*.md")
    if "study" not in p.parts and p.name not in ("history.md", "architecture.md")
)


def test_readme_figures_match_the_generated_files():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    marked = figs.README_FIG.findall(text)
    assert len(marked) >= 5, "the README cites its headline figures through markers"
    assert figs.readme_mismatches(text) == []


def test_a_stale_readme_figure_is_caught():
    known = figs.figures()
    stale = f"<!--fig:honesty_cases-->{int(known['honesty_cases']) + 1}<!--/fig-->"
    assert figs.readme_mismatches(stale) == [
        f"honesty_cases: README says '{int(known['honesty_cases']) + 1}', "
        f"the generated file gives '{known['honesty_cases']}'"
    ]
    assert figs.readme_mismatches("<!--fig:no_such-->1<!--/fig-->") == ["no_such: no such figure"]


def test_figures_follow_the_json():
    """A figure is computed from its file, not stored: recount honesty.json here."""
    rows = json.loads((ROOT / "docs" / "study" / "honesty.json").read_text())
    known = figs.figures()
    assert known["honesty_cases"] == str(len(rows))
    assert known["honesty_solved"] == str(sum(r["outcome"] == "solved" for r in rows))
    worst = max(r["actual_over_tol"] for r in rows if r["outcome"] == "solved")
    assert known["honesty_worst_actual_over_tol"] == f"{worst:.2g}"


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_pages_name_only_known_figures(page):
    known = figs.figures()
    names = re.findall(r"\{\{\s*fig\.([a-z0-9_]+)\s*\}\}", page.read_text(encoding="utf-8"))
    assert [n for n in names if n not in known] == []


# Figures of a kind that only a measurement gives, typed into prose: times in seconds
# or microseconds, speed-up ratios, percentages of time.
MEASURED = re.compile(r"\b\d+(\.\d+)?\s?(s|us|ms|MiB|GiB|MB)\b(?!\))|\b\d+(\.\d+)?x\b")


@pytest.mark.parametrize("page", PAGES + [ROOT / "README.md"], ids=lambda p: p.name)
def test_no_hand_typed_timings(page):
    text = page.read_text(encoding="utf-8")
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # code blocks print, they do not claim
    text = re.sub(r"\{\{.*?\}\}|<!--fig:.*?<!--/fig-->", "", text)
    hits = [m.group(0) for m in MEASURED.finditer(text)]
    assert hits == [], f"{page.name}: measured figures typed by hand: {hits}"


def test_table1_json_is_current():
    """docs/study/table1.json is what `wedgecontact table1 --json` prints now
    (if not: `wedgecontact table1 --json > docs/study/table1.json`)."""
    import wedgecontact as wc

    committed = json.loads((ROOT / "docs" / "study" / "table1.json").read_text())
    fresh = wc.table1()
    assert len(committed) == len(fresh)
    for old, new in zip(committed, fresh):
        assert (old["problem"], old["compliance"]) == (new["problem"], new["compliance"])
        regen = "stale: wedgecontact table1 --json > docs/study/table1.json"
        assert old["force"] == pytest.approx(new["force"], rel=1e-6), regen
        assert old["h"] == new["h"], regen
        for a, b in zip(old["q"], new["q"]):
            assert (a or 0.0) == pytest.approx(b or 0.0, rel=1e-6, abs=1e-9)


def test_the_docs_build_fails_on_an_unknown_placeholder():
    pytest.importorskip("mkdocs")
    from mkdocs.exceptions import PluginError

    spec = importlib.util.spec_from_file_location(
        "mkdocs_hooks", ROOT / "scripts" / "mkdocs_hooks.py"
    )
    assert spec is not None and spec.loader is not None
    hooks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hooks)
    hooks._figures.update(figs.figures())

    class Page:
        class file:
            src_uri = "x.md"

    filled = hooks.on_page_markdown("cases: {{ fig.honesty_cases }}", Page, None, None)
    assert filled == f"cases: {figs.figures()['honesty_cases']}"
    with pytest.raises(PluginError, match="unknown placeholder"):
        hooks.on_page_markdown("{{ fig.honesty_casez }}", Page, None, None)


@pytest.mark.parametrize("page", PAGES + [ROOT / "README.md"], ids=lambda p: p.name)
def test_source_paths_named_by_the_pages_exist(page):
    """Layout moves do not leave the docs pointing at files that are gone."""
    text = page.read_text(encoding="utf-8")
    paths = set(
        re.findall(
            r"(?:crates|python|scripts|tests|docs)/[A-Za-z0-9_./-]+\.(?:rs|pyi|py|md|json)\b", text
        )
    )
    assert sorted(p for p in paths if not (ROOT / p).exists()) == []
