// The metric registry: every tracking metric of y6sim, defined once. The online computation
// (OnlineMetrics, and computeMetrics through it), the run files (written and read by name),
// compare.csv, the summary tables, the regression gate, the manifest's metric list (which the
// Python scripts read), the golden regeneration and docs/metrics.md's table all come from this
// list. Adding a metric is one entry here (appended: run files and tables keep their row order)
// plus its test in tests/test_metrics.cpp; `y6sim metrics --markdown` then gives the docs table.
//
// A metric is a Reduction (how it folds the grid points of a segment: mean, root mean, max,
// population standard deviation, range; the period folds e itself) of a point value computed from MetricPoint (the time-indexed
// error e = p - p_ref, the distance to the path, the speed, the accelerations and the tilt at one
// point of the fixed-rate metric grid; docs/metrics.md, "Sampling").
#include "y6sim/study/metrics.hpp"

#include "y6sim/model/number_format.hpp"

namespace y6sim {

const std::vector<MetricDefinition>& metricDefinitions() {
  // The tracking errors of the summary tables; the gate judges a primary set of them (kGated): the
  // mean error (rmse) and the worst one (max_deviation), two tests per (scenario, point,
  // controller), so that Holm's m stays small and 10 seeds reach alpha = 0.05 for up to 12 groups
  // (docs/metrics.md, "Paired comparisons and the regression gate"). euclidean, mae, std and
  // contour move with rmse (gating them too would only raise m) and are reported.
  constexpr unsigned kError = kOnEstimate | kSummary;
  constexpr unsigned kPrimary = kError | kGated;
  static const std::vector<MetricDefinition> defs = {
      {"euclidean", "m", "mean_t |e(t)|_2 (time-indexed)", Reduction::kMean,
       [](const MetricPoint& x) { return x.e_W.norm(); }, kError, true, {}},
      {"rmse", "m", "sqrt(mean_t |e(t)|_2^2) (time-indexed)", Reduction::kRootMean,
       [](const MetricPoint& x) { return x.e_W.squaredNorm(); }, kPrimary, true, {}},
      {"mae", "m", "mean_t (|e_x| + |e_y| + |e_z|) (time-indexed)", Reduction::kMean,
       [](const MetricPoint& x) { return x.e_W.lpNorm<1>(); }, kError, true, {}},
      {"std", "m",
       "population standard deviation (divide by N) over t of |e(t)|_2, so rmse^2 = euclidean^2 + std^2",
       Reduction::kPopulationStd, [](const MetricPoint& x) { return x.e_W.norm(); }, kError, true, {}},
      {"contour", "m", "mean_t of the distance from p(t) to the nearest point of the whole reference polyline",
       Reduction::kMean, [](const MetricPoint& x) { return x.contour_m; }, kError, true, {}},
      {"max_deviation", "m", "max_t of the distance from p(t) to the whole reference polyline", Reduction::kMax,
       [](const MetricPoint& x) { return x.contour_m; }, kPrimary, true, {}},
      {"max_speed", "m/s", "max_t |v(t)|", Reduction::kMax, [](const MetricPoint& x) { return x.speed_m_s; }, 0,
       false, {}},
      {"max_accel", "m/s^2", "max_t |dv/dt|, dv/dt by a central difference of v over 2 / sample rate",
       Reduction::kMax, [](const MetricPoint& x) { return x.accel_m_s2; }, 0, false, {}},
      {"max_tilt_deg", "deg", "max_t of the angle between z_B and z_W", Reduction::kMax,
       [](const MetricPoint& x) { return x.tilt_deg; }, 0, false, {}},
      {"duration", "s", "time flown inside the segment: overlap of [t_start, t_end) with the run's sample span",
       Reduction::kDuration, nullptr, 0, false, {}},
      {"samples", "", "N, the number of fixed-rate samples in the segment", Reduction::kCount, nullptr, 0, false, {}},
      {"mae_x", "m", "mean_t |e_x| (time-indexed; mae_x + mae_y + mae_z = mae)", Reduction::kMean,
       [](const MetricPoint& x) { return std::abs(x.e_W.x()); }, kOnEstimate, true, {}},
      {"mae_y", "m", "mean_t |e_y| (time-indexed)", Reduction::kMean,
       [](const MetricPoint& x) { return std::abs(x.e_W.y()); }, kOnEstimate, true, {}},
      {"mae_z", "m", "mean_t |e_z| (time-indexed)", Reduction::kMean,
       [](const MetricPoint& x) { return std::abs(x.e_W.z()); }, kOnEstimate, true, {}},
      {"max_tangential_accel", "m/s^2",
       "max_t |d|v|/dt|, the same central difference applied to the speed |v|, so the turn (centripetal) "
       "acceleration at a corner or on an arc is not in it",
       Reduction::kMax, [](const MetricPoint& x) { return x.tangential_m_s2; }, 0, false, {}},
      {"max_error", "m", "max_t |e(t)|_2, the largest time-indexed error (the peak that euclidean averages)",
       Reduction::kMax, [](const MetricPoint& x) { return x.e_W.norm(); }, kOnEstimate, true, {}},
      // The motion of a hover (issue 26, the final-hover limit cycle): reported, not in the
      // summary tables or the gate; docs/metrics.md, "The oscillation period".
      {"mean_speed", "m/s", "mean_t |v(t)|", Reduction::kMean, [](const MetricPoint& x) { return x.speed_m_s; }, 0,
       false, {}},
      {"ptp_x", "m", "peak-to-peak of e_x: max_t e_x(t) - min_t e_x(t) (time-indexed)", Reduction::kRange,
       [](const MetricPoint& x) { return x.e_W.x(); }, 0, false, {}},
      {"ptp_y", "m", "peak-to-peak of e_y (time-indexed)", Reduction::kRange,
       [](const MetricPoint& x) { return x.e_W.y(); }, 0, false, {}},
      {"ptp_z", "m", "peak-to-peak of e_z (time-indexed)", Reduction::kRange,
       [](const MetricPoint& x) { return x.e_W.z(); }, 0, false, {}},
      {"period", "s",
       "oscillation period of the error component with the largest peak-to-peak: mean interval between its "
       "maxima, each counted once e has fallen " + numberText(kPeriodBand_m) +
           " m below it (hysteresis); NaN with fewer than 2 cycles",
       Reduction::kPeriod, nullptr, 0, false, {}},
  };
  return defs;
}

}  // namespace y6sim
