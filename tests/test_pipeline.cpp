// The setpoint pipeline and the controller-side model (control/controller_model.hpp), the speed
// profiles of the trajectory and the ANN time base: each option does what it says.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/control/ann.hpp"
#include "y6sim/control/controller_model.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/scenario/trajectory.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/metrics.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

/// Records what it reads and commands a constant a_des (0 by default: a level hover).
struct Recorded {
  std::vector<Eigen::Vector3d> v_ref, a_ref, v;
  Eigen::Vector3d a_cmd = Eigen::Vector3d::Zero();  ///< the constant a_des it commands (m/s^2)
  std::vector<double> thrust_N;
};

class Recorder final : public Controller {
 public:
  explicit Recorder(std::shared_ptr<Recorded> r) : r_(std::move(r)) {}
  ControllerOutput update(const ControllerInput& in, double) override {
    r_->v_ref.push_back(in.v_ref_W);
    r_->a_ref.push_back(in.a_ref_W);
    r_->v.push_back(in.v_W);
    ControllerOutput out;
    out.a_des_W = r_->a_cmd;
    return out;
  }
  AttitudeMappingLimits mappingLimits() const override { return {0.8}; }
  void mapped(const AttitudeThrustSetpoint& sp) override { r_->thrust_N.push_back(sp.thrust_N); }

 private:
  std::shared_ptr<Recorded> r_;
};

/// A line at 3 m/s after 1 s of hover, flown by the recorder with `setpoint` and `model`.
RunResult flyRecorder(const SetpointOptions& setpoint, std::optional<ControllerModel> model,
                      const std::shared_ptr<Recorded>& rec) {
  SimulationSetup s;
  s.vehicle = test::defaultVehicle();
  s.gps = gpsPreset("ideal");
  s.estimator.mode = EstimatorMode::kTruth;
  s.rates.log_hz = 0.0;
  s.record_truth = true;
  std::vector<TrajectoryElement> el(2);
  el[0].spec = HoverSpec{Eigen::Vector3d(0, 0, 10), 1.0};
  el[1].spec = LineSpec{std::nullopt, Eigen::Vector3d(10, 0, 10), 3.0};
  s.trajectory = makeSequence(el);
  s.duration_s = 3.0;
  s.controller = {"recorder", ControlLevel::kAcceleration, ControlRate::kPosition,
                  [rec](const ControllerContext&) { return std::make_unique<Recorder>(rec); }, {}, setpoint,
                  std::move(model), {}};
  return runSimulation(s);
}

TEST(Feedforward, NoneGivesTheControllerZeroReferenceVelocityAndAcceleration) {
  // Given the same line flown with feed-forward reference and none
  auto with_ref = std::make_shared<Recorded>();
  auto without = std::make_shared<Recorded>();
  flyRecorder({Feedforward::kReference, 5.0}, std::nullopt, with_ref);
  flyRecorder({Feedforward::kNone, 5.0}, std::nullopt, without);
  // Then the reference reaches the controller with reference (3 m/s cruise, 4 m/s^2 ramp) ...
  double v_max = 0.0, a_max = 0.0;
  for (const auto& v : with_ref->v_ref) v_max = std::max(v_max, v.norm());
  for (const auto& a : with_ref->a_ref) a_max = std::max(a_max, a.norm());
  EXPECT_NEAR(v_max, 3.0, 1e-9);
  EXPECT_NEAR(a_max, kDefaultAccelLimit_m_s2, 1e-9);
  // ... and with none every update sees exactly zero.
  ASSERT_EQ(without->v_ref.size(), with_ref->v_ref.size());
  for (std::size_t i = 0; i < without->v_ref.size(); ++i) {
    EXPECT_EQ(without->v_ref[i], Eigen::Vector3d::Zero()) << "update " << i;
    EXPECT_EQ(without->a_ref[i], Eigen::Vector3d::Zero()) << "update " << i;
  }
}

TEST(AuthorsOdometry, DoubledVelocityGivesTheControllerTwiceTheEstimatedVelocity) {
  // Given the same flight (the recorder's commands do not depend on what it reads) with the
  // velocity as measured and doubled
  auto measured = std::make_shared<Recorded>();
  auto doubled = std::make_shared<Recorded>();
  measured->a_cmd = doubled->a_cmd = Eigen::Vector3d(0.5, -0.2, 0.1);
  SetpointOptions as_measured{Feedforward::kReference, 5.0};
  SetpointOptions authors = as_measured;
  authors.doubled_velocity = true;
  flyRecorder(as_measured, std::nullopt, measured);
  flyRecorder(authors, std::nullopt, doubled);
  // Then every update sees exactly twice the velocity, and the reference is untouched
  ASSERT_EQ(doubled->v.size(), measured->v.size());
  double v_max = 0.0;
  for (std::size_t i = 0; i < measured->v.size(); ++i) {
    EXPECT_EQ(doubled->v[i], 2.0 * measured->v[i]) << "update " << i;
    EXPECT_EQ(doubled->v_ref[i], measured->v_ref[i]) << "update " << i;
    v_max = std::max(v_max, measured->v[i].norm());
  }
  EXPECT_GT(v_max, 0.5);  // the vehicle moved
}

TEST(AuthorsOdometry, IsReadFromTheControllerBlockAndBadValuesAreLocated) {
  const std::string path = test::sourcePath("scenarios/zigzag_line.yaml");
  const Scenario sc = loadScenario(path, {{"pid_pos.authors_odometry", "doubled_velocity"}});
  for (const auto& d : sc.controller_set.definitions)
    EXPECT_EQ(d.setpoint.doubled_velocity, d.name == "pid_pos") << d.name;
  try {
    loadScenario(path, {{"ann_pd.authors_odometry", "tripled"}});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("authors_odometry"));
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("tripled"));
  }
}

TEST(Feedforward, DifferentiatedFollowsTheSetpointVelocityAfterItsFilterLag) {
  auto rec = std::make_shared<Recorded>();
  flyRecorder({Feedforward::kDifferentiated, 5.0}, std::nullopt, rec);
  // 30 Hz updates over 3 s; the cruise at 3 m/s starts at 1.75 s, and 1 s later the 5 Hz filter
  // (time constant 32 ms) has long settled: within 1 % of 3 m/s.
  ASSERT_GE(rec->v_ref.size(), 85u);
  EXPECT_NEAR(rec->v_ref[84].x(), 3.0, 0.03);
  EXPECT_NEAR(rec->v_ref[0].norm(), 0.0, 1e-12);
}

TEST(ControllerModel, MassScaleScalesTheHoverThrustSetpointAndLeavesTheTruth) {
  const VehicleParams truth = test::defaultVehicle();
  ControllerModel heavy = nominalControllerModel(truth);
  heavy.mass_kg = 1.2 * truth.mass_kg;
  auto nominal_rec = std::make_shared<Recorded>();
  auto heavy_rec = std::make_shared<Recorded>();
  const RunResult a = flyRecorder({Feedforward::kReference, 5.0}, std::nullopt, nominal_rec);
  const RunResult b = flyRecorder({Feedforward::kReference, 5.0}, heavy, heavy_rec);
  // The first update is at t = 0 in trim hover with a_des = 0: the setpoint is m g exactly.
  EXPECT_DOUBLE_EQ(nominal_rec->thrust_N.front(), truth.mass_kg * truth.gravity_m_s2);
  EXPECT_NEAR(heavy_rec->thrust_N.front() / nominal_rec->thrust_N.front(), 1.2, 1e-12);
  // The truth is the same vehicle: the same start, and it climbs with the 20 % surplus.
  EXPECT_EQ(a.p_W.front(), b.p_W.front());
  EXPECT_GT(b.p_W.back().z(), a.p_W.back().z() + 1.0);
}

TEST(ControllerModel, NominalModelIsTheVehicleAsWritten) {
  const VehicleParams v = test::defaultVehicle();
  const VehicleParams m = modelVehicle(v, nominalControllerModel(v));
  EXPECT_EQ(m.mass_kg, v.mass_kg);
  ASSERT_EQ(m.rotorCount(), v.rotorCount());
  for (int i = 0; i < v.rotorCount(); ++i) {
    EXPECT_EQ(m.rotors[i].k_f, v.rotors[i].k_f) << "rotor " << i + 1;
    EXPECT_EQ(m.rotors[i].efficiency, v.rotors[i].efficiency) << "rotor " << i + 1;
  }
}

TEST(ControllerModel, AuthorsMappingHoversAtTheHoverThrottleAndTiltsByUOverPi) {
  const VehicleParams v = test::defaultVehicle();
  ControllerModel m = nominalControllerModel(v);
  m.mapping = AttitudeMapping::kAuthors;
  ControllerContext ctx;
  ctx.mass_kg = v.mass_kg;
  ctx.gravity_m_s2 = v.gravity_m_s2;
  ctx.thrust_min_N = 0.0;
  ctx.thrust_max_N = 1e6;
  const double mg = v.mass_kg * v.gravity_m_s2;
  // Level: 1/4 throttle of the 4 m g full throttle is m g.
  const AttitudeThrustSetpoint hover = authorsAccelerationToAttitude(Eigen::Vector3d::Zero(), 0.0, ctx, m);
  EXPECT_NEAR(hover.thrust_N, mg, 1e-12);
  // u_x = 1 m/s^2 at yaw 0: pitch 1/pi rad, throttle (1/4)(1/cos(1/pi) + 1 - 1).
  const AttitudeThrustSetpoint ax = authorsAccelerationToAttitude(Eigen::Vector3d(1, 0, 0), 0.0, ctx, m);
  const Eigen::Vector3d z_B = ax.q_sp_WB * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::atan2(z_B.x(), z_B.z()), 1.0 / M_PI, 1e-12);
  EXPECT_NEAR(ax.thrust_N, mg / std::cos(1.0 / M_PI), 1e-9);
  // u_z = 0.7 m/s^2: throttle 0.25 + 0.1.
  const AttitudeThrustSetpoint az = authorsAccelerationToAttitude(Eigen::Vector3d(0, 0, 0.7), 0.0, ctx, m);
  EXPECT_NEAR(az.thrust_N, 0.35 * 4.0 * mg, 1e-9);
}

TEST(SpeedProfile, StepMakesTheReferenceSpeedJumpAtElementBoundaries) {
  std::vector<TrajectoryElement> el(2);
  el[0].spec = LineSpec{Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(10, 0, 10), 2.0};
  el[1].spec = LineSpec{std::nullopt, Eigen::Vector3d(40, 0, 10), 6.0};
  const auto traj = makeSequence(el, kDefaultAccelLimit_m_s2, {SpeedProfileKind::kStep, 20.0});
  // 10 m at 2 m/s then 30 m at 6 m/s: 10 s in all, the speed 2 from the first instant and 6
  // right after the boundary at 5 s.
  EXPECT_NEAR(traj->duration_s(), 10.0, 1e-12);
  EXPECT_NEAR(traj->sample(1e-9).v_W.x(), 2.0, 1e-12);
  EXPECT_NEAR(traj->sample(5.0 - 1e-9).v_W.x(), 2.0, 1e-12);
  EXPECT_NEAR(traj->sample(5.0 + 1e-9).v_W.x(), 6.0, 1e-12);
  EXPECT_NEAR(traj->sample(10.0 - 1e-9).v_W.x(), 6.0, 1e-12);
  // The trapezoid of the same elements ramps instead.
  const auto trap = makeSequence(el);
  EXPECT_LT(trap->sample(5.0).v_W.x(), 2.0 + 1e-9);
}

TEST(SpeedProfile, JerkLimitedRampsKeepAccelerationAndJerkWithinTheirLimits) {
  std::vector<TrajectoryElement> el(1);
  el[0].spec = LineSpec{Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(60, 0, 10), 8.0};
  const double a_max = 4.0, j_max = 10.0;
  const auto traj = makeSequence(el, a_max, {SpeedProfileKind::kJerkLimited, j_max});
  // Ramp 0 -> 8 m/s: 8 / 4 + 4 / 10 = 2.4 s each way, covering 4 * 2.4 = 9.6 m; cruise 40.8 m.
  EXPECT_NEAR(traj->duration_s(), 2.4 + 40.8 / 8.0 + 2.4, 1e-9);
  const double h = 1e-3;
  double prev_a = 0.0, worst_jerk = 0.0, worst_a = 0.0;
  for (double t = 0.0; t <= traj->duration_s(); t += h) {
    const ReferenceSample r = traj->sample(t);
    worst_a = std::max(worst_a, std::abs(r.a_W.x()));
    if (t > 0.0) worst_jerk = std::max(worst_jerk, std::abs(r.a_W.x() - prev_a) / h);
    prev_a = r.a_W.x();
    // Velocity and position are consistent: v is the derivative of p (central difference).
    if (t > h && t < traj->duration_s() - h) {
      EXPECT_NEAR((traj->sample(t + h).p_W.x() - traj->sample(t - h).p_W.x()) / (2 * h), r.v_W.x(), 1e-4) << t;
    }
  }
  EXPECT_LE(worst_a, a_max + 1e-9);
  EXPECT_LE(worst_jerk, j_max * (1.0 + 1e-6));
  EXPECT_NEAR(traj->sample(traj->duration_s()).p_W.x(), 60.0, 1e-9);
}

TEST(AnnTimeBase, PerUpdateMatchesItsClosedFormForOneStep) {
  AnnParams p;
  p.hidden_neurons = 3;
  p.initial_weights.mode = AnnInitialWeights::Mode::Constant;
  p.initial_weights.value = 0.0;
  p.alpha0 = 0.1;
  p.gamma = 1.0;
  p.alpha_rate_factor = 2.0;
  p.time_base = AnnTimeBase::kPerUpdate;
  p.dt_s = 1e-3;
  AnnAxis ann(p);
  // One update of a real 33 ms with u_PD = 2.5 > 0: the law integrates over dt_s = 1 ms, so
  // every weight moves by -alpha0 dt_s / (hbar . hbar) hbar_i = -alpha0 dt_s (hbar_i = 1/3,
  // hbar . hbar = 1/3) and alpha by dt_s * 2 gamma |u_PD|.
  const double u = ann.update(2.5, 0.2, 0.1, 0.033);
  EXPECT_EQ(u, 0.0);  // the output uses the weights of the start of the step
  for (double w : ann.weights()) EXPECT_NEAR(w, -0.1 * 1e-3, 1e-15);
  EXPECT_NEAR(ann.alpha(), 0.1 + 1e-3 * 2.0 * 1.0 * 2.5, 1e-15);
  // continuous: the same step integrates over the real 33 ms.
  p.time_base = AnnTimeBase::kContinuous;
  AnnAxis cont(p);
  cont.update(2.5, 0.2, 0.1, 0.033);
  for (double w : cont.weights()) EXPECT_NEAR(w, -0.1 * 0.033, 1e-15);
  EXPECT_NEAR(cont.alpha(), 0.1 + 0.033 * 2.0 * 2.5, 1e-15);
}

TEST(AnnTimeBase, FrozenUpdateLeavesWeightsAndAlpha) {
  AnnParams p;
  p.initial_weights.mode = AnnInitialWeights::Mode::Constant;
  AnnAxis ann(p);
  ann.update(1.0, 0.1, 0.1, 0.03, false);
  for (double w : ann.weights()) EXPECT_EQ(w, 0.0);
  EXPECT_EQ(ann.alpha(), p.alpha0);
}

TEST(ScenarioKeys, PipelineKeysLoadAndBadOnesAreLocated) {
  const std::string path = test::sourcePath("scenarios/authors/authors_zigzag_line.yaml");
  const Scenario sc = loadScenario(path);
  const ControllerDefinition& pos = sc.controller_set.get("pid_pos");
  EXPECT_EQ(pos.setpoint.feedforward, Feedforward::kNone);
  ASSERT_TRUE(pos.model.has_value());
  EXPECT_EQ(pos.model->mapping, AttitudeMapping::kAuthors);
  EXPECT_EQ(pos.model->mass_kg, sc.setup.vehicle.mass_kg);  // default: the nominal vehicle
  EXPECT_EQ(sc.controller_set.get("pid_fcu").setpoint.feedforward, Feedforward::kNone);
  EXPECT_EQ(sc.controller_set.get("pid_fcu").model->mapping, AttitudeMapping::kShared);
  EXPECT_EQ(sc.controller_set.get("se3").setpoint.feedforward, Feedforward::kReference);
  // A top-level controller_model applies to every controller, an override to one.
  const Scenario sc2 = loadScenario(path, {{"controller_model.mass_kg", "2.5"}, {"se3.controller_model.mass_kg", "3"}});
  EXPECT_EQ(sc2.controller_set.get("pid_fcu").model->mass_kg, 2.5);
  EXPECT_EQ(sc2.controller_set.get("pid_pos").model->mass_kg, 2.5);
  EXPECT_EQ(sc2.controller_set.get("se3").model->mass_kg, 3.0);
  EXPECT_EQ(sc2.setup.vehicle.mass_kg, sc.setup.vehicle.mass_kg);  // the truth is unchanged
  for (const auto& [key, value, what] : std::vector<std::array<std::string, 3>>{
           {"pid_pos.feedforward", "sometimes", "must be one of"},
           {"pid_pos.feedforward_cutoff_hz", "3", "only used with feedforward: differentiated"},
           {"controller_model.mass_kg", "-1", "must be positive"},
           {"pid_fcu.velocity_feedforward", "true", "velocity_feedforward"},
           {"trajectory.speed_profile", "smooth", "must be one of"},
           {"ann_pd.ann.dt_s", "0.01", "only used with time_base: per_update"}}) {
    if (key == "ann_pd.ann.dt_s") {
      // authors_ files are per_update: check on the original scenario.
      EXPECT_THROW(loadScenario(test::sourcePath("scenarios/zigzag_line.yaml"), {{key, value}}), ConfigError);
      continue;
    }
    try {
      loadScenario(path, {{key, value}});
      ADD_FAILURE() << key << "=" << value << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(what)) << key;
    }
  }
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

/// A scenario in a temporary folder over the source tree's circle_5m, with `body` appended.
std::string writeScenario(const std::string& name, const std::string& body) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("y6sim_pipeline_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / (name + ".yaml");
  std::ofstream(p) << "include: [" << test::sourcePath("scenarios/circle_5m.yaml") << "]\nname: " << name << "\n" << body;
  return p.string();
}

TEST(ControllerModelUncertainty, TheSameSeedGivesEveryControllerTheSameDraw) {
  const Scenario sc = loadScenario(writeScenario("uncertain", "duration_s: 3\ncontroller_model:\n  mass_kg: {scale_normal: 0.1, truncate: [1.5, 3]}\n"
                                                              "  k_f_scale: {uniform: [0.9, 1.1]}\n"));
  ASSERT_TRUE(sc.random());
  // Nominal read: the vehicle's own mass and scale 1.
  EXPECT_DOUBLE_EQ(sc.controller_set.get("pid_pos").model->mass_kg, sc.setup.vehicle.mass_kg);
  const Scenario a = scenarioForSeed(sc, 7), b = scenarioForSeed(sc, 7), c = scenarioForSeed(sc, 8);
  const double m7 = a.controller_set.get("pid_fcu").model->mass_kg;
  const double k7 = a.controller_set.get("pid_fcu").model->k_f_scale;
  EXPECT_NE(m7, sc.setup.vehicle.mass_kg);
  EXPECT_NE(m7, c.controller_set.get("pid_fcu").model->mass_kg);
  for (const std::string& name : referenceControllerNames()) {
    EXPECT_EQ(a.controller_set.get(name).model->mass_kg, m7) << name;
    EXPECT_EQ(b.controller_set.get(name).model->mass_kg, m7) << name;
    EXPECT_EQ(a.controller_set.get(name).model->k_f_scale, k7) << name;
  }
  EXPECT_EQ(a.setup.vehicle.mass_kg, sc.setup.vehicle.mass_kg);  // the truth is not drawn
  // The draws reach the records of every controller: run JSON and compare.csv columns.
  const RunRecord p = runAndMeasure(sc, "pid_pos", 7);
  const RunRecord q = runAndMeasure(sc, "ann_pd", 7);
  ASSERT_EQ(p.parameters.size(), 2u);
  EXPECT_EQ(p.parameters[0].key_path, "controller_model.mass_kg");
  EXPECT_EQ(p.parameters[0].value, m7);
  EXPECT_EQ(q.parameters[0].value, m7);
  EXPECT_THAT(metricsJson(p), ::testing::HasSubstr("\"controller_model.mass_kg\": " + formatNumber(m7, 17)));
  EXPECT_THAT(tidyCsv({p, q}), ::testing::HasSubstr("scenario,controller,seed,controller_model.k_f_scale,controller_model.mass_kg,"));
}

TEST(ControllerModelUncertainty, ADrawnTruthLeavesTheControllerOnTheNominalVehicle) {
  const Scenario sc = loadScenario(writeScenario("truth_drawn", "vehicle:\n  mass_kg: {normal: [2.2, 0.2], truncate: [1.5, 3]}\n"));
  const Scenario a = scenarioForSeed(sc, 3);
  EXPECT_NE(a.setup.vehicle.mass_kg, 2.2);
  for (const std::string& name : referenceControllerNames()) EXPECT_DOUBLE_EQ(a.controller_set.get(name).model->mass_kg, 2.2) << name;
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

TEST(CornerBlending, ZigzagCornersBecomeTangentArcsFlownAtConstantSpeed) {
  ZigzagSpec z;
  z.start_W = Eigen::Vector3d(0, -5, 10);
  z.length_m = 30.0;
  z.amplitude_m = 5.0;
  z.legs = 6;
  z.speed_m_s = 5.0;
  std::vector<TrajectoryElement> sharp(1), round(1);
  sharp[0].spec = z;
  z.blend_radius_m = 1.0;
  round[0].spec = z;
  const auto a = makeSequence(sharp, kDefaultAccelLimit_m_s2, {SpeedProfileKind::kStep, 20.0});
  const auto b = makeSequence(round, kDefaultAccelLimit_m_s2, {SpeedProfileKind::kStep, 20.0});
  // Legs (5, 10) m turn by theta = 2 atan(2) at each of the 5 corners: each blend replaces
  // 2 r tan(theta / 2) = 4 m of straight path by r theta of arc.
  const double theta = 2.0 * std::atan(2.0);
  EXPECT_NEAR(a->pathLength_m() - b->pathLength_m(), 5 * (4.0 - theta), 1e-9);
  EXPECT_EQ(a->corners().size(), 7u);  // 5 corners and the speed steps at both ends
  EXPECT_EQ(b->corners().size(), 2u);  // only the speed steps at both ends
  // Constant speed along the whole blended path, and the velocity never jumps.
  Eigen::Vector3d v_prev = b->sample(1e-6).v_W;
  for (double t = 1e-6; t < b->duration_s() - 1e-3; t += 1e-3) {
    const ReferenceSample r = b->sample(t);
    EXPECT_NEAR(r.v_W.norm(), 5.0, 1e-9) << t;
    EXPECT_LT((r.v_W - v_prev).norm(), 5.0 * 1e-3 * 25.0 + 1e-9) << t;  // |dv| <= v^2 / r dt (25 m/s^2)
    v_prev = r.v_W;
  }
  // A corner point is passed at r / cos(theta / 2) - r from the arc.
  const PolylineDistance to_arc(b->pathPolyline(0.01));
  EXPECT_NEAR(to_arc(Eigen::Vector3d(5, 5, 10)), 1.0 / std::cos(0.5 * theta) - 1.0, 1e-3);
}

}  // namespace
}  // namespace y6sim
