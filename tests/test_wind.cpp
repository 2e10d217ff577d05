// Wind: MIL-F-8785C scales, the exact Dryden discretisation (variance, correlation, spectrum),
// determinism under different query patterns, gust shape, conventions and the YAML loader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/environment/wind.hpp"
#include "y6sim/scenario/loaders.hpp"

namespace y6sim {
namespace {

using ::testing::HasSubstr;

// ---------------------------------------------------------------------------------------------
// Helpers

/// Standard deviation of each turbulence component (u, v, w) over n samples at the noise
/// instants t_k = k / rate, accumulated without storing the samples.
Eigen::Vector3d turbulenceStd(const WindParams& p, std::uint64_t seed, std::size_t n) {
  Wind wind(p, seed);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d x = wind.turbulenceUvw(static_cast<double>(k) / p.turbulence_rate_hz);
    sum += x;
    sum_sq += x.cwiseProduct(x);
  }
  const Eigen::Vector3d mean = sum / n;
  return ((sum_sq / n - mean.cwiseProduct(mean)) * (n / (n - 1.0))).cwiseSqrt();
}

/// Sample autocorrelation of x at a lag of `lag` samples.
double autocorrelation(const std::vector<double>& x, std::size_t lag) {
  double mean = 0.0;
  for (double s : x) mean += s;
  mean /= x.size();
  double c0 = 0.0, cl = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double a = x[k] - mean;
    c0 += a * a;
    if (k + lag < x.size()) cl += a * (x[k + lag] - mean);
  }
  return cl / c0;
}

/// In-place radix-2 FFT (n a power of two).
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> w(std::cos(-2.0 * M_PI / len), std::sin(-2.0 * M_PI / len));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> wk(1.0, 0.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * wk;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        wk *= w;
      }
    }
  }
}

/// Welch estimate (Hann window, 50 % overlap) of the one-sided PSD of x, bins k = 0..seg/2, up to
/// a constant factor (the tests only use ratios).
std::vector<double> welch(const std::vector<double>& x, std::size_t seg) {
  std::vector<double> window(seg), psd(seg / 2 + 1, 0.0);
  for (std::size_t i = 0; i < seg; ++i) window[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / seg);
  std::vector<std::complex<double>> buf(seg);
  int segments = 0;
  for (std::size_t start = 0; start + seg <= x.size(); start += seg / 2, ++segments) {
    for (std::size_t i = 0; i < seg; ++i) buf[i] = window[i] * x[start + i];
    fft(buf);
    for (std::size_t k = 0; k < psd.size(); ++k) psd[k] += std::norm(buf[k]);
  }
  for (double& v : psd) v /= segments;
  return psd;
}

/// Mean of psd over bins [k0, k1].
double band(const std::vector<double>& psd, std::size_t k0, std::size_t k1) {
  double s = 0.0;
  for (std::size_t k = k0; k <= k1; ++k) s += psd[k];
  return s / (k1 - k0 + 1);
}

WindParams drydenParams(double altitude_m, double rate_hz) {
  WindParams p;
  p.speed_m_s = 5.0;
  p.direction_from_deg = 90.0;
  p.turbulence = true;
  p.w20_m_s = 5.0;
  p.turbulence_altitude_m = altitude_m;
  p.turbulence_rate_hz = rate_hz;
  return p;
}

// ---------------------------------------------------------------------------------------------
// MIL-F-8785C scales

TEST(Dryden, MilF8785cScalesAtTenMetresMatchThePaperEnvironment) {
  // docs/environment.md (the paper's outdoor conditions): W20 = 5 m/s at 10 m gives sigma_u ~ 0.94 m/s, sigma_w = 0.5 m/s.
  // h = 32.81 ft: L_u = 32.81 / 0.204^1.2 = 221.0 ft = 67.37 m, L_w = h = 10 m.
  const DrydenScales s = milF8785cLowAltitude(10.0, 5.0);
  EXPECT_NEAR(s.sigma_m_s[0], 0.9443, 5e-4);
  EXPECT_DOUBLE_EQ(s.sigma_m_s[0], s.sigma_m_s[1]);
  EXPECT_DOUBLE_EQ(s.sigma_m_s[2], 0.5);
  EXPECT_NEAR(s.length_m[0], 67.37, 0.01);
  EXPECT_DOUBLE_EQ(s.length_m[0], s.length_m[1]);
  EXPECT_NEAR(s.length_m[2], 10.0, 1e-12);
}

TEST(Dryden, MilF8785cAltitudeIsClampedToTenAndOneThousandFeet) {
  // Below 10 ft the scales are those of 10 ft; at and above 1000 ft, 0.177 + 0.000823 h = 1, so
  // L_u = L_v = L_w = 1000 ft and sigma_u = sigma_w.
  const DrydenScales low = milF8785cLowAltitude(0.5, 5.0), ten_ft = milF8785cLowAltitude(3.048, 5.0);
  EXPECT_DOUBLE_EQ(low.length_m[2], ten_ft.length_m[2]);
  EXPECT_DOUBLE_EQ(low.sigma_m_s[0], ten_ft.sigma_m_s[0]);
  const DrydenScales high = milF8785cLowAltitude(2000.0, 5.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(high.length_m[i], 304.8, 1e-9);
  EXPECT_NEAR(high.sigma_m_s[0], 0.5, 1e-12);
}

TEST(Dryden, DefaultW20IsTheMeanWindAtTwentyFeet) {
  WindParams p;
  p.speed_m_s = 8.0;
  p.profile = WindProfile::kPower;
  p.reference_height_m = 10.0;
  p.power_exponent = 1.0 / 7.0;
  p.turbulence = true;
  p.turbulence_altitude_m = 10.0;
  const double w20 = 8.0 * std::pow(6.096 / 10.0, 1.0 / 7.0);
  EXPECT_NEAR(resolveDrydenScales(p).sigma_m_s[2], 0.1 * w20, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Exact discretisation

TEST(Dryden, DiscreteNoiseCovarianceKeepsTheStationaryVarianceAtAnyStep) {
  // Q must equal P - Phi P Phi^T (then the output variance c P c^T = sigma^2 is kept at every
  // step), and for small Theta the second-order Q_11 = sigma^2 Theta^3/3 (1 + O(Theta)) must
  // come out accurately, not as the cancellation residue of P - Phi P Phi^T.
  const double sigma = 0.7, length = 20.0, airspeed = 5.0;
  for (double theta : {1e-6, 1e-3, 0.05, 1.0, 30.0}) {
    const double dt = theta * length / airspeed;
    for (auto order : {DrydenFilter::Order::kFirst, DrydenFilter::Order::kSecond}) {
      const DrydenFilter f(order, sigma, length, airspeed, dt);
      const Eigen::Matrix2d& phi = f.transition();
      const Eigen::Matrix2d& p = f.stationaryCovariance();
      const Eigen::Matrix2d residual = p - phi * p * phi.transpose() - f.noiseCovariance();
      EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-14) << "Theta " << theta;
      EXPECT_NEAR((f.outputRow() * p * f.outputRow().transpose())(0, 0), sigma * sigma, 1e-14);
      EXPECT_GE(f.noiseCovariance().determinant(), -1e-30);
    }
    const DrydenFilter second(DrydenFilter::Order::kSecond, sigma, length, airspeed, dt);
    if (theta <= 1e-3) {
      EXPECT_NEAR(second.noiseCovariance()(0, 0) / (sigma * sigma * theta * theta * theta / 3.0), 1.0, 2.0 * theta);
    }
  }
}

struct StdCase {
  double altitude_m;
  double rate_hz;
  std::uint64_t seed;
};

class DrydenStationaryStd : public ::testing::TestWithParam<StdCase> {};

TEST_P(DrydenStationaryStd, EachComponentWithinFivePercentOfSigma) {
  // Given W20 = 5 m/s and V = 10 m/s at the altitude and noise rate of the case, when the
  // turbulence is sampled for 100000 s, then every component's sample std is within 5 % of the
  // MIL-F-8785C sigma. The relative standard error of a sample std over T_total of a process
  // with exponential correlation time T is sqrt(T / (2 T_total)): for u at 100 m
  // (T = L_u / V = 26 s) that is 1.1 %, so 5 % is more than 4 standard errors.
  const StdCase c = GetParam();
  WindParams p = drydenParams(c.altitude_m, c.rate_hz);
  p.turbulence_airspeed_m_s = 10.0;
  const DrydenScales s = resolveDrydenScales(p);
  const Eigen::Vector3d stds = turbulenceStd(p, c.seed, static_cast<std::size_t>(100000.0 * c.rate_hz));
  for (int axis = 0; axis < 3; ++axis) {
    const double measured = stds[axis];
    EXPECT_NEAR(measured / s.sigma_m_s[axis], 1.0, 0.05)
        << "axis " << axis << " h " << c.altitude_m << " m, rate " << c.rate_hz << " Hz: measured " << measured
        << " m/s, specified " << s.sigma_m_s[axis] << " m/s";
    std::printf("[ figure ] h %5.1f m rate %5.1f Hz axis %c: sigma %.4f m/s, measured %.4f (%+.2f %%)\n", c.altitude_m,
                c.rate_hz, "uvw"[axis], s.sigma_m_s[axis], measured, 100.0 * (measured / s.sigma_m_s[axis] - 1.0));
  }
}

INSTANTIATE_TEST_SUITE_P(Dryden, DrydenStationaryStd,
                         ::testing::Values(StdCase{10.0, 100.0, 1}, StdCase{10.0, 20.0, 2},
                                           StdCase{100.0, 100.0, 3}, StdCase{100.0, 20.0, 4}));

TEST(Dryden, LongitudinalAutocorrelationIsExponentialInVTauOverL) {
  // u is first order: R(tau) / sigma^2 = exp(-V tau / L_u), L_u = 67.37 m at 10 m, V = 5 m/s
  // (time constant 13.5 s). Over 200000 s (14800 time constants) the standard error of the
  // estimate (Bartlett) is below sqrt(13.5 / 200000) = 0.008 at any lag; tolerance 0.03.
  const WindParams p = drydenParams(10.0, 20.0);
  const double l_u = resolveDrydenScales(p).length_m[0];
  Wind wind(p, 5);
  std::vector<double> x(200000 * 20);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = wind.turbulenceUvw(k / 20.0)[0];
  for (double lag_s : {1.0, 5.0, 13.5, 27.0}) {
    const double expected = std::exp(-5.0 * lag_s / l_u);
    const double measured = autocorrelation(x, static_cast<std::size_t>(lag_s * 20.0));
    EXPECT_NEAR(measured, expected, 0.03) << "lag " << lag_s << " s";
    std::printf("[ figure ] u autocorrelation at %4.1f s: expected %.4f, measured %.4f\n", lag_s, expected, measured);
  }
}

/// Exact spectrum of the sampled filter output at normalised frequency theta (rad/sample), up to
/// a constant: |c (e^{j theta} I - Phi)^{-1} chol(Q)|^2.
double discreteSpectrum(const DrydenFilter& f, double theta) {
  using C = std::complex<double>;
  const C e = std::exp(C(0.0, theta));
  const Eigen::Matrix2d& phi = f.transition();
  // (e I - Phi)^{-1} for a 2x2 matrix.
  const C a = e - phi(0, 0), b = -phi(0, 1), c = -phi(1, 0), d = e - phi(1, 1);
  const C det = a * d - b * c;
  const Eigen::Matrix2d& q = f.noiseCovariance();
  const double l00 = std::sqrt(q(0, 0)), l10 = q(1, 0) / l00, l11 = std::sqrt(q(1, 1) - l10 * l10);
  const C r0 = (f.outputRow()(0) * d - f.outputRow()(1) * c) / det;  // row c (eI - Phi)^{-1}
  const C r1 = (-f.outputRow()(0) * b + f.outputRow()(1) * a) / det;
  return std::norm(r0 * l00 + r1 * l10) + std::norm(r1 * l11);
}

TEST(Dryden, SecondOrderSpectrumPeaksAtOnePointOneTwoFiveOfItsLowFrequencyLevel) {
  // |H_w|^2 ~ (1 + 3 x^2) / (1 + x^2)^2 with x = L Omega / V: it peaks at x = 1/sqrt(3) at
  // 9/8 of its level at x -> 0 and falls as 3/x^2 beyond; a first-order filter has no peak
  // (ratio < 1). With L = 1 m, V = 10 m/s (T = 0.1 s) the peak is at 0.919 Hz. Welch with
  // 2048-sample segments at 100 Hz (bins of 0.0488 Hz) over 4000 half-overlapping segments; the
  // low level averages bins 1..4 (0.05-0.2 Hz, shape 1.000-1.006), the others 3 bins, so each
  // band has a relative standard error near 1 %.
  const double dt = 0.01, l = 1.0, v = 10.0;
  DrydenFilter f(DrydenFilter::Order::kSecond, 1.0, l, v, dt);
  Rng rng(3);
  f.reset(rng);
  const std::size_t seg = 2048, n = seg * 2001;
  std::vector<double> x(n);
  for (double& s : x) s = f.step(rng);
  const auto psd = welch(x, seg);
  const double df = 1.0 / (seg * dt);
  auto shape = [&](double hz) {  // continuous |H|^2 relative to its zero-frequency level
    const double xx = 2.0 * M_PI * hz * l / v;
    return (1.0 + 3.0 * xx * xx) / ((1.0 + xx * xx) * (1.0 + xx * xx));
  };
  auto exact = [&](std::size_t k) { return discreteSpectrum(f, 2.0 * M_PI * k / seg); };
  const double low = band(psd, 1, 4);
  const double exact_low = (exact(1) + exact(2) + exact(3) + exact(4)) / 4.0;
  const double shape_low = (shape(df) + shape(2 * df) + shape(3 * df) + shape(4 * df)) / 4.0;
  const std::size_t k_peak = static_cast<std::size_t>(std::lround(v / (l * std::sqrt(3.0)) / (2.0 * M_PI) / df));
  const double peak_ratio = band(psd, k_peak - 1, k_peak + 1) / low * shape_low;
  EXPECT_GT(peak_ratio, 1.05);
  EXPECT_NEAR(peak_ratio, 1.125, 0.04);
  // Shape and roll-off against the exact spectrum of the sampled process (which includes the
  // aliasing of the continuous one: +3 % at 15 Hz).
  for (double hz : {0.919, 2.0, 5.0, 15.0, 40.0}) {
    const std::size_t k = static_cast<std::size_t>(std::lround(hz / df));
    const double measured = band(psd, k - 1, k + 1) / low;
    const double expected = (exact(k - 1) + exact(k) + exact(k + 1)) / 3.0 / exact_low;
    EXPECT_NEAR(measured / expected, 1.0, 0.05) << hz << " Hz";
    std::printf("[ figure ] w spectrum at %5.2f Hz: continuous %.4f, exact discrete %.4f, measured %.4f (x low level)\n",
                hz, shape(hz) / shape_low, expected, measured);
  }
  std::printf("[ figure ] w spectrum peak/low ratio at %.3f Hz: %.4f (analytic 1.125)\n", k_peak * df, peak_ratio);
}

// ---------------------------------------------------------------------------------------------
// Wind: determinism, interpolation, gusts, conventions

TEST(Wind, SameSeedGivesTheSameTurbulenceWhateverTheQueryPattern) {
  // Vehicle A queries at 250 Hz at 10 m; vehicle B at 1000 Hz at altitudes swinging between 5
  // and 15 m, with a power-law profile (altitude changes only the mean). With the same seed,
  // turbulence plus gusts must be bit-identical at every common time (every 4 ms).
  WindParams p = drydenParams(10.0, 100.0);
  p.profile = WindProfile::kPower;
  p.gusts.push_back(WindGust{2.0, 30.0, 10.0, 5.0, 3.0});
  Wind a(p, 42), b(p, 42), other(p, 43);
  const int n = 250 * 60;
  std::vector<Eigen::Vector3d> from_a(n), from_b(n), from_other(n);
  for (int j = 0; j < n; ++j) {
    const double t = j / 250.0;
    a.velocity_W(t, 10.0);
    other.velocity_W(t, 10.0);
    from_a[j] = a.turbulence_W(t) + a.gustVelocity_W(t);
    from_other[j] = other.turbulence_W(t) + other.gustVelocity_W(t);
  }
  for (int i = 0; i < 4 * n; ++i) {
    const double h = 10.0 + 5.0 * std::sin(0.37 * i);
    const double t = i / 1000.0;
    b.velocity_W(t, h);
    if (i % 4 == 0) from_b[i / 4] = b.turbulence_W(t) + b.gustVelocity_W(t);
  }
  double worst = 0.0, differs = 0.0;
  for (int j = 0; j < n; ++j) {
    worst = std::max(worst, (from_a[j] - from_b[j]).cwiseAbs().maxCoeff());
    differs = std::max(differs, (from_a[j] - from_other[j]).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(worst, 0.0);
  EXPECT_GT(differs, 0.1);  // another seed gives another wind
}

TEST(Wind, TurbulenceIsHeldSamplesInterpolatedLinearly) {
  // Between t_k and t_{k+1} the turbulence is the straight line between the two samples.
  WindParams p = drydenParams(10.0, 20.0);
  Wind w(p, 9);
  const Eigen::Vector3d s0 = w.turbulenceUvw(1.0), s1_quarter = w.turbulenceUvw(1.0125), s1 = w.turbulenceUvw(1.05);
  Wind w2(p, 9);
  const Eigen::Vector3d t0 = w2.turbulenceUvw(1.0);
  const Eigen::Vector3d t1 = w2.turbulenceUvw(1.05);
  EXPECT_LT((s0 - t0).norm(), 1e-15);
  EXPECT_LT((s1 - t1).norm(), 1e-15);
  EXPECT_LT((s1_quarter - (0.75 * s0 + 0.25 * s1)).norm(), 1e-12);
  EXPECT_GT((s1 - s0).norm(), 0.0);
}

TEST(Wind, QueriesBeforeTheHeldSampleAreRejected) {
  Wind w(drydenParams(10.0, 100.0), 1);
  w.velocity_W(2.0, 10.0);
  EXPECT_NO_THROW(w.velocity_W(2.0, 10.0));
  EXPECT_THROW(w.velocity_W(1.5, 10.0), std::invalid_argument);
}

TEST(Wind, OneCosineGustHasItsPeakAtMidDurationAndHalfAtTheQuarters) {
  // A = 4 m/s from +x (blowing toward -x) starting at 10 s for 2 s, on top of no mean wind.
  WindParams p;
  p.gusts.push_back(WindGust{4.0, 0.0, 0.0, 10.0, 2.0});
  Wind w(p, 0);
  EXPECT_EQ(w.velocity_W(9.999, 10.0).norm(), 0.0);
  EXPECT_NEAR(w.velocity_W(10.0, 10.0).norm(), 0.0, 1e-15);
  EXPECT_NEAR(w.velocity_W(10.5, 10.0).x(), -2.0, 1e-12);  // quarter: 0.5 A (1 - cos(pi/2)) = A/2
  EXPECT_NEAR(w.velocity_W(11.0, 10.0).x(), -4.0, 1e-12);  // peak A at t0 + T/2
  EXPECT_NEAR(w.velocity_W(11.5, 10.0).x(), -2.0, 1e-12);
  EXPECT_NEAR(w.velocity_W(12.0, 10.0).norm(), 0.0, 1e-12);
  EXPECT_EQ(w.velocity_W(12.001, 10.0).norm(), 0.0);
  EXPECT_NEAR(w.velocity_W(11.0, 10.0).y(), 0.0, 1e-12);
}

TEST(Wind, UpdraftGustPointsUp) {
  WindParams p;
  p.gusts.push_back(WindGust{3.0, 45.0, 90.0, 0.0, 1.0});
  const Wind w(p, 0);
  const Eigen::Vector3d g = w.gustVelocity_W(0.5);
  EXPECT_NEAR(g.z(), 3.0, 1e-12);
  EXPECT_NEAR(g.head<2>().norm(), 0.0, 1e-12);
}

TEST(Wind, CrosswindFromPlusYBlowsTowardMinusYAndSetsTheTurbulenceAxes) {
  // The paper scenarios: 5 m/s from +y (90 deg). u is along -y, v = z x u = +x, w = +z.
  WindParams p = drydenParams(10.0, 100.0);
  const Wind w(p, 0);
  const Eigen::Vector3d mean = w.meanVelocity_W(10.0);
  EXPECT_NEAR(mean.x(), 0.0, 1e-12);
  EXPECT_NEAR(mean.y(), -5.0, 1e-12);
  EXPECT_EQ(mean.z(), 0.0);
  EXPECT_LT((w.uvwAxes_W().col(0) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT((w.uvwAxes_W().col(1) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((w.uvwAxes_W().col(2) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(w.airspeed_m_s(), 5.0);
}

TEST(Wind, CalmWindUsesPlusXForUAndOneMetrePerSecondForV) {
  WindParams p = drydenParams(10.0, 100.0);
  p.speed_m_s = 0.0;
  p.direction_from_deg = 90.0;
  const Wind w(p, 0);
  EXPECT_LT((w.uvwAxes_W().col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(w.airspeed_m_s(), 1.0);
}

TEST(Wind, PowerAndLogProfilesGiveTheReferenceSpeedAtTheReferenceHeight) {
  WindParams p;
  p.speed_m_s = 6.0;
  p.reference_height_m = 10.0;
  p.profile = WindProfile::kPower;
  EXPECT_NEAR(meanWindSpeed(p, 10.0), 6.0, 1e-12);
  EXPECT_NEAR(meanWindSpeed(p, 80.0), 6.0 * std::pow(8.0, 1.0 / 7.0), 1e-12);
  EXPECT_EQ(meanWindSpeed(p, -1.0), 0.0);
  p.profile = WindProfile::kLog;
  EXPECT_NEAR(meanWindSpeed(p, 10.0), 6.0, 1e-12);
  EXPECT_NEAR(meanWindSpeed(p, 1.0), 6.0 * std::log(1.0 / 0.03) / std::log(10.0 / 0.03), 1e-12);
  EXPECT_EQ(meanWindSpeed(p, 0.01), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Loader

WindParams loadWindText(const std::string& text, double altitude = 10.0) {
  return test::loadBlockText(text, "wind.yaml", "wind", [&](ConfigMap& m) { return loadWind(m, altitude); });
}

TEST(WindConfig, PaperCrosswindBlockLoads) {
  const WindParams p = loadWindText(
      "wind:\n"
      "  speed_m_s: 5\n"
      "  direction_from_deg: 90\n"
      "  turbulence: dryden\n"
      "  turbulence_w20_m_s: 5\n"
      "  gusts:\n"
      "    - {amplitude_m_s: 3, start_s: 20, length_m: 50}\n"
      "  seed: 7\n",
      12.0);
  EXPECT_TRUE(p.turbulence);
  EXPECT_DOUBLE_EQ(p.turbulence_altitude_m, 12.0);
  EXPECT_DOUBLE_EQ(*p.w20_m_s, 5.0);
  EXPECT_DOUBLE_EQ(turbulenceAirspeed(p), 5.0);
  EXPECT_DOUBLE_EQ(p.turbulence_rate_hz, 100.0);
  ASSERT_EQ(p.gusts.size(), 1u);
  EXPECT_DOUBLE_EQ(p.gusts[0].duration_s, 10.0);  // 50 m at V = 5 m/s
  EXPECT_DOUBLE_EQ(p.gusts[0].direction_from_deg, 90.0);
  EXPECT_EQ(*p.seed, 7u);
}

TEST(WindConfig, EmptyBlockIsCalm) {
  const WindParams p = loadWindText("wind: {}\n");
  EXPECT_EQ(p.speed_m_s, 0.0);
  EXPECT_FALSE(p.turbulence);
  EXPECT_FALSE(p.seed.has_value());
}

class WindConfigRejects : public ::testing::TestWithParam<test::BadBlock> {};

TEST_P(WindConfigRejects, WithKeyAndLine) {
  test::expectRejected([](const char* yaml) { loadWindText(yaml); }, GetParam());
}

INSTANTIATE_TEST_SUITE_P(
    WindConfig, WindConfigRejects,
    ::testing::Values(
        test::BadBlock{"wind:\n  speed_m_s: 5\n  directon_from_deg: 90\n", "wind.directon_from_deg", "wind.yaml:3:", "unknown key"},
        test::BadBlock{"wind:\n  speed_m_s: -5\n", "wind.speed_m_s", "wind.yaml:2:", "must not be negative"},
        test::BadBlock{"wind:\n  turbulence: dryden\n  turbulence_sigma_m_s: [1, -0.5, 0.3]\n", "wind.turbulence_sigma_m_s",
                "wind.yaml:3:", "negative"},
        test::BadBlock{"wind:\n  turbulence: dryden\n  turbulence_rate_hz: 0\n", "wind.turbulence_rate_hz", "wind.yaml:3:",
                "must be positive"},
        test::BadBlock{"wind:\n  turbulence: von_karman\n", "wind.turbulence", "wind.yaml:2:", "must be one of none, dryden"},
        test::BadBlock{"wind:\n  speed_m_s: 5\n  turbulence_w20_m_s: 5\n", "wind.turbulence_w20_m_s", "wind.yaml:3:",
                "only used with turbulence: dryden"},
        test::BadBlock{"wind:\n  gusts:\n    - amplitude_m_s: 3\n      start_s: 1\n      duration_s: -2\n",
                "wind.gusts[0].duration_s", "wind.yaml:5:", "must be positive"},
        test::BadBlock{"wind:\n  gusts:\n    - {amplitude_m_s: 3, start_s: 1, duration_s: 2, length_m: 10}\n",
                "wind.gusts[0].length_m", "wind.yaml:3:", "exactly one of"},
        test::BadBlock{"wind:\n  profile: log\n  roughness_length_m: 20\n", "wind.roughness_length_m", "wind.yaml:3:",
                "below reference_height_m"}));

}  // namespace
}  // namespace y6sim
