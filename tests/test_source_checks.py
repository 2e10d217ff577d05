#!/usr/bin/env python3
"""The source-tree checks fail when they must: scripts/check_layers.py and
scripts/check_self_contained.py run on small temporary trees with deliberate violations.

Each case builds a tree, runs the script and asserts its exit status and the exact line it
prints. Standard library only.

Usage (ctest runs it from tests/sources.cmake):
  python3 tests/test_source_checks.py --source .
"""

import argparse
import os
import subprocess
import sys
import tempfile
import unittest

SOURCE = None  # the repository root, set from --source


def script(name):
    return os.path.join(SOURCE, "scripts", name)


def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def run(name, *args):
    p = subprocess.run([sys.executable, script(name), *args], capture_output=True, text=True)
    return p.returncode, p.stdout.splitlines()


# A small tree that obeys every rule: each layer includes only layers below it, cli includes
# everything, control reads its YAML block through config.
CLEAN = {
    "include/y6sim/model/vehicle.hpp": '#pragma once\n#include <Eigen/Core>\n',
    "include/y6sim/model/mixer.hpp": '#pragma once\n#include "y6sim/model/vehicle.hpp"\n',
    "src/model/mixer.cpp": '#include "y6sim/model/mixer.hpp"\n#include <cmath>\n',
    "include/y6sim/environment/wind.hpp": '#pragma once\n#include "y6sim/model/vehicle.hpp"\n',
    "include/y6sim/sensing/gps.hpp": '#pragma once\n#include "y6sim/environment/wind.hpp"\n',
    "include/y6sim/config/config.hpp": '#pragma once\n#include <yaml-cpp/yaml.h>\n',
    "include/y6sim/control/pid.hpp": '#pragma once\n#include "y6sim/config/config.hpp"\n',
    "include/y6sim/scenario/loaders.hpp": '#pragma once\n#include "y6sim/config/config.hpp"\n'
                                          '#include "y6sim/sensing/gps.hpp"\n',
    "include/y6sim/study/batch.hpp": '#pragma once\n#include "y6sim/scenario/loaders.hpp"\n',
    "src/cli/commands.hpp": '#pragma once\n#include "y6sim/study/batch.hpp"\n',
    "src/cli/run.cpp": '#include "cli/commands.hpp"\n#include "y6sim/control/pid.hpp"\n',
    "src/main.cpp": '#include "cli/commands.hpp"\n',
}


class LayerCheck(unittest.TestCase):
    def tree(self, extra):
        d = tempfile.TemporaryDirectory()
        self.addCleanup(d.cleanup)
        for rel, text in {**CLEAN, **extra}.items():
            write(d.name, rel, text)
        return d.name

    def expect_violation(self, extra, line):
        rc, out = run("check_layers.py", "--root", self.tree(extra))
        self.assertEqual(rc, 1, f"expected a violation, got exit {rc}: {out}")
        self.assertIn(line, out)

    def test_clean_tree_passes(self):
        rc, out = run("check_layers.py", "--root", self.tree({}))
        self.assertEqual(rc, 0, out)
        self.assertEqual(out, ["layers ok: 12 files, layers model < environment < sensing < config < "
                               "control < scenario < study < cli"])

    def test_upward_include_from_a_model_header(self):
        self.expect_violation(
            {"include/y6sim/model/mixer.hpp": '#pragma once\n\n#include "y6sim/control/pid.hpp"\n'},
            "include/y6sim/model/mixer.hpp:3: layer model includes y6sim/control/pid.hpp (layer control)")

    def test_scenario_must_not_include_the_study_layer(self):
        self.expect_violation(
            {"src/scenario/scenario.cpp": '#include "y6sim/scenario/loaders.hpp"\n#include "y6sim/study/batch.hpp"\n'},
            "src/scenario/scenario.cpp:2: layer scenario includes y6sim/study/batch.hpp (layer study)")

    def test_yaml_cpp_in_sensing(self):
        self.expect_violation(
            {"src/sensing/gps.cpp": '#include "y6sim/sensing/gps.hpp"\n#include <yaml-cpp/yaml.h>\n'},
            "src/sensing/gps.cpp:2: layer sensing includes yaml-cpp/yaml.h (yaml-cpp)")

    def test_config_in_environment(self):
        self.expect_violation(
            {"include/y6sim/environment/wind.hpp": '#pragma once\n#include "y6sim/config/config.hpp"\n'},
            "include/y6sim/environment/wind.hpp:2: layer environment includes y6sim/config/config.hpp "
            "(layer config)")

    def test_cli_quoted_include_from_a_lower_layer(self):
        self.expect_violation(
            {"src/study/batch.cpp": '#include "cli/commands.hpp"\n'},
            "src/study/batch.cpp:1: layer study includes cli/commands.hpp (layer cli)")

    def test_folder_that_is_no_layer(self):
        self.expect_violation({"src/util/strings.cpp": "int x;\n"},
                              "src/util/strings.cpp:1: is in no layer (expected src/<layer>/ or "
                              "include/y6sim/<layer>/, layers: model, environment, sensing, config, "
                              "control, scenario, study, cli)")

    def test_header_outside_the_layers(self):
        self.expect_violation(
            {"src/study/batch.cpp": '#include "y6sim/old_flat_header.hpp"\n'},
            "src/study/batch.cpp:1: layer study includes y6sim/old_flat_header.hpp (no layer)")


class SelfContainedCheck(unittest.TestCase):
    # A stand-in for the external document, so that this file does not name the real one.
    FORBID = r"outside_notes\.md"

    def repo(self, files, git=True):
        d = tempfile.TemporaryDirectory()
        self.addCleanup(d.cleanup)
        for rel, text in files.items():
            write(d.name, rel, text)
        if git:
            for cmd in (["init", "-q"], ["add", "-A"]):
                subprocess.run(["git", "-C", d.name, *cmd], check=True, capture_output=True)
        return d.name

    def test_citation_in_a_tracked_file_fails(self):
        root = self.repo({"src/a.cpp": "// ok\n// see outside_notes.md section 3\n", "docs/x.md": "fine\n"})
        rc, out = run("check_self_contained.py", "--root", root, "--forbid", self.FORBID, "--no-exceptions")
        self.assertEqual(rc, 1, out)
        self.assertIn("src/a.cpp:2: mentions outside_notes.md, which is not in the repository; cite the "
                      "docs/ page that holds what it relies on", out)

    def test_results_and_untracked_files_are_not_checked(self):
        root = self.repo({"results/REPORT.md": "outside_notes.md\n", "docs/x.md": "fine\n"})
        write(root, "scratch.txt", "outside_notes.md\n")  # untracked
        rc, out = run("check_self_contained.py", "--root", root, "--forbid", self.FORBID, "--no-exceptions")
        self.assertEqual(rc, 0, out)

    def test_without_git_the_tree_is_walked_without_build_folders(self):
        root = self.repo({"README.md": "outside_notes.md\n", "build/CMakeCache.txt": "outside_notes.md\n"},
                         git=False)
        rc, out = run("check_self_contained.py", "--root", root, "--forbid", self.FORBID, "--no-exceptions")
        self.assertEqual(rc, 1, out)
        self.assertEqual(len([line for line in out if "mentions" in line]), 1, out)
        self.assertTrue(out[0].startswith("README.md:1: mentions"), out)


def main():
    global SOURCE
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True)
    args, rest = parser.parse_known_args()
    SOURCE = os.path.abspath(args.source)
    unittest.main(argv=[sys.argv[0], "-v", *rest])


if __name__ == "__main__":
    main()
