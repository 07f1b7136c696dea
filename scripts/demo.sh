#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build (Release) and run the main demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPWBC_BUILD_TESTS=OFF
cmake --build build --parallel "$(nproc)"
./build/examples/biped_summary
./build/benchmarks/bench_dynamics --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
