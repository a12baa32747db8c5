"""Scene files, the solve CLI, pictures and force-indentation curves."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import wedgecontact as wc
from wedgecontact import cli

pytest.importorskip("matplotlib", reason="pictures need matplotlib (the test extra installs it)")

PHYS = dict(
    G=8e10, nu=0.3, R1=0.008, R2=0.05, a=0.005, A=3e-8, beta=0.4, b=0.005, c=0.0025, delta=2.5e-4
)


def test_scene_json_round_trip():
    for s in [wc.Scene(), wc.Scene(lam=math.inf, force=1e-3, center=0.1), wc.Scene(face="C")]:
        assert wc.Scene.from_json(s.to_json()) == s


def test_cli_solve_dimensionless(tmp_path, capsys):
    path = tmp_path / "scene.json"
    path.write_text(wc.Scene(compliance=0.5).to_json())
    out, png = tmp_path / "result.json", tmp_path / "pressure.png"
    assert (
        cli.main(["solve", str(path), "--h", "0.125", "--out", str(out), "--plot", str(png)]) == 0
    )
    text = capsys.readouterr().out
    for word in ("force", "centre", "contact size", "method", "error estimate"):
        assert word in text
    res = json.loads(out.read_text())
    sol = wc.solve(wc.Scene(compliance=0.5), h=0.125)
    assert res["force"] == sol.force and res["center"] == sol.center
    assert np.array_equal(np.array(res["pressure"]), sol.pressure)
    assert res["scene"] == wc.Scene(compliance=0.5).to_dict()
    assert res["contact_size"] == list(sol.contact_size)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_solve_physical(tmp_path, capsys):
    path = tmp_path / "steel.json"
    path.write_text(json.dumps(PHYS))
    out = tmp_path / "r.json"
    assert cli.main(["solve", str(path), "--h", "0.125", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "SI units" in text and " N" in text and "m from the edge" in text
    res = json.loads(out.read_text())
    sol = wc.solve(wc.PhysicalScene(**PHYS), h=0.125)
    assert res["si"]["force"] == sol.force and res["force"] == sol.dimensionless.force


@pytest.mark.parametrize(
    "content,fragment",
    [
        ('{"compliance": 0.5, "colour": 1}', "colour"),
        ('{"beta": 1.5}', "invalid beta"),
        ('{"lam": 0.2}', "invalid lam"),
        ('{"beta": "x"}', "beta"),
        (json.dumps({**PHYS, "Rx": 1}), "Rx"),
        (json.dumps({**PHYS, "R2": 0.005}), "invalid R2"),
        (json.dumps({k: v for k, v in PHYS.items() if k != "b"}), "missing key(s) b"),
        ("[1, 2]", "expected a JSON object"),
        ("{not json", "not JSON"),
    ],
)
def test_cli_solve_errors(tmp_path, capsys, content, fragment):
    path = tmp_path / "bad.json"
    path.write_text(content)
    assert cli.main(["solve", str(path), "--h", "0.125"]) == 2
    cap = capsys.readouterr()
    assert fragment in cap.err and "Traceback" not in cap.err and cap.out == ""


def test_cli_solve_missing_file(capsys, tmp_path):
    assert cli.main(["solve", str(tmp_path / "nope.json")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_cli_solve_subprocess_exit_code(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"nu": 0.9}')
    r = subprocess.run(
        [sys.executable, "-m", "wedgecontact.cli", "solve", str(path)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "invalid nu" in r.stderr and "Traceback" not in r.stderr


def test_solution_plot(tmp_path):
    sol = wc.solve(wc.Scene(compliance=0.5), h=0.125)
    fig = sol.plot(str(tmp_path / "p.png"))
    assert len(fig.axes) == 4  # map, colour bar, two profiles
    assert (tmp_path / "p.png").stat().st_size > 1000
    texts = " ".join(t.get_text() for t in fig.axes[0].texts)
    assert "edge at x = -1" in texts
    psol = wc.solve(wc.PhysicalScene(**PHYS), h=0.125)
    fig = psol.plot()
    assert "Pa" in fig.axes[1].get_ylabel()


def test_curve_displacement_and_force():
    scene = wc.Scene(compliance=0.5)
    c = wc.curve(scene, deltas=[0.02, 0.05], h=0.125)
    assert c.units == "dimensionless" and len(c) == 2
    assert c.force[1] > c.force[0] > 0
    assert c.contact_size.shape == (2, 2) and (c.contact_size[1] >= c.contact_size[0]).all()
    single = wc.solve(scene.replace(delta=0.05), h=0.125)
    # Each point warm-starts from the previous one: the same solution to within
    # the iteration's tolerance; from scratch (warm=False), bit for bit.
    assert c.force[1] == pytest.approx(single.force, rel=1e-9)
    assert wc.curve(scene, deltas=[0.02, 0.05], h=0.125, warm=False).force[1] == single.force
    f = wc.curve(scene, forces=c.force, h=0.125)
    np.testing.assert_allclose(f.delta, [0.02, 0.05], rtol=1e-3)
    fig = c.plot()
    assert len(fig.axes) == 3
    p = wc.curve(wc.PhysicalScene(**PHYS), deltas=[1e-4, 2.5e-4], h=0.125)
    assert p.units == "SI" and p.force[1] > p.force[0] > 0 and p.center[0] > 0
    with pytest.raises(ValueError, match="exactly one"):
        wc.curve(scene)


@pytest.mark.parametrize("compliance", [0.0, 0.5])
def test_warm_curve_equals_cold_curve(compliance):
    scene = wc.Scene(compliance=compliance)
    deltas = [0.02, 0.035, 0.05]
    warm = wc.curve(scene, deltas=deltas, h=1 / 16)
    cold = wc.curve(scene, deltas=deltas, h=1 / 16, warm=False)
    # Residuals <= 1e-10 either way: the same solution to within that.
    np.testing.assert_allclose(warm.force, cold.force, rtol=1e-9)
    for w, c in zip(warm.solutions, cold.solutions):
        assert w.h == c.h and w.rectangle == c.rectangle
        np.testing.assert_allclose(w.pressure, c.pressure, rtol=0, atol=1e-9 * c.pressure.max())
    # Force control: P to 1e-9 and delta to the same accuracy.
    fw = wc.curve(scene, forces=cold.force, h=1 / 16)
    fc = wc.curve(scene, forces=cold.force, h=1 / 16, warm=False)
    np.testing.assert_allclose(fw.delta, fc.delta, rtol=1e-8)
    np.testing.assert_allclose(fw.force, cold.force, rtol=2e-9)
    assert sum(s.solves for s in fw.solutions) <= sum(s.solves for s in fc.solutions)
    # SI units go the same way.
    ps = wc.PhysicalScene(**PHYS)
    pw = wc.curve(ps, deltas=[1e-4, 2.5e-4], h=0.125)
    pc = wc.curve(ps, deltas=[1e-4, 2.5e-4], h=0.125, warm=False)
    assert pw.units == "SI"
    np.testing.assert_allclose(pw.force, pc.force, rtol=1e-9)
    with pytest.raises(TypeError, match="warm"):
        wc.curve(scene, deltas=deltas, warm=1)  # type: ignore[arg-type]


def test_table1_plot(tmp_path, capsys):
    png = tmp_path / "t1.png"
    assert cli.main(["table1", "--h", "0.125", "--plot", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
