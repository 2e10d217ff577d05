// Rotor faults on a schedule (docs/faults.md): what the truth model flies and what the flight
// controller is told, at each inner tick.
//
// A fault acts on one rotor over [start_s, end_s) (end_s infinite: to the end of the flight):
//   loss   thrust and reaction torque scaled by an effectiveness e in [0, 1] (0: a lost
//          propeller); with ramp_s > 0 the scale falls linearly from 1 at start_s to e at
//          start_s + ramp_s. It acts through the rotor's efficiency eta (model/vehicle.hpp),
//          which scales thrust and torque alike; the rotor keeps spinning (its drag stays).
//   stuck  the rotor's speed command is held at `stuck_speed_rad_s`, or at the rotor's speed at
//          the fault's first tick when absent; the motor lag still acts, so a given speed is
//          reached with the motor's time constant.
//   off    the motor stops: its command is 0 and its lowest speed omega_min is lifted, so the
//          rotor spins down with its lag (tau_down) to standstill.
// The effect is applied per inner tick (evaluated at the tick's start and held over it, like the
// rotor commands). When a fault ends, the rotor is given back to its controller as it is.
//
// Detection: a fault with `detected` is known to the flight controller from start_s +
// detection_delay_s to end_s. The controller's known effectiveness of that rotor is then e for a
// loss and 0 for stuck and off (a stuck rotor is allocated as if lost: its thrust is a
// disturbance the position loop absorbs). Undetected faults change only the truth.
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "y6sim/model/vehicle.hpp"

namespace y6sim {

enum class RotorFaultMode { kLoss, kStuck, kOff };

const char* toString(RotorFaultMode mode);  ///< "loss", "stuck", "off"

struct RotorFault {
  int rotor = 0;  ///< 0-based index into the rotor table (the YAML's `rotor` is 1-based)
  RotorFaultMode mode = RotorFaultMode::kLoss;
  double start_s = 0.0;                                       ///< onset (s)
  double end_s = std::numeric_limits<double>::infinity();     ///< first time without it (s)
  double ramp_s = 0.0;                                        ///< loss: length of the linear fall to e (s)
  double effectiveness = 0.0;                                 ///< loss: e in [0, 1]
  std::optional<double> stuck_speed_rad_s;                    ///< stuck: the held speed; absent: the speed at onset
  bool detected = false;                                      ///< the flight controller is told
  double detection_delay_s = 0.0;                             ///< from onset until it is told (s)
};

/// What the faults do at one tick.
struct RotorCondition {
  RotorArray effectiveness;  ///< truth scale of each rotor's thrust and torque (1: healthy)
  RotorArray command;        ///< the command that replaces the controller's; NaN: the controller's
  std::vector<bool> stopped; ///< the rotor's motor is off (omega_min lifted)
};

/// The schedule of one run's rotor faults on a vehicle of `rotors` rotors.
class RotorFaultSchedule final {
 public:
  RotorFaultSchedule() = default;
  RotorFaultSchedule(std::vector<RotorFault> faults, int rotors);

  bool empty() const { return faults_.empty(); }
  /// The truth condition at time t (s); `speeds_rad_s` are the rotor speeds now (a stuck fault
  /// without a given speed holds the speed of its first tick).
  RotorCondition conditionAt(double t_s, const RotorArray& speeds_rad_s);
  /// The effectiveness of each rotor as the flight controller knows it at t (1: healthy or not
  /// detected yet).
  RotorArray knownAt(double t_s) const;
  const std::vector<RotorFault>& faults() const { return faults_; }

 private:
  std::vector<RotorFault> faults_;
  std::vector<std::optional<double>> held_rad_s_;  ///< per fault: the speed a stuck fault holds
  int rotors_ = 0;
};

/// The truth vehicle under a condition: each rotor's efficiency scaled by its effectiveness and
/// omega_min lifted to 0 for a stopped motor.
VehicleParams faultedVehicle(const VehicleParams& healthy, const RotorCondition& c);

}  // namespace y6sim
