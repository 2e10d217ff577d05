#include "y6sim/study/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

/// The truth samples interpolated onto the fixed-rate grid, over the whole run.
struct Grid {
  double t_first_s = 0.0, t_last_s = 0.0;  ///< span of the used input samples (s)
  std::vector<double> t_s;                 ///< grid times t_0 + j / rate (s)
  std::vector<Eigen::Vector3d> e_W;        ///< p - p_ref (m)
  std::vector<double> contour_m;           ///< distance to the path (m), NaN without a path
  std::vector<double> speed_m_s, accel_m_s2, tangential_m_s2, tilt_deg;
};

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

Grid resample(const FlightSamples& f, std::size_t n, const std::vector<Eigen::Vector3d>& path_polyline,
              double rate_hz) {
  Grid g;
  if (n == 0) return g;
  g.t_first_s = f.t_s.front();
  g.t_last_s = f.t_s[n - 1];
  const std::size_t n_grid = gridSize(g.t_first_s, g.t_last_s, rate_hz);

  std::vector<Eigen::Vector3d> p_W(n_grid), v_W(n_grid);
  g.t_s.resize(n_grid);
  g.e_W.resize(n_grid);
  g.speed_m_s.resize(n_grid);
  g.tilt_deg.resize(n_grid);
  std::size_t i = 0;  // input interval [t_i, t_{i+1}) holding the grid time; times increase with j
  for (std::size_t j = 0; j < n_grid; ++j) {
    const double t = g.t_first_s + static_cast<double>(j) / rate_hz;
    const double t_query = std::min(t, g.t_last_s);
    while (i + 1 < n && f.t_s[i + 1] <= t_query) ++i;
    // Repeated times are skipped by the loop above, so the interval has a positive length.
    const double w = i + 1 < n ? std::clamp((t_query - f.t_s[i]) / (f.t_s[i + 1] - f.t_s[i]), 0.0, 1.0) : 0.0;
    const std::size_t i1 = i + 1 < n ? i + 1 : i;
    auto lerp = [w](const auto& a, const auto& b) { return lerpOf<std::decay_t<decltype(a)>>(a, b, w); };
    g.t_s[j] = t;
    p_W[j] = lerp(f.p_W[i], f.p_W[i1]);
    g.e_W[j] = p_W[j] - lerp(f.p_ref_W[i], f.p_ref_W[i1]);
    v_W[j] = lerp(f.v_W[i], f.v_W[i1]);
    g.speed_m_s[j] = v_W[j].norm();
    g.tilt_deg[j] = lerp(f.tilt_deg[i], f.tilt_deg[i1]);
  }

  // Contour: distance of the interpolated truth position to the whole path.
  g.contour_m.assign(n_grid, kNaN);
  if (!path_polyline.empty()) {
    const PolylineDistance distance(path_polyline);
    for (std::size_t j = 0; j < n_grid; ++j) g.contour_m[j] = distance(p_W[j]);
  }

  // Acceleration: central difference of the grid velocity over 2 / rate, the mean of dv/dt over
  // [t - h, t + h]; one-sided over h at the two ends. NaN with a single grid point.
  g.accel_m_s2.assign(n_grid, kNaN);
  g.tangential_m_s2.assign(n_grid, kNaN);
  if (n_grid >= 2) {
    for (std::size_t j = 0; j < n_grid; ++j) {
      const std::size_t lo = j == 0 ? 0 : j - 1;
      const std::size_t hi = j + 1 < n_grid ? j + 1 : j;
      g.accel_m_s2[j] = gridAccel(v_W[lo], v_W[hi], hi - lo, rate_hz);
      g.tangential_m_s2[j] = gridTangential(v_W[lo], v_W[hi], hi - lo, rate_hz);
    }
  }
  return g;
}

Metrics emptyMetrics(double duration_s) {
  Metrics m;
  m.euclidean_m = m.rmse_m = m.mae_m = m.std_m = kNaN;
  m.mae_axis_m = Eigen::Vector3d::Constant(kNaN);
  m.contour_m = m.max_deviation_m = kNaN;
  m.max_speed_m_s = m.max_accel_m_s2 = m.max_tangential_accel_m_s2 = m.max_tilt_deg = kNaN;
  m.duration_s = duration_s;
  m.samples = 0;
  return m;
}

/// Metrics over the grid points [j0, j1).
Metrics metricsOver(const Grid& g, std::size_t j0, std::size_t j1, double duration_s) {
  if (j1 <= j0) return emptyMetrics(duration_s);
  const double count = static_cast<double>(j1 - j0);
  double sum_norm = 0.0, sum_sq = 0.0, sum_l1 = 0.0, sum_contour = 0.0;
  Eigen::Vector3d sum_abs = Eigen::Vector3d::Zero();
  Metrics m;
  m.max_deviation_m = -kInf;
  m.max_speed_m_s = m.max_accel_m_s2 = m.max_tangential_accel_m_s2 = m.max_tilt_deg = -kInf;
  for (std::size_t j = j0; j < j1; ++j) {
    const Eigen::Vector3d& e = g.e_W[j];
    sum_norm += e.norm();
    sum_sq += e.squaredNorm();
    sum_l1 += e.lpNorm<1>();
    sum_abs += e.cwiseAbs();
    m.max_tangential_accel_m_s2 = std::max(m.max_tangential_accel_m_s2, g.tangential_m_s2[j]);
    sum_contour += g.contour_m[j];
    m.max_deviation_m = std::max(m.max_deviation_m, g.contour_m[j]);
    m.max_speed_m_s = std::max(m.max_speed_m_s, g.speed_m_s[j]);
    m.max_accel_m_s2 = std::max(m.max_accel_m_s2, g.accel_m_s2[j]);
    m.max_tilt_deg = std::max(m.max_tilt_deg, g.tilt_deg[j]);
  }
  m.euclidean_m = sum_norm / count;
  m.rmse_m = std::sqrt(sum_sq / count);
  m.mae_m = sum_l1 / count;
  m.mae_axis_m = sum_abs / count;
  // Population standard deviation by Welford's update (one pass, so that OnlineMetrics can do
  // the same; a constant error gives exactly 0).
  double mean = 0.0, m2 = 0.0;
  for (std::size_t j = j0; j < j1; ++j) welford(g.e_W[j].norm(), static_cast<double>(j - j0 + 1), mean, m2);
  m.std_m = std::sqrt(m2 / count);
  m.contour_m = sum_contour / count;
  // std::max keeps its first argument against NaN: restore NaN where there is no path/accel.
  if (std::isnan(m.contour_m)) m.max_deviation_m = kNaN;
  if (std::isnan(g.accel_m_s2[j0])) m.max_accel_m_s2 = m.max_tangential_accel_m_s2 = kNaN;
  m.duration_s = duration_s;
  m.samples = j1 - j0;
  return m;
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
  const Grid g = resample(flight, n_used, path_polyline, sample_rate_hz);

  std::vector<SegmentMetrics> out;
  out.reserve(segments.size() + 1);
  const double whole_duration = n_used > 0 ? g.t_last_s - g.t_first_s : 0.0;
  out.push_back({"whole", metricsOver(g, 0, g.t_s.size(), whole_duration)});
  for (const MetricSegment& s : segments) {
    const auto j0 = std::lower_bound(g.t_s.begin(), g.t_s.end(), s.t_start_s) - g.t_s.begin();
    const auto j1 = std::lower_bound(g.t_s.begin(), g.t_s.end(), s.t_end_s) - g.t_s.begin();
    const double duration =
        n_used > 0 ? std::max(0.0, std::min(s.t_end_s, g.t_last_s) - std::max(s.t_start_s, g.t_first_s)) : 0.0;
    out.push_back({s.name, metricsOver(g, static_cast<std::size_t>(j0), static_cast<std::size_t>(j1), duration)});
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// OnlineMetrics

OnlineMetrics::OnlineMetrics(std::vector<MetricSegment> segments, const std::vector<Eigen::Vector3d>& path_polyline,
                             double sample_rate_hz)
    : segments_(std::move(segments)), rate_hz_(sample_rate_hz), acc_(segments_.size() + 1) {
  validateRate(sample_rate_hz);
  validateSegments(segments_);
  if (!path_polyline.empty()) distance_ = std::make_shared<const PolylineDistance>(path_polyline);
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
  g.e_W = p_W - lerpOf<Eigen::Vector3d>(a.p_ref_W, b.p_ref_W, w);
  const Eigen::Vector3d v_W = lerpOf<Eigen::Vector3d>(a.v_W, b.v_W, w);
  g.speed_m_s = v_W.norm();
  g.tilt_deg = lerpOf<double>(a.tilt_deg, b.tilt_deg, w);
  g.contour_m = distance_ ? (*distance_)(p_W) : kNaN;
  ++next_j_;
  // The pending point's acceleration: central difference, one-sided at the start of the run.
  if (has_pending_) {
    const Eigen::Vector3d& v_lo = has_before_ ? before_v_W_ : pending_v_W_;
    const std::size_t steps = has_before_ ? 2 : 1;
    fold(pending_, {gridAccel(v_lo, v_W, steps, rate_hz_), gridTangential(v_lo, v_W, steps, rate_hz_)});
    before_v_W_ = pending_v_W_;
    has_before_ = true;
  }
  pending_ = g;
  pending_v_W_ = v_W;
  has_pending_ = true;
}

void OnlineMetrics::fold(const GridPoint& g, const GridAccel& ga) {
  const double accel_m_s2 = ga.accel_m_s2;
  auto take = [&](Accumulator& a) {
    if (a.count == 0) {
      a.max_contour = a.max_speed = a.max_accel = a.max_tilt = a.max_tangential = -kInf;
      a.first_accel_nan = std::isnan(accel_m_s2);
    }
    ++a.count;
    const double norm = g.e_W.norm();
    a.sum_norm += norm;
    a.sum_sq += g.e_W.squaredNorm();
    a.sum_l1 += g.e_W.lpNorm<1>();
    a.sum_abs += g.e_W.cwiseAbs();
    a.max_tangential = std::max(a.max_tangential, ga.tangential_m_s2);
    a.sum_contour += g.contour_m;
    a.max_contour = std::max(a.max_contour, g.contour_m);
    a.max_speed = std::max(a.max_speed, g.speed_m_s);
    a.max_accel = std::max(a.max_accel, accel_m_s2);
    a.max_tilt = std::max(a.max_tilt, g.tilt_deg);
    welford(norm, static_cast<double>(a.count), a.mean_norm, a.m2_norm);
  };
  take(acc_[0]);
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    if (g.t_s >= segments_[k].t_start_s && g.t_s < segments_[k].t_end_s) take(acc_[k + 1]);
  }
}

void OnlineMetrics::finish() {
  if (!have_sample_) return;
  // The remaining grid points up to the last sample take its values (computeMetrics clamps the
  // query time to the last sample).
  const std::size_t n_grid = gridSize(t_first_s_, last_.t_s, rate_hz_);
  while (next_j_ < n_grid) emitGridPoint(last_, last_, last_.t_s);
  if (has_pending_) {
    fold(pending_, has_before_ ? GridAccel{gridAccel(before_v_W_, pending_v_W_, 1, rate_hz_),
                                           gridTangential(before_v_W_, pending_v_W_, 1, rate_hz_)}
                               : GridAccel{kNaN, kNaN});
    has_pending_ = false;
  }
}

std::vector<SegmentMetrics> OnlineMetrics::result() const {
  OnlineMetrics done = *this;  // finishing changes the state: work on a copy
  done.finish();
  auto metricsOf = [](const Accumulator& a, double duration_s) {
    if (a.count == 0) return emptyMetrics(duration_s);
    const double count = static_cast<double>(a.count);
    Metrics m;
    m.euclidean_m = a.sum_norm / count;
    m.rmse_m = std::sqrt(a.sum_sq / count);
    m.mae_m = a.sum_l1 / count;
    m.mae_axis_m = a.sum_abs / count;
    m.std_m = std::sqrt(a.m2_norm / count);
    m.contour_m = a.sum_contour / count;
    m.max_deviation_m = std::isnan(m.contour_m) ? kNaN : a.max_contour;
    m.max_speed_m_s = a.max_speed;
    m.max_accel_m_s2 = a.first_accel_nan ? kNaN : a.max_accel;
    m.max_tangential_accel_m_s2 = a.first_accel_nan ? kNaN : a.max_tangential;
    m.max_tilt_deg = a.max_tilt;
    m.duration_s = duration_s;
    m.samples = a.count;
    return m;
  };
  std::vector<SegmentMetrics> out;
  out.reserve(segments_.size() + 1);
  const double t_last = last_.t_s;
  out.push_back({"whole", metricsOf(done.acc_[0], have_sample_ ? t_last - t_first_s_ : 0.0)});
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const MetricSegment& s = segments_[k];
    const double duration =
        have_sample_ ? std::max(0.0, std::min(s.t_end_s, t_last) - std::max(s.t_start_s, t_first_s_)) : 0.0;
    out.push_back({s.name, metricsOf(done.acc_[k + 1], duration)});
  }
  return out;
}

const std::vector<MetricDefinition>& metricDefinitions() {
  static const std::vector<MetricDefinition> defs = {
      {"euclidean", "m", "mean over t of |p - p_ref|_2 (time-indexed)"},
      {"rmse", "m", "sqrt of the mean over t of |p - p_ref|_2^2 (time-indexed)"},
      {"mae", "m", "mean over t of |e_x| + |e_y| + |e_z|, e = p - p_ref (time-indexed)"},
      {"std", "m", "population standard deviation over t of |p - p_ref|_2"},
      {"contour", "m", "mean over t of the distance from p to the nearest point of the whole reference path"},
      {"max_deviation", "m", "maximum over t of the distance from p to the whole reference path"},
      {"max_speed", "m/s", "maximum over t of |v|"},
      {"max_accel", "m/s^2", "maximum over t of |dv/dt|, central difference of v over 2 / sample rate"},
      {"max_tilt_deg", "deg", "maximum over t of the angle between z_B and z_W"},
      {"duration", "s", "flown time inside the segment"},
      {"samples", "", "number of fixed-rate samples in the segment"},
      {"mae_x", "m", "mean over t of |e_x| (time-indexed)"},
      {"mae_y", "m", "mean over t of |e_y| (time-indexed)"},
      {"mae_z", "m", "mean over t of |e_z| (time-indexed)"},
      {"max_tangential_accel", "m/s^2",
       "maximum over t of |d|v|/dt|, the same central difference applied to the speed |v| (no turn acceleration)"},
  };
  return defs;
}

const std::vector<MetricDefinition>& estimateMetricDefinitions() {
  static const std::vector<MetricDefinition> defs = [] {
    std::vector<MetricDefinition> out;
    for (const char* name : {"euclidean", "rmse", "mae", "std", "contour", "max_deviation", "mae_x", "mae_y", "mae_z"}) {
      for (const MetricDefinition& d : metricDefinitions()) {
        if (d.name == name) out.push_back({"est_" + d.name, d.unit, d.definition + ", with the estimate the controller saw as p"});
      }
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

void setEstimateErrors(Metrics& truth, const Metrics& e) {
  truth.est.euclidean_m = e.euclidean_m;
  truth.est.rmse_m = e.rmse_m;
  truth.est.mae_m = e.mae_m;
  truth.est.std_m = e.std_m;
  truth.est.contour_m = e.contour_m;
  truth.est.max_deviation_m = e.max_deviation_m;
  truth.est.mae_axis_m = e.mae_axis_m;
}


double metricValue(const Metrics& m, const std::string& name) {
  if (name == "euclidean") return m.euclidean_m;
  if (name == "rmse") return m.rmse_m;
  if (name == "mae") return m.mae_m;
  if (name == "mae_x") return m.mae_axis_m.x();
  if (name == "mae_y") return m.mae_axis_m.y();
  if (name == "mae_z") return m.mae_axis_m.z();
  if (name == "max_tangential_accel") return m.max_tangential_accel_m_s2;
  if (name == "est_euclidean") return m.est.euclidean_m;
  if (name == "est_rmse") return m.est.rmse_m;
  if (name == "est_mae") return m.est.mae_m;
  if (name == "est_mae_x") return m.est.mae_axis_m.x();
  if (name == "est_mae_y") return m.est.mae_axis_m.y();
  if (name == "est_mae_z") return m.est.mae_axis_m.z();
  if (name == "est_std") return m.est.std_m;
  if (name == "est_contour") return m.est.contour_m;
  if (name == "est_max_deviation") return m.est.max_deviation_m;
  if (name == "std") return m.std_m;
  if (name == "contour") return m.contour_m;
  if (name == "max_deviation") return m.max_deviation_m;
  if (name == "max_speed") return m.max_speed_m_s;
  if (name == "max_accel") return m.max_accel_m_s2;
  if (name == "max_tilt_deg") return m.max_tilt_deg;
  if (name == "duration") return m.duration_s;
  if (name == "samples") return static_cast<double>(m.samples);
  std::ostringstream msg;
  msg << "metricValue: unknown metric '" << name << "', expected one of";
  for (const MetricDefinition& d : reportedMetricDefinitions()) msg << ' ' << d.name;
  throw std::invalid_argument(msg.str());
}

void setMetricValue(Metrics& m, const std::string& name, double value) {
  if (name == "samples") {
    // 0 for what no count can be (negative, NaN, beyond std::size_t: the cast would be undefined).
    const bool count = value >= 0.0 && value < static_cast<double>(std::numeric_limits<std::size_t>::max());
    m.samples = count ? static_cast<std::size_t>(value) : 0;
    return;
  }
  double* field = name == "euclidean"       ? &m.euclidean_m
                  : name == "rmse"          ? &m.rmse_m
                  : name == "mae"           ? &m.mae_m
                  : name == "std"           ? &m.std_m
                  : name == "contour"       ? &m.contour_m
                  : name == "max_deviation" ? &m.max_deviation_m
                  : name == "max_speed"     ? &m.max_speed_m_s
                  : name == "max_accel"     ? &m.max_accel_m_s2
                  : name == "max_tilt_deg"  ? &m.max_tilt_deg
                  : name == "duration"      ? &m.duration_s
                  : name == "mae_x"         ? &m.mae_axis_m.x()
                  : name == "mae_y"         ? &m.mae_axis_m.y()
                  : name == "mae_z"         ? &m.mae_axis_m.z()
                  : name == "max_tangential_accel" ? &m.max_tangential_accel_m_s2
                  : name == "est_euclidean" ? &m.est.euclidean_m
                  : name == "est_rmse"      ? &m.est.rmse_m
                  : name == "est_mae"       ? &m.est.mae_m
                  : name == "est_std"       ? &m.est.std_m
                  : name == "est_contour"   ? &m.est.contour_m
                  : name == "est_max_deviation" ? &m.est.max_deviation_m
                  : name == "est_mae_x"     ? &m.est.mae_axis_m.x()
                  : name == "est_mae_y"     ? &m.est.mae_axis_m.y()
                  : name == "est_mae_z"     ? &m.est.mae_axis_m.z()
                                            : nullptr;
  if (!field) {
    metricValue(m, name);  // throws the message naming the valid keys
    throw std::invalid_argument("setMetricValue: metric '" + name + "' cannot be set");
  }
  *field = value;
}

}  // namespace y6sim
