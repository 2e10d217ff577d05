#!/usr/bin/python3
"""ReportHover: scripts/report_hover.py's final-hover section on a constructed results folder:
the table takes every number from summary.csv (mean and interval) and the final internals' rows,
the final hover is the trajectory's last segment, the controller that keeps moving and the
verdict on each variant (removes / reduces / does not reduce the motion) follow from the
intervals, and without a hover folder the section is empty.

Usage: python3 tests/test_report_hover.py --source DIR   (exit 0 when every check passes)
"""

import argparse
import importlib.util
import json
import os
import shutil
import sys
import tempfile


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    args = ap.parse_args()
    sys.path.insert(0, os.path.join(args.source, "scripts"))
    spec = importlib.util.spec_from_file_location("report_hover",
                                                  os.path.join(args.source, "scripts", "report_hover.py"))
    rh = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(rh)
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    work = tempfile.mkdtemp(prefix="y6sim_report_hover_")
    try:
        check(rh.hover_section(work) == [], "no hover folder: no section")
        hover = os.path.join(work, "hover")
        # Controllers A (keeps moving), B, C in the base; variants v_gone, v_less, v_same fly A.
        manifest = {
            "controllers": [{"name": n, "display_name": n.upper() + "!"} for n in ("ca", "cb", "cc")],
            "paper": {},
            "batch": {"command": "compare", "scenarios": ["base", "v_gone", "v_less", "v_same"],
                      "controllers": ["ca", "cb", "cc"]},
            "metrics": [{"name": "mean_speed", "unit": "m/s", "definition": "mean |v|"},
                        {"name": "period", "unit": "s", "definition": "from maxima, band 0.05 m"}],
        }
        write(os.path.join(hover, "manifest.json"), json.dumps(manifest))
        rows = ["scenario,controller,runs,completed,segment,metric,n,mean,std,ci95_lo,ci95_hi"]

        def add(s, c, seg, m, n, mean, lo, hi, runs=10, done=10):
            rows.append(f"{s},{c},{runs},{done},{seg},{m},{n},{mean},0.1,{lo},{hi}")

        for s, c, speed in [("base", "ca", (0.6, 0.55, 0.65)), ("base", "cb", (0.07, 0.06, 0.08)),
                            ("base", "cc", (0.19, 0.17, 0.21)), ("v_gone", "ca", (0.15, 0.12, 0.18)),
                            ("v_less", "ca", (0.35, 0.3, 0.4)), ("v_same", "ca", (0.58, 0.5, 0.66))]:
            add(s, c, "hover_last", "mean_speed", 10, *speed)
            add(s, c, "whole", "mean_speed", 10, 9.0, 8.0, 10.0)  # another segment: not the hover's
            for m, v in [("ptp_x", 0.31), ("ptp_y", 0.77), ("ptp_z", 0.12)]:
                add(s, c, "hover_last", m, 10, v, v - 0.01, v + 0.01)
            add(s, c, "hover_last", "period", 7 if c == "ca" else 0, 1.93 if c == "ca" else "nan",
                1.9 if c == "ca" else "nan", 1.96 if c == "ca" else "nan")
            if c == "ca":
                add(s, c, "final_internals", "u_x", 10, 0.5, 0.4, 0.6)
                add(s, c, "final_internals", "alpha_x", 10, 2.41, 2.3, 2.5)
        write(os.path.join(hover, "summary.csv"), "\n".join(rows) + "\n")
        for s in ["base", "v_gone", "v_less", "v_same"]:
            run = {"trajectory_segments": [{"name": "first"}, {"name": "hover_last"}],
                   "final_internals": {"u_x": 0.5, "alpha_x": 2.4}}
            write(os.path.join(hover, "runs", s, "ca_seed1.json"), json.dumps(run))
            write(os.path.join(hover, "scenarios", s + ".yaml"), f"name: {s}\ndescription: what {s} changes\n")
        lines = rh.hover_section(work, claim="it converges to hover")
        text = "\n".join(lines)
        check(lines[0].startswith("## "), "a heading first")
        check("The paper: it converges to hover" in text, "the claim is shown")
        check("`hover_last`" in text and "9 [8, 10]" not in text, "the final hover is the last segment")
        check("| `base` | hover_last | CA! | 10/10 | 0.6 [0.55, 0.65] | 0.31 [0.3, 0.32] | 0.77 [0.76, 0.78] | "
              "0.12 [0.11, 0.13] | 1.93 [1.9, 1.96] (n = 7) | 2.41 [2.3, 2.5] |" in text,
              "the base row of the moving controller, numbers from summary.csv")
        check("| `base` | hover_last | CB! | 10/10 | 0.07 [0.06, 0.08] |" in text and "| none | n/a |" in text,
              "a controller without a period shows none, without internals n/a")
        check("| `base` | first | CA! | - | n/a |" in text, "the segment before the last has its own rows")
        check("u_x at the end" not in text and "alpha_x at the end" in text, "only the learning rates tabulated")
        check("CA! keeps moving" in text and "CB! keeps moving" not in text, "the mover from the intervals")
        check("0.07-0.19 m/s for the others" in text, "the others' range from the numbers")
        check("ptp_y 0.77" in text, "its largest swing named")
        check("Removes the motion" in text and "`v_gone` (0.15 [0.12, 0.18] m/s)" in text.split("Removes")[1]
              .split("\n")[0], "v_gone's interval is within the others': removes")
        check("`v_less`" in text.split("Reduces it")[1].split("\n")[0], "v_less is below the base only: reduces")
        check("`v_same`" in text.split("Does not reduce")[1].split("\n")[0], "v_same overlaps the base")
        check("- `v_gone`: what v_gone changes" in text, "the variant's description")
        check("**The mechanism**" in text, "the mechanism paragraph")
        # No controller separated above the others: no mover, no verdicts.
        rows[:] = [r for r in rows if not r.startswith("base,ca,")]
        add("base", "ca", "hover_last", "mean_speed", 10, 0.2, 0.1, 0.3)
        write(os.path.join(hover, "summary.csv"), "\n".join(rows) + "\n")
        text = "\n".join(rh.hover_section(work))
        check("no controller's final-hover mean speed is separated above all the others'" in text, "no mover said")
        check("Removes the motion" not in text, "no verdict without a mover")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAIL:", f)
    print(f"{'FAILED' if failures else 'passed'}: report_hover ({len(failures)} failures)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
