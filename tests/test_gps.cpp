// GPS: fix timing, latency against a moving truth, noise/bias statistics, dropouts, loader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/sensing/gps.hpp"
#include "y6sim/scenario/loaders.hpp"

namespace y6sim {
namespace {

using ::testing::HasSubstr;

Eigen::Vector3d movingTruth(double t) { return Eigen::Vector3d(3.0 * t, std::sin(t), 10.0 + 0.5 * t * t); }

/// Runs a GPS against movingTruth at a 250 Hz loop for `duration_s`, collecting fixes.
std::vector<GpsFix> runLoop(const GpsParams& p, std::uint64_t seed, double duration_s) {
  Gps gps(p, seed);
  std::vector<GpsFix> fixes;
  const int n = static_cast<int>(std::lround(duration_s * 250.0));
  for (int i = 0; i <= n; ++i) {
    const double t = i / 250.0;
    gps.recordTruth(t, movingTruth(t));
    if (auto fix = gps.poll(t)) fixes.push_back(*fix);
  }
  return fixes;
}

TEST(Gps, FixesArriveAtTheRateAndReferToOneLatencyEarlier) {
  const std::vector<GpsFix> fixes = runLoop(gpsPreset("rtk"), 1, 10.0);
  ASSERT_EQ(fixes.size(), 101u);  // t = 0, 0.1, ..., 10 s
  for (std::size_t k = 0; k < fixes.size(); ++k) {
    EXPECT_NEAR(fixes[k].arrival_time_s, k / 10.0, 1e-12);
    EXPECT_NEAR(fixes[k].measurement_time_s, k / 10.0 - 0.1, 1e-12);
  }
}

TEST(Gps, IdealFixIsThePositionOneLatencyAgoOfAMovingVehicle) {
  // Given the ideal preset and a vehicle moving at 3 m/s along x (accelerating in z), a fix
  // arriving at t_k equals p(t_k - 0.1 s) up to the linear interpolation of 4 ms truth samples
  // (error <= dt^2/8 |p''| = 2e-6 m), and is 0.3 m behind the current x position.
  for (double latency : {0.1, 0.25}) {
    GpsParams p = gpsPreset("ideal");
    p.latency_s = latency;
    const std::vector<GpsFix> fixes = runLoop(p, 1, 10.0);
    ASSERT_GT(fixes.size(), 90u);
    for (const GpsFix& f : fixes) {
      if (f.measurement_time_s < 0.0) continue;  // before the first truth sample: held at p(0)
      EXPECT_LT((f.p_W - movingTruth(f.arrival_time_s - latency)).norm(), 3e-6) << "t " << f.arrival_time_s;
      EXPECT_NEAR(movingTruth(f.arrival_time_s).x() - f.p_W.x(), 3.0 * latency, 1e-9);
      EXPECT_EQ(f.error_W.norm(), 0.0);
    }
  }
}

TEST(Gps, RtkWhiteNoiseBiasStdAndCorrelationTimeAreRecovered) {
  // 2e6 fixes (200000 s at 10 Hz) at a fixed position, statistics accumulated on the fly.
  // White noise = error - bias: 2e6 independent samples, std known to 0.05 %; tolerance 2 %.
  // Bias: Gauss-Markov with tau = 60 s: the relative standard error of its sample std is
  // sqrt(tau / (2 T)) = 1.2 % per axis; tolerance 5 % (pooled horizontally). Correlation time
  // from the lag-30 s autocorrelation rho = exp(-30/tau): its standard error (Bartlett) is
  // 0.009 per axis, i.e. 3 % on tau; tolerance 10 % on tau estimated per axis.
  const GpsParams p = gpsPreset("rtk");
  Gps gps(p, 2024);
  const std::size_t n = 2000000, lag = 300;
  Eigen::Vector3d w_sq = Eigen::Vector3d::Zero(), b_sum = Eigen::Vector3d::Zero(), b_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_lag = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> ring(lag);
  std::size_t count = 0;
  const Eigen::Vector3d origin(1.0, 2.0, 3.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = k / 10.0;
    gps.recordTruth(t, origin);
    const auto fix = gps.poll(t);
    ASSERT_TRUE(fix.has_value());
    ASSERT_LT((fix->p_W - origin - fix->error_W).norm(), 1e-12);
    const Eigen::Vector3d white = fix->error_W - fix->bias_W, b = fix->bias_W;
    w_sq += white.cwiseProduct(white);
    b_sum += b;
    b_sq += b.cwiseProduct(b);
    if (k >= lag) b_lag += b.cwiseProduct(ring[k % lag]);
    ring[k % lag] = b;
    ++count;
  }
  const Eigen::Vector3d w_std = (w_sq / count).cwiseSqrt();
  const Eigen::Vector3d b_mean = b_sum / count;
  const Eigen::Vector3d b_var = b_sq / count - b_mean.cwiseProduct(b_mean);
  const Eigen::Vector3d b_std = b_var.cwiseSqrt();
  const Eigen::Vector3d rho = (b_lag / (count - lag) - b_mean.cwiseProduct(b_mean)).cwiseQuotient(b_var);
  EXPECT_NEAR(w_std.x() / 0.02, 1.0, 0.02);
  EXPECT_NEAR(w_std.y() / 0.02, 1.0, 0.02);
  EXPECT_NEAR(w_std.z() / 0.04, 1.0, 0.02);
  EXPECT_NEAR(std::hypot(b_std.x(), b_std.y()) / std::sqrt(2.0) / 0.05, 1.0, 0.05);
  EXPECT_NEAR(b_std.z() / 0.10, 1.0, 0.05);
  for (int i = 0; i < 3; ++i) {
    const double tau = -30.0 / std::log(rho[i]);
    EXPECT_NEAR(tau / 60.0, 1.0, 0.10) << "axis " << i;
    std::printf("[ figure ] GPS axis %c: white std %.4f m, bias std %.4f m, bias tau %.1f s\n", "xyz"[i], w_std[i],
                b_std[i], tau);
  }
}

TEST(Gps, DropoutRemovesFixesWithoutChangingTheOthers) {
  GpsParams p = gpsPreset("rtk");
  const std::vector<GpsFix> full = runLoop(p, 5, 6.0);
  p.dropouts.push_back(GpsDropout{2.0, 4.0});
  const std::vector<GpsFix> cut = runLoop(p, 5, 6.0);
  ASSERT_EQ(full.size(), 61u);
  ASSERT_EQ(cut.size(), 41u);  // arrivals 2.0, 2.1, ..., 3.9 s are dropped
  std::size_t j = 0;
  for (const GpsFix& f : full) {
    if (f.arrival_time_s >= 2.0 - 1e-9 && f.arrival_time_s < 4.0 - 1e-9) continue;
    ASSERT_LT(j, cut.size());
    EXPECT_EQ(cut[j].arrival_time_s, f.arrival_time_s);
    EXPECT_EQ((cut[j].p_W - f.p_W).norm(), 0.0);  // same noise: common random numbers
    ++j;
  }
  EXPECT_EQ(j, cut.size());
}

TEST(Gps, SlowPollingReturnsOnlyTheNewestFix) {
  Gps a(gpsPreset("rtk"), 8), b(gpsPreset("rtk"), 8);
  std::optional<GpsFix> last_a;
  for (int i = 0; i <= 10; ++i) {
    a.recordTruth(i / 10.0, Eigen::Vector3d::Zero());
    last_a = a.poll(i / 10.0);
  }
  b.recordTruth(0.0, Eigen::Vector3d::Zero());
  b.recordTruth(1.0, Eigen::Vector3d::Zero());
  const auto fix_b = b.poll(1.0);
  ASSERT_TRUE(fix_b && last_a);
  EXPECT_DOUBLE_EQ(fix_b->arrival_time_s, 1.0);
  EXPECT_EQ((fix_b->p_W - last_a->p_W).norm(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Loader

GpsParams loadGpsText(const std::string& text) {
  return test::loadBlockText(text, "gps.yaml", "gps", [](ConfigMap& m) { return loadGps(m); });
}

TEST(GpsConfig, PresetsAndOverrides) {
  const GpsParams rtk = loadGpsText("gps: {preset: rtk}\n");
  EXPECT_DOUBLE_EQ(rtk.noise_std_h_m, 0.02);
  EXPECT_DOUBLE_EQ(rtk.noise_std_v_m, 0.04);
  EXPECT_DOUBLE_EQ(rtk.bias_std_h_m, 0.05);
  EXPECT_DOUBLE_EQ(rtk.bias_std_v_m, 0.10);
  EXPECT_DOUBLE_EQ(rtk.bias_tau_s, 60.0);
  EXPECT_DOUBLE_EQ(rtk.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(rtk.latency_s, 0.1);
  const GpsParams ideal = loadGpsText(
      "gps:\n  preset: ideal\n  latency_s: 0.2\n  rate_hz: 5\n  dropouts: [[30, 32], [50.5, 51]]\n  seed: 3\n");
  EXPECT_EQ(ideal.noise_std_h_m + ideal.noise_std_v_m + ideal.bias_std_h_m + ideal.bias_std_v_m, 0.0);
  EXPECT_DOUBLE_EQ(ideal.latency_s, 0.2);
  EXPECT_DOUBLE_EQ(ideal.rate_hz, 5.0);
  ASSERT_EQ(ideal.dropouts.size(), 2u);
  EXPECT_DOUBLE_EQ(ideal.dropouts[1].start_s, 50.5);
  EXPECT_EQ(*ideal.seed, 3u);
}

class GpsConfigRejects : public ::testing::TestWithParam<test::BadBlock> {};

TEST_P(GpsConfigRejects, WithKeyAndLine) {
  test::expectRejected([](const char* yaml) { loadGpsText(yaml); }, GetParam());
}

INSTANTIATE_TEST_SUITE_P(
    GpsConfig, GpsConfigRejects,
    ::testing::Values(test::BadBlock{"gps:\n  preset: rtk\n  noise_std_m: 0.1\n", "gps.noise_std_m", "gps.yaml:3:", "unknown key"},
                      test::BadBlock{"gps:\n  preset: rtk\n  noise_std_h_m: -0.02\n", "gps.noise_std_h_m", "gps.yaml:3:",
                             "must not be negative"},
                      test::BadBlock{"gps:\n  preset: dgps\n", "gps.preset", "gps.yaml:2:", "must be one of rtk, ideal"},
                      test::BadBlock{"gps:\n  rate_hz: 0\n", "gps.rate_hz", "gps.yaml:2:", "must be positive"},
                      test::BadBlock{"gps:\n  dropouts: [[5, 3]]\n", "gps.dropouts[0]", "gps.yaml:2:", "end_s must be after"},
                      test::BadBlock{"gps:\n  dropouts:\n    - [1, 2, 3]\n", "gps.dropouts[0]", "gps.yaml:3:", "pair"}));

}  // namespace
}  // namespace y6sim
