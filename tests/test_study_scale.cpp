// Studies at scale: top-level comma splitting, grid and Latin-hypercube designs, shards from
// --shard and Slurm's variables, the config hash (independent of key order and file paths), run
// JSONs read back bit for bit, and the CLI: shards merged byte-identical to one process, a mix
// refused, --resume, --list-runs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <map>
#include <set>

#include "test_helpers.hpp"
#include "y6sim/config/canonical.hpp"
#include "y6sim/study/design.hpp"
#include "y6sim/study/run_file.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(Design, SplitsAtTopLevelCommasOnly) {
  EXPECT_EQ(splitTopLevel("1,2, 3"), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(splitTopLevel("[0.018,0.025,0.033],{normal: [2.2, 0.1]},'a,b'"),
            (std::vector<std::string>{"[0.018,0.025,0.033]", "{normal: [2.2, 0.1]}", "'a,b'"}));
  EXPECT_THROW(splitTopLevel("[1,2"), std::invalid_argument);
  EXPECT_THROW(splitTopLevel("1,,2"), std::invalid_argument);
  EXPECT_THROW(splitTopLevel("1]"), std::invalid_argument);
}

TEST(Design, GridVariesTheLastKeyFastest) {
  const Design d = gridDesign({{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}}, 100);
  ASSERT_EQ(d.points.size(), 6u);
  EXPECT_EQ(d.points[0].values, (std::vector<std::string>{"1", "x"}));
  EXPECT_EQ(d.points[1].values, (std::vector<std::string>{"1", "y"}));
  EXPECT_EQ(d.points[5].values, (std::vector<std::string>{"2", "z"}));
  EXPECT_THROW(gridDesign({{"a", {"1", "1"}}}, 100), std::invalid_argument);
  EXPECT_THROW(gridDesign({{"a", {"1"}}, {"a", {"2"}}}, 100), std::invalid_argument);
  EXPECT_THROW(gridDesign({{"a", {"1", "2"}}, {"b", {"1", "2"}}}, 3), std::invalid_argument);
  EXPECT_EQ(pointId(7), "p0007");
}

TEST(Design, LatinHypercubeHasOnePointPerStratumOfEveryRange) {
  const std::size_t n = 17;
  const Design d = latinHypercube({{"a", 0.0, 1.0}, {"b", -5.0, 15.0}}, n, 3);
  ASSERT_EQ(d.points.size(), n);
  for (std::size_t k = 0; k < 2; ++k) {
    const double lo = k == 0 ? 0.0 : -5.0, hi = k == 0 ? 1.0 : 15.0;
    std::set<std::size_t> strata;
    for (const auto& p : d.points) {
      const double v = std::stod(p.values[k]);
      ASSERT_GE(v, lo);
      ASSERT_LE(v, hi);
      strata.insert(static_cast<std::size_t>((v - lo) / (hi - lo) * n));
    }
    EXPECT_EQ(strata.size(), n) << "range " << k;
  }
  // Same seed, same design; another seed, another one.
  EXPECT_EQ(latinHypercube({{"a", 0.0, 1.0}}, 5, 3).points[2].values, latinHypercube({{"a", 0.0, 1.0}}, 5, 3).points[2].values);
  EXPECT_NE(latinHypercube({{"a", 0.0, 1.0}}, 5, 3).points[2].values, latinHypercube({{"a", 0.0, 1.0}}, 5, 4).points[2].values);
  EXPECT_THROW(parseRange("a=2:1"), std::invalid_argument);
  EXPECT_THROW(parseRange("a=1"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(parseRange("x.y=-1.5:2").lo, -1.5);
}

TEST(Shards, FromTheOptionAndFromSlurm) {
  const Shard s = parseShard("2/4");
  EXPECT_TRUE(s.holds(1));
  EXPECT_TRUE(s.holds(5));
  EXPECT_FALSE(s.holds(2));
  for (const char* bad : {"0/4", "5/4", "1/0", "a/2", "1.5/3", "2"}) EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
  auto env = [](std::map<std::string, std::string> vars) {
    return [vars](const char* name) -> const char* {
      const auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  };
  EXPECT_EQ(shardFromSlurm(env({})).n, 0u);
  // --array=10-16:2: tasks 10, 12, 14, 16 -> K = 1..4 of 4.
  const Shard k3 = shardFromSlurm(env({{"SLURM_ARRAY_TASK_ID", "14"}, {"SLURM_ARRAY_TASK_MIN", "10"},
                                       {"SLURM_ARRAY_TASK_STEP", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  EXPECT_EQ(k3.k, 3u);
  EXPECT_EQ(k3.n, 4u);
  EXPECT_THROW(shardFromSlurm(env({{"SLURM_ARRAY_TASK_ID", "13"}, {"SLURM_ARRAY_TASK_MIN", "10"},
                                   {"SLURM_ARRAY_TASK_STEP", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})),
               std::invalid_argument);
  EXPECT_THROW(shardFromSlurm(env({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_MIN", "0"},
                                   {"SLURM_ARRAY_TASK_COUNT", "4"}})),
               std::invalid_argument);
  EXPECT_THROW(shardFromSlurm(env({{"SLURM_ARRAY_TASK_ID", "1"}})), std::invalid_argument);
}

TEST(ConfigHash, IndependentOfKeyOrderAndStyleNotOfValues) {
  const std::string a = canonicalText(YAML::Load("b: [1, 2]\na: {y: 1, x: 'v'}\n"));
  const std::string b = canonicalText(YAML::Load("a:\n  x: v\n  y: 1\nb:\n  - 1\n  - 2\n"));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, canonicalText(YAML::Load("a: {y: 2, x: v}\nb: [1, 2]\n")));
  // The tree is left as it was (sorting must not move YAML nodes).
  YAML::Node n = YAML::Load("z: 1\na: 2\n");
  canonicalText(n);
  EXPECT_EQ(n["z"].as<int>(), 1);
  EXPECT_EQ(n.begin()->first.Scalar(), "z");
  EXPECT_NE(configHash(a, "pid_pos", 1), configHash(a, "pid_pos", 2));
  EXPECT_NE(configHash(a, "pid_pos", 1), configHash(a, "ann_pd", 1));
}

TEST(ConfigHash, SameScenarioFromAnotherFolderHasTheSameHash) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_hash_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  // A copy whose includes point back to the same fragments from another folder.
  std::string text = test::readFile(test::sourcePath("tests/data/scenarios/ok_base.yaml"));
  const std::string from = "../../../scenarios/", to = test::sourcePath("scenarios/");
  for (std::size_t at; (at = text.find(from)) != std::string::npos;) text.replace(at, from.size(), to);
  std::ofstream(dir / "sub" / "ok_base.yaml") << text;
  const Scenario here = loadScenario(test::sourcePath("tests/data/scenarios/ok_base.yaml"));
  const Scenario there = loadScenario((dir / "sub" / "ok_base.yaml").string());
  EXPECT_EQ(here.canonical_config, there.canonical_config);
  const Scenario changed = loadScenario((dir / "sub" / "ok_base.yaml").string(), {{"wind.speed_m_s", "2.5"}});
  EXPECT_NE(here.canonical_config, changed.canonical_config);
  fs::remove_all(dir);
}

TEST(RunFile, MetricsRoundTripBitForBit) {
  // Every metric key can be set back (a new metric must be added to setMetricValue too).
  Metrics m;
  double x = 0.1;
  for (const auto& d : metricDefinitions()) {
    setMetricValue(m, d.name, d.name == "samples" ? 12345.0 : x);
    EXPECT_EQ(metricValue(m, d.name), d.name == "samples" ? 12345.0 : x) << d.name;
    x = x * 3.0 + 1.0 / 7.0;
  }
  EXPECT_THROW(setMetricValue(m, "nope", 1.0), std::invalid_argument);
}

int runBinary(const std::string& args) {
  const std::string cmd = std::string(Y6SIM_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::map<std::string, std::string> readTree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = test::readFile(e.path().string());
  }
  return out;
}

using test::withoutInvocation;

TEST(Merge, ShardsMergeByteIdenticalToOneProcessAndAMixIsRefused) {
  const fs::path work = fs::temp_directory_path() / ("y6sim_merge_" + std::to_string(::getpid()));
  fs::remove_all(work);
  const std::string batch = "compare " + test::sourcePath("tests/data/scenarios/ok_base.yaml") +
                            " --controllers pid_pos,ann_pd --seeds 1-3 --set wind.speed_m_s=3 --jobs 1"
                            " --set 'vehicle.mass_kg={scale_normal: 0.05, truncate: [1.5, 3]}'";  // drawn values: compare.csv columns
  ASSERT_EQ(runBinary(batch + " --out " + (work / "local").string()), 0);
  std::string dirs;
  for (int k = 1; k <= 3; ++k) {
    ASSERT_EQ(runBinary(batch + " --shard " + std::to_string(k) + "/3 --out " + (work / ("s" + std::to_string(k))).string()), 0);
    dirs += " " + (work / ("s" + std::to_string(k))).string();
  }
  // Shard 2 of 3 holds runs 1 and 4 of the 6 (and the manifest, CSV, tables, summary, pairs, resolved scenario and its nominal values).
  EXPECT_EQ(readTree(work / "s2").size(), 7u + 2u);
  ASSERT_EQ(runBinary("merge" + dirs + " --out " + (work / "merged").string()), 0);
  const auto local = readTree(work / "local"), merged = readTree(work / "merged");
  EXPECT_EQ(local.size(), 7u + 6u);
  EXPECT_THAT(local.at("compare.csv"), HasSubstr("seed,vehicle.mass_kg,status"));
  ASSERT_EQ(local.size(), merged.size());
  // Everything byte-identical but the manifest's `invocation` line (each process's own command).
  for (const auto& [name, content] : local) {
    EXPECT_TRUE(merged.count(name) && withoutInvocation(merged.at(name)) == withoutInvocation(content)) << name;
  }
  EXPECT_THAT(merged.at("manifest.json"), HasSubstr("\"invocation\": {\"argv\":["));
  // A shard missing, and a shard of another batch (other --set): refused.
  EXPECT_NE(runBinary("merge " + (work / "s1").string() + " " + (work / "s2").string() + " --out " + (work / "m2").string()), 0);
  ASSERT_EQ(runBinary(batch + " --set wind.speed_m_s=2 --shard 3/3 --out " + (work / "other").string()), 0);
  const std::string cmd = std::string(Y6SIM_BINARY) + " merge " + (work / "s1").string() + " " + (work / "s2").string() +
                          " " + (work / "other").string() + " --out " + (work / "m3").string() + " 2>&1";
  std::string output;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[512];
    while (fgets(buf, sizeof buf, p)) output += buf;
    EXPECT_NE(pclose(p), 0);
  }
  EXPECT_THAT(output, HasSubstr("refusing a mix of batches"));
  EXPECT_FALSE(fs::exists(work / "m3" / "compare.csv"));
  fs::remove_all(work);
}

// An external controller (a Python process) in a sharded batch: each run file says what ran
// it, so the merged manifest lists it as the one-machine batch's does, and the tables' legend
// gives its level and rate.
TEST(Merge, ExternalControllersKeepTheirManifestEntry) {
  const fs::path work = fs::temp_directory_path() / ("y6sim_merge_ext_" + std::to_string(::getpid()));
  fs::remove_all(work);
  const std::string batch = "compare " + test::sourcePath("tests/data/scenarios/ok_base.yaml") + " --include " +
                            test::sourcePath("examples/python_pd/controller.yaml") +
                            " --controllers pid_pos,python_pd --seeds 1 --jobs 1";
  ASSERT_EQ(runBinary(batch + " --out " + (work / "local").string()), 0);
  for (int k = 1; k <= 2; ++k) {
    ASSERT_EQ(runBinary(batch + " --shard " + std::to_string(k) + "/2 --out " + (work / ("s" + std::to_string(k))).string()), 0);
  }
  ASSERT_EQ(runBinary("merge " + (work / "s1").string() + " " + (work / "s2").string() + " --out " +
                      (work / "merged").string()), 0);
  const auto local = readTree(work / "local"), merged = readTree(work / "merged");
  EXPECT_THAT(local.at("manifest.json"), HasSubstr("{\"name\": \"python_pd\", \"display_name\": \"python_pd\", "
                                                   "\"summary\": \"external controller (process: "));
  EXPECT_EQ(withoutInvocation(merged.at("manifest.json")), withoutInvocation(local.at("manifest.json")));
  EXPECT_EQ(merged.at("tables.md"), local.at("tables.md"));
  EXPECT_THAT(local.at("tables.md"), HasSubstr("; python_pd (acceleration, position rate, external)"));
  EXPECT_THAT(local.at("runs/base/python_pd_seed1.json"),
              HasSubstr("\"controller_info\": {\"name\": \"python_pd\", \"display_name\": \"python_pd\", \"level\": "
                        "\"acceleration\", \"rate\": \"position\", \"external\": \"process: "));
  fs::remove_all(work);
}

TEST(Resume, SkipsCompleteRunsAndFliesMissingOrDamagedOnes) {
  const fs::path work = fs::temp_directory_path() / ("y6sim_resume_" + std::to_string(::getpid()));
  fs::remove_all(work);
  const std::string batch = "compare " + test::sourcePath("tests/data/scenarios/ok_base.yaml") +
                            " --controllers pid_pos --seeds 1-3 --jobs 1 --out " + (work / "a").string();
  ASSERT_EQ(runBinary(batch), 0);
  const auto before = readTree(work / "a");
  const fs::path runs = work / "a" / "runs" / "base";
  fs::remove(runs / "pid_pos_seed2.json");
  std::ofstream(runs / "pid_pos_seed3.json") << "{\"y6sim_version\": ";
  // A JSON of another configuration under the same name is flown again too.
  fs::copy_file(runs / "pid_pos_seed1.json", work / "seed1.json");
  std::string text = test::readFile((runs / "pid_pos_seed1.json").string());
  const std::size_t at = text.find("\"config_hash\": \"");
  text.replace(at + 16, 4, "0000");
  std::ofstream(runs / "pid_pos_seed1.json") << text;
  ASSERT_EQ(runBinary(batch + " --resume"), 0);
  const auto after = readTree(work / "a");
  for (const auto& [name, content] : before) {
    EXPECT_TRUE(withoutInvocation(after.at(name)) == withoutInvocation(content)) << name;
  }
  // --list-runs: one line per run, nothing flown or written.
  const std::string cmd = std::string(Y6SIM_BINARY) + " compare " + test::sourcePath("tests/data/scenarios/ok_base.yaml") +
                          " --seeds 1-3 --list-runs --out " + (work / "listed").string();
  std::string output;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[512];
    while (fgets(buf, sizeof buf, p)) output += buf;
    EXPECT_EQ(pclose(p), 0);
  }
  EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 6);
  EXPECT_THAT(output, HasSubstr("5\tbase\t-\tann_pd\t3\t"));
  EXPECT_FALSE(fs::exists(work / "listed"));
  fs::remove_all(work);
}

}  // namespace
}  // namespace y6sim
