#include "y6sim/study/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace y6sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Squared distance from p to the segment [a, b]; a degenerate segment is the point a.
double squaredDistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double length_sq = d.squaredNorm();
  const double s = length_sq > 0.0 ? std::clamp((p - a).dot(d) / length_sq, 0.0, 1.0) : 0.0;
  return (a + s * d - p).squaredNorm();
}

/// Squared distance from p to the axis-aligned box [lo, hi] (0 inside).
double squaredDistanceToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return outside.squaredNorm();
}

/// Welford's update of a running mean and sum of squared deviations with the n-th value x.
void welford(double x, double n, double& mean, double& m2) {
  const double d = x - mean;
  mean += d / n;
  m2 += d * (x - mean);
}

/// One grid point x (m) at t (s) of kPeriod's turning-point detector with hysteresis
/// kPeriodBand_m (`first`: the segment's first point). Until the direction is known the detector
/// waits for the component to move a band away from the extremes seen so far (the segment's
/// start is not a turn); then a maximum counts when the component has fallen a band below it,
/// a minimum when it has risen a band above it, each at the time of the extreme itself.
void swingStep(OnlineMetrics::Swing& s, double t, double x, bool first) {
  if (first) {
    s = OnlineMetrics::Swing{};
    s.lo = s.hi = x;
    return;
  }
  const double lo_before = s.lo, hi_before = s.hi;
  s.lo = std::min(s.lo, x);
  s.hi = std::max(s.hi, x);
  if (s.dir == 0) {
    if (x >= lo_before + kPeriodBand_m) s.dir = +1;
    else if (x <= hi_before - kPeriodBand_m) s.dir = -1;
    if (s.dir != 0) {
      s.ext = x;
      s.t_ext = t;
    }
    return;
  }
  if (s.dir > 0) {
    if (x > s.ext) {
      s.ext = x;
      s.t_ext = t;
    } else if (x <= s.ext - kPeriodBand_m) {
      if (s.maxima++ == 0) s.t_first_max = s.t_ext;
      s.t_last_max = s.t_ext;
      s.dir = -1;
      s.ext = x;
      s.t_ext = t;
    }
  } else {
    if (x < s.ext) {
      s.ext = x;
      s.t_ext = t;
    } else if (x >= s.ext + kPeriodBand_m) {
      s.dir = +1;
      s.ext = x;
      s.t_ext = t;
    }
  }
}

/// kPeriod's value: on the axis of the largest peak-to-peak (the first of equal ones), the mean
/// interval between its counted maxima (s); NaN with fewer than 3 maxima (2 cycles).
double swingPeriod(const std::array<OnlineMetrics::Swing, 3>& axes) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < 3; ++i)
    if (axes[i].hi - axes[i].lo > axes[best].hi - axes[best].lo) best = i;
  const OnlineMetrics::Swing& s = axes[best];
  if (s.maxima < 3) return kNaN;
  return (s.t_last_max - s.t_first_max) / static_cast<double>(s.maxima - 1);
}

/// Linear interpolation (1 - w) a + w b, the one formula of the resampling.
template <typename T>
T lerpOf(const T& a, const T& b, double w) {
  return (1.0 - w) * a + w * b;
}

/// |v_hi - v_lo| / ((hi - lo) / rate): the grid acceleration (m/s^2).
double gridAccel(const Eigen::Vector3d& v_lo, const Eigen::Vector3d& v_hi, std::size_t steps, double rate_hz) {
  return (v_hi - v_lo).norm() * rate_hz / static_cast<double>(steps);
}

/// ||v_hi| - |v_lo|| / ((hi - lo) / rate): the grid tangential acceleration (m/s^2).
double gridTangential(const Eigen::Vector3d& v_lo, const Eigen::Vector3d& v_hi, std::size_t steps, double rate_hz) {
  return std::abs(v_hi.norm() - v_lo.norm()) * rate_hz / static_cast<double>(steps);
}

/// Number of grid points t_first + j / rate up to t_last; the 1e-9 of a grid step keeps the last
/// sample when the span is a whole number of steps.
std::size_t gridSize(double t_first_s, double t_last_s, double rate_hz) {
  return static_cast<std::size_t>(std::floor((t_last_s - t_first_s) * rate_hz + 1e-9)) + 1;
}

void validateRate(double sample_rate_hz) {
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz <= 0.0) {
    std::ostringstream m;
    m << "computeMetrics: sample_rate_hz must be finite and > 0, got " << sample_rate_hz;
    throw std::invalid_argument(m.str());
  }
}

void validateSegments(const std::vector<MetricSegment>& segments) {
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const MetricSegment& s = segments[k];
    if (!(s.t_end_s >= s.t_start_s)) {
      std::ostringstream m;
      m << "computeMetrics: segment " << k << " '" << s.name << "' ends at " << s.t_end_s
        << " s before it starts at " << s.t_start_s << " s";
      throw std::invalid_argument(m.str());
    }
  }
}

/// Number of leading samples whose time and values are all finite.
std::size_t finitePrefix(const FlightSamples& f) {
  const std::size_t n = f.t_s.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(f.t_s[i]) || !f.p_W[i].allFinite() || !f.p_ref_W[i].allFinite() || !f.v_W[i].allFinite() ||
        !std::isfinite(f.tilt_deg[i]))
      return i;
  }
  return n;
}

void validateShape(const FlightSamples& f, const std::vector<MetricSegment>& segments, double sample_rate_hz) {
  validateRate(sample_rate_hz);
  const std::size_t n = f.t_s.size();
  const std::pair<const char*, std::size_t> sizes[] = {
      {"p_W", f.p_W.size()}, {"p_ref_W", f.p_ref_W.size()}, {"v_W", f.v_W.size()}, {"tilt_deg", f.tilt_deg.size()}};
  for (const auto& [name, size] : sizes) {
    if (size != n) {
      std::ostringstream m;
      m << "computeMetrics: " << name << " has " << size << " samples but t_s has " << n
        << "; all sample vectors must have the same length";
      throw std::invalid_argument(m.str());
    }
  }
  validateSegments(segments);
}

void validateTimes(const FlightSamples& f, std::size_t n_used) {
  for (std::size_t i = 1; i < n_used; ++i) {
    if (f.t_s[i] < f.t_s[i - 1]) {
      std::ostringstream m;
      m << "computeMetrics: t_s[" << i << "] = " << f.t_s[i] << " s is less than t_s[" << i - 1
        << "] = " << f.t_s[i - 1] << " s; sample times must not decrease";
      throw std::invalid_argument(m.str());
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// PolylineDistance

PolylineDistance::PolylineDistance(std::vector<Eigen::Vector3d> polyline_W) : points_W_(std::move(polyline_W)) {
  if (points_W_.empty()) throw std::invalid_argument("PolylineDistance: the polyline has no points");
  for (std::size_t i = 0; i < points_W_.size(); ++i) {
    if (!points_W_[i].allFinite()) {
      std::ostringstream m;
      m << "PolylineDistance: point " << i << " = (" << points_W_[i].transpose() << ") is not finite";
      throw std::invalid_argument(m.str());
    }
  }
  if (points_W_.size() == 1) points_W_.push_back(points_W_.front());  // one degenerate segment
  nodes_.reserve(2 * points_W_.size() / 4 + 1);
  build(0, points_W_.size() - 1);
}

int PolylineDistance::build(std::size_t first, std::size_t last) {
  constexpr std::size_t kLeafSegments = 8;
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{});
  Eigen::Vector3d lo = points_W_[first], hi = points_W_[first];
  for (std::size_t k = first + 1; k <= last; ++k) {
    lo = lo.cwiseMin(points_W_[k]);
    hi = hi.cwiseMax(points_W_[k]);
  }
  int left = -1, right = -1;
  if (last - first > kLeafSegments) {
    const std::size_t mid = first + (last - first) / 2;
    left = build(first, mid);
    right = build(mid, last);
  }
  Node& node = nodes_[index];  // taken after the recursion, which may reallocate nodes_
  node.lo = lo;
  node.hi = hi;
  node.first = first;
  node.last = last;
  node.left = left;
  node.right = right;
  return index;
}

double PolylineDistance::operator()(const Eigen::Vector3d& p_W) const {
  if (!p_W.allFinite()) return kNaN;
  double best_sq = kInf;
  std::vector<int> stack;
  stack.reserve(64);
  stack.push_back(0);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    // Every point of the node's segments lies in its box: a box no nearer than the best distance
    // cannot hold a nearer point, so skipping it keeps the minimum exact.
    if (squaredDistanceToBox(p_W, node.lo, node.hi) >= best_sq) continue;
    if (node.left < 0) {
      for (std::size_t k = node.first; k < node.last; ++k)
        best_sq = std::min(best_sq, squaredDistanceToSegment(p_W, points_W_[k], points_W_[k + 1]));
      continue;
    }
    // Visit the nearer child first (pushed last) so that the bound tightens early.
    const Node& l = nodes_[node.left];
    const Node& r = nodes_[node.right];
    const bool left_nearer = squaredDistanceToBox(p_W, l.lo, l.hi) <= squaredDistanceToBox(p_W, r.lo, r.hi);
    stack.push_back(left_nearer ? node.right : node.left);
    stack.push_back(left_nearer ? node.left : node.right);
  }
  return std::sqrt(best_sq);
}

// ---------------------------------------------------------------------------------------------
// Metrics

std::vector<SegmentMetrics> computeMetrics(const FlightSamples& flight, const std::vector<MetricSegment>& segments,
                                           const std::vector<Eigen::Vector3d>& path_polyline,
                                           double sample_rate_hz) {
  validateShape(flight, segments, sample_rate_hz);
  const std::size_t n_used = finitePrefix(flight);
  validateTimes(flight, n_used);
  OnlineMetrics online(segments, path_polyline, sample_rate_hz);
  for (std::size_t i = 0; i < n_used; ++i)
    online.add(flight.t_s[i], flight.p_W[i], flight.p_ref_W[i], flight.v_W[i], flight.tilt_deg[i]);
  return online.result();
}

// ---------------------------------------------------------------------------------------------
// OnlineMetrics

namespace {

/// The search tree of a polyline, shared by the OnlineMetrics of one path alive at the same time:
/// a flight's truth and estimate metrics, the flights of a VecSim (python/) flying one reference
/// in lockstep, or of a batch's threads. One tree in memory (and in the cache) instead of one per
/// user. The tree is a function of the polyline alone and is only read, so sharing it changes no
/// result; the last tree built is remembered while someone still holds it.
std::shared_ptr<const PolylineDistance> sharedPolylineDistance(const std::vector<Eigen::Vector3d>& polyline) {
  static std::mutex m;
  static std::vector<Eigen::Vector3d> last_polyline;
  static std::weak_ptr<const PolylineDistance> last;
  {
    std::lock_guard<std::mutex> l(m);
    if (std::shared_ptr<const PolylineDistance> p = last.lock(); p && last_polyline == polyline) return p;
  }
  auto p = std::make_shared<const PolylineDistance>(polyline);  // built outside the lock
  std::lock_guard<std::mutex> l(m);
  last = p;
  last_polyline = polyline;
  return p;
}

}  // namespace

OnlineMetrics::OnlineMetrics(std::vector<MetricSegment> segments, const std::vector<Eigen::Vector3d>& path_polyline,
                             double sample_rate_hz)
    : segments_(std::move(segments)), rate_hz_(sample_rate_hz), acc_(segments_.size() + 1) {
  validateRate(sample_rate_hz);
  validateSegments(segments_);
  if (!path_polyline.empty()) distance_ = sharedPolylineDistance(path_polyline);
}

void OnlineMetrics::add(double t_s, const Eigen::Vector3d& p_W, const Eigen::Vector3d& p_ref_W,
                        const Eigen::Vector3d& v_W, double tilt_deg) {
  if (stopped_) return;
  if (!std::isfinite(t_s) || !p_W.allFinite() || !p_ref_W.allFinite() || !v_W.allFinite() || !std::isfinite(tilt_deg)) {
    stopped_ = true;  // computeMetrics uses only the leading run of finite samples
    return;
  }
  const Sample next{t_s, p_W, p_ref_W, v_W, tilt_deg};
  if (!have_sample_) {
    have_sample_ = true;
    t_first_s_ = t_s;
    last_ = next;
    return;
  }
  if (t_s < last_.t_s) {
    std::ostringstream m;
    m << "OnlineMetrics: sample at t = " << t_s << " s is before the previous one at " << last_.t_s
      << " s; sample times must not decrease";
    throw std::invalid_argument(m.str());
  }
  // Grid points in [t_last, t_s) lie between the last sample and this one (a repeated time has
  // none: the later of equal samples is the one interpolated from, as in computeMetrics).
  while (true) {
    const double t = t_first_s_ + static_cast<double>(next_j_) / rate_hz_;
    if (!(t < t_s)) break;
    emitGridPoint(last_, next, t);
  }
  last_ = next;
}

void OnlineMetrics::emitGridPoint(const Sample& a, const Sample& b, double t_query) {
  const double w = &a == &b ? 0.0 : std::clamp((t_query - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0);
  GridPoint g;
  g.t_s = t_first_s_ + static_cast<double>(next_j_) / rate_hz_;
  const Eigen::Vector3d p_W = lerpOf<Eigen::Vector3d>(a.p_W, b.p_W, w);
  g.point.e_W = p_W - lerpOf<Eigen::Vector3d>(a.p_ref_W, b.p_ref_W, w);
  const Eigen::Vector3d v_W = lerpOf<Eigen::Vector3d>(a.v_W, b.v_W, w);
  g.point.speed_m_s = v_W.norm();
  g.point.tilt_deg = lerpOf<double>(a.tilt_deg, b.tilt_deg, w);
  g.point.contour_m = distance_ ? (*distance_)(p_W) : kNaN;
  ++next_j_;
  // The pending point's acceleration: central difference, one-sided at the start of the run.
  if (has_pending_) {
    const Eigen::Vector3d& v_lo = has_before_ ? before_v_W_ : pending_v_W_;
    const std::size_t steps = has_before_ ? 2 : 1;
    fold(pending_, gridAccel(v_lo, v_W, steps, rate_hz_), gridTangential(v_lo, v_W, steps, rate_hz_));
    before_v_W_ = pending_v_W_;
    has_before_ = true;
  }
  pending_ = g;
  pending_v_W_ = v_W;
  has_pending_ = true;
}

void OnlineMetrics::fold(const GridPoint& g, double accel_m_s2, double tangential_m_s2) {
  MetricPoint point = g.point;
  point.accel_m_s2 = accel_m_s2;
  point.tangential_m_s2 = tangential_m_s2;
  const auto& defs = metricDefinitions();
  auto take = [&](Accumulator& a) {
    if (a.slots.empty()) a.slots.resize(defs.size());
    ++a.count;
    const double n = static_cast<double>(a.count);
    for (std::size_t k = 0; k < defs.size(); ++k) {
      const MetricDefinition& d = defs[k];
      Slot& slot = a.slots[k];
      if (d.reduction == Reduction::kPeriod) {
        for (int i = 0; i < 3; ++i) swingStep(slot.swing[static_cast<std::size_t>(i)], g.t_s, point.e_W[i], a.count == 1);
        continue;
      }
      if (!d.of) continue;
      const double x = d.of(point);
      switch (d.reduction) {
        case Reduction::kMean:
        case Reduction::kRootMean: slot.sum += x; break;
        case Reduction::kMax:
          if (std::isnan(x)) slot.nan = true;
          slot.max = a.count == 1 ? x : std::max(slot.max, x);
          break;
        case Reduction::kRange:
          if (std::isnan(x)) slot.nan = true;
          slot.max = a.count == 1 ? x : std::max(slot.max, x);
          slot.min = a.count == 1 ? x : std::min(slot.min, x);
          break;
        case Reduction::kPopulationStd: welford(x, n, slot.mean, slot.m2); break;
        case Reduction::kDuration:
        case Reduction::kCount:
        case Reduction::kPeriod: break;
      }
    }
  };
  take(acc_[0]);
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    if (g.t_s >= segments_[k].t_start_s && g.t_s < segments_[k].t_end_s) take(acc_[k + 1]);
  }
}

void OnlineMetrics::finish() {
  if (!have_sample_) return;
  // The remaining grid points up to the last sample take its values (the query time is clamped
  // to the last sample).
  const std::size_t n_grid = gridSize(t_first_s_, last_.t_s, rate_hz_);
  while (next_j_ < n_grid) emitGridPoint(last_, last_, last_.t_s);
  if (has_pending_) {
    if (has_before_)
      fold(pending_, gridAccel(before_v_W_, pending_v_W_, 1, rate_hz_),
           gridTangential(before_v_W_, pending_v_W_, 1, rate_hz_));
    else
      fold(pending_, kNaN, kNaN);  // a single grid point has no acceleration
    has_pending_ = false;
  }
}

std::vector<SegmentMetrics> OnlineMetrics::result() const {
  OnlineMetrics done = *this;  // finishing changes the state: work on a copy
  done.finish();
  const auto& defs = metricDefinitions();
  // The values of one segment from its accumulator: every point metric NaN for an empty segment.
  auto valuesOf = [&](const Accumulator& a, double duration_s) {
    Metrics m;
    const double n = static_cast<double>(a.count);
    for (std::size_t k = 0; k < defs.size(); ++k) {
      const Slot slot = a.count ? a.slots[k] : Slot{};
      double& v = m.values[k];
      switch (defs[k].reduction) {
        case Reduction::kMean: v = a.count ? slot.sum / n : kNaN; break;
        case Reduction::kRootMean: v = a.count ? std::sqrt(slot.sum / n) : kNaN; break;
        case Reduction::kMax: v = a.count && !slot.nan ? slot.max : kNaN; break;
        case Reduction::kPopulationStd: v = a.count ? std::sqrt(slot.m2 / n) : kNaN; break;
        case Reduction::kDuration: v = duration_s; break;
        case Reduction::kCount: v = n; break;
        case Reduction::kRange: v = a.count && !slot.nan ? slot.max - slot.min : kNaN; break;
        case Reduction::kPeriod: v = a.count ? swingPeriod(slot.swing) : kNaN; break;
      }
    }
    return m;
  };
  std::vector<SegmentMetrics> out;
  out.reserve(segments_.size() + 1);
  const double t_last = last_.t_s;
  out.push_back({"whole", valuesOf(done.acc_[0], have_sample_ ? t_last - t_first_s_ : 0.0)});
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const MetricSegment& s = segments_[k];
    const double duration =
        have_sample_ ? std::max(0.0, std::min(s.t_end_s, t_last) - std::max(s.t_start_s, t_first_s_)) : 0.0;
    out.push_back({s.name, valuesOf(done.acc_[k + 1], duration)});
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Names

const std::vector<MetricDefinition>& estimateMetricDefinitions() {
  static const std::vector<MetricDefinition> defs = [] {
    std::vector<MetricDefinition> out;
    for (const MetricDefinition& d : metricDefinitions()) {
      if (!(d.uses & kOnEstimate)) continue;
      MetricDefinition e;
      e.name = "est_" + d.name;
      e.unit = d.unit;
      e.definition = d.definition + ", with the estimate the controller saw as p";
      e.reduction = d.reduction;
      e.lower_is_better = d.lower_is_better;
      e.estimate_of = d.name;
      out.push_back(e);
    }
    return out;
  }();
  return defs;
}

const std::vector<MetricDefinition>& reportedMetricDefinitions() {
  static const std::vector<MetricDefinition> defs = [] {
    std::vector<MetricDefinition> out = metricDefinitions();
    for (const MetricDefinition& d : estimateMetricDefinitions()) out.push_back(d);
    return out;
  }();
  return defs;
}

std::vector<std::string> metricNamesWith(unsigned uses) {
  std::vector<std::string> out;
  for (const MetricDefinition& d : reportedMetricDefinitions())
    if ((d.uses & uses) == uses) out.push_back(d.name);
  return out;
}

std::size_t metricIndex(const std::string& name) {
  const auto& defs = reportedMetricDefinitions();
  for (std::size_t k = 0; k < defs.size(); ++k)
    if (defs[k].name == name) return k;
  std::ostringstream msg;
  msg << "metricValue: unknown metric '" << name << "', expected one of";
  for (const MetricDefinition& d : defs) msg << ' ' << d.name;
  throw std::invalid_argument(msg.str());
}

Metrics::Metrics() : values(reportedMetricDefinitions().size(), 0.0) {
  const auto& defs = reportedMetricDefinitions();
  for (std::size_t k = 0; k < defs.size(); ++k)
    if (!defs[k].estimate_of.empty()) values[k] = kNaN;  // not measured until setEstimateErrors
}

double Metrics::operator[](const std::string& name) const { return values[metricIndex(name)]; }

void setEstimateErrors(Metrics& truth, const Metrics& on_estimate) {
  const auto& defs = reportedMetricDefinitions();
  for (std::size_t k = 0; k < defs.size(); ++k)
    if (!defs[k].estimate_of.empty()) truth.values[k] = on_estimate[defs[k].estimate_of];
}

double metricValue(const Metrics& m, const std::string& name) { return m[name]; }

void setMetricValue(Metrics& m, const std::string& name, double value) {
  const std::size_t k = metricIndex(name);
  if (reportedMetricDefinitions()[k].reduction == Reduction::kCount) {
    // 0 for what no count can be (negative, NaN, beyond 2^53 where a double stops counting).
    const bool count = value >= 0.0 && value <= 9007199254740992.0;
    value = count ? std::floor(value) : 0.0;
  }
  m.values[k] = value;
}

namespace {
const char* reductionName(Reduction r) {
  switch (r) {
    case Reduction::kMean: return "mean";
    case Reduction::kRootMean: return "root mean";
    case Reduction::kMax: return "max";
    case Reduction::kPopulationStd: return "std";
    case Reduction::kDuration: return "duration";
    case Reduction::kCount: return "count";
    case Reduction::kRange: return "range";
    case Reduction::kPeriod: return "period";
  }
  return "?";
}

std::string escapeCell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}
}  // namespace

std::string metricTableMarkdown() {
  std::ostringstream o;
  o << "| key | unit | over t | use | definition |\n|---|---|---|---|---|\n";
  for (const MetricDefinition& d : reportedMetricDefinitions()) {
    std::string use = d.uses & kGated ? "gated" : "reported";
    if (d.uses & kSummary) use += ", summary";
    if (d.uses & kOnEstimate) use += ", est_";
    o << "| `" << d.name << "` | " << (d.unit.empty() ? "-" : d.unit) << " | " << reductionName(d.reduction) << " | "
      << use << " | " << escapeCell(d.definition) << " |\n";
  }
  return o.str();
}

}  // namespace y6sim
