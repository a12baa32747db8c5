"""One version, the workspace's: Cargo.toml, the package, the CLI, CITATION.cff."""

import pathlib
import re
import subprocess
import sys
from importlib import metadata

import wedgecontact as wc

ROOT = pathlib.Path(__file__).resolve().parents[1]


def workspace_version() -> str:
    text = (ROOT / "Cargo.toml").read_text(encoding="utf-8")
    block = text.split("[workspace.package]", 1)[1]
    m = re.search(r'^version\s*=\s*"([^"]+)"', block, flags=re.M)
    assert m is not None
    return m[1]


def test_package_version_is_the_workspace_version():
    assert wc.__version__ == workspace_version()
    assert metadata.version("wedgecontact") == workspace_version()
    assert 'dynamic = ["version"]' in (ROOT / "pyproject.toml").read_text(encoding="utf-8")


def test_cli_and_python_m_print_it():
    for cmd in (["wedgecontact", "--version"], [sys.executable, "-m", "wedgecontact", "--version"]):
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        assert out.strip() == f"wedgecontact {workspace_version()}"


def test_python_m_runs_a_command():
    out = subprocess.run(
        [sys.executable, "-m", "wedgecontact", "kernel"], capture_output=True, text=True, check=True
    ).stdout
    assert "K_{i nu}(x)" in out


def test_citation_cff_cites_the_paper_and_this_version():
    text = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    assert re.search(r"^version: (\S+)$", text, flags=re.M)[1] == workspace_version()  # type: ignore[index]
    assert "Three-dimensional contact problems for an elastic wedge with a coating" in text
    assert "Aleksandrov" in text and "Pozharskii" in text
    assert "start: 103" in text and "end: 109" in text and "volume: 72" in text
