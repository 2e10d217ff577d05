// Benchmarks of the flight core: the truth-model derivative, and 60 s of open-loop flight with
// 250 Hz zero-order-hold rotor commands integrated by CVODE and by RK4. The counter
// `realtime_factor` is simulated seconds per wall-clock second.
#include <benchmark/benchmark.h>

#include <cmath>

#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/integrator.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/propagator.hpp"
#include "y6sim/scenario/loaders.hpp"

namespace y6sim {
namespace {

VehicleParams benchVehicle() { return loadVehicleFile(std::string(Y6SIM_SOURCE_DIR) + "/scenarios/vehicles/y6_default.yaml"); }

void BM_StateDerivative(benchmark::State& state) {
  const VehicleParams p = benchVehicle();
  const RotorGeometry g = makeGeometry(p);
  StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 10), 0.3);
  x.segment<3>(sx::kV) << 3.0, -1.0, 0.5;
  x.segment<3>(sx::kOmega) << 0.2, -0.1, 0.05;
  const RotorArray cmd = trimRotorSpeeds(p) * 1.01;
  const Eigen::Vector3d wind(0.0, -5.0, 0.3);
  StateVector xdot(x.size());
  for (auto _ : state) {
    x[0] += 1e-9;  // vary the input so the call cannot be hoisted
    stateDerivative(p, g, x.data(), cmd, wind, xdot.data());
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_StateDerivative);

void BM_OpenLoop60s(benchmark::State& state) {
  const VehicleParams p = benchVehicle();
  const RotorGeometry g = makeGeometry(p);
  const Mixer mixer(p);
  IntegratorOptions o;
  o.method = state.range(0) == 0 ? IntegratorMethod::kCvode : IntegratorMethod::kRk4;
  o.rel_tol = 1e-6;  // the closed-loop defaults (scenario integrator tolerances)
  o.abs_tol = 1e-8;
  o.rk4_step_s = 1e-3;
  o.initial_step_s = state.range(1) * 1e-4;
  const double tick = 1.0 / 250.0, duration = 60.0;
  const int ticks = static_cast<int>(std::lround(duration / tick));
  // Precompute the 250 Hz command sequence (gentle doublets around hover) outside the timing.
  std::vector<RotorArray> commands(ticks);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * tick;
    Wrench w;
    w.thrust_N = p.mass_kg * p.gravity_m_s2 * (1.0 + 0.1 * std::sin(0.9 * t));
    w.torque_B = Eigen::Vector3d(0.02 * std::sin(2.1 * t), 0.015 * std::sin(1.3 * t), 0.02 * std::sin(0.7 * t));
    commands[k] = mixer.allocate(w).omega_cmd_rad_s;
  }
  long steps = 0, evals = 0;
  for (auto _ : state) {
    StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 100));
    RotorArray cmd = commands[0];
    auto integ = makeIntegrator(o, sx::size(p.rotorCount()), [&](double, const double* s, double* sdot) {
      stateDerivative(p, g, s, cmd, Eigen::Vector3d::Zero(), sdot);
    });
    for (int k = 0; k < ticks; ++k) {
      cmd = commands[k];
      normalizeQuaternion(x);
      integ->reset(k * tick, x.data());
      integ->advanceTo((k + 1) * tick);
      std::copy(integ->state(), integ->state() + sx::size(p.rotorCount()), x.data());
    }
    benchmark::DoNotOptimize(x.data());
    steps = integ->stats().steps;
    evals = integ->stats().rhs_evals;
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs_evals"] = static_cast<double>(evals);
  state.SetLabel(state.range(0) == 0 ? (state.range(1) == 0 ? "cvode rtol 1e-6, h0 estimated" : "cvode rtol 1e-6, h0 0.2 ms")
                                     : "rk4 h 1 ms");
}
// Args: {method 0 = CVODE / 1 = RK4, CVODE first step after each reset in units of 0.1 ms (0 = estimated)}.
BENCHMARK(BM_OpenLoop60s)->Args({0, 0})->Args({0, 2})->Args({1, 0})->Unit(benchmark::kMillisecond);

/// The bounded 10 s open-loop manoeuvre of tests/test_integrator.cpp (hover trim plus 250 Hz
/// zero-order-hold doublets and a collective pulse), flown at the integrator tolerances `o`:
/// method 0 is the pre-issue-13 scheme (19 states, CVODE re-initialised at every tick after
/// re-normalising q), method 1 the TruthPropagator (rotors in closed form, CVODE continued).
StateVector flyManoeuvre(int method, const IntegratorOptions& o, long* steps) {
  const VehicleParams p = benchVehicle();
  const RotorGeometry g = makeGeometry(p);
  const Mixer mixer(p);
  auto command = [&](double t) {
    Wrench w;
    w.thrust_N = p.mass_kg * p.gravity_m_s2 * (1.0 + 0.15 * std::sin(0.9 * t));
    w.torque_B = Eigen::Vector3d(0.02 * std::sin(2.1 * t), 0.015 * std::sin(1.3 * t + 0.4), 0.05 * std::sin(0.7 * t));
    return mixer.allocate(w).omega_cmd_rad_s;
  };
  const double tick = 0.004;
  const StateVector x0 = hoverState(p, Eigen::Vector3d(0, 0, 50));
  IntegratorOptions io = o;
  io.initial_step_s = tick / 20.0;  // as the closed loop
  if (method == 1) {
    io.max_step_s = tick / 2.0;  // as the closed loop
    TruthPropagator prop(p, io, 0.0, x0);
    for (int k = 0; k < 2500; ++k) prop.advance(command(k * tick), WindRamp::constant(k * tick, (k + 1) * tick, Eigen::Vector3d::Zero()));
    *steps = prop.stats().steps;
    return prop.state();
  }
  StateVector x = x0;
  RotorArray cmd;
  auto integ = makeIntegrator(io, sx::size(p.rotorCount()), [&](double, const double* s, double* sdot) {
    stateDerivative(p, g, s, cmd, Eigen::Vector3d::Zero(), sdot);
  });
  for (int k = 0; k < 2500; ++k) {
    cmd = command(k * tick);
    normalizeQuaternion(x);
    integ->reset(k * tick, x.data());
    integ->advanceTo((k + 1) * tick);
    std::copy(integ->state(), integ->state() + sx::size(p.rotorCount()), x.data());
  }
  *steps = integ->stats().steps;
  return x;
}

/// Accuracy of CVODE at the default tolerances (IntegratorOptions) on the manoeuvre, against the
/// same scheme at rtol = atol = 1e-12: position error (m), attitude error (rad, the angle of
/// q_ref^-1 q) and steps per 4 ms tick.
void BM_OpenLoopAccuracy(benchmark::State& state) {
  const int method = static_cast<int>(state.range(0));
  IntegratorOptions tight;
  tight.rel_tol = 1e-12;
  tight.abs_tol = 1e-12;
  tight.max_steps = 1000000;
  IntegratorOptions defaults;
  if (method == 0) {  // the defaults before issue 13
    defaults.rel_tol = 1e-6;
    defaults.abs_tol = 1e-8;
  }
  if (state.range(3) > 0) defaults.max_order = static_cast<int>(state.range(3));
  if (state.range(1) > 0) {  // a point of the accuracy-cost curve
    defaults.rel_tol = std::pow(10.0, -static_cast<double>(state.range(1)));
    defaults.abs_tol = std::pow(10.0, -static_cast<double>(state.range(2)));
  }
  long steps_ref = 0, steps = 0;
  const StateVector ref = flyManoeuvre(method, tight, &steps_ref);
  StateVector x;
  for (auto _ : state) {
    x = flyManoeuvre(method, defaults, &steps);
    benchmark::DoNotOptimize(x.data());
  }
  const Eigen::Quaterniond q = quaternionOf(x).normalized(), q_ref = quaternionOf(ref).normalized();
  state.counters["position_error_m"] = (x.segment<3>(sx::kP) - ref.segment<3>(sx::kP)).norm();
  state.counters["attitude_error_rad"] = q_ref.angularDistance(q);
  state.counters["steps_per_tick"] = static_cast<double>(steps) / 2500.0;
  state.counters["rtol"] = defaults.rel_tol;
  state.counters["atol"] = defaults.abs_tol;
  state.SetLabel(method == 0 ? "19 states, CVODE re-initialised per tick" : "TruthPropagator, CVODE continued");
}
// Args: {scheme, -log10 rtol, -log10 atol, highest Adams order}; 0: the scheme's default.
BENCHMARK(BM_OpenLoopAccuracy)
    ->Args({0, 0, 0, 0})
    ->Args({1, 0, 0, 0})
    ->Args({1, 6, 8, 0})
    ->Args({1, 7, 8, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace y6sim
