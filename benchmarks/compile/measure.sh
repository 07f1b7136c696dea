#!/usr/bin/env bash
# Compile cost of one controller translation unit vs the number of contact modes (docs/wbc.md).
# Prints user CPU seconds of g++ -O3 -std=c++20 per (formulation, modes). Run from the repo root.
set -euo pipefail
src=benchmarks/compile/controller_modes.cpp
for f in ${FORMULATIONS:-RD}; do
  for m in ${MODES:-1 2 4}; do
    t=$( { /usr/bin/time -f "%U" g++ -std=c++20 -O3 -DNDEBUG -Iinclude -I/usr/include/eigen3 \
           -DSPWBC_MODES=$m -DSPWBC_FORMULATION=$f -c $src -o /tmp/spwbc_probe_${f}_${m}.o; } 2>&1 | tail -1)
    echo "$f modes=$m user_s=$t"
  done
done
