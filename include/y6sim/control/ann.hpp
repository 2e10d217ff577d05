// The paper's ANN for one axis, trained online by the sliding-mode learning rule (docs/ann.md).
//
// Inputs per controller step: the PD output u_PD (m/s^2, the sliding variable S = u_PD of eq. 14),
// the error e = p_ref - p (m), its rate de/dt = v_ref - v (m/s) and the step dt (s). Output: u_ANN
// (m/s^2); the controller applies a_des = u_PD - u_ANN. Per step:
//   x      = [clip(e / e_s, -1, 1), clip(de/dt / de_s, -1, 1)]
//   h_i    = v_i . x  (linear, i = 1..N2)        hbar_i = h_i / sum_j h_j
//   u_ANN  = sum_i hbar_i w_i
//   w_i   += dt * (-alpha hbar_i / (hbar . hbar) sign(u_PD)),   w_i clipped to [-B_w, B_w]
//   alpha += dt * gamma (k |u_PD| - nu alpha),                  alpha clipped to [0, alpha_max]
// with k = alpha_rate_factor (1; the authors' code has 2), no learning step while |e| < dead_zone_m
// (0: off, the paper's law), and dt the real interval
// (time_base: continuous) or the fixed dt_s of every update (time_base: per_update, the authors'
// convention: 1 ms per call at about 30 calls per second).
// Order within a step (explicit Euler of the continuous law, zero-order hold): the output is
// computed from the weights and alpha of the start of the step, then weights and alpha advance
// with that step's u_PD and hbar. So u_ANN(t_k) never depends on u_PD(t_k), and
// alpha(t_k) = alpha_0 + gamma sum_{j<k} |u_PD(t_j)| dt (left Riemann sum) while unclipped and nu = 0.
// When |sum h| < eps the step is skipped entirely: the output is held at its previous value and
// neither the weights nor alpha change.
//
// With the default v_i = (1, 1) every hbar_i = 1/N2, so u_ANN is the mean of the weights and
// du_ANN/dt = -alpha sign(u_PD) for any N2: the inputs only gate the update.
//
// Extension (OURS, not the paper's; off by default): adaptive hidden weights. Activations become
// positive, h_i = exp(v_i . x), so sum h > 0 and hbar is a convex weighting; the hidden weights
// follow g_ij = (w_i - u_ANN) x_j / sum h, dv_ij/dt = -alpha_v sign(u_PD) g_ij / (|g|^2 + eps_v),
// v clipped to [-B_v, B_v], with their own rate alpha_v. With v_i = (1, 1) and equal weights g = 0
// and the extension reproduces the paper's law.
//
// All storage is allocated at construction; update() does not allocate.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace y6sim {

/// How the output weights w_i start.
struct AnnInitialWeights {
  enum class Mode { Uniform, Constant };
  Mode mode = Mode::Uniform;
  double max = 1e-3;        ///< Uniform: w_i drawn in [0, max) (m/s^2), max <= B_w
  double value = 0.0;       ///< Constant: every w_i = value (m/s^2), |value| <= B_w
  std::uint64_t seed = 1;   ///< Uniform: seed of the draw (see AnnAxis's `stream`)
};

/// Our extension, not the paper's: online adaptation of the hidden weights v_i.
struct AnnAdaptiveHidden {
  bool enabled = false;  ///< off: the paper's linear, fixed hidden layer
  double alpha_v = 0.01;  ///< learning rate of v (1/s; v is dimensionless)
  double bound = 3.0;     ///< B_v: every v_ij clipped to [-B_v, B_v] (dimensionless)
  double eps = 1e-4;      ///< eps_v in |g|^2 + eps_v ((m/s^2)^2), > 0
};

/// Which step length the learning law integrates with (docs/ann.md, "Time base").
enum class AnnTimeBase {
  kContinuous,  ///< the real interval between controller updates (the continuous-time law)
  kPerUpdate,   ///< a fixed dt_s per update, whatever the real interval (the authors' code: 1 ms)
};

struct AnnParams {
  // Time base
  AnnTimeBase time_base = AnnTimeBase::kContinuous;
  double dt_s = 1e-3;             ///< per_update: the step of every update (s)
  double alpha_rate_factor = 1.0;  ///< k in dalpha/dt = k gamma |u_PD| - ...; the authors' code has 2
  bool freeze_on_saturation = false;  ///< no learning at updates whose mapping saturated (tilt or thrust)
  double dead_zone_m = 0.0;  ///< no learning at updates with |e| < dead_zone_m on the axis (m); 0: off
  // Structure
  int hidden_neurons = 3;  ///< N2, 1..5000
  /// Hidden weights v_i = (v_i1 on e/e_s, v_i2 on de/dt/de_s), dimensionless. Empty: every
  /// v_i = (1, 1) (the authors' public code); one pair: used for every neuron; else N2 pairs.
  std::vector<std::array<double, 2>> hidden_weights;
  AnnInitialWeights initial_weights;
  // Learning law
  double alpha0 = 0.01;     ///< alpha_0, initial learning rate (m/s^3), in [0, alpha_max]
  double gamma = 0.05;      ///< gamma, growth of alpha per |u_PD| (s^-2), >= 0
  double nu = 0.0;          ///< nu, leakage of alpha (s), >= 0 (0 in the paper)
  double alpha_max = 10.0;  ///< alpha clipped to [0, alpha_max] (m/s^3)
  double weight_bound = 10.0;  ///< B_w: every w_i clipped to [-B_w, B_w] (m/s^2)
  // Input scaling
  double e_scale_m = 1.0;       ///< e_s: x_1 = clip(e / e_s, -1, 1) (m)
  double de_scale_m_s = 1.0;    ///< de_s: x_2 = clip(de/dt / de_s, -1, 1) (m/s)
  double eps = 1e-6;            ///< update skipped when |sum h| < eps (dimensionless)
  AnnAdaptiveHidden adaptive_hidden;  ///< our extension, off by default
};

/// Throws std::invalid_argument if `p` breaks a rule the `ann:` block's reader (loadAnnParams,
/// control/loaders.hpp) enforces (for code-built params).
void validateAnnParams(const AnnParams& p);

class AnnAxis final {
 public:
  /// Validates `p` (std::invalid_argument) and allocates all storage. The uniform initial weights
  /// use p.initial_weights.seed directly when `stream` is empty, else deriveSeed(seed, stream),
  /// so the x, y and z axes of one controller can share one AnnParams and still differ.
  explicit AnnAxis(const AnnParams& p, std::string_view stream = {});

  /// One controller step; returns u_ANN (m/s^2). With `learn` false (freeze_on_saturation) or
  /// |e| < dead_zone_m the output is computed but the weights and alpha stay. Never throws,
  /// never allocates.
  double update(double u_pd, double e, double de_dt, double dt, bool learn = true);

  /// Back to the initial weights, hidden weights and alpha_0, with the held output 0.
  void reset();

  const AnnParams& params() const { return params_; }
  double uAnn() const { return u_ann_; }        ///< last output u_ANN (m/s^2); 0 before the first step
  double alpha() const { return alpha_; }       ///< learning rate for the next step (m/s^3)
  double lastSumH() const { return sum_h_; }    ///< sum_j h_j of the last step (dimensionless)
  bool lastHeld() const { return held_; }       ///< the last step was skipped by the eps guard
  const std::vector<double>& weights() const { return w_; }   ///< w_i (m/s^2)
  const std::vector<double>& hbar() const { return hbar_; }   ///< hbar_i of the last step
  const std::vector<double>& hiddenWeights1() const { return v1_; }  ///< v_i1 (on e/e_s)
  const std::vector<double>& hiddenWeights2() const { return v2_; }  ///< v_i2 (on de/dt/de_s)

 private:
  void adaptHidden(double sign_upd, double x1, double x2, double dt);

  AnnParams params_;
  // Initial values, kept for reset()
  std::vector<double> w_init_, v1_init_, v2_init_;
  // States
  std::vector<double> w_;     ///< output weights w_i (m/s^2)
  std::vector<double> v1_;    ///< hidden weights on x_1
  std::vector<double> v2_;    ///< hidden weights on x_2
  std::vector<double> hbar_;  ///< normalised activations of the last step (h_i before normalising)
  double alpha_ = 0.0;        ///< learning rate (m/s^3)
  double u_ann_ = 0.0;        ///< last output (m/s^2)
  double sum_h_ = 0.0;        ///< sum of h_i of the last step
  bool held_ = false;         ///< the last step was skipped by the eps guard
};

}  // namespace y6sim
