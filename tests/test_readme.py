"""Every ```python block of README.md runs."""

import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


def test_readme_has_python_blocks():
    assert len(BLOCKS) >= 3


@pytest.mark.parametrize("code", BLOCKS, ids=[f"block{i}" for i in range(len(BLOCKS))])
def test_readme_block_runs(code, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # blocks may write files (pictures, CSV)
    exec(compile(code, str(README), "exec"), {"__name__": "__readme__"})
    assert capsys.readouterr().out.strip()  # every block prints something


def test_readme_opens_with_the_two_commands():
    head = README.read_text(encoding="utf-8").split("\n")[:6]
    text = "\n".join(head)
    assert "pip install ." in text and "scripts/test-all" in text


def test_readme_is_a_front_page():
    """At most 150 lines; the measurements live in docs/ (issue 21)."""
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 150
    text = "\n".join(lines)
    for page in (
        "docs/getting-started.md",
        "docs/theory.md",
        "docs/accuracy.md",
        "docs/performance.md",
    ):
        assert f"]({page})" in text
        assert (README.parent / page).is_file()
