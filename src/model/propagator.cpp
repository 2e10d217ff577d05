#include "y6sim/model/propagator.hpp"

#include <cmath>
#include <stdexcept>
#include <sstream>
#include <string>

namespace y6sim {

Eigen::Vector3d WindRamp::at(double t_s) const {
  const double span = t_end_s - t_start_s;
  if (!(span > 0.0)) return start_W;
  const double s = (t_s - t_start_s) / span;
  return start_W + s * (end_W - start_W);
}

WindRamp WindRamp::constant(double t_start_s, double t_end_s, const Eigen::Vector3d& wind_W) {
  return WindRamp{t_start_s, t_end_s, wind_W, wind_W};
}

TruthPropagator::TruthPropagator(const VehicleParams& p, const IntegratorOptions& options, double t0_s,
                                 const StateVector& x0)
    : params_(p),
      geometry_(makeGeometry(p)),
      x_(x0),
      t_s_(t0_s),
      lag_(geometry_, x0.segment(sx::kRotor, geometry_.count), x0.segment(sx::kRotor, geometry_.count)),
      wind_(WindRamp::constant(t0_s, t0_s, Eigen::Vector3d::Zero())) {
  integrator_ = makeIntegrator(options, sx::kRigidSize, [this](double t, const double* x, double* xdot) {
    double omega[kMaxRotors];
    lag_.speedsAfter(t - wind_.t_start_s, omega);
    rigidBodyDerivative(params_, geometry_, x, omega, wind_.at(t), xdot);
  });
  integrator_->reset(t0_s, x_.data());
}

void TruthPropagator::setVehicle(const VehicleParams& p) {
  if (p.rotorCount() != geometry_.count) throw std::invalid_argument("TruthPropagator::setVehicle: the rotor count changed");
  params_ = p;
  geometry_ = makeGeometry(p);
  integrator_->reset(t_s_, x_.data());
}

void TruthPropagator::advance(const RotorArray& omega_cmd_rad_s, const WindRamp& wind) {
  if (wind.t_start_s != t_s_ || !(wind.t_end_s > wind.t_start_s)) {
    std::ostringstream m;
    m << "TruthPropagator::advance: the wind ramp [" << wind.t_start_s << ", " << wind.t_end_s
      << "] s must start at the current time " << t_s_ << " s and have a positive length";
    throw std::invalid_argument(m.str());
  }
  lag_.restart(geometry_, x_.data() + sx::kRotor, omega_cmd_rad_s.data());
  wind_ = wind;
  integrator_->advanceTo(wind.t_end_s);
  const double* rigid = integrator_->state();
  for (int i = 0; i < sx::kRigidSize; ++i) x_[i] = rigid[i];
  lag_.speedsAfter(wind.t_end_s - wind.t_start_s, x_.data() + sx::kRotor);
  t_s_ = wind.t_end_s;
}

}  // namespace y6sim
