#!/usr/bin/env python3
"""Writes the case files of the paper's examples 6.2 and 6.3 (Gay Neto & Campello 2016), whose
rod fields and screens are too long to keep by hand: cases/paper/6.2_grass and the four
cases/paper/6.3_sieve_* variants. Geometry the paper leaves open is chosen here and stated in
each case's "description". Run from anywhere: python3 scripts/paper_generate_cases.py"""
import json
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent / "cases" / "paper"
CLAMP = ["ux", "uy", "uz", "rx", "ry", "rz"]


def write(name, case):
    d = ROOT / name
    d.mkdir(parents=True, exist_ok=True)
    (d / "case.json").write_text(json.dumps(case, indent=1) + "\n")
    print("wrote", d / "case.json")


def grass():
    """6.2: a jet of steel beads at 60 m/s over a flat wall into a field of clamped nylon rods."""
    r = 0.01                      # bead radius [m]
    cols = [-0.04, -0.02, 0.0, 0.02, 0.04]
    rows = [0.0, -0.02, -0.04, -0.06, -0.08, -0.10]
    rods = [{"name": f"g{i}_{j}", "material": "nylon", "diameter": 0.005,
             "from": [x, y, 0.0], "to": [x, y, 0.05], "elements": 20, "element": "quadratic",
             "supports": [{"at": "start", "fix": CLAMP}],
             "rayleigh": {"alpha": 0, "beta": 2.55e-4}}
            for i, x in enumerate(cols) for j, y in enumerate(rows)]
    # Jet: 3 x 2 x 8 beads 0.021 m apart; the front row's surfaces are 0.0378 m from the first
    # rods' surfaces, so the first hit is at 0.0378 / 60 = 0.00063 s (paper).
    y0 = 0.0 + 0.0025 + r + 60.0 * 0.00063
    beads = [{"position": [x, y0 + 0.021 * k, z], "velocity": [0, -60, 0], "radius": r}
             for k in range(8) for z in (0.0105, 0.0315) for x in (-0.02, 0.0, 0.02)]
    write("6.2_grass", {
        "description": ("Paper 6.2 (Figs. 13-15): a jet of 48 steel beads (d 0.02 m, 8000 kg/m3, "
                        "E 210 GPa, nu 0.3) at 60 m/s along -y over a flat rigid floor (z = 0) into "
                        "a field of 30 clamped nylon rods (d 0.005 m, L 0.05 m, 20 quadratic elements "
                        "each). Chosen here (the paper shows the layout only in a figure): a 5 x 6 "
                        "rod field 0.02 m apart, the jet 3 beads wide and 2 high, 8 long; bead-floor "
                        "contact as grain-grain (xi 0.9, mu 0.2); Rayleigh beta 2.55e-4 s on the "
                        "rods as calibrated in 6.1. Paper data: c_n 5.45 N s/m and eps_n 1.46e6 N/m "
                        "grain-rod, eps_n 1.46e6 N/m rod-rod without damping, xi 0.9 and mu 0.2 "
                        "grain-grain, no grain-rod or rod-rod friction, no gravity, dt 1e-6 s, end "
                        "0.05 s. Expected: first hit at t = 0.00063 s; rods bend strongly and touch "
                        "each other; beads are diverted slightly upwards and leave with reduced "
                        "kinetic energy."),
        "time": {"end": 0.05, "dt": 1.0e-6, "output_interval": 2.5e-4},
        "fluid": {"drag": 0.005, "velocity": [0, 0, 0]},
        "materials": {"steel": {"E": 210e9, "nu": 0.3, "density": 8000},
                      "nylon": {"E": 1e9, "nu": 0.45, "density": 1300}},
        "particles": {"material": "steel", "list": beads},
        "walls": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1]}],
        "contact": {"grain_grain": {"damping_ratio": 0.9, "friction": 0.2},
                    "grain_wall": {"damping_ratio": 0.9, "friction": 0.2},
                    "grain_rod": {"geometry": "node_spheres", "penalty": 1.46e6, "damping": 5.45,
                                  "friction": 0},
                    "rod_rod": {"penalty": 1.46e6, "damping": 0}},
        "rods": rods,
        "solver": {"analysis": "dynamic",
                   # modified Newton: to 3 ms, 26 % less CPU, the same state to 1e-11 m (README)
                   "newton": {"force_tolerance": 1e-8, "increment_tolerance": 1e-8,
                              "max_iterations": 20, "reuse_factorization": True}}})


def sieve(sample, shaken, n_gaps=20, end=10.0, geometry="node_spheres", per_gap=3):
    """6.3: a welded square screen of steel rods on a box, a 1 m cube of soft grains above.
    n_gaps < 20: the same rods, void and grains on a smaller screen, the cube, the box and the
    grain count scaled by n_gaps / 20 (its cube), for the charts of scripts/make_charts.sh.
    geometry "surface" with per_gap elements per gap: the variant whose grains touch the rods'
    surface, on the screen meshed for its deformation (the mesh study in the case READMEs)."""
    scale = n_gaps / 20
    side = 0.077 * n_gaps                         # 0.077 m between axes, per_gap elements per gap
    elements = n_gaps * per_gap                   # the paper's 3: 60 per rod, 42 rods -> 2520 elements
    n_rods, cube = 2 * (n_gaps + 1), "1.0" if n_gaps == 20 else "%.3g" % scale
    half = side / 2
    coords = [-half + k * side / n_gaps for k in range(n_gaps + 1)]
    rods, welds = [], []
    motion = {"type": "sine", "amplitude": [0.025, 0, 0], "frequency": 4.0}
    for k, c in enumerate(coords):
        for axis in ("x", "y"):
            a, b = ([-half, c, 0.0], [half, c, 0.0]) if axis == "x" else ([c, -half, 0.0], [c, half, 0.0])
            rod = {"name": f"{axis}{k:02d}", "material": "steel", "diameter": 0.025,
                   "from": a, "to": b, "elements": elements, "element": "quadratic"}
            if axis == "x" and k in (0, n_gaps):     # the four corners of the screen
                sup = {"fix": ["ux", "uy", "uz"]}
                if shaken:
                    sup["motion"] = motion
                rod["supports"] = [dict(sup, at="start"), dict(sup, at="end")]
            rods.append(rod)
    for i in range(n_gaps + 1):          # x-rod i crosses y-rod j at x-rod node 6 j, y-rod node 6 i
        for j in range(n_gaps + 1):
            welds.append({"weld": [{"rod": f"x{i:02d}", "node": 2 * per_gap * j},
                                   {"rod": f"y{j:02d}", "node": 2 * per_gap * i}]})
    if sample == 1:
        radius, count, what = 0.025, round(3990 * scale ** 3), "monodisperse d 0.05 m"
    else:
        radius = {"distribution": "normal", "mean": 0.025, "std": 0.0025, "truncate_sigmas": 3}
        count, what = round(4140 * scale ** 3), "Gaussian d (mean 0.05 m, sd 0.005 m, truncated at 3 sd)"
    expected = ("all grains pass" if sample == 1 else
                ("about 5 % of the grains are retained" if shaken else
                 "about 10 % of the grains are retained (clogging)"))
    name = f"6.3_sieve_{'' if n_gaps == 20 else 'small_'}{'shaken' if shaken else 'gravity'}_sample{sample}"
    surface = geometry == "surface"
    if surface:
        name += "_surface"
    small = ("" if n_gaps == 20 else f"Smaller screen for the cost-error charts (scripts/make_charts.sh): "
             f"{n_gaps} x {n_gaps} voids of the paper's rods, {end:g} s. ")
    if surface:
        small += (f"The grains touch the rods' surface (contact/grain_rod/geometry \"surface\") instead of the "
                  f"paper's node spheres, on a screen of {per_gap} quadratic element(s) per gap, the coarsest "
                  "whose retained fraction lies within the packings' spread of the finest (README). ")
    write(name, {
        "description": (small + f"Paper 6.3 ({'Figs. 17-18' if shaken else 'Figs. 19-20'}): sieving of "
                        f"{count} soft grains ({what}; 2000 kg/m3, E 1 MPa, nu 0.2) generated by "
                        f"random sequential addition in a {cube} m cube above a welded square screen "
                        f"(side {side:.3g} m, {n_rods} steel rods d 0.025 m at 0.077 m, "
                        f"{n_rods * elements} quadratic elements, "
                        f"E 200 GPa, nu 0.3, 8000 kg/m3) on a {1.4 * scale:.2g} x {1.4 * scale:.2g} x 1.0 m box; "
                        + (f"screen shaken along x, 0.05 m peak-to-peak at 4 Hz, for {end:g} s. " if shaken
                           else "no shaking: gravity only, 10 s (the paper runs 20 s for sample 2). ")
                        + "Chosen here: the paper's grain counts (so the cube's packing fraction is "
                        f"{'0.26' if sample == 1 else '0.28'} instead of 0.25), the screen's four "
                        "corners held in x, y and z (the x motion driven when shaken), the box "
                        "walls continued 1.1 m above the screen, dem_substeps 4 inside the paper's "
                        "FEM step of 1e-3 s. Paper data: c_n 17.6 N s/m and eps_n 4.73e3 N/m "
                        "grain-rod (frictionless), xi 0.9/mu 0.2 grain-grain, xi 0.5/mu 0.1 "
                        f"grain-wall, g 9.81 m/s2. Expected (paper): {expected}; "
                        "scripts/sieve_retained.py reports the retained fraction over time."),
        "time": {"end": end, "dt": 1.0e-3, "output_interval": 0.05},
        "coupling": {"dem_substeps": 4},
        "gravity": [0, 0, -9.81],
        "fluid": {"drag": 0.005, "velocity": [0, 0, 0]},
        "materials": {"soft": {"E": 1e6, "nu": 0.2, "density": 2000},
                      "steel": {"E": 200e9, "nu": 0.3, "density": 8000}},
        "particles": {"material": "soft",
                      "generate": {"region": {"min": [-0.5 * scale, -0.5 * scale, 0.04],
                                              "max": [0.5 * scale, 0.5 * scale, 0.04 + scale]},
                                   "count": count, "radius": radius, "seed": sample}},
        "walls": [{"type": "box", "min": [-0.7 * scale, -0.7 * scale, -1.0],
                   "max": [0.7 * scale, 0.7 * scale, 0.1 + scale],
                   "open": ["+z"]}],
        "contact": {"grain_grain": {"damping_ratio": 0.9, "friction": 0.2},
                    "grain_wall": {"damping_ratio": 0.5, "friction": 0.1},
                    "grain_rod": {"geometry": geometry, "penalty": 4.73e3, "damping": 17.6,
                                  "friction": 0}},
        "rods": rods,
        "joints": welds,
        "solver": {"analysis": "dynamic",
                   # modified Newton: the stiff screen's tangent barely changes (README)
                   "newton": {"force_tolerance": 1e-8, "increment_tolerance": 1e-6,
                              "max_iterations": 20, "reuse_factorization": True}}})


if __name__ == "__main__":
    grass()
    for sample in (1, 2):
        for shaken in (True, False):
            sieve(sample, shaken)
            sieve(sample, shaken, geometry="surface", per_gap=1)
    sieve(1, True, n_gaps=6, end=2.0)
