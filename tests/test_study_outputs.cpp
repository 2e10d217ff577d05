// A user's own study (issue 19): where the commands write without --out, per-controller summary
// tables for any scenario, a results folder that reproduces itself (`y6sim rerun`).
#include <gtest/gtest.h>

#include <sys/stat.h>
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
  // A manifest that is a FIFO (a read would block for ever) is refused at once.
  fs::create_directories(dir / "fifo");
  ASSERT_EQ(::mkfifo((dir / "fifo/manifest.json").c_str(), 0644), 0);
  EXPECT_EQ(runIn(dir, "rerun fifo --out c"), 1);
  EXPECT_THAT(test::readFile((dir / "out.txt").string()), HasSubstr("fifo/manifest.json: not a complete y6sim manifest: not a regular file"));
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

TEST(SummaryTables, AScenarioOfOnesOwnGetsPerControllerTablesWithItsMetricNames) {
  const fs::path dir = workDir("tables");
  const fs::path src = ownStudy(dir);
  ASSERT_EQ(runIn(dir, "compare " + (src / "box.yaml").string() + " --seeds 1-8 --jobs 2 --segments --out a"
                       " --set 'wind.speed_m_s={uniform: [0, 6]}'"), 0) << test::readFile((dir / "out.txt").string());
  const std::string md = test::readFile((dir / "a/tables.md").string());
  // A row per controller, a column per error metric of docs/metrics.md, runs and statuses
  EXPECT_THAT(md, HasSubstr("### Summary — scenario `box`, whole flight"));
  EXPECT_THAT(md, HasSubstr("| controller | runs | statuses | euclidean (m) | rmse (m) | mae (m) | std (m) | contour (m) | max_deviation (m) |"));
  EXPECT_THAT(md, HasSubstr("| pid_pos | 8/8 | 8 completed | "));
  EXPECT_THAT(md, HasSubstr("| ann_pd | 8/8 | 8 completed | "));
  // per segment with --segments, the draw's bins, and what the controllers were told
  EXPECT_THAT(md, HasSubstr("### Summary — scenario `box`, segment `polyline_1`"));
  EXPECT_THAT(md, HasSubstr("### `euclidean` against the draw of `wind.speed_m_s` — scenario `box`"));
  EXPECT_THAT(md, HasSubstr("the controllers know the nominal values (wind.speed_m_s 3)"));
  // and none of the paper's words or numbers.
  EXPECT_THAT(md, Not(HasSubstr("Euc.")));
  EXPECT_THAT(md, Not(HasSubstr("paper")));
  fs::remove_all(dir);
}

TEST(ControllersKnow, TheNominalVehicleUnlessTold) {
  const fs::path dir = workDir("knows");
  const fs::path src = ownStudy(dir);
  const std::string batch = "compare " + (src / "box.yaml").string() +
                            " --controllers pid_pos --seeds 1-2 --set 'vehicle.mass_kg={uniform: [2.5, 2.7]}' --out ";
  ASSERT_EQ(runIn(dir, batch + "nominal"), 0);
  ASSERT_EQ(runIn(dir, batch + "truth --set controller_model.knows=truth"), 0) << test::readFile((dir / "out.txt").string());
  const std::string a = test::readFile((dir / "nominal/runs/box/pid_pos_seed1.json").string());
  const std::string b = test::readFile((dir / "truth/runs/box/pid_pos_seed1.json").string());
  // The same draw flown, by a controller told the nominal 2.6 kg or the draw itself.
  const auto field = [](const std::string& text, const std::string& key) {
    const std::size_t at = text.find("\"" + key + "\": ");
    return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
  };
  EXPECT_EQ(field(a, "parameters"), field(b, "parameters"));
  EXPECT_NE(a.substr(a.find("\"segments\": [\n")), b.substr(b.find("\"segments\": [\n")));
  EXPECT_THAT(test::readFile((dir / "truth/tables.md").string()), HasSubstr("controller_model.knows: truth"));
  // `knows` belongs to the scenario, not to one controller.
  EXPECT_EQ(runIn(dir, batch + "bad --set pid_pos.controller_model.knows=truth"), 1);
  EXPECT_THAT(test::readFile((dir / "out.txt").string()),
              HasSubstr("pid_pos.controller_model.knows: is a property of the scenario: give it in the top-level "
                        "controller_model block, got 'truth'"));
  fs::remove_all(dir);
}

TEST(ListRuns, AShardListsItsOwnRunsAndAnEstimate) {
  const fs::path dir = workDir("list_runs");
  ASSERT_EQ(runIn(dir, "compare " + kBase + " --seeds 1-4 --list-runs --shard 2/3 --out x"), 0);
  const std::string out = test::readFile((dir / "out.txt").string());
  // Runs 1, 4 and 7 of the 8 (i mod 3 = 1), then the estimate of those three.
  EXPECT_THAT(out, HasSubstr("1\tbase\t-\tpid_pos\t2\tx/runs/base/pid_pos_seed2.json\n"));
  EXPECT_THAT(out, HasSubstr("4\tbase\t-\tann_pd\t1\t"));
  EXPECT_THAT(out, HasSubstr("7\tbase\t-\tann_pd\t4\t"));
  EXPECT_THAT(out, Not(HasSubstr("0\tbase\t")));
  EXPECT_THAT(out, HasSubstr("estimate: 3 runs, 15.25 s simulated; at "));
  EXPECT_THAT(out, HasSubstr(" x real time (run 1 flown for up to 2 s and timed on this machine) about "));
  EXPECT_FALSE(fs::exists(dir / "x"));
  fs::remove_all(dir);
}

TEST(Resume, IntoAFolderOfAnotherBatchIsRefusedNamingBothHashes) {
  const fs::path dir = workDir("resume_other");
  ASSERT_EQ(runIn(dir, "compare " + kBase + " --controllers pid_pos --seeds 1-2 --out a"), 0);
  const std::string before = test::readFile((dir / "a/runs/base/pid_pos_seed1.json").string());
  // Given the same scenario with another --set, when resumed into the first batch's folder
  EXPECT_EQ(runIn(dir, "compare " + kBase + " --controllers pid_pos --seeds 1-2 --set wind.speed_m_s=4 --resume --out a"), 1);
  // Then it is refused with both hashes and what differs, and nothing is flown or written.
  const std::string err = test::readFile((dir / "out.txt").string());
  EXPECT_THAT(err, HasSubstr("error: --resume: a holds another batch (a/runs/base/pid_pos_seed1.json: batch "));
  EXPECT_THAT(err, HasSubstr("; this batch: "));
  EXPECT_THAT(err, HasSubstr("a scenario's content, a --set, an --include or the seeds; use another --out"));
  EXPECT_EQ(test::readFile((dir / "a/runs/base/pid_pos_seed1.json").string()), before);
  // Other controllers: named.
  EXPECT_EQ(runIn(dir, "compare " + kBase + " --controllers pid_pos,ann_pd --seeds 1-2 --resume --out a"), 1);
  EXPECT_THAT(test::readFile((dir / "out.txt").string()), HasSubstr("controllers pid_pos there, pid_pos,ann_pd here"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace y6sim
