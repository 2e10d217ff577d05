// The trajectory framework: pieces (holds, legs, curves) placed in time, the speed planning of the
// legs, corners, the path polyline, the YAML reader that dispatches to the kind registry
// (src/scenario/trajectories/, one file per kind), and the older factories.
#include "y6sim/scenario/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <tuple>

#include "scenario/trajectories/kind.hpp"
#include "y6sim/scenario/loaders.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {

std::vector<const TrajectoryKindSpec*> generatedTrajectoryKinds();  // generated from the folder

namespace {

constexpr double kJoinTolerance_m = kTrajectoryJoinTolerance_m;
constexpr double kJumpTolerance_m_s = 1e-9;  // smaller velocity differences are not corners

std::string fmt(double x) { return numberText(x); }
std::string fmt(const Eigen::Vector3d& p) { return pointText(p); }

std::string kindName(const TrajectoryElement& e) {
  if (const auto* c = std::get_if<CurveSpec>(&e.spec)) return c->kind;
  static const char* const names[] = {"hover", "line", "polyline", "zigzag", "circle"};
  return names[e.spec.index()];
}

/// Gauss-Legendre nodes and weights on [0, 1] (5 points: exact for degree 9).
constexpr double kGaussX[5] = {0.04691007703066800, 0.23076534494715845, 0.5, 0.76923465505284155, 0.95308992296933200};
constexpr double kGaussW[5] = {0.11846344252809454, 0.23931433524968324, 0.28444444444444444, 0.23931433524968324,
                               0.11846344252809454};

/// Arc length of a curve between two of its times (composite 5-point Gauss-Legendre over `cells`).
double curveLength(const TrajectoryCurve& c, double a, double b, int cells) {
  double l = 0.0;
  const double h = (b - a) / cells;
  for (int i = 0; i < cells; ++i) {
    for (int k = 0; k < 5; ++k) l += h * kGaussW[k] * c.at(a + h * (i + kGaussX[k])).v_W.norm();
  }
  return l;
}

class PiecewiseTrajectory final : public Trajectory {
 public:
  PiecewiseTrajectory(std::vector<Piece> pieces, std::vector<TrajectorySegment> segments,
                      std::vector<TrajectoryCorner> corners)
      : pieces_(std::move(pieces)), segments_(std::move(segments)), corners_(std::move(corners)) {
    duration_ = pieces_.back().t0_s + pieces_.back().duration_s;
    for (const Piece& p : pieces_) {
      if (p.moving) length_ += p.geometry.length_m;
      if (!p.curve) continue;
      const std::vector<double> br = p.curve->breaks_s();
      std::vector<double> lengths;
      // 16 cells per smooth interval; one for a sampled file of many short intervals (each a
      // polynomial of low degree), so that 10^5 samples cost 5 10^5 evaluations.
      const int cells = br.size() > 257 ? 1 : 16;
      for (std::size_t k = 1; k < br.size(); ++k) lengths.push_back(curveLength(*p.curve, br[k - 1], br[k], cells));
      for (double l : lengths) length_ += l;
      curve_lengths_.push_back(std::move(lengths));
    }
  }

  ReferenceSample sample(double t_s) const override {
    if (!(t_s > 0.0)) return atRest(pieces_.front(), pieces_.front().startPoint(), true);
    if (t_s >= duration_) return atRest(pieces_.back(), pieces_.back().endPoint(), false);
    // The last piece starting at or before t: a zero-length piece gives way to the one after it.
    const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t_s,
                                     [](double t, const Piece& p) { return t < p.t0_s; });
    const Piece& p = *(it - 1);
    return p.at(t_s - p.t0_s);
  }
  double duration_s() const override { return duration_; }
  std::vector<TrajectorySegment> segments() const override { return segments_; }
  std::vector<TrajectoryCorner> corners() const override { return corners_; }
  double pathLength_m() const override { return length_; }

  std::vector<Eigen::Vector3d> pathPolyline(double max_spacing_m) const override {
    if (!(max_spacing_m > 0.0)) throw std::invalid_argument("pathPolyline: max_spacing_m must be positive");
    std::vector<Eigen::Vector3d> pts{pieces_.front().startPoint()};
    std::size_t curve = 0;
    for (const Piece& p : pieces_) {
      if (p.curve) {
        addCurvePoints(p, curve_lengths_[curve++], max_spacing_m, pts);
        continue;
      }
      if (!p.moving) continue;
      // n equal steps in s: each chord is at most the arc step, and an arc chord of length c
      // stays within c^2 / (8 r) of the arc.
      const double n = std::max(1.0, std::ceil(p.geometry.length_m / max_spacing_m));
      for (double k = 1; k <= n; ++k) pts.push_back(p.geometry.point(p.geometry.length_m * k / n));
    }
    return pts;
  }

 private:
  /// A curve's points: per smooth interval, n equal steps in time with n from its arc length
  /// (1.25 steps per spacing), doubled until every chord is within the spacing (at most 2^20).
  static void addCurvePoints(const Piece& p, const std::vector<double>& lengths, double spacing,
                             std::vector<Eigen::Vector3d>& pts) {
    const std::vector<double> br = p.curve->breaks_s();
    for (std::size_t k = 1; k < br.size(); ++k) {
      std::size_t n = static_cast<std::size_t>(std::max(1.0, std::ceil(1.25 * lengths[k - 1] / spacing)));
      n = std::min<std::size_t>(n, std::size_t{1} << 20);
      const std::size_t first = pts.size();
      for (;;) {
        pts.resize(first);
        double gap = 0.0;
        Eigen::Vector3d prev = pts.back();
        for (std::size_t i = 1; i <= n; ++i) {
          const double tau = br[k - 1] + (br[k] - br[k - 1]) * static_cast<double>(i) / static_cast<double>(n);
          const Eigen::Vector3d q = p.curve->at(tau).p_W + p.offset_W;
          gap = std::max(gap, (q - prev).norm());
          pts.push_back(q);
          prev = q;
        }
        if (gap <= spacing || n >= (std::size_t{1} << 20)) break;
        n *= 2;
      }
    }
  }

  /// Before the start or after the end: the first / last point at rest, with its yaw.
  static ReferenceSample atRest(const Piece& p, const Eigen::Vector3d& where, bool at_start) {
    ReferenceSample r;
    r.p_W = where;
    r.yaw_rad = p.yaw_rad;
    if (p.curve && p.own_yaw) r.yaw_rad = p.at(at_start ? 0.0 : p.duration_s).yaw_rad;
    return r;
  }

  std::vector<Piece> pieces_;
  std::vector<TrajectorySegment> segments_;
  std::vector<TrajectoryCorner> corners_;
  std::vector<std::vector<double>> curve_lengths_;  ///< per curve piece, per smooth interval (m)
  double duration_ = 0.0;
  double length_ = 0.0;
};

class FunctionTrajectory final : public Trajectory {
 public:
  FunctionTrajectory(std::function<ReferenceSample(double)> f, double duration) : f_(std::move(f)), duration_(duration) {}
  ReferenceSample sample(double t_s) const override { return f_(t_s); }
  double duration_s() const override { return duration_; }
  std::vector<TrajectorySegment> segments() const override { return {{"function", 0.0, duration_}}; }
  std::vector<TrajectoryCorner> corners() const override { return {}; }

  std::vector<Eigen::Vector3d> pathPolyline(double max_spacing_m) const override {
    if (!(max_spacing_m > 0.0)) throw std::invalid_argument("pathPolyline: max_spacing_m must be positive");
    // No geometry to subdivide: sample in time, halving the step until the points are close
    // enough (or 2^20 steps, for a function that jumps).
    std::vector<Eigen::Vector3d> pts;
    for (std::size_t n = 64;; n *= 2) {
      pts.clear();
      double gap = 0.0;
      for (std::size_t k = 0; k <= n; ++k) {
        pts.push_back(f_(duration_ * static_cast<double>(k) / static_cast<double>(n)).p_W);
        if (k > 0) gap = std::max(gap, (pts[k] - pts[k - 1]).norm());
      }
      if (gap <= max_spacing_m || n >= (std::size_t{1} << 20)) return pts;
    }
  }
  double pathLength_m() const override {
    const std::vector<Eigen::Vector3d> pts = pathPolyline(1e-3);
    double l = 0.0;
    for (std::size_t k = 1; k < pts.size(); ++k) l += (pts[k] - pts[k - 1]).norm();
    return l;
  }

 private:
  std::function<ReferenceSample(double)> f_;
  double duration_;
};

const std::vector<std::string> kSpeedProfiles{"trapezoid", "step", "jerk_limited"};

SpeedProfileKind parseSpeedProfile(const std::string& name) {
  return name == "step" ? SpeedProfileKind::kStep
                        : name == "jerk_limited" ? SpeedProfileKind::kJerkLimited : SpeedProfileKind::kTrapezoid;
}

/// Sequence-level (or single-element) speed_profile and jerk_limit_m_s3.
SpeedProfileOptions readProfileOptions(ConfigMap& m) {
  SpeedProfileOptions o;
  o.kind = parseSpeedProfile(m.choice("speed_profile", kSpeedProfiles, "trapezoid"));
  o.jerk_limit_m_s3 = m.positive("jerk_limit_m_s3", o.jerk_limit_m_s3);
  return o;
}

std::vector<std::string> kindChoices(bool with_sequence) {
  std::vector<std::string> kinds;
  for (const TrajectoryKindSpec* k : trajectoryKinds()) kinds.push_back(k->name);
  if (with_sequence) kinds.emplace_back("sequence");
  return kinds;
}

/// Reads one element's keys from `m` (the element map, or the trajectory map itself for a
/// single-element trajectory). In a sequence start points may be omitted.
TrajectoryElement readElement(ConfigMap& m, const std::string& kind, bool in_sequence) {
  TrajectoryElement e;
  e.name = m.string("name", "");
  if (m.has("yaw_deg")) e.yaw_rad = kDegToRad * m.number("yaw_deg");
  if (m.has("accel_limit_m_s2")) e.accel_limit_m_s2 = m.positive("accel_limit_m_s2");
  if (m.has("speed_profile")) e.speed_profile = parseSpeedProfile(m.choice("speed_profile", kSpeedProfiles));
  if (m.has("jerk_limit_m_s3")) e.jerk_limit_m_s3 = m.positive("jerk_limit_m_s3");
  KindReadContext ctx;
  ctx.in_sequence = in_sequence;
  findTrajectoryKind(kind)->read(m, ctx, e);
  if (const auto* c = std::get_if<CurveSpec>(&e.spec)) {
    // A curve keeps its own timing (and, unless fixed, its own yaw): these keys would do nothing.
    for (const char* key : {"accel_limit_m_s2", "speed_profile", "jerk_limit_m_s3"}) {
      if (m.has(key)) m.fail(key, "applies to the leg kinds only (hover, line, polyline, zigzag, circle); a " + kind + " keeps its own timing");
    }
    if (c->own_yaw && m.has("yaw_deg")) {
      m.fail("yaw_deg", "this " + kind + " has its own yaw (yaw: given or tangent); drop yaw_deg or set yaw: fixed");
    }
  }
  return e;
}

/// makeSequence, with its errors located at the element (or the key) they concern.
std::unique_ptr<Trajectory> build(const std::vector<TrajectoryElement>& elements, double accel,
                                  const SpeedProfileOptions& profile, std::vector<ConfigMap*> maps) {
  try {
    return makeSequence(elements, accel, profile);
  } catch (const TrajectoryError& e) {
    const ConfigMap& at = *maps.at(e.element());
    if (!e.key().empty() && at.has(e.key())) at.fail(e.key(), e.reason(), e.got());
    // An absent key (e.g. a start point left to the previous element) is reported at its map.
    throw ConfigError(formatConfigError(at.fileOf(at.path()), at.mark(), e.key().empty() ? at.path() : at.keyPath(e.key()),
                                        e.reason(), e.got()));
  }
}

}  // namespace

// ---- Legs -------------------------------------------------------------------------------------

JerkRamp::JerkRamp(double dv, double a, double jerk) : j(jerk) {
  if (dv >= a * a / jerk) {
    a_peak = a;
    t1 = a / jerk;
    t2 = dv / a - t1;
  } else {
    a_peak = std::sqrt(dv * jerk);
    t1 = a_peak / jerk;
  }
}

void JerkRamp::at(double tau, double& s, double& v, double& acc, double& jerk) const {
  const double v1 = 0.5 * j * t1 * t1, s1 = j * t1 * t1 * t1 / 6.0;
  if (tau < t1) {
    acc = j * tau;
    v = 0.5 * j * tau * tau;
    s = j * tau * tau * tau / 6.0;
    jerk = j;
    return;
  }
  const double tb = std::min(tau - t1, t2);
  const double v2 = v1 + a_peak * t2, s2 = s1 + v1 * t2 + 0.5 * a_peak * t2 * t2;
  if (tau < t1 + t2) {
    acc = a_peak;
    v = v1 + a_peak * tb;
    s = s1 + v1 * tb + 0.5 * a_peak * tb * tb;
    jerk = 0.0;
    return;
  }
  const double tc = std::min(tau - t1 - t2, t1);
  acc = a_peak - j * tc;
  v = v2 + a_peak * tc - 0.5 * j * tc * tc;
  s = s2 + v2 * tc + 0.5 * a_peak * tc * tc - j * tc * tc * tc / 6.0;
  jerk = tau - t1 - t2 < t1 ? -j : 0.0;
}

void SpeedProfile::at(double tau, double length_m, double& s, double& sd, double& sdd, double& sddd) const {
  sddd = 0.0;
  if (!std::isinf(jerk_m_s3)) {
    double rs = 0.0, rv = 0.0, ra = 0.0, rj = 0.0;
    if (tau < t_acc_s) {
      up.at(tau, rs, rv, ra, rj);
      s = v_in_m_s * tau + rs;
      sd = v_in_m_s + rv;
      sdd = ra;
      sddd = rj;
    } else if (tau < t_acc_s + t_cruise_s || t_dec_s <= 0.0) {
      s = d_acc_m + v_m_s * (tau - t_acc_s);
      sd = v_m_s;
      sdd = 0.0;
    } else {
      const double td = std::min(tau - t_acc_s - t_cruise_s, t_dec_s);
      down.at(td, rs, rv, ra, rj);
      s = d_acc_m + d_cruise_m + v_m_s * td - rs;
      sd = v_m_s - rv;
      sdd = -ra;
      sddd = -rj;
    }
  } else if (tau < t_acc_s) {
    s = v_in_m_s * tau + 0.5 * accel_m_s2 * tau * tau;
    sd = v_in_m_s + accel_m_s2 * tau;
    sdd = accel_m_s2;
  } else if (tau < t_acc_s + t_cruise_s || t_dec_s <= 0.0) {
    s = d_acc_m + v_m_s * (tau - t_acc_s);
    sd = v_m_s;
    sdd = 0.0;
  } else {
    const double td = std::min(tau - t_acc_s - t_cruise_s, t_dec_s);
    s = d_acc_m + d_cruise_m + v_m_s * td - 0.5 * accel_m_s2 * td * td;
    sd = v_m_s - accel_m_s2 * td;
    sdd = -accel_m_s2;
  }
  s = std::clamp(s, 0.0, length_m);
}

ReferenceSample Piece::at(double tau) const {
  if (curve) {
    ReferenceSample r = curve->at(std::clamp(tau, 0.0, duration_s));
    r.p_W += offset_W;
    if (!own_yaw) r.yaw_rad = yaw_rad;
    return r;
  }
  ReferenceSample r;
  r.yaw_rad = yaw_rad;
  if (!moving) {
    r.p_W = hold_W;
    return r;
  }
  double s = 0.0, sd = 0.0, sdd = 0.0, sddd = 0.0;
  profile.at(std::clamp(tau, 0.0, duration_s), geometry.length_m, s, sd, sdd, sddd);
  geometry.kinematics(s, sd, sdd, sddd, r);
  return r;
}

Eigen::Vector3d Piece::startPoint() const {
  if (curve) return curve->at(0.0).p_W + offset_W;
  return moving ? geometry.point(0.0) : hold_W;
}

Eigen::Vector3d Piece::endPoint() const {
  if (curve) return curve->at(duration_s).p_W + offset_W;
  return moving ? geometry.point(geometry.length_m) : hold_W;
}

// ---- Building the pieces of a sequence --------------------------------------------------------

SequenceBuilder::SequenceBuilder(double accel_limit_m_s2, const SpeedProfileOptions& profile)
    : default_accel_(accel_limit_m_s2), default_profile_(profile) {}

void SequenceBuilder::add(std::size_t index, const TrajectoryElement& e) {
  index_ = index;
  name_ = e.name.empty() ? kindName(e) + "_" + std::to_string(index) : e.name;
  names_.push_back(name_);
  accel_ = e.accel_limit_m_s2.value_or(default_accel_);
  if (!(accel_ > 0.0)) fail("accel_limit_m_s2", "must be positive", fmt(accel_));
  const SpeedProfileKind kind = e.speed_profile.value_or(default_profile_.kind);
  jerk_ = std::numeric_limits<double>::infinity();
  if (kind == SpeedProfileKind::kStep) accel_ = std::numeric_limits<double>::infinity();
  if (kind == SpeedProfileKind::kJerkLimited) {
    jerk_ = e.jerk_limit_m_s3.value_or(default_profile_.jerk_limit_m_s3);
    if (!(jerk_ > 0.0) || !std::isfinite(jerk_)) fail("jerk_limit_m_s3", "must be positive and finite", fmt(jerk_));
    if (std::isinf(accel_)) fail("accel_limit_m_s2", "must be finite with speed_profile jerk_limited", fmt(accel_));
  }
  if (e.yaw_rad) {
    if (!std::isfinite(*e.yaw_rad)) fail("yaw_deg", "must be a finite number", fmt(*e.yaw_rad));
    yaw_ = *e.yaw_rad;
  }
  if (const auto* c = std::get_if<CurveSpec>(&e.spec)) {
    addCurve(*c);
    return;
  }
  for (const TrajectoryKindSpec* k : trajectoryKinds()) {
    if (k->add && k->variant_index == e.spec.index()) {
      k->add(*this, e);
      return;
    }
  }
  fail("kind", "no registered kind builds this element", kindName(e));
}

std::unique_ptr<Trajectory> SequenceBuilder::finish() {
  planSpeeds();
  std::vector<TrajectorySegment> segments;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    TrajectorySegment seg{names_[i], 0.0, 0.0};
    bool first = true;
    for (const Piece& p : pieces_) {
      if (p.element != i) continue;
      if (first) seg.t_start_s = p.t0_s;
      seg.t_end_s = p.t0_s + p.duration_s;
      first = false;
    }
    segments.push_back(seg);
  }
  return std::make_unique<PiecewiseTrajectory>(std::move(pieces_), std::move(segments), findCorners());
}

void SequenceBuilder::fail(const std::string& key, const std::string& what, const std::string& got) const {
  throw TrajectoryError(index_, key, what, got);
}

void SequenceBuilder::requirePoint(const Eigen::Vector3d& p, const std::string& key) const {
  if (!p.allFinite()) fail(key, "must be finite numbers", fmt(p));
}

Eigen::Vector3d SequenceBuilder::start(const std::optional<Eigen::Vector3d>& given, const std::string& key) const {
  if (given) {
    requirePoint(*given, key);
    if (cursor_ && (*given - *cursor_).norm() > kJoinTolerance_m) {
      fail(key, "element '" + name_ + "' must start where the previous one ends, " + fmt(*cursor_), fmt(*given));
    }
    return *given;
  }
  if (!cursor_) fail(key, "is required for the first element (nothing precedes it to start from)");
  return *cursor_;
}

void SequenceBuilder::requirePositive(double x, const std::string& key) const {
  if (!(x > 0.0) || !std::isfinite(x)) fail(key, "must be positive", fmt(x));
}

Piece SequenceBuilder::newPiece(const std::string& label) const {
  Piece p;
  p.element = index_;
  p.label = label;
  p.yaw_rad = yaw_;
  p.accel_m_s2 = accel_;
  p.jerk_m_s3 = jerk_;
  return p;
}

void SequenceBuilder::addHold(const Eigen::Vector3d& point, double duration_s) {
  Piece p = newPiece("hover '" + name_ + "'");
  p.hold_W = point;
  p.duration_s = duration_s;
  pieces_.push_back(p);
  cursor_ = p.hold_W;
}

void SequenceBuilder::addLeg(const LegGeometry& g, double speed_m_s, const std::string& label) {
  Piece p = newPiece(label);
  p.moving = true;
  p.geometry = g;
  p.profile.v_m_s = speed_m_s;
  pieces_.push_back(p);
  cursor_ = p.endPoint();
}

void SequenceBuilder::addLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double speed_m_s,
                              const std::string& label) {
  LegGeometry g;
  g.p0_W = a;
  g.length_m = (b - a).norm();
  g.u_W = (b - a) / g.length_m;
  addLeg(g, speed_m_s, label);
}

void SequenceBuilder::addCurve(const CurveSpec& c) {
  if (!c.curve) fail(c.start_key, "the element has no curve");
  const double d = c.curve->duration_s();
  if (!(d > 0.0) || !std::isfinite(d)) fail(c.start_key, "the curve must last a positive, finite time", fmt(d) + " s");
  Piece p = newPiece(c.kind + " '" + name_ + "'");
  p.curve = c.curve;
  p.duration_s = d;
  p.own_yaw = c.own_yaw;
  const Eigen::Vector3d p0 = c.curve->at(0.0).p_W;
  requirePoint(p0, c.start_key);
  if (c.relative) {
    if (!cursor_) fail(c.start_key, "is required for the first element (nothing precedes it to start from)");
    p.offset_W = *cursor_ - p0;
  } else if (cursor_ && (p0 - *cursor_).norm() > kJoinTolerance_m) {
    fail(c.start_key, "element '" + name_ + "' must start where the previous one ends, " + fmt(*cursor_), fmt(p0));
  }
  if (c.own_yaw) yaw_ = c.curve->at(d).yaw_rad;  // a later element without yaw_deg keeps the end's
  pieces_.push_back(p);
  cursor_ = p.endPoint();
}

void SequenceBuilder::addPolyline(const std::vector<Eigen::Vector3d>& w, const std::vector<double>& speeds,
                                  const std::string& kind, const std::string& points_key,
                                  const std::string& speeds_key, double blend_radius_m) {
  const std::size_t legs = w.size() - 1;
  for (std::size_t k = 0; k < w.size(); ++k) requirePoint(w[k], points_key);
  if (speeds.size() != 1 && speeds.size() != legs) {
    fail(speeds_key, "expected one speed per leg (" + std::to_string(legs) + ") or one for all legs",
         "a list of " + std::to_string(speeds.size()));
  }
  for (double v : speeds) requirePositive(v, speeds_key);
  if (!(blend_radius_m >= 0.0) || !std::isfinite(blend_radius_m)) fail("blend_radius_m", "must not be negative", fmt(blend_radius_m));
  for (std::size_t k = 0; k < legs; ++k) {
    if ((w[k + 1] - w[k]).norm() <= kJoinTolerance_m) {
      fail(points_key, "waypoints " + std::to_string(k) + " and " + std::to_string(k + 1) + " coincide", fmt(w[k]));
    }
  }
  auto speedOf = [&](std::size_t k) { return speeds.size() == 1 ? speeds[0] : speeds[k]; };
  auto dirOf = [&](std::size_t k) -> Eigen::Vector3d { return (w[k + 1] - w[k]).normalized(); };
  // Corner blending: at interior waypoint k the arc of radius r tangent to both legs starts
  // d_k = r tan(theta / 2) before the corner and ends d_k after it (theta the turn angle).
  std::vector<double> d(w.size(), 0.0);
  if (blend_radius_m > 0.0) {
    for (std::size_t k = 1; k < legs; ++k) {
      const Eigen::Vector3d u1 = dirOf(k - 1), u2 = dirOf(k);
      const double turn = std::acos(std::clamp(u1.dot(u2), -1.0, 1.0));
      if (turn < 1e-9) continue;
      if (std::abs(u1.z()) > 1e-9 || std::abs(u2.z()) > 1e-9) {
        fail("blend_radius_m", "corners can be blended only between horizontal legs (corner " + std::to_string(k) + ")",
             fmt(blend_radius_m));
      }
      if (turn > M_PI - 1e-6) fail("blend_radius_m", "cannot blend a reversal (corner " + std::to_string(k) + ")", fmt(blend_radius_m));
      d[k] = blend_radius_m * std::tan(0.5 * turn);
    }
    for (std::size_t k = 0; k < legs; ++k) {
      const double length = (w[k + 1] - w[k]).norm();
      if (d[k] + d[k + 1] > length - kJoinTolerance_m) {
        fail("blend_radius_m",
             "leg " + std::to_string(k + 1) + " (" + fmt(length) + " m) is too short for its blends (" + fmt(d[k] + d[k + 1]) +
                 " m); lower the radius",
             fmt(blend_radius_m));
      }
    }
  }
  for (std::size_t k = 0; k < legs; ++k) {
    const std::string label = kind + " '" + name_ + "'" +
                              (legs > 1 ? " leg " + std::to_string(k + 1) + " of " + std::to_string(legs) : "");
    const Eigen::Vector3d u = dirOf(k);
    addLine(w[k] + d[k] * u, w[k + 1] - d[k + 1] * u, speedOf(k), label);
    if (k + 1 < legs && d[k + 1] > 0.0) {
      const Eigen::Vector3d u2 = dirOf(k + 1);
      const Eigen::Vector3d a = w[k + 1] - d[k + 1] * u;
      const double turn = std::acos(std::clamp(u.dot(u2), -1.0, 1.0));
      LegGeometry g;
      g.arc = true;
      g.radius_m = blend_radius_m;
      g.sense = u.x() * u2.y() - u.y() * u2.x() > 0.0 ? 1.0 : -1.0;  // turn to the left: counter-clockwise
      // The centre is r to the inside of the incoming leg at the arc's start.
      const Eigen::Vector3d inward = g.sense * Eigen::Vector3d(-u.y(), u.x(), 0.0);
      g.centre_W = a + blend_radius_m * inward;
      g.theta0_rad = std::atan2(a.y() - g.centre_W.y(), a.x() - g.centre_W.x());
      g.length_m = blend_radius_m * turn;
      addLeg(g, std::min(speedOf(k), speedOf(k + 1)), kind + " '" + name_ + "' blend " + std::to_string(k + 1));
    }
  }
}

/// Junction speeds (the lower leg speed, 0 next to a hold, a curve or at either end), then each
/// leg's trapezoid and the times.
void SequenceBuilder::planSpeeds() {
  double t = 0.0;
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    Piece& p = pieces_[k];
    p.t0_s = t;
    if (p.moving) {
      SpeedProfile& f = p.profile;
      const double v = f.v_m_s;
      const double a = p.accel_m_s2;
      const bool prev_moving = k > 0 && pieces_[k - 1].moving;
      const bool next_moving = k + 1 < pieces_.size() && pieces_[k + 1].moving;
      f.accel_m_s2 = a;
      f.jerk_m_s3 = p.jerk_m_s3;
      if (std::isinf(a)) {
        f.v_in_m_s = f.v_out_m_s = v;
      } else if (!std::isinf(p.jerk_m_s3)) {
        f.v_in_m_s = prev_moving ? std::min(v, pieces_[k - 1].profile.v_m_s) : 0.0;
        f.v_out_m_s = next_moving ? std::min(v, pieces_[k + 1].profile.v_m_s) : 0.0;
        if (v > f.v_in_m_s) f.up = JerkRamp(v - f.v_in_m_s, a, p.jerk_m_s3);
        if (v > f.v_out_m_s) f.down = JerkRamp(v - f.v_out_m_s, a, p.jerk_m_s3);
        f.t_acc_s = v > f.v_in_m_s ? f.up.duration() : 0.0;
        f.t_dec_s = v > f.v_out_m_s ? f.down.duration() : 0.0;
        f.d_acc_m = 0.5 * (v + f.v_in_m_s) * f.t_acc_s;
      } else {
        f.v_in_m_s = prev_moving ? std::min(v, pieces_[k - 1].profile.v_m_s) : 0.0;
        f.v_out_m_s = next_moving ? std::min(v, pieces_[k + 1].profile.v_m_s) : 0.0;
        f.t_acc_s = (v - f.v_in_m_s) / a;
        f.t_dec_s = (v - f.v_out_m_s) / a;
        f.d_acc_m = (v * v - f.v_in_m_s * f.v_in_m_s) / (2.0 * a);
      }
      const double d_dec = std::isinf(a)                ? 0.0
                           : !std::isinf(p.jerk_m_s3) ? 0.5 * (v + f.v_out_m_s) * f.t_dec_s
                                                      : (v * v - f.v_out_m_s * f.v_out_m_s) / (2.0 * a);
      const double length = p.geometry.length_m;
      if (f.d_acc_m + d_dec > length * (1.0 + 1e-12)) {
        const double need = (2.0 * v * v - f.v_in_m_s * f.v_in_m_s - f.v_out_m_s * f.v_out_m_s) / (2.0 * length);
        index_ = p.element;
        fail("",
             p.label + " (" + fmt(length) + " m) is too short to go " + fmt(f.v_in_m_s) + " -> " + fmt(v) + " -> " +
                 fmt(f.v_out_m_s) + " m/s at " + fmt(a) + " m/s^2: that needs " + fmt(f.d_acc_m + d_dec) +
                 " m; lower the speed, lengthen the leg or set accel_limit_m_s2 >= " + fmt(need),
             "accel_limit_m_s2 " + fmt(a));
      }
      f.d_cruise_m = std::max(0.0, length - f.d_acc_m - d_dec);
      f.t_cruise_s = f.d_cruise_m / v;
      p.duration_s = f.duration();
    }
    t += p.duration_s;
  }
}

/// Every junction where the velocity differs on its two sides, plus steps at the two ends.
std::vector<TrajectoryCorner> SequenceBuilder::findCorners() const {
  std::vector<TrajectoryCorner> out;
  std::vector<int> count(names_.size(), 0);
  const Piece& first = pieces_.front();
  if (first.at(0.0).v_W.norm() > kJumpTolerance_m_s) out.push_back({names_[first.element] + ".start", 0.0, first.startPoint()});
  for (std::size_t k = 1; k < pieces_.size(); ++k) {
    const Piece& a = pieces_[k - 1];
    const Piece& b = pieces_[k];
    if ((a.at(a.duration_s).v_W - b.at(0.0).v_W).norm() <= kJumpTolerance_m_s) continue;
    const std::string name = a.element == b.element
                                 ? names_[a.element] + ".corner_" + std::to_string(++count[a.element])
                                 : names_[a.element] + "->" + names_[b.element];
    out.push_back({name, b.t0_s, b.startPoint()});
  }
  const Piece& last = pieces_.back();
  if (last.at(last.duration_s).v_W.norm() > kJumpTolerance_m_s) {
    out.push_back({names_[last.element] + ".end", last.t0_s + last.duration_s, last.endPoint()});
  }
  return out;
}

// ---- The registry and the reading helpers -------------------------------------------------------

std::string pointText(const Eigen::Vector3d& p) {
  return "[" + numberText(p.x()) + ", " + numberText(p.y()) + ", " + numberText(p.z()) + "]";
}

const std::vector<const TrajectoryKindSpec*>& trajectoryKinds() {
  static const std::vector<const TrajectoryKindSpec*> kinds = [] {
    std::vector<const TrajectoryKindSpec*> k = generatedTrajectoryKinds();
    std::sort(k.begin(), k.end(), [](const auto* a, const auto* b) { return std::tie(a->order, a->name) < std::tie(b->order, b->name); });
    return k;
  }();
  return kinds;
}

const TrajectoryKindSpec* findTrajectoryKind(const std::string& name) {
  for (const TrajectoryKindSpec* k : trajectoryKinds()) {
    if (k->name == name) return k;
  }
  return nullptr;
}

std::vector<std::string> trajectoryKindNames() { return kindChoices(false); }

std::vector<Eigen::Vector3d> readPoints(ConfigMap& m, const std::string& key, std::size_t min_size) {
  const YAML::Node list = m.node(key);
  if (!list.IsSequence()) m.failAt(list, key, "expected a list of [x, y, z] points", describeNode(list));
  if (list.size() < min_size) {
    m.failAt(list, key, "expected at least " + std::to_string(min_size) + " waypoints", describeNode(list));
  }
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    if (!item.IsSequence() || item.size() != 3) m.failAt(item, item_key, "expected a list of 3 numbers", describeNode(item));
    Eigen::Vector3d p;
    for (int c = 0; c < 3; ++c) {
      p[c] = m.numberAt(item[c], item_key + "[" + std::to_string(c) + "]");
    }
    out.push_back(p);
  }
  return out;
}

std::optional<Eigen::Vector3d> readStartPoint(ConfigMap& m, const std::string& key, const KindReadContext& ctx) {
  if (!ctx.in_sequence) return m.vec3(key);
  if (!m.has(key)) return std::nullopt;
  return m.vec3(key);
}

std::string readFilePath(ConfigMap& m, const std::string& key) {
  const std::string file = m.string(key);
  const std::filesystem::path p = std::filesystem::path(m.fileOf(m.keyPath(key))).parent_path() / file;
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(p, ec);
  if (!std::filesystem::exists(st)) m.fail(key, "file not found", "'" + file + "' (" + p.string() + ")");
  if (!std::filesystem::is_regular_file(st)) m.fail(key, "not a regular file", "'" + file + "' (" + p.string() + ")");
  return p.string();
}

// ---- Public entry points ------------------------------------------------------------------------

TrajectoryError::TrajectoryError(std::size_t element, std::string key, const std::string& what, std::string got)
    : std::invalid_argument("element " + std::to_string(element) + (key.empty() ? "" : " " + key) + ": " + what +
                            (got.empty() ? "" : ", got " + got)),
      element_(element),
      key_(std::move(key)),
      reason_(what),
      got_(std::move(got)) {}

std::unique_ptr<Trajectory> makeSequence(const std::vector<TrajectoryElement>& elements, double accel_limit_m_s2,
                                         const SpeedProfileOptions& profile) {
  if (elements.empty()) throw TrajectoryError(0, "elements", "a trajectory needs at least one element", "none");
  SequenceBuilder b(accel_limit_m_s2, profile);
  for (std::size_t i = 0; i < elements.size(); ++i) b.add(i, elements[i]);
  return b.finish();
}

std::unique_ptr<Trajectory> loadTrajectory(ConfigMap& m) {
  const std::string kind = m.choice("kind", kindChoices(true));
  if (kind != "sequence") {
    TrajectoryElement e = readElement(m, kind, false);
    if (e.name.empty()) e.name = kind;
    const double accel = e.accel_limit_m_s2.value_or(kDefaultAccelLimit_m_s2);
    m.finish();
    return build({e}, accel, SpeedProfileOptions{}, {&m});
  }
  const double accel = m.positive("accel_limit_m_s2", kDefaultAccelLimit_m_s2);
  const SpeedProfileOptions profile = readProfileOptions(m);
  const YAML::Node listed = m.peek("elements");
  if (listed.IsDefined() && listed.IsSequence() && listed.size() > kMaxTrajectoryElements) {
    m.fail("elements",
           "at most " + std::to_string(kMaxTrajectoryElements) + " elements (each is a segment of every run's metrics)",
           "a list of " + std::to_string(listed.size()));
  }
  std::vector<ConfigMap> items = m.mapList("elements", 1);
  m.finish();
  std::vector<TrajectoryElement> elements;
  std::vector<ConfigMap*> maps;
  const std::vector<std::string> kinds = kindChoices(false);
  for (ConfigMap& item : items) {
    elements.push_back(readElement(item, item.choice("kind", kinds), true));
    item.finish();
    maps.push_back(&item);
  }
  std::unique_ptr<Trajectory> traj = build(elements, accel, profile, maps);
  // Each element is a segment of every run's metrics, by its name: two of one name (written, or
  // written and made up, `line_1`) would be one segment twice in every output. Reported at the
  // second one's name (or at the written name that took the made-up one).
  const std::vector<TrajectorySegment> segments = traj->segments();
  for (std::size_t j = 0; j < segments.size() && j < maps.size(); ++j) {
    const std::string& n = segments[j].name;
    const bool fault_name = n.rfind("fault_", 0) == 0 && n.size() > 6 && n.find_first_not_of("0123456789", 6) == std::string::npos;
    if ((n == "whole" || fault_name) && maps[j]->has("name")) {
      maps[j]->fail("name", "is the name of a segment of every run (the whole flight, or a fault's from its onset): give the element another", "'" + n + "'");
    }
    for (std::size_t i = 0; i < j; ++i) {
      if (segments[i].name != segments[j].name) continue;
      const std::size_t blamed = maps[j]->has("name") || !maps[i]->has("name") ? j : i;
      const std::size_t other = blamed == j ? i : j;
      const std::string what = "is also the name of element " + std::to_string(other) + " (" +
                               maps[other]->location(maps[other]->has("name") ? "name" : "kind") +
                               "): each element is a segment of the metrics and needs a name of its own";
      if (maps[blamed]->has("name")) maps[blamed]->fail("name", what, "'" + segments[j].name + "'");
      maps[blamed]->fail("kind", "its segment's made-up name '" + segments[j].name + "' " + what);
    }
  }
  return traj;
}

std::unique_ptr<Trajectory> makeHover(const Eigen::Vector3d& p_W, double duration_s, double yaw_rad) {
  TrajectoryElement e;
  e.name = "hover";
  e.spec = HoverSpec{p_W, duration_s};
  e.yaw_rad = yaw_rad;
  return makeSequence({e});
}

std::unique_ptr<Trajectory> makeCircle(const Eigen::Vector3d& centre_W, double radius_m, double speed_m_s,
                                       double turns, double hold_s) {
  std::vector<TrajectoryElement> elements;
  if (hold_s > 0.0) {
    TrajectoryElement hold;
    hold.name = "hold";
    hold.spec = HoverSpec{centre_W + Eigen::Vector3d(radius_m, 0.0, 0.0), hold_s};
    elements.push_back(hold);
  }
  TrajectoryElement circle;
  circle.name = "circle";
  CircleSpec c;
  c.centre_W = centre_W;
  c.radius_m = radius_m;
  c.speed_m_s = speed_m_s;
  c.turns = turns;
  circle.spec = c;
  circle.accel_limit_m_s2 = std::numeric_limits<double>::infinity();  // speed steps, as before issue 5
  elements.push_back(circle);
  return makeSequence(elements);
}

std::unique_ptr<Trajectory> makeFunctionTrajectory(std::function<ReferenceSample(double)> f, double duration_s) {
  return std::make_unique<FunctionTrajectory>(std::move(f), duration_s);
}

}  // namespace y6sim
