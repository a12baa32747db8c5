"""mkdocs hooks of the documentation site (``mkdocs.yml``: ``hooks:``).

- Measured figures: ``{{ fig.NAME }}`` and ``{{ table1 }}`` in a page are filled
  from the generated files (``scripts/docs_figures.py``); an unknown name or a
  placeholder left over fails the build.
- Gallery: every ``docs/gallery/*.py`` is executed at build time; its printed
  output and its figures become the page ``gallery/NAME.md`` (generated, never
  committed). An example that raises fails the build.
- Local assets: KaTeX (Debian's ``libjs-katex``; no network at build or view time)
  and the ``cargo doc`` output (``target/doc``) are copied into the site.
"""

from __future__ import annotations

import ast
import contextlib
import io
import os
import pathlib
import re
import shutil
import sys
import time
from typing import Any, Dict, List, NamedTuple, Tuple

from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File, Files

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import docs_figures

ROOT = pathlib.Path(__file__).resolve().parents[1]
GALLERY = ROOT / "docs" / "gallery"
KATEX = pathlib.Path(os.environ.get("WEDGECONTACT_KATEX", "/usr/share/javascript/katex"))
PLACEHOLDER = re.compile(r"\{\{\s*([a-z0-9_.]+)\s*\}\}")

_figures: Dict[str, str] = {}
_gallery: List[Tuple[str, str, float]] = []  # (name, title, seconds)


def on_config(config: Any) -> Any:
    _figures.clear()
    _figures.update(docs_figures.figures())
    if not (KATEX / "katex.min.js").is_file():
        raise PluginError(
            f"KaTeX not found in {KATEX}: apt-get install libjs-katex "
            "(or set WEDGECONTACT_KATEX to a KaTeX directory)"
        )
    return config


class Example(NamedTuple):
    title: str
    intro: str
    code: str
    output: str
    pngs: List[bytes]
    seconds: float


def _run_example(path: pathlib.Path) -> Example:
    """Execute one gallery script: its printed output, its figures, its time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    source = path.read_text(encoding="utf-8")
    module = ast.parse(source)
    doc = ast.get_docstring(module) or path.stem
    title, _, intro = doc.partition("\n")
    out = io.StringIO()
    plt.close("all")
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(out):
        try:
            exec(compile(source, str(path), "exec"), {"__name__": "__gallery__"})
        except Exception as exc:
            raise PluginError(f"gallery example {path.name} failed: {exc!r}") from exc
    seconds = time.perf_counter() - t0
    pngs = []
    for num in plt.get_fignums():
        buf = io.BytesIO()
        plt.figure(num).savefig(buf, format="png", dpi=90)
        pngs.append(buf.getvalue())
    plt.close("all")
    if not pngs:
        raise PluginError(f"gallery example {path.name} made no figure")
    # The code shown is the script without its docstring.
    body = source.split('"""', 2)[2].lstrip("\n") if source.startswith('"""') else source
    return Example(title.strip(), intro.strip(), body, out.getvalue(), pngs, seconds)


def on_files(files: Files, config: Any) -> Files:
    _gallery.clear()
    cards = []
    for path in sorted(GALLERY.glob("*.py")):
        title, intro, body, output, pngs, seconds = _run_example(path)
        name = path.stem
        images = []
        for k, png in enumerate(pngs):
            uri = f"gallery/img/{name}_{k}.png"
            files.append(File.generated(config, uri, content=png))
            images.append(f"![{title}, figure {k + 1}](img/{name}_{k}.png)")
        page = "\n\n".join(
            [
                f"# {title}",
                intro,
                f"```python\n{body.rstrip()}\n```",
                "Output (run when this site was built, in {:.1f} s):".format(seconds),
                f"```text\n{output.rstrip() or '(nothing printed)'}\n```",
                *images,
                f"Source: `docs/gallery/{path.name}`; run it with `python docs/gallery/{path.name}`.",
            ]
        )
        files.append(File.generated(config, f"gallery/{name}.md", content=page))
        cards.append(f"- [{title}]({name}.md): {intro.splitlines()[0] if intro else ''}")
        _gallery.append((name, title, seconds))
    index = "\n\n".join(
        [
            "# Gallery",
            "Worked examples, each executed when this site is built (small grids, so the "
            "build stays fast); the figures are made then.",
            "\n".join(cards),
        ]
    )
    files.append(File.generated(config, "gallery/index.md", content=index))
    return files


def on_page_markdown(markdown: str, page: Any, config: Any, files: Files) -> str:
    def fill(m: re.Match) -> str:
        key = m[1]
        if key == "table1":
            return docs_figures.table1_markdown()
        if key.startswith("fig."):
            name = key[4:]
            if name in _figures:
                return _figures[name]
        raise PluginError(f"{page.file.src_uri}: unknown placeholder {{{{ {key} }}}}")

    return PLACEHOLDER.sub(fill, markdown)


def on_post_build(config: Any) -> None:
    site = pathlib.Path(config["site_dir"])
    dest = site / "assets" / "katex"
    shutil.copytree(KATEX, dest, dirs_exist_ok=True, symlinks=False)
    rust = ROOT / "target" / "doc"
    if (rust / "wedgecontact_solver" / "index.html").is_file():
        shutil.copytree(rust, site / "rust", dirs_exist_ok=True)
    elif os.environ.get("WEDGECONTACT_DOCS_RUST", "1") == "1":
        raise PluginError(
            "target/doc has no wedgecontact_solver: run `cargo doc --workspace --no-deps` first"
        )
    for name, title, seconds in _gallery:
        print(f"gallery: {name} ({title}) {seconds:.1f} s", file=sys.stderr)
