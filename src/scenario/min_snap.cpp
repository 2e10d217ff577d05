#include "y6sim/scenario/min_snap.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "y6sim/model/number_format.hpp"

namespace y6sim {
namespace {

/// k! / (k - n)!: the factor of tau^(k - n) in the n-th derivative of tau^k.
double fallingFactorial(int k, int n) {
  double f = 1.0;
  for (int i = 0; i < n; ++i) f *= static_cast<double>(k - i);
  return f;
}

/// Row vector of the n-th derivative (in tau) of [1, tau, ..., tau^(nc-1)] at tau.
Eigen::RowVectorXd derivativeRow(int nc, double tau, int n) {
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(nc);
  for (int k = n; k < nc; ++k) row[k] = fallingFactorial(k, n) * std::pow(tau, k - n);
  return row;
}

/// int_0^1 (d^r/dtau^r p)^2 dtau = c^T Qhat c for p = sum c_k tau^k.
Eigen::MatrixXd costMatrix(int nc, int r) {
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(nc, nc);
  for (int k = r; k < nc; ++k) {
    for (int l = r; l < nc; ++l) q(k, l) = fallingFactorial(k, r) * fallingFactorial(l, r) / (k + l - 2 * r + 1);
  }
  return q;
}

void checkProblem(const MinimumDerivativeProblem& pr) {
  if (pr.points_W.size() < 2) throw std::invalid_argument("a minimum-derivative fit needs at least 2 waypoints");
  if (pr.durations_s.size() + 1 != pr.points_W.size()) {
    throw std::invalid_argument("expected one piece time per pair of waypoints (" + std::to_string(pr.points_W.size() - 1) +
                                "), got " + std::to_string(pr.durations_s.size()));
  }
  if (!pr.yaw_rad.empty() && pr.yaw_rad.size() != pr.points_W.size()) {
    throw std::invalid_argument("expected one yaw per waypoint");
  }
  for (std::size_t i = 0; i < pr.points_W.size(); ++i) {
    if (!pr.points_W[i].allFinite()) throw std::invalid_argument("waypoint " + std::to_string(i) + " is not finite");
    if (!pr.yaw_rad.empty() && !std::isfinite(pr.yaw_rad[i])) throw std::invalid_argument("yaw " + std::to_string(i) + " is not finite");
  }
  for (std::size_t i = 0; i < pr.durations_s.size(); ++i) {
    const double t = pr.durations_s[i];
    if (!(t > 0.0) || !std::isfinite(t)) {
      throw std::invalid_argument("piece " + std::to_string(i) + " time must be positive and finite, got " + numberText(t));
    }
  }
  if (!pr.v_start_W.allFinite() || !pr.v_end_W.allFinite()) throw std::invalid_argument("end velocities must be finite");
}

/// The triplets of 2Q and A, and b (rows of A), for one problem (see the header).
struct Assembled {
  int n = 0, m = 0;
  std::vector<Eigen::Triplet<double>> q, a;  ///< Q (the cost, not 2Q) and A
  Eigen::MatrixXd b;
};

Assembled assemble(const MinimumDerivativeProblem& pr) {
  checkProblem(pr);
  const int r = static_cast<int>(pr.order);
  const int nc = 2 * r;
  const int pieces = static_cast<int>(pr.durations_s.size());
  Assembled s;
  s.n = nc * pieces;
  // Cost of piece i: T_i^(1 - 2r) c^T Qhat c; every piece is scaled by T_ref^(2r - 1) (T_ref the mean
  // time) so that the entries stay near 1 whatever the units of time.
  double t_ref = 0.0;
  for (double t : pr.durations_s) t_ref += t / pieces;
  const Eigen::MatrixXd qhat = costMatrix(nc, r);
  for (int i = 0; i < pieces; ++i) {
    const double w = std::pow(t_ref / pr.durations_s[i], 2 * r - 1);
    for (int k = 0; k < nc; ++k) {
      for (int l = 0; l < nc; ++l) {
        if (qhat(k, l) != 0.0) s.q.emplace_back(i * nc + k, i * nc + l, w * qhat(k, l));
      }
    }
  }
  std::vector<Eigen::Vector4d> rhs;
  auto addRow = [&](int piece, const Eigen::RowVectorXd& row, double scale, const Eigen::Vector4d& value) {
    const int m = static_cast<int>(rhs.size());
    for (int k = 0; k < nc; ++k) {
      if (row[k] != 0.0) s.a.emplace_back(m, piece * nc + k, scale * row[k]);
    }
    rhs.push_back(value);
  };
  auto waypoint = [&](std::size_t i) {
    Eigen::Vector4d v;
    v << pr.points_W[i], pr.yaw_rad.empty() ? 0.0 : pr.yaw_rad[i];
    return v;
  };
  const Eigen::RowVectorXd at0 = derivativeRow(nc, 0.0, 0), at1 = derivativeRow(nc, 1.0, 0);
  for (int i = 0; i < pieces; ++i) {
    addRow(i, at0, 1.0, waypoint(i));
    addRow(i, at1, 1.0, waypoint(i + 1));
  }
  // Continuity of derivatives 1..r at each join, in piece i's time scale:
  // D_n(1) c_i - (T_i / T_{i+1})^n D_n(0) c_{i+1} = 0 (the equation in t times T_i^n).
  for (int i = 0; i + 1 < pieces; ++i) {
    for (int n = 1; n <= r; ++n) {
      const int m = static_cast<int>(rhs.size());
      const Eigen::RowVectorXd left = derivativeRow(nc, 1.0, n), right = derivativeRow(nc, 0.0, n);
      const double ratio = std::pow(pr.durations_s[i] / pr.durations_s[i + 1], n);
      for (int k = 0; k < nc; ++k) {
        if (left[k] != 0.0) s.a.emplace_back(m, i * nc + k, left[k]);
        if (right[k] != 0.0) s.a.emplace_back(m, (i + 1) * nc + k, -ratio * right[k]);
      }
      rhs.push_back(Eigen::Vector4d::Zero());
    }
  }
  // Derivatives 1..r-1 at the two ends (in tau: the value in t times T^n).
  for (int n = 1; n < r; ++n) {
    Eigen::Vector4d v0 = Eigen::Vector4d::Zero(), v1 = Eigen::Vector4d::Zero();
    if (n == 1) {
      v0.head<3>() = pr.v_start_W * pr.durations_s.front();
      v1.head<3>() = pr.v_end_W * pr.durations_s.back();
    }
    addRow(0, derivativeRow(nc, 0.0, n), 1.0, v0);
    addRow(pieces - 1, derivativeRow(nc, 1.0, n), 1.0, v1);
  }
  s.m = static_cast<int>(rhs.size());
  s.b.resize(s.m, 4);
  for (int i = 0; i < s.m; ++i) s.b.row(i) = rhs[i].transpose();
  return s;
}

/// |d^n/dt^n of x, y, z| on piece i at tau.
double normOn(const PiecewisePolynomial& p, std::size_t i, double tau, int n) {
  Eigen::Vector3d v;
  for (int row = 0; row < 3; ++row) v[row] = p.valueOn(i, row, tau, n);
  return v.norm();
}

/// Largest |d^n x / dt^n| over the polynomial and its time.
std::pair<double, double> peakOf(const PiecewisePolynomial& p, int n) {
  double best = -1.0, best_t = 0.0;
  const std::vector<double> br = p.breaks_s();
  const int samples = 64;
  for (std::size_t i = 0; i < p.pieces(); ++i) {
    int jbest = 0;
    double vbest = -1.0;
    for (int j = 0; j <= samples; ++j) {
      const double v = normOn(p, i, static_cast<double>(j) / samples, n);
      if (v > vbest) vbest = v, jbest = j;
    }
    // Golden-section search for the maximum between the neighbouring samples.
    double lo = std::max(0.0, (jbest - 1.0) / samples), hi = std::min(1.0, (jbest + 1.0) / samples);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = normOn(p, i, x1, n), f2 = normOn(p, i, x2, n);
    for (int it = 0; it < 60; ++it) {
      if (f1 > f2) {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = normOn(p, i, x1, n);
      } else {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = normOn(p, i, x2, n);
      }
    }
    double tau = 0.5 * (lo + hi), v = normOn(p, i, tau, n);
    if (vbest > v) v = vbest, tau = static_cast<double>(jbest) / samples;
    if (v > best) best = v, best_t = br[i] + tau * p.durations_s()[i];
  }
  return {best, best_t};
}

class PolynomialCurve final : public TrajectoryCurve {
 public:
  PolynomialCurve(PiecewisePolynomial p, CurveYaw yaw) : p_(std::move(p)), yaw_(yaw) {
    if (yaw_ == CurveYaw::kTangent) {
      // The fallbacks at rest: the heading where the horizontal speed first exceeds the threshold
      // after the start, and where it last does before the end (searched in steps of 1e-4 of the
      // duration, then bisected), so that the yaw is continuous where the curve starts moving.
      const double d = p_.duration_s();
      start_yaw_ = end_yaw_ = 0.0;
      const auto moving = [&](double t) { return raw(t).v_W.head<2>().norm() > kTangentMinSpeed_m_s; };
      const auto edge = [&](double still, double moves) {
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (still + moves);
          (moving(mid) ? moves : still) = mid;
        }
        return tangentYaw(raw(moves), 0.0);
      };
      for (int k = 0; k <= 10000; ++k) {
        if (moving(d * k / 10000.0)) {
          start_yaw_ = k == 0 ? tangentYaw(raw(0.0), 0.0) : edge(d * (k - 1) / 10000.0, d * k / 10000.0);
          break;
        }
      }
      for (int k = 10000; k >= 0; --k) {
        if (moving(d * k / 10000.0)) {
          end_yaw_ = k == 10000 ? tangentYaw(raw(d), 0.0) : edge(d * (k + 1) / 10000.0, d * k / 10000.0);
          break;
        }
      }
    }
  }
  double duration_s() const override { return p_.duration_s(); }
  std::vector<double> breaks_s() const override { return p_.breaks_s(); }
  ReferenceSample at(double tau_s) const override {
    ReferenceSample r = raw(tau_s);
    switch (yaw_) {
      case CurveYaw::kGiven: r.yaw_rad = p_.value(3, tau_s, 0); break;
      case CurveYaw::kTangent: r.yaw_rad = tangentYaw(r, tau_s < 0.5 * p_.duration_s() ? start_yaw_ : end_yaw_); break;
      case CurveYaw::kFixed: r.yaw_rad = 0.0; break;
    }
    return r;
  }

 private:
  ReferenceSample raw(double t) const {
    ReferenceSample r;
    r.p_W = p_.vector(t, 0);
    r.v_W = p_.vector(t, 1);
    r.a_W = p_.vector(t, 2);
    r.j_W = p_.vector(t, 3);
    return r;
  }
  PiecewisePolynomial p_;
  CurveYaw yaw_;
  double start_yaw_ = 0.0, end_yaw_ = 0.0;
};

}  // namespace

PiecewisePolynomial::PiecewisePolynomial(std::vector<double> durations_s, std::vector<Coefficients> coefficients)
    : durations_(std::move(durations_s)), coeffs_(std::move(coefficients)) {
  if (durations_.empty() || durations_.size() != coeffs_.size()) {
    throw std::invalid_argument("a piecewise polynomial needs one coefficient block per piece, and at least one piece");
  }
  double t = 0.0;
  for (double d : durations_) {
    if (!(d > 0.0) || !std::isfinite(d)) throw std::invalid_argument("piece durations must be positive, got " + numberText(d));
    starts_.push_back(t);
    t += d;
  }
}

std::vector<double> PiecewisePolynomial::breaks_s() const {
  std::vector<double> b = starts_;
  b.push_back(duration_s());
  return b;
}

double PiecewisePolynomial::valueOn(std::size_t i, int row, double tau, int n) const {
  const Coefficients& c = coeffs_[i];
  double v = 0.0;
  for (int k = static_cast<int>(c.cols()) - 1; k >= n; --k) v = v * tau + fallingFactorial(k, n) * c(row, k);
  return v / std::pow(durations_[i], n);
}

double PiecewisePolynomial::value(int row, double t_s, int n) const {
  const double t = std::clamp(t_s, 0.0, duration_s());
  std::size_t i = static_cast<std::size_t>(std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin());
  i = i == 0 ? 0 : i - 1;
  const double tau = std::clamp((t - starts_[i]) / durations_[i], 0.0, 1.0);
  return valueOn(i, row, tau, n);
}

Eigen::Vector3d PiecewisePolynomial::vector(double t_s, int n) const {
  return {value(0, t_s, n), value(1, t_s, n), value(2, t_s, n)};
}

MinimumDerivativeSystem minimumDerivativeSystem(const MinimumDerivativeProblem& problem) {
  const Assembled s = assemble(problem);
  MinimumDerivativeSystem out;
  Eigen::SparseMatrix<double> q(s.n, s.n), a(s.m, s.n);
  q.setFromTriplets(s.q.begin(), s.q.end());
  a.setFromTriplets(s.a.begin(), s.a.end());
  out.Q = Eigen::MatrixXd(q);
  out.A = Eigen::MatrixXd(a);
  out.b = s.b;
  return out;
}

PiecewisePolynomial minimumDerivativeFit(const MinimumDerivativeProblem& problem) {
  const Assembled s = assemble(problem);
  const int size = s.n + s.m;
  std::vector<Eigen::Triplet<double>> kkt;
  kkt.reserve(s.q.size() + 2 * s.a.size());
  for (const auto& t : s.q) kkt.emplace_back(t.row(), t.col(), 2.0 * t.value());
  for (const auto& t : s.a) {
    kkt.emplace_back(s.n + t.row(), t.col(), t.value());
    kkt.emplace_back(t.col(), s.n + t.row(), t.value());
  }
  Eigen::SparseMatrix<double> k(size, size);
  k.setFromTriplets(kkt.begin(), kkt.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.analyzePattern(k);
  lu.factorize(k);
  if (lu.info() != Eigen::Success) throw std::invalid_argument("the minimum-derivative system is singular: " + lu.lastErrorMessage());
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, 4);
  rhs.bottomRows(s.m) = s.b;
  Eigen::MatrixXd x = lu.solve(rhs);
  x += lu.solve(Eigen::MatrixXd(rhs - k * x));  // one step of iterative refinement
  if (!x.allFinite()) throw std::invalid_argument("the minimum-derivative system gave a non-finite solution");
  const int nc = 2 * static_cast<int>(problem.order);
  std::vector<PiecewisePolynomial::Coefficients> coeffs;
  for (std::size_t i = 0; i < problem.durations_s.size(); ++i) {
    coeffs.push_back(x.block(static_cast<Eigen::Index>(i) * nc, 0, nc, 4).transpose());
  }
  return PiecewisePolynomial(problem.durations_s, std::move(coeffs));
}

double minimumDerivativeCost(const PiecewisePolynomial& p, int row, MinimumDerivative order) {
  const int r = static_cast<int>(order);
  double cost = 0.0;
  for (std::size_t i = 0; i < p.pieces(); ++i) {
    const Eigen::RowVectorXd c = p.coefficients()[i].row(row);
    const Eigen::MatrixXd q = costMatrix(static_cast<int>(c.size()), r);
    cost += std::pow(p.durations_s()[i], 1 - 2 * r) * (c * q * c.transpose())(0, 0);
  }
  return cost;
}

PolynomialPeaks polynomialPeaks(const PiecewisePolynomial& p) {
  PolynomialPeaks out;
  std::tie(out.speed_m_s, out.speed_t_s) = peakOf(p, 1);
  std::tie(out.accel_m_s2, out.accel_t_s) = peakOf(p, 2);
  return out;
}

std::vector<double> timesFromLimits(MinimumDerivativeProblem problem, double v_max, double a_max) {
  if (!(v_max > 0.0) || !(a_max > 0.0) || !std::isfinite(v_max) || !std::isfinite(a_max)) {
    throw std::invalid_argument("max_speed_m_s and max_accel_m_s2 must be positive");
  }
  problem.durations_s.clear();
  for (std::size_t i = 0; i + 1 < problem.points_W.size(); ++i) {
    // Rest-to-rest trapezoid (or triangle) over the straight distance at the two limits.
    const double d = (problem.points_W[i + 1] - problem.points_W[i]).norm();
    const double t = d >= v_max * v_max / a_max ? d / v_max + v_max / a_max : 2.0 * std::sqrt(d / a_max);
    problem.durations_s.push_back(std::max(t, 1e-3));
  }
  for (int it = 0; it < 40; ++it) {
    const PolynomialPeaks pk = polynomialPeaks(minimumDerivativeFit(problem));
    const double ratio = std::max(pk.speed_m_s / v_max, std::sqrt(pk.accel_m_s2 / a_max));
    if (ratio >= 0.99 && ratio <= 1.0) return problem.durations_s;
    // Uniform scaling by k divides the speed by k and the acceleration by k^2 (exact for
    // rest-to-rest ends; given end velocities make it approximate, hence the iteration).
    const double k = ratio / 0.995;
    for (double& t : problem.durations_s) t *= k;
  }
  throw std::invalid_argument("times: from_limits did not converge (the end velocities may exceed max_speed_m_s)");
}

double tangentYaw(const ReferenceSample& r, double fallback) {
  if (r.v_W.head<2>().norm() > kTangentMinSpeed_m_s) return std::atan2(r.v_W.y(), r.v_W.x());
  return fallback;
}

std::shared_ptr<const TrajectoryCurve> makePolynomialCurve(PiecewisePolynomial p, CurveYaw yaw) {
  return std::make_shared<PolynomialCurve>(std::move(p), yaw);
}

}  // namespace y6sim
