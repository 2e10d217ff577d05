// State estimator read by the controllers: a per-axis position/velocity Kalman filter driven by
// the accelerometer and corrected by latency-compensated GPS fixes; attitude and body rates are
// truth plus white noise.
//
// Sensors (drawn from the estimator's own Rng at every `predict`): the accelerometer measures
// f_B + b_a + n_a (f_B the true specific force, b_a a constant bias, n_a ~ N(0, sigma_a^2) per
// sample), the gyro omega_B + n_g, and the attitude output is q_WB * exp(dtheta / 2) with a
// body-frame rotation vector dtheta ~ N(0, sigma_att^2 I) per sample (0 by default: attitude is
// then the truth, as a well-tuned attitude filter is far better than the position loop needs).
//
// Filter, for each world axis independently (state [p, v], docs/environment.md section 3): between two
// ticks t_{i-1}, t_i the world acceleration a_W = R_WB f_B,meas - g z_W is integrated with the
// trapezoid of its two samples (exact kinematics for that constant), and the covariance grows
// with a continuous white-acceleration noise of density q = sigma_a^2 dt_i + q_extra
// (Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]]; q_extra = process_accel_density^2 is the filter's
// allowance for unmodelled acceleration). A GPS fix is a measurement of p at its measurement
// time t_m = t_k - d with variance R (horizontal / vertical). Latency compensation is exact: each
// tick stores the filter state and covariance before it and its input; a fix rolls back to the
// tick interval containing t_m, propagates to t_m, updates, and re-propagates every stored tick
// up to now with the stored inputs, overwriting the stored states. Fixes older than the stored
// history (`history_s`) or the filter's start are ignored (counted in rejectedFixes()).
// In `truth` mode the output is the true state (no noise at all), for ablations.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "y6sim/sensing/gps.hpp"
#include "y6sim/model/random.hpp"
#include "y6sim/model/ring_buffer.hpp"

namespace y6sim {

enum class EstimatorMode { kKalman, kTruth };

/// An IMU fault over start_s <= t < end_s (docs/faults.md): a step in the accelerometer bias
/// (body frame) and in the gyro bias, and scales of the two white noises (the same draws). The
/// gyro reaches the inner loop's body rates; the attitude output is modelled directly (truth
/// plus its own noise), so a gyro bias does not drift it. No effect in `truth` mode.
struct ImuFault {
  double start_s = 0.0;                                          ///< (s)
  double end_s = 0.0;                                            ///< (s); infinity: to the end
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();     ///< added to the accelerometer bias (m/s^2)
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();     ///< added to the gyro (rad/s)
  double accel_noise_scale = 1.0;                                ///< sigma_a scale (-)
  double gyro_noise_scale = 1.0;                                 ///< gyro noise scale (-)
};

struct EstimatorParams {
  EstimatorMode mode = EstimatorMode::kKalman;
  // Sensors
  double accel_noise_std_m_s2 = 0.05;  ///< sigma_a: std of each accelerometer sample, per axis (m/s^2)
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();  ///< constant accelerometer bias in B (m/s^2)
  double gyro_noise_std_rad_s = 0.003;  ///< std of each gyro sample, per axis (rad/s)
  double attitude_noise_std_rad = 0.0;  ///< std of the attitude error rotation per axis (rad)
  // Filter tuning
  double process_accel_density_m_s2_rthz = 0.005;  ///< sqrt(q_extra): unmodelled acceleration (m/s^2/sqrt(Hz))
  double gps_std_h_m = 0.0539;  ///< measurement std assumed per horizontal axis (m), > 0
  double gps_std_v_m = 0.1077;  ///< measurement std assumed vertically (m), > 0
  double initial_position_std_m = 0.1;    ///< initial 1-sigma of each position axis (m)
  double initial_velocity_std_m_s = 0.1;  ///< initial 1-sigma of each velocity axis (m/s)
  double history_s = 1.0;  ///< length of the stored tick history for latency compensation (s)
  std::vector<ImuFault> faults;  ///< the scenario's `faults:` of the IMU
  /// Seed of the sensor-noise Rng; absent: the scenario uses deriveSeed(scenario_seed, "estimator").
  std::optional<std::uint64_t> seed;
};

/// Defaults matched to a GPS: R = white + bias variance of the GPS, sqrt(sh^2 + sigma_b,h^2)
/// (horizontal) and sqrt(sv^2 + sigma_b,v^2) (vertical), floored at 1 mm so that an ideal GPS
/// still gives a well-posed update.
EstimatorParams estimatorDefaults(const GpsParams& gps);

/// Truth at one inner-loop tick, from the simulation loop.
struct EstimatorInput {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();   ///< (m/s)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  ///< (rad/s)
  /// True specific force f_B = R_WB^T (dv_W/dt + g z_W) (m/s^2): what an ideal accelerometer reads.
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();
};

/// What the controllers read.
struct EstimatedState {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();      ///< (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();      ///< (m/s)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  ///< (rad/s)
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();  ///< the accelerometer's last sample in B (m/s^2; truth mode: the true one)
};

class Estimator final {
 public:
  Estimator(const EstimatorParams& params, double gravity_m_s2, std::uint64_t seed);

  /// Starts the filter at the true position and velocity (the flight starts in hover at a known
  /// point), with the initial covariance of the parameters.
  void initialize(const EstimatorInput& truth);
  /// One inner-loop tick at truth.t_s (> the previous tick): samples the sensors and propagates.
  void predict(const EstimatorInput& truth);
  /// Applies a GPS fix whose arrival time is not after the current tick.
  void correct(const GpsFix& fix);

  const EstimatedState& state() const { return out_; }
  /// 1-sigma of the position and velocity estimates per axis from the covariance.
  Eigen::Vector3d positionStd_m() const;
  Eigen::Vector3d velocityStd_m_s() const;
  /// The last accelerometer-derived world acceleration a_W (m/s^2).
  const Eigen::Vector3d& accel_W() const { return a_last_W_; }
  int rejectedFixes() const { return rejected_fixes_; }
  const EstimatorParams& params() const { return params_; }

 private:
  /// One axis: state [p, v] and the symmetric covariance.
  struct Axis {
    double p = 0.0, v = 0.0;
    double ppp = 0.0, ppv = 0.0, pvv = 0.0;
  };
  using Filter = std::array<Axis, 3>;
  /// One stored tick: the filter before it, its start time, length and input.
  struct Tick {
    double t0_s = 0.0;
    double dt_s = 0.0;
    Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
    Filter before;
  };
  void propagate(Filter& f, const Eigen::Vector3d& a_W, double tau_s, double q) const;
  void update(Filter& f, const Eigen::Vector3d& z_W) const;
  double processDensity(double dt_s) const;
  void publishKalman();

  EstimatorParams params_;
  double gravity_m_s2_;
  Rng rng_;
  bool initialized_ = false;
  double t_s_ = 0.0;
  Filter filter_;
  Eigen::Vector3d a_last_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d r_ = Eigen::Vector3d::Zero();  ///< measurement variance per axis (m^2)
  RingBuffer<Tick> history_;
  EstimatedState out_;
  int rejected_fixes_ = 0;
};

}  // namespace y6sim
