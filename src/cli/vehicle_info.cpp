// `y6sim vehicle-info FILE`: validates a vehicle file (or a scenario, includes followed) and prints
// its rotor table and derived figures: the effectiveness matrix, hover speed per rotor, thrust and
// torque authority, and the airframe as PX4 control-allocation parameters (docs/models.md,
// "vehicle-info").
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/scenario/loaders.hpp"

namespace y6sim::cli {
namespace {

struct VehicleInfoOptions {
  std::string file;  ///< a vehicle file, or a scenario or fragment whose includes give the vehicle
};

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x + 0.0);
  return buf;
}

std::string general(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x + 0.0);
  return buf;
}

int runVehicleInfo(const VehicleInfoOptions& o) {
  const VehicleParams p = loadVehicleFile(o.file);
  const Mixer mixer(p);
  const RotorArray trim = trimRotorSpeeds(p);
  const double weight = p.mass_kg * p.gravity_m_s2;
  const int n = p.rotorCount();
  std::cout << o.file << ": valid vehicle\n"
            << "  airframe " << p.airframe << ", " << n << " rotors\n"
            << "  mass " << p.mass_kg << " kg, weight " << weight << " N\n"
            << "  rotors (body frame FLU; direction seen from above; hover speed at trim):\n"
            << "     #        x_m        y_m        z_m   axis_x   axis_y   axis_z  dir          k_f        k_tau    eta"
               "  omega_min  omega_max  hover_rad_s\n";
  for (int i = 0; i < n; ++i) {
    const Rotor& r = p.rotors[static_cast<std::size_t>(i)];
    char line[320];
    std::snprintf(line, sizeof line,
                  "  %4d %10.5f %10.5f %10.5f %8.5f %8.5f %8.5f  %-3s %12.6g %12.6g %6.4f %10.2f %10.2f %12.3f\n", i + 1,
                  r.position_B_m.x() + 0.0, r.position_B_m.y() + 0.0, r.position_B_m.z() + 0.0, r.axis_B.x() + 0.0,
                  r.axis_B.y() + 0.0, r.axis_B.z() + 0.0, r.spin > 0.0 ? "cw" : "ccw", r.k_f, r.k_tau, r.efficiency,
                  r.omega_min_rad_s, r.omega_max_rad_s, trim[i]);
    std::cout << line;
  }
  const EffectivenessMatrix& B = mixer.effectiveness();
  std::cout << "  effectiveness matrix (per N of rotor thrust; rows: force along z_B, tau_x, tau_y, tau_z in N m):\n";
  const char* rows[4] = {"F_z  ", "tau_x", "tau_y", "tau_z"};
  for (int r = 0; r < 4; ++r) {
    std::cout << "    " << rows[r];
    for (int i = 0; i < n; ++i) std::cout << " " << fixed(B(r, i), 6);
    std::cout << "\n";
  }
  std::cout << "  thrust limit with zero torques " << mixer.thrustLimit() << " N (thrust/weight "
            << mixer.thrustLimit() / weight << ")\n"
            << "  max torque about x, y, z at hover: " << mixer.maxTorque().transpose() << " N m\n";
  {
    VehicleParams rotor_only = p;
    rotor_only.body_cd_area_m2 = 0.0;
    const double deg = 3.14159265358979323846 / 180.0;
    std::cout << "  still-air level-flight speed at 45 / 50 deg tilt (the cap drag sets): "
              << fixed(levelFlightSpeed(p, 45 * deg), 2) << " / " << fixed(levelFlightSpeed(p, 50 * deg), 2)
              << " m/s; rotor drag alone " << fixed(levelFlightSpeed(rotor_only, 45 * deg), 2) << " / "
              << fixed(levelFlightSpeed(rotor_only, 50 * deg), 2) << " m/s\n";
  }
  std::cout
            << "  PX4 control allocation (CA_*; PX4's body frame is FRD: y and z change sign; CT is the thrust at\n"
            << "  full speed, N; KM = K_tau / K_F, positive for a counter-clockwise rotor):\n"
            << "    param set CA_AIRFRAME 0\n"
            << "    param set CA_ROTOR_COUNT " << n << "\n";
  for (int i = 0; i < n; ++i) {
    const Rotor& r = p.rotors[static_cast<std::size_t>(i)];
    const std::string pre = "    param set CA_ROTOR" + std::to_string(i) + "_";
    std::cout << pre << "PX " << general(r.position_B_m.x()) << "\n"
              << pre << "PY " << general(-r.position_B_m.y()) << "\n"
              << pre << "PZ " << general(-r.position_B_m.z()) << "\n"
              << pre << "AX " << general(r.axis_B.x()) << "\n"
              << pre << "AY " << general(-r.axis_B.y()) << "\n"
              << pre << "AZ " << general(-r.axis_B.z()) << "\n"
              << pre << "CT " << general(r.efficiency * r.k_f * r.omega_max_rad_s * r.omega_max_rad_s) << "\n"
              << pre << "KM " << general(-r.spin * r.k_tau / r.k_f) << "\n";
  }
  return 0;
}

}  // namespace

void setupVehicleInfo(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<VehicleInfoOptions>();
  CLI::App* sub = app.add_subcommand("vehicle-info", "Validate a vehicle file and print its rotor table and derived figures");
  sub->add_option("file", opt->file, "a vehicle file, or a scenario or fragment (includes followed)")->required()->check(CLI::ExistingFile);
  sub->callback([opt, &exit_code]() { exit_code = runVehicleInfo(*opt); });
}

}  // namespace y6sim::cli
