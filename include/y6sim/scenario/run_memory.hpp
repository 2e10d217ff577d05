// The memory one run needs, predicted from its settings before it flies, so that `validate`
// refuses a scenario that would die of std::bad_alloc in flight.
//
// The prediction adds what a run keeps for its whole length: the truth samples of every inner
// tick (for the metrics, and their copy from metrics.start_s on), the logged time series, the
// metric grid, the reference path polyline and the two sensor histories. It is an upper bound
// of the data, not of allocator overhead. Change it here when the storage of a run changes.
#pragma once

#include <cstddef>

#include "y6sim/scenario/simulation_setup.hpp"

namespace y6sim {

/// Refusal threshold of `predictedRunBytes` (bytes): 1 GiB.
constexpr std::size_t kMaxRunBytes = std::size_t{1} << 30;

/// Predicted memory of one run of `setup` with its time series logged (bytes); `flown_s` is the
/// flight duration, `metrics_rate_hz` the metric sampling rate, `path_length_m` the reference
/// path length.
double predictedRunBytes(const SimulationSetup& setup, double flown_s, double metrics_rate_hz, double path_length_m);

}  // namespace y6sim
