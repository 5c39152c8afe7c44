#!/usr/bin/env bash
# Installs every Debian 12 package that building and testing synth needs. Idempotent and
# non-interactive; run as root or through sudo. (chromium: the test that opens report.html in a
# headless browser.)
set -euo pipefail
packages=(
  cmake g++ make
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libtinyxml2-dev libceres-dev
  libopenmpi-dev openmpi-bin
  libqd-dev
  python3-ezdxf
  chromium
  python3-dev pybind11-dev python3-numpy
)
if [ "$(id -u)" -ne 0 ]; then
  exec sudo --preserve-env=DEBIAN_FRONTEND "$0" "$@"
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
