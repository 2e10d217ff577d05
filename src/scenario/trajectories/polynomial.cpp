// polynomial: the Crazyflie / crazyswarm piecewise-polynomial CSV, read as it is: a header, then
// one row per piece `duration, x^0..x^7, y^0..y^7, z^0..z^7, yaw^0..yaw^7` (s; m, rad and their
// coefficients in the piece's own time t in seconds, p(t) = sum_k c_k t^k)
// (docs/trajectories.md, "polynomial").
#include <algorithm>
#include <cctype>
#include <cmath>

#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/scenario/csv_table.hpp"
#include "y6sim/scenario/min_snap.hpp"

namespace y6sim {
namespace {

constexpr std::size_t kMaxPieces = 10000;
constexpr int kCoefficients = 8;  // degree 7

std::vector<std::string> expectedHeader() {
  std::vector<std::string> h{"duration"};
  for (const char* axis : {"x", "y", "z", "yaw"}) {
    for (int k = 0; k < kCoefficients; ++k) h.push_back(std::string(axis) + "^" + std::to_string(k));
  }
  return h;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void readPolynomial(ConfigMap& m, const KindReadContext& ctx, TrajectoryElement& e) {
  const std::string path = readFilePath(m, "file");
  const std::string what = "Duration,x^0..x^7,y^0..y^7,z^0..z^7,yaw^0..yaw^7";
  const CsvTable t = readCsvTable(path, kMaxPieces, what);
  const std::vector<std::string> want = expectedHeader();
  for (std::size_t i = 0; i < std::max(want.size(), t.header.size()); ++i) {
    const std::string got = i < t.header.size() ? t.header[i] : "(none)";
    if (i >= want.size() || lower(got) != want[i]) {
      throw ConfigError(path + ":1: column " + std::to_string(i + 1) + " must be '" + (i < want.size() ? want[i] : "(none)") +
                        "' (" + what + "), got '" + got + "'");
    }
  }
  std::optional<Eigen::Vector3d> origin;
  if (m.has("origin_m") || !ctx.in_sequence) origin = m.vec3("origin_m", Eigen::Vector3d::Zero());
  std::vector<double> durations;
  std::vector<PiecewisePolynomial::Coefficients> coeffs;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::vector<double>& row = t.rows[r];
    const double d = row[0];
    if (!(d > 0.0)) throw ConfigError(t.where(r) + ":1: the duration must be positive, got " + numberText(d));
    // Normalised time tau = t / T: the coefficient of tau^k is c_k T^k.
    PiecewisePolynomial::Coefficients c(4, kCoefficients);
    for (int axis = 0; axis < 4; ++axis) {
      for (int k = 0; k < kCoefficients; ++k) c(axis, k) = row[1 + axis * kCoefficients + k] * std::pow(d, k);
    }
    if (!c.allFinite()) throw ConfigError(t.where(r) + ": the coefficients times duration^k overflow, got duration " + numberText(d));
    if (origin) c.block(0, 0, 3, 1) += *origin;
    durations.push_back(d);
    coeffs.push_back(c);
  }
  const std::string yaw = m.choice("yaw", {"given", "tangent", "fixed"}, "given");
  CurveSpec c;
  c.kind = "polynomial";
  c.start_key = origin ? "origin_m" : "file";
  c.relative = !origin;
  c.own_yaw = yaw != "fixed";
  c.curve = makePolynomialCurve(PiecewisePolynomial(std::move(durations), std::move(coeffs)),
                                yaw == "given" ? CurveYaw::kGiven : yaw == "tangent" ? CurveYaw::kTangent : CurveYaw::kFixed);
  e.spec = c;
}

}  // namespace

namespace registered_trajectories {
const TrajectoryKindSpec& polynomial() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "polynomial";
    s.summary = "Crazyflie / crazyswarm piecewise 7th-degree polynomials (CSV), read as they are";
    s.order = 80;
    s.read = readPolynomial;
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
