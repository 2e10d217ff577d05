// The tuning set (docs/controllers.md, "Tuning protocol"): the only flights the gains in
// scenarios/controllers/paper_gains.yaml were tuned on, never the paper scenarios.
//
// Five flights per controller, at 10 m altitude: hover for 20 s; a 5 m step on x, on y and on z
// (separately, at t = 1 s, 20 s runs); a slow figure-eight (lemniscate of Gerono, 10 m x 5 m,
// period 40 s, 60 s). Each in two conditions: ideal (no wind, ideal GPS, truth estimator, no gyro
// noise) and the conditions the controllers will meet (5 m/s mean wind from +y, Dryden turbulence
// for W20 = 5 m/s, RTK GPS, Kalman estimator). The bounds are the measured figures of
// docs/controllers.md plus a margin; every figure is printed. Truth is what is scored
// (p - p_ref on the true state), so in wind the RTK bias (estimate error about 0.10 m RMS) is
// part of every figure and no controller can remove it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "test_helpers.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

enum class Conditions { kIdeal, kWindRtk };

struct TuningCase {
  std::string controller;
  Conditions conditions;
};

std::string caseName(const TuningCase& c) {
  return c.controller + (c.conditions == Conditions::kIdeal ? "_ideal" : "_wind_rtk");
}

const Eigen::Vector3d kHome_W(0.0, 0.0, 10.0);  ///< every tuning flight starts here (m)
constexpr double kStep_m = 5.0;                 ///< step size on each axis (m)
constexpr double kStepAt_s = 1.0;               ///< time of the step (s)
constexpr double kStepRun_s = 20.0;             ///< length of a step flight (s)
constexpr double kHoverRun_s = 20.0;            ///< length of the hover flight (s)
constexpr double kEightRun_s = 60.0;            ///< length of the figure-eight flight (s)

/// Settling band around the step's goal. In wind the truth error never stays inside 10 cm: the
/// RTK bias and the turbulence leave 0.11-0.14 m RMS in steady hover, so the band is 0.30 m there.
double settleBand_m(Conditions c) { return c == Conditions::kIdeal ? 0.10 : 0.30; }

SimulationSetup tuningSetup(const TuningCase& c) {
  SimulationSetup s;
  s.vehicle = test::defaultVehicle();
  const ControllerSet set = test::paperControllers();
  s.inner_loop = set.inner_loop;
  s.controller = set.get(c.controller);
  s.integrator.rel_tol = 1e-6;
  s.integrator.abs_tol = 1e-8;
  s.rates.log_hz = 0.0;
  s.record_truth = true;  // the tests read the per-tick truth
  if (c.conditions == Conditions::kIdeal) {
    s.gps = gpsPreset("ideal");
    s.estimator.mode = EstimatorMode::kTruth;
    s.estimator.gyro_noise_std_rad_s = 0.0;
  } else {
    s.gps = gpsPreset("rtk");
    s.estimator = estimatorDefaults(s.gps);
    s.wind.speed_m_s = 5.0;
    s.wind.direction_from_deg = 90.0;  // from +y: the air moves along -y
    s.wind.turbulence = true;
    s.wind.w20_m_s = 5.0;
    s.wind.turbulence_altitude_m = kHome_W.z();
    s.seed = 7;
  }
  return s;
}

std::shared_ptr<const Trajectory> stepTrajectory(int axis) {
  return makeFunctionTrajectory(
      [axis](double t) {
        ReferenceSample ref;
        ref.p_W = kHome_W;
        if (t >= kStepAt_s) ref.p_W[axis] += kStep_m;
        return ref;
      },
      kStepRun_s);
}

constexpr double kEightA_m = 5.0;                        ///< A: half the length of the eight (m)
constexpr double kEightRate_rad_s = 2.0 * M_PI / 40.0;  ///< phase rate: period 40 s (rad/s)
constexpr double kEightRamp_s = 4.0;                    ///< phase-rate ramp at the start (s)

/// Lemniscate of Gerono about kHome_W: x = A sin(th), y = (A/2) sin(2 th), A = 5 m (10 m x 5 m).
/// The phase rate ramps linearly from 0 to 2 pi / 40 s over the first 4 s, so v_ref starts at 0
/// (the steps already test velocity-reference jumps); then |v_ref| <= 1.11 m/s, |a_ref| < 0.3 m/s^2.

std::shared_ptr<const Trajectory> figureEight() {
  return makeFunctionTrajectory(
      [](double t) {
        const bool ramp = t < kEightRamp_s;
        const double th =
            ramp ? 0.5 * kEightRate_rad_s * t * t / kEightRamp_s : kEightRate_rad_s * (t - 0.5 * kEightRamp_s);
        const double thd = ramp ? kEightRate_rad_s * t / kEightRamp_s : kEightRate_rad_s;
        const double thdd = ramp ? kEightRate_rad_s / kEightRamp_s : 0.0;
        const double s1 = std::sin(th), c1 = std::cos(th), s2 = std::sin(2.0 * th), c2 = std::cos(2.0 * th);
        ReferenceSample ref;
        ref.p_W = kHome_W + Eigen::Vector3d(kEightA_m * s1, 0.5 * kEightA_m * s2, 0.0);
        ref.v_W = kEightA_m * thd * Eigen::Vector3d(c1, c2, 0.0);
        ref.a_W = kEightA_m * Eigen::Vector3d(c1 * thdd - s1 * thd * thd, c2 * thdd - 2.0 * s2 * thd * thd, 0.0);
        return ref;
      },
      kEightRun_s);
}

double rmsError_m(const RunResult& r) {
  double sum = 0.0;
  for (std::size_t i = 0; i < r.t_s.size(); ++i) sum += (r.p_W[i] - r.p_ref_W[i]).squaredNorm();
  return std::sqrt(sum / std::max<std::size_t>(1, r.t_s.size()));
}

struct StepFigures {
  double settle_s = 0.0;     ///< last time after the step outside the settling band, from the step (s)
  double overshoot_m = 0.0;  ///< largest excursion beyond the goal along the step's axis (m)
};

struct TuningBounds {
  double hover_rms_m;                ///< RMS of |p - p_ref| over the 20 s hover (m)
  std::array<StepFigures, 3> step;   ///< per axis x, y, z
  double eight_rms_m;                ///< RMS of |p - p_ref| over the 60 s figure-eight (m)
};

// Stated bounds: the figures measured with the tuned gains (docs/controllers.md, "Final figures"),
// listed in the comments, plus a margin of about 25 % (at least 0.05 m on an overshoot and 0.02 m
// on an RMS). Ideal hover starts in trim and stays there to well under a millimetre.
std::optional<TuningBounds> statedBounds(const TuningCase& c) {
  const bool ideal = c.conditions == Conditions::kIdeal;
  if (c.controller == "pid_fcu") {
    // ideal: x 4.48 s / 0.484 m, y 4.47 s / 0.488 m, z 4.39 s / 0.000 m (climb at MPC_Z_VEL_MAX_UP), eight 0.774 m
    // wind:  hover 0.256 m, x 4.99 s / 0.479 m, y 2.66 s / 0.002 m, z 5.64 s / 0.001 m, eight 0.839 m
    if (ideal) return TuningBounds{0.01, {{{5.6, 0.60}, {5.6, 0.60}, {5.5, 0.05}}}, 0.97};
    return TuningBounds{0.32, {{{6.2, 0.60}, {3.3, 0.05}, {7.0, 0.05}}}, 1.05};
  }
  if (c.controller == "pid_pos") {
    // ideal: x 5.87 s / 0.666 m, y 5.86 s / 0.665 m, z 4.64 s / 0.369 m, eight 0.077 m
    // wind:  hover 0.197 m, x 5.38 s / 0.711 m, y 2.56 s / 0.099 m, z 3.39 s / 0.314 m, eight 0.208 m
    if (ideal) return TuningBounds{0.01, {{{7.3, 0.83}, {7.3, 0.83}, {5.8, 0.46}}}, 0.10};
    return TuningBounds{0.25, {{{6.7, 0.89}, {3.2, 0.15}, {4.3, 0.39}}}, 0.26};
  }
  if (c.controller == "ann_pd") {
    // ideal: x 2.98 s / 0.020 m, y 2.95 s / 0.019 m, z 1.74 s / 0.100 m, eight 0.028 m
    // wind:  hover 0.212 m, x 3.86 s / 0.099 m, y 4.95 s / 0.037 m, z 4.14 s / 0.049 m, eight 0.183 m
    if (ideal) return TuningBounds{0.01, {{{3.7, 0.07}, {3.7, 0.07}, {2.2, 0.15}}}, 0.05};
    return TuningBounds{0.27, {{{4.8, 0.15}, {6.2, 0.09}, {5.2, 0.10}}}, 0.23};
  }
  if (c.controller == "se3") {
    // ideal: x 5.80 s / 0.676 m, y 5.81 s / 0.676 m, z 4.62 s / 0.373 m, eight 0.031 m
    // wind:  hover 0.193 m, x 5.32 s / 0.716 m, y 2.51 s / 0.094 m, z 2.97 s / 0.312 m, eight 0.176 m
    if (ideal) return TuningBounds{0.01, {{{7.3, 0.85}, {7.3, 0.85}, {5.8, 0.47}}}, 0.06};
    return TuningBounds{0.25, {{{6.7, 0.90}, {3.2, 0.15}, {3.8, 0.39}}}, 0.22};
  }
  return std::nullopt;
}

/// The stated bounds of a case; a controller without any fails the test loudly.
TuningBounds bounds(const TuningCase& c) {
  const std::optional<TuningBounds> b = statedBounds(c);
  if (!b) {
    ADD_FAILURE() << c.controller << " has no stated tuning bounds: measure them on the tuning set and add them "
                                     "to statedBounds() in tests/test_tuning.cpp";
    return TuningBounds{0.0, {}, 0.0};  // every comparison below then fails too
  }
  return *b;
}

class TuningSet : public ::testing::TestWithParam<TuningCase> {};

TEST_P(TuningSet, HoverStaysWithinStatedRms) {
  // Given the tuned gains, when the vehicle holds kHome_W for 20 s (in wind: starting level and at
  // rest, so the wind's onset at t = 0 is part of the flight)
  SimulationSetup s = tuningSetup(GetParam());
  s.trajectory = makeHover(kHome_W, kHoverRun_s);
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  // Then the RMS error is within the stated bound
  const double rms = rmsError_m(r);
  std::printf("%s: hover RMS %.3f m (bound %.3f), max tilt %.1f deg\n", caseName(GetParam()).c_str(), rms,
              bounds(GetParam()).hover_rms_m, r.max_tilt_deg);
  EXPECT_LT(rms, bounds(GetParam()).hover_rms_m);
}

TEST_P(TuningSet, FiveMetreStepSettlesOnEachAxis) {
  const TuningBounds b = bounds(GetParam());
  const double band = settleBand_m(GetParam().conditions);
  for (int axis = 0; axis < 3; ++axis) {
    // Given hover at kHome_W, when the reference steps 5 m along one axis at t = 1 s
    SimulationSetup s = tuningSetup(GetParam());
    s.trajectory = stepTrajectory(axis);
    const RunResult r = runSimulation(s);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
    Eigen::Vector3d goal_W = kHome_W;
    goal_W[axis] += kStep_m;
    StepFigures f;
    for (std::size_t i = 0; i < r.t_s.size(); ++i) {
      if (r.t_s[i] < kStepAt_s) continue;
      f.overshoot_m = std::max(f.overshoot_m, r.p_W[i][axis] - goal_W[axis]);
      if ((r.p_W[i] - goal_W).norm() > band) f.settle_s = r.t_s[i] - kStepAt_s;
    }
    const char axis_name = "xyz"[axis];
    std::printf("%s: %c step settles (%.2f m) in %.2f s (bound %.1f), overshoot %.3f m (bound %.2f), "
                "max tilt %.1f deg\n",
                caseName(GetParam()).c_str(), axis_name, band, f.settle_s, b.step[axis].settle_s, f.overshoot_m,
                b.step[axis].overshoot_m, r.max_tilt_deg);
    // Then it settles and overshoots within the stated bounds, and the tilt limit holds
    EXPECT_LT(f.settle_s, b.step[axis].settle_s) << axis_name << " step settling time (s)";
    EXPECT_LT(f.overshoot_m, b.step[axis].overshoot_m) << axis_name << " step overshoot (m)";
    EXPECT_LE(r.max_tilt_deg, 50.0 + 1.0) << axis_name << " step: the tilt limit plus the inner loop's transient";
  }
}

TEST_P(TuningSet, SlowFigureEightTracksWithinStatedRms) {
  // Given the tuned gains, when the vehicle flies 60 s of the 10 m x 5 m figure-eight
  SimulationSetup s = tuningSetup(GetParam());
  s.trajectory = figureEight();
  s.rates.log_hz = 1.0;  // only to read the ANN's alpha at the end
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  // Then the RMS error is within the stated bound
  const double rms = rmsError_m(r);
  std::printf("%s: figure-eight RMS %.3f m (bound %.3f), max tilt %.1f deg\n", caseName(GetParam()).c_str(), rms,
              bounds(GetParam()).eight_rms_m, r.max_tilt_deg);
  EXPECT_LT(rms, bounds(GetParam()).eight_rms_m);
  // And ann_pd's learning rate, which only grows (nu = 0), stays well inside alpha_max: below a
  // tenth of it after 60 s (measured 0.72 m/s^3 on y in wind, alpha_max 10 m/s^3)
  if (GetParam().controller != "ann_pd") return;
  const double alpha_max =
      YAML::LoadFile(test::sourcePath("scenarios/controllers/paper_gains.yaml"))["ann_pd"]["ann"]["alpha_max"].as<double>();
  ASSERT_FALSE(r.series.rows.empty());
  for (const char* name : {"alpha_x", "alpha_y", "alpha_z"}) {
    const int col = r.series.column(name);
    ASSERT_GE(col, 0) << name;
    const double alpha = r.series.rows.back()[col];
    std::printf("%s: %s at %.0f s = %.3f m/s^3 (alpha_max %.1f)\n", caseName(GetParam()).c_str(), name,
                r.series.rows.back()[0], alpha, alpha_max);
    EXPECT_LT(alpha, 0.1 * alpha_max) << name;
  }
}

/// Every registered controller that flies a reference, in both conditions.
std::vector<TuningCase> tuningCases() {
  std::vector<TuningCase> cases;
  for (const auto& name : referenceControllerNames()) {
    for (const Conditions c : {Conditions::kIdeal, Conditions::kWindRtk}) cases.push_back({name, c});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Tuning, TuningSet, ::testing::ValuesIn(tuningCases()),
                         [](const auto& info) { return caseName(info.param); });

}  // namespace
}  // namespace y6sim
