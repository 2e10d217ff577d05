// `y6sim validate FILE...`: checks scenario, vehicle or gains files without flying.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "y6sim/scenario/scenario.hpp"

namespace y6sim::cli {
namespace {

struct ValidateOptions {
  std::vector<std::string> files;
  std::vector<std::string> sets;  ///< KEY.PATH=VALUE overrides, as `run --set` applies them
};

int runValidate(const ValidateOptions& o) {
  int failures = 0;
  std::vector<ConfigOverride> overrides;
  for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
  for (const auto& f : o.files) {
    try {
      // A file with any scenario-level key is a scenario; otherwise it is a fragment meant for
      // include (vehicle, gains or environment blocks), validated by the same readers.
      const MergedYaml merged = loadMergedYaml(f, overrides);
      const YAML::Node& root = merged.root;
      bool scenario = false;
      for (const char* key : {"trajectory", "name", "description", "controllers", "seed", "duration_s"}) {
        scenario = scenario || static_cast<bool>(root[key]);
      }
      if (scenario) {
        const Scenario sc = loadScenario(f, overrides);
        std::cout << f << ": ok (scenario '" << sc.name << "', " << sc.setup.trajectory->duration_s() << " s)\n";
      } else {
        if (!overrides.empty()) throw std::invalid_argument(f + ": --set applies to scenarios, not include fragments");
        validateFragment(f);
        std::cout << f << ": ok (include fragment)\n";
      }
    } catch (const std::exception& e) {
      std::cerr << e.what() << '\n';
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

void setupValidate(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand("validate", "Check scenario, vehicle or gains files without flying");
  sub->add_option("files", opt->files, "YAML files")->required();
  sub->add_option("--set", opt->sets, "override a scenario key as run does: KEY.PATH=VALUE (repeatable)");
  sub->callback([opt, &exit_code]() { exit_code = runValidate(*opt); });
}

}  // namespace y6sim::cli
