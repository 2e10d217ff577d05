#!/usr/bin/python3
"""ReportClaims: scripts/report.py judges the paper's central claims from the data (issue 26):
on constructed pairs and summaries, a relative_difference claim is "reproduced" only when the
paired test separates the two controllers in the paper's direction and the paper's value lies in
our interval, "direction reproduced, size not" when only the first holds, and "not reproduced"
otherwise; ordering sentences say ">" where higher is better; a scenario's sensitivity variants
are the `<scenario>_<suffix>` runs that do not belong to a longer paper scenario; a scenario's
comment header becomes paragraphs and, for a table laid out in columns, a text block.

Usage: python3 tests/test_report_claims.py --source DIR   (exit 0 when every check passes)
"""

import argparse
import importlib.util
import os
import sys


class FakeManifest:
    """The parts of scripts/manifest.py's Manifest that the claim readers use."""

    def __init__(self, paper_a, paper_b):
        self.tables = [{"id": "t3", "title": "Table T", "scenario": "line", "columns": [
            {"title": "MAE (m)", "metric": "mae", "higher_is_better": False,
             "paper": {"ann": paper_a, "pid": paper_b}}]}]
        self.sweeps = []
        self.claims = [{"id": "c", "kind": "relative_difference", "text": "ANN below PID",
                        "table": "t3", "metric": "mae", "a": "ann", "b": "pid"}]

    def table(self, table_id):
        return next((t for t in self.tables if t["id"] == table_id), None)

    def display(self, c):
        return c.upper()

    def ordered(self, names):
        return sorted(set(names))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    args = ap.parse_args()
    sys.path.insert(0, os.path.join(args.source, "scripts"))
    spec = importlib.util.spec_from_file_location("report", os.path.join(args.source, "scripts", "report.py"))
    report = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(report)
    failures, checks = [], []

    def check(ok, what):
        checks.append(what)
        if not ok:
            failures.append(what)

    def judged(paper_a, paper_b, mean_b, diff, lo, hi, p):
        """The verdict line of the y6sim pipeline for one constructed paired comparison."""
        mf = FakeManifest(paper_a, paper_b)
        values = report.Values()
        values.summary[("line", "pid", "whole", "mae")] = report.Stat(10, mean_b, 0.1, mean_b - 0.1, mean_b + 0.1)
        values.summary[("line", "ann", "whole", "mae")] = report.Stat(10, mean_b + diff, 0.1, 0, 0)
        values.diffs[("line", "pid", "ann", "mae")] = (10, -diff, -hi, -lo)  # stored the other way round
        values.pairs[("line", "pid", "ann", "mae")] = p
        counts = {("line", "ann"): (10, 10, {}), ("line", "pid"): (10, 10, {})}
        lines = report.claim_relative(mf, values, counts, mf.claims[0])
        return lines[1] if len(lines) > 1 else ""

    # Paper: (1.356 - 3.429) / 3.429 = -60 %.
    line = judged(1.356, 3.429, 2.0, -1.2, -1.4, -1.0, 0.001)  # ours -60 % [-70, -50]
    check("**reproduced** (direction and size)" in line, f"inside the interval and separated: {line}")
    check("-60 %" in line, f"our relative difference from the paired mean, read back in order: {line}")
    line = judged(1.356, 3.429, 2.0, -0.18, -0.2, -0.16, 0.001)  # ours -9 % [-10, -8]
    check("direction reproduced, size not" in line, f"separated, paper outside: {line}")
    line = judged(1.356, 3.429, 2.0, 0.16, 0.1, 0.2, 0.001)  # ours +8 %, ANN worse
    check("opposite direction" in line, f"separated the other way: {line}")
    line = judged(1.356, 3.429, 2.0, -1.2, -2.4, 0.1, 0.3)  # wide interval holding -60 %, p 0.3
    check("do not separate" in line, f"a tie is not a reproduction, even with the paper's value inside: {line}")

    mf = FakeManifest(1.0, 2.0)
    check(report.order_text(mf, ["ann", "pid"], higher=True) == "ANN > PID", "higher is better reads >")
    check(report.order_text(mf, ["ann", "pid"]) == "ANN < PID", "lower is better reads <")

    report.BASE_NAMES.clear()
    report.BASE_NAMES.update({"authors_zigzag", "authors_zigzag_line"})
    counts = {(s, "c"): (1, 1, {}) for s in ("authors_zigzag", "authors_zigzag_as_measured",
                                             "authors_zigzag_line", "authors_zigzag_line_as_measured")}
    got = report.variants_of(counts, "authors_zigzag")
    check(got == [("authors_zigzag_as_measured", "as measured")], f"variants of the shorter base only: {got}")
    got = report.variants_of(counts, "authors_zigzag_line")
    check(got == [("authors_zigzag_line_as_measured", "as measured")], f"variants of the longer base: {got}")

    # A scenario's comment header in the report: prose joined into paragraphs, a table laid out
    # in columns kept in a text block, indented prose still prose.
    md = report.header_markdown(["Prose one", "and two:", "  key: v      source a", "               and more",
                                 "", "Next.", "  indented prose", "  goes on"])
    want = ("Prose one and two:\n\n```text\n  key: v      source a\n               and more\n```\n\n"
            "Next.\n\nindented prose goes on")
    check(md == want, f"header as Markdown: {md!r}")

    for f in failures:
        print("FAIL:", f)
    print(f"{len(checks) - len(failures)} checks passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
