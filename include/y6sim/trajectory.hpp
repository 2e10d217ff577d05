// Reference trajectories: position, velocity, acceleration and yaw as functions of time.
//
// `Trajectory` is the interface the simulation samples at the position-controller rate. The
// kinds here are the minimum the closed-loop tests need (hover, constant-velocity segment
// between two points, circle, and a function for tests); issue 5 adds polyline, zig-zag and
// sequences with named segments and acceleration-limited speed changes.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>

namespace y6sim {

struct ReferenceSample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< position (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< velocity (m/s)
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< acceleration (m/s^2)
  double yaw_rad = 0.0;                           ///< heading (rad)
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual ReferenceSample sample(double t_s) const = 0;
  /// Length of the reference (s); the run ends there.
  virtual double duration_s() const = 0;
};

/// Hold a point for a duration.
std::unique_ptr<Trajectory> makeHover(const Eigen::Vector3d& p_W, double duration_s, double yaw_rad = 0.0);

/// Circle in the horizontal plane about `centre_W` at constant speed, starting at angle 0
/// (the point centre + (r, 0, 0)), counter-clockwise seen from above, after `hold_s` of hover there.
std::unique_ptr<Trajectory> makeCircle(const Eigen::Vector3d& centre_W, double radius_m, double speed_m_s,
                                       double turns, double hold_s = 0.0);

/// Any function of time (tests).
std::unique_ptr<Trajectory> makeFunctionTrajectory(std::function<ReferenceSample(double)> f, double duration_s);

}  // namespace y6sim
