#!/usr/bin/env python3
"""ParaView opens results without an error line and renders them (scripts/render_result.py):
the paper's 6.1 impact and the small shaken sieve, each over a short window.
Usage: test_paraview.py BUILD/bin   (registered only where pvbatch and xvfb-run exist)"""
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASES = [("6.1_elastic", "0.002"), ("6.3_sieve_small_shaken_sample1", "0.01")]


def main() -> int:
    bin_dir = Path(sys.argv[1])
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for case, end in CASES:
            result = Path(tmp) / f"{case}.h5"
            subprocess.run([str(bin_dir / "giraffe"), str(ROOT / "cases/paper" / case / "case.json"),
                            "--set", f"/time/end={end}", "-o", str(result), "--quiet"], check=True,
                           stdout=subprocess.DEVNULL)
            run = subprocess.run(["/usr/bin/python3", str(ROOT / "scripts/render_result.py"),
                                  str(result.with_suffix(".xmf")), "--png", str(result.with_suffix(".png"))],
                                 capture_output=True, text=True)
            print(run.stdout, end="")
            ok = run.returncode == 0 and result.with_suffix(".png").stat().st_size > 10000
            print(f"{case}: {'ok' if ok else 'FAILED'}")
            failed += not ok
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
