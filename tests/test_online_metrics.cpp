// OnlineMetrics against computeMetrics: the same numbers, to the last bit, on a closed-loop
// flight of the paper and on sample sequences with the awkward cases (repeated times, a short
// last tick, a non-finite tail, empty and partial segments, a single sample).
#include <gtest/gtest.h>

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

TEST(OnlineMetrics, BitIdenticalOnRepeatedTimesShortLastTickAndPartialSegments) {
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
  // Then online and stored metrics agree to the last bit, with and without a path
  expectIdentical(computeMetrics(s.view(), segments, path, 50.0), online(s, segments, path, 50.0));
  expectIdentical(computeMetrics(s.view(), segments, {}, 50.0), online(s, segments, {}, 50.0));
  // And at a grid rate that does not divide the tick rate
  expectIdentical(computeMetrics(s.view(), segments, path, 33.0), online(s, segments, path, 33.0));
}

TEST(OnlineMetrics, NonFiniteTailSingleSampleAndNoSampleMatchComputeMetrics) {
  Samples s;
  for (int k = 0; k <= 100; ++k) {
    const double t = k / 250.0;
    s.push(t, Eigen::Vector3d(t, 0, 10), Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(1, 0, 0), 1.0);
  }
  s.push(0.404, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()), Eigen::Vector3d::Zero(),
         Eigen::Vector3d::Zero(), 1.0);
  s.push(0.408, Eigen::Vector3d(5, 5, 5), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0);
  const std::vector<MetricSegment> seg = {{"x", 0.1, 0.3}};
  expectIdentical(computeMetrics(s.view(), seg, {}, 50.0), online(s, seg, {}, 50.0));
  Samples one;
  one.push(3.0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 2), Eigen::Vector3d(0, 0, 1), 5.0);
  expectIdentical(computeMetrics(one.view(), seg, {}, 50.0), online(one, seg, {}, 50.0));
  expectIdentical(computeMetrics(Samples{}.view(), seg, {}, 50.0), online(Samples{}, seg, {}, 50.0));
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
