// Metrics: known answers (constant offset, time lag on a circle, sinusoid extremes), per-segment
// values, independence of the input tick rate, empty segments, identities between the metrics,
// the exact polyline distance against brute force, and the error messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <random>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/study/metrics.hpp"

namespace y6sim {
namespace {

using ::testing::HasSubstr;

// ---------------------------------------------------------------------------------------------
// Helpers

/// One analytic truth sample.
struct Truth {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double tilt_deg = 0.0;
};

/// Owns the sample vectors that `FlightSamples` views.
struct Flight {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p_W, p_ref_W, v_W;
  std::vector<double> tilt_deg;

  void push(double t, const Truth& x) {
    t_s.push_back(t);
    p_W.push_back(x.p_W);
    p_ref_W.push_back(x.p_ref_W);
    v_W.push_back(x.v_W);
    tilt_deg.push_back(x.tilt_deg);
  }
  FlightSamples samples() const { return {t_s, p_W, p_ref_W, v_W, tilt_deg}; }
};

/// Samples `truth` at t_k = k / tick_hz, k = 0 .. round(duration * tick_hz), like the simulation.
Flight sampleFlight(const std::function<Truth(double)>& truth, double duration_s, double tick_hz) {
  Flight f;
  const long n = std::lround(duration_s * tick_hz);
  for (long k = 0; k <= n; ++k) {
    const double t = k / tick_hz;
    f.push(t, truth(t));
  }
  return f;
}

/// Points every `spacing_m` (or closer) along the circle of radius r about c, one full turn.
std::vector<Eigen::Vector3d> circlePolyline(const Eigen::Vector3d& c, double r, double spacing_m) {
  const int n = static_cast<int>(std::ceil(2.0 * M_PI * r / spacing_m));
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    pts.push_back(c + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
  }
  return pts;
}

double bruteForceDistance(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < poly.size(); ++k) {
    const Eigen::Vector3d d = poly[k + 1] - poly[k];
    const double s = d.squaredNorm() > 0.0 ? std::clamp((p - poly[k]).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (poly[k] + s * d - p).norm());
  }
  return best;
}

constexpr double kRateHz = 50.0;  // metric sample rate of every test (Hz)

// Straight reference through p0 along u = (0.8, 0.6, 0) at 2 m/s; offsets below are normal to u.
const Eigen::Vector3d kLineStart_W(1.0, 2.0, 10.0);
const Eigen::Vector3d kLineDir_W(0.8, 0.6, 0.0);
constexpr double kLineSpeed_m_s = 2.0;

Truth onLine(double t, const Eigen::Vector3d& offset_W) {
  Truth x;
  x.p_ref_W = kLineStart_W + kLineSpeed_m_s * t * kLineDir_W;
  x.p_W = x.p_ref_W + offset_W;
  x.v_W = kLineSpeed_m_s * kLineDir_W;
  x.tilt_deg = 3.0;
  return x;
}

// ---------------------------------------------------------------------------------------------
// Known answers

TEST(MetricsKnownAnswer, ConstantOffsetFromStraightLine) {
  // Given a vehicle flying the line reference with a constant offset d = (0.3, -0.4, 0) normal to it
  const Eigen::Vector3d d(0.3, -0.4, 0.0);
  const Flight f = sampleFlight([&](double t) { return onLine(t, d); }, 10.0, 250.0);
  const std::vector<Eigen::Vector3d> path = {kLineStart_W, kLineStart_W + 20.0 * kLineDir_W};

  // When the metrics are computed
  const auto out = computeMetrics(f.samples(), {}, path, kRateHz);

  // Then |d|_2 = 0.5 and |d|_1 = 0.7 everywhere; the path is the line, so the contour is |d| too
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].segment, "whole");
  const Metrics& m = out[0].m;
  EXPECT_NEAR(m["euclidean"], 0.5, 1e-12);
  EXPECT_NEAR(m["rmse"], 0.5, 1e-12);
  EXPECT_NEAR(m["mae"], 0.7, 1e-12);
  EXPECT_NEAR(m["std"], 0.0, 1e-12);
  EXPECT_NEAR(m["contour"], 0.5, 1e-12);
  EXPECT_NEAR(m["max_deviation"], 0.5, 1e-12);
  EXPECT_NEAR(m["max_speed"], 2.0, 1e-12);
  EXPECT_NEAR(m["max_accel"], 0.0, 1e-9);
  EXPECT_NEAR(m["max_tilt_deg"], 3.0, 1e-12);
  EXPECT_NEAR(m["duration"], 10.0, 1e-12);
  EXPECT_EQ(m["samples"], 501u);  // t = 0, 0.02, ..., 10 s
}

TEST(MetricsKnownAnswer, TimeLagOnCircleIsTimeErrorNotPathError) {
  // Given a vehicle exactly on the circle but lag seconds behind: p(t) = p_ref(t - lag)
  const Eigen::Vector3d c(0.0, 0.0, 10.0);
  const double r = 5.0, w = 0.2, lag = 1.5;  // 1 m/s on 5 m (the circle_5m scenario), 1.5 s behind
  auto onCircle = [&](double t) -> Eigen::Vector3d { return c + r * Eigen::Vector3d(std::cos(w * t), std::sin(w * t), 0.0); };
  const double duration = 3.0 * 2.0 * M_PI / w;  // three turns
  const Flight f = sampleFlight(
      [&](double t) {
        Truth x;
        x.p_W = onCircle(t - lag);
        x.p_ref_W = onCircle(t);
        x.v_W = r * w * Eigen::Vector3d(-std::sin(w * (t - lag)), std::cos(w * (t - lag)), 0.0);
        return x;
      },
      duration, 250.0);
  const std::vector<Eigen::Vector3d> path = circlePolyline(c, r, 0.01);  // ~3100 points

  // When the metrics are computed
  const Metrics m = computeMetrics(f.samples(), {}, path, kRateHz).at(0).m;

  // Then the time-indexed error is the chord 2 R sin(w lag / 2), constant, while the distance to
  // the path is only the sagitta of the polyline's chords, spacing^2 / (8 R) = 2.5e-6 m.
  const double chord = 2.0 * r * std::sin(w * lag / 2.0);
  // Linear interpolation between 4 ms ticks moves points off the circle by R (w dt)^2 / 8 = 4e-10 m.
  EXPECT_NEAR(m["euclidean"], chord, 1e-9);
  EXPECT_NEAR(m["rmse"], chord, 1e-9);
  EXPECT_NEAR(m["std"], 0.0, 1e-9);
  EXPECT_LT(m["contour"], 1e-3);
  EXPECT_LT(m["max_deviation"], 1e-3);
  EXPECT_LT(m["max_deviation"], 2.6e-6);
  // The error vector turns uniformly: mean(|cos| + |sin|) = 4 / pi over whole turns (the grid of
  // 4713 samples over 3 turns resolves it to 2e-5 relative).
  EXPECT_NEAR(m["mae"], chord * 4.0 / M_PI, 1e-4 * chord);
  EXPECT_NEAR(m["max_speed"], r * w, 1e-9);
  // Centripetal acceleration w^2 R, times the difference's factor sin(w h) / (w h) = 1 - 2.7e-6.
  EXPECT_NEAR(m["max_accel"], w * w * r, 1e-6);
}

TEST(MetricsKnownAnswer, SinusoidSpeedAccelerationAndTilt) {
  // Given x(t) = A sin(w t + phi), peaks not on the 50 Hz grid, and a tilt 20 + 10 sin(0.5 t) deg
  const double a = 2.0, w = 2.0, phi = 0.3;
  const Flight f = sampleFlight(
      [&](double t) {
        Truth x;
        x.p_W = Eigen::Vector3d(a * std::sin(w * t + phi), 0.0, 10.0);
        x.p_ref_W = x.p_W;
        x.v_W = Eigen::Vector3d(a * w * std::cos(w * t + phi), 0.0, 0.0);
        x.tilt_deg = 20.0 + 10.0 * std::sin(0.5 * t);
        return x;
      },
      20.0, 250.0);

  const Metrics m = computeMetrics(f.samples(), {}, {}, kRateHz).at(0).m;

  // Then max |v| = A w = 4 m/s, missed between grid points by at most A w (w h)^2 / 8 = 8e-4 m/s;
  // max |a| = A w^2 = 8 m/s^2, the central difference reads A w^2 sin(w h) / (w h) (2e-3 low) and the
  // grid misses the peak by at most A w^2 (w h)^2 / 8 (1.6e-3).
  EXPECT_NEAR(m["max_speed"], a * w, 1e-3);
  EXPECT_NEAR(m["max_accel"], a * w * w, 5e-3);
  EXPECT_LE(m["max_accel"], a * w * w);
  // The tilt passes through: its peak of 30 deg is at t = pi s, within h/2 of a grid point.
  EXPECT_NEAR(m["max_tilt_deg"], 30.0, 1e-3);
  EXPECT_NEAR(m["euclidean"], 0.0, 1e-15);
  EXPECT_TRUE(std::isnan(m["contour"])) << "no path given: contour is " << m["contour"];
  EXPECT_TRUE(std::isnan(m["max_deviation"]));
}

// ---------------------------------------------------------------------------------------------
// Hover motion: mean_speed, ptp_x/y/z (Reduction::kRange) and period (Reduction::kPeriod)

/// A hover at (0, 0, 10) whose error is e(t) = ex(t), ey(t), ez(t) plus, on x, uniform noise in
/// [-noise, noise] drawn per 250 Hz sample; v = de/dt of the noise-free part.
struct Oscillation {
  std::function<double(double)> ex = [](double) { return 0.0; };
  std::function<double(double)> ey = [](double) { return 0.0; };
  std::function<double(double)> ez = [](double) { return 0.0; };
  std::function<Eigen::Vector3d(double)> v = [](double) { return Eigen::Vector3d::Zero(); };
  double noise_m = 0.0;
};

Flight hoverFlight(const Oscillation& o, double duration_s, std::vector<double>* noise_out = nullptr) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> noise;
  const Flight f = sampleFlight(
      [&](double t) {
        noise.push_back(o.noise_m * u(rng));
        Truth x;
        x.p_ref_W = Eigen::Vector3d(0.0, 0.0, 10.0);
        x.p_W = x.p_ref_W + Eigen::Vector3d(o.ex(t) + noise.back(), o.ey(t), o.ez(t));
        x.v_W = o.v(t);
        return x;
      },
      duration_s, 250.0);
  if (noise_out) *noise_out = noise;
  return f;
}

TEST(MetricsHover, RangeAndMeanSpeedMatchADirectReferenceOnTheGrid) {
  // Given e_x = A sin(2 pi t / T) + noise, e_y = 0.1 cos(2 pi t / T), e_z = -0.05 + 0.02 t, over 12 s
  const double a = 0.4, period = 1.9, w = 2.0 * M_PI / period;
  Oscillation o;
  o.ex = [&](double t) { return a * std::sin(w * t); };
  o.ey = [&](double t) { return 0.1 * std::cos(w * t); };
  o.ez = [](double t) { return -0.05 + 0.02 * t; };
  o.v = [&](double t) { return Eigen::Vector3d(a * w * std::cos(w * t), -0.1 * w * std::sin(w * t), 0.02); };
  o.noise_m = 0.005;
  std::vector<double> noise;
  const Flight f = hoverFlight(o, 12.0, &noise);
  const auto out = computeMetrics(f.samples(), {{"late", 3.0, 12.0}}, {}, kRateHz);
  // The direct reference: the same quantities at the 50 Hz grid points, every 5th 250 Hz sample
  // (the grid interpolates exactly there), in [3, 12) for the segment.
  for (const auto& [index, t0] : std::vector<std::pair<int, double>>{{0, 0.0}, {1, 3.0}}) {
    double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9, lo_z = 1e9, hi_z = -1e9, speed = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < f.t_s.size(); k += 5) {
      const double t = f.t_s[k];
      if (t < t0 - 1e-9 || (index == 1 && t >= 12.0 - 1e-9)) continue;
      const Eigen::Vector3d e = f.p_W[k] - f.p_ref_W[k];
      lo_x = std::min(lo_x, e.x()), hi_x = std::max(hi_x, e.x());
      lo_y = std::min(lo_y, e.y()), hi_y = std::max(hi_y, e.y());
      lo_z = std::min(lo_z, e.z()), hi_z = std::max(hi_z, e.z());
      speed += f.v_W[k].norm();
      ++n;
    }
    const Metrics& m = out.at(index).m;
    ASSERT_EQ(m["samples"], n) << index;
    EXPECT_NEAR(m["ptp_x"], hi_x - lo_x, 1e-9) << index;
    EXPECT_NEAR(m["ptp_y"], hi_y - lo_y, 1e-9) << index;
    EXPECT_NEAR(m["ptp_z"], hi_z - lo_z, 1e-9) << index;
    EXPECT_NEAR(m["mean_speed"], speed / n, 1e-9) << index;
    // Then ptp_x is 2 A widened by at most twice the noise, ptp_y 0.2 m (the grid may miss the
    // peaks by A (w h)^2 / 2), ptp_z the ramp's 0.02 m/s times the span.
    EXPECT_NEAR(m["ptp_x"], 2.0 * a, 2.0 * o.noise_m + 1e-3) << index;
    EXPECT_NEAR(m["ptp_y"], 0.2, 1e-3) << index;
    EXPECT_NEAR(m["ptp_z"], 0.02 * (12.0 - t0), 1.01 * 0.02 / kRateHz) << index;
  }
}

TEST(MetricsHover, PeriodOfANoisySineIsItsPeriodOnTheAxisOfTheLargestSwing) {
  // Given e_x = 0.4 sin(2 pi t / 1.9) + noise in +-5 mm (below the 0.05 m band) and a smaller
  // e_y of another period
  const double a = 0.4, period = 1.9;
  Oscillation o;
  o.ex = [&](double t) { return a * std::sin(2.0 * M_PI * t / period); };
  o.ey = [](double t) { return 0.1 * std::sin(2.0 * M_PI * t / 3.0); };
  o.noise_m = 0.005;
  const auto out = computeMetrics(hoverFlight(o, 12.0).samples(), {{"late", 1.0, 12.0}}, {}, kRateHz);
  // Then the period is 1.9 s in the whole flight and in a segment that starts while e_x falls (its
  // start is not a turn): the noise moves each maximum by under 0.07 s, the mean of 5 cycles less.
  EXPECT_NEAR(out.at(0).m["period"], period, 0.03);
  EXPECT_NEAR(out.at(1).m["period"], period, 0.03);
  // And noise larger than the band would have made the turns of the noise count: it is the band.
  ASSERT_GT(kPeriodBand_m, 4.0 * o.noise_m);

  // Given e_y the larger swing (1.0 m against 0.8 m, period 1.2 s): the period is e_y's
  o.ey = [](double t) { return 0.5 * std::sin(2.0 * M_PI * t / 1.2); };
  EXPECT_NEAR(computeMetrics(hoverFlight(o, 12.0).samples(), {}, {}, kRateHz).at(0).m["period"], 1.2, 0.03);
}

TEST(MetricsHover, PeriodIsNaNWithoutTwoCyclesAboveTheBand) {
  auto periodOf = [](const Oscillation& o, double duration_s) {
    return computeMetrics(hoverFlight(o, duration_s).samples(), {}, {}, kRateHz).at(0).m["period"];
  };
  Oscillation o;
  // A constant error: no turn at all; its peak-to-peak is 0.
  o.ex = [](double) { return 0.3; };
  o.ey = [](double) { return -0.2; };
  const auto constant = computeMetrics(hoverFlight(o, 10.0).samples(), {}, {}, kRateHz).at(0).m;
  EXPECT_TRUE(std::isnan(constant["period"])) << constant["period"];
  EXPECT_EQ(constant["ptp_x"], 0.0);
  EXPECT_EQ(constant["ptp_y"], 0.0);
  EXPECT_TRUE(std::isnan(periodOf(o, 10.0)));
  // A sine whose swing (0.04 m peak-to-peak) is inside the band: no turn counts.
  o.ex = [](double t) { return 0.02 * std::sin(2.0 * M_PI * t / 1.5); };
  o.ey = [](double) { return 0.0; };
  EXPECT_TRUE(std::isnan(periodOf(o, 10.0)));
  // Noise alone within +-0.02 m (peak-to-peak below the band), every 250 Hz sample.
  o.ex = [](double) { return 0.0; };
  o.noise_m = 0.02;
  EXPECT_TRUE(std::isnan(periodOf(o, 10.0)));
  // A large sine for 1.5 cycles (2 maxima) is not a period; 2.5 cycles (3 maxima, 2 cycles) is.
  o.noise_m = 0.0;
  o.ex = [](double t) { return 0.5 * std::sin(2.0 * M_PI * t / 2.0); };
  EXPECT_TRUE(std::isnan(periodOf(o, 3.0)));
  EXPECT_NEAR(periodOf(o, 5.0), 2.0, 1.0 / kRateHz);
  // An empty segment: NaN like every point metric.
  const auto empty = computeMetrics(hoverFlight(o, 5.0).samples(), {{"none", 7.0, 8.0}}, {}, kRateHz).at(1).m;
  EXPECT_TRUE(std::isnan(empty["period"]));
  EXPECT_TRUE(std::isnan(empty["ptp_x"]));
  EXPECT_TRUE(std::isnan(empty["mean_speed"]));
}

// ---------------------------------------------------------------------------------------------
// Segments

TEST(MetricsSegments, TwoOffsetsGiveTheirOwnValuesAndWholeCoversAll) {
  // Given offset d1 (|d1| = 0.5) before t = 5 s and d2 = (0, 0, -1.2) from t = 5 s on
  const Eigen::Vector3d d1(0.3, -0.4, 0.0), d2(0.0, 0.0, -1.2);
  const Flight f = sampleFlight([&](double t) { return onLine(t, t < 5.0 ? d1 : d2); }, 10.0, 250.0);
  const std::vector<Eigen::Vector3d> path = {kLineStart_W, kLineStart_W + 20.0 * kLineDir_W};
  const std::vector<MetricSegment> segments = {{"first", 0.0, 5.0}, {"second", 5.0, 10.0}};

  const auto out = computeMetrics(f.samples(), segments, path, kRateHz);

  // Then each segment sees its own offset and "whole" weighs both by their sample counts: the
  // grid point t = 10 s is in "whole" but not in "second" = [5, 10).
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].segment, "whole");
  EXPECT_EQ(out[1].segment, "first");
  EXPECT_EQ(out[2].segment, "second");
  const Metrics &whole = out[0].m, &first = out[1].m, &second = out[2].m;
  EXPECT_EQ(first["samples"], 250u);
  EXPECT_EQ(second["samples"], 250u);
  EXPECT_EQ(whole["samples"], 501u);
  EXPECT_NEAR(first["euclidean"], 0.5, 1e-12);
  EXPECT_NEAR(first["mae"], 0.7, 1e-12);
  EXPECT_NEAR(first["contour"], 0.5, 1e-12);
  EXPECT_NEAR(second["euclidean"], 1.2, 1e-12);
  EXPECT_NEAR(second["mae"], 1.2, 1e-12);
  EXPECT_NEAR(second["contour"], 1.2, 1e-12);
  EXPECT_NEAR(second["std"], 0.0, 1e-12);
  EXPECT_NEAR(first["duration"], 5.0, 1e-12);
  EXPECT_NEAR(second["duration"], 5.0, 1e-12);

  const double p = 250.0 / 501.0;  // share of samples at 0.5 m
  EXPECT_NEAR(whole["euclidean"], p * 0.5 + (1 - p) * 1.2, 1e-12);
  EXPECT_NEAR(whole["rmse"], std::sqrt(p * 0.25 + (1 - p) * 1.44), 1e-12);
  EXPECT_NEAR(whole["std"], std::sqrt(p * (1 - p)) * 0.7, 1e-12);  // two values 0.7 apart
  EXPECT_NEAR(whole["max_deviation"], 1.2, 1e-12);
}

TEST(MetricsSegments, EmptySegmentIsNaNWithZeroSamples) {
  const Flight f = sampleFlight([&](double t) { return onLine(t, Eigen::Vector3d(0.3, -0.4, 0.0)); }, 10.0, 250.0);
  const std::vector<Eigen::Vector3d> path = {kLineStart_W, kLineStart_W + 20.0 * kLineDir_W};
  // After the end of the run, and between two grid points (3.00 and 3.02 s) inside it.
  const std::vector<MetricSegment> segments = {{"after", 20.0, 30.0}, {"gap", 3.001, 3.002}};

  const auto out = computeMetrics(f.samples(), segments, path, kRateHz);

  ASSERT_EQ(out.size(), 3u);
  for (std::size_t k = 1; k < out.size(); ++k) {
    const Metrics& m = out[k].m;
    EXPECT_EQ(m["samples"], 0u) << out[k].segment;
    for (const MetricDefinition& d : metricDefinitions()) {
      if (d.name == "duration" || d.name == "samples") continue;
      EXPECT_TRUE(std::isnan(metricValue(m, d.name))) << out[k].segment << " " << d.name << " = "
                                                       << metricValue(m, d.name);
    }
  }
  EXPECT_EQ(out[1].m["duration"], 0.0);  // nothing of it was flown
  EXPECT_NEAR(out[2].m["duration"], 0.001, 1e-12);
  EXPECT_NEAR(out[0].m["euclidean"], 0.5, 1e-12);
}

TEST(MetricsSegments, NoSamplesAtAllIsNaNNotACrash) {
  const Flight f;
  const auto out = computeMetrics(f.samples(), {{"a", 0.0, 1.0}}, {}, kRateHz);
  ASSERT_EQ(out.size(), 2u);
  for (const SegmentMetrics& s : out) {
    EXPECT_EQ(s.m["samples"], 0u);
    EXPECT_TRUE(std::isnan(s.m["euclidean"]));
    EXPECT_TRUE(std::isnan(s.m["max_speed"]));
    EXPECT_EQ(s.m["duration"], 0.0);
  }
}

TEST(MetricsSegments, NonFiniteTailOfADivergedRunIsDropped) {
  // Given a run whose last recorded state is NaN (status diverged)
  Flight f = sampleFlight([&](double t) { return onLine(t, Eigen::Vector3d(0.3, -0.4, 0.0)); }, 4.0, 250.0);
  Truth bad = onLine(4.004, Eigen::Vector3d(0.3, -0.4, 0.0));
  bad.p_W.x() = std::nan("");
  f.push(4.004, bad);

  const Metrics m = computeMetrics(f.samples(), {}, {kLineStart_W, kLineStart_W + 20.0 * kLineDir_W}, kRateHz).at(0).m;

  // Then the metrics cover the finite samples only
  EXPECT_NEAR(m["euclidean"], 0.5, 1e-12);
  EXPECT_NEAR(m["contour"], 0.5, 1e-12);
  EXPECT_NEAR(m["duration"], 4.0, 1e-12);
  EXPECT_EQ(m["samples"], 201u);
}

// ---------------------------------------------------------------------------------------------
// Sampling

TEST(MetricsSampling, IndependentOfInputTickRate) {
  // Given the same analytic flight (a curved reference, a varying offset, a varying tilt) recorded
  // at 250 Hz, 500 Hz and 275 Hz (the 50 Hz grid falls between 275 Hz ticks every other point)
  auto truth = [](double t) {
    Truth x;
    x.p_ref_W = Eigen::Vector3d(3.0 * t, 4.0 * std::sin(0.4 * t), 10.0 + 0.2 * t);
    const Eigen::Vector3d e(0.5 * std::sin(1.3 * t), 0.3 * std::cos(0.7 * t) - 0.1, 0.2 * std::sin(2.1 * t + 1.0));
    const Eigen::Vector3d de(0.65 * std::cos(1.3 * t), -0.21 * std::sin(0.7 * t), 0.42 * std::cos(2.1 * t + 1.0));
    x.p_W = x.p_ref_W + e;
    x.v_W = Eigen::Vector3d(3.0, 1.6 * std::cos(0.4 * t), 0.2) + de;
    x.tilt_deg = 15.0 + 10.0 * std::sin(0.9 * t);
    return x;
  };
  std::vector<Eigen::Vector3d> path;
  for (int k = 0; k <= 2000; ++k) path.push_back(truth(0.005 * k).p_ref_W);
  const std::vector<MetricSegment> segments = {{"a", 0.0, 4.0}, {"b", 4.0, 10.0}};

  const auto ref = computeMetrics(sampleFlight(truth, 10.0, 250.0).samples(), segments, path, kRateHz);
  for (double tick_hz : {500.0, 275.0}) {
    const auto out = computeMetrics(sampleFlight(truth, 10.0, tick_hz).samples(), segments, path, kRateHz);
    ASSERT_EQ(out.size(), ref.size());
    for (std::size_t s = 0; s < out.size(); ++s) {
      for (const MetricDefinition& d : metricDefinitions()) {
        // Linear interpolation between 275 Hz ticks errs by dt^2 / 8 |x''|: <= 2e-6 m for positions
        // (|x''| <~ 1 m/s^2), 1.3e-5 deg for the tilt (|tilt''| = 8 deg/s^2); the acceleration
        // differences the velocity error over 0.04 s (6e-6 m/s^2 seen). 1e-4 covers all of them.
        // A metric undefined at one rate (NaN, e.g. the period of fewer than 2 cycles) is at all.
        const double tol = 1e-4;
        const double got = metricValue(out[s].m, d.name), want = metricValue(ref[s].m, d.name);
        if (std::isnan(want) && std::isnan(got)) continue;
        EXPECT_NEAR(got, want, tol) << d.name << " of segment " << out[s].segment << " at " << tick_hz << " Hz vs 250 Hz";
      }
    }
  }
}

TEST(MetricsSampling, ShortTickAndRepeatedTimeDoNotSpikeTheAcceleration) {
  // Given v = (t, 0, 0) (1 m/s^2), a repeated time stamp at t = 2 s and, at the end, a last tick
  // only 50 ns long carrying a velocity step of 1 mm/s (raw differencing: 2e4 m/s^2)
  Flight f;
  auto at = [](double t, double dv) {
    Truth x;
    x.p_W = Eigen::Vector3d(0.5 * t * t, 0.0, 10.0);
    x.p_ref_W = x.p_W;
    x.v_W = Eigen::Vector3d(t + dv, 0.0, 0.0);
    return x;
  };
  for (int k = 0; k < 1000; ++k) {
    f.push(k / 250.0, at(k / 250.0, 0.0));
    if (k == 500) f.push(k / 250.0, at(k / 250.0, 0.0));
  }
  f.push(4.0 - 5e-8, at(4.0 - 5e-8, 0.0));
  f.push(4.0, at(4.0, 1e-3));

  const Metrics m = computeMetrics(f.samples(), {}, {}, kRateHz).at(0).m;

  // Then the acceleration is the mean over one grid step at the end, (0.02 + 0.001) / 0.02 m/s^2
  EXPECT_NEAR(m["max_accel"], 1.05, 1e-9);
  EXPECT_EQ(m["samples"], 201u);
}

// ---------------------------------------------------------------------------------------------
// Identities and bounds

TEST(MetricsIdentities, RmseStdEuclideanAndMaeBoundsOnRandomFlights) {
  // rmse^2 = euclidean^2 + std^2 (population std), and |e|_2 <= |e|_1 <= sqrt(3) |e|_2 at every
  // sample, so euclidean <= mae <= sqrt(3) euclidean: no single error signal has an MAE four
  // times its Euclidean error, as the paper's Table II has.
  std::mt19937 rng(20240607);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Vector3d amp(n01(rng), n01(rng), n01(rng)), bias(n01(rng), n01(rng), n01(rng));
    const double w = 0.5 + std::abs(n01(rng));
    const Flight f = sampleFlight(
        [&](double t) {
          Truth x;
          x.p_ref_W = Eigen::Vector3d(t, 0.0, 10.0);
          x.p_W = x.p_ref_W + bias + amp * std::sin(w * t);
          return x;
        },
        8.0, 250.0);
    const Metrics m = computeMetrics(f.samples(), {}, {}, kRateHz).at(0).m;
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_NEAR(m["rmse"] * m["rmse"], m["euclidean"] * m["euclidean"] + m["std"] * m["std"], 1e-12);
    EXPECT_GE(m["mae"], m["euclidean"] - 1e-12);
    EXPECT_LE(m["mae"], std::sqrt(3.0) * m["euclidean"] + 1e-12);
  }
}

TEST(MetricsPolylineDistance, ExactAgainstBruteForceOnRandomPaths) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    // A random walk of 3000 points (repeated points included) and queries near and far from it.
    std::vector<Eigen::Vector3d> poly = {Eigen::Vector3d::Zero()};
    for (int k = 0; k < 3000; ++k) {
      const Eigen::Vector3d step = k % 500 == 7 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      poly.push_back(poly.back() + step);
    }
    const PolylineDistance distance(poly);
    for (int q = 0; q < 300; ++q) {
      const Eigen::Vector3d p = poly[rng() % poly.size()] + (q % 10 == 0 ? 50.0 : 1.0) * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      EXPECT_NEAR(distance(p), bruteForceDistance(poly, p), 1e-12)
          << "trial " << trial << " query (" << p.transpose() << ")";
    }
  }
}

TEST(MetricsPolylineDistance, SinglePointAndNonFiniteQuery) {
  const PolylineDistance distance({Eigen::Vector3d(1.0, 2.0, 3.0)});
  EXPECT_NEAR(distance(Eigen::Vector3d(4.0, 6.0, 3.0)), 5.0, 1e-15);
  EXPECT_TRUE(std::isnan(distance(Eigen::Vector3d(std::nan(""), 0.0, 0.0))));
}

// ---------------------------------------------------------------------------------------------
// Names and errors

TEST(MetricsNames, EveryDefinitionReadsItsOwnValue) {
  Metrics m;
  const auto& defs = reportedMetricDefinitions();
  ASSERT_EQ(m.values.size(), defs.size());
  for (std::size_t k = 0; k < defs.size(); ++k) setMetricValue(m, defs[k].name, static_cast<double>(k + 1));
  for (std::size_t k = 0; k < defs.size(); ++k) {
    EXPECT_EQ(metricValue(m, defs[k].name), static_cast<double>(k + 1)) << defs[k].name;
    EXPECT_EQ(metricIndex(defs[k].name), k) << defs[k].name;
    EXPECT_FALSE(defs[k].definition.empty()) << defs[k].name;
  }
  // The first fifteen keep the row order of the files written before the registry.
  const std::vector<std::string> first = {"euclidean", "rmse", "mae", "std", "contour", "max_deviation",
                                          "max_speed", "max_accel", "max_tilt_deg", "duration", "samples",
                                          "mae_x", "mae_y", "mae_z", "max_tangential_accel"};
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(metricDefinitions().at(k).name, first[k]);
  EXPECT_EQ(defs[4].name, "contour");
  EXPECT_EQ(defs[7].unit, "m/s^2");
}

TEST(Metrics, MaxErrorIsThePeakOfTheTimeIndexedError) {
  // Given a flight whose error grows linearly, |e(t)| = 0.1 t m, for 10 s, then back to 0.5 m
  const Flight f = sampleFlight(
      [](double t) {
        Truth x;
        x.p_W = Eigen::Vector3d(0.0, 0.0, 10.0) + (t <= 8.0 ? 0.1 * t : 0.5) * Eigen::Vector3d(0.6, 0.8, 0.0);
        x.p_ref_W = Eigen::Vector3d(0.0, 0.0, 10.0);
        return x;
      },
      10.0, 250.0);
  const auto out = computeMetrics(f.samples(), {{"early", 0.0, 4.0}}, {}, kRateHz);
  // Then max_error is the peak 0.8 m at t = 8 s over the whole flight, 0.1 * (4 - 1/50) m on [0, 4)
  EXPECT_NEAR(out.at(0).m["max_error"], 0.8, 1e-12);
  EXPECT_NEAR(out.at(1).m["max_error"], 0.1 * (4.0 - 1.0 / kRateHz), 1e-12);
  EXPECT_LE(out.at(0).m["euclidean"], out.at(0).m["max_error"]);
  EXPECT_TRUE(std::isnan(out.at(0).m["est_max_error"]));  // not measured: no estimate given
}

TEST(MetricsNames, DocsTableIsTheRegistry) {
  // docs/metrics.md holds the registry's table between its two markers, as `y6sim metrics` prints it
  std::ifstream in(test::sourcePath("docs/metrics.md"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::string begin = "<!-- metric table: the output of `y6sim metrics` -->\n", end = "<!-- end of the metric table -->";
  const auto a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), metricTableMarkdown())
      << "regenerate docs/metrics.md's table with `y6sim metrics`";
}

TEST(MetricsNames, FlagsAreConsistent) {
  for (const MetricDefinition& d : reportedMetricDefinitions()) {
    // what the gate judges and the summary shows is an error (lower is better) with a point value
    if (d.uses & (kGated | kSummary)) {
      EXPECT_TRUE(d.lower_is_better) << d.name;
    }
    // kPeriod folds e_W itself (the axis is chosen by the peak-to-peak): no point value either
    const bool point = d.reduction != Reduction::kDuration && d.reduction != Reduction::kCount &&
                       d.reduction != Reduction::kPeriod;
    if (d.estimate_of.empty()) {
      EXPECT_EQ(point, d.of != nullptr) << d.name;
    } else {
      EXPECT_EQ(d.uses, 0u) << d.name;  // est_ metrics are reported only
    }
  }
  EXPECT_EQ(metricNamesWith(kGated), (std::vector<std::string>{"rmse", "max_deviation"}));
  EXPECT_EQ(metricNamesWith(kSummary).size(), 6u);
}

TEST(MetricsErrors, MessagesNameTheProblem) {
  const Flight good = sampleFlight([&](double t) { return onLine(t, Eigen::Vector3d::Zero()); }, 1.0, 250.0);
  auto messageOf = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  std::string keys;
  for (const MetricDefinition& d : reportedMetricDefinitions()) keys += " " + d.name;
  EXPECT_EQ(messageOf([&] { metricValue(Metrics{}, "euclidian"); }),
            "metricValue: unknown metric 'euclidian', expected one of" + keys);
  EXPECT_THAT(keys, HasSubstr(" euclidean rmse mae std contour max_deviation max_speed"));
  EXPECT_EQ(messageOf([&] { computeMetrics(good.samples(), {}, {}, 0.0); }),
            "computeMetrics: sample_rate_hz must be finite and > 0, got 0");

  Flight short_v = good;
  short_v.v_W.pop_back();
  EXPECT_EQ(messageOf([&] { computeMetrics(short_v.samples(), {}, {}, kRateHz); }),
            "computeMetrics: v_W has 250 samples but t_s has 251; all sample vectors must have the same length");

  Flight back = good;
  back.t_s[7] = 0.01;
  EXPECT_EQ(messageOf([&] { computeMetrics(back.samples(), {}, {}, kRateHz); }),
            "computeMetrics: t_s[7] = 0.01 s is less than t_s[6] = 0.024 s; sample times must not decrease");

  EXPECT_THAT(messageOf([&] { computeMetrics(good.samples(), {{"zigzag", 5.0, 4.0}}, {}, kRateHz); }),
              HasSubstr("segment 0 'zigzag' ends at 4 s before it starts at 5 s"));
  EXPECT_THAT(messageOf([&] { PolylineDistance({}); }), HasSubstr("no points"));
}

}  // namespace
}  // namespace y6sim
