// OnlineMetrics (the registry's reductions, point by point) against the stored ticks of a
// closed-loop flight of the paper (bit for bit: the simulation feeds what it stores), and against
// a direct reference written here from docs/metrics.md's definitions (resample to the grid, then
// plain loops: two-pass standard deviation, brute-force path distance) on sample sequences with
// the awkward cases (repeated times, a short last tick, a non-finite tail, empty and partial
// segments, a single sample).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/metrics.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

struct Samples {
  std::vector<double> t_s, tilt_deg;
  std::vector<Eigen::Vector3d> p_W, p_ref_W, v_W;
  void push(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& r, const Eigen::Vector3d& v, double tilt) {
    t_s.push_back(t);
    p_W.push_back(p);
    p_ref_W.push_back(r);
    v_W.push_back(v);
    tilt_deg.push_back(tilt);
  }
  FlightSamples view() const { return {t_s, p_W, p_ref_W, v_W, tilt_deg}; }
};

/// Every metric of every segment equal (NaN equal to NaN), naming the first that differs.
void expectIdentical(const std::vector<SegmentMetrics>& a, const std::vector<SegmentMetrics>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].segment, b[i].segment);
    for (const MetricDefinition& d : metricDefinitions()) {
      const double x = metricValue(a[i].m, d.name), y = metricValue(b[i].m, d.name);
      if (std::isnan(x) && std::isnan(y)) continue;
      EXPECT_EQ(x, y) << a[i].segment << " " << d.name << ": computeMetrics " << x << ", online " << y
                      << " (difference " << x - y << ")";
    }
  }
}

std::vector<SegmentMetrics> online(const Samples& s, const std::vector<MetricSegment>& segments,
                                   const std::vector<Eigen::Vector3d>& path, double rate_hz) {
  OnlineMetrics m(segments, path, rate_hz);
  for (std::size_t i = 0; i < s.t_s.size(); ++i) m.add(s.t_s[i], s.p_W[i], s.p_ref_W[i], s.v_W[i], s.tilt_deg[i]);
  return m.result();
}

/// The metrics of docs/metrics.md computed directly, independently of the registry: the grid
/// t_j = t_0 + j / rate up to the last finite sample, linear interpolation, central differences
/// (one-sided at the ends), then means, maxima and a two-pass standard deviation per segment.
std::vector<SegmentMetrics> reference(const Samples& s, const std::vector<MetricSegment>& segments,
                                      const std::vector<Eigen::Vector3d>& path, double rate_hz) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
  while (n < s.t_s.size() && std::isfinite(s.t_s[n]) && s.p_W[n].allFinite() && s.v_W[n].allFinite()) ++n;
  std::vector<double> t, contour, speed, tilt;
  std::vector<Eigen::Vector3d> e, v;
  if (n > 0) {
    const double t0 = s.t_s[0], t1 = s.t_s[n - 1];
    for (std::size_t j = 0;; ++j) {
      const double tj = t0 + static_cast<double>(j) / rate_hz;
      if (tj > t1 + 1e-9 / rate_hz) break;
      const double q = std::min(tj, t1);
      std::size_t i = 0;
      while (i + 1 < n && s.t_s[i + 1] <= q) ++i;
      const std::size_t i1 = i + 1 < n ? i + 1 : i;
      const double w = i1 != i ? (q - s.t_s[i]) / (s.t_s[i1] - s.t_s[i]) : 0.0;
      const Eigen::Vector3d p = (1 - w) * s.p_W[i] + w * s.p_W[i1];
      t.push_back(tj);
      e.push_back(p - ((1 - w) * s.p_ref_W[i] + w * s.p_ref_W[i1]));
      v.push_back((1 - w) * s.v_W[i] + w * s.v_W[i1]);
      speed.push_back(v.back().norm());
      tilt.push_back((1 - w) * s.tilt_deg[i] + w * s.tilt_deg[i1]);
      double best = path.empty() ? nan : std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k + 1 < path.size(); ++k) {
        const Eigen::Vector3d d = path[k + 1] - path[k];
        const double u = std::clamp((p - path[k]).dot(d) / d.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (path[k] + u * d - p).norm());
      }
      contour.push_back(best);
    }
  }
  const std::size_t g = t.size();
  std::vector<double> accel(g, nan), tangential(g, nan);
  for (std::size_t j = 0; g >= 2 && j < g; ++j) {
    const std::size_t lo = j == 0 ? 0 : j - 1, hi = j + 1 < g ? j + 1 : j;
    const double h = static_cast<double>(hi - lo) / rate_hz;
    accel[j] = (v[hi] - v[lo]).norm() / h;
    tangential[j] = std::abs(v[hi].norm() - v[lo].norm()) / h;
  }
  auto over = [&](double a, double b, double duration) {
    Metrics m;
    std::vector<std::size_t> js;
    for (std::size_t j = 0; j < g; ++j)
      if (t[j] >= a && t[j] < b) js.push_back(j);
    const double c = static_cast<double>(js.size());
    auto mean = [&](auto f) {
      double sum = 0;
      for (std::size_t j : js) sum += f(j);
      return js.empty() ? nan : sum / c;
    };
    auto max = [&](const std::vector<double>& x) {
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t j : js) best = std::isnan(x[j]) || std::isnan(best) ? nan : std::max(best, x[j]);
      return js.empty() ? nan : best;
    };
    const double euclid = mean([&](std::size_t j) { return e[j].norm(); });
    setMetricValue(m, "euclidean", euclid);
    setMetricValue(m, "rmse", std::sqrt(mean([&](std::size_t j) { return e[j].squaredNorm(); })));
    setMetricValue(m, "mae", mean([&](std::size_t j) { return std::abs(e[j].x()) + std::abs(e[j].y()) + std::abs(e[j].z()); }));
    setMetricValue(m, "std", std::sqrt(mean([&](std::size_t j) { return std::pow(e[j].norm() - euclid, 2); })));
    setMetricValue(m, "contour", mean([&](std::size_t j) { return contour[j]; }));
    setMetricValue(m, "max_deviation", max(contour));
    setMetricValue(m, "max_speed", max(speed));
    setMetricValue(m, "max_accel", max(accel));
    setMetricValue(m, "max_tilt_deg", max(tilt));
    setMetricValue(m, "duration", duration);
    setMetricValue(m, "samples", c);
    setMetricValue(m, "mae_x", mean([&](std::size_t j) { return std::abs(e[j].x()); }));
    setMetricValue(m, "mae_y", mean([&](std::size_t j) { return std::abs(e[j].y()); }));
    setMetricValue(m, "mae_z", mean([&](std::size_t j) { return std::abs(e[j].z()); }));
    setMetricValue(m, "max_tangential_accel", max(tangential));
    return m;
  };
  const double t0 = n ? s.t_s[0] : 0.0, t1 = n ? s.t_s[n - 1] : 0.0;
  std::vector<SegmentMetrics> out = {{"whole", over(-1e300, 1e300, n ? t1 - t0 : 0.0)}};
  for (const MetricSegment& sg : segments)
    out.push_back({sg.name, over(sg.t_start_s, sg.t_end_s,
                                 n ? std::max(0.0, std::min(sg.t_end_s, t1) - std::max(sg.t_start_s, t0)) : 0.0)});
  return out;
}

/// The metrics the reference computes (a metric added later is pinned by its own test).
const std::vector<std::string> kReferenceMetrics = {
    "euclidean", "rmse", "mae", "std", "contour", "max_deviation", "max_speed", "max_accel", "max_tilt_deg",
    "duration", "samples", "mae_x", "mae_y", "mae_z", "max_tangential_accel"};

/// Every metric of the reference, to 1e-12 relative (NaN where the reference is NaN).
void expectAsReference(const std::vector<SegmentMetrics>& ref, const std::vector<SegmentMetrics>& got) {
  ASSERT_EQ(ref.size(), got.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_EQ(ref[i].segment, got[i].segment);
    for (const std::string& name : kReferenceMetrics) {
      const MetricDefinition& d = reportedMetricDefinitions().at(metricIndex(name));
      const double x = metricValue(ref[i].m, d.name), y = metricValue(got[i].m, d.name);
      if (std::isnan(x)) {
        EXPECT_TRUE(std::isnan(y)) << ref[i].segment << " " << d.name << ": reference NaN, online " << y;
        continue;
      }
      EXPECT_NEAR(y, x, 1e-12 * std::max(1.0, std::abs(x))) << ref[i].segment << " " << d.name;
    }
  }
}

TEST(OnlineMetrics, BitIdenticalToComputeMetricsOnAPaperFlight) {
  // Given the zigzag_line flight of ann_pd (seed 1) with the truth of every tick kept, and the
  // batch's metric setup (segments, 5 cm path polyline, 50 Hz grid, from metrics_start_s)
  const Scenario sc = loadScenario(test::sourcePath("scenarios/zigzag_line.yaml"));
  SimulationSetup s = setupFor(sc, "ann_pd", 1);
  s.rates.log_hz = 0.0;
  s.record_truth = true;
  MetricsSetup ms;
  ms.segments = s.trajectory->segments();
  ms.path_polyline = s.trajectory->pathPolyline(0.05);
  ms.sample_rate_hz = sc.metrics_rate_hz;
  ms.start_s = sc.metrics_start_s;
  s.metrics = ms;
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  // When computeMetrics reads the stored ticks from metrics_start_s on
  Samples tail;
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    if (r.t_s[i] >= ms.start_s - 1e-9) tail.push(r.t_s[i], r.p_W[i], r.p_ref_W[i], r.v_W[i], r.tilt_deg[i]);
  }
  ASSERT_GT(tail.t_s.size(), 5000u);
  std::vector<MetricSegment> segments;
  for (const auto& seg : ms.segments) segments.push_back({seg.name, seg.t_start_s, seg.t_end_s});
  const auto stored = computeMetrics(tail.view(), segments, ms.path_polyline, ms.sample_rate_hz);
  // Then the metrics computed online during the flight are the same to the last bit
  expectIdentical(stored, r.metrics);
  EXPECT_GT(r.metrics.at(0).m["samples"], 1500u);
}

TEST(OnlineMetrics, AsTheReferenceOnRepeatedTimesShortLastTickAndPartialSegments) {
  // Given 250 Hz ticks with a repeated time, a jump in the values at it, a short last tick, and
  // segments that are empty, partial or beyond the run
  Samples s;
  for (int k = 0; k <= 500; ++k) {
    const double t = k / 250.0;
    const Eigen::Vector3d p(std::sin(t), 0.3 * t, 10.0 + 0.1 * std::cos(3.0 * t));
    s.push(t, p, Eigen::Vector3d(0.9 * std::sin(t), 0.3 * t, 10.0), Eigen::Vector3d(std::cos(t), 0.3, 0.0), 2.0 + t);
    if (k == 137) s.push(t, p + Eigen::Vector3d(0.05, 0, 0), p, Eigen::Vector3d(0.5, 0.1, 0.0), 7.0);
  }
  s.push(2.0013, Eigen::Vector3d(1, 1, 10), Eigen::Vector3d(1, 0.6, 10), Eigen::Vector3d(0, 0.3, 0), 4.0);
  const std::vector<MetricSegment> segments = {
      {"a", 0.0, 0.5}, {"empty", 0.7, 0.7}, {"b", 0.43, 1.91}, {"late", 1.99, 5.0}, {"after", 3.0, 4.0}};
  const std::vector<Eigen::Vector3d> path = {{0, 0, 10}, {1, 0.6, 10}, {0.5, 1.2, 10}};
  // Then the online metrics are the reference's, with and without a path
  expectAsReference(reference(s, segments, path, 50.0), online(s, segments, path, 50.0));
  expectAsReference(reference(s, segments, {}, 50.0), online(s, segments, {}, 50.0));
  // And at a grid rate that does not divide the tick rate
  expectAsReference(reference(s, segments, path, 33.0), online(s, segments, path, 33.0));
}

TEST(OnlineMetrics, NonFiniteTailSingleSampleAndNoSampleAsTheReference) {
  Samples s;
  for (int k = 0; k <= 100; ++k) {
    const double t = k / 250.0;
    s.push(t, Eigen::Vector3d(t, 0, 10), Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(1, 0, 0), 1.0);
  }
  s.push(0.404, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()), Eigen::Vector3d::Zero(),
         Eigen::Vector3d::Zero(), 1.0);
  s.push(0.408, Eigen::Vector3d(5, 5, 5), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0);
  const std::vector<MetricSegment> seg = {{"x", 0.1, 0.3}};
  expectAsReference(reference(s, seg, {}, 50.0), online(s, seg, {}, 50.0));
  Samples one;
  one.push(3.0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 2), Eigen::Vector3d(0, 0, 1), 5.0);
  expectAsReference(reference(one, seg, {}, 50.0), online(one, seg, {}, 50.0));
  expectAsReference(reference(Samples{}, seg, {}, 50.0), online(Samples{}, seg, {}, 50.0));
}

TEST(OnlineMetrics, RejectsDecreasingTimesAndBadSetup) {
  OnlineMetrics m({}, {}, 50.0);
  m.add(1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
  try {
    m.add(0.5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "OnlineMetrics: sample at t = 0.5 s is before the previous one at 1 s; sample times must not decrease");
  }
  EXPECT_THROW(OnlineMetrics({}, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(OnlineMetrics({{"z", 2.0, 1.0}}, {}, 50.0), std::invalid_argument);
}

}  // namespace
}  // namespace y6sim
