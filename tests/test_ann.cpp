// The per-axis ANN and its sliding-mode learning law (docs/ann.md), tested on a one-axis
// double integrator x'' = u + d with an unknown constant disturbance d, closed by
// u = u_PD - u_ANN, u_PD = kp e + kd de/dt, e = r - x: known answers of single steps, the
// alpha law to rounding, the bounds, N2-independence with the default hidden weights, the eps
// guard, our adaptive-hidden-weights extension and the YAML loader's error texts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/control/ann.hpp"

namespace y6sim {
namespace {

constexpr double kDt = 1.0 / 30.0;  // position-controller step (s), the paper's 30 Hz
constexpr double kKp = 2.0;         // PD gains of the xy starting point (s^-2, s^-1; docs/controllers.md 4)
constexpr double kKd = 2.2;

struct Reference {
  std::function<double(double)> r;   ///< r(t) (m)
  std::function<double(double)> vr;  ///< dr/dt (m/s)
};

Reference constantReference(double r0) {
  return {[r0](double) { return r0; }, [](double) { return 0.0; }};
}

/// Time series of one closed-loop run; index k is the controller step at t = k dt.
struct LoopRun {
  std::vector<double> t, e, u_pd, u_ann, u, alpha;
  double max_abs_w = 0.0;       ///< largest |w_i| seen after any step (m/s^2)
  double max_abs_v = 0.0;       ///< largest |v_ij| seen after any step
  double alpha_err = 0.0;       ///< largest |alpha - (alpha_0 + gamma int |u_PD| dt)| while nu = 0
  double max_alpha = 0.0;

  /// Last time |u_PD| >= band (the end of the reaching phase t_h), or -1 if never.
  double reachingTime(double band) const {
    double t_h = -1.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (std::abs(u_pd[k]) >= band) t_h = t[k];
    }
    return t_h;
  }
  double maxAbsAfter(const std::vector<double>& s, double t0) const {
    double m = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] >= t0) m = std::max(m, std::abs(s[k]));
    }
    return m;
  }
};

/// Closes the loop for `duration` s from x = v = 0. With `ann` null the PD acts alone. The plant
/// is integrated exactly over each control step: u is held (ZOH) and d is constant, so
/// x += v dt + a dt^2 / 2, v += a dt with a = u + d is the exact solution, not an approximation.
LoopRun runDoubleIntegrator(AnnAxis* ann, double d, const Reference& ref, double duration) {
  LoopRun run;
  double x = 0.0;
  double v = 0.0;
  double int_abs_upd = 0.0;  // int_0^t |u_PD| dt, left Riemann sum at the controller rate
  const int steps = static_cast<int>(std::lround(duration / kDt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    const double e = ref.r(t) - x;
    const double de_dt = ref.vr(t) - v;
    const double u_pd = kKp * e + kKd * de_dt;
    const double u_ann = ann ? ann->update(u_pd, e, de_dt, kDt) : 0.0;
    const double u = u_pd - u_ann;
    const double a = u + d;
    x += v * kDt + 0.5 * a * kDt * kDt;
    v += a * kDt;

    run.t.push_back(t);
    run.e.push_back(e);
    run.u_pd.push_back(u_pd);
    run.u_ann.push_back(u_ann);
    run.u.push_back(u);
    if (ann) {
      int_abs_upd += std::abs(u_pd) * kDt;
      run.alpha.push_back(ann->alpha());
      run.max_alpha = std::max(run.max_alpha, ann->alpha());
      const AnnParams& p = ann->params();
      if (p.nu == 0.0 && !ann->lastHeld() && ann->alpha() < p.alpha_max) {
        run.alpha_err = std::max(run.alpha_err, std::abs(ann->alpha() - (p.alpha0 + p.gamma * int_abs_upd)));
      }
      for (double w : ann->weights()) run.max_abs_w = std::max(run.max_abs_w, std::abs(w));
      for (double vv : ann->hiddenWeights1()) run.max_abs_v = std::max(run.max_abs_v, std::abs(vv));
      for (double vv : ann->hiddenWeights2()) run.max_abs_v = std::max(run.max_abs_v, std::abs(vv));
    }
  }
  return run;
}

// ---------------------------------------------------------------- learning on the double integrator

TEST(AnnLearning, ConstantDisturbanceDrivesPdOutputToZeroInFiniteTime) {
  // Given the default parameters (N2 3, alpha_0 0.01, gamma 0.05; docs/ann.md) and d = -2 m/s^2, r = 1 m
  const double d = -2.0;
  AnnAxis ann(AnnParams{});
  // When flying 60 s with and without the ANN
  const LoopRun with = runDoubleIntegrator(&ann, d, constantReference(1.0), 60.0);
  const LoopRun pd = runDoubleIntegrator(nullptr, d, constantReference(1.0), 60.0);
  // Then the PD alone settles at e = -d / kp = 1 m (its steady error)
  EXPECT_NEAR(pd.e.back(), -d / kKp, 1e-6);
  // and with the ANN |u_PD| < 0.05 m/s^2 for good after t_h (measured 9.4 s; bound 12 s)
  const double t_h = with.reachingTime(0.05);
  std::printf("[ figures  ] t_h(|u_PD| < 0.05) = %.3f s, max|u_PD| after 12 s = %.4f, max|e| last 10 s = %.5f m, "
              "alpha(60 s) = %.4f, u_ANN(60 s) = %.4f, max alpha-law residual = %.2g\n",
              t_h, with.maxAbsAfter(with.u_pd, 12.0), with.maxAbsAfter(with.e, 50.0), with.alpha.back(),
              with.u_ann.back(), with.alpha_err);
  EXPECT_GT(t_h, 0.0);
  EXPECT_LT(t_h, 12.0);
  EXPECT_LT(with.maxAbsAfter(with.u_pd, 12.0), 0.05);
  // and the ANN takes over the disturbance: -u_ANN -> -d, within the chattering of alpha dt
  EXPECT_NEAR(with.u_ann.back(), d, 0.2);
  // and the tracking error over the last 10 s is two orders below the PD's 1 m
  EXPECT_LT(with.maxAbsAfter(with.e, 50.0), 0.01);
  // and alpha grew as gamma |u_PD| (to rounding) and stayed inside [0, alpha_max], w inside B_w
  EXPECT_LT(with.alpha_err, 1e-12);
  EXPECT_LE(with.max_alpha, ann.params().alpha_max);
  EXPECT_LE(with.max_abs_w, ann.params().weight_bound);
}

TEST(AnnLearning, SlowSineReferenceIsTrackedBetterThanByThePdAlone) {
  // Given r = 1 + sin(0.2 t) m and d = -2 m/s^2
  const Reference sine{[](double t) { return 1.0 + std::sin(0.2 * t); },
                       [](double t) { return 0.2 * std::cos(0.2 * t); }};
  AnnAxis ann(AnnParams{});
  // When flying 60 s
  const LoopRun with = runDoubleIntegrator(&ann, -2.0, sine, 60.0);
  const LoopRun pd = runDoubleIntegrator(nullptr, -2.0, sine, 60.0);
  std::printf("[ figures  ] sine: t_h(0.08) = %.3f s, max|u_PD| after 15 s = %.4f, max|e| last 10 s: ANN %.5f m, "
              "PD %.4f m\n",
              with.reachingTime(0.08), with.maxAbsAfter(with.u_pd, 15.0), with.maxAbsAfter(with.e, 50.0),
              pd.maxAbsAfter(pd.e, 50.0));
  // Then u_PD stays in a neighbourhood of zero (it grows with alpha, which keeps growing at nu = 0)
  EXPECT_LT(with.maxAbsAfter(with.u_pd, 15.0), 0.08);
  EXPECT_LT(with.maxAbsAfter(with.e, 50.0), 0.01);
  EXPECT_GT(pd.maxAbsAfter(pd.e, 50.0), 0.9);
  EXPECT_LT(with.alpha_err, 1e-12);
}

TEST(AnnLearning, AlphaIsClippedAtAlphaMax) {
  // Given a fast-growing alpha (gamma 1 s^-2) bounded by alpha_max 0.2 m/s^3
  AnnParams p;
  p.gamma = 1.0;
  p.alpha_max = 0.2;
  AnnAxis ann(p);
  // When flying 30 s against d = -2 m/s^2
  const LoopRun run = runDoubleIntegrator(&ann, -2.0, constantReference(1.0), 30.0);
  // Then alpha reaches its bound exactly and never exceeds it, and the loop still converges
  EXPECT_EQ(run.max_alpha, 0.2);
  EXPECT_EQ(run.alpha.back(), 0.2);
  EXPECT_LT(run.maxAbsAfter(run.u_pd, 20.0), 0.05);
}

TEST(AnnLearning, LeakageMakesAlphaFollowTheEulerStepsOfItsLinearOde) {
  // Given nu = 2 s and a constant u_PD = 0.5 m/s^2, alpha_{k+1} = alpha_k (1 - dt nu gamma) + dt gamma |u_PD|
  AnnParams p;
  p.nu = 2.0;
  AnnAxis ann(p);
  const double u_pd = 0.5;
  const double q = 1.0 - kDt * p.nu * p.gamma;
  const double fixed = u_pd / p.nu;  // alpha* = |u_PD| / nu (m/s^3)
  // When stepping 300 times (e, de/dt chosen off the eps guard)
  for (int k = 0; k < 300; ++k) ann.update(u_pd, 0.3, 0.1, kDt);
  // Then alpha equals the closed form of that recursion
  EXPECT_NEAR(ann.alpha(), fixed + (p.alpha0 - fixed) * std::pow(q, 300), 1e-14);
}

TEST(AnnLearning, SmallWeightBoundClipsWeightsAndLeavesTheRestToThePd) {
  // Given B_w = 1 m/s^2 against a disturbance d = -5 m/s^2 the ANN cannot cancel
  AnnParams p;
  p.weight_bound = 1.0;
  AnnAxis ann(p);
  // When flying 60 s
  const LoopRun run = runDoubleIntegrator(&ann, -5.0, constantReference(1.0), 60.0);
  // Then every weight sits exactly on -B_w, u_ANN = -B_w, and the PD settles at e = (|d| - B_w) / kp
  for (double w : ann.weights()) EXPECT_EQ(w, -1.0);
  EXPECT_LE(run.max_abs_w, 1.0);
  EXPECT_NEAR(run.u_ann.back(), -1.0, 1e-12);
  EXPECT_NEAR(run.e.back(), (5.0 - 1.0) / kKp, 1e-6);
}

// ---------------------------------------------------------------- structure and order of operations

TEST(AnnKnownAnswer, TwoStepsWithDistinctHiddenWeightsMatchTheLawByHand) {
  // Given N2 = 3 with distinct hidden weights and equal initial weights 0.2
  AnnParams p;
  p.hidden_weights = {{1.0, 0.0}, {0.5, 1.0}, {2.0, 0.5}};
  p.initial_weights.mode = AnnInitialWeights::Mode::Constant;
  p.initial_weights.value = 0.2;
  p.e_scale_m = 2.0;
  p.de_scale_m_s = 0.5;
  AnnAxis ann(p);
  const double dt = 0.05;

  // When step 1 has e = 0.8 m, de/dt = 0.1 m/s (x = [0.4, 0.2]) and u_PD = +0.7
  const double u1 = ann.update(0.7, 0.8, 0.1, dt);
  // Then, by hand: h = [0.4, 0.4, 0.9], sum 1.7, u_ANN = 0.2 (weights all equal)
  const double hb[3] = {0.4 / 1.7, 0.4 / 1.7, 0.9 / 1.7};
  const double hh = hb[0] * hb[0] + hb[1] * hb[1] + hb[2] * hb[2];
  EXPECT_NEAR(u1, 0.2, 1e-15);
  EXPECT_NEAR(ann.lastSumH(), 1.7, 1e-15);
  // and w_i = 0.2 - dt alpha_0 hbar_i / hh (sign(u_PD) = +1), alpha = alpha_0 + dt gamma 0.7
  double w[3];
  for (int i = 0; i < 3; ++i) {
    w[i] = 0.2 - dt * p.alpha0 * hb[i] / hh;
    EXPECT_NEAR(ann.weights()[static_cast<std::size_t>(i)], w[i], 1e-15) << "weight " << i;
  }
  const double alpha1 = p.alpha0 + dt * p.gamma * 0.7;
  EXPECT_NEAR(ann.alpha(), alpha1, 1e-15);

  // When step 2 has e = -1.2 m, de/dt = 0.4 m/s (x = [-0.6, 0.8]) and u_PD = -0.3
  const double u2 = ann.update(-0.3, -1.2, 0.4, dt);
  // Then h = [-0.6, 0.5, -0.8], sum -0.9, u_ANN = sum hbar_i w_i with the step-1 weights
  const double hb2[3] = {-0.6 / -0.9, 0.5 / -0.9, -0.8 / -0.9};
  const double hh2 = hb2[0] * hb2[0] + hb2[1] * hb2[1] + hb2[2] * hb2[2];
  EXPECT_NEAR(u2, hb2[0] * w[0] + hb2[1] * w[1] + hb2[2] * w[2], 1e-15);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ann.weights()[static_cast<std::size_t>(i)], w[i] + dt * alpha1 * hb2[i] / hh2, 1e-15) << "weight " << i;
  }
  EXPECT_NEAR(ann.alpha(), alpha1 + dt * p.gamma * 0.3, 1e-15);
}

TEST(AnnKnownAnswer, FirstOutputIsTheMeanOfTheInitialWeights) {
  // Given default params: uniform initial weights in [0, 1e-3), hidden weights (1, 1)
  AnnAxis ann(AnnParams{});
  double mean = 0.0;
  for (double w : ann.weights()) {
    EXPECT_GE(w, 0.0);
    EXPECT_LT(w, 1e-3);
    mean += w / 3.0;
  }
  // When the first step runs
  const double u = ann.update(1.0, 0.5, 0.0, kDt);
  // Then its output used the start-of-step weights; the weights moved afterwards
  EXPECT_NEAR(u, mean, 1e-18);
  double mean_after = 0.0;
  for (double w : ann.weights()) mean_after += w / 3.0;
  EXPECT_NEAR(mean_after, mean - kDt * 0.01, 1e-15);  // du_ANN = -alpha_0 dt sign(u_PD)
}

TEST(AnnKnownAnswer, SeedStreamsDifferPerAxisAndRepeat) {
  const AnnParams p;
  const AnnAxis x1(p, "x");
  const AnnAxis x2(p, "x");
  const AnnAxis y(p, "y");
  EXPECT_EQ(x1.weights(), x2.weights());
  EXPECT_NE(x1.weights(), y.weights());
}

TEST(AnnKnownAnswer, ResetRepeatsTheRunExactly) {
  AnnAxis ann(AnnParams{});
  const LoopRun first = runDoubleIntegrator(&ann, -2.0, constantReference(1.0), 20.0);
  ann.reset();
  EXPECT_EQ(ann.alpha(), 0.01);
  EXPECT_EQ(ann.uAnn(), 0.0);
  const LoopRun second = runDoubleIntegrator(&ann, -2.0, constantReference(1.0), 20.0);
  EXPECT_EQ(first.u, second.u);
}

TEST(AnnNeurons, DefaultHiddenWeightsMakeTheControlSignalIndependentOfN2) {
  // Given equal constant initial weights and the default v_i = (1, 1)
  auto make = [](int n2) {
    AnnParams p;
    p.hidden_neurons = n2;
    p.initial_weights.mode = AnnInitialWeights::Mode::Constant;
    p.initial_weights.value = 0.1;
    return AnnAxis(p);
  };
  AnnAxis a3 = make(3);
  AnnAxis a9 = make(9);
  AnnAxis a500 = make(500);
  // When flying the same 60 s
  const LoopRun r3 = runDoubleIntegrator(&a3, -2.0, constantReference(1.0), 60.0);
  const LoopRun r9 = runDoubleIntegrator(&a9, -2.0, constantReference(1.0), 60.0);
  const LoopRun r500 = runDoubleIntegrator(&a500, -2.0, constantReference(1.0), 60.0);
  // Then the control signals agree to rounding at every step (u_ANN is the mean of the weights)
  double diff9 = 0.0;
  double diff500 = 0.0;
  for (std::size_t k = 0; k < r3.u.size(); ++k) {
    diff9 = std::max(diff9, std::abs(r3.u[k] - r9.u[k]));
    diff500 = std::max(diff500, std::abs(r3.u[k] - r500.u[k]));
  }
  std::printf("[ figures  ] max |u(N2=3) - u(N2=9)| = %.3g, max |u(N2=3) - u(N2=500)| = %.3g over %zu steps\n", diff9,
              diff500, r3.u.size());
  EXPECT_LT(diff9, 1e-12);
  EXPECT_LT(diff500, 1e-12);
}

// ---------------------------------------------------------------- eps guard and bad input

TEST(AnnGuard, ZeroHiddenSumHoldsTheOutputAndSkipsTheUpdate) {
  AnnParams p;
  p.e_scale_m = 2.0;
  p.de_scale_m_s = 0.5;
  AnnAxis ann(p);
  ann.update(1.0, 0.6, 0.1, kDt);
  const double u_before = ann.update(1.0, 0.4, 0.05, kDt);
  const std::vector<double> w_before = ann.weights();
  const double alpha_before = ann.alpha();
  // When e/e_s + de/dt/de_s = 0 exactly (sum h = 0), once in range and once clipped to [1, -1]
  for (const auto& in : {std::array<double, 2>{1.0, -0.25}, std::array<double, 2>{7.0, -3.0}}) {
    const double u = ann.update(2.0, in[0], in[1], kDt);
    // Then the output is held and neither the weights nor alpha change
    EXPECT_TRUE(ann.lastHeld());
    EXPECT_EQ(ann.lastSumH(), 0.0);
    EXPECT_EQ(u, u_before);
    EXPECT_EQ(ann.uAnn(), u_before);
    EXPECT_EQ(ann.weights(), w_before);
    EXPECT_EQ(ann.alpha(), alpha_before);
  }
  // and the next regular step learns again
  ann.update(2.0, 0.4, 0.05, kDt);
  EXPECT_FALSE(ann.lastHeld());
  EXPECT_NE(ann.weights(), w_before);
}

TEST(AnnGuard, NonFiniteInputsHoldTheOutput) {
  AnnAxis ann(AnnParams{});
  const double u0 = ann.update(1.0, 0.5, 0.0, kDt);
  const std::vector<double> w = ann.weights();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ann.update(nan, 0.5, 0.0, kDt), u0);
  EXPECT_EQ(ann.update(1.0, nan, 0.0, kDt), u0);
  EXPECT_EQ(ann.update(1.0, 0.5, 0.0, 0.0), u0);
  EXPECT_EQ(ann.weights(), w);
}

TEST(AnnGuard, ConstructorRejectsInvalidParams) {
  AnnParams p;
  p.hidden_neurons = 0;
  EXPECT_THROW(AnnAxis{p}, std::invalid_argument);
  p = AnnParams{};
  p.hidden_weights = {{1.0, 1.0}, {1.0, 1.0}};  // neither 1 nor N2 = 3 pairs
  EXPECT_THROW(AnnAxis{p}, std::invalid_argument);
  p = AnnParams{};
  p.alpha0 = 11.0;
  EXPECT_THROW(AnnAxis{p}, std::invalid_argument);
}

TEST(AnnDeadZone, NoLearningInsideTheDeadZoneAndTheLawUnchangedOutsideIt) {
  AnnParams p;
  p.dead_zone_m = 0.1;
  AnnAxis zone(p), plain(AnnParams{});
  // Outside the dead zone (|e| >= d, both signs) it steps exactly as the law without one
  for (const double e : {0.5, -0.1, 0.3}) {
    EXPECT_EQ(zone.update(1.5, e, 0.2, kDt), plain.update(1.5, e, 0.2, kDt));
    EXPECT_EQ(zone.weights(), plain.weights());
    EXPECT_EQ(zone.alpha(), plain.alpha());
  }
  // Inside it (|e| < d) the output is computed from the weights, which stay, as alpha does
  const std::vector<double> w = zone.weights();
  const double alpha = zone.alpha();
  for (const double e : {0.0999, -0.05, 0.0}) {
    const double u = zone.update(3.0, e, 0.4, kDt);
    EXPECT_FALSE(zone.lastHeld());
    EXPECT_EQ(zone.weights(), w);
    EXPECT_EQ(zone.alpha(), alpha);
    double mean = 0.0;
    for (double wi : w) mean += wi / static_cast<double>(w.size());
    EXPECT_NEAR(u, mean, 1e-15);  // v_i = (1, 1): u_ANN is the mean of the weights
  }
  // On the double integrator with d = 0 m it is the law without one, step for step
  p.dead_zone_m = 0.0;
  AnnAxis off(p), law(AnnParams{});
  const LoopRun a = runDoubleIntegrator(&off, -2.0, constantReference(1.0), 20.0);
  const LoopRun b = runDoubleIntegrator(&law, -2.0, constantReference(1.0), 20.0);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.alpha, b.alpha);
  // With a dead zone of 5 cm the error comes to rest inside it and learning stops there: alpha
  // and u_ANN constant over the last 20 s of 60 s (without one, alpha grows to the end)
  p.dead_zone_m = 0.05;
  AnnAxis dz(p), nozone(AnnParams{});
  const LoopRun c = runDoubleIntegrator(&dz, -2.0, constantReference(1.0), 60.0);
  const LoopRun g = runDoubleIntegrator(&nozone, -2.0, constantReference(1.0), 60.0);
  EXPECT_LT(c.maxAbsAfter(c.e, 40.0), 0.05);
  for (std::size_t k = 0; k < c.t.size(); ++k) {
    if (c.t[k] < 40.0) continue;
    EXPECT_EQ(c.alpha[k], c.alpha.back()) << c.t[k];
    EXPECT_EQ(c.u_ann[k], c.u_ann.back()) << c.t[k];
  }
  EXPECT_GT(g.alpha.back(), g.alpha[static_cast<std::size_t>(std::lround(40.0 / kDt))]);
  p.dead_zone_m = -0.01;
  EXPECT_THROW(AnnAxis{p}, std::invalid_argument);
}

// ---------------------------------------------------------------- extension: adaptive hidden weights

TEST(AnnAdaptiveHidden, StaysBoundedAndConvergesOnTheDoubleIntegrator) {
  // Given our extension on, with random initial weights (so g != 0) and B_v = 3
  AnnParams p;
  p.adaptive_hidden.enabled = true;
  AnnAxis ann(p);
  // When flying 60 s against d = -2 m/s^2
  const LoopRun run = runDoubleIntegrator(&ann, -2.0, constantReference(1.0), 60.0);
  const double t_h = run.reachingTime(0.05);
  std::printf("[ figures  ] extension: t_h(0.05) = %.3f s, max|u_PD| after 12 s = %.4f, max|e| last 10 s = %.5f m, "
              "max|v| = %.3f\n",
              t_h, run.maxAbsAfter(run.u_pd, 12.0), run.maxAbsAfter(run.e, 50.0), run.max_abs_v);
  // Then the hidden weights stay inside B_v, the output weights inside B_w, and the loop converges
  EXPECT_LE(run.max_abs_v, p.adaptive_hidden.bound);
  EXPECT_LE(run.max_abs_w, p.weight_bound);
  EXPECT_GT(t_h, 0.0);
  EXPECT_LT(t_h, 12.0);
  EXPECT_LT(run.maxAbsAfter(run.u_pd, 12.0), 0.05);
  EXPECT_LT(run.maxAbsAfter(run.e, 50.0), 0.01);
  // and positive activations keep the eps guard out of the way
  for (double h : ann.hbar()) EXPECT_GT(h, 0.0);
}

TEST(AnnAdaptiveHidden, WithEqualWeightsItReproducesThePapersLaw) {
  // Given equal initial weights, g = 0 (up to rounding) and exp(v . x) with v = (1, 1) gives hbar_i = 1/N2
  AnnParams p;
  p.initial_weights.mode = AnnInitialWeights::Mode::Constant;
  p.initial_weights.value = 0.05;
  AnnAxis paper(p);
  p.adaptive_hidden.enabled = true;
  AnnAxis ours(p);
  const LoopRun a = runDoubleIntegrator(&paper, -2.0, constantReference(1.0), 30.0);
  const LoopRun b = runDoubleIntegrator(&ours, -2.0, constantReference(1.0), 30.0);
  double diff = 0.0;
  for (std::size_t k = 0; k < a.u.size(); ++k) diff = std::max(diff, std::abs(a.u[k] - b.u[k]));
  EXPECT_LT(diff, 1e-12);
}

// ---------------------------------------------------------------- YAML loader

AnnParams loadFromText(const std::string& text) {
  return test::loadBlockText(text, "fake.yaml", "ann", [](ConfigMap& m) { return loadAnnParams(m); });
}

TEST(AnnLoader, EmptyBlockGivesTheDocumentedDefaults) {
  // The defaults of docs/ann.md ("Parameters").
  const AnnParams p = loadFromText("ann: {}\n");
  EXPECT_EQ(p.hidden_neurons, 3);
  EXPECT_TRUE(p.hidden_weights.empty());
  EXPECT_EQ(p.initial_weights.mode, AnnInitialWeights::Mode::Uniform);
  EXPECT_EQ(p.initial_weights.max, 1e-3);
  EXPECT_EQ(p.alpha0, 0.01);
  EXPECT_EQ(p.gamma, 0.05);
  EXPECT_EQ(p.nu, 0.0);
  EXPECT_EQ(p.alpha_max, 10.0);
  EXPECT_EQ(p.weight_bound, 10.0);
  EXPECT_EQ(p.e_scale_m, 1.0);
  EXPECT_EQ(p.de_scale_m_s, 1.0);
  EXPECT_FALSE(p.adaptive_hidden.enabled);
  EXPECT_EQ(p.dead_zone_m, 0.0);
}

TEST(AnnLoader, FullBlockIsRead) {
  const AnnParams p = loadFromText(
      "ann:\n"
      "  hidden_neurons: 2\n"
      "  hidden_weights: [[1, 0.5], [0.25, 2]]\n"
      "  initial_weights: {mode: constant, value: -0.5}\n"
      "  alpha0: 0.02\n"
      "  gamma: 0.1\n"
      "  nu: 0.5\n"
      "  alpha_max: 5\n"
      "  weight_bound: 4\n"
      "  e_scale_m: 2\n"
      "  de_scale_m_s: 3\n"
      "  eps: 1.0e-8\n"
      "  adaptive_hidden: {enabled: true, alpha_v: 0.02, bound: 2.5, eps: 1.0e-3}\n");
  EXPECT_EQ(p.hidden_neurons, 2);
  ASSERT_EQ(p.hidden_weights.size(), 2u);
  EXPECT_EQ(p.hidden_weights[1][0], 0.25);
  EXPECT_EQ(p.hidden_weights[1][1], 2.0);
  EXPECT_EQ(p.initial_weights.mode, AnnInitialWeights::Mode::Constant);
  EXPECT_EQ(p.initial_weights.value, -0.5);
  EXPECT_EQ(p.alpha0, 0.02);
  EXPECT_EQ(p.gamma, 0.1);
  EXPECT_EQ(p.nu, 0.5);
  EXPECT_EQ(p.alpha_max, 5.0);
  EXPECT_EQ(p.weight_bound, 4.0);
  EXPECT_EQ(p.e_scale_m, 2.0);
  EXPECT_EQ(p.de_scale_m_s, 3.0);
  EXPECT_EQ(p.eps, 1e-8);
  EXPECT_TRUE(p.adaptive_hidden.enabled);
  EXPECT_EQ(p.adaptive_hidden.alpha_v, 0.02);
  EXPECT_EQ(p.adaptive_hidden.bound, 2.5);
  EXPECT_EQ(p.adaptive_hidden.eps, 1e-3);
  const AnnParams one = loadFromText("ann:\n  hidden_weights: [2, 0.5]\n  initial_weights: {max: 0.01, seed: 9}\n");
  ASSERT_EQ(one.hidden_weights.size(), 1u);
  EXPECT_EQ(one.initial_weights.seed, 9u);
  EXPECT_EQ(one.initial_weights.max, 0.01);
}

struct BadAnn {
  const char* yaml;
  const char* message;  ///< must appear in the ConfigError text
};

class AnnLoaderRejects : public ::testing::TestWithParam<BadAnn> {};

TEST_P(AnnLoaderRejects, WithKeyAndLine) {
  try {
    loadFromText(GetParam().yaml);
    FAIL() << "accepted:\n" << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr(GetParam().message));
  }
}

INSTANTIATE_TEST_SUITE_P(
    AnnLoader, AnnLoaderRejects,
    ::testing::Values(
        BadAnn{"ann:\n  gamma: 0.05\n  gama: 0.1\n", "fake.yaml:3:3: ann.gama: unknown key"},
        BadAnn{"ann:\n  alpha0: 0.01\n  gamma: -0.05\n", "fake.yaml:3:10: ann.gamma: must not be negative, got '-0.05'"},
        BadAnn{"ann:\n  hidden_neurons: 0\n", "fake.yaml:2:19: ann.hidden_neurons: must be in [1, 5000], got '0'"},
        BadAnn{"ann:\n  hidden_neurons: 5001\n", "fake.yaml:2:19: ann.hidden_neurons: must be in [1, 5000]"},
        BadAnn{"ann:\n  hidden_neurons: 2.5\n", "fake.yaml:2:19: ann.hidden_neurons: expected an integer"},
        BadAnn{"ann:\n  alpha0: 20\n", "fake.yaml:2:11: ann.alpha0: must not exceed alpha_max (10), got 20"},
        BadAnn{"ann:\n  e_scale_m: 0\n", "fake.yaml:2:14: ann.e_scale_m: must be positive, got '0'"},
        BadAnn{"ann:\n  dead_zone_m: -0.1\n", "fake.yaml:2:16: ann.dead_zone_m: must not be negative, got '-0.1'"},
        BadAnn{"ann:\n  initial_weights: {mode: gaussian}\n",
               "fake.yaml:2:27: ann.initial_weights.mode: must be one of uniform, constant, got 'gaussian'"},
        BadAnn{"ann:\n  weight_bound: 1\n  initial_weights:\n    mode: constant\n    value: 2\n",
               "fake.yaml:5:12: ann.initial_weights.value: must be within +-weight_bound (1), got 2"},
        BadAnn{"ann:\n  initial_weights:\n    mode: constant\n    value: 0\n    seed: 3\n",
               "fake.yaml:5:11: ann.initial_weights.seed: only used with mode uniform"},
        BadAnn{"ann:\n  hidden_neurons: 3\n  hidden_weights: [[1, 1], [1, 1]]\n",
               "fake.yaml:3:19: ann.hidden_weights: expected one pair per hidden neuron (3), got a list of 2"},
        BadAnn{"ann:\n  hidden_weights: [1, x]\n", "fake.yaml:2:23: ann.hidden_weights: expected a finite number, got 'x'"},
        BadAnn{"ann:\n  adaptive_hidden:\n    enabled: true\n    rate: 0.1\n",
               "fake.yaml:4:5: ann.adaptive_hidden.rate: unknown key"},
        BadAnn{"ann:\n  hidden_weights: [5, 1]\n  adaptive_hidden: {enabled: true, bound: 3}\n",
               "fake.yaml:2:19: ann.hidden_weights: must lie within adaptive_hidden.bound (3), got [5, 1]"}));

}  // namespace
}  // namespace y6sim
