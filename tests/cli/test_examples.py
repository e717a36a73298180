#!/usr/bin/env python3
"""The README's two library examples: each is shown verbatim in README.md, builds, runs and
prints what it claims (usage: test_examples.py BIN_DIR)."""
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    bin_dir = pathlib.Path(sys.argv[1]) / "examples"
    readme = (ROOT / "README.md").read_text()
    for source in ("psy/examples/bouncing_bead.cpp", "giraffe/examples/cantilever.cpp"):
        text = (ROOT / source).read_text()
        assert text in readme, f"README.md does not show {source} verbatim"

    out = subprocess.run([bin_dir / "bouncing_bead"], capture_output=True, text=True, timeout=60, check=True).stdout
    e = float(re.search(r"restitution ([0-9.]+)", out).group(1))
    # xi of Eq. (10) chosen for e = 0.5 (errata); at dt = t_c/20 velocity-Verlet's dashpot at the
    # half-step velocity makes it about 1 % low (psy/integrator.hpp)
    assert abs(e / 0.5 - 1.0) < 0.03, out

    out = subprocess.run([bin_dir / "cantilever"], capture_output=True, text=True, timeout=60, check=True).stdout
    tip, beam = (float(x) for x in re.search(r"deflection (\S+) m, Euler-Bernoulli (\S+) m", out).groups())
    # Shear (Timoshenko) adds 3 (1 + nu) (d/L)^2 / 4 ~ 1e-4 of it; the deflection is 0.3 % of L
    assert abs(tip / beam - 1.0) < 1e-3, out
    print("examples: bouncing bead e =", e, "; cantilever tip / Euler-Bernoulli =", tip / beam)


if __name__ == "__main__":
    main()
