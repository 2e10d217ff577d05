// Wind: mean wind with an optional altitude profile, Dryden turbulence (MIL-F-8785C low altitude)
// and discrete 1-cosine gusts, as a velocity of the air in the world frame W (m/s).
//
// Directions: `direction_from_deg` is the direction the wind blows FROM, measured in the world
// x-y plane counter-clockwise from +x_W (ENU: 0 = from the east/+x, 90 = from the north/+y). The
// air then moves along -(cos d, sin d, 0): 5 m/s "from 90 deg" is the velocity (0, -5, 0). This
// is the mathematical angle of the upwind direction, not a compass bearing.
//
// Turbulence: the components u, v, w are along the mean wind (the direction toward which it
// blows; +x_W when the mean speed is 0), horizontal across it (v = z_W x u, to the left of the
// wind) and vertical (+z_W). Each is the output of a Dryden forming filter (u first order, v and
// w second order) discretised exactly at the fixed rate `turbulence_rate_hz` and driven by unit
// white noise from the wind's own Rng, with airspeed V and altitude h taken from the scenario
// (never from the vehicle), so that every controller meets the same wind for a given seed. The
// filters start in their stationary distribution. Between two noise samples the turbulence is
// interpolated linearly (continuous in t); the sample sequence depends only on the seed, not on
// how often or at which altitudes the wind is queried, provided query times do not decrease.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/model/random.hpp"

namespace y6sim {

/// Altitude dependence of the mean wind speed.
enum class WindProfile {
  kUniform,  ///< the same speed at every altitude
  kPower,    ///< U(h) = U_ref (h / h_ref)^alpha, 0 at h <= 0
  kLog,      ///< U(h) = U_ref ln(h / z0) / ln(h_ref / z0), 0 at h <= z0
};

/// One discrete 1-cosine gust: 0.5 A (1 - cos(2 pi (t - t0) / T)) for t0 <= t <= t0 + T.
struct WindGust {
  double amplitude_m_s = 0.0;       ///< peak speed A, reached at t0 + T/2 (m/s), >= 0
  double direction_from_deg = 0.0;  ///< horizontal direction the gust blows from (deg, as the mean wind)
  double climb_deg = 0.0;           ///< elevation of the gust velocity above horizontal (deg; +90 = updraft)
  double start_s = 0.0;             ///< t0 (s)
  double duration_s = 1.0;          ///< T, the full length of the 1-cosine (s), > 0
};

struct WindParams {
  // Mean wind
  double speed_m_s = 0.0;           ///< mean speed at the reference height (m/s), >= 0
  double direction_from_deg = 0.0;  ///< direction the wind blows from, CCW from +x_W (deg)
  WindProfile profile = WindProfile::kUniform;
  double reference_height_m = 10.0;  ///< height where the mean speed is speed_m_s (m); power/log only
  double power_exponent = 1.0 / 7.0;  ///< alpha of the power law (-)
  double roughness_length_m = 0.03;   ///< z0 of the log law (m); 0.03 = open flat terrain
  // Dryden turbulence
  bool turbulence = false;                  ///< Dryden turbulence on/off
  std::optional<double> w20_m_s;            ///< wind speed at 20 ft; absent: the mean profile at 6.096 m
  std::optional<Eigen::Vector3d> sigma_m_s; ///< explicit (sigma_u, sigma_v, sigma_w) (m/s); overrides w20
  std::optional<Eigen::Vector3d> length_m;  ///< explicit (L_u, L_v, L_w) (m); absent: MIL-F-8785C of h
  std::optional<double> turbulence_airspeed_m_s;  ///< V (m/s); absent: max(speed_m_s, 1)
  double turbulence_altitude_m = 10.0;  ///< h (m); the loader sets it to the trajectory altitude
  double turbulence_rate_hz = 100.0;    ///< rate of the white-noise samples (Hz)
  // Gusts
  std::vector<WindGust> gusts;
  /// Seed of the wind's Rng; absent: the scenario uses deriveSeed(scenario_seed, "wind").
  std::optional<std::uint64_t> seed;
};

/// Dryden scale lengths and intensities of the u, v, w components.
struct DrydenScales {
  Eigen::Vector3d length_m = Eigen::Vector3d::Zero();   ///< (L_u, L_v, L_w) (m)
  Eigen::Vector3d sigma_m_s = Eigen::Vector3d::Zero();  ///< (sigma_u, sigma_v, sigma_w) (m/s)
};

/// MIL-F-8785C low-altitude model: h in ft clamped to [10, 1000], L_w = h,
/// L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
/// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4. Inputs and outputs in SI units.
DrydenScales milF8785cLowAltitude(double altitude_m, double w20_m_s);

/// The scales a WindParams resolves to (explicit sigmas/lengths, else MIL-F-8785C of h and W20).
DrydenScales resolveDrydenScales(const WindParams& p);
/// V of the forming filters: turbulence_airspeed_m_s, else max(speed_m_s, 1) (m/s).
double turbulenceAirspeed(const WindParams& p);
/// Mean wind speed at an altitude under the profile (m/s).
double meanWindSpeed(const WindParams& p, double altitude_m);

/// One Dryden forming filter, discretised exactly (zero-order-hold equivalent of the continuous
/// system driven by white noise, with the exact discrete noise covariance):
///   first order   H(s) = sigma sqrt(2 L / (pi V)) / (1 + (L/V) s)
///   second order  H(s) = sigma sqrt(L / (pi V)) (1 + sqrt(3) (L/V) s) / (1 + (L/V) s)^2
/// State z (2), z_{k+1} = Phi z_k + chol(Q) n_k with n_k unit normal, output y = c z. The state is
/// scaled so that its stationary covariance is P = sigma^2 diag(1, 0) (first order) or
/// sigma^2/4 I (second order), and Q = P - Phi P Phi^T holds exactly, so the output variance is
/// sigma^2 at every step size. All of Phi, Q depend only on sigma and Theta = V dt / L.
class DrydenFilter final {
 public:
  enum class Order { kFirst, kSecond };

  DrydenFilter(Order order, double sigma_m_s, double length_m, double airspeed_m_s, double dt_s);

  /// Draws the state from the stationary distribution (2 normals).
  void reset(Rng& rng);
  /// Advances one step dt (2 normals) and returns the new output (m/s).
  double step(Rng& rng);
  double output() const { return c_.dot(z_); }

  const Eigen::Matrix2d& transition() const { return phi_; }               ///< Phi
  const Eigen::Matrix2d& noiseCovariance() const { return q_; }            ///< Q (exact)
  const Eigen::Matrix2d& stationaryCovariance() const { return p_inf_; }   ///< P
  const Eigen::RowVector2d& outputRow() const { return c_; }               ///< c
  double dt() const { return dt_; }

 private:
  Eigen::Matrix2d phi_ = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d q_ = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d q_chol_ = Eigen::Matrix2d::Zero();  ///< lower Cholesky factor of Q
  Eigen::Matrix2d p_inf_ = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d p_chol_ = Eigen::Matrix2d::Zero();
  Eigen::RowVector2d c_ = Eigen::RowVector2d::Zero();
  Eigen::Vector2d z_ = Eigen::Vector2d::Zero();
  double dt_ = 0.0;
};

/// The wind of one run. Owns its Rng; not shared between runs.
class Wind final {
 public:
  Wind(const WindParams& params, std::uint64_t seed);

  /// Air velocity in W at time t (s) and altitude (m): mean (profile at that altitude) +
  /// turbulence (scenario V and h) + gusts. Advances the turbulence to t; t must not decrease
  /// by more than the current noise interval (std::invalid_argument otherwise). No allocation.
  Eigen::Vector3d velocity_W(double t_s, double altitude_m);

  Eigen::Vector3d meanVelocity_W(double altitude_m) const;
  Eigen::Vector3d gustVelocity_W(double t_s) const;
  /// Turbulence in W at t (advances like velocity_W).
  Eigen::Vector3d turbulence_W(double t_s);
  /// Turbulence components (u, v, w) at t (advances like velocity_W).
  Eigen::Vector3d turbulenceUvw(double t_s);

  const WindParams& params() const { return params_; }
  const DrydenScales& scales() const { return scales_; }
  double airspeed_m_s() const { return airspeed_m_s_; }
  /// Unit vectors of u, v, w in W (columns).
  const Eigen::Matrix3d& uvwAxes_W() const { return uvw_axes_W_; }

 private:
  void advanceTo(double t_s);
  Eigen::Vector3d drawSample();

  WindParams params_;
  DrydenScales scales_;
  double airspeed_m_s_ = 1.0;
  Eigen::Vector3d mean_dir_W_ = Eigen::Vector3d::Zero();  ///< unit vector the mean wind blows toward
  Eigen::Matrix3d uvw_axes_W_ = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> gust_dir_W_;  ///< unit velocity direction of each gust
  Rng rng_;
  DrydenFilter filter_u_, filter_v_, filter_w_;
  double dt_s_ = 0.01;
  std::int64_t k_ = 0;                                   ///< index of the older held sample
  Eigen::Vector3d sample_k_ = Eigen::Vector3d::Zero();   ///< (u, v, w) at t_k
  Eigen::Vector3d sample_k1_ = Eigen::Vector3d::Zero();  ///< (u, v, w) at t_{k+1}
};

}  // namespace y6sim
