// Determinism: the same binary, scenario and seed give byte-identical files, whatever the number
// of worker threads; and the paper scenarios' metrics stay inside their golden bands.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "test_helpers.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;

using test::readFile;

/// All files under `dir`, relative path -> content.
std::map<std::string, std::string> readTree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = readFile(e.path());
  }
  return out;
}

int runBinary(const std::string& args) {
  const std::string cmd = std::string(Y6SIM_BINARY) + " " + args + " > /dev/null 2>&1";
  return std::system(cmd.c_str());
}

TEST(Determinism, CompareIsByteIdenticalTwiceAndAcrossWorkerCounts) {
  const fs::path work = fs::temp_directory_path() / ("y6sim_determinism_" + std::to_string(::getpid()));
  fs::remove_all(work);
  const std::string scenario = test::sourcePath("tests/data/scenarios/ok_base.yaml");
  const std::string common = "compare " + scenario +
                             " --controllers pid_fcu,pid_pos,ann_pd --seeds 1-3 --set wind.turbulence=dryden --out ";
  ASSERT_EQ(runBinary(common + (work / "a").string() + " --jobs 1"), 0);
  ASSERT_EQ(runBinary(common + (work / "b").string() + " --jobs 2"), 0);
  ASSERT_EQ(runBinary(common + (work / "c").string() + " --jobs 2"), 0);
  const auto a = readTree(work / "a"), b = readTree(work / "b"), c = readTree(work / "c");
  // compare.csv, tables.md, summary.csv, pairs.csv, manifest.json, the resolved scenario and one JSON per run
  EXPECT_EQ(a.size(), 6u + 9u);
  EXPECT_GT(a.at("compare.csv").size(), 1000u);
  // Every byte but the manifest's record of the process's own command line (argv, folder).
  for (const auto& [name, content] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(test::withoutInvocation(content) == test::withoutInvocation(b.at(name)))
        << name << " differs between --jobs 1 and --jobs 2";
    EXPECT_TRUE(test::withoutInvocation(content) == test::withoutInvocation(c.at(name)))
        << name << " differs between two identical runs";
  }
  // The time series of `run` too.
  ASSERT_EQ(runBinary("run " + scenario + " --controller ann_pd --seed 2 --out " + (work / "r1").string()), 0);
  ASSERT_EQ(runBinary("run " + scenario + " --controller ann_pd --seed 2 --out " + (work / "r2").string()), 0);
  EXPECT_TRUE(readTree(work / "r1") == readTree(work / "r2"));
  fs::remove_all(work);
}

TEST(Determinism, SameSeedSameWindForEveryController) {
  // Common random numbers: the wind each controller meets depends on the seed only.
  const Scenario sc = loadScenario(test::sourcePath("scenarios/zigzag.yaml"));
  std::vector<std::vector<double>> winds;
  for (const char* c : {"pid_fcu", "ann_pd"}) {
    SimulationSetup s = setupFor(sc, c, 7);
    s.duration_s = 10.0;
    const RunResult r = runSimulation(s);
    const int wy = r.series.column("wind_y");
    ASSERT_GE(wy, 0);
    std::vector<double> w;
    for (const auto& row : r.series.rows) w.push_back(row[wy]);
    winds.push_back(w);
  }
  ASSERT_EQ(winds[0].size(), winds[1].size());
  EXPECT_EQ(winds[0], winds[1]);
}

/// Golden metrics: tests/golden/paper_metrics.csv, rows scenario,controller,seed,segment,metric,
/// value,band, regenerated on purpose by scripts/regenerate_golden.sh. A band absorbs the
/// last-bit differences between compilers and libm versions, not model changes.
TEST(Golden, PaperScenarioMetricsStayInTheirBands) {
  std::ifstream in(test::sourcePath("tests/golden/paper_metrics.csv"));
  ASSERT_TRUE(in) << "missing tests/golden/paper_metrics.csv (run scripts/regenerate_golden.sh)";
  std::string line;
  std::getline(in, line);
  struct Row {
    std::string segment, metric;
    double value, band;
  };
  std::map<std::tuple<std::string, std::string, std::uint64_t>, std::vector<Row>> expected;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string scenario, controller, seed, segment, metric, value, band;
    std::getline(ss, scenario, ',');
    std::getline(ss, controller, ',');
    std::getline(ss, seed, ',');
    std::getline(ss, segment, ',');
    std::getline(ss, metric, ',');
    std::getline(ss, value, ',');
    std::getline(ss, band, ',');
    expected[{scenario, controller, std::stoull(seed)}].push_back({segment, metric, std::stod(value), std::stod(band)});
  }
  ASSERT_GE(expected.size(), 12u);
  std::map<std::string, std::unique_ptr<Scenario>> scenarios;
  std::vector<BatchJob> jobs;
  for (const auto& [key, rows] : expected) {
    const std::string& name = std::get<0>(key);
    if (!scenarios.count(name)) {
      scenarios[name] = std::make_unique<Scenario>(loadScenario(test::sourcePath("scenarios/" + name + ".yaml")));
    }
    jobs.push_back({scenarios[name].get(), std::get<1>(key), std::get<2>(key), ""});
  }
  const std::vector<RunRecord> records = runBatch(jobs, 0);
  std::size_t checked = 0;
  for (const auto& r : records) {
    EXPECT_EQ(r.status, RunStatus::kCompleted) << r.scenario << " " << r.controller << " seed " << r.seed;
    for (const auto& row : expected.at({r.scenario, r.controller, r.seed})) {
      const auto seg = std::find_if(r.metrics.begin(), r.metrics.end(),
                                    [&](const SegmentMetrics& s) { return s.segment == row.segment; });
      ASSERT_NE(seg, r.metrics.end()) << row.segment;
      const double got = metricValue(seg->m, row.metric);
      EXPECT_LE(std::abs(got - row.value), row.band)
          << r.scenario << " / " << r.controller << " / seed " << r.seed << " / " << row.segment << ": " << row.metric
          << " = " << got << ", golden " << row.value << " +/- " << row.band;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
}

/// CVODE at the scenario tolerances against RK4 at 1 ms, both continuing across ticks on the
/// same truth propagator: RK4 at 1 ms is within 1e-8 relative of a 1e-10 CVODE reference on these
/// flights (docs/models.md), so the band (the golden one: 0.1 % + 0.0005 in the metric's unit)
/// measures CVODE's integration error at its tolerances.
TEST(Integrators, CvodeAndRk4MetricsAgreeOnThePaperScenarios) {
  std::vector<std::unique_ptr<Scenario>> scenarios;
  for (const char* name : {"zigzag_line", "zigzag", "circle"}) {
    scenarios.push_back(std::make_unique<Scenario>(loadScenario(test::sourcePath(std::string("scenarios/") + name + ".yaml"))));
    scenarios.push_back(std::make_unique<Scenario>(loadScenario(
        test::sourcePath(std::string("scenarios/") + name + ".yaml"), {{"integrator.method", "rk4"}})));
  }
  std::vector<BatchJob> jobs;
  for (const auto& sc : scenarios) {
    for (const char* c : {"pid_fcu", "pid_pos", "ann_pd"}) {
      for (std::uint64_t seed : {1, 2}) jobs.push_back({sc.get(), c, seed, ""});
    }
  }
  const std::vector<RunRecord> records = runBatch(jobs, 0);
  const std::size_t half = records.size() / 2;
  std::size_t checked = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < records.size(); i += 12) {
    for (std::size_t j = 0; j < 6; ++j) {
      const RunRecord& cv = records[i + j];
      const RunRecord& rk = records[i + 6 + j];
      ASSERT_EQ(cv.status, RunStatus::kCompleted) << cv.scenario << " " << cv.controller << " seed " << cv.seed;
      ASSERT_EQ(rk.status, RunStatus::kCompleted) << rk.scenario << " " << rk.controller << " seed " << rk.seed;
      ASSERT_EQ(cv.metrics.size(), rk.metrics.size());
      for (std::size_t k = 0; k < cv.metrics.size(); ++k) {
        for (const char* m : {"euclidean", "mae", "std", "contour", "max_speed", "max_accel", "max_tilt_deg"}) {
          const double a = metricValue(cv.metrics[k].m, m), b = metricValue(rk.metrics[k].m, m);
          if (std::isnan(a) && std::isnan(b)) continue;
          const double band = 0.001 * std::abs(b) + 0.0005;
          worst = std::max(worst, std::abs(a - b) / band);
          EXPECT_LE(std::abs(a - b), band) << cv.scenario << " / " << cv.controller << " / seed " << cv.seed << " / "
                                          << cv.metrics[k].segment << ": " << m << " CVODE " << a << ", RK4 " << b;
          ++checked;
        }
      }
    }
  }
  std::printf("CVODE against RK4 1 ms: worst difference %.3f of the band over %zu metrics\n", worst, checked);
  EXPECT_EQ(half, 18u);
  EXPECT_GT(checked, 300u);
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

TEST(Interrupt, CompareKeepsEveryFinishedRunAndWritesTheirTables) {
  // Given a batch of 600 runs, when it receives SIGINT once its first run file is written (polled
  // for at most 120 s: a sanitizer build under load is slow; a background job of `sh` ignores
  // SIGINT until the batch installs its handler, which it does before the first run)
  const fs::path work = fs::temp_directory_path() / ("y6sim_interrupt_" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const std::string runs_dir = (work / "out" / "runs").string();
  const std::string cmd = "sh -c '" + std::string(Y6SIM_BINARY) + " compare " +
                          test::sourcePath("scenarios/zigzag_line.yaml") + " --seeds 1-200 --out " +
                          (work / "out").string() + " > /dev/null 2>&1 & p=$!; i=0; until find " + runs_dir +
                          " -name \"*.json\" 2> /dev/null | grep -q . || [ $i -ge 1200 ]; do sleep 0.1; i=$((i+1)); " +
                          "done; kill -INT $p; wait $p; echo $? > " + (work / "rc").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  // Then it exits with 130, and the aggregate CSV holds exactly the runs whose JSON was written
  EXPECT_EQ(readFile(work / "rc"), "130\n");
  std::size_t jsons = 0;
  for (const auto& e : fs::recursive_directory_iterator(work / "out" / "runs")) {
    if (e.path().extension() == ".json") ++jsons;
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left a temporary file: " << e.path();
  }
  EXPECT_GT(jsons, 0u);
  EXPECT_LT(jsons, 600u);
  std::ifstream csv(work / "out" / "compare.csv");
  std::string line;
  std::set<std::string> runs;
  std::getline(csv, line);
  while (std::getline(csv, line)) runs.insert(line.substr(0, line.find(',', line.find(',', line.find(',') + 1) + 1)));
  EXPECT_EQ(runs.size(), jsons);
  EXPECT_TRUE(fs::exists(work / "out" / "tables.md"));
  fs::remove_all(work);
}

}  // namespace
}  // namespace y6sim
