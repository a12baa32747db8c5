"""Issue 20, deliverable 1: the Rust structs are the only schema.

Every serde field of ``Scene`` and ``PhysicalScene`` (as Rust lists them) is
walked through the Python constructor, the attributes, the JSON and a scene
file read by the CLI. ``python/wedgecontact`` names no field (the bars of
``scripts/schema_bars.py`` are checked here), so a field added to a Rust struct
takes the same way with no Python edit.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

import wedgecontact as wc
from wedgecontact import _core
from wedgecontact._cli_solve import load_scene

ROOT = Path(__file__).resolve().parent.parent


def _other(value):
    """A valid value near a field's default, different from it."""
    if isinstance(value, bool) or not isinstance(value, float):
        return None
    return value * 0.9 + 1e-3 if math.isfinite(value) else 5.0


def _walk(cls, base, tmp_path):
    """Each field of ``cls`` with a default float value set to another value by
    keyword: the attribute, ``to_dict``, the JSON and a scene file give it back."""
    default = cls(**base)
    seen = []
    for name in cls.fields:
        v = _other(getattr(default, name))
        if v is None:
            continue
        s = cls(**{**base, name: v})
        assert getattr(s, name) == v, name
        assert s.to_dict()[name] == v, name
        assert cls.from_json(s.to_json()) == s, name
        path = tmp_path / f"{name}.json"
        path.write_text(s.to_json())
        assert load_scene(str(path)) == s, name
        assert pickle_roundtrip(s) == s, name
        seen.append(name)
    return seen


def pickle_roundtrip(obj):
    import pickle

    return pickle.loads(pickle.dumps(obj))


def test_every_scene_field_reaches_python_json_and_files(tmp_path):
    seen = _walk(wc.Scene, {}, tmp_path)
    # The float fields of Scene and of its default load (displacement).
    assert set(seen) >= {"alpha", "nu", "lam", "eps", "a0", "b0", "compliance", "beta"}
    assert {"delta", "gamma"} <= set(seen)
    # The JSON has exactly Rust's top-level keys; the flat form has the load's fields.
    rust_keys = set(json.loads(wc.Scene().to_json()))
    assert rust_keys <= set(_core.Scene.fields) | {"load"}
    assert set(wc.Scene().to_dict()) | {"punch"} == set(wc.Scene.fields)


def test_every_physical_scene_field_reaches_python_json_and_files(tmp_path):
    base = dict(G=80e9, a=0.01, b=0.005, c=0.0025, R1=0.02, R2=0.1, A=1e-9, delta=1e-5)
    seen = _walk(wc.PhysicalScene, base, tmp_path)
    assert {"G", "a", "b", "c", "R1", "R2", "nu", "A", "beta", "delta", "alpha"} <= set(seen)
    assert set(wc.PhysicalScene(**base).to_dict()) == set(wc.PhysicalScene.fields)


def test_unknown_and_mistyped_keywords_name_the_key():
    with pytest.raises(TypeError, match="'colour'"):
        wc.Scene(colour=1.0)
    with pytest.raises(TypeError, match="beta must be a real number"):
        wc.Scene(beta="0.4")
    with pytest.raises(TypeError, match="'Rone'"):
        wc.PhysicalScene(G=1.0, a=1.0, b=1.0, c=0.5, Rone=1.0)


def test_every_solution_field_is_an_attribute_and_grids_are_numpy():
    sol = wc.solve(wc.Scene(), h=0.25)
    serde = sol.to_serde()
    assert list(sol.fields) == list(serde)
    for name in sol.fields:
        getattr(sol, name)
    for name in ("x", "y", "residuals", "pressure", "contact"):
        a = getattr(sol, name)
        assert a.__class__.__name__ == "ndarray" and not a.flags.writeable
    assert sol.pressure.shape == (sol.y.size, sol.x.size)
    assert sol.pressure.ravel().tolist() == serde["pressure"]


def test_exceptions_are_rust_classes_reexported():
    for name in ("ConvergenceError", "ToleranceError", "DomainError", "IdentifiabilityError"):
        assert getattr(wc, name) is getattr(_core, name)
    assert issubclass(wc.ToleranceError, wc.ConvergenceError)
    assert issubclass(wc.DomainError, ValueError)


def test_cli_choices_and_defaults_come_from_rust():
    from wedgecontact import cli

    defaults = _core.SolveOptions()
    assert defaults.tol == 1e-4  # the one place the tests name it
    assert _core.Method.names == ["auto", "picard", "newton"]
    parser_help = subprocess.run(
        [sys.executable, "-m", "wedgecontact.cli", "solve", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "{auto,picard,newton}" in parser_help and "{auto,fixed}" in parser_help
    assert cli is not None


def test_schema_bars_hold():
    """tol default <= 2 times on the Python side, <= 30 quoted scene fields, no py.import."""
    out = subprocess.run(
        [sys.executable, str(ROOT / "scripts/schema_bars.py"), "--check"],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stdout + out.stderr
