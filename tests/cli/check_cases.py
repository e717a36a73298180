#!/usr/bin/python3
"""Every case under cases/ passes both the JSON Schema (cases/schema.json) and the parser.

Run by CTest as: check_cases.py BIN_DIR   (Debian's python3-jsonschema, hence /usr/bin/python3)
"""
import glob
import json
import os
import subprocess
import sys

import jsonschema

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.abspath(sys.argv[1])

schema = json.load(open(os.path.join(ROOT, "cases", "schema.json")))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)

cases = sorted(p for p in glob.glob(os.path.join(ROOT, "cases", "**", "*.json"), recursive=True)
               if os.path.basename(p) != "schema.json")
failures = []
for path in cases:
    case = json.load(open(path))
    for error in validator.iter_errors(case):
        failures.append("%s: schema: /%s: %s" % (path, "/".join(map(str, error.path)), error.message))
    programs = ["giraffe"] + ([] if "rods" in case else ["psy"])
    for program in programs:
        p = subprocess.run([os.path.join(BIN, program), "--check", path], capture_output=True, text=True)
        if p.returncode != 0:
            failures.append("%s: %s --check: %s" % (path, program, p.stderr.strip()))
    if not case.get("description"):
        failures.append("%s: no description" % path)
print("%d cases checked" % len(cases))
if failures:
    print("\n".join(failures))
    sys.exit(1)
