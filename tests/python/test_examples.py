"""The Python examples shown verbatim in README.md run and print what they claim: psy alone (a
bead's restitution), giraffe alone (a cantilever against Euler-Bernoulli), 6.1 from Python; and
scripts/sweep_grain_speed.py, 6.1's rebound against the grain's speed."""
import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT


def run_example(name, *args):
    script = ROOT / "python" / "examples" / name
    assert script.read_text() in (ROOT / "README.md").read_text(), f"README.md does not show {name} verbatim"
    return subprocess.run([sys.executable, str(script), *map(str, args)], capture_output=True, text=True,
                          cwd=ROOT, env=os.environ, timeout=120, check=True).stdout


def test_psy_alone_the_bead_rebounds_with_its_restitution():
    out = run_example("bouncing_bead.py")
    e = float(re.search(r"restitution ([0-9.]+)", out).group(1))
    assert e == pytest.approx(0.5, rel=0.03)  # as the C++ example (tests/cli/test_examples.py)


def test_giraffe_alone_the_cantilever_bends_as_euler_bernoulli():
    out = run_example("cantilever.py")
    tip, beam = (float(x) for x in re.search(r"deflection (\S+) m, Euler-Bernoulli (\S+) m", out).groups())
    assert tip / beam == pytest.approx(1.0, abs=1e-3)  # shear adds ~1e-4


def test_the_grain_on_the_rod_from_python(tmp_path):
    out = run_example("grain_on_rod.py", tmp_path / "6.1.h5")
    assert (tmp_path / "6.1.h5").exists()
    vy = float(re.search(r"moving at (\S+) m/s along y", out).group(1))
    assert 0.0 < vy < 60.0  # thrown back by the rod, slower than it came (the rod keeps some)


def test_the_speed_sweep_writes_its_table_and_chart(tmp_path):
    script = ROOT / "scripts" / "sweep_grain_speed.py"
    subprocess.run([sys.executable, str(script), str(tmp_path), "--speeds", "30", "60"], cwd=ROOT,
                   env=os.environ, timeout=120, check=True, capture_output=True)
    rows = (tmp_path / "grain_speed_rebound.csv").read_text().splitlines()
    assert rows[0] == "speed_m_per_s,rebound_ratio" and len(rows) == 3
    assert all(0.0 < float(r.split(",")[1]) < 1.0 for r in rows[1:])  # thrown back, slower
    assert (tmp_path / "grain_speed_rebound.png").stat().st_size > 0
