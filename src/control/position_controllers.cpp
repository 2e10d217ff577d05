#include "y6sim/control/position_controllers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "y6sim/control/derivative_filter.hpp"
#include "y6sim/control/pid.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace {


// pid_fcu ----------------------------------------------------------------------------------
class PidFcu final : public Controller {
 public:
  PidFcu(const PidFcuConfig& c, const ControllerContext& ctx) : c_(c), ctx_(ctx), vel_dot_(c.MPC_VELD_LP) {
    kp_ << c.MPC_XY_P, c.MPC_XY_P, c.MPC_Z_P;
    kv_ << c.MPC_XY_VEL_P_ACC, c.MPC_XY_VEL_P_ACC, c.MPC_Z_VEL_P_ACC;
    ki_ << c.MPC_XY_VEL_I_ACC, c.MPC_XY_VEL_I_ACC, c.MPC_Z_VEL_I_ACC;
    kd_ << c.MPC_XY_VEL_D_ACC, c.MPC_XY_VEL_D_ACC, c.MPC_Z_VEL_D_ACC;
    limits_.tilt_max_rad = c.MPC_TILTMAX_AIR_deg * kDegToRad;
  }

  AttitudeThrustSetpoint update(const PositionControllerInput& in, double dt) override {
    // Position P -> velocity setpoint, limited as PX4 limits it.
    v_sp_ = kp_.cwiseProduct(in.p_ref_W - in.p_W);
    if (c_.velocity_feedforward) v_sp_ += in.v_ref_W;
    const double xy = v_sp_.head<2>().norm();
    if (xy > c_.MPC_XY_VEL_MAX) v_sp_.head<2>() *= c_.MPC_XY_VEL_MAX / xy;
    v_sp_.z() = std::clamp(v_sp_.z(), -c_.MPC_Z_VEL_MAX_DN, c_.MPC_Z_VEL_MAX_UP);

    // Velocity derivative: differenced estimate, first-order low-pass at MPC_VELD_LP.
    const Eigen::Vector3d& vel_dot = vel_dot_.update(in.v_W, dt);

    // Velocity PID -> acceleration setpoint, then the shared mapping.
    Eigen::Vector3d vel_err = v_sp_ - in.v_W;
    const Eigen::Vector3d a_sp = kv_.cwiseProduct(vel_err) + vel_int_ - kd_.cwiseProduct(vel_dot);
    const AttitudeThrustSetpoint sp = accelerationToAttitude(a_sp, in.yaw_ref_rad, ctx_, limits_);

    // PX4 anti-windup. Vertical: no integration that pushes further into the thrust limit.
    if (sp.thrust_limited && vel_err.z() * (a_sp.z() - sp.a_produced_W.z()) > 0.0) vel_err.z() = 0.0;
    // Horizontal: tracking anti-windup (Rundqwist 1990) with gain 2 / K_v, active only while
    // the produced horizontal acceleration is smaller than the requested one.
    const Eigen::Vector2d a_xy = a_sp.head<2>(), a_prod_xy = sp.a_produced_W.head<2>();
    const Eigen::Vector2d a_lim_xy = a_xy.squaredNorm() > a_prod_xy.squaredNorm() ? a_prod_xy : a_xy;
    vel_err.head<2>() -= 2.0 / c_.MPC_XY_VEL_P_ACC * (a_xy - a_lim_xy);
    if (dt > 0.0) {
      vel_int_ += ki_.cwiseProduct(vel_err) * dt;
      vel_int_.z() = std::clamp(vel_int_.z(), -ctx_.gravity_m_s2, ctx_.gravity_m_s2);
    }
    return sp;
  }

  std::string name() const override { return "pid_fcu"; }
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
};

PidGains axisGains(const PidPosConfig& c, int axis, bool with_integral) {
  PidGains g;
  g.kp = c.kp[axis];
  g.ki = with_integral ? c.ki[axis] : 0.0;
  g.kd = c.kd[axis];
  g.integral_limit = c.integral_limit_m_s2[axis];
  return g;
}

// pid_pos ----------------------------------------------------------------------------------
class PidPos final : public Controller {
 public:
  PidPos(const PidPosConfig& c, const ControllerContext& ctx)
      : ctx_(ctx), pid_{Pid(axisGains(c, 0, true)), Pid(axisGains(c, 1, true)), Pid(axisGains(c, 2, true))} {
    limits_.tilt_max_rad = c.tilt_max_deg * kDegToRad;
  }

  AttitudeThrustSetpoint update(const PositionControllerInput& in, double dt) override {
    const Eigen::Vector3d e = in.p_ref_W - in.p_W, de = in.v_ref_W - in.v_W;
    const bool saturated = last_saturated_;
    for (int i = 0; i < 3; ++i) a_des_[i] = pid_[i].update(e[i], de[i], dt, saturated);
    const AttitudeThrustSetpoint sp = accelerationToAttitude(a_des_, in.yaw_ref_rad, ctx_, limits_);
    last_saturated_ = sp.tilt_limited || sp.thrust_limited;
    return sp;
  }

  std::string name() const override { return "pid_pos"; }
  std::vector<std::string> internalNames() const override { return {"int_x", "int_y", "int_z"}; }
  void internals(std::vector<double>& out) const override {
    out.assign({pid_[0].integral(), pid_[1].integral(), pid_[2].integral()});
  }

 private:
  ControllerContext ctx_;
  AttitudeMappingLimits limits_;
  Pid pid_[3];
  Eigen::Vector3d a_des_ = Eigen::Vector3d::Zero();
  bool last_saturated_ = false;
};

// ann_pd -----------------------------------------------------------------------------------
class AnnPd final : public Controller {
 public:
  AnnPd(const AnnPdConfig& c, const ControllerContext& ctx)
      : ctx_(ctx),
        pd_{Pid(axisGains(c.pd, 0, false)), Pid(axisGains(c.pd, 1, false)), Pid(axisGains(c.pd, 2, false))},
        ann_{AnnAxis(c.ann, "ann_x"), AnnAxis(c.ann, "ann_y"), AnnAxis(c.ann, "ann_z")} {
    limits_.tilt_max_rad = c.pd.tilt_max_deg * kDegToRad;
  }

  AttitudeThrustSetpoint update(const PositionControllerInput& in, double dt) override {
    const Eigen::Vector3d e = in.p_ref_W - in.p_W, de = in.v_ref_W - in.v_W;
    Eigen::Vector3d a_des;
    for (int i = 0; i < 3; ++i) {
      u_pd_[i] = pd_[i].update(e[i], de[i], dt, false);
      u_ann_[i] = ann_[i].update(u_pd_[i], e[i], de[i], dt);
      a_des[i] = u_pd_[i] - u_ann_[i];  // eq. (7)
    }
    return accelerationToAttitude(a_des, in.yaw_ref_rad, ctx_, limits_);
  }

  std::string name() const override { return "ann_pd"; }
  std::vector<std::string> internalNames() const override {
    return {"u_pd_x", "u_pd_y", "u_pd_z", "u_ann_x", "u_ann_y", "u_ann_z", "alpha_x", "alpha_y", "alpha_z"};
  }
  void internals(std::vector<double>& out) const override {
    out.assign({u_pd_.x(), u_pd_.y(), u_pd_.z(), u_ann_.x(), u_ann_.y(), u_ann_.z(), ann_[0].alpha(),
                ann_[1].alpha(), ann_[2].alpha()});
  }

 private:
  ControllerContext ctx_;
  AttitudeMappingLimits limits_;
  Pid pd_[3];
  AnnAxis ann_[3];
  Eigen::Vector3d u_pd_ = Eigen::Vector3d::Zero(), u_ann_ = Eigen::Vector3d::Zero();
};

// Loading ----------------------------------------------------------------------------------
Eigen::Vector3d nonNegativeAxes(ConfigMap& m, const std::string& xy_key, const std::string& z_key,
                                const Eigen::Vector3d& fallback) {
  const double xy = m.nonNegative(xy_key, fallback.x());
  const double z = m.nonNegative(z_key, fallback.z());
  return Eigen::Vector3d(xy, xy, z);
}

PidPosConfig loadPidPos(ConfigMap& m, const PidPosConfig& base) {
  PidPosConfig c = base;
  c.kp = nonNegativeAxes(m, "kp_xy", "kp_z", base.kp);
  c.ki = nonNegativeAxes(m, "ki_xy", "ki_z", base.ki);
  c.kd = nonNegativeAxes(m, "kd_xy", "kd_z", base.kd);
  const Eigen::Vector3d lim(m.positive("integral_limit_xy_m_s2", base.integral_limit_m_s2.x()),
                            m.positive("integral_limit_xy_m_s2", base.integral_limit_m_s2.y()),
                            m.positive("integral_limit_z_m_s2", base.integral_limit_m_s2.z()));
  c.integral_limit_m_s2 = lim;
  c.tilt_max_deg = m.inRange("tilt_max_deg", 1.0, 89.0, base.tilt_max_deg);
  m.finish();
  return c;
}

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
  c.velocity_feedforward = m.boolean("velocity_feedforward", c.velocity_feedforward);
  m.finish();
  return c;
}

}  // namespace

const std::vector<std::string>& controllerNames() {
  static const std::vector<std::string> names{"pid_fcu", "pid_pos", "ann_pd"};
  return names;
}

GainsSet loadGains(ConfigMap& root) {
  GainsSet g;
  if (root.has("inner_loop")) {
    ConfigMap m = root.map("inner_loop");
    g.inner_loop = loadInnerLoop(m);
  }
  if (root.has("pid_fcu")) {
    ConfigMap m = root.map("pid_fcu");
    g.pid_fcu = loadPidFcu(m);
  }
  if (root.has("pid_pos")) {
    ConfigMap m = root.map("pid_pos");
    g.pid_pos = loadPidPos(m, PidPosConfig{});
  }
  g.ann_pd.pd = g.pid_pos;
  if (root.has("ann_pd")) {
    ConfigMap m = root.map("ann_pd");
    if (m.has("pd")) {
      ConfigMap pd = m.map("pd");
      for (const char* k : {"ki_xy", "ki_z", "integral_limit_xy_m_s2", "integral_limit_z_m_s2"}) {
        if (pd.has(k)) pd.fail(k, "ann_pd's PD has no integral term (the ANN takes its place)");
      }
      g.ann_pd.pd = loadPidPos(pd, g.pid_pos);
    }
    if (m.has("ann")) {
      ConfigMap ann = m.map("ann");
      g.ann_pd.ann = loadAnnParams(ann);
    }
    m.finish();
  }
  return g;
}

GainsSet loadGainsFile(const std::string& path) {
  ConfigMap root(loadYamlFile(path), path, "");
  GainsSet g = loadGains(root);
  root.finish();
  return g;
}

ControllerConfig controllerConfig(const GainsSet& gains, const std::string& name) {
  if (name == "pid_fcu") return gains.pid_fcu;
  if (name == "pid_pos") return gains.pid_pos;
  if (name == "ann_pd") return gains.ann_pd;
  throw std::invalid_argument("unknown controller '" + name + "' (expected pid_fcu, pid_pos or ann_pd)");
}

std::unique_ptr<Controller> makeController(const ControllerConfig& config, const ControllerContext& ctx) {
  struct Visitor {
    const ControllerContext& ctx;
    std::unique_ptr<Controller> operator()(const PidFcuConfig& c) const { return std::make_unique<PidFcu>(c, ctx); }
    std::unique_ptr<Controller> operator()(const PidPosConfig& c) const { return std::make_unique<PidPos>(c, ctx); }
    std::unique_ptr<Controller> operator()(const AnnPdConfig& c) const { return std::make_unique<AnnPd>(c, ctx); }
  };
  return std::visit(Visitor{ctx}, config);
}

}  // namespace y6sim
