// GPS receiver: position fixes with latency, white noise and a Gauss-Markov bias.
//
// Fix epochs are t_k = k / rate_hz (k = 0, 1, ...). The fix of epoch k arrives at t_k and refers
// to the earlier time t_k - d (d = latency_s):
//   z_k = p_W(t_k - d) + b_k + w_k,   w_k ~ N(0, diag(sh^2, sh^2, sv^2)),
//   b_{k+1} = phi b_k + sigma_b sqrt(1 - phi^2) n_k,  phi = exp(-(1/rate) / tau),  b_0 ~ N(0, sigma_b^2),
// per axis (x, y horizontal with sh and sigma_b,h; z vertical with sv and sigma_b,v). The true
// past position comes from a short history of truth samples (time, p_W) that the simulation loop
// records at its inner-loop rate, interpolated linearly; before the first sample the vehicle is
// taken to have been at its first recorded position (the flight starts in hover).
// Dropout windows [start, end) suppress the fixes whose arrival time t_k falls inside; the
// bias and noise still advance at every epoch, so a dropout does not change the other fixes
// (common random numbers across configurations). Each Gps owns its Rng.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/model/random.hpp"
#include "y6sim/model/ring_buffer.hpp"

namespace y6sim {

/// A window without fixes: arrivals with start_s <= t_k < end_s are dropped.
struct GpsDropout {
  double start_s = 0.0;  ///< (s)
  double end_s = 0.0;    ///< (s), > start_s
};

/// A GPS fault over the arrivals start_s <= t_k < end_s (docs/faults.md):
///   off      no fixes (as a dropout);
///   stuck    every fix repeats the position of the last fix delivered before the window (the
///            first fix of the window when none was);
///   delayed  the position refers to t_k - d - extra_latency_s while the fix still says t_k - d
///            (the estimator compensates the nominal latency only);
///   noise    the white noise scaled by noise_scale (the same draws);
///   jump     a constant offset_m added to the position.
/// The bias and noise draws are the same with and without faults (common random numbers).
enum class GpsFaultMode { kOff, kStuck, kDelayed, kNoise, kJump };
const char* toString(GpsFaultMode mode);  ///< "off", "stuck", "delayed", "noise", "jump"

struct GpsFault {
  GpsFaultMode mode = GpsFaultMode::kOff;
  double start_s = 0.0;                                    ///< (s)
  double end_s = 0.0;                                      ///< (s); infinity: to the end
  double extra_latency_s = 0.0;                            ///< delayed (s), >= 0
  double noise_scale = 1.0;                                ///< noise (-), >= 0
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();      ///< jump (m)
};

/// Defaults are the `rtk` preset.
struct GpsParams {
  // Timing
  double rate_hz = 10.0;    ///< fix rate (Hz)
  double latency_s = 0.1;   ///< d: a fix arriving at t_k refers to t_k - d (s), >= 0
  // White noise
  double noise_std_h_m = 0.02;  ///< sh, per horizontal axis (m)
  double noise_std_v_m = 0.04;  ///< sv, vertical (m)
  // Gauss-Markov bias
  double bias_std_h_m = 0.05;   ///< stationary sigma_b per horizontal axis (m)
  double bias_std_v_m = 0.10;   ///< stationary sigma_b vertical (m)
  double bias_tau_s = 60.0;     ///< correlation time tau (s), > 0
  // Outages
  std::vector<GpsDropout> dropouts;
  std::vector<GpsFault> faults;  ///< the scenario's `faults:` of the GPS
  /// Seed of the GPS Rng; absent: the scenario uses deriveSeed(scenario_seed, "gps").
  std::optional<std::uint64_t> seed;
};

/// Named presets: "rtk" (the defaults above) and "ideal" (zero noise and zero bias; rate and
/// latency as rtk: 10 Hz, 0.1 s). Throws std::invalid_argument for another name.
GpsParams gpsPreset(const std::string& name);

/// One fix, with its truth error for logging.
struct GpsFix {
  double measurement_time_s = 0.0;  ///< t_k - d: the time the position refers to (s)
  double arrival_time_s = 0.0;      ///< t_k: when the fix reaches the estimator (s)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();      ///< measured position (m)
  Eigen::Vector3d error_W = Eigen::Vector3d::Zero();  ///< p_W - true p_W(t_k - d) = b_k + w_k (m)
  Eigen::Vector3d bias_W = Eigen::Vector3d::Zero();   ///< b_k (m)
};

class Gps final {
 public:
  Gps(const GpsParams& params, std::uint64_t seed);

  /// Records the true position at time t (s). Times must increase (a repeated time replaces the
  /// last sample). Record before polling at the same time.
  void recordTruth(double t_s, const Eigen::Vector3d& p_W);
  /// The fix of the newest epoch t_k <= t not returned yet (older unreturned epochs are skipped,
  /// their noise still drawn), or nothing. A tolerance of 1e-9 s absorbs time-sum rounding.
  std::optional<GpsFix> poll(double t_s);

  /// Linearly interpolated true position at t from the recorded history (m).
  Eigen::Vector3d truthAt(double t_s) const;
  const GpsParams& params() const { return params_; }

 private:
  struct TruthSample {
    double t_s = 0.0;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  };
  double epochTime(std::int64_t k) const { return static_cast<double>(k) / params_.rate_hz; }
  bool droppedAt(double t_s) const;
  /// The longest latency a fix may have: d plus the largest extra latency of a fault (s).
  double longestLatency() const;

  GpsParams params_;
  Rng rng_;
  double phi_ = 0.0;                                 ///< bias transition per epoch
  Eigen::Vector3d bias_std_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d noise_std_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();   ///< b of the last produced epoch
  std::int64_t next_k_ = 0;
  std::optional<Eigen::Vector3d> last_p_W_;           ///< the position of the last fix delivered
  std::vector<std::optional<Eigen::Vector3d>> held_;  ///< per fault: what a stuck fault repeats
  RingBuffer<TruthSample> history_;
};

}  // namespace y6sim
