// Tracking metrics of a run (docs/metrics.md), for the whole run and per named segment, from
// the truth state.
//
// Inputs: the truth samples of a run (time t (s), position p_W and reference p_ref_W (m),
// velocity v_W (m/s), tilt (deg), normally the inner-tick vectors of `RunResult`), the named
// time segments of the reference, the reference path as a polyline (m) and the metric sample
// rate (Hz). Output: one `Metrics` per segment, "whole" first. Plain data in, data out; no
// dependency on the simulation or the trajectory types.
//
// Sampling: every metric is computed on a fixed-rate grid t_j = t_0 + j / sample_rate_hz
// (t_0 the first sample time, up to the last sample time), with p, p_ref, v and tilt linearly
// interpolated between the input samples, so that results do not depend on the input tick rate
// and every sample carries the same weight in time. A segment holds the grid points with
// t_start_s <= t_j < t_end_s. The acceleration is the central difference of the interpolated
// truth velocity between the neighbouring grid points, (v_{j+1} - v_{j-1}) / (2 / rate)
// (one-sided at the two ends of the run), so a velocity kink at a zero-order-hold tick or a very
// short last tick cannot create a spike. Only the leading run of finite samples is used (a
// diverged run's last, non-finite state is dropped). docs/metrics.md has the definitions and
// how they map to the paper's table columns.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace y6sim {

class PolylineDistance;

/// A named time interval of the reference: grid points with t_start_s <= t < t_end_s.
struct MetricSegment {
  std::string name;
  double t_start_s = 0.0;  ///< first time included (s)
  double t_end_s = 0.0;    ///< first time excluded (s)
};

/// Views of the truth samples of one run; all vectors have the same length, t_s non-decreasing.
/// The referenced vectors must outlive the call (e.g. bind to a `RunResult`'s members).
struct FlightSamples {
  const std::vector<double>& t_s;                ///< sample times (s)
  const std::vector<Eigen::Vector3d>& p_W;       ///< truth position (m)
  const std::vector<Eigen::Vector3d>& p_ref_W;   ///< reference position at the same times (m)
  const std::vector<Eigen::Vector3d>& v_W;       ///< truth velocity (m/s)
  const std::vector<double>& tilt_deg;           ///< angle between z_B and z_W (deg)
};

/// Metrics over the grid points of one segment; all NaN (and samples = 0) for an empty segment.
/// Time-indexed error e(t) = p(t) - p_ref(t).
struct Metrics {
  // Time-indexed errors
  double euclidean_m = 0.0;        ///< mean_t |e|_2 (m)
  double rmse_m = 0.0;             ///< sqrt(mean_t |e|_2^2) (m)
  double mae_m = 0.0;              ///< mean_t (|e_x| + |e_y| + |e_z|) (m)
  Eigen::Vector3d mae_axis_m = Eigen::Vector3d::Zero();  ///< mean_t |e_x|, |e_y|, |e_z| (m)
  double std_m = 0.0;              ///< population standard deviation over t of |e|_2 (m)
  // Path errors
  double contour_m = 0.0;          ///< mean_t distance from p(t) to the whole reference polyline (m)
  double max_deviation_m = 0.0;    ///< max_t of that distance (m)
  // Extremes
  double max_speed_m_s = 0.0;      ///< max_t |v| (m/s)
  double max_accel_m_s2 = 0.0;     ///< max_t |dv/dt|, central difference at the grid rate (m/s^2)
  double max_tangential_accel_m_s2 = 0.0;  ///< max_t |d|v|/dt|, the same central difference of |v| (m/s^2)
  double max_tilt_deg = 0.0;       ///< max_t tilt (deg)
  // Extent
  double duration_s = 0.0;         ///< flown time inside the segment (s): the overlap of
                                   ///< [t_start, t_end) with the run's sample span; 0 if none
  std::size_t samples = 0;         ///< grid points in the segment
  /// The error metrics (euclidean .. max_deviation, mae_x/y/z) on the estimate the controller
  /// saw instead of the truth (`est_` keys); NaN when not measured (setEstimateErrors).
  struct EstimateErrors {
    double euclidean_m = std::nan(""), rmse_m = std::nan(""), mae_m = std::nan(""), std_m = std::nan("");
    double contour_m = std::nan(""), max_deviation_m = std::nan("");
    Eigen::Vector3d mae_axis_m = Eigen::Vector3d::Constant(std::nan(""));
  } est;
};

/// Copies the error metrics of `on_estimate` (metrics computed with the estimate as p) into
/// `truth.est`.
void setEstimateErrors(Metrics& truth, const Metrics& on_estimate);

struct SegmentMetrics {
  std::string segment;  ///< "whole" or the segment's name
  Metrics m;
};

/// Metrics for the whole run (named "whole", first) and for each segment in the given order.
/// `path_polyline` is the whole reference path (contour is measured to all of it, not only to
/// the segment's part); empty: contour and max_deviation are NaN. No samples: every entry is
/// empty (NaN). Throws std::invalid_argument for vectors of different lengths, decreasing
/// times, a rate that is not finite and > 0, or a segment with t_end_s < t_start_s.
std::vector<SegmentMetrics> computeMetrics(const FlightSamples& flight, const std::vector<MetricSegment>& segments,
                                           const std::vector<Eigen::Vector3d>& path_polyline,
                                           double sample_rate_hz);

/// `computeMetrics` fed one truth sample at a time (normally at every inner tick), with memory
/// that does not grow with the flight: the fixed-rate grid is produced as the samples arrive
/// (each grid point interpolated between the two samples around it, as computeMetrics does), and
/// each grid point is folded into running sums and maxima of the segments holding it as soon as
/// its central-difference acceleration is known (one grid point later). The arithmetic is the
/// same, operation for operation, as computeMetrics on the stored samples, so the results are
/// identical to the last bit (tests/test_metrics.cpp checks this on a closed-loop flight).
/// Only the leading run of finite samples counts: the first non-finite sample and all later ones
/// are ignored. Constant memory: the polyline's search tree, one accumulator per segment.
class OnlineMetrics {
 public:
  /// Throws std::invalid_argument as computeMetrics does for a bad rate or segment.
  OnlineMetrics(std::vector<MetricSegment> segments, const std::vector<Eigen::Vector3d>& path_polyline,
                double sample_rate_hz);

  /// Adds the truth at t_s: position and reference (m), velocity (m/s), tilt (deg). Throws
  /// std::invalid_argument when t_s is less than the previous sample's time.
  void add(double t_s, const Eigen::Vector3d& p_W, const Eigen::Vector3d& p_ref_W, const Eigen::Vector3d& v_W,
           double tilt_deg);

  /// The metrics of the samples added so far: "whole" first, then each segment in order.
  std::vector<SegmentMetrics> result() const;

 private:
  struct Sample {
    double t_s = 0.0;
    Eigen::Vector3d p_W, p_ref_W, v_W;
    double tilt_deg = 0.0;
  };
  /// One grid point waiting for its acceleration.
  struct GridPoint {
    double t_s = 0.0;
    Eigen::Vector3d e_W = Eigen::Vector3d::Zero();
    double contour_m = 0.0, speed_m_s = 0.0, tilt_deg = 0.0;
  };
  /// Both accelerations of one grid point.
  struct GridAccel {
    double accel_m_s2 = 0.0, tangential_m_s2 = 0.0;
  };
  /// Running sums and extremes of one segment (the first is "whole").
  struct Accumulator {
    std::size_t count = 0;
    double sum_norm = 0.0, sum_sq = 0.0, sum_l1 = 0.0, sum_contour = 0.0;
    Eigen::Vector3d sum_abs = Eigen::Vector3d::Zero();
    double mean_norm = 0.0, m2_norm = 0.0;  ///< Welford's running mean and squared deviations of |e|
    double max_contour = 0.0, max_speed = 0.0, max_accel = 0.0, max_tilt = 0.0, max_tangential = 0.0;
    bool first_accel_nan = false;           ///< the segment's first point has no acceleration
  };

  void emitGridPoint(const Sample& a, const Sample& b, double t_query);
  void fold(const GridPoint& g, const GridAccel& a);
  void finish();

  std::vector<MetricSegment> segments_;
  std::shared_ptr<const PolylineDistance> distance_;  ///< null without a path
  double rate_hz_ = 1.0;
  bool stopped_ = false;      ///< a non-finite sample arrived
  bool have_sample_ = false;
  double t_first_s_ = 0.0;
  Sample last_;               ///< the latest sample
  std::size_t next_j_ = 0;    ///< index of the next grid point to produce
  // The newest grid point waits for the next one: its acceleration is a central difference.
  bool has_pending_ = false;
  GridPoint pending_;
  Eigen::Vector3d pending_v_W_ = Eigen::Vector3d::Zero();
  bool has_before_ = false;                               ///< a grid point precedes the pending one
  Eigen::Vector3d before_v_W_ = Eigen::Vector3d::Zero();  ///< its velocity (m/s)
  std::vector<Accumulator> acc_;  ///< whole, then one per segment
};

/// One metric for tables and JSON: its key, unit and one-line definition.
struct MetricDefinition {
  std::string name;        ///< key, e.g. "contour"
  std::string unit;        ///< e.g. "m", "m/s^2", "" for counts
  std::string definition;  ///< one line
};

/// The truth metrics in table order: euclidean, rmse, mae, std, contour, max_deviation,
/// max_speed, max_accel, max_tilt_deg, duration, samples, mae_x, mae_y, mae_z,
/// max_tangential_accel (the later ones appended so that older files keep their row order).
const std::vector<MetricDefinition>& metricDefinitions();
/// The error metrics on the estimate: est_euclidean, est_rmse, est_mae, est_std, est_contour,
/// est_max_deviation, est_mae_x, est_mae_y, est_mae_z (Metrics::est).
const std::vector<MetricDefinition>& estimateMetricDefinitions();
/// What the run JSONs and compare.csv report: metricDefinitions() then estimateMetricDefinitions().
const std::vector<MetricDefinition>& reportedMetricDefinitions();

/// The value of the metric with key `name` (samples as a double). Throws std::invalid_argument
/// naming the key and the valid keys when it is unknown.
double metricValue(const Metrics& m, const std::string& name);
/// Sets the metric with key `name` (reading a run JSON back); std::invalid_argument as
/// metricValue. Every key of metricDefinitions() must be settable (tests/test_run_file.cpp).
void setMetricValue(Metrics& m, const std::string& name, double value);

/// Exact distance from points to a polyline (m), in O(log M) per query for a query near the
/// path: a bounding-volume hierarchy of axis-aligned boxes over runs of consecutive polyline
/// segments, searched branch-and-bound (a box farther than the best distance found is skipped,
/// so the result is the exact minimum over all segments). One point: distance to that point.
class PolylineDistance {
 public:
  /// Throws std::invalid_argument for an empty or non-finite polyline.
  explicit PolylineDistance(std::vector<Eigen::Vector3d> polyline_W);
  /// Distance from p_W to the nearest point of the polyline (m); NaN if p_W is not finite.
  double operator()(const Eigen::Vector3d& p_W) const;

 private:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero();  ///< bounding box of the node's segments: min corner (m)
    Eigen::Vector3d hi = Eigen::Vector3d::Zero();  ///< max corner (m)
    std::size_t first = 0, last = 0; ///< segment indices [first, last) (segment i: points i, i+1)
    int left = -1, right = -1;       ///< child nodes; -1 for a leaf
  };
  int build(std::size_t first, std::size_t last);

  std::vector<Eigen::Vector3d> points_W_;  ///< polyline vertices (m); one point is doubled
  std::vector<Node> nodes_;                ///< nodes_[0] is the root
};

}  // namespace y6sim
