#!/usr/bin/env python3
"""The layer rule of docs/architecture.md, checked over the #include lines of src/ and include/.

Layers, bottom to top: model < environment < sensing < config < control < scenario < study < cli.
A file's layer is the first folder below src/ or include/y6sim/ (src/main.cpp belongs to cli).
Rules:
  1. a file of layer L includes y6sim headers of layers <= L only (cli may include all);
  2. files of model/, environment/ and sensing/ include neither yaml-cpp nor config/ (the YAML
     readers of their blocks live in scenario/loaders.hpp);
  3. every file and every included y6sim header is in a known layer.
Each violation is printed as `file:line: layer X includes Y (layer Z)` (or a sentence saying why
it has no layer), and the exit status is 1 when there is any.

Usage: python3 scripts/check_layers.py [--root DIR]   (DIR: the source tree, default: this
script's parent folder). Standard library only. ctest runs it (label `layers`), and
tests/test_source_checks.py runs it on deliberately bad trees.
"""

import argparse
import os
import re
import sys

LAYERS = ("model", "environment", "sensing", "config", "control", "scenario", "study", "cli")
RANK = {name: i for i, name in enumerate(LAYERS)}
NO_YAML = ("model", "environment", "sensing")
EXTENSIONS = (".hpp", ".h", ".cpp", ".cc")

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def layer_of_file(rel):
    """The layer of a file, from its path relative to the root (None: in no layer)."""
    parts = rel.split("/")
    if parts[0] == "include":
        if len(parts) < 4 or parts[1] != "y6sim":
            return None
        return parts[2] if parts[2] in RANK else None
    if parts[0] == "src":
        if len(parts) == 2:
            return "cli" if parts[1] == "main.cpp" else None
        return parts[1] if parts[1] in RANK else None
    return None


def layer_of_include(target):
    """The layer of a quoted include: `y6sim/<layer>/...` or, inside src/, `<layer>/...`."""
    parts = target.split("/")
    if parts[0] == "y6sim":
        return parts[1] if len(parts) > 2 and parts[1] in RANK else None
    return parts[0] if len(parts) > 1 and parts[0] in RANK else None


def source_files(root):
    for top in ("src", "include"):
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            dirs.sort()
            for name in sorted(files):
                if name.endswith(EXTENSIONS):
                    path = os.path.join(folder, name)
                    yield os.path.relpath(path, root).replace(os.sep, "/")


def check_file(root, rel):
    layer = layer_of_file(rel)
    if layer is None:
        return [f"{rel}:1: is in no layer (expected src/<layer>/ or include/y6sim/<layer>/, layers: "
                f"{', '.join(LAYERS)})"]
    problems = []
    with open(os.path.join(root, rel), encoding="utf-8") as f:
        for number, line in enumerate(f, start=1):
            m = INCLUDE.match(line)
            if not m:
                continue
            bracket, target = m.groups()
            if layer in NO_YAML and (target.startswith("yaml-cpp/") or target == "yaml.h"):
                problems.append(f"{rel}:{number}: layer {layer} includes {target} (yaml-cpp)")
                continue
            if bracket == "<":
                continue
            if target.startswith("y6sim/") or "/" in target:
                to = layer_of_include(target)
                if to is None:
                    if target.startswith("y6sim/"):
                        problems.append(f"{rel}:{number}: layer {layer} includes {target} (no layer)")
                    continue
                # config sits above model, environment and sensing, so rule 1 also keeps
                # config/ (and the YAML it reads) out of them.
                if layer != "cli" and RANK[to] > RANK[layer]:
                    problems.append(f"{rel}:{number}: layer {layer} includes {target} (layer {to})")
    return problems


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    args = parser.parse_args(argv)
    if not os.path.isdir(os.path.join(args.root, "src")):
        print(f"{args.root}: no src/ folder", file=sys.stderr)
        return 2
    files = list(source_files(args.root))
    problems = [p for rel in files for p in check_file(args.root, rel)]
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} layer violation(s) in {len(files)} files (docs/architecture.md)")
        return 1
    print(f"layers ok: {len(files)} files, layers {' < '.join(LAYERS)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
