// Vehicle YAML loading: the default file, and malformed files each rejected with its message.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "test_helpers.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/scenario/loaders.hpp"

namespace y6sim {
namespace {

TEST(VehicleConfig, DefaultFileLoadsWithTheDocumentedNumbers) {
  // The numbers of docs/models.md ("Default vehicle").
  const VehicleParams p = test::defaultVehicle();
  EXPECT_DOUBLE_EQ(p.mass_kg, 2.2);
  EXPECT_DOUBLE_EQ(p.inertia_kg_m2.y(), 0.025);
  EXPECT_EQ(p.airframe, "y6");
  ASSERT_EQ(p.rotorCount(), 6);
  for (const Rotor& r : p.rotors) {
    EXPECT_DOUBLE_EQ(r.k_f, 8.54858e-6);
    EXPECT_NEAR(r.k_tau / r.k_f, 0.016, 1e-6);
  }
  EXPECT_DOUBLE_EQ(p.rotors[1].efficiency, 0.75);
  EXPECT_TRUE(p.rotors[1].coaxial_lower);
  EXPECT_EQ(p.rotors[0].efficiency, 1.0);
  EXPECT_NEAR(Mixer(p).thrustLimit(), 46.5, 0.1);
}

TEST(VehicleConfig, ZeroOmegaMinAndZeroDragAreAllowed) {
  const VehicleParams p = loadVehicleFile(test::sourcePath("tests/data/vehicles/ok_silent_zero_drag.yaml"));
  for (const Rotor& r : p.rotors) EXPECT_EQ(r.omega_min_rad_s, 0.0);
  EXPECT_EQ(p.rotor_drag, 0.0);
  EXPECT_EQ(p.body_cd_area_m2, 0.0);
}

TEST(VehicleConfig, FileFollowsIncludesAndAScenarioIsCheckedWhole) {
  // vehicle-info on a scenario: the vehicle its includes give, the scenario's own keys checked.
  const VehicleParams p = loadVehicleFile(test::sourcePath("scenarios/circle.yaml"));
  EXPECT_DOUBLE_EQ(p.mass_kg, 2.2);
  const std::string dir = ::testing::TempDir();
  const std::string heavy = dir + "/y6sim_heavy_vehicle.yaml";
  std::ofstream(heavy) << "include: [" << test::sourcePath("scenarios/vehicles/y6_default.yaml")
                       << "]\nvehicle:\n  mass_kg: 2.5\n";
  EXPECT_DOUBLE_EQ(loadVehicleFile(heavy).mass_kg, 2.5);
  const std::string bad = dir + "/y6sim_bad_scenario.yaml";
  std::ofstream(bad) << "include: [" << test::sourcePath("scenarios/circle.yaml") << "]\nbogus: 1\n";
  EXPECT_THROW(loadVehicleFile(bad), ConfigError);
}

struct BadVehicle {
  const char* file;
  const char* message;  ///< expected text after "tests/data/vehicles/<file>:"
};

class VehicleConfigRejects : public ::testing::TestWithParam<BadVehicle> {};

TEST_P(VehicleConfigRejects, WithLocatedMessage) {
  const std::string rel = std::string("tests/data/vehicles/") + GetParam().file;
  const std::string path = test::sourcePath(rel);
  try {
    loadVehicleFile(path);
    FAIL() << "accepted " << rel;
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":" + GetParam().message);
  }
}

INSTANTIATE_TEST_SUITE_P(
    MalformedFiles, VehicleConfigRejects,
    ::testing::Values(
        BadVehicle{"negative_mass.yaml", "2:12: vehicle.mass_kg: must be positive, got '-2.2'"},
        BadVehicle{"nan_mass.yaml", "2:12: vehicle.mass_kg: must be a finite number, got '.nan'"},
        BadVehicle{"typo_key.yaml", "2:3: vehicle.mas_kg: unknown key (did you mean 'mass_kg'?)"},
        BadVehicle{"unknown_key.yaml", "4:3: vehicle.colour: unknown key"},
        BadVehicle{"duplicate_key.yaml", "3:3: vehicle.mass_kg: duplicate key"},
        BadVehicle{"short_inertia.yaml", "3:18: vehicle.inertia_kg_m2: expected a list of 3 numbers, got a list of 2"},
        BadVehicle{"zero_inertia.yaml", "3:18: vehicle.inertia_kg_m2: every principal inertia must be positive, got 0"},
        BadVehicle{"text_number.yaml", "5:8: vehicle.k_f: expected a number, got 'fast'"},
        BadVehicle{"missing_key.yaml", "12:5: vehicle.motor.tau_down_s: required key is missing"},
        BadVehicle{"efficiency_above_one.yaml", "10:23: vehicle.airframe.lower_efficiency: must be in (0, 1], got 1.3"},
        BadVehicle{"negative_drag.yaml", "17:17: vehicle.drag.rotor_drag: must not be negative, got '-1e-5'"},
        BadVehicle{"cannot_hover.yaml",
                   "12:5: vehicle.motor: vehicle cannot hover: thrust limit with zero torques "
                   "18.8496 N is not above the weight 21.5746 N, got omega_max_rad_s 700"},
        BadVehicle{"cannot_tilt.yaml",
                   "12:5: vehicle.motor: thrust limit with zero torques 27.7936 N cannot hold 45 deg tilt (needs "
                   "30.5111 N), got omega_max_rad_s 850"}),
    [](const ::testing::TestParamInfo<BadVehicle>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      for (char& c : name) c = (c == '_') ? 'X' : c;
      return name;
    });

TEST(VehicleConfig, YamlSyntaxErrorIsLocated) {
  const std::string path = test::sourcePath("tests/data/vehicles/syntax_error.yaml");
  try {
    loadVehicleFile(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4:15:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace y6sim
