#!/usr/bin/env python3
"""No scenario fact, controller name or paper number in scripts/*.py (issue 20, part 8).

The scripts read every such fact from the outputs y6sim writes (manifest.json: the controllers,
the metrics, the paper's tables, claims and statements; summary.csv, pairs.csv, compare.csv) and
from the docs (docs/reproduction.md's assumptions). This check tokenizes each script and looks
at its string and number literals (comments and docstrings are free text and not checked):

  1. no string literal names a registered controller (name or display name, as words), or a
     scenario (the `name:` of a file under scenarios/);
  2. no number literal with a fractional part equals a number of
     scenarios/paper/paper_tables.yaml;
  3. no string literal states a quantity with a unit (`5 m/s`, `10 Hz`, `0.1 s`, `2-4 cm`, `50 deg`):
     a scenario's quantities are in its file.

Each finding is printed as `file:line: what` and the exit status is 1 when there is any.

Usage: python3 scripts/check_script_facts.py --root DIR --y6sim BIN   (BIN: the y6sim binary,
for `controllers`). Standard library only. ctest runs it (test ScriptFacts), and
tests/test_source_checks.py runs it on a deliberately bad tree.
"""

import argparse
import glob
import io
import os
import re
import subprocess
import sys
import tokenize

QUANTITY = re.compile(r"(?<![\w.^])\d+(\.\d+)?(-\d+(\.\d+)?)? ?(m/s\^2|m/s|Hz|deg|cm|mm|ms|kg|m|s|N)(?![\w/^])")
NUMBER = re.compile(r"-?\d+\.\d+(?:[eE][-+]?\d+)?|-?\d+[eE][-+]?\d+|-?\d+")


def controller_names(y6sim):
    """Names and display names of the registry (`y6sim controllers`: name, then display name)."""
    out = subprocess.run([y6sim, "controllers"], capture_output=True, text=True, check=True).stdout
    names = set(subprocess.run([y6sim, "controllers", "--names"], capture_output=True, text=True,
                               check=True).stdout.split())
    found = set(names)
    lines = out.splitlines()
    if lines and "display" in lines[0] and "level" in lines[0]:
        start, end = lines[0].index("display"), lines[0].index("level")
        for line in lines[1:]:
            words = line.split()
            if words and not line.startswith(" "):  # every registered controller, listed or not
                found.add(words[0])
                found.add(line[start:end].strip())  # a display name may hold spaces
    return found


def scenario_names(root):
    names = set()
    for path in glob.glob(os.path.join(root, "scenarios", "**", "*.yaml"), recursive=True):
        with open(path) as f:
            for line in f:
                m = re.match(r"name:\s*(\S+)", line)
                if m:
                    names.add(m.group(1).strip("'\""))
    return names


def paper_numbers(root):
    path = os.path.join(root, "scenarios", "paper", "paper_tables.yaml")
    nums = set()
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0]
            for m in NUMBER.finditer(line):
                v = float(m.group(0))
                if v != int(v):
                    nums.add(v)
    return nums


def literals(path):
    """(line, kind, text) of the string and number literals of a script, docstrings left out."""
    with open(path) as f:
        toks = list(tokenize.generate_tokens(f.readline))
    out = []
    for i, t in enumerate(toks):
        if t.type == tokenize.STRING:
            prev = toks[i - 1].type if i else tokenize.NEWLINE
            nxt = toks[i + 1].type if i + 1 < len(toks) else tokenize.NEWLINE
            if prev in (tokenize.INDENT, tokenize.DEDENT, tokenize.NEWLINE, tokenize.NL) and \
                    nxt in (tokenize.NEWLINE, tokenize.NL, tokenize.ENDMARKER):
                continue  # a docstring (or a bare string statement)
            out.append((t.start[0], "string", t.string))
        elif t.type == tokenize.NUMBER:
            out.append((t.start[0], "number", t.string))
    return out


def check(root, y6sim):
    ctrl = controller_names(y6sim)
    scen = scenario_names(root)
    paper = paper_numbers(root)
    word = lambda n: re.compile(r"(?<![\w-])" + re.escape(n) + r"(?![\w-])")
    patterns = [(n, word(n), "controller") for n in sorted(ctrl)] + \
               [(n, word(n), "scenario") for n in sorted(scen)]
    findings = []
    for path in sorted(glob.glob(os.path.join(root, "scripts", "*.py"))):
        rel = os.path.relpath(path, root)
        for line, kind, text in literals(path):
            if kind == "number":
                try:
                    v = float(text)
                except ValueError:
                    continue
                if v in paper:
                    findings.append(f"{rel}:{line}: the paper's number {text} (read it from the manifest)")
                continue
            for name, pat, what in patterns:
                if pat.search(text):
                    findings.append(f"{rel}:{line}: names the {what} '{name}' in {text[:60]!r}")
            m = QUANTITY.search(text)
            if m:
                findings.append(f"{rel}:{line}: states the quantity '{m.group(0)}' in {text[:60]!r} "
                                "(a scenario's quantities are in its file)")
    return findings


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--y6sim", required=True)
    args = ap.parse_args(argv)
    findings = check(args.root, args.y6sim)
    for f in findings:
        print(f)
    print(f"{len(findings)} finding(s) in scripts/*.py", file=sys.stderr)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
