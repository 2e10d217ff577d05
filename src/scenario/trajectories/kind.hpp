// The trajectory kind registry and the sequence builder the kinds add their pieces to.
//
// Each kind lives in one file, src/scenario/trajectories/<kind>.cpp, which defines
// `const TrajectoryKindSpec& y6sim::registered_trajectories::<kind>()`. The build generates the
// table from the files of that folder (as the controllers' table, control/registry.hpp), so adding
// a kind is one file and its section of docs/trajectories.md; nothing else lists the kinds. A
// kind's `read` turns its YAML keys into a `TrajectoryElement`: the leg kinds (hover, line,
// polyline, zigzag, circle) into their spec structs, which their `add` flies through the
// SequenceBuilder's legs and speed profiles; the curve kinds into a `CurveSpec` (a
// `TrajectoryCurve`), which the builder places as it is. Private to the library (not installed).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/scenario/trajectory.hpp"

namespace y6sim {

class ConfigMap;

/// Largest gap accepted between consecutive elements, and the smallest leg (m).
constexpr double kTrajectoryJoinTolerance_m = 1e-6;

/// "[x, y, z]" for messages.
std::string pointText(const Eigen::Vector3d& p);

/// What a kind's reader knows besides its map.
struct KindReadContext {
  bool in_sequence = false;  ///< inside `elements:` start points may be left to the previous end
};

class SequenceBuilder;

/// One trajectory kind.
struct TrajectoryKindSpec {
  std::string name;     ///< `kind:` value and default element name
  std::string summary;  ///< one line (docs, messages)
  int order = 0;        ///< place in listings and messages (lower first, then by name)
  /// Reads the kind's own keys of `m` into `e.spec` (the keys every element takes, name, yaw_deg,
  /// accel_limit_m_s2, speed_profile, jerk_limit_m_s3, are read before). ConfigError on bad input.
  std::function<void(ConfigMap& m, const KindReadContext& ctx, TrajectoryElement& e)> read;
  /// The leg kinds: adds the element's pieces (e.spec holds this kind's struct). Null for the
  /// curve kinds, whose CurveSpec the builder places itself.
  std::function<void(SequenceBuilder& b, const TrajectoryElement& e)> add;
  std::size_t variant_index = 0;  ///< leg kinds: the index of its struct in TrajectoryElement::spec
};

/// Every registered kind, ordered by (order, name) (generated table; src/scenario/trajectory.cpp).
const std::vector<const TrajectoryKindSpec*>& trajectoryKinds();
const TrajectoryKindSpec* findTrajectoryKind(const std::string& name);

// ---- Legs: geometry and speed profile ---------------------------------------------------------

/// A straight segment or a horizontal arc, parametrised by the distance s along it.
struct LegGeometry {
  bool arc = false;
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();      ///< line start (m)
  Eigen::Vector3d u_W = Eigen::Vector3d::UnitX();      ///< line unit direction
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

  /// p, v, a, j for distance s and its derivatives s', s'', s''': on a line v = s' u, a = s'' u,
  /// j = s''' u; on an arc (radial unit r, tangent t, dr/dt = s'/R t, dt/dt = -s'/R r)
  /// a = s'' t - s'^2 / R r and j = (s''' - s'^3 / R^2) t - 3 s' s'' / R r.
  void kinematics(double s, double sd, double sdd, double sddd, ReferenceSample& out) const {
    if (!arc) {
      out.p_W = p0_W + s * u_W;
      out.v_W = sd * u_W;
      out.a_W = sdd * u_W;
      out.j_W = sddd * u_W;
      return;
    }
    const double th = theta0_rad + sense * s / radius_m;
    const Eigen::Vector3d radial(std::cos(th), std::sin(th), 0.0);
    const Eigen::Vector3d tangent = sense * Eigen::Vector3d(-std::sin(th), std::cos(th), 0.0);
    out.p_W = centre_W + radius_m * radial;
    out.v_W = sd * tangent;
    out.a_W = sdd * tangent - (sd * sd / radius_m) * radial;  // centripetal v^2 / r towards the centre
    out.j_W = (sddd - sd * sd * sd / (radius_m * radius_m)) * tangent - (3.0 * sd * sdd / radius_m) * radial;
  }
};

/// A jerk-limited speed ramp from 0 to dv (> 0) at acceleration limit a and jerk limit j: the
/// acceleration rises at j, holds at a (or at the peak sqrt(dv j) when dv < a^2 / j), and falls
/// at j. Symmetric, so it covers (v_start + v_end) / 2 * duration.
struct JerkRamp {
  double a_peak = 0.0, j = 0.0, t1 = 0.0, t2 = 0.0;  ///< peak accel, jerk, rise time, hold time

  JerkRamp() = default;
  JerkRamp(double dv, double a, double jerk);
  double duration() const { return 2.0 * t1 + t2; }
  /// Distance, speed gained, acceleration and jerk at tau in [0, duration()] (from speed 0).
  void at(double tau, double& s, double& v, double& acc, double& jerk) const;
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
  /// Distance, speed, tangential acceleration and its rate at local time tau in [0, duration()].
  void at(double tau, double length_m, double& s, double& sd, double& sdd, double& sddd) const;
};

/// A hold (hover), a leg or a curve, placed in time.
struct Piece {
  std::size_t element = 0;
  std::string label;  ///< for messages: "line 'line'" or "zigzag 'zigzag' leg 3 of 6"
  double yaw_rad = 0.0;
  double t0_s = 0.0;
  double duration_s = 0.0;
  bool moving = false;  ///< a leg (geometry + profile)
  Eigen::Vector3d hold_W = Eigen::Vector3d::Zero();  ///< the point of a hold (m)
  LegGeometry geometry;
  SpeedProfile profile;
  double accel_m_s2 = kDefaultAccelLimit_m_s2;
  double jerk_m_s3 = std::numeric_limits<double>::infinity();  ///< finite: jerk-limited ramps
  std::shared_ptr<const TrajectoryCurve> curve;  ///< a curve (not a leg, not a hold)
  Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();  ///< added to the curve's positions (m)
  bool own_yaw = true;                                 ///< curve: its own yaw, else yaw_rad

  ReferenceSample at(double tau) const;
  Eigen::Vector3d startPoint() const;
  Eigen::Vector3d endPoint() const;
};

/// Collects the pieces of a sequence, element by element, then plans the legs' speeds.
class SequenceBuilder {
 public:
  SequenceBuilder(double accel_limit_m_s2, const SpeedProfileOptions& profile);

  void add(std::size_t index, const TrajectoryElement& e);
  std::unique_ptr<Trajectory> finish();

  // For the kinds' `add` ------------------------------------------------------------------------
  [[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& got = {}) const;
  void requirePoint(const Eigen::Vector3d& p, const std::string& key) const;
  void requirePositive(double x, const std::string& key) const;
  /// The start of an element: the given point (which must continue the previous element) or
  /// the previous end.
  Eigen::Vector3d start(const std::optional<Eigen::Vector3d>& given, const std::string& key) const;
  /// Where the previous element ended (none for the first).
  const std::optional<Eigen::Vector3d>& cursor() const { return cursor_; }
  const std::string& name() const { return name_; }
  void addHold(const Eigen::Vector3d& p, double duration_s);
  void addLeg(const LegGeometry& g, double speed_m_s, const std::string& label);
  void addLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double speed_m_s, const std::string& label);
  /// Legs through `w` (polyline and zigzag), corners rounded by arcs of `blend_radius_m` when > 0.
  void addPolyline(const std::vector<Eigen::Vector3d>& w, const std::vector<double>& speeds, const std::string& kind,
                   const std::string& points_key, const std::string& speeds_key, double blend_radius_m = 0.0);

 private:
  void addCurve(const CurveSpec& c);
  Piece newPiece(const std::string& label) const;
  void planSpeeds();
  std::vector<TrajectoryCorner> findCorners() const;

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

// ---- Reading helpers the kinds share ------------------------------------------------------------

/// A list of [x, y, z] points (at least `min_size`).
std::vector<Eigen::Vector3d> readPoints(ConfigMap& m, const std::string& key, std::size_t min_size);
/// A start point: required alone, optional in a sequence.
std::optional<Eigen::Vector3d> readStartPoint(ConfigMap& m, const std::string& key, const KindReadContext& ctx);
/// The path of a file named by `key`, relative to the YAML file that names it; refused unless it
/// is a regular file.
std::string readFilePath(ConfigMap& m, const std::string& key);

}  // namespace y6sim
