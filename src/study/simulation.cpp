#include "y6sim/study/simulation.hpp"
#include "y6sim/model/units.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "y6sim/control/inner_loop.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/random.hpp"

namespace y6sim {

const char* toString(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kCrashed: return "crashed";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kSolverError: return "solver_error";
    case RunStatus::kFailed: return "failed";
  }
  return "?";
}

int TimeSeries::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

Eigen::Vector3d eulerZyxDeg(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw) * kRadToDeg;
}

std::vector<std::string> seriesColumns(const Controller& c) {
  std::vector<std::string> cols{"t"};
  auto add3 = [&](const std::string& base) {
    for (const char* a : {"_x", "_y", "_z"}) cols.push_back(base + a);
  };
  add3("p");
  add3("p_ref");
  add3("v");
  add3("v_ref");
  for (const char* a : {"roll_deg", "pitch_deg", "yaw_deg"}) cols.emplace_back(a);
  add3("omega");
  for (int i = 1; i <= kNumRotors; ++i) cols.push_back("rotor_" + std::to_string(i));
  add3("wind");
  add3("gps");
  add3("gps_err");
  add3("est_p");
  add3("est_v");
  add3("a_des");
  cols.emplace_back("thrust_sp");
  for (const auto& n : c.internalNames()) cols.push_back(n);
  return cols;
}

}  // namespace

RunResult runSimulation(const SimulationSetup& s) {
  RunResult r;
  const VehicleParams& vp = s.vehicle;
  const RotorGeometry geometry = makeGeometry(vp);
  const Mixer mixer(vp);
  const Trajectory& traj = *s.trajectory;
  const double duration = s.duration_s >= 0.0 ? s.duration_s : traj.duration_s();
  const double dt_in = 1.0 / s.rates.inner_hz;
  const double dt_pos = 1.0 / s.rates.position_hz;

  ControllerContext ctx;
  ctx.mass_kg = vp.mass_kg;
  ctx.gravity_m_s2 = vp.gravity_m_s2;
  ctx.thrust_min_N = 0.1 * vp.mass_kg * vp.gravity_m_s2;
  ctx.thrust_max_N = yawBalancedThrustLimit(vp);
  std::unique_ptr<Controller> controller = makeController(s.controller, ctx);
  InnerLoop inner(s.inner_loop, mixer);
  // Each noise model has its own stream: the block's `seed` if given, else derived from the
  // scenario seed, so the same seed gives every controller the same wind and sensor noise.
  Wind wind(s.wind, s.wind.seed.value_or(deriveSeed(s.seed, "wind")));
  Gps gps(s.gps, s.gps.seed.value_or(deriveSeed(s.seed, "gps")));
  Estimator estimator(s.estimator, vp.gravity_m_s2, s.estimator.seed.value_or(deriveSeed(s.seed, "estimator")));

  const ReferenceSample ref0 = traj.sample(0.0);
  StateVector x = hoverState(vp, ref0.p_W, ref0.yaw_rad);
  RotorArray cmd = trimRotorSpeeds(vp);
  Eigen::Vector3d wind_W = wind.velocity_W(0.0, ref0.p_W.z());

  IntegratorOptions io = s.integrator;
  if (io.initial_step_s <= 0.0) io.initial_step_s = dt_in / 20.0;
  auto integrator = makeIntegrator(io, sx::kSize, [&](double, const double* xs, double* xdot) {
    stateDerivative(vp, geometry, xs, cmd, wind_W, xdot);
  });

  auto truthInput = [&](double t) {
    EstimatorInput in;
    in.t_s = t;
    in.p_W = x.segment<3>(sx::kP);
    in.v_W = x.segment<3>(sx::kV);
    in.q_WB = quaternionOf(x).normalized();
    in.omega_B = x.segment<3>(sx::kOmega);
    StateVector xdot;
    stateDerivative(vp, geometry, x.data(), cmd, wind_W, xdot.data());
    const Eigen::Vector3d a_W = xdot.segment<3>(sx::kV);
    in.specific_force_B = in.q_WB.inverse() * (a_W + Eigen::Vector3d(0, 0, vp.gravity_m_s2));
    return in;
  };
  estimator.initialize(truthInput(0.0));

  const bool logging = s.rates.log_hz > 0.0;
  if (logging) r.series.columns = seriesColumns(*controller);
  std::vector<double> internals;
  const long n_ticks = std::lround(duration * s.rates.inner_hz);
  const long log_every = logging ? std::max(1L, std::lround(s.rates.inner_hz / s.rates.log_hz)) : 0;
  for (auto* v : {&r.p_W, &r.p_ref_W, &r.v_W}) v->reserve(static_cast<std::size_t>(n_ticks) + 1);
  r.t_s.reserve(static_cast<std::size_t>(n_ticks) + 1);
  r.tilt_deg.reserve(static_cast<std::size_t>(n_ticks) + 1);
  long next_pos = 0;  // index j of the next position update, at j * dt_pos
  double last_pos_t = 0.0;
  AttitudeThrustSetpoint sp;
  sp.thrust_N = vp.mass_kg * vp.gravity_m_s2;
  sp.q_sp_WB = quaternionOf(x);
  Eigen::Vector3d last_fix = Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Vector3d last_fix_error = last_fix;

  for (long k = 0; k <= n_ticks; ++k) {
    const double t = k * dt_in;
    const ReferenceSample ref = traj.sample(t);

    // Sensing.
    gps.recordTruth(t, x.segment<3>(sx::kP));
    if (k > 0) estimator.predict(truthInput(t));
    if (auto fix = gps.poll(t)) {
      estimator.correct(*fix);
      last_fix = fix->p_W;
      last_fix_error = fix->error_W;
    }
    const EstimatedState& est = estimator.state();

    // Record truth for the metrics.
    r.t_s.push_back(t);
    r.p_W.push_back(x.segment<3>(sx::kP));
    r.p_ref_W.push_back(ref.p_W);
    r.v_W.push_back(x.segment<3>(sx::kV));
    const Eigen::Vector3d z_B = quaternionOf(x).normalized() * Eigen::Vector3d::UnitZ();
    const double tilt_deg = std::acos(std::clamp(z_B.z(), -1.0, 1.0)) * kRadToDeg;
    r.max_tilt_deg = std::max(r.max_tilt_deg, tilt_deg);
    r.tilt_deg.push_back(tilt_deg);
    r.end_time_s = t;

    // End conditions.
    if (!x.allFinite()) {
      r.status = RunStatus::kDiverged;
      r.message = "state is not finite";
      break;
    }
    if (x[sx::kP + 2] < 0.0) {
      r.status = RunStatus::kCrashed;
      std::ostringstream m;
      m << "altitude below 0 at t = " << t << " s";
      r.message = m.str();
      break;
    }
    if (tilt_deg > 90.0) {
      r.status = RunStatus::kDiverged;
      std::ostringstream m;
      m << "tilt " << tilt_deg << " deg beyond 90 deg at t = " << t << " s";
      r.message = m.str();
      break;
    }

    if (s.open_loop) {
      cmd = s.open_loop->at(t);
    } else if (t + 1e-9 >= next_pos * dt_pos) {
      // Position controller at its own rate, on the estimate.
      PositionControllerInput in;
      in.t_s = t;
      in.p_W = est.p_W;
      in.v_W = est.v_W;
      in.q_WB = est.q_WB;
      in.p_ref_W = ref.p_W;
      in.v_ref_W = ref.v_W;
      in.a_ref_W = ref.a_W;
      in.yaw_ref_rad = ref.yaw_rad;
      // The real interval since the last update: 30 Hz on 250 Hz ticks alternates 36/32/32 ms.
      const double dt = next_pos == 0 ? dt_pos : t - last_pos_t;
      last_pos_t = t;
      const auto t0 = std::chrono::steady_clock::now();
      sp = controller->update(in, dt);
      r.controller_wall_ns +=
          std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
      ++r.position_updates;
      ++next_pos;
    }

    // Inner loop on the measured attitude and rates.
    if (!s.open_loop) cmd = inner.update(sp.q_sp_WB, sp.thrust_N, est.q_WB, est.omega_B, dt_in).omega_cmd_rad_s;

    if (logging && k % log_every == 0) {
      std::vector<double> row;
      row.reserve(r.series.columns.size());
      row.push_back(t);
      auto put = [&](const auto& v) {
        for (int i = 0; i < v.size(); ++i) row.push_back(v[i]);
      };
      put(x.segment<3>(sx::kP));
      put(ref.p_W);
      put(x.segment<3>(sx::kV));
      put(ref.v_W);
      put(eulerZyxDeg(quaternionOf(x).normalized()));
      put(x.segment<3>(sx::kOmega));
      put(x.segment<6>(sx::kRotor));
      put(wind_W);
      put(last_fix);
      put(last_fix_error);
      put(est.p_W);
      put(est.v_W);
      put(sp.a_des_W);
      row.push_back(sp.thrust_N);
      controller->internals(internals);
      row.insert(row.end(), internals.begin(), internals.end());
      r.series.rows.push_back(std::move(row));
    }
    if (k == n_ticks) break;

    // Physics to the next tick with commands and wind held.
    wind_W = wind.velocity_W(t, x[sx::kP + 2]);
    normalizeQuaternion(x);
    try {
      integrator->reset(t, x.data());
      integrator->advanceTo(t + dt_in);
    } catch (const IntegratorError& e) {
      r.status = RunStatus::kSolverError;
      r.message = e.what();
      break;
    }
    std::copy(integrator->state(), integrator->state() + sx::kSize, x.data());
  }
  r.integrator_stats = integrator->stats();
  return r;
}

}  // namespace y6sim
