// The open_loop controller: rotor commands played from a CSV through the truth model.
#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"
#include "y6sim/control/open_loop.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

SimulationSetup openLoopSetup(std::shared_ptr<const RotorCommandSchedule> schedule, double duration) {
  SimulationSetup s;
  s.vehicle = test::defaultVehicle();
  s.controller = openLoopDefinition(std::move(schedule));
  s.estimator.mode = EstimatorMode::kTruth;
  s.rates.log_hz = 0.0;
  s.trajectory = makeHover(Eigen::Vector3d(0, 0, 20), duration);
  s.record_truth = true;  // the tests read the per-tick truth
  return s;
}

TEST(OpenLoop, TrimScheduleHoldsHover) {
  const VehicleParams p = test::defaultVehicle();
  auto schedule = std::make_shared<RotorCommandSchedule>(std::vector<double>{0.0},
                                                         std::vector<RotorArray>{trimRotorSpeeds(p)});
  const RunResult r = runSimulation(openLoopSetup(schedule, 5.0));
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_LT((r.p_W.back() - Eigen::Vector3d(0, 0, 20)).norm(), 1e-6);
}

TEST(OpenLoop, CsvYawDifferentialStepSpinsOnlyInYaw) {
  // Given trim for 1 s, then tops faster and bottoms slower (a pure yaw torque, thrust ~ kept)
  auto schedule = std::make_shared<RotorCommandSchedule>(
      RotorCommandSchedule::fromCsv(test::sourcePath("tests/data/open_loop/yaw_step.csv")));
  SimulationSetup s = openLoopSetup(schedule, 3.0);
  s.rates.log_hz = 50.0;
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  const auto& last = r.series.rows.back();
  const int wz = r.series.column("omega_z"), wx = r.series.column("omega_x"), yaw = r.series.column("yaw_deg");
  ASSERT_GE(wz, 0);
  // Then the vehicle yaws counter-clockwise (tops spin clockwise: their reaction is +z) and
  // does not roll or drift sideways
  EXPECT_GT(last[wz], 0.5);
  EXPECT_GT(last[yaw], 10.0);
  EXPECT_LT(std::abs(last[wx]), 1e-6);
  EXPECT_LT(r.p_W.back().head<2>().norm(), 1e-6);
  EXPECT_DOUBLE_EQ(schedule->at(0.5)[0], 648.5579);
  EXPECT_DOUBLE_EQ(schedule->at(1.0)[0], 660.0);
}

TEST(OpenLoop, MalformedCsvIsRejectedWithLine) {
  const std::string short_row = test::sourcePath("tests/data/open_loop/short_row.csv");
  try {
    RotorCommandSchedule::fromCsv(short_row);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), short_row + ":2: expected 7 columns (t, Omega_1..6, as the header), got 6");
  }
  const std::string repeated = test::sourcePath("tests/data/open_loop/time_not_increasing.csv");
  try {
    RotorCommandSchedule::fromCsv(repeated);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), repeated + ":3: time must increase, got 0.000000");
  }
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

TEST(OpenLoop, ScenarioWithRotorsOffEndsCrashedNotInAProgramError) {
  // Given a scenario whose open_loop CSV turns the rotors off at 5 m (Omega_min 100 rad/s stays)
  const Scenario sc = loadScenario(test::sourcePath("tests/data/open_loop/falls.yaml"));
  ASSERT_TRUE(sc.controller_set.find("open_loop"));
  const RunResult r = runSimulation(setupFor(sc, "open_loop", 1));
  // Then the run is a result with status crashed, at about the free-fall time sqrt(2 h / g)
  EXPECT_EQ(r.status, RunStatus::kCrashed);
  EXPECT_NE(r.message.find("altitude below 0"), std::string::npos) << r.message;
  EXPECT_GT(r.end_time_s, std::sqrt(2.0 * 5.0 / 9.81));
  EXPECT_LT(r.end_time_s, 2.0);
}

TEST(OpenLoop, RollingOverEndsDiverged) {
  // Given hover, then arm A slowed and arm C sped up: a steady roll torque that flips the vehicle
  const Scenario base = loadScenario(test::sourcePath("tests/data/open_loop/falls.yaml"));
  SimulationSetup s = setupFor(base, "open_loop", 1);
  s.trajectory = makeHover(Eigen::Vector3d(0, 0, 100), 10.0);
  s.controller = openLoopDefinition(std::make_shared<RotorCommandSchedule>(
      RotorCommandSchedule::fromCsv(test::sourcePath("tests/data/open_loop/roll_flip.csv"))));
  const RunResult r = runSimulation(s);
  EXPECT_EQ(r.status, RunStatus::kDiverged);
  EXPECT_NE(r.message.find("beyond 90 deg"), std::string::npos) << r.message;
  EXPECT_LT(r.end_time_s, 3.0);
}

}  // namespace
}  // namespace y6sim
