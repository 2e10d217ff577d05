// The three position controllers of the study and their factory.
//
// - `pid_fcu`: the PX4 multicopter position cascade fed with position setpoints only
//   (design.md section 6): v_sp = MPC_XY_P / MPC_Z_P (p_sp - p) [+ v_ref if feed-forward is on],
//   horizontal norm limited to MPC_XY_VEL_MAX, vertical to [-MPC_Z_VEL_MAX_DN, MPC_Z_VEL_MAX_UP];
//   a_sp = K_v (v_sp - v) + I - K_d dv/dt (dv/dt differenced and low-passed at MPC_VELD_LP);
//   PX4's anti-windup: tracking anti-windup horizontally (the integral is fed
//   v_err - 2/K_v (a_sp - a_produced) while the output saturates), conditional integration
//   vertically, vertical integral bounded by g.
// - `pid_pos`: a_des = k_p e + k_i int(e) + k_d de/dt per axis, de/dt = v_ref - v, integral
//   clamped and frozen while the mapping saturates.
// - `ann_pd`: a_des = u_PD - u_ANN per axis, u_PD = k_p e + k_d de/dt with pid_pos's k_p and
//   k_d, u_ANN from the paper's ANN and sliding-mode learning law (ann.hpp).
// All map a_des to attitude and thrust with `accelerationToAttitude` and their own tilt limit.
// Gains come from one file shared by every scenario (scenarios/controllers/paper_gains.yaml).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "y6sim/config/config.hpp"
#include "y6sim/control/ann.hpp"
#include "y6sim/control/controller.hpp"
#include "y6sim/control/inner_loop.hpp"

namespace y6sim {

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
  bool velocity_feedforward = false;  ///< add v_ref to v_sp (off: position setpoints only, as the paper's PID_FCU)
};

struct PidPosConfig {
  // Gains per axis (x, y, z)
  Eigen::Vector3d kp = Eigen::Vector3d(2.0, 2.0, 4.0);  ///< k_p (1/s^2)
  Eigen::Vector3d ki = Eigen::Vector3d(0.3, 0.3, 1.0);  ///< k_i (1/s^3)
  Eigen::Vector3d kd = Eigen::Vector3d(2.2, 2.2, 3.0);  ///< k_d (1/s)
  // Limits
  Eigen::Vector3d integral_limit_m_s2 = Eigen::Vector3d(2.0, 2.0, 2.0);  ///< |k_i int e| bound (m/s^2)
  double tilt_max_deg = 50.0;  ///< tilt limit of the mapping (deg)
};

struct AnnPdConfig {
  PidPosConfig pd;  ///< k_p, k_d and the tilt limit (k_i unused): pid_pos's by default
  AnnParams ann;    ///< the ANN per axis (x, y, z axes differ only in their weight seeds)
};

using ControllerConfig = std::variant<PidFcuConfig, PidPosConfig, AnnPdConfig>;

/// The controller names the factory knows.
const std::vector<std::string>& controllerNames();

/// A gains file: the shared inner loop and every position controller.
struct GainsSet {
  InnerLoopParams inner_loop;
  PidFcuConfig pid_fcu;
  PidPosConfig pid_pos;
  AnnPdConfig ann_pd;
};

/// Reads the `inner_loop:`, `pid_fcu:`, `pid_pos:` and `ann_pd:` blocks (each optional, strict).
/// ann_pd takes pid_pos's k_p, k_d and tilt limit unless its block gives its own `pd:`.
GainsSet loadGains(ConfigMap& root);
GainsSet loadGainsFile(const std::string& path);

/// The config of controller `name` (one of controllerNames()); std::invalid_argument otherwise.
ControllerConfig controllerConfig(const GainsSet& gains, const std::string& name);

std::unique_ptr<Controller> makeController(const ControllerConfig& config, const ControllerContext& ctx);

}  // namespace y6sim
