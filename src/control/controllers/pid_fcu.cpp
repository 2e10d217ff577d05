// pid_fcu: the PX4 multicopter position cascade fed with position setpoints only (PX4 offboard
// position mode, as the paper's PID_FCU; docs/controllers.md, "pid_fcu").
//
// v_sp = MPC_XY_P / MPC_Z_P (p_sp - p) + v_ref, horizontal norm limited
// to MPC_XY_VEL_MAX, vertical to [-MPC_Z_VEL_MAX_DN, MPC_Z_VEL_MAX_UP];
// a_sp = K_v (v_sp - v) + I - K_d dv/dt (dv/dt differenced and low-passed at MPC_VELD_LP), at the
// acceleration level (the shared mapping with MPC_TILTMAX_AIR). PX4's anti-windup, from the
// mapping's result: tracking anti-windup horizontally (the integral is fed
// v_err - 2/K_v (a_sp - a_produced) while the output saturates), conditional integration
// vertically, vertical integral bounded by g. Parameter names mirror PX4's. Its default
// `feedforward: none` (controller_model.hpp) makes v_ref = 0: position setpoints only, as the
// paper's PID_FCU; `feedforward: reference` adds the trajectory's velocity.
#include <algorithm>
#include <cmath>

#include "y6sim/control/loaders.hpp"
#include "y6sim/control/derivative_filter.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace {

struct PidFcuConfig {
  // Gains (PX4 names)
  double MPC_XY_P = 0.95;          ///< position P horizontal (1/s)
  double MPC_Z_P = 1.0;            ///< position P vertical (1/s)
  double MPC_XY_VEL_P_ACC = 1.8;   ///< velocity P horizontal (1/s)
  double MPC_XY_VEL_I_ACC = 0.4;   ///< velocity I horizontal (1/s^2)
  double MPC_XY_VEL_D_ACC = 0.2;   ///< velocity D horizontal (-)
  double MPC_Z_VEL_P_ACC = 4.0;    ///< velocity P vertical (1/s)
  double MPC_Z_VEL_I_ACC = 2.0;    ///< velocity I vertical (1/s^2)
  double MPC_Z_VEL_D_ACC = 0.0;    ///< velocity D vertical (-)
  // Limits
  double MPC_XY_VEL_MAX = 12.0;    ///< horizontal speed setpoint limit (m/s); PX4 default 12
  double MPC_Z_VEL_MAX_UP = 3.0;   ///< climb speed setpoint limit (m/s)
  double MPC_Z_VEL_MAX_DN = 1.5;   ///< descent speed setpoint limit (m/s)
  double MPC_TILTMAX_AIR_deg = 45.0;  ///< tilt limit (deg); PX4 default 45
  double MPC_VELD_LP = 5.0;        ///< low-pass cutoff of the velocity derivative (Hz)
};

class PidFcu final : public Controller {
 public:
  PidFcu(const PidFcuConfig& c, const ControllerContext& ctx) : c_(c), ctx_(ctx), vel_dot_(c.MPC_VELD_LP) {
    kp_ << c.MPC_XY_P, c.MPC_XY_P, c.MPC_Z_P;
    kv_ << c.MPC_XY_VEL_P_ACC, c.MPC_XY_VEL_P_ACC, c.MPC_Z_VEL_P_ACC;
    ki_ << c.MPC_XY_VEL_I_ACC, c.MPC_XY_VEL_I_ACC, c.MPC_Z_VEL_I_ACC;
    kd_ << c.MPC_XY_VEL_D_ACC, c.MPC_XY_VEL_D_ACC, c.MPC_Z_VEL_D_ACC;
    limits_.tilt_max_rad = c.MPC_TILTMAX_AIR_deg * kDegToRad;
  }

  ControllerOutput update(const ControllerInput& in, double dt) override {
    // Position P -> velocity setpoint, limited as PX4 limits it.
    v_sp_ = kp_.cwiseProduct(in.p_ref_W - in.p_W);
    v_sp_ += in.v_ref_W;  // zero unless feedforward is reference or differentiated
    const double xy = v_sp_.head<2>().norm();
    if (xy > c_.MPC_XY_VEL_MAX) v_sp_.head<2>() *= c_.MPC_XY_VEL_MAX / xy;
    v_sp_.z() = std::clamp(v_sp_.z(), -c_.MPC_Z_VEL_MAX_DN, c_.MPC_Z_VEL_MAX_UP);

    // Velocity derivative: differenced estimate, first-order low-pass at MPC_VELD_LP.
    const Eigen::Vector3d& vel_dot = vel_dot_.update(in.v_W, dt);

    // Velocity PID -> acceleration setpoint (the shared mapping follows; see mapped()).
    vel_err_ = v_sp_ - in.v_W;
    a_sp_ = kv_.cwiseProduct(vel_err_) + vel_int_ - kd_.cwiseProduct(vel_dot);
    dt_ = dt;
    ControllerOutput out;
    out.a_des_W = a_sp_;
    return out;
  }

  AttitudeMappingLimits mappingLimits() const override { return limits_; }

  void mapped(const AttitudeThrustSetpoint& sp) override {
    Eigen::Vector3d vel_err = vel_err_;
    // PX4 anti-windup. Vertical: no integration that pushes further into the thrust limit.
    if (sp.thrust_limited && vel_err.z() * (a_sp_.z() - sp.a_produced_W.z()) > 0.0) vel_err.z() = 0.0;
    // Horizontal: tracking anti-windup (Rundqwist 1990) with gain 2 / K_v, active only while
    // the produced horizontal acceleration is smaller than the requested one.
    const Eigen::Vector2d a_xy = a_sp_.head<2>(), a_prod_xy = sp.a_produced_W.head<2>();
    const Eigen::Vector2d a_lim_xy = a_xy.squaredNorm() > a_prod_xy.squaredNorm() ? a_prod_xy : a_xy;
    vel_err.head<2>() -= 2.0 / c_.MPC_XY_VEL_P_ACC * (a_xy - a_lim_xy);
    if (dt_ > 0.0) {
      vel_int_ += ki_.cwiseProduct(vel_err) * dt_;
      vel_int_.z() = std::clamp(vel_int_.z(), -ctx_.gravity_m_s2, ctx_.gravity_m_s2);
    }
  }

  std::vector<std::string> internalNames() const override {
    return {"v_sp_x", "v_sp_y", "v_sp_z", "vel_int_x", "vel_int_y", "vel_int_z"};
  }
  void internals(std::vector<double>& out) const override {
    out.assign({v_sp_.x(), v_sp_.y(), v_sp_.z(), vel_int_.x(), vel_int_.y(), vel_int_.z()});
  }

 private:
  PidFcuConfig c_;
  ControllerContext ctx_;
  AttitudeMappingLimits limits_;
  // Gains per axis
  Eigen::Vector3d kp_, kv_, ki_, kd_;
  // States
  Eigen::Vector3d v_sp_ = Eigen::Vector3d::Zero();     ///< velocity setpoint (m/s)
  Eigen::Vector3d vel_int_ = Eigen::Vector3d::Zero();  ///< velocity integral (m/s^2)
  DerivativeFilter<3> vel_dot_;                        ///< filtered dv/dt (m/s^2)
  // This step's values, for the anti-windup in mapped()
  Eigen::Vector3d vel_err_ = Eigen::Vector3d::Zero();  ///< v_sp - v (m/s)
  Eigen::Vector3d a_sp_ = Eigen::Vector3d::Zero();     ///< requested acceleration (m/s^2)
  double dt_ = 0.0;                                    ///< step length (s)
};

PidFcuConfig loadPidFcu(ConfigMap& m) {
  PidFcuConfig c;
  c.MPC_XY_P = m.nonNegative("MPC_XY_P", c.MPC_XY_P);
  c.MPC_Z_P = m.nonNegative("MPC_Z_P", c.MPC_Z_P);
  c.MPC_XY_VEL_P_ACC = m.positive("MPC_XY_VEL_P_ACC", c.MPC_XY_VEL_P_ACC);
  c.MPC_XY_VEL_I_ACC = m.nonNegative("MPC_XY_VEL_I_ACC", c.MPC_XY_VEL_I_ACC);
  c.MPC_XY_VEL_D_ACC = m.nonNegative("MPC_XY_VEL_D_ACC", c.MPC_XY_VEL_D_ACC);
  c.MPC_Z_VEL_P_ACC = m.positive("MPC_Z_VEL_P_ACC", c.MPC_Z_VEL_P_ACC);
  c.MPC_Z_VEL_I_ACC = m.nonNegative("MPC_Z_VEL_I_ACC", c.MPC_Z_VEL_I_ACC);
  c.MPC_Z_VEL_D_ACC = m.nonNegative("MPC_Z_VEL_D_ACC", c.MPC_Z_VEL_D_ACC);
  c.MPC_XY_VEL_MAX = m.positive("MPC_XY_VEL_MAX", c.MPC_XY_VEL_MAX);
  c.MPC_Z_VEL_MAX_UP = m.positive("MPC_Z_VEL_MAX_UP", c.MPC_Z_VEL_MAX_UP);
  c.MPC_Z_VEL_MAX_DN = m.positive("MPC_Z_VEL_MAX_DN", c.MPC_Z_VEL_MAX_DN);
  c.MPC_TILTMAX_AIR_deg = m.inRange("MPC_TILTMAX_AIR_deg", 1.0, 89.0, c.MPC_TILTMAX_AIR_deg);
  c.MPC_VELD_LP = m.positive("MPC_VELD_LP", c.MPC_VELD_LP);
  m.finish();
  return c;
}

}  // namespace

namespace registered {
const RegisteredController& pid_fcu() {
  static const RegisteredController spec = [] {
    RegisteredController s;
    s.name = "pid_fcu";
    s.display_name = "PID_FCU";
    s.summary = "PX4 position cascade on position setpoints only (offboard position mode)";
    s.level = ControlLevel::kAcceleration;
    s.rate = ControlRate::kPosition;
    s.order = 10;
    s.default_feedforward = Feedforward::kNone;
    s.load = [](ConfigMap& root) -> std::optional<ControllerFactory> {
      ConfigMap m = root.mapOrEmpty("pid_fcu");
      const PidFcuConfig c = loadPidFcu(m);
      return ControllerFactory([c](const ControllerContext& ctx) { return std::make_unique<PidFcu>(c, ctx); });
    };
    return s;
  }();
  return spec;
}
}  // namespace registered

}  // namespace y6sim
