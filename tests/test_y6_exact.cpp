// The Y6's results to the last digit: the circle flown by every controller that flies a
// reference, seed 1, each run's per-segment metrics at 17 significant digits (the run file's
// "segments") against tests/golden/y6_exact_circle.txt. The golden test of test_determinism.cpp
// is banded and cannot see a change in the last digits; this one fails on any. A change made on
// purpose regenerates the file: Y6SIM_UPDATE_Y6_EXACT=1 build/y6sim_tests
// --gtest_filter='Y6Exact.*' (docs/models.md, "Y6 results").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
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
  // Line by line, so that a failure names the controller.
  std::istringstream a(now.str()), b(recorded);
  std::string la, lb;
  while (std::getline(b, lb)) {
    ASSERT_TRUE(std::getline(a, la)) << "fewer controllers than recorded: " << lb.substr(0, 40);
    EXPECT_EQ(la, lb) << "the Y6's circle metrics changed (" << la.substr(0, la.find(' ')) << ")";
  }
  EXPECT_FALSE(std::getline(a, la)) << "a controller more than recorded: " << la.substr(0, 40);
}

}  // namespace
}  // namespace y6sim
