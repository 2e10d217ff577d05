// `y6sim vehicle-info FILE`: validates a vehicle file (or a scenario, includes followed) and prints
// its derived figures.
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/scenario/loaders.hpp"

namespace y6sim::cli {
namespace {

struct VehicleInfoOptions {
  std::string file;  ///< a vehicle file, or a scenario or fragment whose includes give the vehicle
};

int runVehicleInfo(const VehicleInfoOptions& o) {
  const VehicleParams p = loadVehicleFile(o.file);
  const Mixer mixer(p);
  const RotorArray trim = trimRotorSpeeds(p);
  const double weight = p.mass_kg * p.gravity_m_s2;
  std::cout << o.file << ": valid vehicle\n"
            << "  mass " << p.mass_kg << " kg, weight " << weight << " N\n"
            << "  trim speeds: top " << trim[0] << " rad/s, bottom " << trim[1] << " rad/s\n"
            << "  yaw-balanced thrust limit " << yawBalancedThrustLimit(p) << " N (thrust/weight "
            << yawBalancedThrustLimit(p) / weight << ")\n"
            << "  max torque about x, y, z at hover: " << mixer.maxTorque().transpose() << " N m\n";
  return 0;
}

}  // namespace

void setupVehicleInfo(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<VehicleInfoOptions>();
  CLI::App* sub = app.add_subcommand("vehicle-info", "Validate a vehicle file and print its derived figures");
  sub->add_option("file", opt->file, "a vehicle file, or a scenario or fragment (includes followed)")->required()->check(CLI::ExistingFile);
  sub->callback([opt, &exit_code]() { exit_code = runVehicleInfo(*opt); });
}

}  // namespace y6sim::cli
