#!/usr/bin/env bash
# ASan + UBSan build (build-asan/, RelWithDebInfo) of the cheap test binaries: QP (incl. the status
# fuzz and the no-heap test), spatial/model/kinematics/dynamics and loops; any report fails CI.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=(spwbc_tests_qp spwbc_tests_dynamics spwbc_tests_loops)  # the layer binaries (tests/CMakeLists.txt)
tests=(test_dense_qp test_hqp test_qp_fuzz test_qp_nomalloc test_spatial test_model test_kinematics
       test_dynamics test_loop_constraints test_loop_solvers)
flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPWBC_BUILD_BENCHMARKS=OFF \
  -DSPWBC_BUILD_EXAMPLES=OFF -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags"
cmake --build build-asan --parallel "$(nproc)" --target "${targets[@]}"
regex="^($(IFS='|'; echo "${tests[*]}"))\$"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure --timeout 900 -j "$(nproc)" -R "$regex"
