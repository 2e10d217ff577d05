// Reference trajectories: the paper's zig-zag + line, circles, mixed sequences, and the YAML
// loader's error messages.
//
// The kinematic checks sample each trajectory every 1 ms and hold it to rules that follow from
// its definition: position continuous; velocity continuous except at the named corners, where
// it really jumps; speed changing no faster than the acceleration limit; and p, v, a consistent
// through the trapezoid rule (see `expectConsistentKinematics` for the tolerances).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/scenario/trajectory.hpp"

namespace y6sim {
namespace {

constexpr double kDt_s = 1e-3;  // sampling step of the kinematic checks

std::unique_ptr<Trajectory> loadFromText(const std::string& text) {
  return test::loadBlockText(text, "traj.yaml", "trajectory", [](ConfigMap& m) { return loadTrajectory(m); });
}

std::string zigzagLineYaml(double accel_limit_m_s2) {
  return "trajectory:\n"
         "  kind: sequence\n"
         "  accel_limit_m_s2: " + std::to_string(accel_limit_m_s2) + "\n"
         "  elements:\n"
         "    - {kind: hover, name: hover_start, point_m: [0, -5, 10], duration_s: 5}\n"
         "    - {kind: zigzag, name: zigzag, length_m: 55, amplitude_m: 5, legs: 6, speed_m_s: 5}\n"
         "    - {kind: line, name: line, to_m: [125, -5, 10], speed_m_s: 15}\n"
         "    - {kind: hover, name: hover_end, duration_s: 10}\n";
}

/// Samples `tr` every kDt_s over [-0.1 s, end + 0.1 s] and checks the rules in the file comment.
/// `max_speed` and `max_accel` (including centripetal) bound |v| and |a| of the reference.
void expectConsistentKinematics(const Trajectory& tr, double accel_limit, double max_speed, double max_accel) {
  const std::vector<TrajectoryCorner> corners = tr.corners();
  std::vector<bool> seen(corners.size(), false);
  const long steps = static_cast<long>(std::ceil((tr.duration_s() + 0.2) / kDt_s));
  int failures = 0;
  for (long k = 0; k < steps && failures < 5; ++k) {
    const double t0 = -0.1 + k * kDt_s;
    const double t1 = t0 + kDt_s;
    const ReferenceSample a = tr.sample(t0);
    const ReferenceSample b = tr.sample(t1);
    const double dp = (b.p_W - a.p_W).norm();
    const double dv = (b.v_W - a.v_W).norm();
    const double da = (b.a_W - a.a_W).norm();
    // Position: never faster than the fastest leg.
    if (dp > max_speed * kDt_s + 1e-9) {
      ADD_FAILURE() << "position jumps by " << dp << " m between t = " << t0 << " and " << t1 << " s";
      ++failures;
    }
    // Speed (not velocity): at corners the direction jumps but the speed is kept.
    const double dspeed = std::abs(b.v_W.norm() - a.v_W.norm());
    if (dspeed > accel_limit * kDt_s + 1e-9) {
      ADD_FAILURE() << "speed changes by " << dspeed / kDt_s << " m/s^2 > limit " << accel_limit << " at t = " << t0;
      ++failures;
    }
    int corner = -1;
    for (std::size_t c = 0; c < corners.size(); ++c) {
      if (corners[c].t_s > t0 && corners[c].t_s <= t1) corner = static_cast<int>(c);
    }
    if (corner >= 0) {
      seen[corner] = true;
      if (dv < 0.1) {
        ADD_FAILURE() << "corner " << corners[corner].name << " at t = " << corners[corner].t_s
                      << " s has no velocity jump (" << dv << " m/s)";
        ++failures;
      }
      continue;
    }
    if (dv > max_accel * kDt_s + 1e-9) {
      ADD_FAILURE() << "velocity jumps by " << dv << " m/s at t = " << t0 << " s, not at a named corner";
      ++failures;
    }
    // v from a by the trapezoid rule: exact for a piecewise-constant a except in a step where a
    // jumps, where the error is at most |delta a| dt / 2; the arcs' smooth a adds O(dt^3).
    const Eigen::Vector3d v_err = b.v_W - a.v_W - 0.5 * kDt_s * (a.a_W + b.a_W);
    if (v_err.norm() > 0.5 * da * kDt_s + 1e-9) {
      ADD_FAILURE() << "v is not the integral of a at t = " << t0 << ": error " << v_err.norm() << " m/s";
      ++failures;
    }
    // p from v likewise: a jump of a inside the step gives at most |delta a| dt^2 / 8.
    const Eigen::Vector3d p_err = b.p_W - a.p_W - 0.5 * kDt_s * (a.v_W + b.v_W);
    if (p_err.norm() > da * kDt_s * kDt_s / 8.0 + 1e-9) {
      ADD_FAILURE() << "p is not the integral of v at t = " << t0 << ": error " << p_err.norm() << " m";
      ++failures;
    }
  }
  for (std::size_t c = 0; c < corners.size(); ++c) {
    EXPECT_TRUE(seen[c]) << "corner " << corners[c].name << " at t = " << corners[c].t_s << " never sampled";
  }
}

double maxSpeedIn(const Trajectory& tr, double t0, double t1) {
  double m = 0.0;
  for (double t = t0; t < t1; t += kDt_s) m = std::max(m, tr.sample(t).v_W.norm());
  return m;
}

// ---- zigzag_line (docs/trajectories.md, "The paper scenarios") ------------------------------

const double kZigzagLeg_m = std::hypot(55.0 / 6.0, 10.0);  // one edge-to-edge leg
const double kZigzagPath_m = 6.0 * kZigzagLeg_m;          // 81.394 m
// Zig-zag from rest (0 -> 5 m/s at 4 m/s^2 costs v/(2a) = 0.625 s over cruising), ending at the
// corner into the line at 5 m/s.
const double kZigzagTime_s = kZigzagPath_m / 5.0 + 5.0 / 8.0;
// Line: 5 -> 15 in 2.5 s over 25 m, 15 -> 0 in 3.75 s over 28.125 m, cruise 16.875 m in 1.125 s.
const double kLineTime_s = 2.5 + 1.125 + 3.75;

TEST(TrajectoryZigzagLine, PathLengthIsWithinThreePercentOfThePapers155m) {
  const auto tr = loadFromText(zigzagLineYaml(4.0));
  EXPECT_NEAR(tr->pathLength_m(), kZigzagPath_m + 70.0, 1e-9);
  EXPECT_NEAR(tr->pathLength_m(), 151.394, 1e-3);
  EXPECT_LT(std::abs(tr->pathLength_m() - 155.0) / 155.0, 0.03) << tr->pathLength_m();
  std::printf("zigzag_line: path %.3f m (zig-zag %.3f m), motion %.3f s, duration %.3f s\n", tr->pathLength_m(),
              kZigzagPath_m, kZigzagTime_s + kLineTime_s, tr->duration_s());
}

TEST(TrajectoryZigzagLine, SegmentsAreTheNamedElementsInTimeOrder) {
  const auto tr = loadFromText(zigzagLineYaml(4.0));
  const std::vector<TrajectorySegment> s = tr->segments();
  ASSERT_EQ(s.size(), 4u);
  const double ends[] = {5.0, 5.0 + kZigzagTime_s, 5.0 + kZigzagTime_s + kLineTime_s,
                         15.0 + kZigzagTime_s + kLineTime_s};
  const char* names[] = {"hover_start", "zigzag", "line", "hover_end"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s[i].name, names[i]);
    EXPECT_NEAR(s[i].t_start_s, i == 0 ? 0.0 : ends[i - 1], 1e-9) << names[i];
    EXPECT_NEAR(s[i].t_end_s, ends[i], 1e-9) << names[i];
  }
  EXPECT_NEAR(tr->duration_s(), ends[3], 1e-9);
}

TEST(TrajectoryZigzagLine, CornersAreTheFiveTurnsAndTheTurnIntoTheLine) {
  const auto tr = loadFromText(zigzagLineYaml(4.0));
  const std::vector<TrajectoryCorner> c = tr->corners();
  ASSERT_EQ(c.size(), 6u);
  for (int k = 1; k <= 6; ++k) {
    const TrajectoryCorner& corner = c[k - 1];
    EXPECT_EQ(corner.name, k < 6 ? "zigzag.corner_" + std::to_string(k) : std::string("zigzag->line"));
    // Corner k is the end of leg k: x = 55 k / 6, y alternating +5, -5 from a start at y = -5.
    EXPECT_NEAR(corner.p_W.x(), 55.0 * k / 6.0, 1e-9);
    EXPECT_NEAR(corner.p_W.y(), k % 2 == 1 ? 5.0 : -5.0, 1e-9);
    EXPECT_NEAR((tr->sample(corner.t_s).p_W - corner.p_W).norm(), 0.0, 1e-9);
    // Flown through at the zig-zag speed: the velocity turns, the speed stays 5 m/s.
    EXPECT_NEAR(tr->sample(corner.t_s - 1e-9).v_W.norm(), 5.0, 1e-6) << corner.name;
    EXPECT_NEAR(tr->sample(corner.t_s).v_W.norm(), 5.0, 1e-6) << corner.name;
  }
}

TEST(TrajectoryZigzagLine, KinematicsAreConsistent) {
  const auto tr = loadFromText(zigzagLineYaml(4.0));
  expectConsistentKinematics(*tr, 4.0, 15.0, 4.0);
}

TEST(TrajectoryZigzagLine, LegSpeedsAreFlownWithinOnePercent) {
  const auto tr = loadFromText(zigzagLineYaml(4.0));
  const std::vector<TrajectorySegment> s = tr->segments();
  EXPECT_NEAR(maxSpeedIn(*tr, s[1].t_start_s, s[1].t_end_s), 5.0, 0.05);
  EXPECT_NEAR(maxSpeedIn(*tr, s[2].t_start_s, s[2].t_end_s), 15.0, 0.15);
  // After the 1.25 s ramp from rest the whole zig-zag is at 5 m/s, corners included.
  for (double t = s[1].t_start_s + 1.25; t < s[1].t_end_s; t += 0.01) {
    ASSERT_NEAR(tr->sample(t).v_W.norm(), 5.0, 0.05) << "t = " << t;
  }
  EXPECT_EQ(tr->sample(s[0].t_end_s - 0.1).v_W.norm(), 0.0);
  EXPECT_EQ(tr->sample(s[3].t_start_s + 0.1).v_W.norm(), 0.0);
}

TEST(TrajectoryZigzagLine, LineRampsFrom5To15AtTheLimitThenStops) {
  const auto tr = loadFromText(zigzagLineYaml(4.0));
  const double t0 = tr->segments()[2].t_start_s;
  EXPECT_NEAR(tr->sample(t0).v_W.x(), 5.0, 1e-9);
  EXPECT_NEAR(tr->sample(t0 + 1.0).v_W.x(), 9.0, 1e-9);
  EXPECT_NEAR(tr->sample(t0 + 1.0).a_W.x(), 4.0, 1e-12);
  EXPECT_NEAR(tr->sample(t0 + 2.5).v_W.x(), 15.0, 1e-9);
  EXPECT_NEAR(tr->sample(t0 + 2.5).p_W.x(), 55.0 + 25.0, 1e-9);
  EXPECT_NEAR(tr->sample(t0 + kLineTime_s - 1.0).v_W.x(), 4.0, 1e-9);
  EXPECT_NEAR(tr->sample(t0 + kLineTime_s - 1.0).a_W.x(), -4.0, 1e-12);
  EXPECT_NEAR((tr->sample(tr->duration_s()).p_W - Eigen::Vector3d(125, -5, 10)).norm(), 0.0, 1e-9);
}

TEST(TrajectoryZigzagLine, AccelLimitBelowTheNeeded3p04IsRejectedNamingTheLeg) {
  // 5 -> 15 -> 0 m/s within 70 m needs (2 * 15^2 - 5^2) / (2 * 70) = 3.036 m/s^2.
  EXPECT_NO_THROW(loadFromText(zigzagLineYaml(3.04)));
  try {
    loadFromText(zigzagLineYaml(3.0));
    FAIL() << "accepted accel_limit_m_s2 3";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "traj.yaml:7:7: trajectory.elements[2]: line 'line' (70 m) is too short to go 5 -> 15 -> 0 m/s at "
              "3 m/s^2: that needs 70.8333 m; lower the speed, lengthen the leg or set accel_limit_m_s2 >= 3.03571, "
              "got accel_limit_m_s2 3");
  }
}

// ---- zigzag (Table II) ---------------------------------------------------------------------

TEST(TrajectoryZigzag, TableTwoPatternHasSixLegsBetweenTheEdges) {
  const auto tr = loadFromText(
      "trajectory: {kind: zigzag, start_m: [0, -5, 10], length_m: 30, amplitude_m: 5, legs: 6, speed_m_s: 5}\n");
  EXPECT_NEAR(tr->pathLength_m(), 6.0 * std::hypot(5.0, 10.0), 1e-9);  // 67.08 m
  EXPECT_NEAR(tr->duration_s(), 6.0 * std::hypot(5.0, 10.0) / 5.0 + 2.0 * 5.0 / 8.0, 1e-9);
  ASSERT_EQ(tr->segments().size(), 1u);
  EXPECT_EQ(tr->segments()[0].name, "zigzag");
  EXPECT_EQ(tr->corners().size(), 5u);
  for (const Eigen::Vector3d& p : tr->pathPolyline(0.5)) {
    EXPECT_LE(std::abs(p.y()), 5.0 + 1e-12);
    EXPECT_EQ(p.z(), 10.0);
  }
  expectConsistentKinematics(*tr, 4.0, 5.0, 4.0);
}

TEST(TrajectoryZigzag, CentreLineAndHighEdgeStartGoDownFirst) {
  const auto tr = loadFromText(
      "trajectory: {kind: zigzag, start_m: [0, 3, 2], centre_y_m: 1, length_m: 8, amplitude_m: 2, legs: 2, "
      "speed_m_s: 1}\n");
  const std::vector<TrajectoryCorner> c = tr->corners();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR((c[0].p_W - Eigen::Vector3d(4, -1, 2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((tr->sample(tr->duration_s()).p_W - Eigen::Vector3d(8, 3, 2)).norm(), 0.0, 1e-12);
}

// ---- circle --------------------------------------------------------------------------------

TEST(TrajectoryCircle, ThreeTurnsOfTwoMetresLieOnTheRadiusAtTheSpeed) {
  const auto tr = loadFromText(
      "trajectory: {kind: circle, centre_m: [1, 2, 10], radius_m: 2, speed_m_s: 1, turns: 3}\n");
  const Eigen::Vector3d c(1, 2, 10);
  const double ramp_s = 1.0 / 4.0;  // 0 -> 1 m/s at 4 m/s^2
  EXPECT_NEAR(tr->pathLength_m(), 12.0 * M_PI, 1e-12);
  EXPECT_NEAR(tr->duration_s(), 12.0 * M_PI + ramp_s, 1e-12);
  EXPECT_TRUE(tr->corners().empty());
  for (double t = 0.0; t <= tr->duration_s(); t += 0.01) {
    const ReferenceSample s = tr->sample(t);
    ASSERT_NEAR(std::hypot(s.p_W.x() - c.x(), s.p_W.y() - c.y()), 2.0, 1e-12) << "t = " << t;
    ASSERT_EQ(s.p_W.z(), 10.0);
    ASSERT_NEAR((s.p_W - c).dot(s.v_W), 0.0, 1e-12) << "velocity not tangential at t = " << t;
    if (t > ramp_s && t < tr->duration_s() - ramp_s) {
      ASSERT_NEAR(s.v_W.norm(), 1.0, 1e-12) << "t = " << t;
      ASSERT_NEAR(s.a_W.norm(), 1.0 / 2.0, 1e-12) << "centripetal v^2/r at t = " << t;
    }
  }
  expectConsistentKinematics(*tr, 4.0, 1.0, 4.0 + 0.5);
}

TEST(TrajectoryCircle, PathPolylineIsWithinTheChordBoundOfTheArc) {
  const auto tr = loadFromText(
      "trajectory: {kind: circle, centre_m: [0, 0, 10], radius_m: 5, speed_m_s: 1, turns: 1, direction: cw}\n");
  const double spacing = 0.5;
  const std::vector<Eigen::Vector3d> pts = tr->pathPolyline(spacing);
  double worst = 0.0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    ASSERT_LE((pts[k] - pts[k - 1]).norm(), spacing);
    ASSERT_NEAR(pts[k].head<2>().norm(), 5.0, 1e-12);
    // The chord midpoint is the farthest point of the chord from the arc.
    worst = std::max(worst, 5.0 - (0.5 * (pts[k] + pts[k - 1])).head<2>().norm());
  }
  EXPECT_LE(worst, spacing * spacing / (8.0 * 5.0));
  EXPECT_GT(worst, 0.5 * spacing * spacing / (8.0 * 5.0));  // not far denser than asked
  EXPECT_NEAR((pts.front() - pts.back()).norm(), 0.0, 1e-9);
  // Clockwise seen from above: starting at angle 0 the path heads to -y.
  EXPECT_LT(tr->sample(1.0).v_W.y(), 0.0);
}

TEST(TrajectoryCircle, MakeCircleKeepsItsDurationAndNamesItsSpeedSteps) {
  const auto tr = makeCircle(Eigen::Vector3d(0, 0, 10), 2.0, 1.0, 30.0 / (4.0 * M_PI), 2.0);
  EXPECT_NEAR(tr->duration_s(), 32.0, 1e-9);
  const std::vector<TrajectoryCorner> c = tr->corners();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "hold->circle");
  EXPECT_NEAR(c[0].t_s, 2.0, 1e-12);
  EXPECT_EQ(c[1].name, "circle.end");
  EXPECT_NEAR(tr->sample(2.5).v_W.norm(), 1.0, 1e-12);
  EXPECT_EQ(tr->sample(32.1).v_W.norm(), 0.0);
  const auto no_hold = makeCircle(Eigen::Vector3d(0, 0, 10), 2.0, 1.0, 1.0);
  ASSERT_FALSE(no_hold->corners().empty());
  EXPECT_EQ(no_hold->corners()[0].name, "circle.start");
  EXPECT_EQ(no_hold->segments().size(), 1u);
}

// ---- sequences and polylines -----------------------------------------------------------------

const char* const kMixedYaml =
    "trajectory:\n"
    "  kind: sequence\n"
    "  elements:\n"
    "    - {kind: hover, point_m: [0, 0, 10], duration_s: 1, yaw_deg: 90}\n"
    "    - {kind: line, to_m: [10, 0, 10], speed_m_s: 3}\n"
    // Starts at angle -90 deg about the derived centre, heading +x: tangent to the line.
    "    - {kind: circle, radius_m: 3, speed_m_s: 2, turns: 1.25, start_angle_deg: -90}\n"
    "    - kind: polyline\n"
    "      waypoints_m: [[13, 3, 10], [13, 9, 10], [24, 9, 10], [24, 9, 13]]\n"
    "      leg_speeds_m_s: [1, 6, 2]\n"
    "      yaw_deg: -45\n"
    "    - {kind: hover, duration_s: 2}\n";

TEST(TrajectorySequence, MixedElementsJoinContinuouslyAndKeepTheirYaw) {
  const auto tr = loadFromText(kMixedYaml);
  const std::vector<TrajectorySegment> s = tr->segments();
  ASSERT_EQ(s.size(), 5u);
  const char* names[] = {"hover_0", "line_1", "circle_2", "polyline_3", "hover_4"};
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i].name, names[i]);
    if (i > 0) {
      EXPECT_EQ(s[i].t_start_s, s[i - 1].t_end_s);
      EXPECT_NEAR((tr->sample(s[i].t_start_s).p_W - tr->sample(s[i - 1].t_end_s - 1e-12).p_W).norm(), 0.0, 1e-9);
    }
  }
  // Circle ends after 1.25 turns at angle 0 about the centre (10, 3, 10).
  EXPECT_NEAR((tr->sample(s[2].t_end_s).p_W - Eigen::Vector3d(13, 3, 10)).norm(), 0.0, 1e-9);
  // Yaw: set on the hover, inherited by line and circle, changed on the polyline, kept after.
  EXPECT_NEAR(tr->sample(s[2].t_start_s + 1.0).yaw_rad, M_PI / 2.0, 1e-12);
  EXPECT_NEAR(tr->sample(s[4].t_start_s + 1.0).yaw_rad, -M_PI / 4.0, 1e-12);
  // Line 3 m/s into circle 2 m/s, and the circle (ending at angle 0, heading +y) into the
  // polyline's first leg (+y at 1 m/s) are tangent: no corners, the speed ramps down to the
  // lower speed before each junction. The polyline's own two turns are corners.
  const std::vector<TrajectoryCorner> c = tr->corners();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "polyline_3.corner_1");
  EXPECT_EQ(c[1].name, "polyline_3.corner_2");
  EXPECT_NEAR(tr->sample(s[2].t_start_s).v_W.norm(), 2.0, 1e-9);
  EXPECT_NEAR(tr->sample(s[3].t_start_s).v_W.norm(), 1.0, 1e-9);
  // A corner keeps the lower of its two leg speeds: min(1, 6), then min(6, 2).
  EXPECT_NEAR(tr->sample(c[0].t_s).v_W.norm(), 1.0, 1e-9);
  EXPECT_NEAR(tr->sample(c[1].t_s).v_W.norm(), 2.0, 1e-9);
  EXPECT_NEAR(maxSpeedIn(*tr, c[0].t_s, c[1].t_s), 6.0, 0.06);
  EXPECT_NEAR(tr->pathLength_m(), 10.0 + 2.5 * M_PI * 3.0 + 6.0 + 11.0 + 3.0, 1e-9);
  expectConsistentKinematics(*tr, 4.0, 6.0, 4.0 + 4.0 / 3.0);
}

TEST(TrajectorySequence, ProgrammaticSpecsMatchTheYaml) {
  std::vector<TrajectoryElement> e(3);
  e[0].spec = HoverSpec{Eigen::Vector3d(0, -5, 10), 5.0};
  ZigzagSpec z;
  z.length_m = 55.0;
  z.amplitude_m = 5.0;
  z.legs = 6;
  z.speed_m_s = 5.0;
  e[1].spec = z;
  e[2].spec = LineSpec{std::nullopt, Eigen::Vector3d(125, -5, 10), 15.0};
  const auto tr = makeSequence(e);
  const auto yaml = loadFromText(zigzagLineYaml(4.0));
  EXPECT_EQ(tr->segments()[1].name, "zigzag_1");
  EXPECT_NEAR(tr->duration_s(), yaml->segments()[2].t_end_s, 1e-12);
  for (double t = 0.0; t < tr->duration_s(); t += 0.37) {
    EXPECT_NEAR((tr->sample(t).p_W - yaml->sample(t).p_W).norm(), 0.0, 1e-12) << t;
  }
}

TEST(TrajectorySequence, ProgrammaticErrorsNameTheElementAndKey) {
  std::vector<TrajectoryElement> e(2);
  e[0].spec = HoverSpec{Eigen::Vector3d(0, 0, 10), 1.0};
  e[1].spec = LineSpec{Eigen::Vector3d(1, 0, 10), Eigen::Vector3d(5, 0, 10), 2.0};
  try {
    makeSequence(e);
    FAIL();
  } catch (const TrajectoryError& err) {
    EXPECT_EQ(err.element(), 1u);
    EXPECT_EQ(err.key(), "from_m");
    EXPECT_EQ(std::string(err.what()),
              "element 1 from_m: element 'line_1' must start where the previous one ends, [0, 0, 10], got [1, 0, 10]");
  }
  EXPECT_THROW(makeSequence({}), TrajectoryError);
}

TEST(TrajectoryHover, HoldsThePointWithOneSegmentAndNoPath) {
  const auto tr = makeHover(Eigen::Vector3d(1, 2, 3), 4.0, 0.5);
  EXPECT_EQ(tr->duration_s(), 4.0);
  EXPECT_EQ(tr->sample(2.0).p_W, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(tr->sample(2.0).v_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(tr->sample(2.0).yaw_rad, 0.5);
  ASSERT_EQ(tr->segments().size(), 1u);
  EXPECT_EQ(tr->segments()[0].name, "hover");
  EXPECT_TRUE(tr->corners().empty());
  EXPECT_EQ(tr->pathLength_m(), 0.0);
  EXPECT_EQ(tr->pathPolyline(1.0).size(), 1u);
  EXPECT_THROW(tr->pathPolyline(0.0), std::invalid_argument);
}

TEST(TrajectoryFunction, PathIsSampledDenselyEnough) {
  const auto tr = makeFunctionTrajectory(
      [](double t) {
        ReferenceSample s;
        s.p_W = Eigen::Vector3d(3.0 * t, 0, 1);
        return s;
      },
      10.0);
  const std::vector<Eigen::Vector3d> pts = tr->pathPolyline(0.1);
  for (std::size_t k = 1; k < pts.size(); ++k) ASSERT_LE((pts[k] - pts[k - 1]).norm(), 0.1);
  EXPECT_NEAR(tr->pathLength_m(), 30.0, 1e-9);
  EXPECT_EQ(tr->segments()[0].name, "function");
}

// ---- malformed YAML ------------------------------------------------------------------------

struct BadTrajectory {
  const char* name;
  const char* yaml;
  const char* message;  ///< expected text after "traj.yaml:"
};

class TrajectoryConfigRejects : public ::testing::TestWithParam<BadTrajectory> {};

TEST_P(TrajectoryConfigRejects, WithLocatedMessage) {
  try {
    loadFromText(GetParam().yaml);
    FAIL() << "accepted:\n" << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), std::string("traj.yaml:") + GetParam().message);
  }
}

INSTANTIATE_TEST_SUITE_P(
    TrajectoryMalformedBlocks, TrajectoryConfigRejects,
    ::testing::Values(
        BadTrajectory{"UnknownKind", "trajectory:\n  kind: spiral\n",
                      "2:9: trajectory.kind: must be one of hover, line, polyline, zigzag, circle, waypoints, "
                      "samples, polynomial, lissajous, sequence, got 'spiral'"},
        BadTrajectory{"NegativeSpeed",
                      "trajectory:\n  kind: line\n  from_m: [0, 0, 10]\n  to_m: [10, 0, 10]\n  speed_m_s: -5\n",
                      "5:14: trajectory.speed_m_s: must be positive, got '-5'"},
        BadTrajectory{"MisspeltKey",
                      "trajectory:\n  kind: line\n  from_m: [0, 0, 10]\n  to_m: [10, 0, 10]\n  sped_m_s: 5\n",
                      "5:3: trajectory.sped_m_s: unknown key (did you mean 'speed_m_s'?)"},
        BadTrajectory{"UnknownKeyInElement",
                      "trajectory:\n  kind: sequence\n  elements:\n    - kind: hover\n      point_m: [0, 0, 10]\n"
                      "      duration_s: 2\n      colour: red\n",
                      "7:7: trajectory.elements[0].colour: unknown key"},
        BadTrajectory{"NoElements", "trajectory:\n  kind: sequence\n  elements: []\n",
                      "3:13: trajectory.elements: expected at least 1 item, got a list of 0"},
        BadTrajectory{"ElementNotAMap",
                      "trajectory:\n  kind: sequence\n  elements:\n    - {kind: hover, point_m: [0, 0, 1], "
                      "duration_s: 1}\n    - 5\n",
                      "5:7: trajectory.elements[1]: expected a map of keys, got '5'"},
        BadTrajectory{"OneWaypoint", "trajectory:\n  kind: polyline\n  waypoints_m: [[0, 0, 10]]\n  speed_m_s: 2\n",
                      "3:16: trajectory.waypoints_m: expected at least 2 waypoints, got a list of 1"},
        BadTrajectory{"ShortWaypoint",
                      "trajectory:\n  kind: polyline\n  waypoints_m: [[0, 0, 10], [5, 0]]\n  speed_m_s: 2\n",
                      "3:29: trajectory.waypoints_m[1]: expected a list of 3 numbers, got a list of 2"},
        BadTrajectory{"LegSpeedCount",
                      "trajectory:\n  kind: polyline\n  waypoints_m: [[0, 0, 1], [5, 0, 1], [5, 5, 1]]\n"
                      "  leg_speeds_m_s: [1, 2, 3]\n",
                      "4:19: trajectory.leg_speeds_m_s: expected 2 speeds (one per leg) or 1 (all legs), got a "
                      "list of 3"},
        BadTrajectory{"BlendRadiusTooLarge",
                      "trajectory:\n  kind: polyline\n  waypoints_m: [[0, 0, 1], [5, 0, 1], [5, 5, 1]]\n"
                      "  speed_m_s: 2\n  blend_radius_m: 6\n",
                      "5:19: trajectory.blend_radius_m: leg 1 (5 m) is too short for its blends (6 m); lower the "
                      "radius, got 6"},
        BadTrajectory{"ZeroRadius",
                      "trajectory:\n  kind: circle\n  centre_m: [0, 0, 10]\n  radius_m: 0\n  speed_m_s: 1\n"
                      "  turns: 3\n",
                      "4:13: trajectory.radius_m: must be positive, got '0'"},
        BadTrajectory{"CircleWithoutCentre",
                      "trajectory:\n  kind: circle\n  radius_m: 2\n  speed_m_s: 1\n  turns: 3\n",
                      "2:3: trajectory.centre_m: required key is missing"},
        BadTrajectory{"ZigzagStartOffTheEdges",
                      "trajectory:\n  kind: zigzag\n  start_m: [0, 0, 10]\n  centre_y_m: 0\n  length_m: 30\n"
                      "  amplitude_m: 5\n  legs: 6\n  speed_m_s: 5\n",
                      "4:15: trajectory.centre_y_m: the start y must be on an edge of the zig-zag (y = -5 or 5), "
                      "got y = 0"},
        BadTrajectory{"GapInSequence",
                      "trajectory:\n  kind: sequence\n  elements:\n    - {kind: hover, point_m: [0, 0, 10], "
                      "duration_s: 1}\n    - {kind: line, from_m: [0, 1, 10], to_m: [5, 1, 10], speed_m_s: 2}\n",
                      "5:28: trajectory.elements[1].from_m: element 'line_1' must start where the previous one ends, "
                      "[0, 0, 10], got [0, 1, 10]"},
        BadTrajectory{"FirstElementWithoutStart",
                      "trajectory:\n  kind: sequence\n  elements:\n    - {kind: line, to_m: [5, 1, 10], speed_m_s: "
                      "2}\n",
                      "4:7: trajectory.elements[0].from_m: is required for the first element (nothing precedes it to start "
                      "from)"},
        BadTrajectory{"ZeroDurationHover", "trajectory:\n  kind: hover\n  point_m: [0, 0, 1]\n  duration_s: 0\n",
                      "4:15: trajectory.duration_s: must be positive, got '0'"},
        BadTrajectory{"NestedSequence",
                      "trajectory:\n  kind: sequence\n  elements:\n    - {kind: sequence, elements: []}\n",
                      "4:14: trajectory.elements[0].kind: must be one of hover, line, polyline, zigzag, circle, "
                      "waypoints, samples, polynomial, lissajous, got 'sequence'"}),
    [](const ::testing::TestParamInfo<BadTrajectory>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace y6sim
