#include "y6sim/model/integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace y6sim {
namespace {

// RAII owners of the SUNDIALS objects, each freed by its own destructor function.
struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct SolverDeleter {
  void operator()(_generic_SUNNonlinearSolver* s) const { SUNNonlinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<_generic_N_Vector, VectorDeleter>;
using SolverPtr = std::unique_ptr<_generic_SUNNonlinearSolver, SolverDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;

std::string flagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'd by SUNDIALS
  std::string s = name ? name : "unknown";
  std::free(name);
  return s;
}

void silentErrorHandler(int, const char*, const char*, char*, void*) {}

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const IntegratorOptions& o, int n, RhsFunction rhs) : options_(o), n_(n), rhs_(std::move(rhs)) {
    SUNContext raw_ctx = nullptr;
    if (SUNContext_Create(nullptr, &raw_ctx) != 0) throw IntegratorError("SUNContext_Create failed");
    ctx_.reset(raw_ctx);
    y_.reset(N_VNew_Serial(n_, ctx_.get()));
    if (!y_) throw IntegratorError("N_VNew_Serial failed");
    N_VConst(0.0, y_.get());
    // Fused vector operations let CVODE update its Nordsieck history in one call per step
    // instead of one per column: for a 19-state problem the per-call overhead dominates.
    check(N_VEnableFusedOps_Serial(y_.get(), SUNTRUE), "N_VEnableFusedOps_Serial", 0.0);
    mem_.reset(CVodeCreate(CV_ADAMS, ctx_.get()));
    if (!mem_) throw IntegratorError("CVodeCreate failed");
    check(CVodeSetErrHandlerFn(mem_.get(), silentErrorHandler, nullptr), "CVodeSetErrHandlerFn", 0.0);
    check(CVodeInit(mem_.get(), &CvodeIntegrator::rhsThunk, 0.0, y_.get()), "CVodeInit", 0.0);
    check(CVodeSetUserData(mem_.get(), this), "CVodeSetUserData", 0.0);
    check(CVodeSStolerances(mem_.get(), options_.rel_tol, options_.abs_tol), "CVodeSStolerances", 0.0);
    check(CVodeSetMaxNumSteps(mem_.get(), options_.max_steps), "CVodeSetMaxNumSteps", 0.0);
    check(CVodeSetMaxOrd(mem_.get(), options_.max_order), "CVodeSetMaxOrd", 0.0);
    if (options_.max_step_s > 0.0) check(CVodeSetMaxStep(mem_.get(), options_.max_step_s), "CVodeSetMaxStep", 0.0);
    solver_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_.get()));
    if (!solver_) throw IntegratorError("SUNNonlinSol_FixedPoint failed");
    check(CVodeSetNonlinearSolver(mem_.get(), solver_.get()), "CVodeSetNonlinearSolver", 0.0);
  }

  void reset(double t0, const double* x0) override {
    accumulateStats();
    std::copy(x0, x0 + n_, N_VGetArrayPointer(y_.get()));
    check(CVodeReInit(mem_.get(), t0, y_.get()), "CVodeReInit", t0);
    if (options_.initial_step_s > 0.0) {
      check(CVodeSetInitStep(mem_.get(), options_.initial_step_s), "CVodeSetInitStep", t0);
    }
    t_ = t0;
    ++resets_;
  }

  void advanceTo(double t1) override {
    check(CVodeSetStopTime(mem_.get(), t1), "CVodeSetStopTime", t_);
    double t_reached = t_;
    const int flag = CVode(mem_.get(), t1, y_.get(), &t_reached, CV_NORMAL);
    if (flag < 0) {
      std::ostringstream msg;
      msg << "CVODE failed with " << flagName(flag) << " (" << flag << ") at t = " << t_reached
          << " s while integrating to " << t1 << " s";
      throw IntegratorError(msg.str());
    }
    t_ = t1;
  }

  const double* state() const override { return N_VGetArrayPointer(y_.get()); }
  double time() const override { return t_; }

  IntegratorStats stats() const override {
    IntegratorStats s = done_;
    long steps = 0, evals = 0;
    CVodeGetNumSteps(mem_.get(), &steps);
    CVodeGetNumRhsEvals(mem_.get(), &evals);
    s.steps += steps;
    s.rhs_evals += evals;
    s.resets = resets_;
    return s;
  }

 private:
  static int rhsThunk(double t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    self->rhs_(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    // A non-finite derivative cannot be cured by a smaller step: stop at once (CV_RHSFUNC_FAIL).
    const double* d = N_VGetArrayPointer(ydot);
    for (int i = 0; i < self->n_; ++i) {
      if (!std::isfinite(d[i])) return -1;
    }
    return 0;
  }

  void accumulateStats() {
    // CVodeReInit zeroes CVODE's counters; keep the running totals here.
    long steps = 0, evals = 0;
    CVodeGetNumSteps(mem_.get(), &steps);
    CVodeGetNumRhsEvals(mem_.get(), &evals);
    done_.steps += steps;
    done_.rhs_evals += evals;
  }

  static void check(int flag, const char* what, double t) {
    if (flag < 0) {
      std::ostringstream msg;
      msg << what << " failed with " << flagName(flag) << " (" << flag << ") at t = " << t << " s";
      throw IntegratorError(msg.str());
    }
  }

  IntegratorOptions options_;
  int n_;
  RhsFunction rhs_;
  ContextPtr ctx_;  // declared first: destroyed last
  VectorPtr y_;
  CvodePtr mem_;
  SolverPtr solver_;
  double t_ = 0.0;
  long resets_ = 0;
  IntegratorStats done_;
};

class Rk4Integrator final : public Integrator {
 public:
  Rk4Integrator(const IntegratorOptions& o, int n, RhsFunction rhs)
      : h_(o.rk4_step_s), rhs_(std::move(rhs)), x_(n), k1_(n), k2_(n), k3_(n), k4_(n), tmp_(n) {
    if (!(h_ > 0.0)) throw IntegratorError("RK4 step must be positive");
  }

  void reset(double t0, const double* x0) override {
    std::copy(x0, x0 + x_.size(), x_.begin());
    t_ = t0;
    ++stats_.resets;
  }

  void advanceTo(double t1) override {
    while (t_ < t1) {
      // The last step is shortened (or stretched by rounding) to land exactly on t1.
      const bool last = t_ + h_ >= t1 - 1e-9 * h_;
      const double h = last ? t1 - t_ : h_;
      step(h);
      t_ = last ? t1 : t_ + h;
    }
  }

  const double* state() const override { return x_.data(); }
  double time() const override { return t_; }
  IntegratorStats stats() const override { return stats_; }

 private:
  void step(double h) {
    const std::size_t n = x_.size();
    rhs_(t_, x_.data(), k1_.data());
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = x_[i] + 0.5 * h * k1_[i];
    rhs_(t_ + 0.5 * h, tmp_.data(), k2_.data());
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = x_[i] + 0.5 * h * k2_[i];
    rhs_(t_ + 0.5 * h, tmp_.data(), k3_.data());
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = x_[i] + h * k3_[i];
    rhs_(t_ + h, tmp_.data(), k4_.data());
    for (std::size_t i = 0; i < n; ++i) x_[i] += h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
    stats_.steps += 1;
    stats_.rhs_evals += 4;
  }

  double h_;
  RhsFunction rhs_;
  std::vector<double> x_, k1_, k2_, k3_, k4_, tmp_;
  double t_ = 0.0;
  IntegratorStats stats_;
};

}  // namespace

std::unique_ptr<Integrator> makeIntegrator(const IntegratorOptions& options, int n, RhsFunction rhs) {
  if (options.method == IntegratorMethod::kRk4) return std::make_unique<Rk4Integrator>(options, n, std::move(rhs));
  return std::make_unique<CvodeIntegrator>(options, n, std::move(rhs));
}

IntegratorMethod parseIntegratorMethod(const std::string& name) {
  if (name == "cvode") return IntegratorMethod::kCvode;
  if (name == "rk4") return IntegratorMethod::kRk4;
  throw std::invalid_argument("unknown integrator '" + name + "' (expected cvode or rk4)");
}

}  // namespace y6sim
