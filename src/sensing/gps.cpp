#include "y6sim/sensing/gps.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "y6sim/model/number_format.hpp"

namespace y6sim {
namespace {

constexpr double kTimeSlack_s = 1e-9;

}  // namespace

const char* toString(GpsFaultMode mode) {
  switch (mode) {
    case GpsFaultMode::kOff: return "off";
    case GpsFaultMode::kStuck: return "stuck";
    case GpsFaultMode::kDelayed: return "delayed";
    case GpsFaultMode::kNoise: return "noise";
    case GpsFaultMode::kJump: return "jump";
  }
  return "?";
}

GpsParams gpsPreset(const std::string& name) {
  GpsParams p;  // the defaults are rtk
  if (name == "rtk") return p;
  if (name == "ideal") {
    p.noise_std_h_m = p.noise_std_v_m = 0.0;
    p.bias_std_h_m = p.bias_std_v_m = 0.0;
    return p;
  }
  throw std::invalid_argument("unknown GPS preset '" + name + "' (expected rtk or ideal)");
}

Gps::Gps(const GpsParams& params, std::uint64_t seed) : params_(params), rng_(seed), history_(256) {
  if (!(params_.rate_hz > 0.0) || !(params_.latency_s >= 0.0) || !(params_.bias_tau_s > 0.0)) {
    throw std::invalid_argument("Gps: need rate_hz > 0, latency_s >= 0, bias_tau_s > 0");
  }
  phi_ = std::exp(-1.0 / (params_.rate_hz * params_.bias_tau_s));
  bias_std_ = Eigen::Vector3d(params_.bias_std_h_m, params_.bias_std_h_m, params_.bias_std_v_m);
  noise_std_ = Eigen::Vector3d(params_.noise_std_h_m, params_.noise_std_h_m, params_.noise_std_v_m);
  for (int i = 0; i < 3; ++i) bias_[i] = bias_std_[i] * rng_.normal();  // b_0 from the stationary law
  held_.resize(params_.faults.size());
}

double Gps::longestLatency() const {
  double extra = 0.0;
  for (const GpsFault& f : params_.faults) {
    if (f.mode == GpsFaultMode::kDelayed) extra = std::max(extra, f.extra_latency_s);
  }
  return params_.latency_s + extra;
}

void Gps::recordTruth(double t_s, const Eigen::Vector3d& p_W) {
  if (!history_.empty()) {
    TruthSample& last = history_.back();
    if (t_s < last.t_s) {
      throw std::invalid_argument("Gps::recordTruth: time " + numberText(t_s) + " s precedes the last sample at " +
                                  numberText(last.t_s) + " s");
    }
    if (t_s == last.t_s) {
      last.p_W = p_W;
      return;
    }
  }
  history_.push_back({t_s, p_W});
  // Keep one sample at or before the oldest time still needed: the next epoch's measurement time.
  const double needed = epochTime(next_k_) - longestLatency();
  while (history_.size() >= 2 && history_[1].t_s <= needed) history_.pop_front();
}

Eigen::Vector3d Gps::truthAt(double t_s) const {
  if (history_.empty()) throw std::logic_error("Gps: no truth recorded before the first fix");
  if (t_s <= history_.front().t_s) return history_.front().p_W;
  if (t_s >= history_.back().t_s) return history_.back().p_W;
  // Binary search for the last sample at or before t.
  std::size_t lo = 0, hi = history_.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (history_[mid].t_s <= t_s ? lo : hi) = mid;
  }
  const TruthSample& a = history_[lo];
  const TruthSample& b = history_[hi];
  const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
  return (1.0 - s) * a.p_W + s * b.p_W;
}

bool Gps::droppedAt(double t_s) const {
  for (const GpsDropout& d : params_.dropouts) {
    if (t_s >= d.start_s && t_s < d.end_s) return true;
  }
  for (const GpsFault& f : params_.faults) {
    if (f.mode == GpsFaultMode::kOff && t_s >= f.start_s && t_s < f.end_s) return true;
  }
  return false;
}

std::optional<GpsFix> Gps::poll(double t_s) {
  std::optional<GpsFix> out;
  while (epochTime(next_k_) <= t_s + kTimeSlack_s) {
    const double t_k = epochTime(next_k_);
    if (next_k_ > 0) {
      const double drive = std::sqrt(1.0 - phi_ * phi_);
      for (int i = 0; i < 3; ++i) bias_[i] = phi_ * bias_[i] + bias_std_[i] * drive * rng_.normal();
    }
    Eigen::Vector3d white;
    for (int i = 0; i < 3; ++i) white[i] = noise_std_[i] * rng_.normal();
    ++next_k_;
    if (droppedAt(t_k)) continue;
    GpsFix fix;
    fix.arrival_time_s = t_k;
    fix.measurement_time_s = t_k - params_.latency_s;
    fix.bias_W = bias_;
    double refers_to_s = fix.measurement_time_s;
    Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();
    int stuck = -1;
    for (std::size_t j = 0; j < params_.faults.size(); ++j) {
      const GpsFault& f = params_.faults[j];
      if (!(t_k >= f.start_s && t_k < f.end_s)) continue;
      switch (f.mode) {
        case GpsFaultMode::kOff: break;  // droppedAt
        case GpsFaultMode::kStuck: stuck = static_cast<int>(j); break;
        case GpsFaultMode::kDelayed: refers_to_s -= f.extra_latency_s; break;
        case GpsFaultMode::kNoise: white *= f.noise_scale; break;
        case GpsFaultMode::kJump: offset_W += f.offset_m; break;
      }
    }
    fix.error_W = bias_ + white;
    fix.p_W = truthAt(refers_to_s) + fix.error_W;
    if (refers_to_s != fix.measurement_time_s || stuck >= 0 || !offset_W.isZero()) {
      fix.p_W += offset_W;
      if (stuck >= 0) {
        std::optional<Eigen::Vector3d>& held = held_[static_cast<std::size_t>(stuck)];
        if (!held) held = last_p_W_ ? *last_p_W_ : fix.p_W;
        fix.p_W = *held;
      }
      // The error against the truth at the time the fix says it refers to (what the estimator uses).
      fix.error_W = fix.p_W - truthAt(fix.measurement_time_s);
    }
    last_p_W_ = fix.p_W;
    out = fix;
  }
  return out;
}

}  // namespace y6sim
