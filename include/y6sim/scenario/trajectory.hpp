// Reference trajectories: position, velocity, acceleration and yaw as functions of time.
//
// `Trajectory` is the interface the simulation samples at the position-controller rate (SI units,
// world frame W, yaw in rad). Besides `sample(t)` it names its parts for the metrics: segments
// (one per element, with start and end time), corners (the times where the velocity reference
// jumps, the paper's "sharp turns"), the geometric path as a dense polyline (for the contour
// error) and the path length. `makeSequence` builds every kind of docs/trajectories.md from plain
// spec structs; `loadTrajectory` (scenario/loaders.hpp) reads the same from a `trajectory:` YAML
// block, each kind by its own file of src/scenario/trajectories/ (the kind registry,
// src/scenario/trajectories/kind.hpp).
// Moving parts are legs (a straight segment or a horizontal arc) flown with a trapezoidal speed
// profile: the speed at a junction of two legs is the lower of their speeds (0 next to a hover,
// a curve or at either end), each leg accelerates at the limit from its entry speed to its own
// speed, cruises, and decelerates to its exit speed; or curves (`TrajectoryCurve`: minimum-snap
// waypoints, sampled files, polynomials, Lissajous figures), smooth functions of their own time.
// docs/trajectories.md states the rules and the keys.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>


namespace y6sim {


struct ReferenceSample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< position (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< velocity (m/s)
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< acceleration (m/s^2)
  Eigen::Vector3d j_W = Eigen::Vector3d::Zero();  ///< jerk, da/dt (m/s^3; 0 where a steps)
  double yaw_rad = 0.0;                           ///< heading (rad)
};

/// A smooth piece of reference given as a function of its own time tau in [0, duration_s()]
/// (the curve kinds: waypoints, samples, polynomial, lissajous). Inside a sequence it is placed
/// after the previous element; its start must be the previous end (or, when it is built
/// relative, it is moved there).
class TrajectoryCurve {
 public:
  virtual ~TrajectoryCurve() = default;
  virtual double duration_s() const = 0;
  /// p, v, a, j and yaw at tau, clamped to [0, duration_s()].
  virtual ReferenceSample at(double tau_s) const = 0;
  /// Times (s, from 0 to duration_s(), increasing) between which the curve is one smooth piece
  /// (polynomial joins, samples): the path polyline is refined per interval.
  virtual std::vector<double> breaks_s() const { return {0.0, duration_s()}; }
};

/// An element that is a curve.
struct CurveSpec {
  std::shared_ptr<const TrajectoryCurve> curve;
  std::string kind;          ///< for the default name "<kind>_<index>" and messages
  std::string start_key;     ///< the key a bad start is reported at ("points_m", "centre_m", ...)
  bool relative = false;     ///< true: moved so that it starts at the previous end (needs one)
  bool own_yaw = true;       ///< false: the curve's yaw is replaced by the element's (yaw_deg or the previous)
};

/// One named element of a trajectory and the time it occupies.
struct TrajectorySegment {
  std::string name;      ///< element name (YAML `name:`, else "<kind>_<index>", or the kind alone)
  double t_start_s = 0.0;  ///< start time (s)
  double t_end_s = 0.0;    ///< end time (s)
};

/// A time where the velocity reference jumps (a sharp corner, or a speed step).
struct TrajectoryCorner {
  std::string name;  ///< "<element>.corner_<k>" inside an element, "<a>-><b>" between elements,
                     ///< "<element>.start" / "<element>.end" for a step at t = 0 / at the end
  double t_s = 0.0;  ///< time of the jump (s); sample(t_s) already gives the velocity after it
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< where it happens (m)
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// The reference at time t. Before 0 and after the end: the first / last point, at rest.
  virtual ReferenceSample sample(double t_s) const = 0;
  /// Length of the reference (s); the run ends there.
  virtual double duration_s() const = 0;
  /// The elements in time order; together they cover [0, duration_s()].
  virtual std::vector<TrajectorySegment> segments() const = 0;
  /// Every velocity jump, in time order.
  virtual std::vector<TrajectoryCorner> corners() const = 0;
  /// Points along the whole path, start to end, consecutive points at most `max_spacing_m`
  /// apart and every corner included, so the distance to this polyline is the distance to the
  /// path within max_spacing^2 / (8 R) on arcs of radius R (exact on straight legs).
  /// Throws std::invalid_argument unless max_spacing_m > 0.
  virtual std::vector<Eigen::Vector3d> pathPolyline(double max_spacing_m) const = 0;
  /// Length of the geometric path (m); hovers add nothing.
  virtual double pathLength_m() const = 0;
};

/// Default limit on speed changes along a leg (m/s^2); docs/trajectories.md, "Legs and the speed
/// profile".
constexpr double kDefaultAccelLimit_m_s2 = 4.0;
/// Elements of a sequence (each is a segment of every run's metrics, a row group of the batch's
/// tables; README, "What validate guarantees").
constexpr std::size_t kMaxTrajectoryElements = 1000;

/// How a leg changes speed (docs/trajectories.md): `trapezoid` at the acceleration limit,
/// `step` instantly (the authors' generator: the leg is flown at its speed from end to end), or
/// `jerk_limited` (S-curve ramps: the acceleration itself rises and falls at the jerk limit).
enum class SpeedProfileKind { kTrapezoid, kStep, kJerkLimited };

/// Sequence-level speed profile (an element's own keys override it).
struct SpeedProfileOptions {
  SpeedProfileKind kind = SpeedProfileKind::kTrapezoid;
  double jerk_limit_m_s3 = 20.0;  ///< jerk_limited: |d^3 s / dt^3| limit (m/s^3)
};

// ---- Element specs (data in; `makeSequence` validates them) --------------------------------
// A start point that is `std::nullopt` means "where the previous element ended"; the first
// element of a sequence must give it. A start point that is given inside a sequence must equal
// the previous end within 1e-6 m: the position reference is continuous everywhere.

struct HoverSpec {
  std::optional<Eigen::Vector3d> point_W;  ///< point to hold (m); absent: previous end
  double duration_s = 0.0;                 ///< hold time (s), >= 0
};

struct LineSpec {
  std::optional<Eigen::Vector3d> from_W;          ///< start (m); absent: previous end
  Eigen::Vector3d to_W = Eigen::Vector3d::Zero();  ///< end (m), != start
  double speed_m_s = 0.0;                          ///< cruise speed (m/s), > 0
};

struct PolylineSpec {
  std::vector<Eigen::Vector3d> waypoints_W;  ///< >= 2 points (m); the first is the start (in a
                                             ///< sequence it must be the previous end)
  std::vector<double> leg_speeds_m_s;        ///< one cruise speed per leg (m/s), or one for all
  double blend_radius_m = 0.0;               ///< > 0: every corner rounded by an arc of this radius (m)
};

/// A polyline along +x whose corners alternate between the two edges y = c - A and y = c + A.
struct ZigzagSpec {
  std::optional<Eigen::Vector3d> start_W;  ///< first corner (m), on an edge; absent: previous end
  double length_m = 0.0;                   ///< extent along +x (m), > 0
  double amplitude_m = 0.0;                ///< A, half the width in y (m), > 0
  std::optional<double> centre_y_m;        ///< c (m); absent: start y + A (start on the low edge)
  int legs = 0;                            ///< edge-to-edge legs, >= 1, each length_m / legs along x
  double speed_m_s = 0.0;                  ///< cruise speed of every leg (m/s), > 0
  double blend_radius_m = 0.0;             ///< > 0: every corner rounded by an arc of this radius (m)
};

/// A horizontal circle at the centre's altitude.
struct CircleSpec {
  std::optional<Eigen::Vector3d> centre_W;  ///< centre (m); absent: previous end - r (cos a0, sin a0, 0)
  double radius_m = 0.0;                    ///< r (m), > 0
  double speed_m_s = 0.0;                   ///< cruise speed (m/s), > 0
  double turns = 0.0;                       ///< number of turns, > 0 (fractions allowed)
  double start_angle_rad = 0.0;             ///< a0: the start is centre + r (cos a0, sin a0, 0)
  bool clockwise = false;                   ///< seen from above (z up); false: counter-clockwise
};

struct TrajectoryElement {
  std::string name;  ///< segment name; empty: "<kind>_<index in the sequence>"
  std::variant<HoverSpec, LineSpec, PolylineSpec, ZigzagSpec, CircleSpec, CurveSpec> spec;
  std::optional<double> yaw_rad;           ///< constant yaw (rad); absent: the previous element's (0 first)
  std::optional<double> accel_limit_m_s2;  ///< speed-change limit of this element's legs (m/s^2),
                                           ///< > 0 or +infinity (speed steps); absent: the sequence's
  std::optional<SpeedProfileKind> speed_profile;  ///< absent: the sequence's
  std::optional<double> jerk_limit_m_s3;          ///< jerk_limited only (m/s^3); absent: the sequence's
};

/// A spec that makeSequence cannot fly. `element()` is its index, `key()` the YAML key it
/// concerns ("" for the element as a whole), `got()` the offending value; what() has them all.
class TrajectoryError : public std::invalid_argument {
 public:
  TrajectoryError(std::size_t element, std::string key, const std::string& what, std::string got);
  std::size_t element() const { return element_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }
  const std::string& got() const { return got_; }

 private:
  std::size_t element_;
  std::string key_;
  std::string reason_;
  std::string got_;
};

/// The elements flown one after the other. Throws TrajectoryError for an empty list, a bad
/// value, a gap between elements, or a leg too short for its speed profile (the message names
/// the leg and the acceleration it would need).
std::unique_ptr<Trajectory> makeSequence(const std::vector<TrajectoryElement>& elements,
                                         double accel_limit_m_s2 = kDefaultAccelLimit_m_s2,
                                         const SpeedProfileOptions& profile = {});

/// The registered kinds (src/scenario/trajectories/<kind>.cpp), in name order; `sequence` is not
/// one of them.
std::vector<std::string> trajectoryKindNames();

/// Hold a point for a duration (one segment "hover").
std::unique_ptr<Trajectory> makeHover(const Eigen::Vector3d& p_W, double duration_s, double yaw_rad = 0.0);

/// Circle in the horizontal plane about `centre_W` at constant speed, starting at angle 0
/// (the point centre + (r, 0, 0)), counter-clockwise seen from above, after `hold_s` of hover there.
/// Unlike `kind: circle` the speed is not ramped: it steps to `speed_m_s` when the circle starts
/// and to 0 when it ends (corners "circle.start" or "hold->circle", and "circle.end"), so the
/// duration is exactly hold_s + 2 pi r turns / speed. Segments "hold" (if hold_s > 0), "circle".
std::unique_ptr<Trajectory> makeCircle(const Eigen::Vector3d& centre_W, double radius_m, double speed_m_s,
                                       double turns, double hold_s = 0.0);

/// Any function of time (tests). One segment "function", no corners; the path is the sampled
/// positions.
std::unique_ptr<Trajectory> makeFunctionTrajectory(std::function<ReferenceSample(double)> f, double duration_s);

}  // namespace y6sim
