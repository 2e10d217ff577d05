#include "y6sim/model/rotor_faults.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace y6sim {

const char* toString(RotorFaultMode mode) {
  switch (mode) {
    case RotorFaultMode::kLoss: return "loss";
    case RotorFaultMode::kStuck: return "stuck";
    case RotorFaultMode::kOff: return "off";
  }
  return "?";
}

RotorFaultSchedule::RotorFaultSchedule(std::vector<RotorFault> faults, int rotors)
    : faults_(std::move(faults)), held_rad_s_(faults_.size()), rotors_(rotors) {
  for (const RotorFault& f : faults_) {
    if (f.rotor < 0 || f.rotor >= rotors) throw std::invalid_argument("RotorFaultSchedule: rotor index out of range");
  }
}

namespace {

/// The fault acts at t: start <= t < end (a zero-length fault never does).
bool active(const RotorFault& f, double t_s) { return t_s >= f.start_s && t_s < f.end_s; }

}  // namespace

RotorCondition RotorFaultSchedule::conditionAt(double t_s, const RotorArray& speeds_rad_s) {
  RotorCondition c;
  c.effectiveness = RotorArray::Ones(rotors_);
  c.command = RotorArray::Constant(rotors_, std::nan(""));
  c.stopped.assign(static_cast<std::size_t>(rotors_), false);
  for (std::size_t k = 0; k < faults_.size(); ++k) {
    const RotorFault& f = faults_[k];
    if (!active(f, t_s)) continue;
    const int i = f.rotor;
    switch (f.mode) {
      case RotorFaultMode::kLoss: {
        const double s = f.ramp_s > 0.0 ? std::min(1.0, (t_s - f.start_s) / f.ramp_s) : 1.0;
        c.effectiveness[i] *= 1.0 + s * (f.effectiveness - 1.0);
        break;
      }
      case RotorFaultMode::kStuck:
        if (!held_rad_s_[k]) held_rad_s_[k] = f.stuck_speed_rad_s.value_or(speeds_rad_s[i]);
        c.command[i] = *held_rad_s_[k];
        break;
      case RotorFaultMode::kOff:
        c.command[i] = 0.0;
        c.stopped[static_cast<std::size_t>(i)] = true;
        break;
    }
  }
  return c;
}

RotorArray RotorFaultSchedule::knownAt(double t_s) const {
  RotorArray known = RotorArray::Ones(rotors_);
  for (const RotorFault& f : faults_) {
    if (!f.detected || !active(f, t_s) || t_s < f.start_s + f.detection_delay_s) continue;
    known[f.rotor] *= f.mode == RotorFaultMode::kLoss ? f.effectiveness : 0.0;
  }
  return known;
}

VehicleParams faultedVehicle(const VehicleParams& healthy, const RotorCondition& c) {
  VehicleParams p = healthy;
  for (int i = 0; i < c.effectiveness.size(); ++i) {
    Rotor& r = p.rotors[static_cast<std::size_t>(i)];
    r.efficiency *= c.effectiveness[i];
    if (c.stopped[static_cast<std::size_t>(i)]) r.omega_min_rad_s = 0.0;
  }
  return p;
}

}  // namespace y6sim
