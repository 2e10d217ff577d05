// ann_pd: the paper's ANN-assisted PD. Per axis a_des = u_PD - u_ANN (eq. 7), with
// u_PD = k_p e + k_d de/dt using pid_pos's k_p, k_d and tilt limit (so that the comparison
// isolates the ANN) unless the block has its own `pd:`, and u_ANN from the ANN trained online by
// the sliding-mode learning law (control/ann.hpp, docs/ann.md); acceleration level.
#include "y6sim/control/loaders.hpp"
#include "y6sim/control/ann.hpp"
#include "y6sim/control/position_pid.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace {

struct AnnPdConfig {
  PositionPidConfig pd;  ///< k_p, k_d and the tilt limit (k_i unused): pid_pos's by default
  AnnParams ann;         ///< the ANN per axis (x, y, z axes differ only in their weight seeds)
};

class AnnPd final : public Controller {
 public:
  AnnPd(const AnnPdConfig& c, const ControllerContext&)
      : pd_{Pid(axisGains(c.pd, 0, false)), Pid(axisGains(c.pd, 1, false)), Pid(axisGains(c.pd, 2, false))},
        ann_{AnnAxis(c.ann, "ann_x"), AnnAxis(c.ann, "ann_y"), AnnAxis(c.ann, "ann_z")} {
    limits_.tilt_max_rad = c.pd.tilt_max_deg * kDegToRad;
    freeze_ = c.ann.freeze_on_saturation;
  }

  ControllerOutput update(const ControllerInput& in, double dt) override {
    const Eigen::Vector3d e = in.p_ref_W - in.p_W, de = in.v_ref_W - in.v_W;
    ControllerOutput out;
    for (int i = 0; i < 3; ++i) {
      u_pd_[i] = pd_[i].update(e[i], de[i], dt, false);
      u_ann_[i] = ann_[i].update(u_pd_[i], e[i], de[i], dt, !(freeze_ && saturated_));
      out.a_des_W[i] = u_pd_[i] - u_ann_[i];  // eq. (7)
    }
    return out;
  }

  AttitudeMappingLimits mappingLimits() const override { return limits_; }
  /// freeze_on_saturation: the next update does not learn while this one saturated.
  void mapped(const AttitudeThrustSetpoint& sp) override { saturated_ = sp.tilt_limited || sp.thrust_limited; }

  std::vector<std::string> internalNames() const override {
    return {"u_pd_x", "u_pd_y", "u_pd_z", "u_ann_x", "u_ann_y", "u_ann_z", "alpha_x", "alpha_y", "alpha_z"};
  }
  void internals(std::vector<double>& out) const override {
    out.assign({u_pd_.x(), u_pd_.y(), u_pd_.z(), u_ann_.x(), u_ann_.y(), u_ann_.z(), ann_[0].alpha(),
                ann_[1].alpha(), ann_[2].alpha()});
  }

 private:
  AttitudeMappingLimits limits_;
  Pid pd_[3];
  AnnAxis ann_[3];
  bool freeze_ = false;      ///< ann.freeze_on_saturation
  bool saturated_ = false;   ///< the previous update's mapping saturated
  Eigen::Vector3d u_pd_ = Eigen::Vector3d::Zero(), u_ann_ = Eigen::Vector3d::Zero();
};

/// `ann_pd:` with optional `pd:` (over pid_pos's gains, no integral keys) and `ann:` blocks.
AnnPdConfig loadAnnPd(ConfigMap& root) {
  AnnPdConfig c;
  {
    ConfigMap pid_pos = root.mapOrEmpty("pid_pos");  // the shared k_p, k_d (pid_pos's loader checks it too)
    c.pd = loadPositionPid(pid_pos, PositionPidConfig{});
  }
  ConfigMap m = root.mapOrEmpty("ann_pd");
  if (m.has("pd")) {
    ConfigMap pd = m.map("pd");
    for (const char* k : {"ki_xy", "ki_z", "integral_limit_xy_m_s2", "integral_limit_z_m_s2"}) {
      if (pd.has(k)) pd.fail(k, "ann_pd's PD has no integral term (the ANN takes its place)");
    }
    c.pd = loadPositionPid(pd, c.pd);
  }
  if (m.has("ann")) {
    ConfigMap ann = m.map("ann");
    c.ann = loadAnnParams(ann);
  }
  m.finish();
  return c;
}

}  // namespace

namespace registered {
const RegisteredController& ann_pd() {
  static const RegisteredController spec = [] {
    RegisteredController s;
    s.name = "ann_pd";
    s.display_name = "ANN-PD";
    s.summary = "the paper's PD assisted by an ANN trained online by a sliding-mode law";
    s.level = ControlLevel::kAcceleration;
    s.rate = ControlRate::kPosition;
    s.order = 30;
    s.load = [](ConfigMap& root) -> std::optional<ControllerFactory> {
      const AnnPdConfig c = loadAnnPd(root);
      return ControllerFactory([c](const ControllerContext& ctx) { return std::make_unique<AnnPd>(c, ctx); });
    };
    return s;
  }();
  return spec;
}
}  // namespace registered

}  // namespace y6sim
