#include "y6sim/config/config.hpp"
#include "y6sim/scenario/trajectory.hpp"
#include "y6sim/model/units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace y6sim {
namespace {

constexpr double kJoinTolerance_m = 1e-6;  // largest gap accepted between consecutive elements
constexpr double kJumpTolerance_m_s = 1e-9;  // smaller velocity differences are not corners

std::string fmt(double x) { return numberText(x); }
std::string fmt(const Eigen::Vector3d& p) { return "[" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + "]"; }

const char* kindName(const TrajectoryElement& e) {
  static const char* const names[] = {"hover", "line", "polyline", "zigzag", "circle"};
  return names[e.spec.index()];
}

// ---- One leg: geometry and speed profile ----------------------------------------------------

/// A straight segment or a horizontal arc, parametrised by the distance s along it.
struct LegGeometry {
  bool arc = false;
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();  ///< line start (m)
  Eigen::Vector3d u_W = Eigen::Vector3d::UnitX();  ///< line unit direction
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();  ///< arc centre (m)
  double radius_m = 0.0;
  double theta0_rad = 0.0;  ///< arc start angle
  double sense = 1.0;       ///< +1 counter-clockwise seen from above, -1 clockwise
  double length_m = 0.0;

  Eigen::Vector3d point(double s) const {
    if (!arc) return p0_W + s * u_W;
    const double th = theta0_rad + sense * s / radius_m;
    return centre_W + radius_m * Eigen::Vector3d(std::cos(th), std::sin(th), 0.0);
  }

  /// p, v, a for distance s, speed ds/dt and its rate d2s/dt2: v = s' t, a = s'' t + s'^2 kappa n.
  void kinematics(double s, double sd, double sdd, ReferenceSample& out) const {
    if (!arc) {
      out.p_W = p0_W + s * u_W;
      out.v_W = sd * u_W;
      out.a_W = sdd * u_W;
      return;
    }
    const double th = theta0_rad + sense * s / radius_m;
    const Eigen::Vector3d radial(std::cos(th), std::sin(th), 0.0);
    const Eigen::Vector3d tangent = sense * Eigen::Vector3d(-std::sin(th), std::cos(th), 0.0);
    out.p_W = centre_W + radius_m * radial;
    out.v_W = sd * tangent;
    out.a_W = sdd * tangent - (sd * sd / radius_m) * radial;  // centripetal v^2 / r towards the centre
  }
};

/// A jerk-limited speed ramp from 0 to dv (> 0) at acceleration limit a and jerk limit j: the
/// acceleration rises at j, holds at a (or at the peak sqrt(dv j) when dv < a^2 / j), and falls
/// at j. Symmetric, so it covers (v_start + v_end) / 2 * duration.
struct JerkRamp {
  double a_peak = 0.0, j = 0.0, t1 = 0.0, t2 = 0.0;  ///< peak accel, jerk, rise time, hold time

  JerkRamp() = default;
  JerkRamp(double dv, double a, double jerk) : j(jerk) {
    if (dv >= a * a / jerk) {
      a_peak = a;
      t1 = a / jerk;
      t2 = dv / a - t1;
    } else {
      a_peak = std::sqrt(dv * jerk);
      t1 = a_peak / jerk;
    }
  }
  double duration() const { return 2.0 * t1 + t2; }

  /// Distance, speed gained and acceleration at tau in [0, duration()] (starting at speed 0).
  void at(double tau, double& s, double& v, double& acc) const {
    const double v1 = 0.5 * j * t1 * t1, s1 = j * t1 * t1 * t1 / 6.0;
    if (tau < t1) {
      acc = j * tau;
      v = 0.5 * j * tau * tau;
      s = j * tau * tau * tau / 6.0;
      return;
    }
    const double tb = std::min(tau - t1, t2);
    const double v2 = v1 + a_peak * t2, s2 = s1 + v1 * t2 + 0.5 * a_peak * t2 * t2;
    if (tau < t1 + t2) {
      acc = a_peak;
      v = v1 + a_peak * tb;
      s = s1 + v1 * tb + 0.5 * a_peak * tb * tb;
      return;
    }
    const double tc = std::min(tau - t1 - t2, t1);
    acc = a_peak - j * tc;
    v = v2 + a_peak * tc - 0.5 * j * tc * tc;
    s = s2 + v2 * tc + 0.5 * a_peak * tc * tc - j * tc * tc * tc / 6.0;
  }
};

/// Trapezoid: accelerate at `accel` from v_in to v, cruise, decelerate to v_out. An infinite
/// accel flies the whole leg at v (the speed steps at its ends). A finite `jerk` replaces each
/// ramp by a JerkRamp (speed_profile: jerk_limited).
struct SpeedProfile {
  double v_m_s = 0.0, v_in_m_s = 0.0, v_out_m_s = 0.0, accel_m_s2 = 0.0;
  double jerk_m_s3 = std::numeric_limits<double>::infinity();
  double t_acc_s = 0.0, t_cruise_s = 0.0, t_dec_s = 0.0;
  double d_acc_m = 0.0, d_cruise_m = 0.0;
  JerkRamp up, down;  ///< jerk-limited ramps (finite jerk only)

  double duration() const { return t_acc_s + t_cruise_s + t_dec_s; }

  /// Distance, speed and tangential acceleration at local time tau in [0, duration()].
  void at(double tau, double length_m, double& s, double& sd, double& sdd) const {
    if (!std::isinf(jerk_m_s3)) {
      atJerkLimited(tau, s, sd, sdd);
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

 private:
  void atJerkLimited(double tau, double& s, double& sd, double& sdd) const {
    double rs = 0.0, rv = 0.0, ra = 0.0;
    if (tau < t_acc_s) {
      up.at(tau, rs, rv, ra);
      s = v_in_m_s * tau + rs;
      sd = v_in_m_s + rv;
      sdd = ra;
    } else if (tau < t_acc_s + t_cruise_s || t_dec_s <= 0.0) {
      s = d_acc_m + v_m_s * (tau - t_acc_s);
      sd = v_m_s;
      sdd = 0.0;
    } else {
      const double td = std::min(tau - t_acc_s - t_cruise_s, t_dec_s);
      down.at(td, rs, rv, ra);
      s = d_acc_m + d_cruise_m + v_m_s * td - rs;
      sd = v_m_s - rv;
      sdd = -ra;
    }
  }
};

/// A hold (hover) or a leg, placed in time.
struct Piece {
  std::size_t element = 0;
  std::string label;  ///< for messages: "line 'line'" or "zigzag 'zigzag' leg 3 of 6"
  double yaw_rad = 0.0;
  double t0_s = 0.0;
  double duration_s = 0.0;
  bool moving = false;
  Eigen::Vector3d hold_W = Eigen::Vector3d::Zero();  ///< the point of a hold (m)
  LegGeometry geometry;
  SpeedProfile profile;
  double accel_m_s2 = kDefaultAccelLimit_m_s2;
  double jerk_m_s3 = std::numeric_limits<double>::infinity();  ///< finite: jerk-limited ramps

  ReferenceSample at(double tau) const {
    ReferenceSample r;
    r.yaw_rad = yaw_rad;
    if (!moving) {
      r.p_W = hold_W;
      return r;
    }
    double s = 0.0, sd = 0.0, sdd = 0.0;
    profile.at(std::clamp(tau, 0.0, duration_s), geometry.length_m, s, sd, sdd);
    geometry.kinematics(s, sd, sdd, r);
    return r;
  }
  Eigen::Vector3d startPoint() const { return moving ? geometry.point(0.0) : hold_W; }
  Eigen::Vector3d endPoint() const { return moving ? geometry.point(geometry.length_m) : hold_W; }
};

class PiecewiseTrajectory final : public Trajectory {
 public:
  PiecewiseTrajectory(std::vector<Piece> pieces, std::vector<TrajectorySegment> segments,
                      std::vector<TrajectoryCorner> corners)
      : pieces_(std::move(pieces)), segments_(std::move(segments)), corners_(std::move(corners)) {
    duration_ = pieces_.back().t0_s + pieces_.back().duration_s;
    for (const Piece& p : pieces_) length_ += p.moving ? p.geometry.length_m : 0.0;
  }

  ReferenceSample sample(double t_s) const override {
    if (!(t_s > 0.0)) return atRest(pieces_.front(), pieces_.front().startPoint());
    if (t_s >= duration_) return atRest(pieces_.back(), pieces_.back().endPoint());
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
    for (const Piece& p : pieces_) {
      if (!p.moving) continue;
      // n equal steps in s: each chord is at most the arc step, and an arc chord of length c
      // stays within c^2 / (8 r) of the arc.
      const double n = std::max(1.0, std::ceil(p.geometry.length_m / max_spacing_m));
      for (double k = 1; k <= n; ++k) pts.push_back(p.geometry.point(p.geometry.length_m * k / n));
    }
    return pts;
  }

 private:
  static ReferenceSample atRest(const Piece& p, const Eigen::Vector3d& where) {
    ReferenceSample r;
    r.p_W = where;
    r.yaw_rad = p.yaw_rad;
    return r;
  }

  std::vector<Piece> pieces_;
  std::vector<TrajectorySegment> segments_;
  std::vector<TrajectoryCorner> corners_;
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

// ---- Building the pieces of a sequence ------------------------------------------------------

class SequenceBuilder {
 public:
  SequenceBuilder(double accel_limit_m_s2, const SpeedProfileOptions& profile)
      : default_accel_(accel_limit_m_s2), default_profile_(profile) {}

  void add(std::size_t index, const TrajectoryElement& e) {
    index_ = index;
    name_ = e.name.empty() ? std::string(kindName(e)) + "_" + std::to_string(index) : e.name;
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
    std::visit([this](const auto& spec) { addSpec(spec); }, e.spec);
  }

  std::unique_ptr<Trajectory> finish() {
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

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& got = {}) const {
    throw TrajectoryError(index_, key, what, got);
  }

  void requirePoint(const Eigen::Vector3d& p, const std::string& key) const {
    if (!p.allFinite()) fail(key, "must be finite numbers", fmt(p));
  }

  /// The start of an element: the given point (which must continue the previous element) or
  /// the previous end.
  Eigen::Vector3d start(const std::optional<Eigen::Vector3d>& given, const std::string& key) const {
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

  void requirePositive(double x, const std::string& key) const {
    if (!(x > 0.0) || !std::isfinite(x)) fail(key, "must be positive", fmt(x));
  }

  Piece newPiece(const std::string& label) const {
    Piece p;
    p.element = index_;
    p.label = label;
    p.yaw_rad = yaw_;
    p.accel_m_s2 = accel_;
    p.jerk_m_s3 = jerk_;
    return p;
  }

  void addLeg(const LegGeometry& g, double speed_m_s, const std::string& label) {
    Piece p = newPiece(label);
    p.moving = true;
    p.geometry = g;
    p.profile.v_m_s = speed_m_s;
    pieces_.push_back(p);
    cursor_ = p.endPoint();
  }

  void addLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double speed_m_s, const std::string& label) {
    LegGeometry g;
    g.p0_W = a;
    g.length_m = (b - a).norm();
    g.u_W = (b - a) / g.length_m;
    addLeg(g, speed_m_s, label);
  }

  void addSpec(const HoverSpec& s) {
    Piece p = newPiece("hover '" + name_ + "'");
    p.hold_W = start(s.point_W, "point_m");
    if (!(s.duration_s >= 0.0) || !std::isfinite(s.duration_s)) fail("duration_s", "must not be negative", fmt(s.duration_s));
    p.duration_s = s.duration_s;
    pieces_.push_back(p);
    cursor_ = p.hold_W;
  }

  void addSpec(const LineSpec& s) {
    const Eigen::Vector3d a = start(s.from_W, "from_m");
    requirePoint(s.to_W, "to_m");
    if ((s.to_W - a).norm() <= kJoinTolerance_m) fail("to_m", "line has zero length: it ends where it starts", fmt(s.to_W));
    requirePositive(s.speed_m_s, "speed_m_s");
    addLine(a, s.to_W, s.speed_m_s, "line '" + name_ + "'");
  }

  void addPolyline(const std::vector<Eigen::Vector3d>& w, const std::vector<double>& speeds, const std::string& kind,
                   const std::string& points_key, const std::string& speeds_key, double blend_radius_m = 0.0) {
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

  void addSpec(const PolylineSpec& s) {
    if (s.waypoints_W.size() < 2) {
      fail("waypoints_m", "expected at least 2 waypoints", "a list of " + std::to_string(s.waypoints_W.size()));
    }
    start(s.waypoints_W.front(), "waypoints_m");
    addPolyline(s.waypoints_W, s.leg_speeds_m_s, "polyline", "waypoints_m", "leg_speeds_m_s", s.blend_radius_m);
  }

  void addSpec(const ZigzagSpec& s) {
    const Eigen::Vector3d p0 = start(s.start_W, "start_m");
    requirePositive(s.length_m, "length_m");
    requirePositive(s.amplitude_m, "amplitude_m");
    if (s.legs < 1) fail("legs", "must be at least 1", std::to_string(s.legs));
    const double c = s.centre_y_m.value_or(p0.y() + s.amplitude_m);
    if (!std::isfinite(c)) fail("centre_y_m", "must be a finite number", fmt(c));
    double edge = 0.0;  // +1: the start is on the high edge, -1: on the low edge
    if (std::abs(p0.y() - (c - s.amplitude_m)) <= kJoinTolerance_m) {
      edge = -1.0;
    } else if (std::abs(p0.y() - (c + s.amplitude_m)) <= kJoinTolerance_m) {
      edge = 1.0;
    } else {
      fail(s.centre_y_m ? "centre_y_m" : "start_m",
           "the start y must be on an edge of the zig-zag (y = " + fmt(c - s.amplitude_m) + " or " +
               fmt(c + s.amplitude_m) + ")",
           "y = " + fmt(p0.y()));
    }
    std::vector<Eigen::Vector3d> w{p0};
    for (int k = 1; k <= s.legs; ++k) {
      const double sign = (k % 2 == 1) ? -edge : edge;
      w.emplace_back(p0.x() + s.length_m * k / s.legs, c + sign * s.amplitude_m, p0.z());
    }
    addPolyline(w, {s.speed_m_s}, "zigzag", "start_m", "speed_m_s", s.blend_radius_m);
  }

  void addSpec(const CircleSpec& s) {
    requirePositive(s.radius_m, "radius_m");
    requirePositive(s.speed_m_s, "speed_m_s");
    requirePositive(s.turns, "turns");
    if (!std::isfinite(s.start_angle_rad)) fail("start_angle_deg", "must be a finite number", fmt(s.start_angle_rad));
    const Eigen::Vector3d radial(std::cos(s.start_angle_rad), std::sin(s.start_angle_rad), 0.0);
    LegGeometry g;
    g.arc = true;
    if (s.centre_W) {
      requirePoint(*s.centre_W, "centre_m");
      const Eigen::Vector3d p0 = *s.centre_W + s.radius_m * radial;
      if (cursor_ && (p0 - *cursor_).norm() > kJoinTolerance_m) {
        fail("centre_m",
             "circle '" + name_ + "' must start where the previous element ends, " + fmt(*cursor_) +
                 " (its start is centre + r (cos a0, sin a0, 0))",
             "start " + fmt(p0));
      }
      g.centre_W = *s.centre_W;
    } else {
      g.centre_W = start(std::nullopt, "centre_m") - s.radius_m * radial;
    }
    g.radius_m = s.radius_m;
    g.theta0_rad = s.start_angle_rad;
    g.sense = s.clockwise ? -1.0 : 1.0;
    g.length_m = 2.0 * M_PI * s.radius_m * s.turns;
    addLeg(g, s.speed_m_s, "circle '" + name_ + "'");
  }

  /// Junction speeds (the lower leg speed, 0 next to a hold or at either end), then each leg's
  /// trapezoid and the times.
  void planSpeeds() {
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
               p.label + " (" + fmt(length) + " m) is too short to go " + fmt(f.v_in_m_s) + " -> " + fmt(v) +
                   " -> " + fmt(f.v_out_m_s) + " m/s at " + fmt(a) + " m/s^2: that needs " + fmt(f.d_acc_m + d_dec) +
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
  std::vector<TrajectoryCorner> findCorners() const {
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

  double default_accel_;
  std::vector<Piece> pieces_;
  std::vector<std::string> names_;
  std::optional<Eigen::Vector3d> cursor_;  ///< where the previous element ended
  std::size_t index_ = 0;                  ///< element being added
  std::string name_;
  double accel_ = kDefaultAccelLimit_m_s2;
  double jerk_ = std::numeric_limits<double>::infinity();
  SpeedProfileOptions default_profile_;
  double yaw_ = 0.0;
};

// ---- YAML -----------------------------------------------------------------------------------

const std::vector<std::string> kElementKinds{"hover", "line", "polyline", "zigzag", "circle"};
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

/// A list of [x, y, z] points.
std::vector<Eigen::Vector3d> points(ConfigMap& m, const std::string& key, std::size_t min_size) {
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

std::optional<Eigen::Vector3d> optionalVec3(ConfigMap& m, const std::string& key) {
  if (!m.has(key)) return std::nullopt;
  return m.vec3(key);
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
  auto startPoint = [&](const std::string& key) {
    return in_sequence ? optionalVec3(m, key) : std::optional<Eigen::Vector3d>(m.vec3(key));
  };
  if (kind == "hover") {
    HoverSpec s;
    s.point_W = startPoint("point_m");
    // A standalone hover needs a duration; inside a sequence 0 s is a stop between two legs.
    s.duration_s = in_sequence ? m.nonNegative("duration_s") : m.positive("duration_s");
    e.spec = s;
  } else if (kind == "line") {
    LineSpec s;
    s.from_W = startPoint("from_m");
    s.to_W = m.vec3("to_m");
    s.speed_m_s = m.positive("speed_m_s");
    e.spec = s;
  } else if (kind == "polyline") {
    PolylineSpec s;
    s.waypoints_W = points(m, "waypoints_m", 2);
    if (m.has("speed_m_s") && m.has("leg_speeds_m_s")) {
      m.fail("leg_speeds_m_s", "give either speed_m_s (all legs) or leg_speeds_m_s (one per leg), not both");
    }
    if (m.has("speed_m_s")) {
      s.leg_speeds_m_s = {m.positive("speed_m_s")};
    } else {
      s.leg_speeds_m_s = m.numbers("leg_speeds_m_s", 1);
      const YAML::Node list = m.node("leg_speeds_m_s");
      const std::size_t legs = s.waypoints_W.size() - 1;
      if (s.leg_speeds_m_s.size() != legs && s.leg_speeds_m_s.size() != 1) {
        m.failAt(list, "leg_speeds_m_s",
                 "expected " + std::to_string(legs) + " speeds (one per leg) or 1 (all legs)", describeNode(list));
      }
      for (std::size_t i = 0; i < s.leg_speeds_m_s.size(); ++i) {
        if (!(s.leg_speeds_m_s[i] > 0.0)) {
          m.failAt(list[i], "leg_speeds_m_s[" + std::to_string(i) + "]", "must be positive", describeNode(list[i]));
        }
      }
    }
    s.blend_radius_m = m.nonNegative("blend_radius_m", 0.0);
    e.spec = s;
  } else if (kind == "zigzag") {
    ZigzagSpec s;
    s.start_W = startPoint("start_m");
    s.length_m = m.positive("length_m");
    s.amplitude_m = m.positive("amplitude_m");
    if (m.has("centre_y_m")) s.centre_y_m = m.number("centre_y_m");
    s.legs = m.integer("legs", 1, 10000);
    s.speed_m_s = m.positive("speed_m_s");
    s.blend_radius_m = m.nonNegative("blend_radius_m", 0.0);
    e.spec = s;
  } else {  // circle
    CircleSpec s;
    s.centre_W = startPoint("centre_m");
    s.radius_m = m.positive("radius_m");
    s.speed_m_s = m.positive("speed_m_s");
    s.turns = m.positive("turns");
    s.start_angle_rad = kDegToRad * m.number("start_angle_deg", 0.0);
    s.clockwise = m.choice("direction", {"ccw", "cw"}, "ccw") == "cw";
    e.spec = s;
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
  std::vector<std::string> kinds = kElementKinds;
  kinds.emplace_back("sequence");
  const std::string kind = m.choice("kind", kinds);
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
  for (ConfigMap& item : items) {
    elements.push_back(readElement(item, item.choice("kind", kElementKinds), true));
    item.finish();
    maps.push_back(&item);
  }
  return build(elements, accel, profile, maps);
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
