#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build (Release) and run the main demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPWBC_BUILD_TESTS=OFF \
  -DCMAKE_CXX_COMPILER="${SPWBC_CXX:-clang++-14}"  # as scripts/test.sh
cmake --build build --parallel "$(nproc)"
./build/examples/biped_summary
# The main demo (docs/simulation.md): the biped in MuJoCo under RD-WBC, headless; sway, squat,
# the Fig. 7 pushes and 20 Fig. 9 impacts; prints the summary, writes CSV logs to build/sim_logs.
./build/examples/sim/biped_sim --controller rd --out build/sim_logs
# The second reference robot (parallelogram knees, 2RSS-1U ankles, arms) under the same controller
# template: the same schedule.
./build/examples/sim/biped_sim --robot humanoid --controller rd --out build/sim_logs
# Locomotion (docs/locomotion.md): gait schedule, centroidal MPC, swing trajectories and SPIK
# feeding the WBC; the whole profile rest -> walk 0.5 -> fast walk 0.9 -> run (1.6 m/s command,
# flight phases) -> stop, 21 s, under RD-WBC on the state estimator.
./build/examples/sim/biped_sim --walk --controller rd --out build/sim_logs/walk
./build/benchmarks/bench_dynamics --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
