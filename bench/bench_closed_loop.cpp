// Closed-loop real-time factors, no time-series logging:
//   BM_ClosedLoop60s/<controller>     60 s of the paper's circle scenario (2 m circle at 1 m/s in
//                                     5 m/s Dryden wind, RTK GPS, Kalman estimator), scenario
//                                     integrator (CVODE);
//   BM_ClosedLoopZigzag/<controller>  the whole zigzag_line flight (42 s) with CVODE at the
//                                     scenario tolerances; each iteration also flies RK4 at 1 ms
//                                     on the same setup, timed apart, so `cvode_over_rk4` (the
//                                     ratio of real-time factors) is measured in the same run
//                                     under the same load. `steps_per_tick` is CVODE's. Times
//                                     are the thread's CPU time (real time per core: the
//                                     machine is shared, and wall time counts other jobs).
#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>
#include <string>

#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

void BM_ClosedLoop60s(benchmark::State& state, const std::string& name) {
  const std::string root = Y6SIM_SOURCE_DIR;
  const Scenario sc = loadScenario(root + "/scenarios/circle.yaml", {{"duration_s", "60"}});
  SimulationSetup s = setupFor(sc, name, 1);
  s.rates.log_hz = 0.0;
  double end = 0.0;
  for (auto _ : state) {
    const RunResult r = runSimulation(s);
    end = r.end_time_s;
    benchmark::DoNotOptimize(r.end_time_s);
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(end * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_ClosedLoopZigzag(benchmark::State& state, const std::string& name) {
  auto cpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const std::string root = Y6SIM_SOURCE_DIR;
  const Scenario sc = loadScenario(root + "/scenarios/zigzag_line.yaml");
  SimulationSetup cvode = setupFor(sc, name, 1);
  cvode.rates.log_hz = 0.0;
  cvode.integrator.method = IntegratorMethod::kCvode;
  SimulationSetup rk4 = cvode;
  rk4.integrator.method = IntegratorMethod::kRk4;
  rk4.integrator.rk4_step_s = 1e-3;
  double cvode_s = 0.0, rk4_s = 0.0, flown_s = 0.0;
  long steps = 0, ticks = 0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    const RunResult a = runSimulation(cvode);
    const double t1 = cpu_s();
    const RunResult b = runSimulation(rk4);
    const double t2 = cpu_s();
    state.SetIterationTime(t1 - t0);
    cvode_s += t1 - t0;
    rk4_s += t2 - t1;
    flown_s += a.end_time_s;
    steps += a.integrator_stats.steps;
    ticks += std::lround(a.end_time_s * cvode.rates.inner_hz);
    benchmark::DoNotOptimize(b.end_time_s);
  }
  state.counters["realtime_factor"] = flown_s / cvode_s;
  state.counters["rk4_1ms_realtime_factor"] = flown_s / rk4_s;
  state.counters["cvode_over_rk4"] = rk4_s / cvode_s;
  state.counters["steps_per_tick"] = static_cast<double>(steps) / static_cast<double>(ticks);
}

// One benchmark per registered controller that flies a reference.
const bool kRegistered = [] {
  for (const auto& name : referenceControllerNames()) {
    benchmark::RegisterBenchmark(("BM_ClosedLoop60s/" + name).c_str(), BM_ClosedLoop60s, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_ClosedLoopZigzag/" + name).c_str(), BM_ClosedLoopZigzag, name)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace y6sim
