// pid_pos: a conventional PID position controller, per axis
// a_des = k_p e + k_i int(e) + k_d de/dt with de/dt = v_ref - v, the integral clamped and frozen
// while the shared mapping saturates (tilt or thrust); acceleration level
// (docs/controllers.md, "pid_pos"). Through de/dt it sees the reference velocity, which pid_fcu
// does not.
#include "y6sim/control/loaders.hpp"
#include "y6sim/control/position_pid.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace {

class PidPos final : public Controller {
 public:
  PidPos(const PositionPidConfig& c, const ControllerContext&)
      : pid_{Pid(axisGains(c, 0, true)), Pid(axisGains(c, 1, true)), Pid(axisGains(c, 2, true))} {
    limits_.tilt_max_rad = c.tilt_max_deg * kDegToRad;
  }

  ControllerOutput update(const ControllerInput& in, double dt) override {
    const Eigen::Vector3d e = in.p_ref_W - in.p_W, de = in.v_ref_W - in.v_W;
    ControllerOutput out;
    for (int i = 0; i < 3; ++i) out.a_des_W[i] = pid_[i].update(e[i], de[i], dt, saturated_);
    return out;
  }

  AttitudeMappingLimits mappingLimits() const override { return limits_; }
  /// The integral freezes at the next step while the mapping saturates.
  void mapped(const AttitudeThrustSetpoint& sp) override { saturated_ = sp.tilt_limited || sp.thrust_limited; }

  std::vector<std::string> internalNames() const override { return {"int_x", "int_y", "int_z"}; }
  void internals(std::vector<double>& out) const override {
    out.assign({pid_[0].integral(), pid_[1].integral(), pid_[2].integral()});
  }

 private:
  AttitudeMappingLimits limits_;
  Pid pid_[3];
  bool saturated_ = false;  ///< the previous step's mapping saturated
};

}  // namespace

namespace registered {
const RegisteredController& pid_pos() {
  static const RegisteredController spec = [] {
    RegisteredController s;
    s.name = "pid_pos";
    s.display_name = "PID_pos";
    s.summary = "per-axis PID on position with the reference velocity in de/dt";
    s.level = ControlLevel::kAcceleration;
    s.rate = ControlRate::kPosition;
    s.order = 20;
    s.load = [](ConfigMap& root) -> std::optional<ControllerFactory> {
      ConfigMap m = root.mapOrEmpty("pid_pos");
      const PositionPidConfig c = loadPositionPid(m, PositionPidConfig{});
      return ControllerFactory([c](const ControllerContext& ctx) { return std::make_unique<PidPos>(c, ctx); });
    };
    return s;
  }();
  return spec;
}
}  // namespace registered

}  // namespace y6sim
