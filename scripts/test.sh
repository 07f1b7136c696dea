#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build everything (Release) but the unit-test
# binaries and run its tests (MuJoCo cross-checks, simulations, headers, install), then build the
# unit tests under ASan + UBSan and run them there (scripts/test_sanitizers.sh).
# The compiler is Clang 14 (SPWBC_CXX overrides it): it builds this project 2.7x faster than GCC 12
# on this machine (docs/benchmarks.md); GCC 12 checks every header in the strict header CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPWBC_BUILD_TESTS=ON -DSPWBC_BUILD_UNIT_TESTS=OFF \
  -DCMAKE_CXX_COMPILER="${SPWBC_CXX:-clang++-14}"  # TESTS=ON: the demo configures the same tree without tests
cmake --build build --parallel "$(nproc)"
ctest --test-dir build --output-on-failure --timeout 900 -j "$(nproc)"
bash scripts/test_sanitizers.sh
