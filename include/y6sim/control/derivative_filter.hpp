// Differentiation of a sampled signal followed by a first-order low-pass (RC form), as PX4's
// controllers do for the D terms: the rate loop's angular acceleration and pid_fcu's dv/dt.
//
// update(x, dt) returns the filtered derivative (units of x per second): raw (x - x_prev) / dt,
// then y += dt / (dt + RC) (raw - y) with RC = 1 / (2 pi f_c). The first sample after
// construction only stores x (output 0); dt <= 0 holds the output.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace y6sim {

template <int N>
class DerivativeFilter final {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  explicit DerivativeFilter(double cutoff_hz) : rc_s_(1.0 / (2.0 * M_PI * cutoff_hz)) {}

  const Vector& update(const Vector& x, double dt) {
    if (has_prev_ && dt > 0.0) y_ += dt / (dt + rc_s_) * ((x - prev_) / dt - y_);
    prev_ = x;
    has_prev_ = true;
    return y_;
  }
  const Vector& output() const { return y_; }

 private:
  double rc_s_;                        ///< RC time constant (s)
  Vector prev_ = Vector::Zero();       ///< previous sample
  Vector y_ = Vector::Zero();          ///< filtered derivative
  bool has_prev_ = false;
};

}  // namespace y6sim
