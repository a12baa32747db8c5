"""The release wheel installs and runs Table 1 without Rust (scripts/build-wheel, check-wheel).

A release build takes minutes, so this runs only with WEDGECONTACT_WHEEL_TEST=1:

    WEDGECONTACT_WHEEL_TEST=1 python3 -m pytest tests/test_wheel.py
"""

import os
import pathlib
import subprocess

import pytest

import wedgecontact as wc

ROOT = pathlib.Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.skipif(
    os.environ.get("WEDGECONTACT_WHEEL_TEST") != "1",
    reason="release wheel build: set WEDGECONTACT_WHEEL_TEST=1",
)


def test_wheel_builds_clean_and_runs_table1_without_rust():
    subprocess.run(["bash", "scripts/build-wheel"], cwd=ROOT, check=True)
    (wheel,) = (ROOT / "dist").glob("wedgecontact-*.whl")
    assert f"wedgecontact-{wc.__version__}-cp39-abi3-" in wheel.name
    assert "manylinux2014_x86_64" in wheel.name
    out = subprocess.run(
        ["bash", "scripts/check-wheel"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout
    assert f"wedgecontact {wc.__version__}" in out
    assert "A 0.5" in out or "Table 1" in out
    assert "installs and runs Table 1 without Rust" in out
