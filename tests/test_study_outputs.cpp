// A user's own study (issue 19): where the commands write without --out, per-controller summary
// tables for any scenario, a results folder that reproduces itself (`y6sim rerun`).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "test_helpers.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

/// A fresh folder for one test.
fs::path workDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_outputs_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Runs y6sim with `args` in folder `cwd`; stdout and stderr into cwd/out.txt.
int runIn(const fs::path& cwd, const std::string& args) {
  const std::string cmd =
      "cd '" + cwd.string() + "' && " + std::string(Y6SIM_BINARY) + " " + args + " > out.txt 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::string kBase = test::sourcePath("tests/data/scenarios/ok_base.yaml");

TEST(DefaultOut, CommandsWithoutOutLeaveResultsUntouched) {
  // Given a folder whose results/ holds a committed reproduction
  const fs::path dir = workDir("default_out");
  fs::create_directories(dir / "results");
  std::ofstream(dir / "results" / "compare.csv") << "kept\n";
  // When run, compare and sweep are given no --out
  ASSERT_EQ(runIn(dir, "run " + kBase + " --controller pid_pos"), 0) << test::readFile((dir / "out.txt").string());
  ASSERT_EQ(runIn(dir, "compare " + kBase + " --controllers pid_pos --seeds 1-2"), 0);
  ASSERT_EQ(runIn(dir, "sweep " + kBase + " --controllers pid_pos --set wind.speed_m_s=1,2"), 0);
  // Then results/ is as it was and everything went to y6sim-out/.
  EXPECT_EQ(test::readFile((dir / "results" / "compare.csv").string()), "kept\n");
  std::size_t in_results = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "results")) in_results += e.is_regular_file();
  EXPECT_EQ(in_results, 1u);
  EXPECT_TRUE(fs::exists(dir / "y6sim-out" / "runs" / "base" / "pid_pos_seed1.json"));
  EXPECT_TRUE(fs::exists(dir / "y6sim-out" / "compare.csv"));
  EXPECT_TRUE(fs::exists(dir / "y6sim-out" / "sweep_base.csv"));
  fs::remove_all(dir);
}

std::map<std::string, std::string> readTree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = test::readFile(e.path().string());
  }
  return out;
}

/// A scenario of one's own in a folder of its own, and a copy of the Python controller.
fs::path ownStudy(const fs::path& dir) {
  const fs::path src = dir / "src";
  fs::create_directories(src / "ctrl");
  for (const char* f : {"controller.yaml", "pd.py", "y6sim_controller.py"}) {
    fs::copy_file(test::sourcePath(std::string("examples/python_pd/") + f), src / "ctrl" / f);
  }
  std::ofstream(src / "box.yaml") << "include:\n  - " << test::sourcePath("scenarios/vehicles/y6_default.yaml")
                                  << "\n  - " << test::sourcePath("scenarios/controllers/paper_gains.yaml") << R"(
name: box
controllers: [pid_pos, ann_pd]
wind: {speed_m_s: 2.0, direction_from_deg: 90.0}
gps: {preset: rtk}
trajectory:
  kind: sequence
  elements:
    - {kind: hover, point_m: [0.0, 0.0, 5.0], duration_s: 1.0}
    - {kind: polyline, waypoints_m: [[0, 0, 5], [4, 0, 5], [4, 4, 5]], speed_m_s: 2.0}
)";
  return src;
}

TEST(Rerun, ReproducesAMonteCarloWithSetAndAnExternalControllerFromItsFolderAlone) {
  const fs::path dir = workDir("rerun");
  const fs::path src = ownStudy(dir);
  // Given a Monte Carlo over the mass, a --set and an --include'd external controller
  const std::string batch = "compare " + (src / "box.yaml").string() + " --include " + (src / "ctrl/controller.yaml").string() +
                            " --controllers pid_pos,python_pd --seeds 1-3 --jobs 2 --set wind.speed_m_s=3"
                            " --set 'vehicle.mass_kg={scale_normal: 0.05, truncate: [1.5, 3]}' --out a";
  ASSERT_EQ(runIn(dir, batch), 0) << test::readFile((dir / "out.txt").string());
  // When the scenario file is gone and the folder is flown again from itself
  fs::remove(src / "box.yaml");
  ASSERT_EQ(runIn(dir, "rerun a --out b --jobs 1"), 0) << test::readFile((dir / "out.txt").string());
  // Then compare.csv, tables.md, the resolved scenario and every run JSON are byte-identical
  const auto a = readTree(dir / "a"), b = readTree(dir / "b");
  ASSERT_EQ(a.size(), b.size());
  std::size_t runs = 0;
  for (const auto& [name, content] : a) {
    if (name == "manifest.json") continue;
    EXPECT_TRUE(b.count(name) && b.at(name) == content) << name;
    runs += name.rfind("runs/", 0) == 0;
  }
  EXPECT_EQ(runs, 6u);
  EXPECT_THAT(a.at("compare.csv"), HasSubstr("seed,vehicle.mass_kg,status"));
  // and the manifest keeps the original command, the rerun's own in a field of its own.
  EXPECT_THAT(a.at("manifest.json"), HasSubstr("\"--set\",\"wind.speed_m_s=3\""));
  EXPECT_THAT(a.at("manifest.json"), HasSubstr("\"distributions\":{\"vehicle.mass_kg\":\"{scale_normal: 0.05, truncate: [1.5, 3]}\"}"));
  EXPECT_THAT(a.at("manifest.json"), Not(HasSubstr("rerun_invocation")));
  EXPECT_THAT(b.at("manifest.json"), HasSubstr("\"rerun_invocation\": {\"argv\":["));
  EXPECT_THAT(b.at("manifest.json"), HasSubstr("\"--set\",\"wind.speed_m_s=3\""));
  // The resolved scenario is a scenario validate accepts.
  EXPECT_EQ(runIn(dir, "validate a/scenarios/box.yaml"), 0) << test::readFile((dir / "out.txt").string());
  // A folder is not rerun into itself.
  EXPECT_EQ(runIn(dir, "rerun a --out a/inner"), 1);
  fs::remove_all(dir);
}

TEST(Rerun, ReproducesASweepWithFixedKeys) {
  const fs::path dir = workDir("rerun_sweep");
  const fs::path src = ownStudy(dir);
  ASSERT_EQ(runIn(dir, "sweep " + (src / "box.yaml").string() + " --set wind.speed_m_s=1,3 --fix vehicle.mass_kg=2.3 "
                       "--controllers pid_pos --seeds 1-2 --out a"), 0) << test::readFile((dir / "out.txt").string());
  fs::remove(src / "box.yaml");
  ASSERT_EQ(runIn(dir, "rerun a --out b"), 0) << test::readFile((dir / "out.txt").string());
  for (const char* f : {"sweep_box.csv", "scenarios/box.yaml", "runs/box/pid_pos_p0002_seed2.json"}) {
    EXPECT_EQ(test::readFile((dir / "a" / f).string()), test::readFile((dir / "b" / f).string())) << f;
  }
  EXPECT_THAT(test::readFile((dir / "a/scenarios/box.yaml").string()), HasSubstr("mass_kg: 2.3"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace y6sim
