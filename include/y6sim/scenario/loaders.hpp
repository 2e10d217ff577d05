// Readers of the YAML blocks of the layers below: `vehicle:`, `wind:`, `gps:` and `estimator:`,
// and of the scenario's own: `trajectory:`, the environment blocks and `faults:`. Not installed
// (cmake/install.cmake), like every header that names ConfigMap (control/loaders.hpp has the
// control layer's readers).
//
// Each reads the map it is given strictly (ConfigMap: every key read, unknown keys rejected),
// validates the values against the model's rules, calls `finish()` and returns the plain
// parameter struct of the model (vehicle.hpp, wind.hpp, gps.hpp, estimator.hpp). They live in the
// scenario layer so that model/, environment/ and sensing/ never see YAML (docs/architecture.md).
// Errors are ConfigErrors of the form `file:line:col: key: what is wrong, got X`. The blocks'
// keys, units and defaults are listed in docs/models.md and docs/environment.md.
#pragma once

#include <string>

#include "y6sim/config/config.hpp"
#include "y6sim/environment/wind.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/sensing/estimator.hpp"
#include "y6sim/sensing/gps.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/scenario/trajectory.hpp"

namespace y6sim {

/// Reads `vehicle:` (the map passed in), validates it and calls `finish()`. Rejects, besides
/// bad values, a vehicle that cannot hover with yaw balanced or hold 45 deg of tilt.
VehicleParams loadVehicle(ConfigMap& m);
/// The `vehicle:` block of a file after its includes: a vehicle file (nothing else at the top
/// level), or a scenario or fragment, which is then checked whole as `validate` checks it.
VehicleParams loadVehicleFile(const std::string& path);

/// Reads the `wind:` block (the map passed in), validates it and calls `finish()`.
/// `default_turbulence_altitude_m` (the trajectory altitude) is h when `turbulence_altitude_m`
/// is absent.
WindParams loadWind(ConfigMap& m, double default_turbulence_altitude_m);

/// Reads the `gps:` block: `preset` (rtk|ideal, default rtk) then overrides of any field.
GpsParams loadGps(ConfigMap& m);

/// Reads the `estimator:` block, starting from estimatorDefaults(gps); checks that history_s
/// covers the GPS latency plus one fix interval.
/// `gps_map` (optional): the scenario's gps block, blamed when the history the estimator keeps
/// by default is too short for the GPS latency written there.
EstimatorParams loadEstimator(ConfigMap& m, const GpsParams& gps, const ConfigMap* gps_map = nullptr);

/// Reads a `trajectory:` block (the map passed in) and calls `finish()` on it and every element.
/// `kind:` is one of the registered kinds (trajectoryKindNames()) or sequence; keys per kind in
/// docs/trajectories.md. A file named by a kind (a CSV) is relative to the YAML file naming it.
/// Every problem is a ConfigError `file:line:col: key: what, got X`.
std::unique_ptr<Trajectory> loadTrajectory(ConfigMap& m);

/// Reads the wind, gps, estimator, rates and integrator blocks into `sc.setup` (scenario and
/// fragment files share it); `altitude` is the default turbulence altitude (m).
void loadEnvironmentBlocks(ConfigMap& root, double altitude, Scenario& sc);

/// Reads the scenario's `faults:` list (scenario/faults.hpp, docs/faults.md) into sc.setup: the
/// rotor faults, the GPS and IMU faults of the sensors, the gusts of the wind and one FaultSpec per
/// entry. Needs the vehicle, the wind, gps and estimator blocks read first; `flown_s` is the
/// flight's length (a fault must start inside it). Refuses contradictory overlaps on one target.
void loadFaults(ConfigMap& root, double flown_s, Scenario& sc);

/// The merged YAML tree of a file and its includes, with the origin of each key (exposed for
/// `validate` and tests).
struct MergedYaml {
  YAML::Node root;
  std::shared_ptr<ConfigOrigins> origins;
  std::shared_ptr<ValuesBeneath> beneath;  ///< what each distribution replaced (config.hpp)
};
MergedYaml loadMergedYaml(const std::string& path, const std::vector<ConfigOverride>& overrides = {},
                          const std::vector<std::string>& includes = {});

}  // namespace y6sim
