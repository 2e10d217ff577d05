#!/usr/bin/python3
"""ScriptFactsCatchViolations: scripts/check_script_facts.py fails on a tree whose script names a
controller, a scenario or a paper number, or states a quantity with a unit, and passes on the
same tree without them (so that the ScriptFacts test on the real tree can fail).

Usage: python3 tests/test_script_facts.py --source DIR --y6sim BIN
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--y6sim", required=True)
    args = ap.parse_args()
    checker = os.path.join(args.source, "scripts", "check_script_facts.py")
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        os.makedirs(os.path.join(tmp, "scripts"))
        shutil.copytree(os.path.join(args.source, "scenarios"), os.path.join(tmp, "scenarios"))
        bad = os.path.join(tmp, "scripts", "bad.py")

        def run(body):
            with open(bad, "w") as f:
                f.write('"""A docstring may say pid_pos, zigzag_line, 1.331 and 5 m/s."""\n' + body)
            proc = subprocess.run([sys.executable, checker, "--root", tmp, "--y6sim", args.y6sim],
                                  capture_output=True, text=True)
            return proc.returncode, proc.stdout

        rc, out = run("x = 1  # a comment may say ANN-PD\n")
        if rc != 0:
            failures.append(f"a clean script fails: {out}")
        for body, what in (('name = "pid_pos"\n', "controller 'pid_pos'"),
                           ('label = f"{x} ANN-PD wins"\n', "controller 'ANN-PD'"),
                           ('label = "the open loop row"\n', "controller 'open loop'"),
                           ('s = "zigzag_line"\n', "scenario 'zigzag_line'"),
                           ("mae = 1.331\n", "paper's number 1.331"),
                           ('t = "a 5 m/s crosswind"\n', "quantity '5 m/s'"),
                           ('t = "GPS (10 Hz, 2-4 cm noise)"\n', "quantity '10 Hz'")):
            rc, out = run(body)
            if rc == 0 or what not in out:
                failures.append(f"{body.strip()!r}: expected a finding naming {what}, got exit {rc}: {out.strip()}")
    for f in failures:
        print("FAIL:", f)
    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
