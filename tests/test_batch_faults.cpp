// Hardening, third round (issue 27): every status a run is written with reads back through
// merge, check and --resume; merges and `check --update` under faults (a signal, a write that
// fails, a symlink, an --out inside an input) leave the old folder whole; an empty shard merges;
// a tampered run index is refused; temporary files are never written through a planted symlink;
// check.junit.xml stays well-formed and no ESC byte of an input reaches the terminal;
// `--shard ""` is refused.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "test_helpers.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/check.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/run_file.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using test::readFile;

fs::path workDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_faults27_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Cli {
  int exit_code = -1;
  std::string out, err;
};

/// The binary through `sh -c` with `args`, `prefix` shell commands before it.
Cli cli(const std::string& args, const fs::path& dir, const std::string& prefix = "") {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "sh -c '" + prefix + std::string(Y6SIM_BINARY) + " " + args + " > " + out.string() + " 2> " +
                          err.string() + "'";
  const int status = std::system(cmd.c_str());
  Cli r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(out.string());
  r.err = readFile(err.string());
  return r;
}

/// `run()` with writes beyond `bytes` failing (EFBIG, SIGXFSZ ignored) in the processes it
/// starts, as on a full disk: the limit is set in this process around the call.
template <typename Run>
Cli withFileSizeLimit(std::size_t bytes, Run run) {
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  rlimit lim = old;
  lim.rlim_cur = bytes;
  void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  ::setrlimit(RLIMIT_FSIZE, &lim);
  Cli r = run();
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  return r;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary | std::ios::trunc) << text; }

/// Every regular file below `dir` (relative path -> content), symlinks and other entries as a marker.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_symlink()) {
      out[rel] = "symlink";
    } else if (e.is_regular_file()) {
      out[rel] = readFile(e.path().string());
    } else if (e.is_directory()) {
      out[rel] = "dir";
    }
  }
  return out;
}

const std::string kBase = test::sourcePath("tests/data/scenarios/ok_base.yaml");
const std::string kBatch = "compare " + kBase + " --controllers pid_pos --jobs 2 ";

// Every status of the one list (allRunStatuses) is written and read back, by the reader and by
// merge, check and --resume on a batch whose run file holds it.
TEST(Statuses, EveryStatusTheSimulatorWritesIsReadBackByMergeCheckAndResume) {
  const fs::path dir = workDir("statuses");
  BatchIdentity id;
  id.command = "compare";
  id.scenarios = {"s"};
  id.controllers = {"x"};
  id.runs = 1;
  id.hash = "0123456789abcdef";
  for (const RunStatus s : allRunStatuses()) {
    RunRecord r;
    r.scenario = "s";
    r.controller = "x";
    r.status = s;
    r.message = s == RunStatus::kCompleted ? "" : "why";
    r.end_time_s = std::nan("");  // a run that failed before flying: written as null
    write(dir / "one.json", metricsJson(r, &id));
    EXPECT_EQ(readRunFile((dir / "one.json").string()).record.status, s) << toString(s);
    ASSERT_NE(parseRunStatus(toString(s)), nullptr);
  }
  ASSERT_EQ(cli(kBatch + "--seeds 1-2 --out " + (dir / "b").string(), dir).exit_code, 0);
  const fs::path run = dir / "c/runs/base/pid_pos_seed1.json";
  for (const RunStatus s : allRunStatuses()) {
    const std::string name = toString(s);
    fs::remove_all(dir / "c");
    fs::copy(dir / "b", dir / "c", fs::copy_options::recursive);
    write(run, replaced(readFile(run.string()), "\"status\": \"completed\"", "\"status\": \"" + name + "\""));
    Cli r = cli("merge " + (dir / "c").string() + " --out " + (dir / ("m_" + name)).string(), dir);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_THAT(readFile((dir / ("m_" + name) / "runs/base/pid_pos_seed1.json").string()), HasSubstr(name));
    r = cli("check --allow-blind --baseline " + (dir / "b").string() + " --current " + (dir / "c").string(), dir);
    EXPECT_EQ(r.exit_code, s == RunStatus::kCompleted ? 0 : 1) << name << ": " << r.err;
    EXPECT_THAT(r.err, Not(HasSubstr("unknown status"))) << name;
    r = cli(kBatch + "--seeds 1-2 --resume --out " + (dir / "c").string(), dir);
    EXPECT_THAT(r.err, HasSubstr("resume: 2 of 2 runs already done")) << name << ": " << r.err;
    EXPECT_EQ(r.exit_code, s == RunStatus::kFailed ? 1 : 0) << name << ": " << r.err;  // a failed run is reported
  }
  fs::remove_all(dir);
}

// SIGTERM at any moment of a merge into a folder of an earlier merge: afterwards the folder is
// the old merge or the new one, whole, never a mix, and holds no temporary file, staging folder
// or lock.
TEST(MergeFaults, ASignalDuringAMergeLeavesTheOldMergeWhole) {
  const fs::path dir = workDir("merge_signal");
  ASSERT_EQ(cli(kBatch + "--seeds 1-6 --out " + (dir / "six").string(), dir).exit_code, 0);
  ASSERT_EQ(cli(kBatch + "--seeds 1-3 --set wind.speed_m_s=1 --out " + (dir / "three").string(), dir).exit_code, 0);
  const fs::path m = dir / "m";
  ASSERT_EQ(cli("merge " + (dir / "three").string() + " --out " + m.string(), dir).exit_code, 0);
  const auto old_merge = snapshot(m);
  ASSERT_EQ(cli("merge " + (dir / "six").string() + " --out " + (dir / "m_new").string(), dir).exit_code, 0);
  auto new_merge = snapshot(dir / "m_new");
  new_merge.erase("manifest.json");  // its invocation names its own --out
  std::size_t interrupted = 0, completed = 0;
  for (const int delay_us : {0, 500, 1000, 2000, 3000, 5000, 8000, 12000, 20000, 30000, 50000, 80000, 120000, 200000,
                             400000, 2000000}) {
    fs::remove_all(m);
    fs::create_directories(m);
    ASSERT_EQ(cli("merge " + (dir / "three").string() + " --out " + m.string(), dir).exit_code, 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::dup2(null, 2);
      const std::string six = (dir / "six").string(), out = m.string();
      ::execl(Y6SIM_BINARY, Y6SIM_BINARY, "merge", six.c_str(), "--out", out.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    auto now = snapshot(m);
    for (const auto& [rel, content] : now) {
      EXPECT_EQ(rel.find(".tmp."), std::string::npos) << rel;
      EXPECT_EQ(rel.find(".y6sim-"), std::string::npos) << rel;
      EXPECT_NE(rel, ".y6sim.lock");
    }
    if (now == old_merge) {
      ++interrupted;
      continue;
    }
    now.erase("manifest.json");
    EXPECT_EQ(now, new_merge) << "delay " << delay_us << " us: neither the old merge nor the new one";
    ++completed;
  }
  EXPECT_GT(interrupted, 0u);
  EXPECT_GT(completed, 0u);
  fs::remove_all(dir);
}

TEST(MergeFaults, AnOutInsideAnInputIsRefusedAndAnEmptyShardMerges) {
  const fs::path dir = workDir("merge_out_inside");
  // 2 runs in 3 shards: shard 3 flies nothing.
  for (int k = 1; k <= 3; ++k) {
    const Cli r = cli(kBatch + "--seeds 1-2 --shard " + std::to_string(k) + "/3 --out " + (dir / ("s" + std::to_string(k))).string(), dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ASSERT_TRUE(runFilesUnder((dir / "s3").string()).empty());
  ASSERT_EQ(cli(kBatch + "--seeds 1-2 --out " + (dir / "whole").string(), dir).exit_code, 0);
  const std::string shards = (dir / "s1").string() + " " + (dir / "s2").string() + " " + (dir / "s3").string();
  Cli r = cli("merge " + shards + " --out " + (dir / "m").string(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile((dir / "m/compare.csv").string()), readFile((dir / "whole/compare.csv").string()));
  // --out inside an input (and the input itself): refused, the input untouched.
  const auto before = snapshot(dir / "s1");
  for (const fs::path& out : {dir / "s1" / "merged", dir / "s1", dir / "s1" / "runs"}) {
    r = cli("merge " + shards + " --out " + out.string(), dir);
    EXPECT_EQ(r.exit_code, 1) << out;
    EXPECT_THAT(r.err, HasSubstr("is the input folder")) << out;
  }
  EXPECT_EQ(snapshot(dir / "s1"), before);
  // An input inside what a merge into its parent would replace: refused too.
  fs::create_directories(dir / "p/runs");
  fs::copy(dir / "s1", dir / "p/runs/s1", fs::copy_options::recursive);
  r = cli("merge " + (dir / "p/runs/s1").string() + " " + (dir / "s2").string() + " " + (dir / "s3").string() +
              " --out " + (dir / "p").string(),
          dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("which the merge replaces"));
  // A folder with neither run files nor a manifest is no shard.
  fs::create_directories(dir / "nothing");
  r = cli("merge " + shards + " " + (dir / "nothing").string() + " --out " + (dir / "m2").string(), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("holds no run JSON under runs/ and no manifest.json"));
  fs::remove_all(dir);
}

// A tampered run index: seed 2's file made to say seed 1 (and put at seed 1's name in its
// shard), so the batch would hold seed 1 twice and seed 2 never. Refused by merge; flown again
// by --resume (not counted as seed 2). Of our own: a config hash edited is refused by merge.
TEST(MergeFaults, ATamperedRunIndexIsRefused) {
  const fs::path dir = workDir("merge_index");
  ASSERT_EQ(cli(kBatch + "--seeds 1-2 --shard 1/2 --out " + (dir / "s1").string(), dir).exit_code, 0);
  ASSERT_EQ(cli(kBatch + "--seeds 1-2 --shard 2/2 --out " + (dir / "s2").string(), dir).exit_code, 0);
  const fs::path seed2 = dir / "s2/runs/base/pid_pos_seed2.json", as_seed1 = dir / "s2/runs/base/pid_pos_seed1.json";
  const std::string original = readFile(seed2.string());
  write(as_seed1, replaced(original, "\"seed\": 2,", "\"seed\": 1,"));
  fs::remove(seed2);
  const std::string merge = "merge " + (dir / "s1").string() + " " + (dir / "s2").string() + " --out " + (dir / "m").string();
  Cli r = cli(merge, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("are both base / pid_pos / seed 1: a tampered or misplaced run file"));
  EXPECT_FALSE(fs::exists(dir / "m"));
  // A config hash edited: the files no longer make their batch's hash.
  fs::remove(as_seed1);
  const std::string hash = "\"config_hash\": \"";
  const std::size_t at = original.find(hash) + hash.size();
  std::string edited = original;
  edited[at] = edited[at] == '0' ? '1' : '0';
  write(seed2, edited);
  r = cli(merge, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("do not make their batch's hash"));
  // --resume of the whole batch with seed 2's file saying seed 1: flown again.
  ASSERT_EQ(cli(kBatch + "--seeds 1-2 --out " + (dir / "w").string(), dir).exit_code, 0);
  const fs::path w2 = dir / "w/runs/base/pid_pos_seed2.json";
  write(w2, replaced(readFile(w2.string()), "\"seed\": 2,", "\"seed\": 1,"));
  r = cli(kBatch + "--seeds 1-2 --resume --out " + (dir / "w").string(), dir);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("resume: 1 of 2 runs already done"));
  EXPECT_THAT(readFile(w2.string()), HasSubstr("\"seed\": 2,"));
  fs::remove_all(dir);
}

// check --update: a copy that fails half-way (a full disk: here a file-size limit; a FIFO; a
// symlink out of the batch) leaves the baseline whole; a successful one leaves no output of the
// old baseline behind.
TEST(CheckFaults, UpdateReplacesTheBaselineWholeOrNotAtAll) {
  const fs::path dir = workDir("check_update");
  ASSERT_EQ(cli(kBatch + "--seeds 1-2 --out " + (dir / "base").string(), dir).exit_code, 0);
  ASSERT_EQ(cli(kBatch + "--seeds 1-2 --set wind.speed_m_s=1 --out " + (dir / "cur").string(), dir).exit_code, 0);
  write(dir / "base/sweep_old.md", "a table of an earlier batch\n");
  const auto before = snapshot(dir / "base");
  const std::string update = "check --baseline " + (dir / "base").string() + " --current " + (dir / "cur").string() +
                             " --out " + (dir / "report").string() + " --update";
  // A full disk: with a file-size limit between the size of check.md and that of the largest
  // output of the current batch (summary.csv), the report is written and the copy fails (EFBIG).
  std::size_t largest = 0;
  for (const auto& e : fs::directory_iterator(dir / "cur")) {
    if (e.is_regular_file()) largest = std::max<std::size_t>(largest, fs::file_size(e.path()));
  }
  Cli r = cli("check --baseline " + (dir / "base").string() + " --current " + (dir / "cur").string() + " --out " +
                  (dir / "report").string() + " --allow-blind",
              dir);
  const std::size_t report = std::max(fs::file_size(dir / "report/check.md"), fs::file_size(dir / "report/check.junit.xml"));
  if (report < largest) {
    r = withFileSizeLimit((report + largest) / 2, [&] { return cli(update, dir); });
    EXPECT_NE(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.err, HasSubstr("the baseline is unchanged"));
    EXPECT_EQ(snapshot(dir / "base"), before);
  } else {
    ADD_FAILURE() << "the run files (" << largest << " bytes) are not larger than check.md (" << report << ")";
  }
  // A FIFO, then a symlink to a file outside the batch, in the current batch's runs/.
  ASSERT_EQ(::mkfifo((dir / "cur/runs/base/zz_fifo").c_str(), 0644), 0);
  r = cli(update, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("is not a regular file or folder: refused"));
  EXPECT_EQ(snapshot(dir / "base"), before);
  fs::remove(dir / "cur/runs/base/zz_fifo");
  write(dir / "secret.txt", "outside the batch\n");
  fs::create_symlink(dir / "secret.txt", dir / "cur/runs/base/zz_link.txt");
  r = cli(update, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("is a symbolic link: refused"));
  EXPECT_EQ(snapshot(dir / "base"), before);
  fs::remove(dir / "cur/runs/base/zz_link.txt");
  // Then it succeeds: the current batch's outputs, and nothing of the old baseline's.
  r = cli(update, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "base/sweep_old.md"));
  EXPECT_EQ(readFile((dir / "base/tables.md").string()), readFile((dir / "cur/tables.md").string()));
  EXPECT_EQ(readFile((dir / "base/runs/base/pid_pos_seed2.json").string()),
            readFile((dir / "cur/runs/base/pid_pos_seed2.json").string()));
  for (const auto& e : fs::directory_iterator(dir / "base")) {
    EXPECT_EQ(e.path().filename().string().find(".y6sim-"), std::string::npos) << e.path();
  }
  fs::remove_all(dir);
}

// A symlink planted at the temporary's name (to a file outside --out) is never written through.
TEST(OutputsHardening, APlantedSymlinkAtTheTemporaryNameIsNotWrittenThrough) {
  const fs::path dir = workDir("tmp_symlink");
  write(dir / "victim.txt", "precious\n");
  const fs::path target = dir / "out" / "table.md";
  fs::create_directories(target.parent_path());
  const std::string tmp = target.string() + ".tmp." + std::to_string(::getpid());
  fs::create_symlink(dir / "victim.txt", tmp);
  fs::create_symlink(dir / "victim.txt", tmp + ".1");
  writeFileAtomic(target.string(), "new content\n");
  EXPECT_EQ(readFile((dir / "victim.txt").string()), "precious\n");
  EXPECT_EQ(readFile(target.string()), "new content\n");
  EXPECT_TRUE(fs::is_symlink(tmp));  // left alone
  // Every name taken: refused, nothing written anywhere.
  for (int k = 2; k <= 9; ++k) fs::create_symlink(dir / "victim.txt", tmp + "." + std::to_string(k));
  EXPECT_THROW(writeFileAtomic(target.string(), "again\n"), std::runtime_error);
  EXPECT_EQ(readFile((dir / "victim.txt").string()), "precious\n");
  EXPECT_EQ(readFile(target.string()), "new content\n");
  fs::remove_all(dir);
}

/// Whether `xml` is made of XML 1.0 characters only: valid UTF-8, no C0 control but tab, line
/// feed and carriage return, no U+FFFE or U+FFFF.
bool xmlCharactersOnly(const std::string& xml) {
  if (!isValidUtf8(xml)) return false;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    const auto c = static_cast<unsigned char>(xml[i]);
    if (c < 0x20 && c != '\n' && c != '\t' && c != '\r') return false;
    if (xml.compare(i, 3, "\xEF\xBF\xBE") == 0 || xml.compare(i, 3, "\xEF\xBF\xBF") == 0) return false;
  }
  return true;
}

TEST(OutputsHardening, JunitIsWellFormedWhateverAMessageHolds) {
  std::vector<RunRecord> b, c;
  for (std::uint64_t s = 1; s <= 8; ++s) {
    RunRecord r;
    r.scenario = "s";
    r.controller = "x";
    r.seed = s;
    SegmentMetrics whole;
    whole.segment = "whole";
    r.metrics.push_back(whole);
    b.push_back(r);
    r.status = RunStatus::kControllerError;
    r.message = std::string("bell \a, nul ") + '\0' + ", esc \x1b[2J, stray \xff\x9b, C1 \xC2\x85, FFFE \xEF\xBF\xBE, <&\">";
    c.push_back(r);
  }
  const CheckResult res = checkBatches(b, c, CheckOptions{});
  ASSERT_FALSE(res.status_changes.empty());
  const std::string xml = checkJunitXml(res, CheckOptions{});
  EXPECT_TRUE(xmlCharactersOnly(xml));
  EXPECT_THAT(xml, HasSubstr("bell \\x07, nul \\x00, esc \\x1b[2J, stray \\xff\\x9b, C1 \\u0085, FFFE \\ufffe, &lt;&amp;&quot;&gt;"));
  // The same through the parser of the Python standard library, when there is one.
  const fs::path dir = workDir("junit");
  write(dir / "check.junit.xml", xml);
  if (std::system("/usr/bin/python3 -c 'pass' > /dev/null 2>&1") == 0) {
    const std::string cmd = "/usr/bin/python3 -c 'import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])' " +
                            (dir / "check.junit.xml").string();
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  fs::remove_all(dir);
}

// No ESC byte of an input reaches the terminal: a run file's message printed by check, a bad
// run file's path and content quoted by merge's error.
TEST(OutputsHardening, NoEscapeSequenceOfAnInputReachesTheTerminal) {
  const fs::path dir = workDir("esc");
  ASSERT_EQ(cli(kBatch + "--seeds 1-2 --out " + (dir / "b").string(), dir).exit_code, 0);
  fs::copy(dir / "b", dir / "c", fs::copy_options::recursive);
  const fs::path run = dir / "c/runs/base/pid_pos_seed1.json";
  std::string text = replaced(readFile(run.string()), "\"status\": \"completed\"", "\"status\": \"diverged\"");
  text = replaced(text, "\"message\": \"\"", "\"message\": \"\\u001b]0;owned\\u0007\\u001b[2J\"");
  write(run, text);
  Cli r = cli("check --allow-blind --baseline " + (dir / "b").string() + " --current " + (dir / "c").string(), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.out, HasSubstr("\\x1b]0;owned\\x07\\x1b[2J"));
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  // An unknown status quoted in an error message.
  write(run, replaced(text, "\"status\": \"diverged\"", "\"status\": \"\\u001b[31mred\""));
  r = cli("merge " + (dir / "c").string() + " --out " + (dir / "m").string(), dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("unknown status '\\x1b[31mred'"));
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  fs::remove_all(dir);
}

TEST(ShardOption, AnEmptyShardIsRefused) {
  const fs::path dir = workDir("shard_empty");
  Cli r = cli(kBatch + "--seeds 1-2 --shard \"\" --out " + (dir / "o").string(), dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("--shard: expected K/N with whole numbers, got an empty value (an unset variable?)"));
  EXPECT_FALSE(fs::exists(dir / "o" / "runs"));
  // Of our own: unset variables in "$K/$N" give "/", refused as before.
  r = cli(kBatch + "--seeds 1-2 --shard / --out " + (dir / "o").string(), dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("--shard: expected K/N"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace y6sim
