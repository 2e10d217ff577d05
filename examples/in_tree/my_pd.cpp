// my_pd: the in-tree route's example (docs/controllers.md, "Adding a controller"): a PD on
// position at the acceleration level. Copied into src/control/controllers/ it becomes a
// registered controller (the build lists that folder); tests/test_external.cpp compiles it
// from here and flies it, so the example stays correct.
#include "y6sim/control/loaders.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace {
struct MyPdConfig {
  double kp = 2.0, kd = 2.2;  ///< 1/s^2, 1/s
};
class MyPd final : public Controller {
 public:
  explicit MyPd(const MyPdConfig& c) : c_(c) {}
  ControllerOutput update(const ControllerInput& in, double) override {
    ControllerOutput out;
    out.a_des_W = c_.kp * (in.p_ref_W - in.p_W) + c_.kd * (in.v_ref_W - in.v_W);
    return out;
  }
  // Required of every controller (pure virtual): the tilt limit of the shared mapping; one not
  // at the acceleration level returns {}.
  AttitudeMappingLimits mappingLimits() const override { return {50.0 * kDegToRad}; }

 private:
  MyPdConfig c_;
};
}  // namespace

namespace registered {
const RegisteredController& my_pd() {
  static const RegisteredController spec = [] {
    RegisteredController s;
    s.name = "my_pd";
    s.display_name = "my PD";
    s.summary = "a PD on position";
    s.level = ControlLevel::kAcceleration;
    s.rate = ControlRate::kPosition;
    s.order = 50;
    s.load = [](ConfigMap& root) -> std::optional<ControllerFactory> {
      ConfigMap m = root.mapOrEmpty("my_pd");  // strict: an unknown key is an error
      MyPdConfig c;
      c.kp = m.nonNegative("kp", c.kp);
      c.kd = m.nonNegative("kd", c.kd);
      m.finish();
      return ControllerFactory([c](const ControllerContext&) { return std::make_unique<MyPd>(c); });
    };
    return s;
  }();
  return spec;
}
}  // namespace registered
}  // namespace y6sim
