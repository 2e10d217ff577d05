// One flight as an MCAP file for Foxglove (docs/replay.md): the time series at the log rate as
// JSON messages with JSON schemas, the reference path, the airframe and the run's identity.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "y6sim/model/vehicle.hpp"
#include "y6sim/study/time_series.hpp"

namespace y6sim {

/// One line of /events (foxglove.Log) at simulation time t_s.
struct FlightEvent {
  double t_s = 0.0;
  int level = 2;  ///< foxglove.LogLevel: 2 INFO, 3 WARNING, 4 ERROR
  std::string message;
};

struct FlightMcapInput {
  const TimeSeries* series = nullptr;           ///< the run's time series (columns of simulation.hpp)
  const VehicleParams* vehicle = nullptr;       ///< the truth airframe: its rotor table
  std::vector<Eigen::Vector3d> reference_path;  ///< the whole reference (m, world ENU)
  std::vector<std::pair<std::string, std::string>> metadata;  ///< the "y6sim" Metadata record
  std::string config_text;                      ///< attached as config.txt ("" for none)
  std::string scenario_yaml;                    ///< attached as scenario.yaml ("" for none)
  std::vector<FlightEvent> events;              ///< /events, written at their times (clamped to the rows')
  std::size_t chunk_bytes = std::size_t{1} << 20;
  bool zstd = false;                            ///< zstd-compressed chunks (McapWriter)
};

/// The MCAP file's bytes (deterministic: the same input gives the same bytes). Topics:
/// /tf, /vehicle/pose, /reference/pose, /reference/path (once), /vehicle/airframe (once),
/// /vehicle/model, /state, /events.
std::string flightMcap(const FlightMcapInput& in);

struct Scenario;
struct RunRecord;
struct RunResult;
/// The /events of a run: each trajectory segment's start (and the last one's end), each fault's
/// onset (WARNING, with its description) and end, and the status at the end (INFO when
/// completed, ERROR otherwise, with the run's message); in time order.
std::vector<FlightEvent> runEvents(const RunRecord& record);
/// The MCAP file of one run of `scenario` (RunRecord and RunResult of runAndMeasure with the
/// series kept): the seed's drawn vehicle, the reference path, the run's identity as metadata
/// (scenario, controller, seed, version, config hash) and as attachments the canonical config
/// (config.txt) and the resolved scenario YAML (scenario.yaml, what `validate` and `run` read).
/// `zstd`: compressed chunks.
std::string runMcap(const Scenario& scenario, const RunRecord& record, const RunResult& run, bool zstd = false);

}  // namespace y6sim
