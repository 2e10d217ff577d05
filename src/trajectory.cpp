#include "y6sim/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace y6sim {
namespace {

class FunctionTrajectory final : public Trajectory {
 public:
  FunctionTrajectory(std::function<ReferenceSample(double)> f, double duration) : f_(std::move(f)), duration_(duration) {}
  ReferenceSample sample(double t_s) const override { return f_(t_s); }
  double duration_s() const override { return duration_; }

 private:
  std::function<ReferenceSample(double)> f_;
  double duration_;
};

}  // namespace

std::unique_ptr<Trajectory> makeHover(const Eigen::Vector3d& p_W, double duration_s, double yaw_rad) {
  return makeFunctionTrajectory(
      [p_W, yaw_rad](double) {
        ReferenceSample s;
        s.p_W = p_W;
        s.yaw_rad = yaw_rad;
        return s;
      },
      duration_s);
}

std::unique_ptr<Trajectory> makeCircle(const Eigen::Vector3d& centre_W, double radius_m, double speed_m_s,
                                       double turns, double hold_s) {
  const double w = speed_m_s / radius_m;  // angular rate (rad/s)
  const double flight = turns * 2.0 * M_PI / w;
  return makeFunctionTrajectory(
      [=](double t) {
        const double tau = std::clamp(t - hold_s, 0.0, flight);
        const bool moving = t > hold_s && t < hold_s + flight;
        const double th = w * tau;
        ReferenceSample s;
        s.p_W = centre_W + radius_m * Eigen::Vector3d(std::cos(th), std::sin(th), 0.0);
        if (moving) {
          s.v_W = speed_m_s * Eigen::Vector3d(-std::sin(th), std::cos(th), 0.0);
          s.a_W = -speed_m_s * w * Eigen::Vector3d(std::cos(th), std::sin(th), 0.0);
        }
        return s;
      },
      hold_s + flight);
}

std::unique_ptr<Trajectory> makeFunctionTrajectory(std::function<ReferenceSample(double)> f, double duration_s) {
  return std::make_unique<FunctionTrajectory>(std::move(f), duration_s);
}

}  // namespace y6sim
