#!/usr/bin/python3
"""ReportCounts: the agreement counts of scripts/report.py follow rule 4 (docs/metrics.md,
"Agreement counts"): on constructed tables, a column counts as "in the paper's order" only when
every neighbouring pair of the order is separated by the paired test (Holm over the column's
pairs), as "same best" only when the best is separated from the second, and a tie that the
means alone would count is a tie.

Usage: python3 tests/test_report_counts.py --source DIR   (exit 0 when every check passes)
"""

import argparse
import importlib.util
import os
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    args = ap.parse_args()
    spec = importlib.util.spec_from_file_location("report", os.path.join(args.source, "scripts", "report.py"))
    report = importlib.util.module_from_spec(spec)
    sys.path.insert(0, os.path.join(args.source, "scripts"))
    spec.loader.exec_module(report)
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    def p_table(table):
        return lambda a, b: table.get((a, b), table.get((b, a)))

    # The zig-zag sigma case of the review: the means give the paper's order A < B < C, but
    # A - B has p 0.70: a tie, not a match (the old count said "agrees").
    order = ["A", "B", "C"]
    v, tests = report.tested_verdict(order, order, p_table({("A", "B"): 0.70, ("B", "C"): 0.001}))
    check(v == "tie", f"a tie between the best two is a tie, got {v}")
    check(report.compare_orders({"A": 1.0, "B": 1.01, "C": 2.0}, {"A": 1, "B": 2, "C": 3}, False)[2] == "agrees",
          "the means alone would have counted it")
    # Every step separated: agrees (Holm over two pairs: 2 x 0.01 and 1 x 0.02).
    v, tests = report.tested_verdict(order, order, p_table({("A", "B"): 0.01, ("B", "C"): 0.02}))
    check(v == "agrees", f"every step separated agrees, got {v}")
    check([round(q, 6) for _, _, q in tests] == [0.02, 0.02], f"Holm over the column's pairs, got {tests}")
    # Same best, separated from the second; the rest a tie or another order: best agrees.
    v, _ = report.tested_verdict(["A", "C", "B"], order, p_table({("A", "C"): 0.004, ("C", "B"): 0.5}))
    check(v == "best agrees", f"a separated best agrees, got {v}")
    # Holm makes a step unseparated: 0.03 and 0.04 over two pairs -> 0.06, 0.06.
    v, _ = report.tested_verdict(order, order, p_table({("A", "B"): 0.03, ("B", "C"): 0.04}))
    check(v == "tie", f"Holm's correction leaves the steps unseparated, got {v}")
    # Another best, separated from the paper's: disagrees; not separated: a tie.
    v, _ = report.tested_verdict(["B", "A", "C"], order, p_table({("B", "A"): 0.001, ("A", "C"): 0.001}))
    check(v == "disagrees", f"a separated other best disagrees, got {v}")
    v, _ = report.tested_verdict(["B", "A", "C"], order, p_table({("B", "A"): 0.3, ("A", "C"): 0.001}))
    check(v == "tie", f"an unseparated other best is a tie, got {v}")
    # A pair without a test (no paired seeds) separates nothing.
    v, _ = report.tested_verdict(["A", "B"], ["A", "B"], p_table({}))
    check(v == "tie", f"no test is no separation, got {v}")

    for f in failures:
        print("FAIL:", f)
    print(f"{7 - len(failures) if len(failures) <= 7 else 0} groups of checks passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
