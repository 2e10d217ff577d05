// Flies SCENARIO with CONTROLLER for 12 s through the installed library and prints
// "<version> <status> rmse=<m>" (tests/install.cmake checks it).
#include <cstdio>
#include <exception>

#include "y6sim/model/version.hpp"
#include "y6sim/study/batch.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fly SCENARIO CONTROLLER\n");
    return 2;
  }
  try {
    const y6sim::Scenario sc = y6sim::loadScenario(argv[1], {{"duration_s", "12"}});
    const y6sim::RunRecord r = y6sim::runAndMeasure(sc, argv[2], sc.seed);
    std::printf("y6sim %s %s rmse=%.4f\n", Y6SIM_VERSION, y6sim::toString(r.status), r.metrics.front().m["rmse"]);
    return r.status == y6sim::RunStatus::kCompleted ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
