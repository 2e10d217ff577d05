// Closed-loop real-time factor: one 60 s flight (5 m circle at 1 m/s in 5 m/s Dryden wind, RTK
// GPS, Kalman estimator, CVODE at rtol 1e-6) per controller, no time-series logging.
#include <benchmark/benchmark.h>

#include <string>

#include "y6sim/simulation.hpp"

namespace y6sim {
namespace {

void BM_ClosedLoop60s(benchmark::State& state) {
  const std::string root = Y6SIM_SOURCE_DIR;
  const std::string name = controllerNames()[static_cast<std::size_t>(state.range(0))];
  SimulationSetup s;
  s.vehicle = loadVehicleFile(root + "/scenarios/vehicles/y6_default.yaml");
  const GainsSet gains = loadGainsFile(root + "/scenarios/controllers/paper_gains.yaml");
  s.inner_loop = gains.inner_loop;
  s.controller = controllerConfig(gains, name);
  s.gps = gpsPreset("rtk");
  s.estimator = estimatorDefaults(s.gps);
  s.wind.speed_m_s = 5.0;
  s.wind.direction_from_deg = 90.0;
  s.wind.turbulence = true;
  s.wind.w20_m_s = 5.0;
  s.integrator.rel_tol = 1e-6;
  s.integrator.abs_tol = 1e-8;
  s.rates.log_hz = 0.0;
  s.trajectory = makeCircle(Eigen::Vector3d(0, 0, 10), 5.0, 1.0, 60.0 / (10.0 * M_PI));
  double end = 0.0;
  for (auto _ : state) {
    const RunResult r = runSimulation(s);
    end = r.end_time_s;
    benchmark::DoNotOptimize(r.p_W.data());
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(end * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(name);
}
BENCHMARK(BM_ClosedLoop60s)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace y6sim
