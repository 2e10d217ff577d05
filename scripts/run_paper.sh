#!/usr/bin/env bash
# The main job: the paper's comparisons, written to results/.
#   results/compare.csv, results/tables.md   Tables II and III (20 seeds per controller)
#   results/table1/circle_5m/sweep_circle_5m.{csv,md}  Table I (hidden-neuron sweep, 5 seeds; each
#                                            sweep in a folder of its own, with its manifest)
#   results/series/<scenario>/...            time series of one seed per controller (figures)
#   results/figures/*.png, results/REPORT.md  figures and the reproduction report
#   results/vehicle.txt, results/bench.json  the vehicle's derived figures, the benchmarks
#   results/faults/, results/faults_mc/      the fault scenarios of scenarios/faults/ (5 seeds) and
#                                            their Monte Carlo (20 seeds)
#   results/authors/, results/variants/      the authors' pipeline (scenarios/authors/) and the
#                                            variants of scenarios/variants/ (10 seeds each)
#   results/trajectories/, results/airframes/ the trajectories of scenarios/trajectories/ and the
#                                            paper's scenarios on the airframes of
#                                            scenarios/airframes/ (5 seeds each; compare folders)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BUILD_DIR:-build}
y6sim="$bin/y6sim"
seeds=${Y6SIM_SEEDS:-1-20}
# The authors' pipeline (scenarios/authors/) with 10 seeds by default: it doubles the main job's
# runs otherwise (measured: 56 s for its 300 runs at 20 seeds on two shared cores).
authors_seeds=${Y6SIM_AUTHORS_SEEDS:-1-10}
mkdir -p results
"$y6sim" vehicle-info scenarios/vehicles/y6_default.yaml > results/vehicle.txt
"$y6sim" compare scenarios/zigzag_line.yaml scenarios/zigzag.yaml scenarios/circle.yaml \
  --seeds "$seeds" --out results
# The authors' pipeline (scenarios/authors/: authors_<name>, their gains and odometry; and the
# sensitivity rows authors_<name>_as_measured and authors_<name>_y6sim_gains, pid_pos and ann_pd
# only), into results/authors/, whose compare.csv the report reads beside the main one.
authors=()
for s in zigzag_line zigzag circle; do
  authors+=("scenarios/authors/authors_$s.yaml" "scenarios/authors/authors_${s}_as_measured.yaml"
            "scenarios/authors/authors_${s}_y6sim_gains.yaml")
done
"$y6sim" compare "${authors[@]}" --seeds "$authors_seeds" --out results/authors
# --- issue 26: the final hover (scenarios/hover/): zigzag_line's final hover continued 20 s, every
# controller, and four ann_pd variants of the learning law, into results/hover/; report.py's
# final-hover section (scripts/report_hover.py) reads its summary.csv and run JSONs.
"$y6sim" compare scenarios/hover/*.yaml --seeds "${Y6SIM_HOVER_SEEDS:-1-10}" --out results/hover
# One model change each (scenarios/variants/: the authors' rotor drag), every
# controller, into results/variants/ (the report sets it beside the scenario it varies).
"$y6sim" compare scenarios/variants/zigzag_line_authors_drag.yaml \
  --seeds "${Y6SIM_VARIANT_SEEDS:-1-10}" --out results/variants
# Their vehicles' derived figures (the speed cap drag sets among them), written whole or not.
for v in scenarios/variants/*.yaml; do "$y6sim" vehicle-info "$v"; done > results/variants/vehicles.txt.tmp
mv results/variants/vehicles.txt.tmp results/variants/vehicles.txt
# --- end issue 26
# --- issue 23: trajectories from data (scenarios/trajectories/: a Lissajous figure-8, a
# minimum-snap race through 8 gates, a Crazyflie-format polynomial figure-8), every registered
# controller, into results/trajectories/ (its own manifest); report.py reads its compare.csv.
"$y6sim" compare scenarios/trajectories/figure8.yaml scenarios/trajectories/race.yaml \
  scenarios/trajectories/cf_figure8.yaml --seeds "${Y6SIM_TRAJECTORY_SEEDS:-1-5}" --out results/trajectories
# --- end issue 23
# --- issue 21: the paper's circle and zig-zag + line on a quad X, a hex X and a coaxial X8
# (scenarios/airframes/, vehicles in scenarios/vehicles/), every registered controller, into
# results/airframes/ (its own manifest); report.py reads its tables.md beside the main one's.
"$y6sim" compare scenarios/airframes/quad_x_circle.yaml scenarios/airframes/quad_x_zigzag_line.yaml \
  scenarios/airframes/hex_x_circle.yaml scenarios/airframes/hex_x_zigzag_line.yaml \
  scenarios/airframes/x8_circle.yaml scenarios/airframes/x8_zigzag_line.yaml \
  --seeds "${Y6SIM_AIRFRAME_SEEDS:-1-5}" --out results/airframes
# Their vehicles' derived figures (hover speeds, thrust and torque limits), written whole or not.
for v in quad_x hex_x x8; do "$y6sim" vehicle-info "scenarios/vehicles/$v.yaml"; done > results/airframes/vehicles.txt.tmp
mv results/airframes/vehicles.txt.tmp results/airframes/vehicles.txt
# --- issue 22: faults on a schedule (scenarios/faults/: rotor losses of the Y6, detected and not,
# of an x8 and a hex_x, a GPS outage on the zig-zag + line), every registered controller, into
# results/faults/; and the Monte Carlo over the lost rotor and the onset (20 seeds) into
# results/faults_mc/. report.py copies their fault tables.
"$y6sim" compare scenarios/faults/y6_rotor_loss_circle.yaml scenarios/faults/y6_rotor_loss_undetected_circle.yaml \
  scenarios/faults/x8_rotor_loss_circle.yaml scenarios/faults/hex_x_rotor_loss_circle.yaml \
  scenarios/faults/gps_outage_zigzag_line.yaml --seeds "${Y6SIM_FAULT_SEEDS:-1-5}" --out results/faults
"$y6sim" compare scenarios/faults/y6_rotor_loss_mc.yaml --seeds "${Y6SIM_FAULT_MC_SEEDS:-1-20}" --out results/faults_mc
# --- end issue 22
# --- end issue 21
# Table I: the paper's sweeps (scenario, key, controller, values) as compare's manifest gives
# them (scenarios/paper/paper_tables.yaml). One worker: the time column is measured. Each sweep
# writes into results/table1/<scenario file>/, so that results/manifest.json and results/runs/
# stay those of the comparison.
/usr/bin/python3 scripts/manifest.py sweeps results/manifest.json |
  while read -r scen key ctrl values; do
    for file in "scenarios/$scen.yaml" "scenarios/authors/authors_$scen.yaml"; do
      [ -f "$file" ] || continue
      "$y6sim" sweep "$file" --set "$key=$values" --controllers "$ctrl" \
        --seeds 1-5 --jobs 1 --out "results/table1/$(basename "$file" .yaml)" < /dev/null
    done
  done
# The registry's controllers that fly a reference, one per line, in registry order: a controller
# added to the registry gets its time series (and so its curves in every figure) with no change
# here.
controllers=$("$y6sim" controllers --names)
[ -n "$controllers" ] || { echo "error: '$y6sim controllers --names' printed nothing" >&2; exit 1; }
for c in $controllers; do
  for s in zigzag_line circle; do
    "$y6sim" run "scenarios/$s.yaml" --controller "$c" --seed 1 --out results/series > /dev/null
  done
done
if [ -x "$bin/y6sim_bench" ]; then
  # A short minimum time (one or a few iterations each): the benchmark figures are recorded
  # with the results; docs/models.md has the medians of 5 full runs.
  "$bin/y6sim_bench" --benchmark_out=results/bench.json.tmp --benchmark_out_format=json \
    --benchmark_min_time=0.05 > /dev/null
  mv results/bench.json.tmp results/bench.json
fi
if [ -f scripts/plot.py ]; then
  /usr/bin/python3 scripts/plot.py --series results/series --scenario zigzag_line \
    --sweep results/table1/circle_5m/sweep_circle_5m.csv --out results/figures
fi
if [ -f scripts/report.py ]; then
  /usr/bin/python3 scripts/report.py --results results --scenarios scenarios
fi
echo "results/ written"
