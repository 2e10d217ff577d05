#include "y6sim/study/simulation.hpp"
#include "y6sim/model/units.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "y6sim/control/controller_model.hpp"
#include "y6sim/control/derivative_filter.hpp"
#include "y6sim/control/inner_loop.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/propagator.hpp"
#include "y6sim/model/rotor_faults.hpp"
#include "y6sim/model/random.hpp"

namespace y6sim {

const char* toString(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kCrashed: return "crashed";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kSolverError: return "solver_error";
    case RunStatus::kControllerError: return "controller_error";
    case RunStatus::kFailed: return "failed";
  }
  return "?";
}

const std::vector<RunStatus>& allRunStatuses() {
  static const std::vector<RunStatus> all = {RunStatus::kCompleted,   RunStatus::kCrashed,         RunStatus::kDiverged,
                                             RunStatus::kSolverError, RunStatus::kControllerError, RunStatus::kFailed};
  return all;
}

const RunStatus* parseRunStatus(const std::string& text) {
  for (const RunStatus& s : allRunStatuses()) {
    if (text == toString(s)) return &s;
  }
  return nullptr;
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

/// A rate in whole Hz (the tick clock counts whole inner ticks).
long wholeHz(double hz, const char* what) {
  const long n = std::lround(hz);
  if (!(hz > 0.0) || std::abs(hz - static_cast<double>(n)) > 1e-9 * hz) {
    std::ostringstream m;
    m << "runSimulation: " << what << " must be a whole number of Hz, got " << hz;
    throw std::invalid_argument(m.str());
  }
  return n;
}

/// The vehicle the flight controller is built for (SimulationSetup::nominal_vehicle).
const VehicleParams& controllerVehicle(const SimulationSetup& s) {
  return s.nominal_vehicle ? *s.nominal_vehicle : s.vehicle;
}

/// The controller's context from the vehicle it believes in (the model vehicle: the nominal one
/// with the controller_model's values) and that vehicle's mixer. A hover-thrust estimate sets the
/// mass the thrust is computed with (hover thrust / g).
ControllerContext contextFor(const SimulationSetup& s, const VehicleParams& vp, const ControllerModel& model,
                             const Mixer& mixer) {
  ControllerContext ctx;
  ctx.mass_kg = model.hover_thrust_N ? *model.hover_thrust_N / vp.gravity_m_s2 : vp.mass_kg;
  ctx.gravity_m_s2 = vp.gravity_m_s2;
  ctx.inertia_kg_m2 = vp.inertia_kg_m2;
  ctx.geometry = mixer.geometry();
  ctx.rotor_count = vp.rotorCount();
  ctx.thrust_min_N = 0.1 * vp.mass_kg * vp.gravity_m_s2;
  ctx.thrust_max_N = mixer.thrustLimit();
  ctx.torque_max_N_m = mixer.maxTorque();
  ctx.inner_hz = s.rates.inner_hz;
  ctx.position_hz = s.rates.position_hz;
  ctx.seed = s.seed;
  ctx.scenario = s.scenario_name;
  return ctx;
}

}  // namespace

/// The closed loop of one run, cut into the steps of the file comment of simulation.hpp; driven
/// by SteppedSimulation (one controller update at a time).
class ClosedLoop {
 public:
  explicit ClosedLoop(const SimulationSetup& s);
  bool next();
  void update();
  void apply(const ControllerOutput& out);
  RunResult finish();

  const ControllerInput& input() const { return in_; }
  double dt() const { return dt_update_; }
  bool pending() const { return pending_; }
  bool ended() const { return ended_; }
  const RunResult& partial() const { return r_; }
  double time() const { return t_; }
  const StateVector& truth() const { return x_; }
  const EstimatedState& estimate() const { return estimator_.state(); }
  const ReferenceSample& reference() const { return ref_; }
  const ControllerContext& context() const { return ctx_; }

 private:
  /// One column of the time series: its name and the value it reads from the loop's state.
  struct Column {
    std::string name;
    std::function<double(const ClosedLoop&)> value;
  };
  static std::vector<Column> seriesColumns(const Controller& c, int rotors);

  void sense();
  bool endReached();
  void applyKnownFaults();  ///< detected rotor faults: the allocation and the controller's rotor health
  void applyRotorFaults();  ///< the truth of the rotor faults over the coming tick
  void trackRecovery();
  bool controllerDue();  ///< whether the controller updates at this tick (then in_ and dt_update_ are set)
  void acceptOutput(std::chrono::steady_clock::time_point t0);  ///< out_ is the update's output
  bool finishTick();  ///< the rest of the tick after the controller; false: the run ends
  void innerStep();
  void logRow();
  bool integrate();
  EstimatorInput truthInput() const;

  const SimulationSetup& s_;
  const VehicleParams& vp_;
  const RotorGeometry geometry_;
  const ControllerModel model_;   ///< what the controller believes (the nominal vehicle by default)
  const VehicleParams model_vp_;  ///< the vehicle of that belief: the controller's mixer and context
  const Mixer model_mixer_;
  const Trajectory& traj_;
  const ControllerContext ctx_;
  std::unique_ptr<Controller> controller_;
  InnerLoop inner_;
  Wind wind_;
  Gps gps_;
  Estimator estimator_;
  std::unique_ptr<TruthPropagator> truth_;
  // Faults (docs/faults.md)
  RotorFaultSchedule rotor_faults_;
  RotorCondition condition_;          ///< the truth condition of the rotors now
  RotorArray known_;                  ///< each rotor's effectiveness as the flight controller knows it
  std::unique_ptr<Mixer> fault_mixer_;  ///< the allocation re-solved for known_ (null: model_mixer_)
  struct Recovery {
    double in_band_since_s = std::nan("");  ///< start of the current stay within the band
    bool done = false;
    bool seen = false;  ///< a tick from the onset on was measured
  };
  std::vector<Recovery> recovery_;
  // Clock
  const long inner_hz_, position_hz_;
  const double dt_in_;          ///< inner tick (s)
  const long n_ticks_;          ///< ticks of the flight: t_end = n_ticks / inner_hz
  const long log_every_;        ///< ticks per time-series row; 0: no time series
  long k_ = 0;                  ///< current tick
  double t_ = 0.0;              ///< k / inner_hz (s)
  long next_update_ = 0;        ///< index j of the next position-rate update
  double last_update_t_ = 0.0;  ///< time of the previous controller update (s)
  // State
  StateVector x_;
  RotorArray cmd_;                 ///< rotor speed commands held over the tick (rad/s)
  Eigen::Vector3d wind_W_;         ///< wind at the start of the tick (m/s); it ramps to the next sample
  ReferenceSample ref_;
  ControllerOutput out_;           ///< the controller's held setpoint
  AttitudeThrustSetpoint mapped_;  ///< acceleration level: the shared mapping's result
  Eigen::Vector3d last_fix_ = Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Vector3d last_fix_error_ = Eigen::Vector3d::Constant(std::nan(""));
  double tilt_deg_ = 0.0;
  // Feed-forward `differentiated`: filtered derivatives of the position setpoint and of that
  DerivativeFilter<3> ff_v_, ff_a_;
  std::vector<Column> columns_;
  std::string column_problem_;  ///< two columns of one name (a controller's internals): the run fails
  std::vector<double> internals_;
  std::optional<OnlineMetrics> metrics_;
  std::optional<OnlineMetrics> est_metrics_;  ///< the same metrics with the estimate as p (est_ keys)
  ControllerInput in_;             ///< the pending update's input
  double dt_update_ = 0.0;         ///< its interval since the previous update (s)
  bool pending_ = false;           ///< next() stopped at an update not yet answered
  bool ended_ = false;             ///< the run has ended (r_.status says how)
  RunResult r_;
};

ClosedLoop::ClosedLoop(const SimulationSetup& s)
    : s_(s),
      vp_(s.vehicle),
      geometry_(makeGeometry(s.vehicle)),
      model_(s.controller.model.value_or(nominalControllerModel(controllerVehicle(s)))),
      model_vp_(modelVehicle(controllerVehicle(s), model_)),
      model_mixer_(model_vp_),
      traj_(*s.trajectory),
      ctx_(contextFor(s, model_vp_, model_, model_mixer_)),
      controller_(s.controller.make(ctx_)),
      inner_(s.inner_loop, model_mixer_),
      // Each noise model has its own stream: the block's `seed` if given, else derived from the
      // scenario seed, so the same seed gives every controller the same wind and sensor noise.
      wind_(s.wind, s.wind.seed.value_or(deriveSeed(s.seed, "wind"))),
      gps_(s.gps, s.gps.seed.value_or(deriveSeed(s.seed, "gps"))),
      estimator_(s.estimator, s.vehicle.gravity_m_s2, s.estimator.seed.value_or(deriveSeed(s.seed, "estimator"))),
      inner_hz_(wholeHz(s.rates.inner_hz, "rates.inner_hz")),
      position_hz_(wholeHz(s.rates.position_hz, "rates.position_hz")),
      dt_in_(1.0 / s.rates.inner_hz),
      n_ticks_(std::lround((s.duration_s >= 0.0 ? s.duration_s : s.trajectory->duration_s()) * s.rates.inner_hz)),
      log_every_(s.rates.log_hz > 0.0 ? std::max(1L, std::lround(s.rates.inner_hz / s.rates.log_hz)) : 0),
      ff_v_(s.controller.setpoint.cutoff_hz),
      ff_a_(s.controller.setpoint.cutoff_hz) {
  rotor_faults_ = RotorFaultSchedule(s.rotor_faults, vp_.rotorCount());
  known_ = RotorArray::Ones(vp_.rotorCount());
  condition_.effectiveness = RotorArray::Ones(vp_.rotorCount());
  condition_.command = RotorArray::Constant(vp_.rotorCount(), std::nan(""));
  condition_.stopped.assign(static_cast<std::size_t>(vp_.rotorCount()), false);
  recovery_.resize(s.faults.size());
  for (const FaultSpec& f : s.faults) r_.faults.push_back({f.name, false, std::nan("")});
  const ReferenceSample ref0 = traj_.sample(0.0);
  x_ = hoverState(vp_, ref0.p_W, ref0.yaw_rad);
  cmd_ = trimRotorSpeeds(vp_);
  wind_W_ = wind_.velocity_W(0.0, ref0.p_W.z());
  out_.thrust_N = vp_.mass_kg * vp_.gravity_m_s2;
  out_.q_sp_WB = quaternionOf(x_);
  mapped_.thrust_N = out_.thrust_N;
  mapped_.q_sp_WB = out_.q_sp_WB;

  IntegratorOptions io = s.integrator;
  if (io.initial_step_s <= 0.0) io.initial_step_s = dt_in_ / 20.0;
  if (io.max_step_s <= 0.0) io.max_step_s = dt_in_ / 2.0;  // IntegratorOptions::max_step_s
  truth_ = std::make_unique<TruthPropagator>(vp_, io, 0.0, x_);
  estimator_.initialize(truthInput());
  {
    // A controller's internal signal named as another column of the time series (`t`, `p_x`)
    // would make two columns of one name: the run is a controller error, whether logged or not.
    std::vector<Column> cols = seriesColumns(*controller_, vp_.rotorCount());
    std::set<std::string> names;
    for (const auto& c : cols) {
      if (!names.insert(c.name).second && column_problem_.empty()) {
        column_problem_ = "the controller's internal signal '" + c.name +
                          "' is named as a column of the time series (t, p_x, ...): rename it";
      }
    }
    if (log_every_ > 0) {
      columns_ = std::move(cols);
      for (const auto& c : columns_) r_.series.columns.push_back(c.name);
    }
  }
  if (s.metrics) {
    std::vector<MetricSegment> segments;
    for (const auto& seg : s.metrics->segments) segments.push_back({seg.name, seg.t_start_s, seg.t_end_s});
    est_metrics_.emplace(segments, s.metrics->path_polyline, s.metrics->sample_rate_hz);
    metrics_.emplace(std::move(segments), s.metrics->path_polyline, s.metrics->sample_rate_hz);
  }
  if (s.record_truth) {
    for (auto* v : {&r_.p_W, &r_.p_ref_W, &r_.v_W}) v->reserve(static_cast<std::size_t>(n_ticks_) + 1);
    r_.t_s.reserve(static_cast<std::size_t>(n_ticks_) + 1);
    r_.tilt_deg.reserve(static_cast<std::size_t>(n_ticks_) + 1);
  }
}

bool ClosedLoop::next() {
  if (pending_) throw std::logic_error("SteppedSimulation::next: the pending update was not answered");
  while (!ended_ && k_ <= n_ticks_) {
    t_ = static_cast<double>(k_) * dt_in_;
    ref_ = traj_.sample(t_);
    sense();
    if (endReached()) break;
    if (!rotor_faults_.empty()) applyKnownFaults();
    if (!column_problem_.empty()) {
      r_.status = RunStatus::kControllerError;
      r_.message = column_problem_;
      break;
    }
    if (controllerDue()) {
      pending_ = true;
      return true;
    }
    if (!finishTick()) break;
  }
  ended_ = true;
  return false;
}

void ClosedLoop::update() {
  if (!pending_) throw std::logic_error("SteppedSimulation::update: no pending update");
  const auto t0 = std::chrono::steady_clock::now();
  out_ = controller_->update(in_, dt_update_);
  if (const std::string* why = controller_->failure()) {
    pending_ = false;
    ended_ = true;
    r_.status = RunStatus::kControllerError;
    r_.message = *why;
    return;
  }
  acceptOutput(t0);
}

void ClosedLoop::apply(const ControllerOutput& out) {
  if (!pending_) throw std::logic_error("SteppedSimulation::apply: no pending update");
  const auto t0 = std::chrono::steady_clock::now();
  out_ = out;
  acceptOutput(t0);
}

bool ClosedLoop::finishTick() {
  innerStep();
  if (!rotor_faults_.empty()) applyRotorFaults();
  if (log_every_ > 0 && k_ % log_every_ == 0) {
    logRow();
    if (const std::string* why = controller_->failure()) {  // a failure reading the internals
      r_.status = RunStatus::kControllerError;
      r_.message = *why;
      return false;
    }
  }
  if (k_ == n_ticks_ || !integrate()) return false;
  ++k_;
  return true;
}

RunResult ClosedLoop::finish() {
  r_.integrator_stats = truth_->stats();
  if (r_.status != RunStatus::kControllerError && !controller_->failure()) {
    const std::vector<std::string> names = controller_->internalNames();
    controller_->internals(internals_);
    if (!controller_->failure() && internals_.size() == names.size()) {
      for (std::size_t i = 0; i < names.size(); ++i) r_.final_internals.emplace_back(names[i], internals_[i]);
    }
  }
  for (FaultOutcome& f : r_.faults) f.survived = r_.status == RunStatus::kCompleted;
  if (metrics_) {
    r_.metrics = metrics_->result();
    const std::vector<SegmentMetrics> est = est_metrics_->result();
    for (std::size_t i = 0; i < r_.metrics.size(); ++i) setEstimateErrors(r_.metrics[i].m, est[i].m);
  }
  return std::move(r_);
}

/// The truth as the sensors see it: state and specific force (the accelerometer's input).
EstimatorInput ClosedLoop::truthInput() const {
  EstimatorInput in;
  in.t_s = t_;
  in.p_W = x_.segment<3>(sx::kP);
  in.v_W = x_.segment<3>(sx::kV);
  in.q_WB = quaternionOf(x_).normalized();
  in.omega_B = x_.segment<3>(sx::kOmega);
  // The acceleration only: the rigid-body part of stateDerivative (the rotor lag is not needed),
  // of the truth vehicle as the faults leave it (the healthy one without faults).
  double xdot[sx::kRigidSize];
  rigidBodyDerivative(truth_->vehicle(), truth_->geometry(), x_.data(), x_.data() + sx::kRotor, wind_W_, xdot);
  const Eigen::Vector3d a_W(xdot[sx::kV], xdot[sx::kV + 1], xdot[sx::kV + 2]);
  in.specific_force_B = in.q_WB.inverse() * (a_W + Eigen::Vector3d(0, 0, vp_.gravity_m_s2));
  return in;
}

void ClosedLoop::sense() {
  gps_.recordTruth(t_, x_.segment<3>(sx::kP));
  if (k_ > 0) estimator_.predict(truthInput());
  if (auto fix = gps_.poll(t_)) {
    estimator_.correct(*fix);
    last_fix_ = fix->p_W;
    last_fix_error_ = fix->error_W;
  }
}

bool ClosedLoop::endReached() {
  // Truth for the metrics.
  const Eigen::Vector3d z_B = quaternionOf(x_).normalized() * Eigen::Vector3d::UnitZ();
  tilt_deg_ = std::acos(std::clamp(z_B.z(), -1.0, 1.0)) * kRadToDeg;
  r_.max_tilt_deg = std::max(r_.max_tilt_deg, tilt_deg_);
  r_.end_time_s = t_;
  // 1e-9 s: the start time is a tick time up to the rounding of k / inner_hz.
  if (metrics_ && t_ >= s_.metrics->start_s - 1e-9) {
    metrics_->add(t_, x_.segment<3>(sx::kP), ref_.p_W, x_.segment<3>(sx::kV), tilt_deg_);
    const EstimatedState& est = estimator_.state();
    est_metrics_->add(t_, est.p_W, ref_.p_W, est.v_W, tilt_deg_);
  }
  if (!recovery_.empty()) trackRecovery();
  if (s_.record_truth) {
    r_.t_s.push_back(t_);
    r_.p_W.push_back(x_.segment<3>(sx::kP));
    r_.p_ref_W.push_back(ref_.p_W);
    r_.v_W.push_back(x_.segment<3>(sx::kV));
    r_.tilt_deg.push_back(tilt_deg_);
  }

  const bool finite = x_.allFinite();
  const bool crashed = finite && x_[sx::kP + 2] < 0.0;
  const bool tipped = finite && !crashed && tilt_deg_ > 90.0;
  if (finite && !crashed && !tipped) return false;
  // The message is formatted only when the run ends (no stream on the per-tick path).
  std::ostringstream m;
  if (!finite) {
    m << "state is not finite";
  } else if (crashed) {
    m << "altitude below 0 at t = " << t_ << " s";
  } else {
    m << "tilt " << tilt_deg_ << " deg beyond 90 deg at t = " << t_ << " s";
  }
  r_.status = crashed ? RunStatus::kCrashed : RunStatus::kDiverged;
  r_.message = m.str();
  return true;
}

bool ClosedLoop::controllerDue() {
  double dt = dt_in_;
  if (s_.controller.rate == ControlRate::kPosition) {
    if (k_ * position_hz_ < next_update_ * inner_hz_) return false;
    // The real interval since the last update: 30 Hz on 250 Hz ticks alternates 36/32/32 ms.
    dt = next_update_ == 0 ? 1.0 / s_.rates.position_hz : t_ - last_update_t_;
    ++next_update_;
  }
  last_update_t_ = t_;
  dt_update_ = dt;
  const EstimatedState& est = estimator_.state();
  ControllerInput& in = in_;
  in.t_s = t_;
  in.p_W = est.p_W;
  in.v_W = s_.controller.setpoint.doubled_velocity ? Eigen::Vector3d(2.0 * est.v_W) : est.v_W;
  in.q_WB = est.q_WB;
  in.omega_B = est.omega_B;
  in.specific_force_B = est.specific_force_B;
  in.rotor_speeds_rad_s = x_.segment(sx::kRotor, vp_.rotorCount());
  in.rotor_health = known_;
  in.p_ref_W = ref_.p_W;
  switch (s_.controller.setpoint.feedforward) {
    case Feedforward::kReference:
      in.v_ref_W = ref_.v_W;
      in.a_ref_W = ref_.a_W;
      in.j_ref_W = ref_.j_W;
      break;
    case Feedforward::kNone:  // v_ref = a_ref = 0
      in.v_ref_W.setZero();
      in.a_ref_W.setZero();
      in.j_ref_W.setZero();
      break;
    case Feedforward::kDifferentiated:
      in.v_ref_W = ff_v_.update(ref_.p_W, dt);
      in.a_ref_W = ff_a_.update(in.v_ref_W, dt);
      in.j_ref_W.setZero();
      break;
  }
  in.yaw_ref_rad = ref_.yaw_rad;
  return true;
}

void ClosedLoop::acceptOutput(std::chrono::steady_clock::time_point t0) {
  pending_ = false;
  if (s_.controller.level == ControlLevel::kRotorSpeeds && out_.omega_cmd_rad_s.size() != vp_.rotorCount()) {
    std::ostringstream m;
    m << "controller gave " << out_.omega_cmd_rad_s.size() << " rotor speeds for a vehicle of " << vp_.rotorCount()
      << " rotors at t = " << t_ << " s";
    r_.status = RunStatus::kControllerError;
    r_.message = m.str();
    ended_ = true;
    return;
  }
  if (s_.controller.level == ControlLevel::kAcceleration) {
    mapped_ = model_.mapping == AttitudeMapping::kAuthors
                  ? authorsAccelerationToAttitude(out_.a_des_W, in_.yaw_ref_rad, ctx_, model_)
                  : accelerationToAttitude(out_.a_des_W, in_.yaw_ref_rad, ctx_, controller_->mappingLimits());
    controller_->mapped(mapped_);
  }
  r_.controller_wall_ns += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  ++r_.controller_updates;
  if (!finishTick()) ended_ = true;
}

void ClosedLoop::innerStep() {
  const EstimatedState& est = estimator_.state();
  switch (s_.controller.level) {
    case ControlLevel::kAcceleration:
      cmd_ = inner_.update(mapped_.q_sp_WB, mapped_.thrust_N, est.q_WB, est.omega_B, dt_in_).omega_cmd_rad_s;
      break;
    case ControlLevel::kAttitudeThrust:
      cmd_ = inner_.update(out_.q_sp_WB, out_.thrust_N, est.q_WB, est.omega_B, dt_in_).omega_cmd_rad_s;
      break;
    case ControlLevel::kRatesThrust:
      cmd_ = inner_.updateFromRates(out_.rate_sp_B, out_.thrust_N, est.omega_B, dt_in_).omega_cmd_rad_s;
      break;
    case ControlLevel::kThrustTorques:
      cmd_ = inner_.mix(out_.thrust_N, out_.torque_B).omega_cmd_rad_s;
      break;
    case ControlLevel::kRotorSpeeds:
      cmd_ = out_.omega_cmd_rad_s;  // its size was checked in controllerStep
      break;
  }
}

void ClosedLoop::applyKnownFaults() {
  const RotorArray known = rotor_faults_.knownAt(t_);
  if (known == known_) return;
  known_ = known;
  if (known_ == RotorArray::Ones(known_.size())) {
    fault_mixer_.reset();
    inner_.setAllocation(nullptr);
    return;
  }
  try {
    fault_mixer_ = std::make_unique<Mixer>(model_vp_, known_);
    inner_.setAllocation(fault_mixer_.get());
  } catch (const std::invalid_argument&) {
    // The rotors left cannot control thrust, roll and pitch: the allocation stays as it was
    // (the controllers are still told; docs/faults.md).
  }
}

void ClosedLoop::applyRotorFaults() {
  const RotorCondition c = rotor_faults_.conditionAt(t_, x_.segment(sx::kRotor, vp_.rotorCount()));
  // Only a change of the truth vehicle (effectiveness, a stopped motor) restarts the integrator;
  // a replaced command (stuck) is an ordinary command change at the tick.
  const bool vehicle_changed = c.effectiveness != condition_.effectiveness || c.stopped != condition_.stopped;
  condition_ = c;
  if (vehicle_changed) truth_->setVehicle(faultedVehicle(vp_, condition_));
  for (int i = 0; i < cmd_.size(); ++i) {
    if (!std::isnan(condition_.command[i])) cmd_[i] = condition_.command[i];
  }
}

void ClosedLoop::trackRecovery() {
  const double e = (x_.segment<3>(sx::kP) - ref_.p_W).norm();
  for (std::size_t k = 0; k < recovery_.size(); ++k) {
    const FaultSpec& f = s_.faults[k];
    Recovery& rec = recovery_[k];
    if (rec.done || t_ < f.start_s - 1e-9) continue;
    const bool first = !rec.seen;
    rec.seen = true;
    if (!(e <= f.recovery_band_m)) {
      rec.in_band_since_s = std::nan("");
      continue;
    }
    // Within the band at the first tick from the onset on: it never left (recovery 0), whatever
    // the onset's place between two ticks.
    if (std::isnan(rec.in_band_since_s)) rec.in_band_since_s = first ? f.start_s : t_;
    // 1e-9 s: tick times are k / inner_hz up to rounding.
    if (t_ - rec.in_band_since_s >= f.recovery_hold_s - 1e-9) {
      rec.done = true;
      r_.faults[k].recovery_s = std::max(0.0, rec.in_band_since_s - f.start_s);
    }
  }
}

std::vector<ClosedLoop::Column> ClosedLoop::seriesColumns(const Controller& c, int l_rotors) {
  std::vector<Column> cols{{"t", [](const ClosedLoop& l) { return l.t_; }}};
  // Three columns name_x, name_y, name_z reading the components of one vector.
  auto add3 = [&cols](const std::string& name, std::function<Eigen::Vector3d(const ClosedLoop&)> get) {
    const char* axes[] = {"_x", "_y", "_z"};
    for (int i = 0; i < 3; ++i) cols.push_back({name + axes[i], [get, i](const ClosedLoop& l) { return get(l)[i]; }});
  };
  add3("p", [](const ClosedLoop& l) { return Eigen::Vector3d(l.x_.segment<3>(sx::kP)); });
  add3("p_ref", [](const ClosedLoop& l) { return l.ref_.p_W; });
  add3("v", [](const ClosedLoop& l) { return Eigen::Vector3d(l.x_.segment<3>(sx::kV)); });
  add3("v_ref", [](const ClosedLoop& l) { return l.ref_.v_W; });
  const char* euler[] = {"roll_deg", "pitch_deg", "yaw_deg"};
  for (int i = 0; i < 3; ++i) {
    cols.push_back({euler[i], [i](const ClosedLoop& l) { return eulerZyxDeg(quaternionOf(l.x_).normalized())[i]; }});
  }
  add3("omega", [](const ClosedLoop& l) { return Eigen::Vector3d(l.x_.segment<3>(sx::kOmega)); });
  for (int i = 0; i < l_rotors; ++i) {
    cols.push_back({"rotor_" + std::to_string(i + 1), [i](const ClosedLoop& l) { return l.x_[sx::kRotor + i]; }});
  }
  add3("wind", [](const ClosedLoop& l) { return l.wind_W_; });
  add3("gps", [](const ClosedLoop& l) { return l.last_fix_; });
  add3("gps_err", [](const ClosedLoop& l) { return l.last_fix_error_; });
  add3("est_p", [](const ClosedLoop& l) { return l.estimator_.state().p_W; });
  add3("est_v", [](const ClosedLoop& l) { return l.estimator_.state().v_W; });
  add3("a_des", [](const ClosedLoop& l) { return l.out_.a_des_W; });
  cols.push_back({"thrust_sp", [](const ClosedLoop& l) {
                    return l.s_.controller.level == ControlLevel::kAcceleration ? l.mapped_.thrust_N : l.out_.thrust_N;
                  }});
  const std::vector<std::string> names = c.internalNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    cols.push_back({names[i], [i](const ClosedLoop& l) { return l.internals_[i]; }});
  }
  return cols;
}

void ClosedLoop::logRow() {
  controller_->internals(internals_);
  std::vector<double> row;
  row.reserve(columns_.size());
  for (const auto& c : columns_) row.push_back(c.value(*this));
  r_.series.rows.push_back(std::move(row));
}

/// Physics to the next tick with the commands held and the wind ramping from its value at t_k to
/// its sample at t_{k+1} (taken at the altitude of t_k); false when the integrator failed.
bool ClosedLoop::integrate() {
  const double t_next = static_cast<double>(k_ + 1) * dt_in_;
  const Eigen::Vector3d wind_next_W = wind_.velocity_W(t_next, x_[sx::kP + 2]);
  try {
    truth_->advance(cmd_, WindRamp{t_, t_next, wind_W_, wind_next_W});
  } catch (const IntegratorError& e) {
    r_.status = RunStatus::kSolverError;
    r_.message = e.what();
    return false;
  }
  x_ = truth_->state();
  wind_W_ = wind_next_W;
  return true;
}

SteppedSimulation::SteppedSimulation(const SimulationSetup& setup) {
  if (!setup.controller.make) throw std::invalid_argument("runSimulation: no controller in the setup");
  loop_ = std::make_unique<ClosedLoop>(setup);
}
SteppedSimulation::~SteppedSimulation() = default;
SteppedSimulation::SteppedSimulation(SteppedSimulation&&) noexcept = default;
SteppedSimulation& SteppedSimulation::operator=(SteppedSimulation&&) noexcept = default;
bool SteppedSimulation::next() { return loop_->next(); }
void SteppedSimulation::update() { loop_->update(); }
void SteppedSimulation::apply(const ControllerOutput& out) { loop_->apply(out); }
RunResult SteppedSimulation::finish() { return loop_->finish(); }
const ControllerInput& SteppedSimulation::input() const { return loop_->input(); }
double SteppedSimulation::dt() const { return loop_->dt(); }
bool SteppedSimulation::ended() const { return loop_->ended(); }
RunStatus SteppedSimulation::status() const { return loop_->partial().status; }
const std::string& SteppedSimulation::message() const { return loop_->partial().message; }
double SteppedSimulation::time() const { return loop_->time(); }
const StateVector& SteppedSimulation::truth() const { return loop_->truth(); }
const EstimatedState& SteppedSimulation::estimate() const { return loop_->estimate(); }
const ReferenceSample& SteppedSimulation::reference() const { return loop_->reference(); }
const ControllerContext& SteppedSimulation::context() const { return loop_->context(); }

RunResult runSimulation(const SimulationSetup& setup) {
  SteppedSimulation sim(setup);
  while (sim.next()) sim.update();
  return sim.finish();
}

}  // namespace y6sim
