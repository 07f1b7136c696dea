#!/usr/bin/env bash
# Installs whatever spwbc needs that is missing on a Debian 12 machine (run as root).
set -euo pipefail
PKGS=(g++ clang cmake ninja-build libeigen3-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
      libmujoco-dev python3 python3-matplotlib libegl-dev libegl-mesa0 libgl1-mesa-dri)  # EGL: biped_sim --render
missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
if ((${#missing[@]})); then
  echo "spwbc: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "spwbc: all build dependencies are installed"
fi
