// Estimator: tracking of a known accelerating trajectory with ideal and RTK GPS, latency
// compensation, a GPS dropout, sensor noise levels, truth mode and the YAML loader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/sensing/estimator.hpp"
#include "y6sim/sensing/gps.hpp"
#include "y6sim/scenario/loaders.hpp"

namespace y6sim {
namespace {

using ::testing::HasSubstr;

constexpr double kG = 9.80665;
constexpr double kLoopHz = 250.0;

/// A known flight: sinusoids of 3.2, 1.4 and 2.4 m/s^2 peak acceleration in x, y, z, with a
/// yawing and rocking attitude (so that R_WB matters in a_W = R_WB f_B - g z_W).
EstimatorInput truthAt(double t) {
  EstimatorInput in;
  in.t_s = t;
  in.p_W << 5.0 * std::sin(0.8 * t), 4.0 * std::cos(0.6 * t), 10.0 + 2.0 * std::sin(1.1 * t);
  in.v_W << 4.0 * std::cos(0.8 * t), -2.4 * std::sin(0.6 * t), 2.2 * std::cos(1.1 * t);
  const Eigen::Vector3d a_W(-3.2 * std::sin(0.8 * t), -1.44 * std::cos(0.6 * t), -2.42 * std::sin(1.1 * t));
  in.q_WB = Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(0.1 * std::cos(0.7 * t), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(0.2 * std::sin(0.5 * t), Eigen::Vector3d::UnitX());
  in.omega_B << 0.1, -0.2, 0.3;  // not consistent with q(t); only passed through
  in.specific_force_B = in.q_WB.conjugate() * (a_W + kG * Eigen::Vector3d::UnitZ());
  return in;
}

/// Error statistics of one closed run of GPS + estimator against truthAt.
struct RunStats {
  Eigen::Vector3d max_abs = Eigen::Vector3d::Zero();   ///< max |p_est - p| per axis after settling (m)
  Eigen::Vector3d rms = Eigen::Vector3d::Zero();       ///< rms of p_est - p per axis after settling (m)
  Eigen::Vector3d rms_minus_bias = Eigen::Vector3d::Zero();  ///< rms of p_est - p - b_gps (m)
  Eigen::Vector3d vel_rms = Eigen::Vector3d::Zero();   ///< rms of v_est - v (m/s)
  double max_fix_lag_m = 0.0;  ///< max |fix - p(arrival)|: what an uncompensated filter would see
};

RunStats run(const GpsParams& gps_params, const EstimatorParams& est_params, double duration_s, double settle_s,
             std::uint64_t seed) {
  Gps gps(gps_params, deriveSeed(seed, "gps"));
  Estimator est(est_params, kG, deriveSeed(seed, "estimator"));
  RunStats s;
  Eigen::Vector3d sq = Eigen::Vector3d::Zero(), sq_b = Eigen::Vector3d::Zero(), sq_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  long count = 0;
  const long n = std::lround(duration_s * kLoopHz);
  for (long i = 0; i <= n; ++i) {
    const double t = i / kLoopHz;
    const EstimatorInput truth = truthAt(t);
    gps.recordTruth(t, truth.p_W);
    if (i == 0) {
      est.initialize(truth);
    } else {
      est.predict(truth);
    }
    if (const auto fix = gps.poll(t)) {
      est.correct(*fix);
      bias = fix->bias_W;
      s.max_fix_lag_m = std::max(s.max_fix_lag_m, (fix->p_W - truth.p_W).norm());
    }
    const Eigen::Vector3d e = est.state().p_W - truth.p_W;
    if (t < settle_s) continue;
    s.max_abs = s.max_abs.cwiseMax(e.cwiseAbs());
    sq += e.cwiseProduct(e);
    sq_b += (e - bias).cwiseProduct(e - bias);
    const Eigen::Vector3d ev = est.state().v_W - truth.v_W;
    sq_v += ev.cwiseProduct(ev);
    ++count;
  }
  s.rms = (sq / count).cwiseSqrt();
  s.rms_minus_bias = (sq_b / count).cwiseSqrt();
  s.vel_rms = (sq_v / count).cwiseSqrt();
  return s;
}

EstimatorParams noiselessSensors(const GpsParams& gps) {
  EstimatorParams p = estimatorDefaults(gps);
  p.accel_noise_std_m_s2 = 0.0;
  p.gyro_noise_std_rad_s = 0.0;
  return p;
}

TEST(Estimator, TracksAnAcceleratingTrajectoryWithIdealGpsWithinOneCentimetre) {
  // Given ideal GPS (no noise, 0.1 s latency) and the accelerating trajectory (up to 3.2 m/s^2,
  // 4 m/s), when the filter runs for 60 s, then the position error stays below 1 cm on every
  // axis: with noiseless sensors (the trapezoid integration error is O(jerk dt^3)) and with the
  // default accelerometer noise (0.05 m/s^2 per sample). The fixes themselves lag the current
  // position by up to v d = 0.4 m, so this also shows the latency compensation.
  const GpsParams gps = gpsPreset("ideal");
  const RunStats clean = run(gps, noiselessSensors(gps), 60.0, 1.0, 1);
  const RunStats noisy = run(gps, estimatorDefaults(gps), 60.0, 1.0, 1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(clean.max_abs[i], 1e-3) << "axis " << i;
    EXPECT_LT(noisy.max_abs[i], 0.01) << "axis " << i;
  }
  EXPECT_GT(clean.max_fix_lag_m, 0.35);
  std::printf("[ figure ] ideal GPS: max |e| noiseless sensors %.2e %.2e %.2e m; default accel noise %.4f %.4f %.4f m; "
              "fix lag up to %.3f m\n",
              clean.max_abs.x(), clean.max_abs.y(), clean.max_abs.z(), noisy.max_abs.x(), noisy.max_abs.y(),
              noisy.max_abs.z(), clean.max_fix_lag_m);
}

TEST(Estimator, WithoutLatencyCompensationTheSameFixesWouldCostDecimetres) {
  // Control experiment for the test above: relabel each fix as referring to its arrival time
  // (what a filter ignoring the latency does). The filter trusts the ideal GPS (R = 1 mm), so
  // its error grows to the lag of the fixes, up to v d = 0.4-0.5 m; bound: > 3 cm.
  const GpsParams gps_params = gpsPreset("ideal");
  Gps gps(gps_params, 1);
  Estimator est(noiselessSensors(gps_params), kG, 2);
  double worst = 0.0;
  for (long i = 0; i <= 60 * 250; ++i) {
    const double t = i / kLoopHz;
    const EstimatorInput truth = truthAt(t);
    gps.recordTruth(t, truth.p_W);
    if (i == 0) est.initialize(truth); else est.predict(truth);
    if (auto fix = gps.poll(t)) {
      fix->measurement_time_s = fix->arrival_time_s;
      est.correct(*fix);
    }
    if (t > 5.0) worst = std::max(worst, (est.state().p_W - truth.p_W).norm());
  }
  EXPECT_GT(worst, 0.03);
  std::printf("[ figure ] ideal GPS without latency compensation: max |e| %.4f m\n", worst);
}

TEST(Estimator, RtkPositionErrorStdFallsInTheBandSetByTheGpsBias) {
  // Given RTK GPS (white 2/4 cm, Gauss-Markov bias 5/10 cm with tau = 60 s) and the default
  // accelerometer, over 20000 s: the filter cannot tell the slowly varying bias from position
  // (no other position reference), so the error follows the bias: its rms must lie within the
  // bias std +/- 15 % (the sample std of a 60 s Gauss-Markov process over 20000 s has a relative
  // standard error of 4 %), i.e. [0.0425, 0.0575] m horizontally and [0.085, 0.115] m vertically.
  // The part the filter controls, error minus the current GPS bias, must be below the white
  // noise of one fix (2 / 4 cm): the filter averages fixes and integrates the accelerometer.
  const GpsParams gps = gpsPreset("rtk");
  const RunStats s = run(gps, estimatorDefaults(gps), 20000.0, 10.0, 7);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(s.rms[i], 0.0425) << "axis " << i;
    EXPECT_LT(s.rms[i], 0.0575) << "axis " << i;
    EXPECT_LT(s.rms_minus_bias[i], 0.02) << "axis " << i;
  }
  EXPECT_GT(s.rms.z(), 0.085);
  EXPECT_LT(s.rms.z(), 0.115);
  EXPECT_LT(s.rms_minus_bias.z(), 0.04);
  std::printf("[ figure ] RTK: position rms %.4f %.4f %.4f m; minus GPS bias %.4f %.4f %.4f m; velocity rms %.4f %.4f "
              "%.4f m/s\n",
              s.rms.x(), s.rms.y(), s.rms.z(), s.rms_minus_bias.x(), s.rms_minus_bias.y(), s.rms_minus_bias.z(),
              s.vel_rms.x(), s.vel_rms.y(), s.vel_rms.z());
}

TEST(Estimator, KeepsPredictingThroughATwoSecondDropoutAndRecovers) {
  // Given RTK GPS with 50 dropouts of 2 s (no fixes arriving in [40 k + 30, 40 k + 32) s), the
  // filter dead-reckons on the accelerometer. Expected horizontal drift over a dropout: the
  // velocity error (rms 6 mm/s per axis in the RTK test) times 2 s, 1.75 cm rms, plus the
  // accelerometer random walk, 0.5 cm per axis: about 1.9 cm rms. Bounds: rms drift < 3 cm,
  // worst of 50 < 7 cm. Recovery: 3 s after the last dropped fix, the error minus the GPS bias
  // (the part the filter controls) is back under 2 cm rms (the no-dropout figure is 1.0 cm)
  // and 4 cm at worst.
  GpsParams gps = gpsPreset("rtk");
  const int dropouts = 50;
  for (int k = 0; k < dropouts; ++k) gps.dropouts.push_back(GpsDropout{40.0 * k + 30.0, 40.0 * k + 32.0});
  Gps g(gps, deriveSeed(3, "gps"));
  Estimator est(estimatorDefaults(gps), kG, deriveSeed(3, "estimator"));
  Eigen::Vector3d e_start = Eigen::Vector3d::Zero(), bias = Eigen::Vector3d::Zero();
  double drift_sq = 0.0, drift_max = 0.0, rec_sq = 0.0, rec_max = 0.0;
  for (long i = 0; i <= 40L * dropouts * 250; ++i) {
    const double t = i / kLoopHz;
    const EstimatorInput truth = truthAt(t);
    g.recordTruth(t, truth.p_W);
    if (i == 0) est.initialize(truth); else est.predict(truth);
    if (auto fix = g.poll(t)) {
      est.correct(*fix);
      bias = fix->bias_W;
    }
    const Eigen::Vector3d e = est.state().p_W - truth.p_W;
    const long phase = i % (40 * 250);
    if (phase == 30 * 250) e_start = e;
    if (phase == 32 * 250 - 1) {  // last tick before the first new fix
      const double d = (e - e_start).head<2>().norm();
      drift_sq += d * d;
      drift_max = std::max(drift_max, d);
    }
    if (phase == 35 * 250) {
      const double r = (e - bias).head<2>().norm();
      rec_sq += r * r;
      rec_max = std::max(rec_max, r);
    }
  }
  const double drift_rms = std::sqrt(drift_sq / dropouts), rec_rms = std::sqrt(rec_sq / dropouts);
  EXPECT_LT(drift_rms, 0.03);
  EXPECT_LT(drift_max, 0.07);
  EXPECT_LT(rec_rms, 0.02);
  EXPECT_LT(rec_max, 0.04);
  std::printf("[ figure ] 2 s dropouts (50): horizontal drift rms %.4f m, max %.4f m; 3 s after: |e - b| rms %.4f m, "
              "max %.4f m\n",
              drift_rms, drift_max, rec_rms, rec_max);

  // The covariance grows during the dropout and shrinks again after it.
  gps.dropouts.resize(1);
  Gps g2(gps, 1);
  Estimator est2(estimatorDefaults(gps), kG, 2);
  double std_30 = 0.0, std_32 = 0.0, std_34 = 0.0;
  for (long i = 0; i <= 34 * 250; ++i) {
    const double t = i / kLoopHz;
    const EstimatorInput truth = truthAt(t);
    g2.recordTruth(t, truth.p_W);
    if (i == 0) est2.initialize(truth); else est2.predict(truth);
    if (auto fix = g2.poll(t)) est2.correct(*fix);
    if (i == 30 * 250) std_30 = est2.positionStd_m().x();
    if (i == 32 * 250 - 1) std_32 = est2.positionStd_m().x();
    if (i == 34 * 250) std_34 = est2.positionStd_m().x();
  }
  EXPECT_GT(std_32, 1.5 * std_30);
  EXPECT_LT(std_34, 1.1 * std_30);
  std::printf("[ figure ] 2 s dropout: filter position 1-sigma %.4f m at 30 s, %.4f m at 32 s, %.4f m at 34 s\n", std_30,
              std_32, std_34);
}

TEST(Estimator, GyroNoiseHasTheConfiguredStdAndAttitudeIsTruthByDefault) {
  EstimatorParams p = estimatorDefaults(gpsPreset("rtk"));
  p.gyro_noise_std_rad_s = 0.01;
  Estimator est(p, kG, 4);
  est.initialize(truthAt(0.0));
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  const int n = 40000;  // std known to 0.35 %; tolerance 2 %
  double attitude_err = 0.0;
  for (int i = 1; i <= n; ++i) {
    const EstimatorInput truth = truthAt(i / kLoopHz);
    est.predict(truth);
    const Eigen::Vector3d e = est.state().omega_B - truth.omega_B;
    sq += e.cwiseProduct(e);
    attitude_err = std::max(attitude_err, est.state().q_WB.angularDistance(truth.q_WB));
  }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::sqrt(sq[i] / n) / 0.01, 1.0, 0.02);
  EXPECT_EQ(attitude_err, 0.0);
}

TEST(Estimator, AttitudeNoiseHasTheConfiguredAngle) {
  // A rotation vector with N(0, s^2) per axis has E|dtheta|^2 = 3 s^2.
  EstimatorParams p = estimatorDefaults(gpsPreset("rtk"));
  p.attitude_noise_std_rad = 0.01;
  Estimator est(p, kG, 5);
  est.initialize(truthAt(0.0));
  double sq = 0.0;
  const int n = 20000;
  for (int i = 1; i <= n; ++i) {
    const EstimatorInput truth = truthAt(i / kLoopHz);
    est.predict(truth);
    const double a = est.state().q_WB.angularDistance(truth.q_WB);
    sq += a * a;
  }
  EXPECT_NEAR(std::sqrt(sq / n / 3.0) / 0.01, 1.0, 0.03);
}

TEST(Estimator, TruthModePassesTheTrueStateThrough) {
  const GpsParams gps_params = gpsPreset("rtk");
  EstimatorParams p = estimatorDefaults(gps_params);
  p.mode = EstimatorMode::kTruth;
  Gps gps(gps_params, 1);
  Estimator est(p, kG, 1);
  for (int i = 0; i <= 500; ++i) {
    const EstimatorInput truth = truthAt(i / kLoopHz);
    gps.recordTruth(truth.t_s, truth.p_W);
    if (i == 0) est.initialize(truth); else est.predict(truth);
    if (auto fix = gps.poll(truth.t_s)) est.correct(*fix);
    ASSERT_EQ((est.state().p_W - truth.p_W).norm(), 0.0);
    ASSERT_EQ((est.state().v_W - truth.v_W).norm(), 0.0);
    ASSERT_EQ((est.state().omega_B - truth.omega_B).norm(), 0.0);
    ASSERT_EQ(est.state().q_WB.angularDistance(truth.q_WB), 0.0);
  }
}

TEST(Estimator, FixesOlderThanTheHistoryAreIgnored) {
  const GpsParams gps_params = gpsPreset("ideal");
  EstimatorParams p = estimatorDefaults(gps_params);
  Estimator est(p, kG, 1);
  est.initialize(truthAt(0.0));
  for (int i = 1; i <= 500; ++i) est.predict(truthAt(i / kLoopHz));
  const Eigen::Vector3d before = est.state().p_W;
  GpsFix old;
  old.measurement_time_s = 2.0 - 1.5;  // 1.5 s before now, history is 1 s
  old.arrival_time_s = 2.0;
  old.p_W = before + Eigen::Vector3d(5, 5, 5);
  est.correct(old);
  EXPECT_EQ(est.rejectedFixes(), 1);
  EXPECT_EQ((est.state().p_W - before).norm(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Loader

EstimatorParams loadEstimatorText(const std::string& text, const GpsParams& gps = gpsPreset("rtk")) {
  return test::loadBlockText(text, "est.yaml", "estimator", [&](ConfigMap& m) { return loadEstimator(m, gps); });
}

TEST(EstimatorConfig, DefaultsFollowTheGps) {
  const EstimatorParams rtk = loadEstimatorText("estimator: {}\n");
  EXPECT_NEAR(rtk.gps_std_h_m, std::hypot(0.02, 0.05), 1e-15);
  EXPECT_NEAR(rtk.gps_std_v_m, std::hypot(0.04, 0.10), 1e-15);
  EXPECT_EQ(rtk.mode, EstimatorMode::kKalman);
  const EstimatorParams ideal = loadEstimatorText("estimator: {}\n", gpsPreset("ideal"));
  EXPECT_DOUBLE_EQ(ideal.gps_std_h_m, 1e-3);
  const EstimatorParams t = loadEstimatorText(
      "estimator:\n  mode: truth\n  accel_noise_std_m_s2: 0.1\n  accel_bias_m_s2: [0.01, 0, 0]\n  gps_std_h_m: 0.03\n");
  EXPECT_EQ(t.mode, EstimatorMode::kTruth);
  EXPECT_DOUBLE_EQ(t.accel_noise_std_m_s2, 0.1);
  EXPECT_DOUBLE_EQ(t.accel_bias_m_s2.x(), 0.01);
  EXPECT_DOUBLE_EQ(t.gps_std_h_m, 0.03);
}

class EstimatorConfigRejects : public ::testing::TestWithParam<test::BadBlock> {};

TEST_P(EstimatorConfigRejects, WithKeyAndLine) {
  test::expectRejected([](const char* yaml) { loadEstimatorText(yaml); }, GetParam());
}

INSTANTIATE_TEST_SUITE_P(
    EstimatorConfig, EstimatorConfigRejects,
    ::testing::Values(
        test::BadBlock{"estimator:\n  mode: kalman\n  acel_noise_std_m_s2: 0.1\n", "estimator.acel_noise_std_m_s2",
                     "est.yaml:3:", "unknown key"},
        test::BadBlock{"estimator:\n  gyro_noise_std_rad_s: -0.1\n", "estimator.gyro_noise_std_rad_s", "est.yaml:2:",
                     "must not be negative"},
        test::BadBlock{"estimator:\n  mode: ekf\n", "estimator.mode", "est.yaml:2:", "must be one of kalman, truth"},
        test::BadBlock{"estimator:\n  gps_std_v_m: 0\n", "estimator.gps_std_v_m", "est.yaml:2:", "must be positive"},
        test::BadBlock{"estimator:\n  history_s: 0.15\n", "estimator.history_s", "est.yaml:2:",
                     "must cover the GPS latency"}));

}  // namespace
}  // namespace y6sim
