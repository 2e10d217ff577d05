// `y6sim check --baseline DIR --current DIR`: the regression gate (study/check.hpp), with
// check.md and check.junit.xml in --out. Exit codes: 0 nothing worse, 1 something worse, 2 the
// batches cannot be compared (unreadable, empty, unpaired, two batches in one folder, one
// folder as both, bad options) or the check cannot judge them (no gated test can reach
// --alpha, unless --allow-blind; nothing gated at all).
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/staged_folder.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/study/check.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/run_file.hpp"

namespace fs = std::filesystem;

namespace y6sim::cli {
namespace {

struct CheckCliOptions {
  std::string baseline, current, out;  ///< out "": the current folder
  CheckOptions check;
  bool update = false;
};

/// The runs of one batch: every run file under DIR/runs/, all of one batch (one batch hash; a
/// file written outside a batch has none and is taken as it is).
std::vector<RunRecord> readBatch(const std::string& dir, const std::string& what) {
  const std::vector<std::string> files = runFilesUnder(dir);
  if (files.empty()) throw std::invalid_argument("check: the " + what + " " + dir + " holds no run JSON under runs/");
  std::vector<RunRecord> out;
  std::string hash, hash_file;
  for (const auto& f : files) {
    RunFile run = readRunFile(f);
    if (run.has_batch) {
      if (hash.empty()) {
        hash = run.batch.hash;
        hash_file = f;
      } else if (run.batch.hash != hash) {
        throw std::invalid_argument("check: the " + what + " " + dir + " mixes two batches: " + hash_file +
                                    " belongs to batch " + printableText(hash) + ", " + f + " to batch " +
                                    printableText(run.batch.hash) +
                                    " (a --resume or a copy into a folder of another batch?)");
      }
    }
    out.push_back(std::move(run.record));
  }
  return out;
}

/// Copies the file or folder `from` to `to` (which does not exist): regular files and folders
/// only; a symbolic link (to anywhere, in or out of the batch), a FIFO or a device is refused.
void copyTree(const fs::path& from, const fs::path& to) {
  const fs::file_status st = fs::symlink_status(from);
  if (fs::is_symlink(st)) {
    throw std::runtime_error("check --update: " + from.string() + " is a symbolic link: refused (a batch folder holds the "
                             "files y6sim wrote; nothing of the baseline was replaced)");
  }
  if (fs::is_directory(st)) {
    fs::create_directory(to);
    for (const auto& e : fs::directory_iterator(from)) copyTree(e.path(), to / e.path().filename());
  } else if (fs::is_regular_file(st)) {
    fs::copy_file(from, to);
  } else {
    throw std::runtime_error("check --update: " + from.string() + " is not a regular file or folder: refused");
  }
}

/// The current batch's outputs (runs/, scenarios/, manifest, CSV and Markdown tables:
/// isBatchOutputName) replace the baseline's: copied into a staging folder in the baseline
/// first, then swapped in (StagedFolder), so that a copy that fails (a full disk), a refused
/// symlink or a signal leaves the baseline as it was; a baseline output the current batch lacks
/// (a tables.md of an earlier batch) does not stay behind.
void updateBaseline(const std::string& baseline, const std::string& current) {
  const SignalFlag signals;
  const OutputLock lock(baseline);  // no batch may be writing into the baseline meanwhile
  StagedFolder stage(baseline);
  try {
    for (const auto& e : fs::directory_iterator(current)) {
      const std::string name = e.path().filename().string();
      if (isBatchOutputName(name)) copyTree(e.path(), fs::path(stage.path()) / name);
    }
  } catch (const fs::filesystem_error& e) {
    throw std::runtime_error("check: cannot copy " + current + " into " + baseline + ": " + e.code().message() +
                             " (the baseline is unchanged)");
  }
  signals.throwIfRaised("check --update");
  stage.commit();
}

int runCheck(const CheckCliOptions& o) {
  if (!(o.check.tolerance >= 0.0)) throw std::invalid_argument("check: --tolerance must be >= 0");
  if (!(o.check.alpha > 0.0 && o.check.alpha < 1.0)) throw std::invalid_argument("check: --alpha must be in (0, 1)");
  if (foldersOverlap(o.baseline, o.current)) {
    throw std::invalid_argument("check: the baseline and the current batch must be two different folders, got --baseline " +
                                o.baseline + " and --current " + o.current + " (one is the other or lies inside it)");
  }
  const std::vector<RunRecord> current = readBatch(o.current, "current batch");
  if (o.update && runFilesUnder(o.baseline).empty()) {
    updateBaseline(o.baseline, o.current);
    std::cout << "check: no baseline in " << o.baseline << "; wrote the current batch there\n";
    return 0;
  }
  const std::vector<RunRecord> baseline = readBatch(o.baseline, "baseline");
  CheckResult result;
  try {
    result = checkBatches(baseline, current, o.check);
  } catch (const std::invalid_argument& e) {
    if (!o.update) throw;
    std::cerr << "warning: " << e.what() << "\n";
    updateBaseline(o.baseline, o.current);
    std::cout << "check: updated the baseline " << o.baseline << " from " << o.current << '\n';
    return 0;
  }
  const std::string out = o.out.empty() ? o.current : o.out;
  const std::string md = checkMarkdown(result, o.check, o.baseline, o.current);
  writeFileAtomic(outputPath(out, {"check.md"}), md);
  writeFileAtomic(outputPath(out, {"check.junit.xml"}), checkJunitXml(result, o.check));
  std::size_t worse = result.status_changes.size();
  for (const auto& r : result.rows) {
    if (r.verdict != CheckVerdict::kWorse) continue;
    ++worse;
    std::cout << "worse: " << printableText(r.scenario + (r.point.empty() ? "" : " " + r.point) + " / " +
                                                   r.controller + " / " + r.segment + " / " + r.metric)
              << ": " << formatNumber(r.baseline_mean, 6) << " -> " << formatNumber(r.current_mean, 6) << " ("
              << formatNumber(100.0 * r.relative, 3) << " %)\n";
  }
  for (const auto& c : result.status_changes) std::cout << "worse: " << printableText(c) << '\n';
  for (const auto& c : result.one_batch_segments) std::cerr << "warning: " << printableText(c) << '\n';
  const CheckOutcome outcome = result.outcome(o.check);
  if (result.blind()) {
    std::cerr << (outcome == CheckOutcome::kCannotJudge ? "check: cannot judge: " : "warning: blind check (--allow-blind): ")
              << result.blindReason(o.check)
              << (outcome == CheckOutcome::kCannotJudge ? "; fly more seeds, or pass --allow-blind to accept them" : "")
              << '\n';
  }
  const char* said = outcome == CheckOutcome::kCannotJudge ? "CANNOT JUDGE" : outcome == CheckOutcome::kWorse ? "WORSE" : "pass";
  std::cout << "check: " << said << " (" << result.pairs << " paired runs, " << worse << " worse); wrote " << out
            << "/check.md and " << out << "/check.junit.xml\n";
  if (o.update) {
    updateBaseline(o.baseline, o.current);
    std::cout << "check: updated the baseline " << o.baseline << " from " << o.current << '\n';
    return 0;
  }
  return outcome == CheckOutcome::kCannotJudge ? 2 : outcome == CheckOutcome::kWorse ? 1 : 0;
}

}  // namespace

void setupCheck(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<CheckCliOptions>();
  CLI::App* sub = app.add_subcommand("check", "Regression gate: a current batch against a baseline, paired by seed");
  sub->add_option("--baseline", opt->baseline, "the baseline batch folder (compare/sweep --out)")->required();
  sub->add_option("--current", opt->current, "the current batch folder")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--tolerance", opt->check.tolerance, "relative change that matters (fraction of the baseline mean)")
      ->capture_default_str();
  sub->add_option("--alpha", opt->check.alpha, "significance level after Holm's correction")->capture_default_str();
  sub->add_option("--out", opt->out, "folder for check.md and check.junit.xml (default: --current)");
  sub->add_flag("--segments", opt->check.segments, "test each trajectory segment too, not only the whole flight");
  sub->add_flag("--allow-blind", opt->check.allow_blind,
                "accept a check no gated test of which can reach --alpha (too few seeds): judged by the tolerance alone "
                "(exit 0 or 1 instead of 2)");
  sub->add_flag("--update", opt->update, "copy the current batch's JSONs and CSV over the baseline (exit 0)");
  sub->callback([opt, &exit_code]() {
    // 1 means "worse" and nothing else: every reason the batches cannot be judged is 2.
    try {
      exit_code = runCheck(*opt);
    } catch (const std::exception& e) {
      std::cerr << "error: " << printableText(e.what()) << '\n';
      exit_code = 2;
    }
  });
}

}  // namespace y6sim::cli
