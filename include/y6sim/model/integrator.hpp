// Time integration of the truth model between zero-order-hold ticks.
//
// `Integrator` advances a state x(t) of fixed size under a right-hand side f(t, x) that is
// smooth between ticks. Successive `advanceTo` calls continue the integration (CVODE keeps its
// step size, order and history), which is right when f stays continuous across the tick (the
// truth propagator's case: only df/dt jumps; docs/models.md, "Integrators"); `reset` restarts it where the state or f
// jumps. Two methods:
// `CvodeIntegrator` (SUNDIALS CVODE, Adams-Moulton with the fixed-point nonlinear solver; stops
// exactly at each requested time with CVodeSetStopTime) and `Rk4Integrator` (classical fixed-step
// RK4, the last step shortened to land on the requested time). Only this component touches
// N_Vector. A negative CVODE flag becomes an `IntegratorError` naming the flag and the time.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace y6sim {

/// f(t, x, xdot): writes dx/dt for state x (both of the integrator's size).
using RhsFunction = std::function<void(double t, const double* x, double* xdot)>;

class IntegratorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class IntegratorMethod { kCvode, kRk4 };

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kCvode;
  // Tolerances from the measured accuracy-cost curve of the closed loop (docs/models.md).
  double rel_tol = 1e-5;      ///< CVODE relative tolerance (-)
  double abs_tol = 1e-6;      ///< CVODE absolute tolerance, all components (state units)
  long max_steps = 100000;    ///< CVODE internal steps allowed per advance call
  int max_order = 12;         ///< highest Adams order CVODE may use (1..12)
  /// CVODE first step after each reset (s); 0 lets CVODE estimate it, which costs about three
  /// RHS evaluations per reset. The closed loop uses 1/20 of the inner-loop tick.
  double initial_step_s = 0.0;
  /// CVODE's largest step (s); 0: no limit. The closed loop uses half the inner-loop tick: the
  /// rotor-speed derivative jumps at every tick, and a step across a whole tick carries an error
  /// that CVODE's estimate, built on the history before the jump, does not see (docs/models.md).
  double max_step_s = 0.0;
  double rk4_step_s = 1e-3;   ///< RK4 step (s)
};

struct IntegratorStats {
  long steps = 0;       ///< internal steps taken
  long rhs_evals = 0;   ///< right-hand-side evaluations
  long resets = 0;      ///< re-initialisations (input jumps)
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Starts (or restarts) the integration at (t0, x0); discards any multistep history.
  virtual void reset(double t0, const double* x0) = 0;
  /// Integrates to t1 > current time; the state is then available from state().
  virtual void advanceTo(double t1) = 0;
  virtual const double* state() const = 0;
  virtual double time() const = 0;
  virtual IntegratorStats stats() const = 0;
};

/// Creates the integrator chosen in `options` for states of size n.
std::unique_ptr<Integrator> makeIntegrator(const IntegratorOptions& options, int n, RhsFunction rhs);

/// "cvode" or "rk4" -> method; throws std::invalid_argument otherwise.
IntegratorMethod parseIntegratorMethod(const std::string& name);

}  // namespace y6sim
