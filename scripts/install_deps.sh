#!/usr/bin/env bash
# Installs the Debian packages graspkit's build, tests, benchmarks and demo need (when root).
set -euo pipefail
pkgs=(cmake g++ make pkg-config libeigen3-dev libccd-dev libgtest-dev libgmock-dev libbenchmark-dev
      libqhull-dev libstb-dev libcgal-dev libgmp-dev libmpfr-dev)
if [[ "${GRASPKIT_WITH_OPENCV:-1}" == 1 ]]; then pkgs+=(libopencv-dev); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "graspkit: missing Debian packages: ${missing[*]} (run as root to install them)" >&2
    exit 1
  fi
  echo "graspkit: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
