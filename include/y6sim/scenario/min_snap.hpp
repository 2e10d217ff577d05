// Piecewise polynomials and the minimum-derivative (minimum-snap, -jerk, -acceleration) fit
// through waypoints, for the `waypoints` and `polynomial` trajectory kinds.
//
// A `PiecewisePolynomial` holds, per piece, a duration T (s) and the coefficients of x, y, z and
// yaw in the piece's normalised time tau = t / T in [0, 1] (p(t) = sum_k c_k tau^k; m and rad), so
// that pieces of very different lengths stay well scaled. `minimumDerivativeFit` solves, for given
// waypoints and piece times, min sum_i int ||d^r p_i / dt^r||^2 dt (r = 4 snap, 3 jerk, 2
// acceleration) over polynomials of degree 2r - 1, subject to: each piece starts and ends at its
// waypoints, derivatives 1 .. r continuous at every join, and derivatives 1 .. r - 1 given at the
// two ends (velocity as given, rest by default; the others 0). That is one equality-constrained
// quadratic programme: its KKT system [2Q A^T; A 0] [c; lambda] = [0; b] is one sparse linear
// solve (Eigen's SparseLU), shared by the three axes (and yaw), followed by one step of iterative
// refinement. docs/trajectories.md, "waypoints", states the rules and the choice of times.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/scenario/trajectory.hpp"

namespace y6sim {

/// Derivative whose integral square is minimised.
enum class MinimumDerivative { kAcceleration = 2, kJerk = 3, kSnap = 4 };

class PiecewisePolynomial {
 public:
  /// Coefficients of one piece: row 0..3 = x, y, z, yaw; column k = coefficient of tau^k.
  using Coefficients = Eigen::Matrix<double, 4, Eigen::Dynamic>;

  PiecewisePolynomial() = default;
  /// `durations_s` > 0, one coefficient block per piece (all of the same number of columns).
  PiecewisePolynomial(std::vector<double> durations_s, std::vector<Coefficients> coefficients);

  std::size_t pieces() const { return durations_.size(); }
  double duration_s() const { return starts_.empty() ? 0.0 : starts_.back() + durations_.back(); }
  const std::vector<double>& durations_s() const { return durations_; }
  const std::vector<Coefficients>& coefficients() const { return coeffs_; }
  /// Start time of every piece and the end (pieces() + 1 values).
  std::vector<double> breaks_s() const;

  /// The n-th time derivative (n = 0 position) of row `row` (0..3) at time t, clamped to
  /// [0, duration]. At a join the later piece is used.
  double value(int row, double t_s, int n) const;
  /// The n-th derivative of x, y, z at t.
  Eigen::Vector3d vector(double t_s, int n) const;
  /// The same, evaluated on piece `i` at its normalised time tau (tau may be 1: the end of the piece).
  double valueOn(std::size_t i, int row, double tau, int n) const;

 private:
  std::vector<double> durations_;
  std::vector<double> starts_;
  std::vector<Coefficients> coeffs_;
};

struct MinimumDerivativeProblem {
  std::vector<Eigen::Vector3d> points_W;         ///< waypoints (m), >= 2
  std::vector<double> yaw_rad;                   ///< empty, or one per waypoint (rad, continuous: unwrap first)
  std::vector<double> durations_s;               ///< one per piece (points - 1), each > 0
  MinimumDerivative order = MinimumDerivative::kSnap;
  Eigen::Vector3d v_start_W = Eigen::Vector3d::Zero();  ///< velocity at the first point (m/s)
  Eigen::Vector3d v_end_W = Eigen::Vector3d::Zero();    ///< velocity at the last point (m/s)
};

/// The KKT pieces of one axis, for tests: x = [c_0; c_1; ...] (piece i's coefficients in
/// normalised time), cost x^T Q x, constraints A x = b (one column of b per row x, y, z, yaw).
struct MinimumDerivativeSystem {
  Eigen::MatrixXd Q;
  Eigen::MatrixXd A;
  Eigen::MatrixXd b;  ///< columns x, y, z, yaw (yaw 0 without yaws)
};

/// The fit (throws std::invalid_argument on a bad problem: fewer than 2 points, a non-positive or
/// non-finite time, non-finite points, a singular system).
PiecewisePolynomial minimumDerivativeFit(const MinimumDerivativeProblem& problem);
/// The dense system the fit solves (small problems; tests).
MinimumDerivativeSystem minimumDerivativeSystem(const MinimumDerivativeProblem& problem);
/// The cost sum_i int ||d^r x / dt^r||^2 dt of one row of a fit (r the problem's order).
double minimumDerivativeCost(const PiecewisePolynomial& p, int row, MinimumDerivative order);

/// Peak |v| and |a| of x, y, z over the whole polynomial, with their times: sampled at 64 points
/// per piece and refined by golden-section search around the largest sample.
struct PolynomialPeaks {
  double speed_m_s = 0.0, speed_t_s = 0.0;
  double accel_m_s2 = 0.0, accel_t_s = 0.0;
};
PolynomialPeaks polynomialPeaks(const PiecewisePolynomial& p);

/// Piece times for `times: from_limits` (docs/trajectories.md): each piece first gets the time of
/// a rest-to-rest trapezoid over its straight length at the two limits, then all times are scaled
/// by one factor (re-solving and measuring the peaks each time) until the larger of
/// peak speed / max_speed and sqrt(peak accel / max_accel) lies in [0.99, 1]: the binding limit is
/// met within 1 % and neither is exceeded. Throws std::invalid_argument when it does not converge.
std::vector<double> timesFromLimits(MinimumDerivativeProblem problem, double max_speed_m_s, double max_accel_m_s2);

/// Where a curve's heading comes from: its own yaw row (`given`), the direction of the horizontal
/// velocity (`tangent`), or the element's constant yaw (`fixed`: the curve's yaw is not used).
enum class CurveYaw { kGiven, kTangent, kFixed };

/// Below this horizontal speed (m/s) the tangent has no heading of its own (kTangentMinSpeed_m_s).
constexpr double kTangentMinSpeed_m_s = 1e-3;

/// The heading of the horizontal velocity, atan2(v_y, v_x); `fallback` where the horizontal speed
/// is below kTangentMinSpeed_m_s (at rest, on a vertical stretch). (Not the acceleration's: when
/// stopping it points backwards.)
double tangentYaw(const ReferenceSample& r, double fallback);

/// A piecewise polynomial as a trajectory curve: p, v, a, j from rows x, y, z; yaw from row 3
/// (`given`), the tangent (below kTangentMinSpeed_m_s: the heading where the speed first exceeds
/// it after the start, in the first half of the curve, and where it last does before the end, in
/// the second half; 0 if it never moves horizontally), or 0 (`fixed`, replaced by the element's yaw).
std::shared_ptr<const TrajectoryCurve> makePolynomialCurve(PiecewisePolynomial p, CurveYaw yaw);

}  // namespace y6sim
