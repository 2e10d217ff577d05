#!/usr/bin/env python3
"""Sources cite docs/, never a document outside the repository.

Fails when a file tracked by git outside results/ names a document that is not in the
repository (by default the project's external design note, matched by FORBIDDEN below). What such
a citation relied on belongs in docs/ (docs/architecture.md, "Self-contained sources"); cite the
docs/ page and section instead. Each hit is printed as `file:line: mentions NAME, ...` and the
exit status is 1 when there is any.

Usage: python3 scripts/check_self_contained.py [--root DIR] [--forbid REGEX]...
(DIR: the source tree, default this script's parent folder; without git, the tree is walked,
skipping results/, hidden folders and CMake build folders). Standard library only.
"""

import argparse
import os
import re
import subprocess
import sys

# Regular expressions, so that this file does not name the documents itself.
FORBIDDEN = (r"design\.md",)


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True).stdout
        return sorted(p for p in out.decode("utf-8").split("\0") if p)
    except (OSError, subprocess.CalledProcessError):
        files = []
        for folder, dirs, names in os.walk(root):
            dirs[:] = sorted(d for d in dirs if not d.startswith(".")
                             and not os.path.exists(os.path.join(folder, d, "CMakeCache.txt")))
            files += [os.path.relpath(os.path.join(folder, n), root).replace(os.sep, "/") for n in names]
        return sorted(files)


def hits(root, rel, patterns):
    try:
        with open(os.path.join(root, rel), "rb") as f:
            text = f.read().decode("utf-8", errors="replace")
    except OSError:
        return []  # listed by git but absent from the work tree (e.g. a deletion not committed)
    found = []
    for number, line in enumerate(text.splitlines(), start=1):
        for p in patterns:
            m = p.search(line)
            if m:
                found.append((number, m.group(0)))
    return found


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser.add_argument("--forbid", action="append", help="regular expression (default: FORBIDDEN)")
    parser.add_argument("--no-exceptions", action="store_true", help="(kept for old callers; there are none)")
    args = parser.parse_args(argv)
    patterns = [re.compile(p) for p in (args.forbid or FORBIDDEN)]

    files = [f for f in tracked_files(args.root) if not f.startswith("results/")]
    problems = []
    for rel in files:
        for number, name in hits(args.root, rel, patterns):
            problems.append(f"{rel}:{number}: mentions {name}, which is not in the repository; cite the "
                            "docs/ page that holds what it relies on")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} problem(s) in {len(files)} files")
        return 1
    print(f"self-contained: {len(files)} files, no citation of a document outside the repository")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
