#!/usr/bin/env python3
"""Opens a result's XDMF sidecar in ParaView (Debian's pvbatch under xvfb-run), checks it and
renders a picture of the grains and rods.

Checks, with each of ParaView's three XDMF readers (XDMF Reader, Xdmf3 Reader S and T):
  - ParaView prints no error line while loading and reading frames;
  - the frame count equals the result file's /time;
  - every grid has its points and arrays (grains: radius, velocity, angular_velocity;
    rods: radius, velocity, rotation).
Then renders the frame chosen (the last by default) as a PNG: the grains as spheres of their
radius (Glyph scaled by /particles/radius), the rods as tubes of their section radius.

Usage:
  /usr/bin/python3 scripts/render_result.py RESULT.xmf [--png OUT.png] [--frame K]
Needs the Debian packages paraview, python3-paraview and xvfb (not installed by setup.sh:
apt-get install paraview python3-paraview xvfb). Exit 1 when a check fails.
"""
import argparse
import json
import os
import re
import subprocess
import sys

READERS = ("XDMFReader", "Xdmf3ReaderS", "Xdmf3ReaderT")
ARRAYS = {"particles": {"radius", "velocity", "angular_velocity"}, "rods": {"radius", "velocity", "rotation"}}
ERROR_LINE = re.compile(r"\bERR\b|\bError\b|\berror\b|Skipping unrecognized")


def inner(args):
    """Runs inside pvbatch: prints one JSON line per reader, then renders."""
    import paraview.simple as pv
    import h5py

    h5 = os.path.splitext(args.xmf)[0] + ".h5"
    with h5py.File(h5, "r") as f:
        frames = f["time"].shape[0]
        grids = {g: f[g]["position"].shape[1] for g in ARRAYS if g in f and "position" in f[g]}
    for name in READERS:
        make = getattr(pv, name)
        reader = make(FileNames=[args.xmf]) if name == "XDMFReader" else make(FileName=[args.xmf])
        times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
        k = args.frame if args.frame >= 0 else len(times) - 1
        reader.UpdatePipeline(times[k])
        info = reader.GetDataInformation()
        print(json.dumps({"reader": name, "frames": len(times), "expected_frames": frames,
                          "points": info.GetNumberOfPoints(), "expected_points": sum(grids.values()),
                          "arrays": sorted(reader.PointData.keys())}), flush=True)
        pv.Delete(reader)
    if not args.png:
        return
    view = pv.CreateRenderView()
    reader = pv.XDMFReader(FileNames=[args.xmf])
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    view.ViewTime = times[args.frame if args.frame >= 0 else len(times) - 1]
    for grid in grids:
        block = pv.MergeBlocks(Input=pv.ExtractBlock(Input=reader, Selectors=["/Root/" + grid]))
        if grid == "particles":
            shape = pv.Glyph(Input=block, GlyphType="Sphere")
            shape.GlyphType.ThetaResolution = 24
            shape.GlyphType.PhiResolution = 16
            shape.ScaleArray = ["POINTS", "radius"]
            shape.ScaleFactor = 2.0  # the unit glyph is 1 across: its diameter becomes 2 r
            shape.GlyphMode = "All Points"
            colour = [0.85, 0.55, 0.2]
        else:  # quadratic edges become line segments, joined into one line per rod
            shape = pv.Tube(Input=pv.TriangleStrips(Input=pv.ExtractSurface(Input=block)))
            shape.Scalars = ["POINTS", "radius"]
            shape.VaryRadius = "By Absolute Scalar"
            shape.RadiusFactor = 1.0
            shape.NumberofSides = 16
            colour = [0.3, 0.45, 0.7]
        display = pv.Show(shape, view)
        display.ColorArrayName = ["POINTS", ""]
        display.DiffuseColor = colour
        display.AmbientColor = colour
    view.CameraPosition = [1.0, -1.6, 0.9]  # oblique, z up
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    pv.Render(view)
    pv.SaveScreenshot(args.png, view, ImageResolution=[1280, 960])
    print(json.dumps({"png": args.png}), flush=True)
    # Under Xvfb, ParaView's teardown of the OpenGL context fails (GLXBadContext) after the
    # picture is saved: leave without it.
    sys.stderr.flush()
    os._exit(0)


def outer(args):
    """Runs pvbatch on this file and judges what it printed."""
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", "pvbatch", os.path.abspath(__file__), "--inner", args.xmf,
           "--frame", str(args.frame)] + (["--png", args.png] if args.png else [])
    try:
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
        if "bad X server connection" in run.stderr:  # the virtual display was not up yet: once more
            run = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    except FileNotFoundError:
        print("render_result: needs xvfb-run and pvbatch (apt-get install paraview python3-paraview xvfb)")
        return 2
    failures = []
    errors = [line for line in (run.stdout + run.stderr).splitlines() if ERROR_LINE.search(line)]
    if errors:
        failures.append(f"ParaView printed {len(errors)} error line(s), the first: {errors[0].strip()[:200]}")
    reports = [json.loads(line) for line in run.stdout.splitlines() if line.startswith("{")]
    for r in reports:
        if "reader" not in r:
            continue
        line = (f"{r['reader']}: {r['frames']} frames (file: {r['expected_frames']}), {r['points']} points "
                f"(file: {r['expected_points']}), arrays {', '.join(r['arrays'])}")
        print(line)
        if r["frames"] != r["expected_frames"]:
            failures.append(f"{r['reader']} sees {r['frames']} frames, the file has {r['expected_frames']}")
        if r["points"] != r["expected_points"]:
            failures.append(f"{r['reader']} reads {r['points']} points, the file has {r['expected_points']}")
        wanted = set().union(*(ARRAYS[g] for g in ARRAYS))
        if not wanted <= set(r["arrays"]) and r["expected_points"] > 0:
            present = {g for g in ARRAYS if any(a in r["arrays"] for a in ARRAYS[g])}
            missing = set().union(*(ARRAYS[g] for g in present)) - set(r["arrays"])
            if missing:
                failures.append(f"{r['reader']} lacks the arrays {', '.join(sorted(missing))}")
    if len([r for r in reports if "reader" in r]) != len(READERS):
        failures.append(f"pvbatch stopped early (exit {run.returncode}): {run.stderr.strip()[-300:]}")
    if args.png and not any("png" in r for r in reports):
        failures.append("no picture was written")
    for f in failures:
        print("render_result: " + f)
    if not failures:
        print(f"render_result: {args.xmf} opens without errors" + (f"; picture {args.png}" if args.png else ""))
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("xmf", help="the result's XDMF sidecar (RESULT.xmf beside RESULT.h5)")
    ap.add_argument("--png", help="picture to write")
    ap.add_argument("--frame", type=int, default=-1, help="frame to render (default: the last)")
    ap.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.inner:
        inner(args)
        return 0
    return outer(args)


if __name__ == "__main__":
    sys.exit(main())
