#!/usr/bin/env bash
# Installs the Debian packages proxima needs, if any are missing (Debian 12,
# as root or with sudo). Nothing else is downloaded. Clang and its runtime
# libraries are for the sanitizer build and the fuzz targets of ./test.sh,
# clang-format for its layout check; pybind11 and the python3- packages for
# the Python package (pandas and Dask's distributed where it asks for them,
# pytest for its tests).
set -euo pipefail
packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libceres-dev libsuitesparse-dev libnlopt-cxx-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libyaml-cpp-dev
  python3 python3-matplotlib
  python3-dev pybind11-dev python3-numpy python3-pandas python3-pytest python3-distributed
  clang libclang-rt-14-dev clang-format
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
