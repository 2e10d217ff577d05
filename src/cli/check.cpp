// `y6sim check --baseline DIR --current DIR`: the regression gate (study/check.hpp), with
// check.md and check.junit.xml in --out. Exit codes: 0 nothing worse, 1 something worse, 2 the
// batches cannot be compared (unreadable, empty, unpaired, bad options).
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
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

std::vector<RunRecord> readBatch(const std::string& dir, const std::string& what) {
  const std::vector<std::string> files = runFilesUnder(dir);
  if (files.empty()) throw std::invalid_argument("check: the " + what + " " + dir + " holds no run JSON under runs/");
  std::vector<RunRecord> out;
  for (const auto& f : files) out.push_back(readRunFile(f).record);
  return out;
}

/// The current batch's runs/ and top-level CSV files replace the baseline's. The new runs/ is
/// copied beside the old one first and swapped in by renames, so a copy that fails (a full
/// disk) leaves the baseline as it was.
void updateBaseline(const std::string& baseline, const std::string& current) {
  const OutputLock lock(baseline);  // no batch may be writing into the baseline meanwhile
  const fs::path runs = fs::path(baseline) / "runs";
  const std::string pid = std::to_string(::getpid());
  const fs::path fresh = fs::path(baseline) / (".runs.new." + pid), old = fs::path(baseline) / (".runs.old." + pid);
  try {
    fs::remove_all(fresh);
    fs::copy(fs::path(current) / "runs", fresh, fs::copy_options::recursive);
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    fs::remove_all(fresh, ec);
    throw std::runtime_error("check: cannot copy " + current + "/runs into " + baseline + ": " + e.code().message() +
                             " (the baseline is unchanged)");
  }
  if (fs::exists(runs)) fs::rename(runs, old);
  fs::rename(fresh, runs);
  fs::remove_all(old);
  for (const auto& e : fs::directory_iterator(current)) {
    if (e.is_regular_file() && (e.path().extension() == ".csv" || e.path().filename() == "manifest.json")) {
      const fs::path to = fs::path(baseline) / e.path().filename();
      const fs::path tmp = to.string() + ".tmp." + pid;
      fs::copy_file(e.path(), tmp, fs::copy_options::overwrite_existing);
      fs::rename(tmp, to);
    }
  }
}

int runCheck(const CheckCliOptions& o) {
  if (!(o.check.tolerance >= 0.0)) throw std::invalid_argument("check: --tolerance must be >= 0");
  if (!(o.check.alpha > 0.0 && o.check.alpha < 1.0)) throw std::invalid_argument("check: --alpha must be in (0, 1)");
  if (o.update && foldersOverlap(o.baseline, o.current)) {
    throw std::invalid_argument("check: --update needs two different folders, got --baseline " + o.baseline +
                                " and --current " + o.current + " (one is the other or lies inside it)");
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
    std::cout << "worse: " << r.scenario << (r.point.empty() ? "" : " " + r.point) << " / " << r.controller << " / "
              << r.segment << " / " << r.metric << ": " << formatNumber(r.baseline_mean, 6) << " -> "
              << formatNumber(r.current_mean, 6) << " (" << formatNumber(100.0 * r.relative, 3) << " %)\n";
  }
  for (const auto& c : result.status_changes) std::cout << "worse: " << c << '\n';
  std::cout << "check: " << (result.worse() ? "WORSE" : "pass") << " (" << result.pairs << " paired runs, " << worse
            << " worse); wrote " << out << "/check.md and " << out << "/check.junit.xml\n";
  if (o.update) {
    updateBaseline(o.baseline, o.current);
    std::cout << "check: updated the baseline " << o.baseline << " from " << o.current << '\n';
    return 0;
  }
  return result.worse() ? 1 : 0;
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
  sub->add_flag("--update", opt->update, "copy the current batch's JSONs and CSV over the baseline (exit 0)");
  sub->callback([opt, &exit_code]() {
    // 1 means "worse" and nothing else: every reason the batches cannot be judged is 2.
    try {
      exit_code = runCheck(*opt);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << '\n';
      exit_code = 2;
    }
  });
}

}  // namespace y6sim::cli
