// The trajectory kinds from data (waypoints through minimum-snap, samples, polynomial,
// lissajous), the kind registry, `y6sim trajectory check` / `sample`, and the hostile files the
// readers must refuse (docs/trajectories.md).
//
// Tolerances: the minimum-snap KKT system is solved by sparse LU with one refinement step, so
// constraint residuals are at the level of rounding times the condition number (waypoints of tens
// of metres: 1e-12 .. 1e-10 m); 1e-9 m is the bound. Continuity of derivatives compares the
// two pieces' values at a join, each a sum of 8 terms of size up to |p| / T^n: 1e-7 relative.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/scenario/feasibility.hpp"
#include "y6sim/scenario/min_snap.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/scenario/trajectory.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;

/// A fresh folder under the system's temporary folder.
fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("y6sim_kinds_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Loads the `trajectory:` block of a YAML file.
std::unique_ptr<Trajectory> loadTrajectoryFile(const fs::path& yaml) {
  ConfigMap root(loadYamlFile(yaml.string()), yaml.string(), "");
  ConfigMap m = root.map("trajectory");
  auto t = loadTrajectory(m);
  root.finish();
  return t;
}

/// Runs the y6sim binary; returns its exit code, its stdout in `out`.
int runY6sim(const std::string& args, std::string* out = nullptr) {
  const fs::path o = fs::temp_directory_path() / ("y6sim_kinds_out_" + std::to_string(::getpid()));
  const std::string cmd = std::string(Y6SIM_BINARY) + " " + args + " > " + o.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  if (out) *out = test::readFile(o.string());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

MinimumDerivativeProblem gates(MinimumDerivative order) {
  MinimumDerivativeProblem pr;
  pr.points_W = {{0, 0, 10}, {8, 3, 11}, {15, -4, 12}, {22, 2, 10}, {30, 6, 9}, {36, -1, 10}};
  pr.durations_s = {2.0, 1.5, 2.5, 1.0, 3.0};
  pr.order = order;
  return pr;
}

// ---- Minimum-derivative fits --------------------------------------------------------------------

TEST(MinimumSnap, PassesEveryWaypointAndIsContinuousAtJoins) {
  for (MinimumDerivative order : {MinimumDerivative::kSnap, MinimumDerivative::kJerk, MinimumDerivative::kAcceleration}) {
    const MinimumDerivativeProblem pr = gates(order);
    const PiecewisePolynomial p = minimumDerivativeFit(pr);
    const int continuous = static_cast<int>(order);  // 4 snap, 3 jerk, 2 acceleration
    for (std::size_t i = 0; i < p.pieces(); ++i) {
      for (int row = 0; row < 3; ++row) {
        EXPECT_NEAR(p.valueOn(i, row, 0.0, 0), pr.points_W[i][row], 1e-9) << "piece " << i << " start, order " << continuous;
        EXPECT_NEAR(p.valueOn(i, row, 1.0, 0), pr.points_W[i + 1][row], 1e-9) << "piece " << i << " end";
      }
    }
    for (std::size_t i = 0; i + 1 < p.pieces(); ++i) {
      for (int n = 1; n <= continuous; ++n) {
        for (int row = 0; row < 3; ++row) {
          const double a = p.valueOn(i, row, 1.0, n), b = p.valueOn(i + 1, row, 0.0, n);
          EXPECT_NEAR(a, b, 1e-7 * (1.0 + std::abs(a))) << "join " << i << " derivative " << n << " row " << row;
        }
      }
    }
    // Rest to rest: velocity and the derivatives below the order vanish at both ends.
    for (int n = 1; n < continuous; ++n) {
      EXPECT_NEAR(p.vector(0.0, n).norm(), 0.0, 1e-9) << "start derivative " << n;
      EXPECT_NEAR(p.vector(p.duration_s(), n).norm(), 0.0, 1e-9) << "end derivative " << n;
    }
  }
}

TEST(MinimumSnap, TwoPointRestToRestIsTheClosedFormSepticPolynomial) {
  MinimumDerivativeProblem pr;
  pr.points_W = {{1, 2, 10}, {4, -2, 13}};
  pr.durations_s = {2.5};
  const PiecewisePolynomial p = minimumDerivativeFit(pr);
  for (int k = 0; k <= 50; ++k) {
    const double tau = k / 50.0;
    // The unique degree-7 rest-to-rest polynomial: p0 + (p1 - p0)(35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7).
    const double s = 35 * std::pow(tau, 4) - 84 * std::pow(tau, 5) + 70 * std::pow(tau, 6) - 20 * std::pow(tau, 7);
    const Eigen::Vector3d want = pr.points_W[0] + (pr.points_W[1] - pr.points_W[0]) * s;
    EXPECT_LT((p.vector(tau * 2.5, 0) - want).norm(), 1e-10) << "tau " << tau;
  }
}

TEST(MinimumSnap, PerturbationsThatKeepTheConstraintsNeverLowerTheCost) {
  for (MinimumDerivative order : {MinimumDerivative::kSnap, MinimumDerivative::kJerk}) {
    const MinimumDerivativeProblem pr = gates(order);
    const MinimumDerivativeSystem sys = minimumDerivativeSystem(pr);
    const PiecewisePolynomial p = minimumDerivativeFit(pr);
    const int nc = 2 * static_cast<int>(order);
    const Eigen::MatrixXd null = Eigen::FullPivLU<Eigen::MatrixXd>(sys.A).kernel();
    ASSERT_EQ(null.cols(), (static_cast<int>(order) - 2) * (static_cast<int>(pr.points_W.size()) - 2));
    std::mt19937 rng(7);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (int row = 0; row < 3; ++row) {
      Eigen::VectorXd x(sys.Q.rows());
      for (std::size_t i = 0; i < p.pieces(); ++i) x.segment(static_cast<Eigen::Index>(i) * nc, nc) = p.coefficients()[i].row(row).transpose();
      ASSERT_LT((sys.A * x - sys.b.col(row)).norm(), 1e-9);
      const double cost = x.dot(sys.Q * x);
      for (int trial = 0; trial < 200; ++trial) {
        Eigen::VectorXd z(null.cols());
        for (Eigen::Index k = 0; k < z.size(); ++k) z[k] = n01(rng) * std::pow(10.0, trial % 5 - 3);
        const Eigen::VectorXd y = x + null * z;
        ASSERT_LT((sys.A * y - sys.b.col(row)).norm(), 1e-8) << "the perturbation must keep the constraints";
        EXPECT_GE(y.dot(sys.Q * y), cost * (1.0 - 1e-12)) << "row " << row << " trial " << trial << " lowered the cost";
      }
    }
  }
}

TEST(MinimumSnap, TimesFromLimitsRespectBothLimitsWithinOnePercent) {
  for (const auto& limits : std::vector<std::pair<double, double>>{{8.0, 6.0}, {3.0, 10.0}, {12.0, 2.0}}) {
    MinimumDerivativeProblem pr = gates(MinimumDerivative::kSnap);
    pr.durations_s = timesFromLimits(pr, limits.first, limits.second);
    const PiecewisePolynomial p = minimumDerivativeFit(pr);
    // Measured independently of the search: every 0.5 ms.
    double v = 0.0, a = 0.0;
    for (double t = 0.0; t <= p.duration_s(); t += 5e-4) {
      v = std::max(v, p.vector(t, 1).norm());
      a = std::max(a, p.vector(t, 2).norm());
    }
    EXPECT_LE(v, limits.first * 1.01) << "speed limit " << limits.first;
    EXPECT_LE(a, limits.second * 1.01) << "accel limit " << limits.second;
    EXPECT_GE(std::max(v / limits.first, std::sqrt(a / limits.second)), 0.99)
        << "the binding limit is met within 1 %: v " << v << " a " << a;
  }
}

// ---- YAML kinds ---------------------------------------------------------------------------------

TEST(TrajectoryKinds, RegistryHasOneFilePerKind) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(test::sourcePath("src/scenario/trajectories"))) {
    if (e.path().extension() == ".cpp") files.push_back(e.path().stem().string());
  }
  std::vector<std::string> names = trajectoryKindNames();
  std::sort(files.begin(), files.end());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(files, names);
  for (const char* k : {"hover", "line", "polyline", "zigzag", "circle", "waypoints", "samples", "polynomial", "lissajous"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), k), names.end()) << k;
  }
}

TEST(TrajectoryKinds, WaypointsFromACsvFileRelativeToTheYamlWithTangentYaw) {
  const fs::path d = freshDir("wp");
  fs::create_directories(d / "data");
  writeText(d / "data" / "gates.csv", "x,y,z\n0,0,10\n10,0,10\n10,10,11\n0,10,10\n");
  writeText(d / "s.yaml",
            "trajectory:\n  kind: sequence\n  elements:\n"
            "    - {kind: hover, point_m: [0, 0, 10], duration_s: 2}\n"
            "    - {kind: waypoints, name: gates, file: data/gates.csv, max_speed_m_s: 4, max_accel_m_s2: 3, yaw: tangent}\n"
            "    - {kind: hover, duration_s: 1}\n");
  const auto t = loadTrajectoryFile(d / "s.yaml");
  const auto segs = t->segments();
  ASSERT_EQ(segs.size(), 3u);
  EXPECT_EQ(segs[1].name, "gates");
  EXPECT_TRUE(t->corners().empty()) << "rest-to-rest into and out of hovers: no velocity jump";
  // Yaw along the velocity in the middle of the first leg (heading +x), of the second (+y).
  const double t1 = segs[1].t_start_s, t2 = segs[1].t_end_s;
  const ReferenceSample mid = t->sample(t1 + 0.15 * (t2 - t1));
  EXPECT_NEAR(mid.yaw_rad, std::atan2(mid.v_W.y(), mid.v_W.x()), 1e-9);
  EXPECT_NEAR(t->sample(t2 + 0.5).p_W.x(), 0.0, 1e-9);
  EXPECT_NEAR(t->sample(t2 + 0.5).p_W.y(), 10.0, 1e-9);
  // Jerk is the derivative of the acceleration.
  const double tm = t1 + 0.37 * (t2 - t1), h = 1e-5;
  const Eigen::Vector3d fd = (t->sample(tm + h).a_W - t->sample(tm - h).a_W) / (2 * h);
  EXPECT_LT((fd - t->sample(tm).j_W).norm(), 1e-4 * (1.0 + fd.norm()));
}

TEST(TrajectoryKinds, PolynomialFileEvaluatesToHandComputedValues) {
  const fs::path d = freshDir("poly");
  std::string header = "Duration";
  for (const char* a : {"x", "y", "z", "yaw"}) {
    for (int k = 0; k < 8; ++k) header += std::string(",") + a + "^" + std::to_string(k);
  }
  // Piece 1 (2 s): x = 1 + t + 0.5 t^2, y = t^3 / 8, z = 0, yaw = 0.1 t.
  // Piece 2 (1 s): x = 5 + 3 t, y = 1 + 1.5 t, z = 0, yaw = 0.2 + 0.1 t.
  std::string r1 = "2,1,1,0.5,0,0,0,0,0, 0,0,0,0.125,0,0,0,0, 0,0,0,0,0,0,0,0, 0,0.1,0,0,0,0,0,0";
  std::string r2 = "1,5,3,0,0,0,0,0,0, 1,1.5,0,0,0,0,0,0, 0,0,0,0,0,0,0,0, 0.2,0.1,0,0,0,0,0,0";
  writeText(d / "p.csv", header + "\n" + r1 + "\n" + r2 + "\n");
  writeText(d / "s.yaml", "trajectory: {kind: polynomial, file: p.csv, origin_m: [10, 20, 5]}\n");
  const auto t = loadTrajectoryFile(d / "s.yaml");
  EXPECT_DOUBLE_EQ(t->duration_s(), 3.0);
  ReferenceSample r = t->sample(1.0);  // x = 1 + 1 + 0.5, y = 1/8
  EXPECT_NEAR(r.p_W.x(), 10 + 2.5, 1e-12);
  EXPECT_NEAR(r.p_W.y(), 20 + 0.125, 1e-12);
  EXPECT_NEAR(r.p_W.z(), 5.0, 1e-12);
  EXPECT_NEAR(r.v_W.x(), 2.0, 1e-12);      // 1 + t
  EXPECT_NEAR(r.v_W.y(), 0.375, 1e-12);    // 3 t^2 / 8
  EXPECT_NEAR(r.a_W.y(), 0.75, 1e-12);     // 6 t / 8
  EXPECT_NEAR(r.j_W.y(), 0.75, 1e-12);     // 6 / 8
  EXPECT_NEAR(r.yaw_rad, 0.1, 1e-12);
  r = t->sample(2.5);  // piece 2 at t = 0.5
  EXPECT_NEAR(r.p_W.x(), 10 + 6.5, 1e-12);
  EXPECT_NEAR(r.p_W.y(), 20 + 1.75, 1e-12);
  EXPECT_NEAR(r.v_W.x(), 3.0, 1e-12);
  EXPECT_NEAR(r.yaw_rad, 0.25, 1e-12);
}

TEST(TrajectoryKinds, LissajousFigureEightIsConsistentAndRampsFromRest) {
  const fs::path d = freshDir("liss");
  writeText(d / "s.yaml",
            "trajectory: {kind: lissajous, centre_m: [0, 0, 10], amplitude_m: [4, 2, 0.5], frequency_hz: [0.1, 0.2, 0.1],\n"
            "             phase_deg: [0, 0, 90], duration_s: 20, ramp_s: 4}\n");
  const auto t = loadTrajectoryFile(d / "s.yaml");
  EXPECT_DOUBLE_EQ(t->duration_s(), 24.0);
  EXPECT_LT(t->sample(0.0).v_W.norm(), 1e-12);
  EXPECT_LT(t->sample(24.0 - 1e-12).v_W.norm(), 1e-9);
  EXPECT_TRUE(t->corners().empty());
  const double h = 1e-5;
  for (double tm : {0.7, 3.9, 4.1, 11.0, 19.9, 21.5, 23.2}) {
    const ReferenceSample a = t->sample(tm - h), b = t->sample(tm + h), c = t->sample(tm);
    EXPECT_LT(((b.p_W - a.p_W) / (2 * h) - c.v_W).norm(), 1e-6) << tm;
    EXPECT_LT(((b.v_W - a.v_W) / (2 * h) - c.a_W).norm(), 1e-6) << tm;
    EXPECT_LT(((b.a_W - a.a_W) / (2 * h) - c.j_W).norm(), 1e-5) << tm;
  }
  // Cruise: theta = t - R / 2, so x = 4 sin(2 pi 0.1 (t - 2)).
  EXPECT_NEAR(t->sample(10.0).p_W.x(), 4 * std::sin(2 * M_PI * 0.1 * 8.0), 1e-12);
}

TEST(TrajectoryKinds, SampleThenSamplesRoundTripWithinTheInterpolationError) {
  const fs::path d = freshDir("rt");
  writeText(d / "w.yaml",
            "kind: waypoints\npoints_m: [[0, 0, 10], [6, 2, 11], [10, 8, 10], [4, 12, 9]]\ntimes_s: [0, 3, 5.5, 8]\n"
            "yaws_deg: [0, 45, 120, 170]\n");
  ASSERT_EQ(runY6sim("trajectory sample " + (d / "w.yaml").string() + " --rate 100 --out " + (d / "w.csv").string()), 0);
  writeText(d / "s.yaml", "trajectory: {kind: samples, file: w.csv}\n");
  const auto back = loadTrajectoryFile(d / "s.yaml");
  ConfigMap root(loadYamlFile((d / "w.yaml").string()), (d / "w.yaml").string(), "");
  const auto orig = loadTrajectory(root);
  ASSERT_NEAR(back->duration_s(), orig->duration_s(), 1e-12);
  // Quintic Hermite at h = 10 ms on a septic: error ~ h^6 |p^(6)| / 46080, far below these bounds.
  double ep = 0, ev = 0, ea = 0, ey = 0;
  for (double t = 0; t <= 8.0; t += 1e-3) {
    const ReferenceSample a = orig->sample(t), b = back->sample(t);
    ep = std::max(ep, (a.p_W - b.p_W).norm());
    ev = std::max(ev, (a.v_W - b.v_W).norm());
    ea = std::max(ea, (a.a_W - b.a_W).norm());
    ey = std::max(ey, std::abs(std::remainder(a.yaw_rad - b.yaw_rad, 2 * M_PI)));
  }
  EXPECT_LT(ep, 1e-7) << "position";
  EXPECT_LT(ev, 1e-5) << "velocity";
  EXPECT_LT(ea, 1e-3) << "acceleration";
  EXPECT_LT(ey, 1e-5) << "yaw (natural cubic spline)";
}

TEST(TrajectoryKinds, SamplesWithPositionsOnlyFollowTheCubicSpline) {
  const fs::path d = freshDir("spl");
  // A straight line at constant speed: the natural cubic spline reproduces it exactly.
  writeText(d / "p.csv", "t,x,y,z\n0,0,0,10\n1,2,0,10\n2,4,0,10\n3,6,0,10\n");
  writeText(d / "s.yaml", "trajectory: {kind: samples, file: p.csv}\n");
  const auto t = loadTrajectoryFile(d / "s.yaml");
  for (double tm : {0.3, 1.5, 2.9}) {
    EXPECT_NEAR(t->sample(tm).p_W.x(), 2 * tm, 1e-12);
    EXPECT_NEAR(t->sample(tm).v_W.x(), 2.0, 1e-12);
    EXPECT_NEAR(t->sample(tm).a_W.x(), 0.0, 1e-12);
  }
}

/// A positions-only samples file `name`.csv of x = f(t) (y = 0, z = 10) and its YAML `name`.yaml
/// with `extra` keys; returns the loaded trajectory.
std::unique_ptr<Trajectory> positionSamples(const fs::path& d, const std::string& name, const std::vector<double>& t,
                                            const std::vector<double>& x, const std::string& extra = "") {
  std::ostringstream csv;
  csv.precision(17);
  csv << "t,x,y,z\n";
  for (std::size_t i = 0; i < t.size(); ++i) csv << t[i] << "," << x[i] << ",0,10\n";
  writeText(d / (name + ".csv"), csv.str());
  writeText(d / (name + ".yaml"), "trajectory: {kind: samples, file: " + name + ".csv" + extra + "}\n");
  return loadTrajectoryFile(d / (name + ".yaml"));
}

// The smoothing spline (docs/trajectories.md, "samples"). lambda -> 0: it passes through every
// sample of a cubic (unevenly spaced) and is the interpolating spline; lambda_s3: 0 is today's
// interpolating spline bit for bit.
TEST(SamplesSmoothing, LambdaToZeroReproducesTheSamplesOfACubic) {
  const fs::path d = freshDir("smooth0");
  std::vector<double> t, x;
  for (int i = 0; i <= 20; ++i) {
    t.push_back(0.2 * i + 0.05 * std::sin(3.0 * i));
    x.push_back(1.0 + 2.0 * t.back() - 0.5 * t.back() * t.back() + 0.3 * std::pow(t.back(), 3));
  }
  const auto interp = positionSamples(d, "interp", t, x);
  const auto zero = positionSamples(d, "zero", t, x, ", smoothing: {lambda_s3: 0}");
  const auto tiny = positionSamples(d, "tiny", t, x, ", smoothing: {lambda_s3: 1e-12}");
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(tiny->sample(t[i] - t[0]).p_W.x(), x[i], 1e-9) << "sample " << i;
  }
  for (double tm = 0.0; tm <= t.back() - t[0]; tm += 0.01) {
    const ReferenceSample a = interp->sample(tm), b = zero->sample(tm), c = tiny->sample(tm);
    EXPECT_EQ(a.p_W, b.p_W) << tm;
    EXPECT_EQ(a.v_W, b.v_W) << tm;
    EXPECT_EQ(a.a_W, b.a_W) << tm;
    EXPECT_LT(std::abs(a.p_W.x() - c.p_W.x()), 1e-9) << tm;
    EXPECT_LT(std::abs(a.v_W.x() - c.v_W.x()), 1e-8) << tm;
  }
}

// Noisy samples of a sine (100 Hz, sigma 1 cm): the interpolating spline's derivative amplifies
// the noise by about 1 / h; the smoothing spline at lambda = 1 / (h (2 pi f_c)^4), f_c = 2 Hz
// (its half-gain frequency, docs/trajectories.md), keeps the 0.5 Hz sine and drops the noise.
TEST(SamplesSmoothing, NoisySineGivesASmallerVelocityErrorThanInterpolation) {
  const fs::path d = freshDir("smoothsine");
  const double h = 0.01, w = 2.0 * M_PI * 0.5;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> t, x;
  for (int i = 0; i <= 400; ++i) {
    t.push_back(i * h);
    x.push_back(std::sin(w * t.back()) + noise(rng));
  }
  const double lambda = 1.0 / (h * std::pow(2.0 * M_PI * 2.0, 4));
  const auto interp = positionSamples(d, "interp", t, x);
  std::ostringstream key;
  key.precision(17);
  key << ", smoothing: {lambda_s3: " << lambda << "}";
  const auto smooth = positionSamples(d, "smooth", t, x, key.str());
  double e_interp = 0.0, e_smooth = 0.0, e_pos = 0.0;
  int n = 0;
  for (double tm = 0.5; tm <= 3.5; tm += 1e-3, ++n) {  // away from the natural ends (f'' = 0 there)
    const double v = w * std::cos(w * tm);
    e_interp += std::pow(interp->sample(tm).v_W.x() - v, 2);
    e_smooth += std::pow(smooth->sample(tm).v_W.x() - v, 2);
    e_pos += std::pow(smooth->sample(tm).p_W.x() - std::sin(w * tm), 2);
  }
  e_interp = std::sqrt(e_interp / n), e_smooth = std::sqrt(e_smooth / n), e_pos = std::sqrt(e_pos / n);
  RecordProperty("velocity_rms_interpolating", std::to_string(e_interp));
  RecordProperty("velocity_rms_smoothing", std::to_string(e_smooth));
  EXPECT_LT(e_smooth, 0.1 * e_interp) << "velocity RMS error: interpolating " << e_interp << ", smoothing " << e_smooth;
  EXPECT_LT(e_pos, 0.01) << "the smoothed position stays within the noise";
}

// lambda -> infinity: the penalty forces f'' = 0, and the spline is the least-squares line.
TEST(SamplesSmoothing, LambdaToInfinityGivesTheLeastSquaresLine) {
  const fs::path d = freshDir("smoothinf");
  std::vector<double> t, x;
  for (int i = 0; i < 30; ++i) {
    t.push_back(0.1 * i + 0.02 * std::cos(i));
    x.push_back(std::sin(1.7 * i) + 0.2 * t.back());  // far from a line
  }
  const auto line = positionSamples(d, "inf", t, x, ", smoothing: {lambda_s3: 1e9}");
  Eigen::MatrixXd A(t.size(), 2);
  Eigen::VectorXd b(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    A.row(i) << 1.0, t[i] - t[0];
    b[i] = x[i];
  }
  const Eigen::Vector2d ls = A.colPivHouseholderQr().solve(b);
  for (double tm = 0.005; tm <= t.back() - t[0]; tm += 0.01) {  // (at t = 0 the reference starts at rest)
    const ReferenceSample s = line->sample(tm);
    EXPECT_NEAR(s.p_W.x(), ls[0] + ls[1] * tm, 1e-6) << tm;
    EXPECT_NEAR(s.v_W.x(), ls[1], 1e-6) << tm;
    EXPECT_NEAR(s.a_W.x(), 0.0, 1e-6) << tm;
  }
}

// ---- Hostile files ------------------------------------------------------------------------------

struct HostileCase {
  const char* name;
  const char* kind;      ///< samples or waypoints
  std::string content;   ///< the CSV ("" with `directory`)
  bool directory;
  const char* expected;  ///< part of the message, after "<file>"
};

TEST(TrajectoryKinds, HostileFilesAreRefusedWithFileAndLine) {
  std::string big = "t,x,y,z\n";
  big.reserve(20u << 20);
  for (int i = 0; i < 1000000; ++i) big += std::to_string(i) + ",1,2,10\n";
  const std::vector<HostileCase> cases = {
      {"non_increasing", "samples", "t,x,y,z\n0,0,0,10\n1,1,0,10\n1,2,0,10\n", false, ".csv:4: t must increase strictly"},
      {"nan", "samples", "t,x,y,z\n0,0,0,10\n1,nan,0,10\n", false, ".csv:3:3: expected a finite decimal number"},
      {"million_rows", "samples", big, false, ".csv:100002: at most 100000 rows"},
      {"directory", "samples", "", true, "not a regular file"},
      {"missing_column", "samples", "t,x,z\n0,0,10\n1,1,10\n", false, ".csv:1: missing column 'y'"},
      {"short_row", "samples", "t,x,y,z\n0,0,0,10\n1,1,0\n", false, ".csv:3: expected 4 columns"},
      {"unknown_column", "waypoints", "x,y,z,w\n0,0,10,1\n1,0,10,1\n", false, ".csv:1: unknown column 'w'"},
      {"waypoint_times", "waypoints", "x,y,z,t\n0,0,10,0\n1,0,10,2\n2,0,10,2\n", false, ".csv:4: times must increase strictly"},
      {"hex", "waypoints", "x,y,z\n0,0,10\n0x10,0,10\n", false, ".csv:3:1: expected a finite decimal number"},
  };
  const fs::path d = freshDir("hostile");
  for (const auto& c : cases) {
    const fs::path csv = d / (std::string(c.name) + ".csv");
    if (c.directory) {
      fs::create_directories(csv);
    } else {
      writeText(csv, c.content);
    }
    const fs::path yaml = d / (std::string(c.name) + ".yaml");
    writeText(yaml, std::string("trajectory: {kind: ") + c.kind + ", file: " + csv.filename().string() +
                        (std::string(c.kind) == "waypoints" ? ", max_speed_m_s: 2, max_accel_m_s2: 2" : "") + "}\n");
    try {
      loadTrajectoryFile(yaml);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(csv.filename().string()), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find(c.expected), std::string::npos) << c.name << ": " << msg;
    }
  }
}

TEST(TrajectoryKinds, BadKeysAreLocatedErrors) {
  const fs::path d = freshDir("keys");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"trajectory: {kind: waypoints, points_m: [[0,0,10],[1,0,10]], times_s: [0, 1], speed: 3}\n", "trajectory.speed"},
      {"trajectory: {kind: waypoints, points_m: [[0,0,10],[1,0,10]], times_s: [0, 0]}\n", "times must increase strictly"},
      {"trajectory: {kind: waypoints, points_m: [[0,0,10],[1,0,10]]}\n", "trajectory.max_speed_m_s"},
      {"trajectory: {kind: waypoints, points_m: [[0,0,10],[1,0,10]], times_s: [0, 1], order: crackle}\n", "trajectory.order"},
      {"trajectory: {kind: waypoints, points_m: [[0,0,10],[1,0,10]], times_s: [0, 1], yaw: given}\n", "trajectory.yaw"},
      {"trajectory: {kind: lissajous, centre_m: [0,0,10], amplitude_m: [1,1,0], frequency_hz: [1,-1,0], duration_s: 3}\n",
       "trajectory.frequency_hz"},
      {"trajectory: {kind: lissajous, centre_m: [0,0,10], amplitude_m: [1,1,0], frequency_hz: [1,1,0], duration_s: 3, ramp_s: 4}\n",
       "trajectory.ramp_s"},
      {"trajectory: {kind: lissajous, centre_m: [0,0,10], amplitude_m: [1,1,0], frequency_hz: [1,1,0], duration_s: 3, "
       "speed_profile: step}\n",
       "trajectory.speed_profile: applies to the leg kinds only"},
      {"trajectory: {kind: waypoints, points_m: [[0,0,10],[1,0,10]], times_s: [0, 1], yaw: tangent, yaw_deg: 30}\n",
       "trajectory.yaw_deg: this waypoints has its own yaw"},
      {"trajectory: {kind: samples, file: p.csv, smoothing: {lambda_s3: -1}}\n", "trajectory.smoothing.lambda_s3"},
      {"trajectory: {kind: samples, file: p.csv, smoothing: {lambda_s3: .nan}}\n", "trajectory.smoothing.lambda_s3"},
      {"trajectory: {kind: samples, file: p.csv, smoothing: {lambda: 1}}\n", "trajectory.smoothing.lambda"},
      {"trajectory: {kind: samples, file: p.csv, smoothing: {}}\n", "trajectory.smoothing.lambda_s3"},
      {"trajectory: {kind: samples, file: p.csv, smoothing: 0.1}\n", "trajectory.smoothing"},
      {"trajectory: {kind: samples, file: pv.csv, smoothing: {lambda_s3: 1}}\n",
       "trajectory.smoothing: applies to a file of positions only"},
  };
  writeText(d / "p.csv", "t,x,y,z\n0,0,0,10\n1,1,0,10\n2,3,0,10\n");
  writeText(d / "pv.csv", "t,x,y,z,vx,vy,vz\n0,0,0,10,0,0,0\n1,1,0,10,1,0,0\n");
  int i = 0;
  for (const auto& c : cases) {
    const fs::path yaml = d / ("k" + std::to_string(i++) + ".yaml");
    writeText(yaml, c.first);
    try {
      loadTrajectoryFile(yaml);
      ADD_FAILURE() << "accepted: " << c.first;
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(yaml.filename().string() + ":1:"), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.second), std::string::npos) << msg;
    }
  }
}

// ---- Feasibility --------------------------------------------------------------------------------

TEST(TrajectoryCheck, FlagsAMinimumSnapWhoseTiltExceedsTheLimit) {
  const fs::path d = freshDir("check");
  // 20 m in 2 s rest to rest: peak acceleration 35 / 8 * 20 ... about 17 m/s^2, tilt above 60 deg.
  writeText(d / "fast.yaml", "kind: waypoints\npoints_m: [[0, 0, 10], [20, 0, 10]]\ntimes_s: [0, 2]\n");
  writeText(d / "slow.yaml", "kind: waypoints\npoints_m: [[0, 0, 10], [20, 0, 10]]\ntimes_s: [0, 12]\n");
  ConfigMap root(loadYamlFile((d / "fast.yaml").string()), (d / "fast.yaml").string(), "");
  const auto fast = loadTrajectory(root);
  const VehicleParams v = test::defaultVehicle();
  const FeasibilityReport r = checkFeasibility(*fast, v);
  EXPECT_FALSE(r.feasible());
  EXPECT_NE(r.firstViolation().find("tilt"), std::string::npos) << r.firstViolation();
  const std::string veh = test::sourcePath("scenarios/vehicles/y6_default.yaml");
  std::string out;
  EXPECT_EQ(runY6sim("trajectory check " + (d / "fast.yaml").string() + " --vehicle " + veh, &out), 1) << out;
  EXPECT_NE(out.find("EXCEEDED"), std::string::npos) << out;
  EXPECT_EQ(runY6sim("trajectory check " + (d / "slow.yaml").string() + " --vehicle " + veh, &out), 0) << out;
  // validate accepts a scenario with the infeasible reference, with a warning.
  writeText(d / "scen.yaml", "include: [" + test::sourcePath("scenarios/vehicles/y6_default.yaml") + ", " +
                                 test::sourcePath("scenarios/controllers/paper_gains.yaml") + "]\n" +
                                 "trajectory: {kind: waypoints, points_m: [[0, 0, 10], [20, 0, 10]], times_s: [0, 2]}\n");
  EXPECT_EQ(runY6sim("validate " + (d / "scen.yaml").string(), &out), 0) << out;
  EXPECT_NE(out.find("warning: trajectory: tilt"), std::string::npos) << out;
}

TEST(TrajectoryCheck, PaperScenariosAreFeasible) {
  for (const char* s : {"scenarios/zigzag_line.yaml", "scenarios/zigzag.yaml", "scenarios/circle.yaml", "scenarios/circle_5m.yaml"}) {
    const Scenario sc = loadScenario(test::sourcePath(s));
    const FeasibilityReport r = checkFeasibility(*sc.setup.trajectory, sc.setup.vehicle);
    EXPECT_TRUE(r.feasible()) << s << ": " << r.firstViolation();
  }
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

/// RMS over 12-30 s of columns of a run's time series, by header name.
std::vector<double> seriesRms(const std::string& csv, const std::vector<std::string>& columns) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  std::vector<int> idx;
  for (const auto& c : columns) idx.push_back(static_cast<int>(std::find(header.begin(), header.end(), c) - header.begin()));
  std::vector<double> sum(columns.size(), 0.0);
  int n = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::atof(c.c_str()));
    if (v[0] < 12.0 || v[0] > 30.0) continue;
    for (std::size_t k = 0; k < idx.size(); ++k) sum[k] += v.at(idx[k]) * v.at(idx[k]);
    ++n;
  }
  for (double& s : sum) s = std::sqrt(s / std::max(n, 1));
  return sum;
}

TEST(Se3JerkFeedforward, TracksTheCommandedAttitudeCloserOnAFigureEight) {
  // Calm air, ideal GPS, truth estimate: only the attitude loop differs between the two flights.
  // With omega_c from the reference jerk the attitude error e_R falls (measured 0.057 -> 0.010 rad
  // RMS); the position error does not (docs/controllers.md, "se3").
  const fs::path d = freshDir("se3ff");
  const std::string common = "run " + test::sourcePath("scenarios/trajectories/figure8.yaml") +
                             " --controller se3 --seed 1 --set wind.speed_m_s=0 --set wind.turbulence_w20_m_s=0"
                             " --set gps.preset=ideal --set estimator.mode=truth";
  std::vector<std::vector<double>> rms;
  for (const char* ff : {"false", "true"}) {
    const fs::path out = d / ff;
    ASSERT_EQ(runY6sim(common + " --set se3.jerk_feedforward=" + ff + " --out " + out.string()), 0) << ff;
    rms.push_back(seriesRms((out / "figure8" / "se3_seed1.csv").string(), {"e_R_x", "e_R_y"}));
  }
  const double off = std::hypot(rms[0][0], rms[0][1]), on = std::hypot(rms[1][0], rms[1][1]);
  EXPECT_LT(on, 0.5 * off) << "e_R RMS off " << off << ", on " << on;
}

// Why the position error rises with the option (docs/controllers.md, "se3"): the drag se3 does not
// model, which the attitude lag without the option offsets. Without drag (calm air, ideal GPS,
// truth estimate) the feed-forward brings the figure-8's mean error from 0.216 m to 0.015 m
// (measured, seed 1); with the default drag it rises (0.188 -> 0.303 m).
TEST(Se3JerkFeedforward, ImprovesThePositionOfAVehicleWithoutDrag) {
  const std::vector<ConfigOverride> calm = {{"wind.speed_m_s", "0"},          {"wind.turbulence_w20_m_s", "0"},
                                            {"gps.preset", "ideal"},          {"estimator.mode", "truth"},
                                            {"vehicle.drag.rotor_drag", "0"}, {"vehicle.drag.body_cd_area_m2", "0"}};
  double euclid[2][2];  // [drag][feed-forward]
  for (int drag = 0; drag < 2; ++drag) {
    for (int ff = 0; ff < 2; ++ff) {
      std::vector<ConfigOverride> o(calm.begin(), calm.end() - (drag ? 2 : 0));
      o.push_back({"se3.jerk_feedforward", ff ? "true" : "false"});
      const Scenario sc = loadScenario(test::sourcePath("scenarios/trajectories/figure8.yaml"), o);
      const RunRecord r = runAndMeasure(sc, "se3", 1);
      ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
      euclid[drag][ff] = r.metrics.front().m["euclidean"];
    }
  }
  EXPECT_LT(euclid[0][1], 0.1 * euclid[0][0]) << "without drag: off " << euclid[0][0] << ", on " << euclid[0][1];
  EXPECT_GT(euclid[1][1], euclid[1][0]) << "with drag: off " << euclid[1][0] << ", on " << euclid[1][1];
}

}  // namespace
}  // namespace y6sim
