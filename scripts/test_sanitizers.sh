#!/usr/bin/env bash
# The unit tests, built once, under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/,
# Clang 14, -O1, the -O1 the test code is compiled with anyway): the layer test binaries (spatial,
# model, dynamics, loops, QP with its status fuzz, hardware, estimation), the controllers' tests
# (test_wbc, with the reference controllers instrumented too), the HQP replay tool and locomotion:
# every CTest with the label `sanitizers`. scripts/test.sh builds its Release tree without them
# (SPWBC_BUILD_UNIT_TESTS=OFF). SPWBC_SANITIZE_SIM=1 adds three closed-loop MuJoCo simulations
# (RD, FD, DMC; biped and humanoid; label `sanitizers_sim`). Any report aborts its test, so it fails.
# Called by scripts/test.sh.
# UBSan runs every check of -fsanitize=undefined but five: vptr, because the reference controllers
# are compiled with -fno-rtti and have no type information for the dynamic-type check of the
# RTTI-enabled code that calls them; and the four that instrument every memory access (alignment,
# null, object-size, pointer-overflow), which ASan's own check of every access covers (an access
# outside an object, a null or wild pointer is an ASan report or a crash), and which cost 37 % of
# this tree's compile time (docs/benchmarks.md). Signed overflow, shifts, division by zero,
# float-to-int overflow, invalid bool/enum loads, unreachable code and missing returns stay checked.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=(spwbc_tests_dynamics spwbc_tests_loops spwbc_tests_qp spwbc_tests_hardware spwbc_tests_estimation
         test_wbc test_locomotion spwbc_hqp_replay)  # in step with SPWBC_SANITIZED_BINARIES (tests/CMakeLists.txt)
flags="-fsanitize=address,undefined -fno-sanitize=vptr,alignment,null,object-size,pointer-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER="${SPWBC_CXX:-clang++-14}" -DSPWBC_BUILD_TESTS=ON -DSPWBC_BUILD_UNIT_TESTS=ON -DSPWBC_BUILD_EXAMPLES=ON \
  -DSPWBC_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags"
labels=sanitizers
if [[ "${SPWBC_SANITIZE_SIM:-0}" == 1 ]]; then targets+=(biped_sim); labels="sanitizers|sanitizers_sim"; fi
cmake --build build-asan --parallel "$(nproc)" --target "${targets[@]}"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure --timeout 900 -j "$(nproc)" -L "^($labels)\$"
