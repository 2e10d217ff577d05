// Scenario files: includes, overrides, and malformed files each rejected with file, line and key.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_helpers.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim {
namespace {

std::string dataPath(const std::string& file) { return test::sourcePath("tests/data/scenarios/" + file); }

TEST(Scenario, IncludesMergeAndTheScenarioOverrides) {
  const Scenario sc = loadScenario(dataPath("ok_base.yaml"));
  EXPECT_EQ(sc.name, "base");
  EXPECT_EQ(sc.seed, 4u);
  EXPECT_DOUBLE_EQ(sc.setup.vehicle.mass_kg, 2.2);  // from the included vehicle file
  EXPECT_EQ(sc.controllers, (std::vector<std::string>{"pid_pos", "ann_pd"}));
  EXPECT_DOUBLE_EQ(sc.setup.wind.speed_m_s, 2.0);
  EXPECT_NEAR(sc.setup.trajectory->duration_s(), 1.0 + 10.0 / 3.0 + 3.0 / 4.0, 1e-9);  // ramp at 4 m/s^2
}

TEST(Scenario, CommandLineOverridesApplyLastAndAreChecked) {
  const Scenario sc =
      loadScenario(dataPath("ok_base.yaml"), {parseOverride("vehicle.mass_kg=2.5"), parseOverride("pid_pos.kp_xy=3")});
  EXPECT_DOUBLE_EQ(sc.setup.vehicle.mass_kg, 2.5);
  // With the vehicle 1 m behind the reference in x and at rest, the first step's P term is k_p.
  ControllerInput in;
  in.p_ref_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  ControllerContext ctx;
  ctx.mass_kg = 2.5;
  ctx.gravity_m_s2 = 9.80665;
  EXPECT_DOUBLE_EQ(sc.controller_set.get("pid_pos").make(ctx)->update(in, 0.03).a_des_W.x(), 3.0);
  auto ann = sc.controller_set.get("ann_pd").make(ctx);  // ann_pd shares pid_pos's k_p
  ann->update(in, 0.03);
  std::vector<double> internals;
  ann->internals(internals);
  EXPECT_DOUBLE_EQ(internals.at(0), 3.0) << ann->internalNames().at(0);
  try {
    loadScenario(dataPath("ok_base.yaml"), {parseOverride("pid_pos.kp_xyz=3")});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set pid_pos.kp_xyz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pid_pos.kp_xyz: unknown key"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseOverride("no_equals_sign"), std::invalid_argument);
}

TEST(Scenario, ErrorsInAnIncludedFileNameThatFile) {
  // A bad key in the including scenario names the scenario...
  const std::string path = dataPath("bad_gain_negative.yaml");
  try {
    loadScenario(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
  }
  // ...and a bad gust or trajectory element inside an included fragment names the fragment,
  // at the fragment's own line.
  const std::string fragment = dataPath("fragments/bad_gust.yaml");
  try {
    loadScenario(dataPath("includes_bad_fragment.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), fragment + ":7:19: wind.gusts[0].duration_s: must be positive, got '-2'");
  }
  const std::string traj = dataPath("fragments/bad_trajectory.yaml");
  try {
    loadScenario(dataPath("includes_bad_trajectory.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), traj + ":10:18: trajectory.elements[1].speed_m_s: must be positive, got '0'");
  }
}

TEST(Scenario, PaperScenariosLoad) {
  for (const char* f : {"zigzag_line", "zigzag", "circle", "circle_5m"}) {
    const Scenario sc = loadScenario(test::sourcePath(std::string("scenarios/") + f + ".yaml"));
    EXPECT_EQ(sc.name, f);
    EXPECT_GT(sc.setup.trajectory->duration_s(), 10.0);
  }
  const Scenario zl = loadScenario(test::sourcePath("scenarios/zigzag_line.yaml"));
  EXPECT_NEAR(zl.setup.trajectory->pathLength_m(), 151.4, 0.1);
  EXPECT_NEAR(zl.setup.wind.speed_m_s, 5.0, 1e-12);
  EXPECT_NEAR(zl.setup.gps.noise_std_h_m, 0.02, 1e-12);
}

struct BadScenario {
  const char* file;
  const char* message;  ///< expected text after "<path>:"
};
void PrintTo(const BadScenario& b, std::ostream* os) { *os << b.file; }

class ScenarioRejects : public ::testing::TestWithParam<BadScenario> {};

TEST_P(ScenarioRejects, WithFileLineAndKey) {
  const std::string path = dataPath(GetParam().file);
  std::string got;
  try {
    loadScenario(path);
  } catch (const ConfigError& e) {
    got = e.what();
  }
  // Messages name the path the way it was given (the missing-include message also shows it).
  std::string expected = std::string(GetParam().message);
  const std::string rel = "tests/data/scenarios/";
  for (std::size_t at = expected.find(rel); at != std::string::npos; at = expected.find(rel, at + 1)) {
    expected.replace(at, rel.size(), test::sourcePath(rel));
    at += test::sourcePath(rel).size() - rel.size();
  }
  EXPECT_EQ(got, path + ":" + expected);
}

INSTANTIATE_TEST_SUITE_P(
    MalformedScenarios, ScenarioRejects,
    ::testing::Values(
        BadScenario{"bad_ann_neurons_zero.yaml", "10:21: ann_pd.ann.hidden_neurons: must be in [1, 5000], got '0'"},
        BadScenario{"bad_duplicate_key.yaml", "8:1: seed: duplicate key"},
        BadScenario{"bad_duration_negative.yaml", "8:13: duration_s: must be positive, got '-1'"},
        BadScenario{"bad_empty_trajectory.yaml", "15:13: trajectory.elements: expected at least 1 item, got a list of 0"},
        BadScenario{"bad_estimator_key.yaml", "10:3: estimator.accel_noise: unknown key"},
        BadScenario{"bad_fcu_typo.yaml", "9:3: pid_fcu.MPC_XY_VEL_MAXX: unknown key"},
        BadScenario{"bad_gain_negative.yaml", "9:10: pid_pos.kp_xy: must not be negative, got '-2.0'"},
        BadScenario{"bad_gps_preset.yaml", "12:11: gps.preset: must be one of rtk, ideal, got 'galileo'"},
        BadScenario{"bad_integrator_method.yaml", "9:11: integrator.method: must be one of cvode, rk4, got 'euler'"},
        BadScenario{"bad_list_type.yaml", "17:16: trajectory.elements[0].point_m: expected a list of 3 numbers, got '5.0'"},
        BadScenario{"bad_metrics_start.yaml", "9:12: metrics.start_s: must be before the end of the flight (5.08333 s), got '100'"},
        BadScenario{"bad_missing_include.yaml", "4:5: include: file not found, got '../../../scenarios/controllers/no_such_gains.yaml' (tests/data/scenarios/../../../scenarios/controllers/no_such_gains.yaml)"},
        BadScenario{"bad_missing_trajectory.yaml", "13:1: trajectry: unknown key (did you mean 'trajectory'?)"},
        BadScenario{"bad_negative_seed.yaml", "7:7: seed: expected a non-negative integer seed, got '-4'"},
        BadScenario{"bad_negative_speed.yaml", "21:18: trajectory.elements[1].speed_m_s: must be positive, got '-3.0'"},
        BadScenario{"bad_rates_position_above_inner.yaml", "10:16: rates.position_hz: must be in [1, 250], got '500'"},
        BadScenario{"bad_seed_type.yaml", "7:7: seed: expected a non-negative integer seed, got 'four'"},
        BadScenario{"bad_syntax_error.yaml", "7:5: YAML syntax error: end of sequence flow not found"},
        BadScenario{"bad_trajectory_kind.yaml", "19:13: trajectory.elements[1].kind: must be one of hover, line, polyline, zigzag, circle, got 'spiral'"},
        BadScenario{"bad_typo_top_key.yaml", "7:1: sede: unknown key"},
        BadScenario{"bad_unknown_controller.yaml", "6:24: controllers: unknown controller (expected pid_fcu, pid_pos, ann_pd or open_loop), got 'lqr'"},
        BadScenario{"bad_unknown_top_key.yaml", "8:1: colour: unknown key"},
        BadScenario{"bad_vehicle_override_mass.yaml", "9:12: vehicle.mass_kg: must be positive, got '0'"},
        BadScenario{"bad_wind_negative.yaml", "9:14: wind.speed_m_s: must not be negative, got '-2.0'"},
        BadScenario{"bad_wind_unknown_key.yaml", "11:3: wind.gustiness: unknown key"}),
    [](const ::testing::TestParamInfo<BadScenario>& info) {
      std::string name = info.param.file;
      name = name.substr(4, name.find('.') - 4);
      for (char& c : name) c = (c == '_') ? 'X' : c;
      return name;
    });

}  // namespace
}  // namespace y6sim
