#include "y6sim/scenario/run_memory.hpp"

#include <algorithm>

namespace y6sim {

double predictedRunBytes(const SimulationSetup& s, double flown_s, double metrics_rate_hz, double path_length_m) {
  const double ticks = flown_s * s.rates.inner_hz + 1.0;
  // t, p, p_ref, v, tilt per tick (RunResult), only when the setup asks for them (tests): the
  // metrics are computed online on the metric grid (study/metrics.hpp, OnlineMetrics).
  const double truth = s.record_truth ? ticks * (8.0 + 3.0 * 24.0 + 8.0) : 0.0;
  // One row per log sample: about 60 columns of doubles plus the row's own vector.
  const double series = s.rates.log_hz > 0.0 ? (flown_s * s.rates.log_hz + 1.0) * (60.0 * 8.0 + 48.0) : 0.0;
  (void)metrics_rate_hz;  // the online metrics keep a fixed-size state per segment, whatever the grid
  // Polyline of the reference path at 5 cm spacing, and the metric's search tree over it.
  const double polyline = (path_length_m / 0.05 + 2.0) * (24.0 + 48.0);
  // GPS truth history (latency + one fix interval) and estimator tick history, one entry per tick.
  const double gps_s = std::min(flown_s, s.gps.latency_s + 1.0 / s.gps.rate_hz);
  const double est_s = std::min(flown_s, s.estimator.history_s);
  const double histories = (gps_s * 32.0 + est_s * 256.0) * s.rates.inner_hz;
  return truth + series + polyline + histories;
}

}  // namespace y6sim
