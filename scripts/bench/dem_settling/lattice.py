#!/usr/bin/env python3
"""The settling deck's initial state: NX x NY x NZ grains on a jittered cubic lattice.

Usage: lattice.py NX NY NZ PREFIX   -> PREFIX.data (LIGGGHTS read_data) and PREFIX.txt ("id x y z")

Grains of diameter d = 0.01 m and density 2500 kg/m^3 sit on the sites of a cubic lattice of
spacing 1.2 d, site (i, j, k) at ((i + 1/2), (j + 1/2), (k + 1/2)) x 1.2 d, in the box
[0, 1.2 d NX] x [0, 1.2 d NY] above the floor z = 0. Each coordinate moves by (u - 1/2) 0.1 d,
u uniform in [0, 1) from the SplitMix64 generator seeded with 20240601, drawn x, y, z per site
with i fastest, then j, then k: the same numbers in any language. Grain id 1 + i + NX (j + NY k);
at rest. Neighbours stay at least 1.1 d apart and the walls 0.05 d away: nothing overlaps.
"""
import sys

DIAMETER = 0.01
DENSITY = 2500.0
SPACING = 1.2 * DIAMETER
JITTER = 0.1 * DIAMETER
SEED = 20240601
U64 = (1 << 64) - 1


def splitmix64(state):
    """Yields uniform doubles in [0, 1): the top 53 bits of each SplitMix64 output."""
    while True:
        state = (state + 0x9E3779B97F4A7C15) & U64
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & U64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & U64
        yield ((z ^ (z >> 31)) >> 11) / float(1 << 53)


def sites(nx, ny, nz):
    u = splitmix64(SEED)
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                centre = [(c + 0.5) * SPACING + (next(u) - 0.5) * JITTER for c in (i, j, k)]
                yield 1 + i + nx * (j + ny * k), centre


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    nx, ny, nz = (int(a) for a in sys.argv[1:4])
    prefix = sys.argv[4]
    grains = list(sites(nx, ny, nz))
    lx, ly, top = nx * SPACING, ny * SPACING, 2.0 * nz * SPACING  # the box is open above
    with open(prefix + ".data", "w") as f:
        f.write(f"settling deck {nx}x{ny}x{nz} (lattice.py)\n\n{len(grains)} atoms\n1 atom types\n\n")
        f.write(f"0.0 {lx:.10g} xlo xhi\n0.0 {ly:.10g} ylo yhi\n0.0 {top:.10g} zlo zhi\n\nAtoms\n\n")
        for gid, (x, y, z) in grains:
            f.write(f"{gid} 1 {DIAMETER:.10g} {DENSITY:.10g} {x:.12e} {y:.12e} {z:.12e}\n")
    with open(prefix + ".txt", "w") as f:
        f.write(f"# id x y z   box {lx:.10g} {ly:.10g} (floor z=0) d={DIAMETER:g} rho={DENSITY:g}\n")
        for gid, (x, y, z) in grains:
            f.write(f"{gid} {x:.12e} {y:.12e} {z:.12e}\n")
    print(f"{prefix}: {len(grains)} grains in a {lx:.4f} x {ly:.4f} m box")


if __name__ == "__main__":
    main()
