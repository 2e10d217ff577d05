// `y6sim trajectory check FILE` and `y6sim trajectory sample FILE`: the feasibility of a reference
// for the scenario's vehicle (scenario/feasibility.hpp), and the reference written as CSV in the
// format the `samples` kind reads (docs/trajectories.md, "Feasibility" and "samples").
//
// FILE is a scenario (its trajectory and vehicle, includes and --set applied) or a trajectory
// file: a YAML map that is a `trajectory:` block by itself (it has `kind:`), checked against the
// vehicle of --vehicle.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "cli/commands.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/scenario/feasibility.hpp"
#include "y6sim/scenario/loaders.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/output.hpp"

namespace y6sim::cli {
namespace {

struct TrajectoryOptions {
  std::string file;
  std::vector<std::string> sets;  ///< --set KEY=VALUE (scenarios)
  std::string vehicle;            ///< --vehicle FILE (trajectory files)
  double rate_hz = 100.0;         ///< sample: rows per second
  std::string out;                ///< sample: CSV file (stdout when empty)
  double tilt_max_deg = 50.0;     ///< check: tilt limit (deg)
};

/// The trajectory of FILE and, for a scenario, its vehicle.
struct Loaded {
  std::shared_ptr<const Trajectory> trajectory;
  std::optional<VehicleParams> vehicle;
};

Loaded load(const TrajectoryOptions& o) {
  Loaded l;
  const YAML::Node root = loadYamlFile(o.file);
  if (root.IsMap() && root["kind"]) {
    if (!o.sets.empty()) throw std::invalid_argument(o.file + ": --set applies to scenarios, not trajectory files");
    ConfigMap m(root, o.file, "");
    l.trajectory = loadTrajectory(m);
  } else {
    std::vector<ConfigOverride> overrides;
    for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
    const Scenario sc = loadScenario(o.file, overrides);
    l.trajectory = sc.setup.trajectory;
    l.vehicle = sc.setup.vehicle;
  }
  if (!o.vehicle.empty()) l.vehicle = loadVehicleFile(o.vehicle);
  return l;
}

int runCheck(const TrajectoryOptions& o) {
  const Loaded l = load(o);
  if (!l.vehicle) throw std::invalid_argument(o.file + ": a trajectory file is checked against a vehicle: give --vehicle FILE");
  FeasibilityLimits limits;
  limits.tilt_max_deg = o.tilt_max_deg;
  const FeasibilityReport r = checkFeasibility(*l.trajectory, *l.vehicle, limits);
  std::cout << o.file << ": " << numberText(l.trajectory->duration_s()) << " s, path " << numberText(l.trajectory->pathLength_m())
            << " m, " << r.corners << " velocity jump" << (r.corners == 1 ? "" : "s") << " (corners) and " << r.yaw_steps
            << " yaw step" << (r.yaw_steps == 1 ? "" : "s") << ", not judged\n";
  std::cout << std::left << std::setw(16) << "quantity" << std::right << std::setw(12) << "peak" << std::setw(10) << "at t (s)"
            << std::setw(12) << "limit" << "  unit    verdict\n";
  for (const FeasibilityItem& i : r.items) {
    std::cout << std::left << std::setw(16) << i.name << std::right << std::setw(12) << formatNumber(i.peak, 5) << std::setw(10)
              << formatNumber(i.t_s, 4) << std::setw(12) << (std::isnan(i.limit) ? "-" : formatNumber(i.limit, 5)) << "  "
              << std::left << std::setw(8) << i.unit
              << (std::isnan(i.limit) || i.name == "rotor_speed_min" ? "reported" : i.ok ? "ok" : "EXCEEDED") << std::right
              << "\n";
  }
  std::cout << (r.feasible() ? "feasible\n" : "infeasible: " + r.firstViolation() + "\n");
  return r.feasible() ? 0 : 1;
}

int runSample(const TrajectoryOptions& o) {
  if (!(o.rate_hz > 0.0) || o.rate_hz > 10000.0) throw std::invalid_argument("--rate must be in (0, 10000] Hz");
  const Loaded l = load(o);
  const Trajectory& tr = *l.trajectory;
  std::ostringstream csv;
  csv << "t,x,y,z,yaw,vx,vy,vz,ax,ay,az\n";
  const auto n = static_cast<long>(std::floor(tr.duration_s() * o.rate_hz + 1e-9));
  if (n > 10000000) throw std::invalid_argument("--rate gives more than 10^7 rows");
  for (long k = 0; k <= n + 1; ++k) {
    // Every multiple of 1 / rate, and the end itself when it falls between two.
    double t = static_cast<double>(k) / o.rate_hz;
    if (k == n + 1) {
      if (tr.duration_s() - static_cast<double>(n) / o.rate_hz <= 1e-9) break;
      t = tr.duration_s();
    }
    const ReferenceSample r = tr.sample(t);
    csv << formatNumber(t, 17) << ',' << formatNumber(r.p_W.x(), 17) << ',' << formatNumber(r.p_W.y(), 17) << ','
        << formatNumber(r.p_W.z(), 17) << ',' << formatNumber(r.yaw_rad, 17);
    for (const Eigen::Vector3d* v : {&r.v_W, &r.a_W}) {
      for (int i = 0; i < 3; ++i) csv << ',' << formatNumber((*v)[i], 17);
    }
    csv << '\n';
  }
  if (o.out.empty()) {
    std::cout << csv.str();
    std::cout.flush();
    if (!std::cout) throw std::runtime_error("cannot write the samples to stdout");
  } else {
    writeFileAtomic(o.out, csv.str());
  }
  return 0;
}

}  // namespace

void setupTrajectory(CLI::App& app, int& exit_code) {
  CLI::App* sub = app.add_subcommand("trajectory", "Check a reference's feasibility, or write it as CSV");
  sub->require_subcommand(1);
  auto common = [](CLI::App* c, TrajectoryOptions& o) {
    c->add_option("file", o.file, "a scenario, or a trajectory file (a YAML trajectory block with kind:)")->required();
    c->add_option("--set", o.sets, "override a scenario key: KEY.PATH=VALUE (repeatable)");
    c->add_option("--vehicle", o.vehicle, "the vehicle file to check against (needed for a trajectory file)")->check(CLI::ExistingFile);
  };
  auto check = std::make_shared<TrajectoryOptions>();
  CLI::App* c = sub->add_subcommand("check", "Peak speed, acceleration, tilt, thrust and rotor speed by differential flatness; exit 1 when a limit is exceeded");
  common(c, *check);
  c->add_option("--tilt-max-deg", check->tilt_max_deg, "tilt limit (deg, default 50: the tilt limit of every controller of the paper gains)");
  c->callback([check, &exit_code]() { exit_code = runCheck(*check); });
  auto sample = std::make_shared<TrajectoryOptions>();
  CLI::App* s = sub->add_subcommand("sample", "Write the reference as CSV t,x,y,z,yaw,vx,vy,vz,ax,ay,az (the samples kind's format)");
  common(s, *sample);
  s->add_option("--rate", sample->rate_hz, "rows per second (Hz, default 100)");
  s->add_option("--out", sample->out, "CSV file (default: stdout)");
  s->callback([sample, &exit_code]() { exit_code = runSample(*sample); });
}

}  // namespace y6sim::cli
