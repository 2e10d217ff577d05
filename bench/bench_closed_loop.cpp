// Closed-loop real-time factor: one 60 s flight of the paper's circle scenario (2 m circle at
// 1 m/s in 5 m/s Dryden wind, RTK GPS, Kalman estimator, CVODE at rtol 1e-6) per controller, no
// time-series logging.
#include <benchmark/benchmark.h>

#include <string>

#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

void BM_ClosedLoop60s(benchmark::State& state, const std::string& name) {
  const std::string root = Y6SIM_SOURCE_DIR;
  // The paper's circle scenario (paper environment: 5 m/s crosswind, Dryden, RTK GPS, Kalman
  // estimator, CVODE rtol 1e-6), flown for 60 s without time-series logging.
  const Scenario sc = loadScenario(root + "/scenarios/circle.yaml", {{"duration_s", "60"}});
  SimulationSetup s = setupFor(sc, name, 1);
  s.rates.log_hz = 0.0;
  double end = 0.0;
  for (auto _ : state) {
    const RunResult r = runSimulation(s);
    end = r.end_time_s;
    benchmark::DoNotOptimize(r.p_W.data());
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(end * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// One benchmark per registered controller that flies a reference.
const bool kRegistered = [] {
  for (const auto& name : referenceControllerNames()) {
    benchmark::RegisterBenchmark(("BM_ClosedLoop60s/" + name).c_str(), BM_ClosedLoop60s, name)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace y6sim
