// Cost of one AnnAxis::update (the per-axis ANN step of ann_pd) against the hidden-layer size N2,
// the sizes of the paper's Table I (3, 9, 20, 50, 100, 500), for the paper's law and for our
// adaptive-hidden-weights extension. Inputs cycle through a pre-drawn table of (u_PD, e, de/dt)
// so that the compiler cannot fold the update and the sign of u_PD changes as in flight.
#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>

#include "y6sim/control/ann.hpp"
#include "y6sim/model/random.hpp"

namespace {

struct Sample {
  double u_pd, e, de_dt;
};

std::array<Sample, 1024> makeSamples() {
  std::array<Sample, 1024> out{};
  y6sim::Rng rng(12345);
  for (auto& s : out) s = {rng.uniform(-1.0, 1.0), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)};
  return out;
}

void runUpdates(benchmark::State& state, bool adaptive_hidden) {
  y6sim::AnnParams p;
  p.hidden_neurons = static_cast<int>(state.range(0));
  p.adaptive_hidden.enabled = adaptive_hidden;
  y6sim::AnnAxis ann(p);
  const auto samples = makeSamples();
  constexpr double kDt = 1.0 / 30.0;  // controller step (s)
  std::size_t k = 0;
  for (auto _ : state) {
    const Sample& s = samples[k++ & (samples.size() - 1)];
    benchmark::DoNotOptimize(ann.update(s.u_pd, s.e, s.de_dt, kDt));
  }
  benchmark::DoNotOptimize(ann.weights().data());
  state.SetItemsProcessed(state.iterations());
}

void BM_AnnUpdate(benchmark::State& state) { runUpdates(state, false); }
void BM_AnnUpdateAdaptiveHidden(benchmark::State& state) { runUpdates(state, true); }

}  // namespace

BENCHMARK(BM_AnnUpdate)->Arg(3)->Arg(9)->Arg(20)->Arg(50)->Arg(100)->Arg(500);
BENCHMARK(BM_AnnUpdateAdaptiveHidden)->Arg(3)->Arg(9)->Arg(20)->Arg(50)->Arg(100)->Arg(500);
