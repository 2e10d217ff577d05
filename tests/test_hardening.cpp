// Hardening of the command line and the batches (issue 12): refusals with their exact message
// and exit code, batches that keep every finished run, escaped CSV and JSON fields.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "test_helpers.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/output.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;

using test::readFile;

/// A fresh folder for one test.
fs::path workDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_hardening_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct CliResult {
  int exit_code = -1;
  std::string err;  ///< stderr
};

/// Runs the y6sim binary through `sh -c` with `args` (and `prefix` shell commands before it).
CliResult runCli(const std::string& args, const fs::path& dir, const std::string& prefix = "") {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = "sh -c '" + prefix + std::string(Y6SIM_BINARY) + " " + args + " > /dev/null 2> " + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = readFile(err);
  return r;
}

const std::string kBase = test::sourcePath("tests/data/scenarios/ok_base.yaml");

TEST(CliHardening, ValidateAppliesSetOverridesAsRunDoes) {
  const fs::path dir = workDir("validate_set");
  // Given a scenario that is valid on its own, when validate gets a --set that breaks it
  const CliResult r = runCli("validate " + kBase + " --set rates.log_hz=0.000001", dir);
  // Then it is refused, blaming the --set.
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "--set rates.log_hz=0.000001: rates.log_hz: must be 0 (no time series) or at least 1 Hz, got 1e-06\n");
  fs::remove_all(dir);
}

TEST(CliHardening, SeedsAreDecimalAndUnique) {
  const fs::path dir = workDir("seeds");
  const std::string out = " --out " + (dir / "out").string();
  CliResult r = runCli("run " + kBase + " --seed -1" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: seed: expected a non-negative decimal integer, got '-1'\n");
  r = runCli("run " + kBase + " --seed 010" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: seed: expected a decimal integer without a leading zero, got '010'\n");
  r = runCli("compare " + kBase + " --seeds 3,3,3" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: seeds: seed 3 is listed twice\n");
  fs::remove_all(dir);
}

TEST(CliHardening, BatchesRefuseDuplicatesAndOutputsOutsideOut) {
  const fs::path dir = workDir("duplicates");
  const std::string out = " --out " + (dir / "out").string();
  CliResult r = runCli("compare " + kBase + " " + kBase + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: scenarios: scenario name: 'base' is listed twice\n");
  r = runCli("compare " + kBase + " --controllers pid_pos,ann_pd,pid_pos" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --controllers: 'pid_pos' is listed twice\n");
  r = runCli("sweep " + kBase + " --set name=a,a" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --set name: value: 'a' is listed twice\n");
  r = runCli("sweep " + kBase + " --set name=..,b" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  // Points name their files by index (p0000), so a value is no file name; the scenario name is.
  EXPECT_EQ(r.err, "error: --set name=..: name: must not be '.' or '..' (it names output files), got '..'\n");
  r = runCli("compare " + kBase + " --out \"\"", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --out: must not be empty\n");
  r = runCli("compare " + kBase + " --set name=../../escape" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --set name=../../escape: name: must not contain '/' (it names output files), got '../../escape'\n");
  EXPECT_FALSE(fs::exists(dir / "escape"));
  fs::remove_all(dir);
}

TEST(CliHardening, ASecondWriterIntoTheSameOutIsRefusedAndAStaleLockIsReplaced) {
  const fs::path dir = workDir("lock");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  // Given a lock held by a live process (this test)
  std::ofstream(out / ".y6sim.lock") << ::getpid() << " " << host << "\n";
  CliResult r = runCli("compare " + kBase + " --controllers pid_pos --out " + out.string(), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: " + out.string() + " is in use by another y6sim (pid " + std::to_string(::getpid()) + " on " +
                       host + ", lock file " + out.string() +
                       "/.y6sim.lock): two writers would mix their results; use another --out, or remove the lock "
                       "file if that process is gone\n");
  // Given a lock left by a process that is gone (a pid above the kernel's pid_max)
  std::ofstream(out / ".y6sim.lock") << 99999999 << " " << host << "\n";
  r = runCli("compare " + kBase + " --controllers pid_pos --out " + out.string(), dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "compare.csv"));
  EXPECT_FALSE(fs::exists(out / ".y6sim.lock"));  // released at the end
  fs::remove_all(dir);
}

TEST(CliHardening, SweepsRefuseTwoSpellingsOfOneValueAndParseDesignNumbersAsSeeds) {
  const fs::path dir = workDir("sweep_spellings");
  const std::string out = " --controllers pid_pos --out " + (dir / "out").string();
  CliResult r = runCli("sweep " + kBase + " --set wind.speed_m_s=1,1.0" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --set wind.speed_m_s: value: '1.0' is listed twice (as '1')\n");
  r = runCli("sweep " + kBase + " --set wind.speed_m_s=1,2 --fix wind.speed_m_s=3" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --fix wind.speed_m_s: the key is swept (wind.speed_m_s), so the sweep's values would replace it\n");
  r = runCli("sweep " + kBase + " --lhs -1 --range wind.speed_m_s=0:1" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --lhs: expected a number of points from 1 to 10000 in decimal, got '-1'\n");
  r = runCli("sweep " + kBase + " --lhs 0 --range wind.speed_m_s=0:1" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --lhs: expected a number of points from 1 to 10000 in decimal, got '0'\n");
  r = runCli("sweep " + kBase + " --lhs 3 --range wind.speed_m_s=0:1 --design-seed -1" + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: --design-seed: expected a non-negative decimal integer, got '-1'\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(CliHardening, ABatchWhoseTablesWouldNotFitInMemoryIsRefusedBeforeFlying) {
  const fs::path dir = workDir("batch_segments");
  // Given 50001 runs of a trajectory of 10 elements (11 segments with the whole flight)
  std::string elements = "trajectory.elements=[{kind: hover, point_m: [0, 0, 5], duration_s: 1}";
  for (int i = 0; i < 9; ++i) elements += ", {kind: hover, duration_s: 1}";
  elements += "]";
  const CliResult r = runCli("compare " + kBase + " --controllers pid_pos --seeds 1-50001 --set \"" + elements +
                                 "\" --out " + (dir / "out").string(),
                             dir);
  // Then the batch is refused before any flight, with the count.
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: a batch holds at most 500000 run segments (runs x trajectory segments, the whole flight "
                   "included), got 550011\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(CliHardening, ARunFolderThatCannotBeMadeIsRefusedBeforeFlying) {
  const fs::path dir = workDir("run_folder");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "runs") << "a file where the batch needs a folder\n";
  // Given hour-long flights (minutes each), when their folder cannot be made
  CliResult r = runCli("compare " + kBase + " --set duration_s=3600 --controllers pid_pos --out " + out.string(), dir);
  // Then the batch stops at once with the reason, instead of flying runs whose files are lost.
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: cannot create folder " + (out / "runs/base").string() + ": Not a directory\n");
  std::ofstream(out / "base") << "a file\n";
  r = runCli("run " + kBase + " --set duration_s=3600 --controller pid_pos --out " + out.string(), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: cannot create folder " + (out / "base").string() + ": Not a directory\n");
  EXPECT_FALSE(fs::exists(out / ".y6sim.lock"));
  fs::remove_all(dir);
}

TEST(CliHardening, CheckUpdateRefusesOneFolderAsBothBatches) {
  const fs::path dir = workDir("check_update_same");
  const fs::path base = dir / "base";
  ASSERT_EQ(runCli("compare " + kBase + " --controllers pid_pos --seeds 1-2 --out " + base.string(), dir).exit_code, 0);
  // Given one batch named twice (through a symlink), when --update would copy it over itself
  fs::create_directory_symlink(base, dir / "link");
  const CliResult r = runCli("check --baseline " + (dir / "link").string() + " --current " + base.string() + " --update", dir);
  // Then it is refused before anything is written, and the batch keeps its runs.
  EXPECT_EQ(r.exit_code, 2);  // check: 2 is "cannot be compared", 1 only "worse"
  EXPECT_EQ(r.err, "error: check: the baseline and the current batch must be two different folders, got --baseline " + (dir / "link").string() +
                       " and --current " + base.string() + " (one is the other or lies inside it)\n");
  EXPECT_TRUE(fs::exists(base / "runs/base/pid_pos_seed1.json"));
  EXPECT_TRUE(fs::exists(base / "runs/base/pid_pos_seed2.json"));
  EXPECT_FALSE(fs::exists(base / "check.md"));
  fs::remove_all(dir);
}

/// `text` with its first `from` replaced by `to` (the test fails when there is none).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(CliHardening, MergeRefusesTamperedRunFiles) {
  const fs::path dir = workDir("merge_tampered");
  const std::string batch = "compare " + kBase + " --controllers pid_pos --seeds 1-2 --shard ";
  ASSERT_EQ(runCli(batch + "1/2 --out " + (dir / "s1").string(), dir).exit_code, 0);
  ASSERT_EQ(runCli(batch + "2/2 --out " + (dir / "s2").string(), dir).exit_code, 0);
  const fs::path run = dir / "s1/runs/base/pid_pos_seed1.json";
  const std::string original = readFile(run);
  const std::string merge = "merge " + (dir / "s1").string() + " " + (dir / "s2").string() + " --out " + (dir / "m").string();
  // Given a run file claiming a batch of 10^12 runs: refused, not an allocation of that size
  std::ofstream(run) << replaced(original, "\"runs\": 2,", "\"runs\": 1000000000000,");
  CliResult r = runCli(merge, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: merge: " + run.string() + ": a batch holds at most 100000 runs, got 1000000000000\n");
  // Given a run file whose scenario was changed: it is not the file of its run
  std::ofstream(run) << replaced(original, "\"scenario\": \"base\"", "\"scenario\": \"../../evil\"");
  r = runCli(merge, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: merge: " + run.string() +
                       ": not the run file of its batch's run 0 (scenario '../../evil', controller 'pid_pos', seed 1)\n");
  EXPECT_FALSE(fs::exists(dir / "m"));
  fs::remove_all(dir);
}

TEST(CliHardening, WhatACommandPrintsIsNotLostSilently) {
  const fs::path dir = workDir("stdout_full");
  // Given standard output on a full device, when a command prints its list
  const std::string cmd = "sh -c '" + std::string(Y6SIM_BINARY) + " controllers --names > /dev/full 2> " +
                          (dir / "err").string() + "; echo $? > " + (dir / "rc").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  // Then it says so and exits non-zero.
  EXPECT_EQ(readFile(dir / "rc"), "1\n");
  EXPECT_EQ(readFile(dir / "err"), "error: cannot write standard output: No space left on device\n");
  fs::remove_all(dir);
}

TEST(CliHardening, AnEmptyLockLeftByAKilledWriterIsReplacedOnceOld) {
  const fs::path dir = workDir("empty_lock");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  // Given an empty lock (a writer killed between creating and writing it), a minute old
  std::ofstream(out / ".y6sim.lock").close();
  fs::last_write_time(out / ".y6sim.lock", fs::file_time_type::clock::now() - std::chrono::minutes(1));
  const CliResult r = runCli("compare " + kBase + " --controllers pid_pos --out " + out.string(), dir);
  // Then it is stale: the batch runs and releases its own lock.
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "compare.csv"));
  EXPECT_FALSE(fs::exists(out / ".y6sim.lock"));
  // An empty lock of this instant is a writer starting: refused.
  std::ofstream(out / ".y6sim.lock").close();
  EXPECT_EQ(runCli("compare " + kBase + " --controllers pid_pos --out " + out.string(), dir).exit_code, 1);
  fs::remove_all(dir);
}

TEST(CliHardening, AFailedWriteRemovesItsTemporaryFileAndSaysWhy) {
  const fs::path dir = workDir("full");
  // Given a file-size limit below the batch's resolved scenario (the shell ignores SIGXFSZ, so the write
  // fails with EFBIG as on a full disk), when compare writes it before any flight
  const CliResult r = runCli("compare " + kBase + " --controllers pid_pos --out " + (dir / "out").string(), dir,
                             "trap \"\" XFSZ; ulimit -f 1; ");
  // Then it exits 1 naming the file and the reason, and leaves no temporary file behind.
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error: cannot write " + (dir / "out/scenarios/base.yaml").string() + ": File too large\n");
  for (const auto& e : fs::recursive_directory_iterator(dir / "out")) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  }
  fs::remove_all(dir);
}

TEST(BatchHardening, AFileThatCannotBeWrittenIsReportedAndTheBatchGoesOn) {
  const fs::path dir = workDir("batch_full");
  // Given a per-run writer whose files exceed the process's file-size limit
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 1024;
  ::setrlimit(RLIMIT_FSIZE, &small);
  const Scenario sc = loadScenario(kBase, {parseOverride("duration_s=0.1")});
  const std::vector<BatchJob> jobs{{&sc, "pid_pos", 1, ""}, {&sc, "pid_pos", 2, ""}};
  BatchReport report;
  const std::vector<RunRecord> records = finishedOnly(runBatch(
      jobs, 1,
      [&dir](std::size_t i, const RunRecord&) {
        writeFileAtomic((dir / ("run" + std::to_string(i) + ".json")).string(), std::string(4096, 'x'));
      },
      nullptr, nullptr, &report));
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  // Then both runs finish, each failure is reported with its reason, and no temporary file stays.
  EXPECT_EQ(records.size(), 2u);
  ASSERT_EQ(report.errors.size(), 2u);
  EXPECT_EQ(report.errors[0], "cannot write " + (dir / "run0.json").string() + ": File too large");
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

/// A compare of hour-long flights (minutes of compute each) sent `signal` twice once its runs have
/// started, in folder `name`: the exit code, stderr and aggregate files it leaves. A background
/// job of `sh` starts with SIGINT ignored until the batch installs its handler (just after it
/// writes manifest.json), so the signals wait for the manifest (at most 120 s: a sanitizer build
/// under load is slow to start), then 1 s more.
void expectTwoSignalsStopAtOnce(const std::string& signal, const std::string& name) {
  const fs::path dir = workDir(name);
  const fs::path out = dir / "out";
  const std::string cmd = "sh -c '" + std::string(Y6SIM_BINARY) + " compare " + kBase +
                          " --set duration_s=3600 --controllers pid_pos,ann_pd --jobs 2 --out " + out.string() +
                          " > /dev/null 2> " + (dir / "err").string() + " & p=$!; i=0; while [ ! -e " +
                          (out / "manifest.json").string() + " ] && [ $i -lt 1200 ]; do sleep 0.1; i=$((i+1)); done; " +
                          "sleep 1; kill -" + signal + " $p; sleep 1; kill -" + signal + " $p; wait $p; echo $? > " +
                          (dir / "rc").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  // It exits 130 without waiting for the flights, with the (empty) aggregate files written and
  // its lock released.
  EXPECT_EQ(readFile(dir / "rc"), "130\n") << signal;
  EXPECT_EQ(readFile(dir / "err"), "interrupted: 0 of 2 runs finished; their files are written\n") << signal;
  EXPECT_EQ(readFile(out / "compare.csv"), "scenario,controller,seed,status,segment,metric,value\n") << signal;
  EXPECT_TRUE(fs::exists(out / "tables.md")) << signal;
  EXPECT_FALSE(fs::exists(out / ".y6sim.lock")) << signal;
  fs::remove_all(dir);
}

TEST(CliHardening, ASecondInterruptStopsAtOnceAndStillWritesTheFinishedRuns) {
  expectTwoSignalsStopAtOnce("INT", "second_sigint");
}

// A terminal that goes away (SIGHUP) is an interrupt as SIGINT is.
TEST(CliHardening, AHangupIsAnInterruptThatStillWritesTheFinishedRuns) {
  expectTwoSignalsStopAtOnce("HUP", "sighup");
}

#if defined(__SANITIZE_ADDRESS__)
#define Y6SIM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define Y6SIM_ASAN 1
#endif
#endif

TEST(CliHardening, ThreadsThatCannotStartLeaveFewerWorkers) {
#ifdef Y6SIM_ASAN
  GTEST_SKIP() << "ASan reserves more address space than the limit this test sets";
#endif
  const fs::path dir = workDir("threads");
  // Given 1.5 GB of address space, too little for 300 thread stacks of 8 MB, when compare asks
  // for 300 workers
  const CliResult r = runCli("compare " + kBase + " --set duration_s=0.1 --controllers pid_pos --seeds 1-300 --jobs 300 --out " +
                                 (dir / "out").string(),
                             dir, "ulimit -s 8192; ulimit -v 1500000; ");
  // Then the batch goes on with the workers it could start, and every run is written.
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.rfind("warning: started ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(" of 300 worker threads\n"), std::string::npos) << r.err;
  std::size_t jsons = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "out" / "runs")) jsons += e.path().extension() == ".json";
  EXPECT_EQ(jsons, 300u);
  fs::remove_all(dir);
}

TEST(BatchHardening, AFailingRunIsARunStatusAndTheBatchGoesOn) {
  // Given a batch whose second job cannot be set up (an unknown controller throws)
  const Scenario sc = loadScenario(kBase, {parseOverride("duration_s=1")});
  const std::vector<BatchJob> jobs{{&sc, "pid_pos", 1, ""}, {&sc, "no_such_controller", 1, ""}, {&sc, "ann_pd", 1, ""}};
  BatchReport report;
  const std::vector<RunRecord> records = finishedOnly(runBatch(jobs, 2, {}, nullptr, nullptr, &report));
  // Then every job has a record, the failing one with status failed and its reason.
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].status, RunStatus::kCompleted);
  EXPECT_EQ(records[1].status, RunStatus::kFailed);
  EXPECT_EQ(std::string(toString(records[1].status)), "failed");
  EXPECT_NE(records[1].message.find("no_such_controller"), std::string::npos) << records[1].message;
  EXPECT_EQ(records[2].status, RunStatus::kCompleted);
  EXPECT_EQ(report.workers_started, 2u);
  EXPECT_FALSE(report.abandoned);
}

TEST(BatchHardening, AnAbandonedBatchReturnsAtOnceWithTheFinishedRuns) {
  // Given a batch of one flight, abandoned before it can end (the scenario outlives the test:
  // the abandoned worker keeps flying on its detached thread)
  static const Scenario* sc = new Scenario(loadScenario(kBase, {parseOverride("duration_s=20")}));
  const std::vector<BatchJob> jobs{{sc, "pid_pos", 1, ""}};
  std::atomic<bool> abandon{true};
  std::atomic<int> done{0};
  BatchReport report;
  const std::vector<RunRecord> records = finishedOnly(
      runBatch(jobs, 1, [&done](std::size_t, const RunRecord&) { ++done; }, nullptr, &abandon, &report));
  // Then it returns without waiting for the flight, and that flight reports nothing later.
  EXPECT_TRUE(report.abandoned);
  EXPECT_TRUE(records.empty());
  EXPECT_EQ(done.load(), 0);
  std::this_thread::sleep_for(std::chrono::seconds(3));  // let the worker end before the process does
  EXPECT_EQ(done.load(), 0);
}

TEST(Escaping, CsvFieldsFollowRfc4180AndJsonStringsStayValid) {
  EXPECT_EQ(csvField("plain"), "plain");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(jsonString("a\"b\\c\n\r\t\x01"), "\"a\\\"b\\\\c\\n\\r\\t\\u0001\"");
  // Invalid UTF-8 becomes U+FFFD; valid multi-byte characters pass.
  EXPECT_EQ(jsonString("a\xff" "b"), "\"a\xEF\xBF\xBD" "b\"");
  EXPECT_EQ(jsonString("\xC3\xA9t\xC3\xA9"), "\"\xC3\xA9t\xC3\xA9\"");
  EXPECT_TRUE(isValidUtf8("\xC3\xA9"));
  EXPECT_FALSE(isValidUtf8("\xC0\xAF"));      // overlong '/'
  EXPECT_FALSE(isValidUtf8("\xED\xA0\x80"));  // surrogate
}

}  // namespace
}  // namespace y6sim
