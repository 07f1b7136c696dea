#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build (Release) and run the main demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPWBC_BUILD_TESTS=OFF
cmake --build build --parallel "$(nproc)"
./build/examples/biped_summary
# The main demo (docs/simulation.md): the biped in MuJoCo under RD-WBC, headless; sway, squat,
# the Fig. 7 pushes and 20 Fig. 9 impacts; prints the summary, writes CSV logs to build/sim_logs.
./build/examples/sim/biped_sim --controller rd --out build/sim_logs
# The second reference robot (parallelogram knees, 2RSS-1U ankles, arms) under the same controller
# template: the same schedule.
./build/examples/sim/biped_sim --robot humanoid --controller rd --out build/sim_logs
# Walking (docs/locomotion.md): gait schedule, centroidal MPC and swing trajectories feeding the
# WBC, 0.5 m/s for 3.5 s under RD-WBC (--walk without --quick runs the whole walk -> fast walk ->
# run profile, which walks and fast-walks and falls before the run).
./build/examples/sim/biped_sim --walk --quick --controller rd --out build/sim_logs/walk
./build/benchmarks/bench_dynamics --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
