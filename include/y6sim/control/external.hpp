// External controllers: a controller defined by a named block of a scenario or of a --include
// fragment instead of by C++ inside the tree (docs/external_controllers.md).
//
//   python_pd:                       # the name, used in --controllers like a built-in one
//     process: [/usr/bin/python3, pd.py]   # or  plugin: libmyctrl.so
//     level: acceleration            # acceleration | attitude_thrust | rates_thrust |
//                                    # thrust_torques | rotor_speeds (controller.hpp)
//     rate: position                 # position (rates.position_hz) | inner (rates.inner_hz)
//     config: {kp_xy: 2.0}           # any map, handed to the controller as JSON
//     tilt_max_deg: 50               # acceleration level: tilt limit of the shared mapping (deg)
//     timeout_s: 10                  # process: the longest wait for one tick reply (s)
//     init_timeout_s: 30             # process: the longest wait for the reply to `init` (s)
//     framing: binary                # process: binary (default) or json (JSON lines)
//
// Paths are relative to the file that defines the block; a process runs in that file's folder.
// A plugin is a shared library with the C ABI of control/controller_plugin.h, loaded once when
// the scenario is read (a missing library or a wrong ABI version is a located ConfigError); each
// run creates its own instance. A process speaks the lockstep protocol of
// docs/external_controllers.md over a Unix socket on its file descriptor 3 (never its stdout,
// which y6sim sends to its own stderr): one `init` per run, one request and one reply per
// controller update. Processes are pooled: a run takes an idle process or starts one, and gives
// it back after a clean run, so a batch worker pays the start-up once; a process that died,
// hung or replied garbage is killed and reaped, and the next run starts a fresh one. Every
// failure inside a run is reported through Controller::failure (run status
// `controller_error`), never thrown.
#pragma once

#include <string>
#include <vector>

#include "y6sim/control/registry.hpp"

namespace y6sim {

/// One external controller block, read and checked.
struct ExternalControllerSpec {
  std::string name;
  ControlLevel level = ControlLevel::kAcceleration;
  ControlRate rate = ControlRate::kPosition;
  std::string config_json = "{}";      ///< the `config:` block as JSON text
  double tilt_max_deg = 50.0;          ///< acceleration level: tilt limit of the mapping (deg)
  // Plugin
  std::string plugin_path;             ///< the shared library (resolved against the defining file)
  // Process
  std::vector<std::string> argv;       ///< program and arguments (argv[0] without '/': PATH lookup)
  std::string working_dir;             ///< the defining file's folder
  double timeout_s = 10.0;             ///< longest wait for one tick reply (s)
  double init_timeout_s = 30.0;        ///< longest wait for the init reply (s): start-up and imports
  bool json_framing = false;           ///< JSON lines instead of length-prefixed binary frames
  /// What runs it, hashed when the block was read (16 hex digits of FNV-1a 64 over the bytes):
  /// the plugin file; for a process its program (as resolved, PATH included) and each argument
  /// naming a file (relative to working_dir), e.g. the script an interpreter runs. Run files
  /// carry it as controller_info's `external_hash`.
  std::string files_hash;
};

/// Most internal signals an external controller may log: each is a column of every time-series
/// row, so a hostile count would exhaust memory.
constexpr std::size_t kMaxExternalInternals = 64;

/// Why `names` cannot be an external controller's internal signals (the time series' column
/// names), or "": at most kMaxExternalInternals, each 1 to 64 characters of letters, digits,
/// '_', '.' and '-', none twice.
std::string internalNamesProblem(const std::vector<std::string>& names);

/// 16 hex digits of FNV-1a 64 over the files' bytes, in order (an unreadable file counts as
/// empty): ExternalControllerSpec::files_hash.
std::string filesHash(const std::vector<std::string>& files);

/// A factory flying a plugin: loads the library now (ConfigError-free: std::runtime_error with
/// the dlopen message, or a version mismatch), one instance per run.
ControllerFactory makePluginFactory(const ExternalControllerSpec& spec);
/// A factory flying an external process, with its own pool of processes (one per concurrent run).
ControllerFactory makeProcessFactory(const ExternalControllerSpec& spec);

/// SIGKILL to the process group of every controller process alive (each runs in its own group,
/// with whatever it forked): for a signal handler or an abandoned batch. Async-signal-safe.
void endControllerProcesses();

/// At most `n` controller processes alive at once, over every controller block and sweep point
/// (at least 1): a process for a new run first ends the least recently used idle one. A batch
/// sets it to its worker count; 0 restores the default (the number of cores).
void setControllerProcessLimit(std::size_t n);

/// The version of the external-process protocol, sent in every `init` and checked in the reply
/// (what each version changed: docs/external_controllers.md, "Versions").
constexpr int kExternalProtocolVersion = 4;

}  // namespace y6sim
