#include "y6sim/control/ann.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "y6sim/control/loaders.hpp"
#include "y6sim/model/random.hpp"

namespace y6sim {

namespace {

double signOf(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

[[noreturn]] void invalid(const std::string& what) { throw std::invalid_argument("AnnParams: " + what); }

/// v_i for neuron i from the params' compact form (empty, one pair, or N2 pairs).
std::array<double, 2> hiddenPair(const AnnParams& p, int i) {
  if (p.hidden_weights.empty()) return {1.0, 1.0};
  if (p.hidden_weights.size() == 1) return p.hidden_weights.front();
  return p.hidden_weights[static_cast<std::size_t>(i)];
}

}  // namespace

void validateAnnParams(const AnnParams& p) {
  if (p.hidden_neurons < 1 || p.hidden_neurons > 5000) invalid("hidden_neurons must be in [1, 5000], got " + numberText(p.hidden_neurons));
  const std::size_t nv = p.hidden_weights.size();
  if (nv > 1 && nv != static_cast<std::size_t>(p.hidden_neurons)) {
    invalid("hidden_weights must hold 0, 1 or hidden_neurons (" + numberText(p.hidden_neurons) + ") pairs, got " + numberText(static_cast<double>(nv)));
  }
  for (const auto& v : p.hidden_weights) {
    if (!std::isfinite(v[0]) || !std::isfinite(v[1])) invalid("hidden_weights must be finite");
    if (p.adaptive_hidden.enabled && (std::abs(v[0]) > p.adaptive_hidden.bound || std::abs(v[1]) > p.adaptive_hidden.bound)) {
      invalid("hidden_weights must lie within adaptive_hidden.bound " + numberText(p.adaptive_hidden.bound));
    }
  }
  if (!(p.weight_bound > 0.0) || !std::isfinite(p.weight_bound)) invalid("weight_bound must be positive, got " + numberText(p.weight_bound));
  const AnnInitialWeights& iw = p.initial_weights;
  if (iw.mode == AnnInitialWeights::Mode::Uniform && !(iw.max >= 0.0 && iw.max <= p.weight_bound)) {
    invalid("initial_weights.max must be in [0, weight_bound], got " + numberText(iw.max));
  }
  if (iw.mode == AnnInitialWeights::Mode::Constant && !(std::abs(iw.value) <= p.weight_bound)) {
    invalid("initial_weights.value must be within +-weight_bound, got " + numberText(iw.value));
  }
  if (!(p.alpha_max > 0.0) || !std::isfinite(p.alpha_max)) invalid("alpha_max must be positive, got " + numberText(p.alpha_max));
  if (!(p.alpha0 >= 0.0 && p.alpha0 <= p.alpha_max)) invalid("alpha0 must be in [0, alpha_max], got " + numberText(p.alpha0));
  if (!(p.gamma >= 0.0) || !std::isfinite(p.gamma)) invalid("gamma must be >= 0, got " + numberText(p.gamma));
  if (!(p.nu >= 0.0) || !std::isfinite(p.nu)) invalid("nu must be >= 0, got " + numberText(p.nu));
  if (!(p.e_scale_m > 0.0) || !std::isfinite(p.e_scale_m)) invalid("e_scale_m must be positive, got " + numberText(p.e_scale_m));
  if (!(p.de_scale_m_s > 0.0) || !std::isfinite(p.de_scale_m_s)) invalid("de_scale_m_s must be positive, got " + numberText(p.de_scale_m_s));
  if (!(p.eps > 0.0) || !std::isfinite(p.eps)) invalid("eps must be positive, got " + numberText(p.eps));
  if (!(p.dead_zone_m >= 0.0) || !std::isfinite(p.dead_zone_m)) invalid("dead_zone_m must be >= 0, got " + numberText(p.dead_zone_m));
  const AnnAdaptiveHidden& a = p.adaptive_hidden;
  if (!(a.alpha_v >= 0.0) || !std::isfinite(a.alpha_v)) invalid("adaptive_hidden.alpha_v must be >= 0, got " + numberText(a.alpha_v));
  if (!(a.bound > 0.0) || !std::isfinite(a.bound)) invalid("adaptive_hidden.bound must be positive, got " + numberText(a.bound));
  if (!(a.eps > 0.0) || !std::isfinite(a.eps)) invalid("adaptive_hidden.eps must be positive, got " + numberText(a.eps));
}

AnnParams loadAnnParams(ConfigMap& m) {
  AnnParams p;
  p.hidden_neurons = m.integer("hidden_neurons", 1, 5000, p.hidden_neurons);

  if (m.has("hidden_weights")) {
    // Either one pair [a, b] for every neuron, or a list of N2 pairs [[a, b], ...].
    const YAML::Node v = m.node("hidden_weights");
    if (!v.IsSequence() || v.size() == 0) m.failAt(v, "hidden_weights", "expected a pair [v1, v2] or a list of pairs", describeNode(v));
    auto pairOf = [&m](const YAML::Node& n) {
      std::array<double, 2> out{};
      if (!n.IsSequence() || n.size() != 2) m.failAt(n, "hidden_weights", "expected a pair [v1, v2]", describeNode(n));
      for (std::size_t j = 0; j < 2; ++j) {
        const YAML::Node& s = n[j];
        if (!s.IsScalar() || !YAML::convert<double>::decode(s, out[j]) || !std::isfinite(out[j])) {
          m.failAt(s, "hidden_weights", "expected a finite number", describeNode(s));
        }
      }
      return out;
    };
    if (v[0].IsSequence()) {
      if (v.size() != static_cast<std::size_t>(p.hidden_neurons)) {
        m.failAt(v, "hidden_weights", "expected one pair per hidden neuron (" + std::to_string(p.hidden_neurons) + ")",
                 describeNode(v));
      }
      for (const auto& item : v) p.hidden_weights.push_back(pairOf(item));
    } else {
      p.hidden_weights.push_back(pairOf(v));
    }
  }

  const std::string time_base = m.choice("time_base", {"continuous", "per_update"}, "continuous");
  p.time_base = time_base == "per_update" ? AnnTimeBase::kPerUpdate : AnnTimeBase::kContinuous;
  if (m.has("dt_s") && p.time_base != AnnTimeBase::kPerUpdate) {
    m.failConflict("dt_s", "time_base", "only used with time_base: per_update");
  }
  p.dt_s = m.inRange("dt_s", 1e-9, 1.0, p.dt_s);
  p.alpha_rate_factor = m.nonNegative("alpha_rate_factor", p.alpha_rate_factor);
  p.freeze_on_saturation = m.boolean("freeze_on_saturation", p.freeze_on_saturation);
  p.dead_zone_m = m.nonNegative("dead_zone_m", p.dead_zone_m);
  p.alpha0 = m.nonNegative("alpha0", p.alpha0);
  p.gamma = m.nonNegative("gamma", p.gamma);
  p.nu = m.nonNegative("nu", p.nu);
  p.alpha_max = m.positive("alpha_max", p.alpha_max);
  if (p.alpha0 > p.alpha_max) m.fail("alpha0", "must not exceed alpha_max (" + numberText(p.alpha_max) + ")", numberText(p.alpha0));
  p.weight_bound = m.positive("weight_bound", p.weight_bound);
  p.e_scale_m = m.positive("e_scale_m", p.e_scale_m);
  p.de_scale_m_s = m.positive("de_scale_m_s", p.de_scale_m_s);
  p.eps = m.positive("eps", p.eps);

  // Initial weights must start inside the bound the learning law keeps them in.
  if (m.has("initial_weights")) {
    ConfigMap iw = m.map("initial_weights");
    const std::string mode = iw.choice("mode", {"uniform", "constant"}, "uniform");
    const std::string bound = "weight_bound (" + numberText(p.weight_bound) + ")";
    if (mode == "uniform") {
      p.initial_weights.mode = AnnInitialWeights::Mode::Uniform;
      p.initial_weights.max = iw.nonNegative("max", p.initial_weights.max);
      if (p.initial_weights.max > p.weight_bound) iw.fail("max", "must not exceed " + bound, numberText(p.initial_weights.max));
      p.initial_weights.seed = iw.seed("seed", p.initial_weights.seed);
      if (iw.has("value")) iw.fail("value", "only used with mode constant");
    } else {
      p.initial_weights.mode = AnnInitialWeights::Mode::Constant;
      p.initial_weights.value = iw.number("value");
      if (std::abs(p.initial_weights.value) > p.weight_bound) {
        iw.fail("value", "must be within +-" + bound, numberText(p.initial_weights.value));
      }
      if (iw.has("max")) iw.fail("max", "only used with mode uniform");
      if (iw.has("seed")) iw.fail("seed", "only used with mode uniform");
    }
    iw.finish();
  } else if (p.initial_weights.max > p.weight_bound) {
    m.fail("weight_bound", "must be at least the default initial_weights.max (" + numberText(p.initial_weights.max) + ")",
           numberText(p.weight_bound));
  }

  if (m.has("adaptive_hidden")) {
    // Our extension, not the paper's.
    ConfigMap a = m.map("adaptive_hidden");
    p.adaptive_hidden.enabled = a.boolean("enabled", p.adaptive_hidden.enabled);
    p.adaptive_hidden.alpha_v = a.nonNegative("alpha_v", p.adaptive_hidden.alpha_v);
    p.adaptive_hidden.bound = a.positive("bound", p.adaptive_hidden.bound);
    p.adaptive_hidden.eps = a.positive("eps", p.adaptive_hidden.eps);
    a.finish();
    if (p.adaptive_hidden.enabled) {
      for (const auto& v : p.hidden_weights) {
        if (std::abs(v[0]) > p.adaptive_hidden.bound || std::abs(v[1]) > p.adaptive_hidden.bound) {
          m.fail("hidden_weights", "must lie within adaptive_hidden.bound (" + numberText(p.adaptive_hidden.bound) + ")",
                 "[" + numberText(v[0]) + ", " + numberText(v[1]) + "]");
        }
      }
    }
  }
  m.finish();
  validateAnnParams(p);
  return p;
}

AnnAxis::AnnAxis(const AnnParams& p, std::string_view stream) : params_(p) {
  validateAnnParams(p);
  const auto n = static_cast<std::size_t>(p.hidden_neurons);
  w_init_.resize(n);
  v1_init_.resize(n);
  v2_init_.resize(n);
  if (p.initial_weights.mode == AnnInitialWeights::Mode::Uniform) {
    Rng rng(stream.empty() ? p.initial_weights.seed : deriveSeed(p.initial_weights.seed, stream));
    for (double& w : w_init_) w = rng.uniform(0.0, p.initial_weights.max);
  } else {
    std::fill(w_init_.begin(), w_init_.end(), p.initial_weights.value);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::array<double, 2> v = hiddenPair(p, static_cast<int>(i));
    v1_init_[i] = v[0];
    v2_init_[i] = v[1];
  }
  hbar_.resize(n);
  reset();
}

void AnnAxis::reset() {
  w_ = w_init_;
  v1_ = v1_init_;
  v2_ = v2_init_;
  std::fill(hbar_.begin(), hbar_.end(), 0.0);
  alpha_ = params_.alpha0;
  u_ann_ = 0.0;
  sum_h_ = 0.0;
  held_ = false;
}

double AnnAxis::update(double u_pd, double e, double de_dt, double dt_real, bool learn) {
  const double dt = params_.time_base == AnnTimeBase::kPerUpdate && dt_real > 0.0 ? params_.dt_s : dt_real;
  const std::size_t n = w_.size();
  const double x1 = std::clamp(e / params_.e_scale_m, -1.0, 1.0);
  const double x2 = std::clamp(de_dt / params_.de_scale_m_s, -1.0, 1.0);
  const bool positive_activations = params_.adaptive_hidden.enabled;

  // Hidden layer: h_i stored in hbar_ until the sum is known.
  double sum_h = 0.0;
  double* hb = hbar_.data();
  const double* v1 = v1_.data();
  const double* v2 = v2_.data();
  if (positive_activations) {
    for (std::size_t i = 0; i < n; ++i) {
      hb[i] = std::exp(v1[i] * x1 + v2[i] * x2);
      sum_h += hb[i];
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      hb[i] = v1[i] * x1 + v2[i] * x2;
      sum_h += hb[i];
    }
  }
  sum_h_ = sum_h;

  // eps guard (and garbage-in guard: controllers do not throw in the loop): hold the output,
  // change nothing. Non-finite inputs also land here because comparisons with NaN are false.
  if (!(std::abs(sum_h) >= params_.eps) || !std::isfinite(sum_h) || !std::isfinite(u_pd) || !(dt > 0.0) ||
      !std::isfinite(dt)) {
    held_ = true;
    return u_ann_;
  }
  held_ = false;

  // Output with the weights of the start of the step.
  const double inv_sum = 1.0 / sum_h;
  double* w = w_.data();
  double u = 0.0;
  double hh = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    hb[i] *= inv_sum;
    u += hb[i] * w[i];
    hh += hb[i] * hb[i];
  }
  u_ann_ = u;
  // The dead zone: no learning near the reference (0, the default, never holds: |e| < 0 is false).
  if (!learn || std::abs(e) < params_.dead_zone_m) return u_ann_;

  const double sign_upd = signOf(u_pd);
  // Extension first: its gradient uses the start-of-step weights w_i and output u_ANN.
  if (positive_activations && params_.adaptive_hidden.alpha_v > 0.0 && sign_upd != 0.0) adaptHidden(sign_upd, x1, x2, dt);

  // dw_i/dt = -alpha hbar_i / (hbar . hbar) sign(u_PD), explicit Euler, clipped to +-B_w.
  // hh > 0 here: sum hbar_i = 1 implies hbar . hbar >= 1/N2.
  const double step = -alpha_ * dt * sign_upd / hh;
  const double bw = params_.weight_bound;
  for (std::size_t i = 0; i < n; ++i) w[i] = std::clamp(w[i] + step * hb[i], -bw, bw);

  // dalpha/dt = gamma |u_PD| - nu gamma alpha, clipped to [0, alpha_max].
  alpha_ += dt * params_.gamma * (params_.alpha_rate_factor * std::abs(u_pd) - params_.nu * alpha_);
  alpha_ = std::clamp(alpha_, 0.0, params_.alpha_max);
  return u_ann_;
}

void AnnAxis::adaptHidden(double sign_upd, double x1, double x2, double dt) {
  // g_ij = (w_i - u_ANN) x_j / sum h, |g|^2 = sum_i (w_i - u_ANN)^2 (x1^2 + x2^2) / (sum h)^2.
  // For h_i = exp(v_i . x) the exact gradient du_ANN/dv_ij is h_i times g_ij: g is the gradient
  // scaled by the positive 1/h_i per neuron, so it keeps the sign pattern and is a descent
  // direction for u_ANN toward -sign(u_PD).
  const std::size_t n = w_.size();
  const double* w = w_.data();
  const double inv_sum = 1.0 / sum_h_;
  double dev2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = w[i] - u_ann_;
    dev2 += d * d;
  }
  const double g2 = dev2 * (x1 * x1 + x2 * x2) * inv_sum * inv_sum;
  // dv_ij = dt * (-alpha_v sign(u_PD) g_ij / (|g|^2 + eps_v)) = (w_i - u_ANN) x_j * k.
  const double k = -dt * params_.adaptive_hidden.alpha_v * sign_upd * inv_sum / (g2 + params_.adaptive_hidden.eps);
  const double bv = params_.adaptive_hidden.bound;
  double* v1 = v1_.data();
  double* v2 = v2_.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (w[i] - u_ann_) * k;
    v1[i] = std::clamp(v1[i] + d * x1, -bv, bv);
    v2[i] = std::clamp(v2[i] + d * x2, -bv, bv);
  }
}

}  // namespace y6sim
