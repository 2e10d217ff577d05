// se3: the geometric tracking controller on SE(3) of Lee, Leok and McClamroch (2010), returning
// collective thrust and body torques straight into the mixer (thrust_torques level), at every
// inner tick (rate inner: 250 Hz on the estimate, while the other controllers of the study run at
// the 30 Hz position rate; docs/controllers.md, "se3").
//
// With e = p_ref - p and de = v_ref - v (the project's convention, so gains are positive):
//   a_cmd = k_p e + k_d de + I + a_ref + g z_W        I += k_i e dt, |I| clamped, frozen while
//                                                     the tilt or the thrust saturates
//   b3c   = a_cmd / |a_cmd| with its tilt from z_W limited to tilt_max (direction kept), and a
//           vertical part of at least 0.1 g (the thrust never points down)
//   R_c   = [b1c b2c b3c], b2c = b3c x b1d / |b3c x b1d|, b1c = b2c x b3c, b1d the heading
//   T     = m a_cmd . R z_B (the projection on the current thrust axis), in [T_min, T_max]
//   e_R   = 1/2 vee(R_c^T R - R^T R_c),  e_W = omega - R^T R_c omega_c
//   tau   = -J (k_R e_R + k_W e_W) + omega x J omega
// By default the commanded angular velocity omega_c and its derivative are taken as zero (no
// filtered derivative of R_c; v_ref jumps at corners): the attitude loop is a pure regulator to
// R_c. With `jerk_feedforward: true` (off by default, so the published numbers stay) omega_c comes
// from the reference jerk, as in Lee et al.: d b3c/dt = (I - b3c b3c^T) j_ref / |a_cmd| (the
// feedback terms' derivative left out), omega_c = (-b2c . db3c/dt, b1c . db3c/dt, 0) in the frame
// of R_c, and e_W = omega - R^T R_c omega_c; its derivative (which needs snap) stays zero. The
// attitude gains are per unit inertia (1/s^2 and 1/s per axis), so J scales them to torques. Gains come from the tuning protocol only
// (scenarios/controllers/paper_gains.yaml, `se3:`).
#include <algorithm>
#include <cmath>

#include "y6sim/control/loaders.hpp"
#include "y6sim/control/position_pid.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace {

struct Se3Config {
  // Position gains per axis (x, y, z)
  Eigen::Vector3d kp = Eigen::Vector3d(2.0, 2.0, 4.0);    ///< k_p (1/s^2)
  Eigen::Vector3d kd = Eigen::Vector3d(2.2, 2.2, 3.0);    ///< k_d (1/s)
  Eigen::Vector3d ki = Eigen::Vector3d(0.3, 0.3, 1.0);    ///< k_i (1/s^3)
  // Attitude gains per body axis, per unit inertia
  Eigen::Vector3d k_R = Eigen::Vector3d(144.0, 144.0, 25.0);  ///< k_R (1/s^2)
  Eigen::Vector3d k_W = Eigen::Vector3d(19.0, 19.0, 8.0);     ///< k_Omega (1/s)
  // Limits
  Eigen::Vector3d integral_limit_m_s2 = Eigen::Vector3d(1.5, 1.5, 1.0);  ///< |I| bound (m/s^2)
  double tilt_max_deg = 50.0;                                          ///< tilt limit of b3c (deg)
  // Options
  bool jerk_feedforward = false;  ///< omega_c from the reference jerk (file comment)
};

class Se3 final : public Controller {
 public:
  Se3(const Se3Config& c, const ControllerContext& ctx) : c_(c), ctx_(ctx), J_(ctx.inertia_kg_m2) {}

  /// Not at the acceleration level (thrust and torques): the shared mapping is not used.
  AttitudeMappingLimits mappingLimits() const override { return {}; }
  ControllerOutput update(const ControllerInput& in, double dt) override {
    const Eigen::Vector3d z_W = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d e = in.p_ref_W - in.p_W, de = in.v_ref_W - in.v_W;
    const Eigen::Vector3d a_cmd =
        c_.kp.cwiseProduct(e) + c_.kd.cwiseProduct(de) + integral_ + in.a_ref_W + ctx_.gravity_m_s2 * z_W;

    // Desired thrust axis: never pointing down, tilt limited with its horizontal direction kept.
    Eigen::Vector3d b3c(a_cmd.x(), a_cmd.y(), std::max(a_cmd.z(), 0.1 * ctx_.gravity_m_s2));
    b3c.normalize();
    const double tilt_max = c_.tilt_max_deg * kDegToRad;
    bool saturated = false;
    if (std::acos(std::clamp(b3c.z(), -1.0, 1.0)) > tilt_max) {
      const Eigen::Vector2d horiz = b3c.head<2>().normalized();
      b3c << horiz * std::sin(tilt_max), std::cos(tilt_max);
      saturated = true;
    }
    const Eigen::Quaterniond q_c = attitudeFromBodyZ(b3c, in.yaw_ref_rad);
    const Eigen::Matrix3d R = in.q_WB.normalized().toRotationMatrix(), R_c = q_c.toRotationMatrix();

    ControllerOutput out;
    const double wanted = ctx_.mass_kg * a_cmd.dot(R.col(2));
    out.thrust_N = std::clamp(wanted, ctx_.thrust_min_N, ctx_.thrust_max_N);
    saturated = saturated || out.thrust_N != wanted;
    out.a_des_W = a_cmd - ctx_.gravity_m_s2 * z_W;
    out.q_sp_WB = q_c;

    // Attitude error on SO(3) and the torque; omega_c = 0 unless jerk_feedforward (file comment).
    const Eigen::Matrix3d E = 0.5 * (R_c.transpose() * R - R.transpose() * R_c);
    e_R_ = Eigen::Vector3d(E(2, 1), E(0, 2), E(1, 0));
    const Eigen::Vector3d& w = in.omega_B;
    const Eigen::Vector3d Jw = J_.cwiseProduct(w);
    Eigen::Vector3d e_W = w;
    if (c_.jerk_feedforward && !saturated) {
      const Eigen::Vector3d db3c = (in.j_ref_W - b3c.dot(in.j_ref_W) * b3c) / a_cmd.norm();
      const Eigen::Vector3d omega_c(-R_c.col(1).dot(db3c), R_c.col(0).dot(db3c), 0.0);
      e_W = w - R.transpose() * R_c * omega_c;
    }
    out.torque_B = -J_.cwiseProduct(c_.k_R.cwiseProduct(e_R_) + c_.k_W.cwiseProduct(e_W)) + w.cross(Jw);

    // Integral after the output (as the project's PID), frozen while saturated.
    if (dt > 0.0 && !saturated) {
      integral_ += c_.ki.cwiseProduct(e) * dt;
      integral_ = integral_.cwiseMax(-c_.integral_limit_m_s2).cwiseMin(c_.integral_limit_m_s2);
    }
    return out;
  }

  std::vector<std::string> internalNames() const override {
    return {"int_x", "int_y", "int_z", "e_R_x", "e_R_y", "e_R_z"};
  }
  void internals(std::vector<double>& out) const override {
    out.assign({integral_.x(), integral_.y(), integral_.z(), e_R_.x(), e_R_.y(), e_R_.z()});
  }

 private:
  Se3Config c_;
  ControllerContext ctx_;
  Eigen::Vector3d J_;  ///< principal inertia (kg m^2)
  // States
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  ///< I (m/s^2)
  Eigen::Vector3d e_R_ = Eigen::Vector3d::Zero();       ///< last attitude error (-)
};

Se3Config loadSe3(ConfigMap& m) {
  Se3Config c;
  c.kp = loadXyzGain(m, "kp_xy", "kp_z", c.kp);
  c.kd = loadXyzGain(m, "kd_xy", "kd_z", c.kd);
  c.ki = loadXyzGain(m, "ki_xy", "ki_z", c.ki);
  if (m.has("k_R")) c.k_R = m.vec3Positive("k_R");
  if (m.has("k_omega")) c.k_W = m.vec3Positive("k_omega");
  c.integral_limit_m_s2 = loadXyzGain(m, "integral_limit_xy_m_s2", "integral_limit_z_m_s2", c.integral_limit_m_s2, true);
  c.tilt_max_deg = m.inRange("tilt_max_deg", 1.0, 89.0, c.tilt_max_deg);
  c.jerk_feedforward = m.boolean("jerk_feedforward", c.jerk_feedforward);
  m.finish();
  return c;
}

}  // namespace

namespace registered {
const RegisteredController& se3() {
  static const RegisteredController spec = [] {
    RegisteredController s;
    s.name = "se3";
    s.display_name = "SE(3)";
    s.summary = "geometric tracking on SE(3) (Lee, Leok, McClamroch 2010), thrust and torques at the inner rate";
    s.level = ControlLevel::kThrustTorques;
    s.rate = ControlRate::kInner;
    s.order = 40;
    s.load = [](ConfigMap& root) -> std::optional<ControllerFactory> {
      ConfigMap m = root.mapOrEmpty("se3");
      const Se3Config c = loadSe3(m);
      return ControllerFactory([c](const ControllerContext& ctx) { return std::make_unique<Se3>(c, ctx); });
    };
    return s;
  }();
  return spec;
}
}  // namespace registered

}  // namespace y6sim
