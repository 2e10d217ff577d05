// waypoints: a minimum-snap (or -jerk, -acceleration) polynomial through points given inline or
// in a CSV file `x,y,z[,yaw][,t]`, with piece times given or chosen from speed and acceleration
// limits, and yaw given, along the tangent or fixed (docs/trajectories.md, "waypoints";
// the solver: scenario/min_snap.hpp).
#include <cmath>
#include <stdexcept>

#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/model/units.hpp"
#include "y6sim/scenario/csv_table.hpp"
#include "y6sim/scenario/min_snap.hpp"

namespace y6sim {
namespace {

constexpr std::size_t kMaxWaypoints = 10000;

/// Makes consecutive yaws differ by at most pi (the fit then turns the short way).
void unwrap(std::vector<double>& yaw) {
  for (std::size_t i = 1; i < yaw.size(); ++i) {
    while (yaw[i] - yaw[i - 1] > M_PI) yaw[i] -= 2.0 * M_PI;
    while (yaw[i] - yaw[i - 1] < -M_PI) yaw[i] += 2.0 * M_PI;
  }
}

void readWaypoints(ConfigMap& m, const KindReadContext&, TrajectoryElement& e) {
  MinimumDerivativeProblem pr;
  std::vector<double> times;  // arrival time at each point (s), when given
  std::string source_key;
  if (m.has("points_m") == m.has("file")) m.fail(m.has("file") ? "file" : "points_m", "give either points_m or file, not both and not neither");
  std::vector<int> lines;  // file lines of the points (file only)
  std::string path;
  if (m.has("points_m")) {
    source_key = "points_m";
    const YAML::Node list = m.peek("points_m");
    if (list.IsSequence() && list.size() > kMaxWaypoints) {
      m.fail("points_m", "at most " + std::to_string(kMaxWaypoints) + " waypoints", "a list of " + std::to_string(list.size()));
    }
    pr.points_W = readPoints(m, "points_m", 2);
    if (m.has("yaws_deg")) {
      pr.yaw_rad = m.numbers("yaws_deg", 1);
      if (pr.yaw_rad.size() != pr.points_W.size()) {
        m.fail("yaws_deg", "expected one yaw per point (" + std::to_string(pr.points_W.size()) + ")",
               "a list of " + std::to_string(pr.yaw_rad.size()));
      }
      for (double& y : pr.yaw_rad) y *= kDegToRad;
    }
    if (m.has("times_s")) times = m.numbers("times_s", 1);
    if (!times.empty() && times.size() != pr.points_W.size()) {
      m.fail("times_s", "expected one arrival time per point (" + std::to_string(pr.points_W.size()) + ")",
             "a list of " + std::to_string(times.size()));
    }
  } else {
    source_key = "file";
    path = readFilePath(m, "file");
    const std::string what = "x,y,z[,yaw][,t]: m, rad, s";
    // The file's own errors are located in it (file:line[:column]).
    const CsvTable t = readCsvTable(path, kMaxWaypoints, what);
    checkCsvColumns(t, {"x", "y", "z", "yaw", "t"}, {"x", "y", "z"}, what);
    if (t.rows.size() < 2) throw ConfigError(t.where(0) + ": expected at least 2 waypoints, got 1");
    const int cx = t.column("x"), cy = t.column("y"), cz = t.column("z"), cyaw = t.column("yaw"), ct = t.column("t");
    for (const auto& row : t.rows) {
      pr.points_W.emplace_back(row[cx], row[cy], row[cz]);
      if (cyaw >= 0) pr.yaw_rad.push_back(row[cyaw]);
      if (ct >= 0) times.push_back(row[ct]);
    }
    lines = t.lines;
  }
  auto failPoint = [&](std::size_t i, const std::string& what, const std::string& got) {
    if (lines.empty()) m.fail(source_key, what + " (point " + std::to_string(i) + ")", got);
    throw ConfigError(path + ":" + std::to_string(lines[i]) + ": " + what + ", got " + got);
  };
  for (std::size_t i = 0; i + 1 < pr.points_W.size(); ++i) {
    if ((pr.points_W[i + 1] - pr.points_W[i]).norm() <= kTrajectoryJoinTolerance_m) {
      failPoint(i + 1, "consecutive waypoints coincide", pointText(pr.points_W[i + 1]));
    }
  }
  if (!times.empty()) {
    if (times[0] != 0.0) failPoint(0, "the first arrival time must be 0", numberText(times[0]) + " s");
    for (std::size_t i = 1; i < times.size(); ++i) {
      if (!(times[i] > times[i - 1])) {
        failPoint(i, "times must increase strictly", numberText(times[i]) + " s after " + numberText(times[i - 1]) + " s");
      }
    }
  }
  const std::string order = m.choice("order", {"snap", "jerk", "acceleration"}, "snap");
  pr.order = order == "snap" ? MinimumDerivative::kSnap : order == "jerk" ? MinimumDerivative::kJerk : MinimumDerivative::kAcceleration;
  const std::string timing = m.choice("times", {"given", "from_limits"}, times.empty() ? "from_limits" : "given");
  const std::string yaw = m.choice("yaw", {"given", "tangent", "fixed"}, pr.yaw_rad.empty() ? "fixed" : "given");
  if (yaw == "given" && pr.yaw_rad.empty()) m.fail("yaw", "given needs a yaw per point (yaws_deg, or a yaw column)", yaw);
  if (yaw != "given" && !pr.yaw_rad.empty()) {
    m.fail("yaw", "the points carry yaws, which yaw: " + yaw + " would ignore; use yaw: given or drop them", yaw);
  }
  unwrap(pr.yaw_rad);
  pr.v_start_W = m.vec3("start_velocity_m_s", Eigen::Vector3d::Zero());
  pr.v_end_W = m.vec3("end_velocity_m_s", Eigen::Vector3d::Zero());
  if (timing == "given") {
    if (times.empty()) m.fail("times", "given needs an arrival time per point (times_s, or a t column)", timing);
    if (m.has("max_speed_m_s") || m.has("max_accel_m_s2")) {
      m.fail(m.has("max_speed_m_s") ? "max_speed_m_s" : "max_accel_m_s2", "is used only with times: from_limits");
    }
    for (std::size_t i = 1; i < times.size(); ++i) pr.durations_s.push_back(times[i] - times[i - 1]);
  } else {
    if (!times.empty()) m.fail("times", "from_limits chooses the times, but the points carry times; use times: given", timing);
    const double v_max = m.positive("max_speed_m_s");
    const double a_max = m.positive("max_accel_m_s2");
    try {
      pr.durations_s = timesFromLimits(pr, v_max, a_max);
    } catch (const std::invalid_argument& err) {
      m.fail("times", err.what(), timing);
    }
  }
  CurveSpec c;
  c.kind = "waypoints";
  c.start_key = source_key;
  c.own_yaw = yaw != "fixed";
  try {
    c.curve = makePolynomialCurve(minimumDerivativeFit(pr), yaw == "given" ? CurveYaw::kGiven
                                                            : yaw == "tangent" ? CurveYaw::kTangent
                                                                               : CurveYaw::kFixed);
  } catch (const std::invalid_argument& err) {
    m.fail(source_key, err.what());
  }
  e.spec = c;
}

}  // namespace

namespace registered_trajectories {
const TrajectoryKindSpec& waypoints() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "waypoints";
    s.summary = "minimum-snap (jerk, acceleration) polynomial through points, inline or from x,y,z[,yaw][,t] CSV";
    s.order = 60;
    s.read = readWaypoints;
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
