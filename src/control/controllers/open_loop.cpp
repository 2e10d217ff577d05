// open_loop: rotor speed commands played from a CSV file (control/open_loop.hpp), for validating
// the truth model against flight logs or another simulator. It is in the registry so that
// `--controller open_loop` works like any other name, but it ignores the reference: it is left
// out of default controller lists and of the tests that fly a reference. Available only in a
// scenario with an `open_loop: {commands_csv: FILE}` block (the path relative to that file).
#include <filesystem>
#include <stdexcept>
#include <string>

#include "y6sim/control/loaders.hpp"
#include "y6sim/control/open_loop.hpp"
#include "y6sim/control/registry.hpp"

namespace y6sim {
namespace {

class OpenLoop final : public Controller {
 public:
  explicit OpenLoop(std::shared_ptr<const RotorCommandSchedule> s) : schedule_(std::move(s)) {}
  /// Not at the acceleration level (rotor speeds from a file): the shared mapping is not used.
  AttitudeMappingLimits mappingLimits() const override { return {}; }
  ControllerOutput update(const ControllerInput& in, double) override {
    ControllerOutput out;
    out.omega_cmd_rad_s = schedule_->at(in.t_s);
    return out;
  }

 private:
  std::shared_ptr<const RotorCommandSchedule> schedule_;
};

}  // namespace

namespace registered {
const RegisteredController& open_loop();
}  // namespace registered

ControllerDefinition openLoopDefinition(std::shared_ptr<const RotorCommandSchedule> schedule) {
  const ControllerSpec& spec = registered::open_loop();
  return ControllerDefinition{spec.name, spec.level, spec.rate,
                              [schedule](const ControllerContext& ctx) {
                                if (schedule->rotorCount() != ctx.rotor_count) {
                                  throw std::runtime_error("open_loop: the commands file has " +
                                                           std::to_string(schedule->rotorCount()) +
                                                           " rotor columns for a vehicle of " +
                                                           std::to_string(ctx.rotor_count) + " rotors");
                                }
                                return std::make_unique<OpenLoop>(schedule);
                              },
                              {}, SetpointOptions{}, std::nullopt, {}};
}

namespace registered {
const RegisteredController& open_loop() {
  static const RegisteredController spec = [] {
    RegisteredController s;
    s.name = "open_loop";
    s.display_name = "open loop";
    s.summary = "rotor speed commands played from a CSV file (ignores the reference)";
    s.level = ControlLevel::kRotorSpeeds;
    s.rate = ControlRate::kInner;
    s.order = 1000;
    s.flies_reference = false;
    s.needs = "an open_loop: block with commands_csv";
    s.load = [](ConfigMap& root) -> std::optional<ControllerFactory> {
      if (!root.has("open_loop")) return std::nullopt;
      ConfigMap ol = root.map("open_loop");
      const std::string csv = ol.string("commands_csv");
      const std::filesystem::path p =
          std::filesystem::path(ol.fileOf(ol.keyPath("commands_csv"))).parent_path() / csv;
      std::error_code ec;
      const std::filesystem::file_status st = std::filesystem::status(p, ec);
      if (!std::filesystem::exists(st)) ol.fail("commands_csv", "file not found", "'" + csv + "' (" + p.string() + ")");
      if (!std::filesystem::is_regular_file(st)) {
        ol.fail("commands_csv", "not a regular file", "'" + csv + "' (" + p.string() + ")");
      }
      auto schedule = std::make_shared<RotorCommandSchedule>(RotorCommandSchedule::fromCsv(p.string()));
      ol.finish();
      return openLoopDefinition(std::move(schedule)).make;
    };
    return s;
  }();
  return spec;
}
}  // namespace registered

}  // namespace y6sim
