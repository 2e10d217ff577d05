// The Y6's results to the last digit: the circle flown by every controller that flies a
// reference, seed 1, each run's per-segment metrics at 17 significant digits (the run file's
// "segments") against tests/golden/y6_exact_circle.txt. The golden test of test_determinism.cpp
// is banded and cannot see a change in the last digits; this one fails on any. A change made on
// purpose regenerates the file: Y6SIM_UPDATE_Y6_EXACT=1 build/y6sim_tests
// --gtest_filter='Y6Exact.*' (docs/models.md, "Y6 results"). Every recorded value must be the
// same bits; a metric added to the registry after the recording is not in the file and is not
// compared (its own test pins it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "test_helpers.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim {
namespace {

TEST(Y6Exact, CircleMetricsAreTheRecordedOnesToTheLastDigit) {
  const Scenario scenario = loadScenario(test::sourcePath("scenarios/circle.yaml"));
  std::ostringstream now;
  for (const std::string& c : referenceControllerNames()) {
    const std::string json = metricsJson(runAndMeasure(scenario, c, 1));
    const std::size_t at = json.find("\"segments\"");
    ASSERT_NE(at, std::string::npos) << json;
    std::string segments = json.substr(at);
    std::replace(segments.begin(), segments.end(), '\n', ' ');  // one line per controller
    now << c << " " << segments << "\n";
  }
  const std::string path = test::sourcePath("tests/golden/y6_exact_circle.txt");
  if (const char* update = std::getenv("Y6SIM_UPDATE_Y6_EXACT"); update && std::string(update) == "1") {
    std::ofstream(path) << now.str();
    GTEST_SKIP() << "wrote " << path;
  }
  const std::string recorded = test::readFile(path);
  ASSERT_FALSE(recorded.empty()) << "missing " << path;
  // Line by line, so that a failure names the controller; value by value, so that it names the
  // segment and the metric.
  std::istringstream a(now.str()), b(recorded);
  std::string la, lb;
  while (std::getline(b, lb)) {
    ASSERT_TRUE(std::getline(a, la)) << "fewer controllers than recorded: " << lb.substr(0, 40);
    const std::string controller = lb.substr(0, lb.find(' '));
    ASSERT_EQ(la.substr(0, la.find(' ')), controller);
    const auto want = nlohmann::json::parse("{" + lb.substr(lb.find(' ') + 1)).at("segments");
    const auto got = nlohmann::json::parse("{" + la.substr(la.find(' ') + 1)).at("segments");
    ASSERT_EQ(got.size(), want.size()) << controller;
    for (std::size_t k = 0; k < want.size(); ++k) {
      for (const auto& [key, value] : want[k].items()) {
        ASSERT_TRUE(got[k].contains(key)) << controller << " " << key << " is no longer written";
        EXPECT_EQ(got[k][key], value) << "the Y6's circle metrics changed (" << controller << ", "
                                      << want[k].value("segment", "?") << ", " << key << ")";
      }
    }
  }
  EXPECT_FALSE(std::getline(a, la)) << "a controller more than recorded: " << la.substr(0, 40);
}

}  // namespace
}  // namespace y6sim
