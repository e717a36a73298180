#!/usr/bin/python3
"""Tip position of a planar cantilever under a dead tip force, Reissner's beam theory.

  scripts/reissner_tip.py CASE.json      prints the tip [x, y, z] as JSON

For a straight rod from the origin along x in a case like cases/10_elastica (one rod with
"section": EA, GA, EI; a clamp at the start; one tip force in the x-y plane). The extensible,
shearable elastica (Reissner 1972): with the dead force F carried unchanged along the rod,
N = F.t, V = F.n, r' = (1 + N/EA) t + (V/GA) n, theta' = M/EI, M' = -(r' x F).z, with
theta(0) = 0, M(L) = 0, solved by shooting on M(0) with RK4 (2000 steps: the tip to ~1e-13 L).
Reference for scripts/study.py --reference (the inextensible elastica of the case's
description differs by the axial and shear strains, ~P/EA).
"""
import json
import math
import sys


def tip(L, EA, GA, EI, Fx, Fy, M0, steps=2000):
    def rhs(state):
        theta, M, x, y = state
        c, s = math.cos(theta), math.sin(theta)
        N, V = Fx * c + Fy * s, -Fx * s + Fy * c
        dx = (1 + N / EA) * c - (V / GA) * s
        dy = (1 + N / EA) * s + (V / GA) * c
        return (M / EI, -(dx * Fy - dy * Fx), dx, dy)

    h, state = L / steps, (0.0, M0, 0.0, 0.0)
    for _ in range(steps):
        k1 = rhs(state)
        k2 = rhs(tuple(a + h / 2 * b for a, b in zip(state, k1)))
        k3 = rhs(tuple(a + h / 2 * b for a, b in zip(state, k2)))
        k4 = rhs(tuple(a + h * b for a, b in zip(state, k3)))
        state = tuple(a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(state, k1, k2, k3, k4))
    return state


def solve(L, EA, GA, EI, Fx, Fy):
    a, b = 0.0, abs(Fy) * L + abs(Fx) * L  # M(0) lies between 0 and |F| L
    b = math.copysign(b, Fy)
    fa, fb = tip(L, EA, GA, EI, Fx, Fy, a)[1], tip(L, EA, GA, EI, Fx, Fy, b)[1]
    for _ in range(200):  # bisection on M(L)
        m = 0.5 * (a + b)
        fm = tip(L, EA, GA, EI, Fx, Fy, m)[1]
        if (fm < 0) == (fa < 0):
            a, fa = m, fm
        else:
            b, fb = m, fm
        if abs(b - a) < 1e-15 * max(1.0, abs(m)):
            break
    return tip(L, EA, GA, EI, Fx, Fy, 0.5 * (a + b))


def main():
    case = json.load(open(sys.argv[1]))
    rod = case["rods"][0]
    s = rod["section"]
    L = math.dist(rod["from"], rod["to"])
    force = case["loads"][0]["force"]
    EI = s["EI"][0] if isinstance(s["EI"], list) else s["EI"]
    GA = s["GA"] * rod.get("shear_factor", 1.0)
    _, _, x, y = solve(L, s["EA"], GA, EI, force[0], force[1])
    print(json.dumps([x + rod["from"][0], y + rod["from"][1], rod["from"][2]]))


if __name__ == "__main__":
    main()
