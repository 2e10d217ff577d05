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
#include <array>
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

/// The quantities of one grid point that every metric is computed from (the registry's inputs).
/// Time-indexed error e(t) = p(t) - p_ref(t).
struct MetricPoint {
  Eigen::Vector3d e_W = Eigen::Vector3d::Zero();  ///< p - p_ref (m)
  double contour_m = 0.0;        ///< distance from p to the whole reference polyline (m); NaN without a path
  double speed_m_s = 0.0;        ///< |v| (m/s)
  double accel_m_s2 = 0.0;       ///< |dv/dt|, central difference at the grid rate (m/s^2); NaN with one point
  double tangential_m_s2 = 0.0;  ///< |d|v|/dt|, the same difference of |v| (m/s^2); NaN with one point
  double tilt_deg = 0.0;         ///< angle between z_B and z_W (deg)
};

/// How a metric folds the grid points of a segment into one number (online, point by point).
enum class Reduction {
  kMean,           ///< mean over t of the point value
  kRootMean,       ///< square root of the mean over t of the point value
  kMax,            ///< maximum over t; NaN when the value is NaN at a point (no path, one point)
  kPopulationStd,  ///< population standard deviation over t (Welford's one-pass update)
  kDuration,       ///< flown time inside the segment (s); no point value
  kCount,          ///< number of grid points in the segment; no point value
  kRange,          ///< max over t minus min over t of the point value (peak-to-peak)
  /// Oscillation period (s) of e_W (folded from the point's e_W itself; no point value): the
  /// mean interval between successive maxima of the error component along the axis of the
  /// largest peak-to-peak, a maximum counting only once the component has fallen kPeriodBand_m
  /// below it (and a minimum once it has risen kPeriodBand_m above it), so that wiggles smaller
  /// than the band are not turns; NaN with fewer than 2 cycles (3 maxima). docs/metrics.md,
  /// "The oscillation period".
  kPeriod,
};

/// The hysteresis band of Reduction::kPeriod (m): a turn of the error component counts only when
/// it moves this far back from its last extreme.
constexpr double kPeriodBand_m = 0.05;

/// What a metric is used for (bit flags of MetricDefinition::uses).
enum MetricUse : unsigned {
  kOnEstimate = 1u << 0,  ///< also computed with the estimate as p, reported as est_<name>
  kSummary = 1u << 1,     ///< a column of the per-controller summary tables (tables.md)
  kGated = 1u << 2,       ///< judged by the regression gate `y6sim check` (lower is better)
};

/// One metric: the single definition every output, reader and table comes from (the registry,
/// src/study/metric_registry.cpp; docs/metrics.md's table is generated from it).
struct MetricDefinition {
  std::string name;        ///< key, e.g. "contour"
  std::string unit;        ///< e.g. "m", "m/s^2", "" for counts
  std::string definition;  ///< one line (docs/metrics.md's table)
  Reduction reduction = Reduction::kMean;
  double (*of)(const MetricPoint&) = nullptr;  ///< the point value; null for kDuration, kCount and kPeriod
  unsigned uses = 0;                           ///< MetricUse flags
  bool lower_is_better = false;                ///< an error: smaller values are better
  std::string estimate_of;                     ///< est_ metrics: the truth metric's name; else empty
};

/// The metric values of one segment, in reportedMetricDefinitions() order. A default Metrics has
/// every truth metric 0 and every est_ metric NaN (not measured).
struct Metrics {
  Metrics();
  std::vector<double> values;
  /// The value of the metric `name` (samples as a double); std::invalid_argument as metricValue.
  double operator[](const std::string& name) const;
  /// The value at index `i` of reportedMetricDefinitions().
  double at(std::size_t i) const { return values.at(i); }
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
/// times, a rate that is not finite and > 0, or a segment with t_end_s < t_start_s. The stored
/// samples are fed to OnlineMetrics: one implementation of the metrics, stored or online.
std::vector<SegmentMetrics> computeMetrics(const FlightSamples& flight, const std::vector<MetricSegment>& segments,
                                           const std::vector<Eigen::Vector3d>& path_polyline,
                                           double sample_rate_hz);

/// `computeMetrics` fed one truth sample at a time (normally at every inner tick), with memory
/// that does not grow with the flight: the fixed-rate grid is produced as the samples arrive
/// (each grid point interpolated between the two samples around it, as computeMetrics does), and
/// each grid point is folded into running sums and maxima of the segments holding it as soon as
/// its central-difference acceleration is known (one grid point later), each metric by its
/// registry Reduction. computeMetrics is this class fed the stored samples.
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

  /// kPeriod's turning points of one error component (hysteresis kPeriodBand_m).
  /// (Public for the detector's step function in metrics.cpp; not an interface.)
  struct Swing {
    double lo = 0.0, hi = 0.0;   ///< the component's min and max so far (m): its peak-to-peak
    int dir = 0;                 ///< +1 rising (tracking a maximum), -1 falling, 0 not yet known
    double ext = 0.0;            ///< the extreme tracked since the last turn (m)
    double t_ext = 0.0;          ///< its time (s)
    double t_first_max = 0.0, t_last_max = 0.0;  ///< times of the first and last counted maxima (s)
    std::size_t maxima = 0;      ///< maxima counted
  };

 private:
  struct Sample {
    double t_s = 0.0;
    Eigen::Vector3d p_W, p_ref_W, v_W;
    double tilt_deg = 0.0;
  };
  /// One grid point waiting for its acceleration.
  struct GridPoint {
    double t_s = 0.0;
    MetricPoint point;
  };
  /// The running state of one truth metric in one segment (what its Reduction needs).
  struct Slot {
    double sum = 0.0;           ///< kMean, kRootMean: sum of the point values
    double mean = 0.0, m2 = 0.0;  ///< kPopulationStd: Welford's running mean and squared deviations
    double max = 0.0;           ///< kMax, kRange: the largest value so far
    double min = 0.0;           ///< kRange: the smallest value so far
    bool nan = false;           ///< kMax, kRange: a point value was NaN
    std::array<Swing, 3> swing{};  ///< kPeriod: one per axis of e_W
  };
  /// Running sums and extremes of one segment (the first is "whole").
  struct Accumulator {
    std::size_t count = 0;
    std::vector<Slot> slots;  ///< one per metricDefinitions() entry
  };

  void emitGridPoint(const Sample& a, const Sample& b, double t_query);
  void fold(const GridPoint& g, double accel_m_s2, double tangential_m_s2);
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

/// The truth metrics in registry order (the order of the run files and tables): euclidean, rmse,
/// mae, std, contour, max_deviation, max_speed, max_accel, max_tilt_deg, duration, samples,
/// mae_x, mae_y, mae_z, max_tangential_accel, max_error, mean_speed, ptp_x, ptp_y, ptp_z, period,
/// then any metric added since (appended, so that older files keep their row order).
const std::vector<MetricDefinition>& metricDefinitions();
/// The error metrics on the estimate, est_<name> for every truth metric with kOnEstimate.
const std::vector<MetricDefinition>& estimateMetricDefinitions();
/// What the run JSONs and compare.csv report: metricDefinitions() then estimateMetricDefinitions().
const std::vector<MetricDefinition>& reportedMetricDefinitions();
/// The names of the reported metrics with every flag of `uses` set, in registry order.
std::vector<std::string> metricNamesWith(unsigned uses);
/// The index of `name` in reportedMetricDefinitions(); std::invalid_argument as metricValue.
std::size_t metricIndex(const std::string& name);
/// The registry as a Markdown table (key, unit, reduction, use, definition): docs/metrics.md's
/// table is this text (tests/test_metrics.cpp compares them) and `y6sim metrics` prints it.
std::string metricTableMarkdown();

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
