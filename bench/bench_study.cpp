// Benchmarks of the study layer's per-run work around a flight: drawing a random scenario for a
// seed (scenarioForSeed of a Monte Carlo of the circle with six distributions, one of each kind
// and a list element) and writing a run's JSON (metricsJson of a flown circle, in a batch).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/run_file.hpp"

namespace y6sim {
namespace {

const std::string kCircle = std::string(Y6SIM_SOURCE_DIR) + "/scenarios/circle.yaml";

Scenario monteCarloCircle() {
  return loadScenario(kCircle, {parseOverride("vehicle.mass_kg={scale_normal: 0.1, truncate: [1.7, 2.7]}"),
                                parseOverride("wind.speed_m_s={uniform: [0, 8]}"),
                                parseOverride("wind.direction_from_deg={normal: [90, 20]}"),
                                parseOverride("vehicle.inertia_kg_m2[2]={lognormal: [-3.411, 0.03], truncate: [0.03, 0.036]}"),
                                parseOverride("vehicle.inertia_kg_m2[0]={choice: [0.018, 0.02, 0.016]}"),
                                parseOverride("vehicle.inertia_kg_m2[1]={normal: [0.025, 0.002], truncate: [0.02, 0.03]}")});
}

void BM_ScenarioForSeed(benchmark::State& state) {
  const Scenario sc = monteCarloCircle();
  std::uint64_t seed = 1;
  for (auto _ : state) {
    Scenario drawn = scenarioForSeed(sc, seed++);
    benchmark::DoNotOptimize(drawn.parameters.data());
  }
}
BENCHMARK(BM_ScenarioForSeed)->Unit(benchmark::kMicrosecond);

void BM_MetricsJson(benchmark::State& state) {
  const Scenario sc = monteCarloCircle();
  const RunRecord r = runAndMeasure(sc, "pid_pos", 3);  // flown once, outside the timing
  BatchIdentity batch;
  batch.command = "compare";
  batch.scenarios = {r.scenario};
  batch.controllers = {"pid_pos", "se3"};
  batch.runs = 16;
  batch.hash = "0123456789abcdef";
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string json = metricsJson(r, &batch);
    bytes += json.size();
    benchmark::DoNotOptimize(json.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_MetricsJson)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace y6sim
