#include "y6sim/environment/wind.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/model/units.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace y6sim {
namespace {

constexpr double kFt = 0.3048;           // metres per foot
constexpr double kTwentyFeet_m = 6.096;  // W20 is the wind speed at 20 ft
// Query times may lag the held interval by this much (floating-point noise of t = k dt sums).
constexpr double kTimeSlack_s = 1e-9;

/// I_n(Theta) = int_0^Theta exp(-2 th) th^n dth for n = 0, 1, 2, without cancellation:
/// I_n = n!/2^(n+1) P(n+1, X) with X = 2 Theta, where the regularised incomplete gamma is summed
/// as the Poisson tail exp(-X) sum_{k>n} X^k/k! for small X (every term positive) and as
/// 1 - exp(-X) sum_{k<=n} X^k/k! for large X (the subtracted part is then small).
double incompleteExpMoment(int n, double theta) {
  const double x = 2.0 * theta;
  double factorial = 1.0;
  for (int k = 2; k <= n; ++k) factorial *= k;
  double tail = 0.0;
  if (x < 10.0) {
    double term = std::exp(-x);
    for (int k = 1; k <= n; ++k) term *= x / k;  // exp(-X) X^n / n!
    for (int k = n + 1; k < 200; ++k) {
      term *= x / k;
      tail += term;
      if (term < 1e-18 * tail) break;
    }
  } else {
    double term = std::exp(-x), head = term;
    for (int k = 1; k <= n; ++k) {
      term *= x / k;
      head += term;
    }
    tail = 1.0 - head;
  }
  return factorial / std::pow(2.0, n + 1) * tail;
}

Eigen::Matrix2d lowerCholesky2(const Eigen::Matrix2d& a) {
  Eigen::Matrix2d l = Eigen::Matrix2d::Zero();
  l(0, 0) = std::sqrt(std::max(a(0, 0), 0.0));
  if (l(0, 0) > 0.0) l(1, 0) = a(1, 0) / l(0, 0);
  l(1, 1) = std::sqrt(std::max(a(1, 1) - l(1, 0) * l(1, 0), 0.0));
  return l;
}

}  // namespace

DrydenScales milF8785cLowAltitude(double altitude_m, double w20_m_s) {
  const double h_ft = std::clamp(altitude_m / kFt, 10.0, 1000.0);
  const double base = 0.177 + 0.000823 * h_ft;
  const double l_uv_ft = h_ft / std::pow(base, 1.2);
  DrydenScales s;
  s.length_m = Eigen::Vector3d(l_uv_ft, l_uv_ft, h_ft) * kFt;
  const double sigma_w = 0.1 * w20_m_s;
  const double sigma_uv = sigma_w / std::pow(base, 0.4);
  s.sigma_m_s = Eigen::Vector3d(sigma_uv, sigma_uv, sigma_w);
  return s;
}

double meanWindSpeed(const WindParams& p, double altitude_m) {
  switch (p.profile) {
    case WindProfile::kUniform:
      return p.speed_m_s;
    case WindProfile::kPower:
      return altitude_m <= 0.0 ? 0.0 : p.speed_m_s * std::pow(altitude_m / p.reference_height_m, p.power_exponent);
    case WindProfile::kLog:
      return altitude_m <= p.roughness_length_m
                 ? 0.0
                 : p.speed_m_s * std::log(altitude_m / p.roughness_length_m) /
                       std::log(p.reference_height_m / p.roughness_length_m);
  }
  return p.speed_m_s;
}

DrydenScales resolveDrydenScales(const WindParams& p) {
  const double w20 = p.w20_m_s ? *p.w20_m_s : meanWindSpeed(p, kTwentyFeet_m);
  DrydenScales s = milF8785cLowAltitude(p.turbulence_altitude_m, w20);
  if (p.sigma_m_s) s.sigma_m_s = *p.sigma_m_s;
  if (p.length_m) s.length_m = *p.length_m;
  return s;
}

double turbulenceAirspeed(const WindParams& p) {
  return p.turbulence_airspeed_m_s ? *p.turbulence_airspeed_m_s : std::max(p.speed_m_s, 1.0);
}

// ---------------------------------------------------------------------------------------------
// DrydenFilter

DrydenFilter::DrydenFilter(Order order, double sigma_m_s, double length_m, double airspeed_m_s, double dt_s)
    : dt_(dt_s) {
  if (!(sigma_m_s >= 0.0) || !(length_m > 0.0) || !(airspeed_m_s > 0.0) || !(dt_s > 0.0)) {
    throw std::invalid_argument("DrydenFilter: need sigma >= 0, L > 0, V > 0, dt > 0, got sigma " + numberText(sigma_m_s) +
                                ", L " + numberText(length_m) + ", V " + numberText(airspeed_m_s) + ", dt " + numberText(dt_s));
  }
  const double s2 = sigma_m_s * sigma_m_s;
  // Theta = dt / T with the filter time constant T = L / V.
  const double th = dt_s * airspeed_m_s / length_m;
  const double e = std::exp(-th);
  if (order == Order::kFirst) {
    // du/dt = -u/T + noise: Phi = exp(-Theta), stationary variance sigma^2.
    phi_(0, 0) = e;
    p_inf_(0, 0) = s2;
    q_(0, 0) = -s2 * std::expm1(-2.0 * th);  // sigma^2 (1 - exp(-2 Theta))
    c_ << 1.0, 0.0;
  } else {
    // Companion form of 1/(s + a)^2 (a = 1/T), x1' = x2, x2' = -a^2 x1 - 2a x2 + xi, output
    // a^2 x1 + sqrt(3) a x2; scaled z = (a^2 x1, a x2). Then exp(A dt) = e^{-Theta} (I + N dt)
    // with N nilpotent, the stationary covariance is sigma^2/4 I, and the exact noise
    // covariance int_0^dt e^{As} B q B^T e^{A^T s} ds (q = sigma^2 T) reduces to the moments
    // I_n = int_0^Theta e^{-2th} th^n dth.
    phi_ << e * (1.0 + th), e * th, -e * th, e * (1.0 - th);
    p_inf_ = 0.25 * s2 * Eigen::Matrix2d::Identity();
    const double i0 = incompleteExpMoment(0, th);
    const double i1 = incompleteExpMoment(1, th);
    const double i2 = incompleteExpMoment(2, th);
    q_ << s2 * i2, s2 * (i1 - i2), s2 * (i1 - i2), s2 * (i0 - 2.0 * i1 + i2);
    c_ << 1.0, std::sqrt(3.0);
  }
  q_chol_ = lowerCholesky2(q_);
  p_chol_ = lowerCholesky2(p_inf_);
}

void DrydenFilter::reset(Rng& rng) {
  const double n0 = rng.normal();
  const double n1 = rng.normal();
  z_ = p_chol_ * Eigen::Vector2d(n0, n1);
}

double DrydenFilter::step(Rng& rng) {
  const double n0 = rng.normal();
  const double n1 = rng.normal();
  z_ = phi_ * z_ + q_chol_ * Eigen::Vector2d(n0, n1);
  return output();
}

// ---------------------------------------------------------------------------------------------
// Wind

namespace {
DrydenFilter makeFilter(DrydenFilter::Order order, const DrydenScales& s, int axis, double v, double rate_hz) {
  return DrydenFilter(order, s.sigma_m_s[axis], s.length_m[axis], v, 1.0 / rate_hz);
}
}  // namespace

Wind::Wind(const WindParams& params, std::uint64_t seed)
    : params_(params),
      scales_(resolveDrydenScales(params)),
      airspeed_m_s_(turbulenceAirspeed(params)),
      rng_(seed),
      filter_u_(makeFilter(DrydenFilter::Order::kFirst, scales_, 0, airspeed_m_s_, params.turbulence_rate_hz)),
      filter_v_(makeFilter(DrydenFilter::Order::kSecond, scales_, 1, airspeed_m_s_, params.turbulence_rate_hz)),
      filter_w_(makeFilter(DrydenFilter::Order::kSecond, scales_, 2, airspeed_m_s_, params.turbulence_rate_hz)),
      dt_s_(1.0 / params.turbulence_rate_hz) {
  const double d = params_.direction_from_deg * kDegToRad;
  mean_dir_W_ = Eigen::Vector3d(-std::cos(d), -std::sin(d), 0.0);
  const Eigen::Vector3d u = params_.speed_m_s > 0.0 ? mean_dir_W_ : Eigen::Vector3d::UnitX();
  uvw_axes_W_.col(0) = u;
  uvw_axes_W_.col(1) = Eigen::Vector3d::UnitZ().cross(u);
  uvw_axes_W_.col(2) = Eigen::Vector3d::UnitZ();

  gust_dir_W_.reserve(params_.gusts.size());
  for (const WindGust& g : params_.gusts) {
    const double gd = g.direction_from_deg * kDegToRad, gc = g.climb_deg * kDegToRad;
    gust_dir_W_.emplace_back(-std::cos(gc) * std::cos(gd), -std::cos(gc) * std::sin(gd), std::sin(gc));
  }

  if (params_.turbulence) {
    filter_u_.reset(rng_);
    filter_v_.reset(rng_);
    filter_w_.reset(rng_);
    sample_k_ = Eigen::Vector3d(filter_u_.output(), filter_v_.output(), filter_w_.output());
    sample_k1_ = drawSample();
  }
}

Eigen::Vector3d Wind::drawSample() {
  const double u = filter_u_.step(rng_);
  const double v = filter_v_.step(rng_);
  const double w = filter_w_.step(rng_);
  return Eigen::Vector3d(u, v, w);
}

void Wind::advanceTo(double t_s) {
  const double rate = params_.turbulence_rate_hz;
  const double t_k = static_cast<double>(k_) / rate;
  if (t_s < t_k - kTimeSlack_s) {
    throw std::invalid_argument("Wind: query at t = " + numberText(t_s) + " s precedes the held turbulence sample at t = " +
                                numberText(t_k) + " s (query times must not decrease)");
  }
  // t_{k+1} = (k+1)/rate is computed by one division so that it equals a loop time j/f_loop
  // whenever the two are the same real number.
  while (t_s >= static_cast<double>(k_ + 1) / rate) {
    ++k_;
    sample_k_ = sample_k1_;
    sample_k1_ = drawSample();
  }
}

Eigen::Vector3d Wind::turbulenceUvw(double t_s) {
  if (!params_.turbulence) return Eigen::Vector3d::Zero();
  advanceTo(t_s);
  const double t_k = static_cast<double>(k_) / params_.turbulence_rate_hz;
  const double alpha = std::clamp((t_s - t_k) / dt_s_, 0.0, 1.0);
  return (1.0 - alpha) * sample_k_ + alpha * sample_k1_;
}

Eigen::Vector3d Wind::turbulence_W(double t_s) { return uvw_axes_W_ * turbulenceUvw(t_s); }

Eigen::Vector3d Wind::meanVelocity_W(double altitude_m) const {
  return meanWindSpeed(params_, altitude_m) * mean_dir_W_;
}

Eigen::Vector3d Wind::gustVelocity_W(double t_s) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < params_.gusts.size(); ++i) {
    const WindGust& g = params_.gusts[i];
    const double x = (t_s - g.start_s) / g.duration_s;
    if (x < 0.0 || x > 1.0) continue;
    v += 0.5 * g.amplitude_m_s * (1.0 - std::cos(2.0 * M_PI * x)) * gust_dir_W_[i];
  }
  return v;
}

Eigen::Vector3d Wind::velocity_W(double t_s, double altitude_m) {
  return meanVelocity_W(altitude_m) + turbulence_W(t_s) + gustVelocity_W(t_s);
}

}  // namespace y6sim
