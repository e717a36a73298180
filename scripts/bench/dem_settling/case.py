#!/usr/bin/env python3
"""The settling deck as a case file for the psy executable.

Usage: case.py LATTICE.txt LX LY STEPS OUT.json   (LATTICE.txt from lattice.py)

The scene of settling.in: grains d = 0.01 m, 2500 kg/m^3, E = 1e7 Pa, nu = 0.3; restitution
0.5, i.e. the damping ratio 0.1967 of Eq. (10)'s delta^1/4 damping; friction 0.3 with the
stick-slip tangential spring; the floor and four side walls; gravity; dt = 5e-5 s; one frame at
the end.
"""
import json
import sys

DT = 5e-5


def main():
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    lattice, lx, ly, steps, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    with open(lattice) as f:
        rows = [line.split() for line in f if line.strip() and not line.startswith("#")]
    law = {"damping_ratio": 0.1967, "friction": 0.3, "tangential": "stick_slip"}
    planes = [([0, 0, 0], [0, 0, 1]), ([0, 0, 0], [1, 0, 0]), ([lx, 0, 0], [-1, 0, 0]),
              ([0, 0, 0], [0, 1, 0]), ([0, ly, 0], [0, -1, 0])]
    case = {
        "description": f"settling deck: {len(rows)} grains on a jittered lattice fall into a box",
        "time": {"end": steps * DT, "dt": DT, "output_interval": steps * DT},
        "gravity": [0, 0, -9.81],
        "materials": {"grain": {"E": 1e7, "nu": 0.3, "density": 2500}},
        "contact": {"grain_grain": law, "grain_wall": law},
        "walls": [{"type": "plane", "point": p, "normal": n} for p, n in planes],
        "particles": {"material": "grain",
                      "list": [{"position": [float(r[1]), float(r[2]), float(r[3])], "radius": 0.005} for r in rows]},
    }
    with open(out, "w") as f:
        json.dump(case, f)


if __name__ == "__main__":
    main()
