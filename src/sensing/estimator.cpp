#include "y6sim/sensing/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "y6sim/model/number_format.hpp"

namespace y6sim {
namespace {

constexpr double kTimeSlack_s = 1e-9;
constexpr double kMinGpsStd_m = 1e-3;  // floor of the assumed GPS std (an ideal GPS has 0)

}  // namespace

EstimatorParams estimatorDefaults(const GpsParams& gps) {
  EstimatorParams p;
  p.gps_std_h_m = std::max(std::hypot(gps.noise_std_h_m, gps.bias_std_h_m), kMinGpsStd_m);
  p.gps_std_v_m = std::max(std::hypot(gps.noise_std_v_m, gps.bias_std_v_m), kMinGpsStd_m);
  return p;
}

Estimator::Estimator(const EstimatorParams& params, double gravity_m_s2, std::uint64_t seed)
    : params_(params), gravity_m_s2_(gravity_m_s2), rng_(seed), history_(512) {
  if (!(params_.gps_std_h_m > 0.0) || !(params_.gps_std_v_m > 0.0) || !(params_.history_s > 0.0) ||
      !(params_.initial_position_std_m > 0.0) || !(params_.initial_velocity_std_m_s > 0.0)) {
    throw std::invalid_argument("Estimator: GPS stds, initial stds and history_s must be positive");
  }
  r_ = Eigen::Vector3d(params_.gps_std_h_m, params_.gps_std_h_m, params_.gps_std_v_m).array().square();
}

double Estimator::processDensity(double dt_s) const {
  // White accelerometer noise of per-sample variance sigma_a^2, trapezoid-averaged over ticks of
  // length dt, adds velocity variance sigma_a^2 dt^2 per tick: a density of sigma_a^2 dt.
  const double extra = params_.process_accel_density_m_s2_rthz;
  return params_.accel_noise_std_m_s2 * params_.accel_noise_std_m_s2 * dt_s + extra * extra;
}

void Estimator::propagate(Filter& f, const Eigen::Vector3d& a_W, double tau_s, double q) const {
  const double t2 = tau_s * tau_s;
  for (int i = 0; i < 3; ++i) {
    Axis& x = f[i];
    x.p += x.v * tau_s + 0.5 * a_W[i] * t2;
    x.v += a_W[i] * tau_s;
    // P <- F P F^T + q [[tau^3/3, tau^2/2], [tau^2/2, tau]], F = [[1, tau], [0, 1]].
    x.ppp += 2.0 * tau_s * x.ppv + t2 * x.pvv + q * t2 * tau_s / 3.0;
    x.ppv += tau_s * x.pvv + 0.5 * q * t2;
    x.pvv += q * tau_s;
  }
}

void Estimator::update(Filter& f, const Eigen::Vector3d& z_W) const {
  for (int i = 0; i < 3; ++i) {
    Axis& x = f[i];
    const double s = x.ppp + r_[i];
    const double kp = x.ppp / s, kv = x.ppv / s;
    const double innovation = z_W[i] - x.p;
    x.p += kp * innovation;
    x.v += kv * innovation;
    const double ppp = x.ppp, ppv = x.ppv;
    x.ppp = ppp - kp * ppp;
    x.ppv = ppv - kp * ppv;
    x.pvv -= kv * ppv;
  }
}

void Estimator::publishKalman() {
  for (int i = 0; i < 3; ++i) {
    out_.p_W[i] = filter_[i].p;
    out_.v_W[i] = filter_[i].v;
  }
}

namespace {
/// Sensor samples of one tick; always 9 normals, in a fixed order, whatever the settings.
struct SensorSample {
  Eigen::Vector3d f_B, omega_B, dtheta_B;
};
SensorSample sampleSensors(Rng& rng, const EstimatorParams& p, const EstimatorInput& truth) {
  SensorSample s;
  const ImuFault* any = nullptr;
  for (const ImuFault& f : p.faults) {
    if (truth.t_s >= f.start_s && truth.t_s < f.end_s) any = &f;
  }
  if (!any) {
    for (int i = 0; i < 3; ++i) s.f_B[i] = truth.specific_force_B[i] + p.accel_bias_m_s2[i] + p.accel_noise_std_m_s2 * rng.normal();
    for (int i = 0; i < 3; ++i) s.omega_B[i] = truth.omega_B[i] + p.gyro_noise_std_rad_s * rng.normal();
  } else {
    Eigen::Vector3d accel_bias = p.accel_bias_m_s2, gyro_bias = Eigen::Vector3d::Zero();
    double accel_std = p.accel_noise_std_m_s2, gyro_std = p.gyro_noise_std_rad_s;
    for (const ImuFault& f : p.faults) {
      if (!(truth.t_s >= f.start_s && truth.t_s < f.end_s)) continue;
      accel_bias += f.accel_bias_m_s2;
      gyro_bias += f.gyro_bias_rad_s;
      accel_std *= f.accel_noise_scale;
      gyro_std *= f.gyro_noise_scale;
    }
    for (int i = 0; i < 3; ++i) s.f_B[i] = truth.specific_force_B[i] + accel_bias[i] + accel_std * rng.normal();
    for (int i = 0; i < 3; ++i) s.omega_B[i] = truth.omega_B[i] + gyro_bias[i] + gyro_std * rng.normal();
  }
  for (int i = 0; i < 3; ++i) s.dtheta_B[i] = p.attitude_noise_std_rad * rng.normal();
  return s;
}
Eigen::Quaterniond perturb(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& dtheta_B) {
  const double angle = dtheta_B.norm();
  if (angle == 0.0) return q_WB;
  return (q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta_B / angle))).normalized();
}
}  // namespace

void Estimator::initialize(const EstimatorInput& truth) {
  const SensorSample s = sampleSensors(rng_, params_, truth);
  const double p0 = params_.initial_position_std_m, v0 = params_.initial_velocity_std_m_s;
  for (int i = 0; i < 3; ++i) {
    filter_[i] = Axis{truth.p_W[i], truth.v_W[i], p0 * p0, 0.0, v0 * v0};
  }
  a_last_W_ = truth.q_WB.normalized() * s.f_B - gravity_m_s2_ * Eigen::Vector3d::UnitZ();
  t_s_ = truth.t_s;
  history_.clear();
  rejected_fixes_ = 0;
  initialized_ = true;
  out_.t_s = truth.t_s;
  out_.specific_force_B = params_.mode == EstimatorMode::kTruth ? truth.specific_force_B : s.f_B;
  if (params_.mode == EstimatorMode::kTruth) {
    out_.p_W = truth.p_W;
    out_.v_W = truth.v_W;
    out_.q_WB = truth.q_WB;
    out_.omega_B = truth.omega_B;
    return;
  }
  publishKalman();
  out_.q_WB = perturb(truth.q_WB, s.dtheta_B);
  out_.omega_B = s.omega_B;
}

void Estimator::predict(const EstimatorInput& truth) {
  if (!initialized_) throw std::logic_error("Estimator::predict before initialize");
  const double dt = truth.t_s - t_s_;
  if (!(dt > 0.0)) {
    throw std::invalid_argument("Estimator::predict: time " + numberText(truth.t_s) + " s is not after the last tick " +
                                numberText(t_s_) + " s");
  }
  const SensorSample s = sampleSensors(rng_, params_, truth);
  const Eigen::Vector3d a_W = truth.q_WB.normalized() * s.f_B - gravity_m_s2_ * Eigen::Vector3d::UnitZ();
  out_.t_s = truth.t_s;
  out_.specific_force_B = params_.mode == EstimatorMode::kTruth ? truth.specific_force_B : s.f_B;
  if (params_.mode == EstimatorMode::kTruth) {
    t_s_ = truth.t_s;
    a_last_W_ = a_W;
    out_.p_W = truth.p_W;
    out_.v_W = truth.v_W;
    out_.q_WB = truth.q_WB;
    out_.omega_B = truth.omega_B;
    return;
  }
  Tick tick;
  tick.t0_s = t_s_;
  tick.dt_s = dt;
  tick.a_W = 0.5 * (a_last_W_ + a_W);  // trapezoid of the two samples bounding the interval
  tick.before = filter_;
  history_.push_back(tick);
  propagate(filter_, tick.a_W, dt, processDensity(dt));
  t_s_ = truth.t_s;
  a_last_W_ = a_W;
  while (history_.size() > 1 && history_[1].t0_s < t_s_ - params_.history_s) history_.pop_front();

  publishKalman();
  out_.q_WB = perturb(truth.q_WB, s.dtheta_B);
  out_.omega_B = s.omega_B;
}

void Estimator::correct(const GpsFix& fix) {
  if (!initialized_) throw std::logic_error("Estimator::correct before initialize");
  if (params_.mode == EstimatorMode::kTruth) return;
  const double t_m = fix.measurement_time_s;
  if (t_m >= t_s_ - kTimeSlack_s) {  // no latency left to compensate
    update(filter_, fix.p_W);
    publishKalman();
    return;
  }
  if (history_.empty() || t_m < history_.front().t0_s - kTimeSlack_s) {
    ++rejected_fixes_;
    return;
  }
  // Last stored tick starting at or before t_m.
  std::size_t lo = 0, hi = history_.size();
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (history_[mid].t0_s <= t_m + kTimeSlack_s ? lo : hi) = mid;
  }
  Tick& tick = history_[lo];
  Filter f = tick.before;
  const double q = processDensity(tick.dt_s);
  const double tau = std::clamp(t_m - tick.t0_s, 0.0, tick.dt_s);
  if (tau <= kTimeSlack_s) {
    // The fix falls on the tick boundary (the usual case): store the corrected state.
    update(f, fix.p_W);
    tick.before = f;
    propagate(f, tick.a_W, tick.dt_s, q);
  } else {
    // Inside the tick: split it at t_m. (The stored state before the tick stays uncorrected, so
    // a second fix inside the same tick would miss this one: fixes must be a tick apart.)
    propagate(f, tick.a_W, tau, q);
    update(f, fix.p_W);
    propagate(f, tick.a_W, tick.dt_s - tau, q);
  }
  for (std::size_t i = lo + 1; i < history_.size(); ++i) {
    Tick& later = history_[i];
    later.before = f;
    propagate(f, later.a_W, later.dt_s, processDensity(later.dt_s));
  }
  filter_ = f;
  publishKalman();
}

Eigen::Vector3d Estimator::positionStd_m() const {
  return Eigen::Vector3d(std::sqrt(filter_[0].ppp), std::sqrt(filter_[1].ppp), std::sqrt(filter_[2].ppp));
}

Eigen::Vector3d Estimator::velocityStd_m_s() const {
  return Eigen::Vector3d(std::sqrt(filter_[0].pvv), std::sqrt(filter_[1].pvv), std::sqrt(filter_[2].pvv));
}

}  // namespace y6sim
