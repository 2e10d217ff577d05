// The regression gate: verdicts on synthetic batches (a real shift flagged, noise and a change
// below the tolerance passed, the fewer-than-6-seeds rule, Holm's correction, refused seed sets),
// and `y6sim check` on flown batches: a deliberately worsened gain is flagged (exit 1) and an
// unchanged one passes; the golden check of a paper scenario against tests/golden/check_baseline.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "test_helpers.hpp"
#include "y6sim/study/check.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// One completed run whose every error metric of the whole flight is `error_m`.
RunRecord run(const std::string& controller, std::uint64_t seed, double error_m) {
  RunRecord r;
  r.scenario = "s";
  r.controller = controller;
  r.seed = seed;
  SegmentMetrics whole;
  whole.segment = "whole";
  for (const auto& d : metricDefinitions()) {
    if (d.name != "samples") setMetricValue(whole.m, d.name, isGatedMetric(d) ? error_m : 1.0);
  }
  r.metrics.push_back(whole);
  return r;
}

/// Baseline errors 1 + 0.01 (seed mod 5); current = baseline * factor + jitter(seed).
std::pair<std::vector<RunRecord>, std::vector<RunRecord>> batches(std::size_t seeds, double factor, double jitter) {
  std::vector<RunRecord> b, c;
  for (std::uint64_t s = 1; s <= seeds; ++s) {
    const double base = 1.0 + 0.01 * static_cast<double>(s % 5);
    b.push_back(run("x", s, base));
    c.push_back(run("x", s, base * factor + jitter * ((s % 2) ? 1.0 : -1.0) * static_cast<double>(s % 3)));
  }
  return {b, c};
}

CheckVerdict verdictOf(const CheckResult& r, const std::string& metric) {
  for (const auto& row : r.rows) {
    if (row.metric == metric) return row.verdict;
  }
  return CheckVerdict::kReported;
}

TEST(Check, FlagsAShiftBeyondTheToleranceAndPassesNoise) {
  const CheckOptions o;
  // 5 % worse on every seed, 10 seeds: significant after Holm over the 6 error metrics.
  auto [b, c] = batches(10, 1.05, 0.0);
  CheckResult r = checkBatches(b, c, o);
  EXPECT_TRUE(r.worse());
  EXPECT_EQ(verdictOf(r, "rmse"), CheckVerdict::kWorse);
  EXPECT_EQ(verdictOf(r, "contour"), CheckVerdict::kReported);
  EXPECT_EQ(verdictOf(r, "max_speed"), CheckVerdict::kReported);
  // 1 % worse (below the 2 % tolerance): same, however significant.
  std::tie(b, c) = batches(10, 1.01, 0.0);
  EXPECT_FALSE(checkBatches(b, c, o).worse());
  // 5 % better: better, exit code 0.
  std::tie(b, c) = batches(10, 0.95, 0.0);
  r = checkBatches(b, c, o);
  EXPECT_EQ(verdictOf(r, "rmse"), CheckVerdict::kBetter);
  EXPECT_FALSE(r.worse());
  // Zero-mean noise of +-10 %: not significant, same.
  std::tie(b, c) = batches(10, 1.0, 0.1);
  EXPECT_FALSE(checkBatches(b, c, o).worse());
  // Identical batches: every difference zero, same.
  std::tie(b, c) = batches(10, 1.0, 0.0);
  EXPECT_EQ(verdictOf(checkBatches(b, c, o), "rmse"), CheckVerdict::kSame);
}

TEST(Check, HolmCorrectionOverTheGatedTests) {
  // 7 seeds all worse: p = 2 / 128 per test; the 2 gated metrics make Holm's smallest 2 x p.
  auto [b, c] = batches(7, 1.05, 0.0);
  const CheckResult r = checkBatches(b, c, CheckOptions{});
  EXPECT_TRUE(r.worse());
  EXPECT_FALSE(r.blind());
  EXPECT_EQ(r.gated_tests, 2u);
  for (const auto& row : r.rows) {
    if (!row.gated) continue;
    EXPECT_TRUE(row.tested);
    EXPECT_NEAR(row.p, 0.015625, 1e-12);
    EXPECT_NEAR(row.p_holm, 0.03125, 1e-12);
  }
}

TEST(Check, MinimumSeedsOfTheGate) {
  EXPECT_EQ(minSeedsForGate(1, 0.05), 6u);   // 2 / 64 < 0.05
  EXPECT_EQ(minSeedsForGate(2, 0.05), 7u);   // one group of the primary set
  EXPECT_EQ(minSeedsForGate(8, 0.05), 9u);   // four controllers
  EXPECT_EQ(minSeedsForGate(25, 0.05), 10u);  // 10 seeds suffice up to 12 groups
  EXPECT_EQ(minSeedsForGate(26, 0.05), 11u);
  EXPECT_EQ(minSeedsForGate(2, 0.01), 9u);
}

/// Two controllers' batches, every gated error `factor` times the baseline's on every seed.
std::pair<std::vector<RunRecord>, std::vector<RunRecord>> twoControllers(std::size_t seeds, double factor) {
  std::vector<RunRecord> b, c;
  for (const char* ctrl : {"x", "y"}) {
    for (std::uint64_t s = 1; s <= seeds; ++s) {
      const double base = 1.0 + 0.01 * static_cast<double>(s % 5);
      b.push_back(run(ctrl, s, base));
      c.push_back(run(ctrl, s, base * factor));
    }
  }
  return {b, c};
}

// The gate that could not fail: 6 paired seeds, every seed's error 139 % higher. No gated test
// can reach alpha after Holm's correction, so the check cannot judge (exit 2), says why and how
// many seeds it needs; accepting the blind verdicts (--allow-blind) judges by the tolerance: worse.
TEST(Check, ACheckNoGatedTestOfWhichCanReachAlphaCannotPass) {
  auto [b, c] = twoControllers(6, 2.39);
  CheckResult r = checkBatches(b, c, CheckOptions{});
  EXPECT_TRUE(r.blind());
  EXPECT_EQ(r.gated_tests, 4u);
  EXPECT_EQ(r.outcome(CheckOptions{}), CheckOutcome::kCannotJudge);
  EXPECT_THAT(r.blindReason(CheckOptions{}), HasSubstr("none of the 4 gated tests can reach alpha 0.05"));
  EXPECT_THAT(r.blindReason(CheckOptions{}), HasSubstr("4 tests need at least 8"));
  const std::string md = checkMarkdown(r, CheckOptions{}, "b", "c");
  EXPECT_THAT(md, HasSubstr("# y6sim check: CANNOT JUDGE"));
  EXPECT_THAT(md, HasSubstr("**Cannot judge** (blind)"));
  CheckOptions allow;
  allow.allow_blind = true;
  EXPECT_EQ(r.outcome(allow), CheckOutcome::kWorse);
  EXPECT_THAT(checkMarkdown(r, allow, "b", "c"), HasSubstr("# y6sim check: WORSE"));
  // Unchanged batches at 6 seeds are blind too: no pass without --allow-blind.
  std::tie(b, c) = twoControllers(6, 1.0);
  r = checkBatches(b, c, CheckOptions{});
  EXPECT_EQ(r.outcome(CheckOptions{}), CheckOutcome::kCannotJudge);
  EXPECT_EQ(r.outcome(allow), CheckOutcome::kPass);
  // A case of our own: 9 seeds, but 8 groups (4 controllers x 2 scenarios) make m = 16, which
  // needs 10 seeds: blind, however large the change.
  b.clear();
  c.clear();
  for (const char* sc : {"s", "t"}) {
    for (const char* ctrl : {"p", "q", "r", "u"}) {
      for (std::uint64_t s = 1; s <= 9; ++s) {
        b.push_back(run(ctrl, s, 1.0 + 0.01 * static_cast<double>(s)));
        b.back().scenario = sc;
        c.push_back(run(ctrl, s, 3.0 + 0.01 * static_cast<double>(s)));
        c.back().scenario = sc;
      }
    }
  }
  r = checkBatches(b, c, CheckOptions{});
  EXPECT_EQ(r.gated_tests, 16u);
  EXPECT_EQ(r.outcome(CheckOptions{}), CheckOutcome::kCannotJudge);
  EXPECT_THAT(r.blindReason(CheckOptions{}), HasSubstr("16 tests need at least 10"));
  // With a tenth seed the same change is worse, by the test.
  for (auto* batch : {&b, &c}) {
    for (const char* sc : {"s", "t"}) {
      for (const char* ctrl : {"p", "q", "r", "u"}) {
        batch->push_back(run(ctrl, 10, batch == &b ? 1.1 : 3.1));
        batch->back().scenario = sc;
      }
    }
  }
  r = checkBatches(b, c, CheckOptions{});
  EXPECT_FALSE(r.blind());
  EXPECT_EQ(r.outcome(CheckOptions{}), CheckOutcome::kWorse);
}

// Nothing could be gated (every run crashed in both batches): never a pass, even --allow-blind.
TEST(Check, ACheckWithNothingGatedIsNotAPass) {
  auto [b, c] = batches(10, 1.0, 0.0);
  for (auto* batch : {&b, &c}) {
    for (auto& x : *batch) x.status = RunStatus::kCrashed;
  }
  const CheckResult r = checkBatches(b, c, CheckOptions{});
  EXPECT_FALSE(r.worse());
  CheckOptions allow;
  allow.allow_blind = true;
  EXPECT_EQ(r.outcome(allow), CheckOutcome::kCannotJudge);
  EXPECT_THAT(r.blindReason(CheckOptions{}), HasSubstr("nothing could be gated"));
}

// A segment held by one batch only (a renamed trajectory element) is listed, not dropped.
TEST(Check, ASegmentOfOneBatchOnlyIsReported) {
  auto [b, c] = batches(10, 1.0, 0.0);
  for (auto& x : b) x.metrics.push_back({"climb", x.metrics.front().m});
  for (std::size_t i = 0; i < 3; ++i) c[i].metrics.push_back({"hover", c[i].metrics.front().m});
  const CheckResult r = checkBatches(b, c, CheckOptions{});
  ASSERT_EQ(r.one_batch_segments.size(), 2u);
  EXPECT_THAT(r.one_batch_segments[0], HasSubstr("s / x: segment 'climb' in the baseline only for 10 of 10 seeds"));
  EXPECT_THAT(r.one_batch_segments[1], HasSubstr("segment 'hover' in the current batch only for 3 of 10 seeds"));
  EXPECT_THAT(checkMarkdown(r, CheckOptions{}, "b", "c"), HasSubstr("Segments present in one batch only"));
}

TEST(Check, RefusesSeedSetsThatDoNotMatchNamingTheMissingPairs) {
  auto [b, c] = batches(6, 1.0, 0.0);
  c.pop_back();
  c.push_back(run("x", 99, 1.0));
  try {
    checkBatches(b, c, CheckOptions{});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing in the current batch: s / x / seed 6"));
    EXPECT_THAT(e.what(), HasSubstr("missing in the baseline: s / x / seed 99"));
  }
}

// A gated metric that is undefined in one batch and defined in the other (here edited to null
// in a run file), or whose means overflow (values near 1e308), cannot be judged: worse, and
// the table says why; an ungated metric in the same state is only reported.
TEST(Check, AMetricDefinedInOneBatchOnlyOrNotFiniteIsWorse) {
  auto [b, c] = batches(10, 1.0, 0.0);
  setMetricValue(c[3].metrics.front().m, "max_deviation", std::nan(""));
  setMetricValue(c[3].metrics.front().m, "max_speed", std::nan(""));
  CheckResult r = checkBatches(b, c, CheckOptions{});
  EXPECT_TRUE(r.worse());
  EXPECT_EQ(verdictOf(r, "max_deviation"), CheckVerdict::kWorse);
  EXPECT_EQ(verdictOf(r, "rmse"), CheckVerdict::kSame);
  EXPECT_EQ(verdictOf(r, "max_speed"), CheckVerdict::kReported);
  EXPECT_THAT(checkMarkdown(r, CheckOptions{}, "b", "c"), HasSubstr("| 9 | 1.01778 | 1.01778 | 0 [0, 0] | 0 % | 1 | - | worse (defined in one batch only for 1 seeds: cannot be judged) |"));
  EXPECT_THAT(checkJunitXml(r, CheckOptions{}), HasSubstr("over 9 seeds; defined in one batch only for 1 seeds: cannot be judged"));
  std::tie(b, c) = batches(10, 1.0, 0.0);
  for (auto& x : c) setMetricValue(x.metrics.front().m, "rmse", 1e308);
  r = checkBatches(b, c, CheckOptions{});
  EXPECT_EQ(verdictOf(r, "rmse"), CheckVerdict::kWorse);
  EXPECT_THAT(checkMarkdown(r, CheckOptions{}, "b", "c"), HasSubstr("means not finite: cannot be judged"));
}

TEST(Check, ARunThatNoLongerCompletesIsWorse) {
  auto [b, c] = batches(6, 1.0, 0.0);
  c[0].status = RunStatus::kDiverged;
  const CheckResult r = checkBatches(b, c, CheckOptions{});
  EXPECT_TRUE(r.worse());
  ASSERT_EQ(r.status_changes.size(), 1u);
  EXPECT_THAT(checkJunitXml(r, CheckOptions{}), HasSubstr("<failure message=\"run no longer completes\"/>"));
}

int runBinary(const std::string& args, const std::string& stderr_file = "/dev/null") {
  const std::string cmd = std::string(Y6SIM_BINARY) + " " + args + " > /dev/null 2> " + stderr_file;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CheckCli, FlagsAWorsenedGainAndPassesAnUnchangedOne) {
  const fs::path work = fs::temp_directory_path() / ("y6sim_check_" + std::to_string(::getpid()));
  fs::remove_all(work);
  // 10 seeds: the smallest exact p, 2 / 1024, survives Holm over the 6 error metrics.
  const std::string batch = "compare " + test::sourcePath("tests/data/scenarios/ok_base.yaml") +
                            " --controllers pid_pos --seeds 1-10 --jobs 2 --out ";
  ASSERT_EQ(runBinary(batch + (work / "baseline").string()), 0);
  ASSERT_EQ(runBinary(batch + (work / "same").string()), 0);
  // Half the position gain kp_xy (2.0 in scenarios/controllers/paper_gains.yaml).
  ASSERT_EQ(runBinary(batch + (work / "worse").string() + " --set pid_pos.kp_xy=1.0"), 0);
  const std::string check = "check --baseline " + (work / "baseline").string() + " --current ";
  EXPECT_EQ(runBinary(check + (work / "same").string()), 0);
  EXPECT_THAT(test::readFile((work / "same" / "check.md").string()), HasSubstr("# y6sim check: pass"));
  EXPECT_EQ(runBinary(check + (work / "worse").string() + " --out " + (work / "report").string()), 1);
  const std::string md = test::readFile((work / "report" / "check.md").string());
  EXPECT_THAT(md, HasSubstr("# y6sim check: WORSE"));
  EXPECT_THAT(md, HasSubstr("| base | pid_pos | whole | euclidean | 10 |"));
  EXPECT_THAT(test::readFile((work / "report" / "check.junit.xml").string()), HasSubstr("<failure message=\"worse\">"));
  // --update makes the worse batch the baseline: then it passes against itself.
  EXPECT_EQ(runBinary(check + (work / "worse").string() + " --update"), 0);
  EXPECT_EQ(runBinary(check + (work / "worse").string()), 0);
  fs::remove_all(work);
}

TEST(CheckCli, ExitsTwoWhenTheBatchesCannotBeCompared) {
  const fs::path work = fs::temp_directory_path() / ("y6sim_check_exit2_" + std::to_string(::getpid()));
  fs::remove_all(work);
  const std::string batch = "compare " + test::sourcePath("tests/data/scenarios/ok_base.yaml") +
                            " --controllers pid_pos --jobs 2 --out ";
  ASSERT_EQ(runBinary(batch + (work / "two").string() + " --seeds 1-2"), 0);
  ASSERT_EQ(runBinary(batch + (work / "three").string() + " --seeds 1-3"), 0);
  fs::create_directories(work / "empty");
  const std::string check = "check --baseline " + (work / "two").string() + " --current ";
  // Given batches whose seeds do not pair, an empty folder, a missing baseline: 2, never 1.
  EXPECT_EQ(runBinary(check + (work / "three").string()), 2);
  EXPECT_EQ(runBinary(check + (work / "empty").string()), 2);
  EXPECT_EQ(runBinary("check --baseline " + (work / "missing").string() + " --current " + (work / "two").string()), 2);
  EXPECT_EQ(runBinary(check + (work / "two").string() + " --alpha 2"), 2);
  // The same folder as both batches, or one inside the other: refused.
  EXPECT_EQ(runBinary(check + (work / "two").string()), 2);
  EXPECT_EQ(runBinary("check --baseline " + (work / "two").string() + " --current " + (work / "two" / "runs").string()), 2);
  // A batch against a copy of itself at 2 seeds: no gated test can reach alpha, so the check
  // cannot judge (2, never a pass) and says so; with --allow-blind nothing is worse, 0.
  fs::copy(work / "two", work / "copy", fs::copy_options::recursive);
  EXPECT_EQ(runBinary(check + (work / "copy").string(), (work / "stderr.txt").string()), 2);
  EXPECT_THAT(test::readFile((work / "stderr.txt").string()), HasSubstr("check: cannot judge: none of the 2 gated tests"));
  EXPECT_THAT(test::readFile((work / "copy" / "check.md").string()), HasSubstr("# y6sim check: CANNOT JUDGE"));
  EXPECT_EQ(runBinary(check + (work / "copy").string() + " --allow-blind"), 0);
  const std::string md = test::readFile((work / "copy" / "check.md").string());
  EXPECT_THAT(md, HasSubstr("| est_mae | 2 |"));
  // A folder holding runs of two batches (a run file of the three-seed batch copied in): refused.
  fs::copy(work / "two", work / "mixed", fs::copy_options::recursive);
  for (const auto& e : fs::directory_iterator(work / "three" / "runs" / "base")) {
    if (e.path().filename().string().find("seed3") != std::string::npos) {
      fs::copy_file(e.path(), work / "mixed" / "runs" / "base" / e.path().filename());
    }
  }
  EXPECT_EQ(runBinary("check --baseline " + (work / "mixed").string() + " --current " + (work / "copy").string(),
                      (work / "stderr.txt").string()),
            2);
  EXPECT_THAT(test::readFile((work / "stderr.txt").string()), HasSubstr("mixes two batches"));
  fs::remove_all(work);
}

/// The one list of gated metrics, as README and docs/metrics.md state it.
TEST(Check, GatedMetricsAreTheDocumentedList) {
  const std::vector<std::string> expected = {"rmse", "max_deviation"};
  EXPECT_EQ(gatedMetricNames(), expected);
  const std::vector<std::string> errors = {"euclidean", "rmse", "mae", "std", "contour", "max_deviation"};
  EXPECT_EQ(errorMetricNames(), errors);
  for (const auto& g : expected) EXPECT_NE(std::find(errors.begin(), errors.end(), g), errors.end()) << g;
  std::string line = "Gated metrics: ";
  for (std::size_t i = 0; i < expected.size(); ++i) line += (i ? ", `" : "`") + expected[i] + "`";
  for (const char* doc : {"README.md", "docs/metrics.md"}) {
    std::string text;  // line breaks as spaces
    for (const char ch : test::readFile(test::sourcePath(doc))) text += ch == '\n' ? ' ' : ch;
    EXPECT_THAT(text, HasSubstr(line)) << doc;
  }
  for (const auto& d : reportedMetricDefinitions()) {
    const bool listed = std::find(expected.begin(), expected.end(), d.name) != expected.end();
    EXPECT_EQ(isGatedMetric(d), listed) << d.name;
  }
}

/// The golden check: the shortest paper scenario, every controller that flies a reference, 12
/// seeds (Holm over 4 controllers x 2 gated metrics needs 2 / 2^n x 8 < 0.05: 9 seeds), against the
/// batch stored by scripts/regenerate_golden.sh. The per-value bands of
/// tests/golden/paper_metrics.csv catch any change; this gate says whether it is a regression.
TEST(Golden, CheckGatePassesAgainstTheStoredBaseline) {
  const fs::path work = fs::temp_directory_path() / ("y6sim_golden_check_" + std::to_string(::getpid()));
  fs::remove_all(work);
  // The controllers scripts/regenerate_golden.sh flew: the registry's that fly a reference.
  std::string names;
  if (FILE* p = popen((std::string(Y6SIM_BINARY) + " controllers --names").c_str(), "r")) {
    char buf[256];
    while (fgets(buf, sizeof buf, p)) names += buf;
    pclose(p);
  }
  std::size_t controllers = 0;
  for (char& ch : names) {
    if (ch == '\n') {
      ch = ',';
      ++controllers;
    }
  }
  if (!names.empty()) names.pop_back();
  ASSERT_GT(controllers, 1u);
  ASSERT_EQ(runBinary("compare " + test::sourcePath("scenarios/zigzag_line.yaml") + " --controllers " + names +
                      " --seeds 1-12 --out " + (work / "current").string()),
            0);
  EXPECT_EQ(runBinary("check --baseline " + test::sourcePath("tests/golden/check_baseline") + " --current " +
                      (work / "current").string()),
            0)
      << test::readFile((work / "current" / "check.md").string());
  EXPECT_THAT(test::readFile((work / "current" / "check.md").string()),
              HasSubstr(std::to_string(12 * controllers) + " paired runs, " + std::to_string(2 * controllers) + " gated tests"));
  fs::remove_all(work);
}

}  // namespace
}  // namespace y6sim
