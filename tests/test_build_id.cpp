// The build id and the external controller's files (issue 20, part 7): run files carry
// `y6sim_build`, a content hash of the sources that a copy without .git computes alike;
// `--resume` flies a run of another build again with one line saying how many and why, and
// `merge` refuses shards of different builds naming both; an external controller's plugin or
// program (and script) is hashed into controller_info's `external_hash`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_helpers.hpp"
#include "y6sim/control/external.hpp"
#include "y6sim/model/version.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/run_file.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test::CliResult;
using test::readFile;
using test::runCli;

fs::path workDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_build_id_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The id cmake/build_id.cmake computes for the tree `source_dir`.
std::string buildIdOf(const fs::path& source_dir, const fs::path& work) {
  const fs::path out = work / "build_id.cpp";
  fs::remove(out);
  const std::string cmd = std::string(Y6SIM_CMAKE) + " -DSOURCE_DIR=" + source_dir.string() + " -DOUTPUT=" + out.string() +
                          " -P " + test::sourcePath("cmake/build_id.cmake");
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = readFile(out.string());
  const std::size_t at = text.find("return \"");
  return at == std::string::npos ? "" : text.substr(at + 8, 16);
}

TEST(BuildId, IsAContentHashOfTheSourcesWithOrWithoutGit) {
  const std::string id = buildId();
  ASSERT_EQ(id.size(), 16u);
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos);
  const fs::path work = workDir("content");
  // A copy of what is compiled in, without .git (as from a tarball): the same id.
  const fs::path copy = work / "tree";
  fs::create_directories(copy);
  for (const char* part : {"src", "include", "cmake"}) {
    fs::copy(test::sourcePath(part), copy / part, fs::copy_options::recursive);
  }
  fs::copy_file(test::sourcePath("CMakeLists.txt"), copy / "CMakeLists.txt");
  fs::create_directories(copy / "scenarios/paper");
  fs::copy_file(test::sourcePath("scenarios/paper/paper_tables.yaml"), copy / "scenarios/paper/paper_tables.yaml");
  EXPECT_EQ(buildIdOf(copy, work), id) << "rebuild: the sources changed since this binary was built";
  // One byte of one source changed: another build.
  std::ofstream(copy / "src/main.cpp", std::ios::app) << "\n";
  EXPECT_NE(buildIdOf(copy, work), id);
  fs::remove_all(work);
}

TEST(BuildId, ResumeFliesRunsOfAnotherBuildAgainAndMergeRefusesAMixNamingBoth) {
  const fs::path dir = workDir("resume_merge");
  const std::string batch = "compare " + test::sourcePath("tests/data/scenarios/ok_base.yaml") +
                            " --controllers pid_pos --seeds 1-2 --jobs 1 --shard ";
  const fs::path s1 = dir / "s1", s2 = dir / "s2";
  ASSERT_EQ(runCli(batch + "1/2 --out " + s1.string(), dir).exit_code, 0);
  ASSERT_EQ(runCli(batch + "2/2 --out " + s2.string(), dir).exit_code, 0);
  const fs::path run1 = s1 / "runs/base/pid_pos_seed1.json", run2 = s2 / "runs/base/pid_pos_seed2.json";
  const std::string original = readFile(run2.string());
  const std::string field = "\"y6sim_build\": \"" + std::string(buildId()) + "\"";
  EXPECT_THAT(original, HasSubstr("\"y6sim_version\": \"" Y6SIM_VERSION "\",\n  " + field + ",\n  \"config_hash\": "));
  EXPECT_EQ(readRunFile(run2.string()).build, buildId());
  std::ofstream(run2) << replaced(original, field, "\"y6sim_build\": \"feedfacefeedface\"");
  // merge: refused, naming both builds and both files.
  const std::string merge = "merge " + s1.string() + " " + s2.string() + " --out " + (dir / "m").string();
  CliResult r = runCli(merge, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: merge: refusing a mix of builds: " + run1.string() + " was written by build " + buildId() +
                       ", " + run2.string() + " by build feedfacefeedface (fly the other shards again with this "
                       "build, or all with one)\n");
  EXPECT_FALSE(fs::exists(dir / "m"));
  // --resume: the run of the other build is flown again, with one line saying so; the file is
  // then the one this build writes.
  r = runCli(batch + "2/2 --resume --out " + s2.string(), dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("resume: re-flying 1 run written by build feedfacefeedface (this build " +
                               std::string(buildId()) + ")\n"));
  EXPECT_EQ(readFile(run2.string()), original);
  // Resumed again: nothing of another build, no such line; and the shards now merge.
  r = runCli(batch + "2/2 --resume --out " + s2.string(), dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("re-flying")));
  EXPECT_EQ(runCli(merge, dir).exit_code, 0);
  fs::remove_all(dir);
}

TEST(BuildId, AnExternalControllersPluginOrProgramAndScriptAreHashed) {
  const fs::path dir = workDir("external");
  const fs::path a = dir / "a.bin", b = dir / "b.bin";
  std::ofstream(a) << "one";
  std::ofstream(b) << "two";
  const std::string ab = filesHash({a.string(), b.string()});
  EXPECT_EQ(ab.size(), 16u);
  EXPECT_NE(ab, filesHash({b.string(), a.string()}));
  EXPECT_NE(ab, filesHash({a.string()}));
  std::ofstream(b) << "twO";
  EXPECT_NE(ab, filesHash({a.string(), b.string()}));

  const fs::path plugin = dir / "plugin.yaml";
  std::ofstream(plugin) << "plugin_echo:\n  plugin: " << Y6SIM_TEST_REFERENCE_PLUGIN << "\n  level: acceleration\n";
  const Scenario sc = loadScenario(test::sourcePath("tests/data/scenarios/ok_base.yaml"), {},
                                   {plugin.string(), test::sourcePath("examples/python_pd/controller.yaml")});
  const ControllerDefinition* p = sc.controller_set.find("plugin_echo");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->external_hash, filesHash({Y6SIM_TEST_REFERENCE_PLUGIN}));
  // A process: its program, then the script it is given (relative to the defining file).
  const ControllerDefinition* py = sc.controller_set.find("python_pd");
  ASSERT_NE(py, nullptr);
  EXPECT_EQ(py->external_hash, filesHash({"/usr/bin/python3", test::sourcePath("examples/python_pd/pd.py")}));
  fs::remove_all(dir);
}

TEST(BuildId, ResumeAndMergeSeeAnExternalControllersFilesChange) {
  const fs::path dir = workDir("external_resume");
  const std::string batch = "compare " + test::sourcePath("tests/data/scenarios/ok_base.yaml") + " --include " +
                            test::sourcePath("examples/python_pd/controller.yaml") +
                            " --controllers python_pd --seeds 1-2 --jobs 1 --shard ";
  const fs::path s1 = dir / "s1", s2 = dir / "s2";
  ASSERT_EQ(runCli(batch + "1/2 --out " + s1.string(), dir).exit_code, 0);
  ASSERT_EQ(runCli(batch + "2/2 --out " + s2.string(), dir).exit_code, 0);
  const fs::path run1 = s1 / "runs/base/python_pd_seed1.json", run2 = s2 / "runs/base/python_pd_seed2.json";
  const std::string original = readFile(run2.string());
  const std::string hash = readRunFile(run2.string()).record.controller_external_hash;
  ASSERT_EQ(hash.size(), 16u);
  std::ofstream(run2) << replaced(original, "\"external_hash\": \"" + hash + "\"", "\"external_hash\": \"0000000000000000\"");
  CliResult r = runCli("merge " + s1.string() + " " + s2.string() + " --out " + (dir / "m").string(), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: merge: refusing a mix of external controller files: " + run1.string() +
                       " flew python_pd with files of hash " + hash + ", " + run2.string() +
                       " with 0000000000000000 (controller_info's external_hash)\n");
  r = runCli(batch + "2/2 --resume --out " + s2.string(), dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("resume: re-flying 1 run whose external controller's files changed since"));
  EXPECT_EQ(readFile(run2.string()), original);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace y6sim
