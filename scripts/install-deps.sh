#!/usr/bin/env bash
# Installs every Debian package that tumble's build, tests, benchmarks and tools use.
# Idempotent: runs `apt-get update` and `apt-get install` only when something is missing.
# With arguments, installs those packages instead (scripts/install-fuzz-deps.sh uses this).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libtomlplusplus-dev libcli11-dev libfmt-dev
  libhdf5-dev hdf5-tools
  libsuitesparse-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  liggghts
  time                      # /usr/bin/time: peak memory of the benchmark runs
)
if [ $# -gt 0 ]; then packages=("$@"); fi
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
