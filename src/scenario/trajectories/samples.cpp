// samples: a sampled reference from a CSV file `t,x,y,z[,yaw][,vx,vy,vz][,ax,ay,az]` (s, m, rad,
// m/s, m/s^2; the format `y6sim trajectory sample` writes), interpolated between the samples
// (docs/trajectories.md, "samples"):
//   - with velocities and accelerations: quintic Hermite per interval (p, v, a match at both
//     samples: continuous acceleration);
//   - with velocities only: cubic Hermite (continuous velocity);
//   - with positions only: the natural cubic spline, interpolating (default) or smoothing with
//     `smoothing: {lambda_s3: L}` (Reinsch's: minimises sum (y_i - f(t_i))^2 + L int f''^2 dt;
//     continuous acceleration; the derivatives are the spline's).
// The yaw column, when there is one, is unwrapped and interpolated by a natural cubic spline.
// Times must increase strictly; the first row is the element's start (times are shifted by it).
#include <Eigen/Core>
#include <cmath>

#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/scenario/csv_table.hpp"
#include "y6sim/scenario/min_snap.hpp"

namespace y6sim {
namespace {

constexpr std::size_t kMaxSamples = 100000;

/// Second derivatives at the knots of the natural cubic spline through (t_i, y_i) (0 at the ends;
/// the tridiagonal system R m = Q^T y solved by the Thomas algorithm, diagonally dominant).
std::vector<double> naturalSplineCurvatures(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> m(n, 0.0);  // second derivatives
  if (n > 2) {
    std::vector<double> diag(n, 1.0), upper(n, 0.0), rhs(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
      const double lower = h0 / 6.0;
      diag[i] = (h0 + h1) / 3.0;
      upper[i] = h1 / 6.0;
      rhs[i] = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
      // Eliminate the lower diagonal with the previous row.
      const double f = lower / diag[i - 1];
      diag[i] -= f * upper[i - 1];
      rhs[i] -= f * rhs[i - 1];
    }
    for (std::size_t i = n - 2; i >= 1; --i) m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
  }
  return m;
}

/// Slopes at the knots of the cubic spline with values g_i and second derivatives m_i.
std::vector<double> splineSlopes(const std::vector<double>& t, const std::vector<double>& g, const std::vector<double>& m) {
  const std::size_t n = t.size();
  std::vector<double> slope(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    slope[i] = (g[i + 1] - g[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0;
  }
  const double h = t[n - 1] - t[n - 2];
  slope[n - 1] = (g[n - 1] - g[n - 2]) / h + h * (m[n - 2] + 2.0 * m[n - 1]) / 6.0;
  return slope;
}

/// Slopes at the knots of the interpolating natural cubic spline through (t_i, y_i).
std::vector<double> splineSlopes(const std::vector<double>& t, const std::vector<double>& y) {
  return splineSlopes(t, y, naturalSplineCurvatures(t, y));
}

/// The cubic smoothing spline of (t_i, y_i) (Reinsch 1967; Green and Silverman 1994, ch. 2): the
/// natural cubic spline f minimising sum_i (y_i - f(t_i))^2 + lambda int f''(t)^2 dt, lambda > 0.
/// With h_i = t_{i+1} - t_i, Q the n x (n - 2) second-difference matrix (column j: 1/h_{j-1},
/// -1/h_{j-1} - 1/h_j, 1/h_j at rows j - 1, j, j + 1) and R the (n - 2) x (n - 2) tridiagonal
/// matrix (diagonal (h_{j-1} + h_j) / 3, off-diagonal h_j / 6), the interior second derivatives
/// gamma solve (R + lambda Q^T Q) gamma = Q^T y (symmetric positive definite, pentadiagonal:
/// a banded Cholesky factorisation, O(n)), and the values at the knots are g = y - lambda Q gamma.
/// Sets `g` and the second derivatives `m` (0 at both ends). n = 2: the line through both.
void smoothingSpline(const std::vector<double>& t, const std::vector<double>& y, double lambda, std::vector<double>& g,
                     std::vector<double>& m) {
  const std::size_t n = t.size();
  g = y;
  m.assign(n, 0.0);
  if (n < 3) return;
  const std::size_t k = n - 2;  // interior knots 1 .. n - 2, at index j - 1
  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = t[i + 1] - t[i];
  // Column j of Q (knot j = 1 .. n - 2): a at row j - 1, b at row j, c at row j + 1.
  auto a = [&](std::size_t j) { return 1.0 / h[j - 1]; };
  auto c = [&](std::size_t j) { return 1.0 / h[j]; };
  auto b = [&](std::size_t j) { return -a(j) - c(j); };
  // The band of A = R + lambda Q^T Q: d0 on the diagonal, d1 and d2 one and two below it.
  Eigen::VectorXd d0(k), d1 = Eigen::VectorXd::Zero(k), d2 = Eigen::VectorXd::Zero(k), rhs(k);
  for (std::size_t r = 0; r < k; ++r) {
    const std::size_t j = r + 1;
    d0[r] = (h[j - 1] + h[j]) / 3.0 + lambda * (a(j) * a(j) + b(j) * b(j) + c(j) * c(j));
    if (r + 1 < k) d1[r] = h[j] / 6.0 + lambda * (b(j) * a(j + 1) + c(j) * b(j + 1));
    if (r + 2 < k) d2[r] = lambda * c(j) * a(j + 2);
    rhs[r] = (y[j + 1] - y[j]) / h[j] - (y[j] - y[j - 1]) / h[j - 1];
  }
  // Banded Cholesky A = L L^T: l0 the diagonal of L, l1 and l2 one and two below it.
  Eigen::VectorXd l0(k), l1 = Eigen::VectorXd::Zero(k), l2 = Eigen::VectorXd::Zero(k);
  for (std::size_t r = 0; r < k; ++r) {
    double d = d0[r];
    if (r >= 1) d -= l1[r - 1] * l1[r - 1];
    if (r >= 2) d -= l2[r - 2] * l2[r - 2];
    l0[r] = std::sqrt(d);
    if (r + 1 < k) l1[r] = (d1[r] - (r >= 1 ? l2[r - 1] * l1[r - 1] : 0.0)) / l0[r];
    if (r + 2 < k) l2[r] = d2[r] / l0[r];
  }
  Eigen::VectorXd z(k), gamma(k);
  for (std::size_t r = 0; r < k; ++r) {
    double v = rhs[r];
    if (r >= 1) v -= l1[r - 1] * z[r - 1];
    if (r >= 2) v -= l2[r - 2] * z[r - 2];
    z[r] = v / l0[r];
  }
  for (std::size_t r = k; r-- > 0;) {
    double v = z[r];
    if (r + 1 < k) v -= l1[r] * gamma[r + 1];
    if (r + 2 < k) v -= l2[r] * gamma[r + 2];
    gamma[r] = v / l0[r];
  }
  for (std::size_t j = 1; j + 1 < n; ++j) m[j] = gamma[j - 1];
  // g = y - lambda Q gamma; row i of Q gamma: c(i-1) gamma_{i-1} + b(i) gamma_i + a(i+1) gamma_{i+1}.
  for (std::size_t i = 0; i < n; ++i) {
    double q = 0.0;
    if (i >= 2) q += c(i - 1) * m[i - 1];
    if (i >= 1 && i + 1 < n) q += b(i) * m[i];
    if (i + 2 < n) q += a(i + 1) * m[i + 1];
    g[i] = y[i] - lambda * q;
  }
}

/// Coefficients in tau in [0, 1] of the Hermite polynomial with value, first and second
/// derivative (in tau) p0, d0, s0 at 0 and p1, d1, s1 at 1 (degree 5; degree 3 when s0, s1 are
/// not matched: `quintic` false).
void hermite(double p0, double d0, double s0, double p1, double d1, double s1, bool quintic, double* c) {
  if (!quintic) {
    c[0] = p0, c[1] = d0, c[2] = 3.0 * (p1 - p0) - 2.0 * d0 - d1, c[3] = 2.0 * (p0 - p1) + d0 + d1, c[4] = c[5] = 0.0;
    return;
  }
  c[0] = p0, c[1] = d0, c[2] = 0.5 * s0;
  const double a = p1 - p0 - d0 - 0.5 * s0, b = d1 - d0 - s0, e = s1 - s0;
  c[3] = 10.0 * a - 4.0 * b + 0.5 * e;
  c[4] = -15.0 * a + 7.0 * b - e;
  c[5] = 6.0 * a - 3.0 * b + 0.5 * e;
}

void readSamples(ConfigMap& m, const KindReadContext&, TrajectoryElement& e) {
  const std::string path = readFilePath(m, "file");
  double lambda = 0.0;  // s^3; 0: the interpolating spline
  if (m.has("smoothing")) {
    ConfigMap sm = m.map("smoothing");
    lambda = sm.nonNegative("lambda_s3");
    sm.finish();
  }
  const std::string what = "t,x,y,z[,yaw][,vx,vy,vz][,ax,ay,az]: s, m, rad, m/s, m/s^2";
  const CsvTable t = readCsvTable(path, kMaxSamples, what);
  checkCsvColumns(t, {"t", "x", "y", "z", "yaw", "vx", "vy", "vz", "ax", "ay", "az"}, {"t", "x", "y", "z"}, what);
  auto group = [&](const char* a, const char* b, const char* c) {
    const int n = (t.column(a) >= 0) + (t.column(b) >= 0) + (t.column(c) >= 0);
    if (n != 0 && n != 3) {
      throw ConfigError(t.path + ":1: columns " + a + "," + b + "," + c + " come together (" + what + "), got " +
                        std::to_string(n) + " of them");
    }
    return n == 3;
  };
  const bool has_v = group("vx", "vy", "vz"), has_a = group("ax", "ay", "az");
  if (has_v && m.has("smoothing")) {
    m.fail("smoothing", "applies to a file of positions only (the velocities of " + t.path + " are used as given)");
  }
  if (has_a && !has_v) throw ConfigError(t.path + ":1: accelerations need velocities (" + what + ")");
  if (t.rows.size() < 2) throw ConfigError(t.where(0) + ": expected at least 2 samples, got 1");
  const int ct = t.column("t"), cyaw = t.column("yaw");
  const int cp[3] = {t.column("x"), t.column("y"), t.column("z")};
  const int cv[3] = {t.column("vx"), t.column("vy"), t.column("vz")};
  const int ca[3] = {t.column("ax"), t.column("ay"), t.column("az")};
  const std::size_t n = t.rows.size();
  std::vector<double> time(n);
  for (std::size_t i = 0; i < n; ++i) {
    time[i] = t.rows[i][ct] - t.rows[0][ct];
    if (i > 0 && !(t.rows[i][ct] > t.rows[i - 1][ct])) {
      throw ConfigError(t.where(i) + ": t must increase strictly, got " + numberText(t.rows[i][ct]) + " after " +
                        numberText(t.rows[i - 1][ct]));
    }
  }
  // Values and slopes (d/dt) per row x, y, z, yaw; second derivatives for the quintic.
  std::vector<std::vector<double>> val(4, std::vector<double>(n)), vel(4, std::vector<double>(n, 0.0)),
      acc(4, std::vector<double>(n, 0.0));
  for (int r = 0; r < 3; ++r) {
    for (std::size_t i = 0; i < n; ++i) {
      val[r][i] = t.rows[i][cp[r]];
      if (has_v) vel[r][i] = t.rows[i][cv[r]];
      if (has_a) acc[r][i] = t.rows[i][ca[r]];
    }
    if (!has_v && lambda == 0.0) vel[r] = splineSlopes(time, val[r]);
    if (!has_v && lambda > 0.0) {
      std::vector<double> g, curvature;
      smoothingSpline(time, val[r], lambda, g, curvature);
      vel[r] = splineSlopes(time, g, curvature);
      val[r] = std::move(g);
    }
  }
  if (cyaw >= 0) {
    for (std::size_t i = 0; i < n; ++i) {
      double y = t.rows[i][cyaw];
      if (i > 0) {
        while (y - val[3][i - 1] > M_PI) y -= 2.0 * M_PI;
        while (y - val[3][i - 1] < -M_PI) y += 2.0 * M_PI;
      }
      val[3][i] = y;
    }
    vel[3] = splineSlopes(time, val[3]);
  }
  std::vector<double> durations;
  std::vector<PiecewisePolynomial::Coefficients> coeffs;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = time[i + 1] - time[i];
    PiecewisePolynomial::Coefficients c(4, 6);
    for (int r = 0; r < 4; ++r) {
      double k[6];
      hermite(val[r][i], vel[r][i] * h, acc[r][i] * h * h, val[r][i + 1], vel[r][i + 1] * h, acc[r][i + 1] * h * h,
              has_a && r < 3, k);
      for (int j = 0; j < 6; ++j) c(r, j) = k[j];
    }
    durations.push_back(h);
    coeffs.push_back(c);
  }
  CurveSpec c;
  c.kind = "samples";
  c.start_key = "file";
  c.own_yaw = cyaw >= 0;
  c.curve = makePolynomialCurve(PiecewisePolynomial(std::move(durations), std::move(coeffs)),
                                cyaw >= 0 ? CurveYaw::kGiven : CurveYaw::kFixed);
  e.spec = c;
}

}  // namespace

namespace registered_trajectories {
const TrajectoryKindSpec& samples() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "samples";
    s.summary = "a sampled reference from t,x,y,z[,yaw][,vx,vy,vz][,ax,ay,az] CSV, Hermite or spline interpolated (or smoothed)";
    s.order = 70;
    s.read = readSamples;
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
