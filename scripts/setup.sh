#!/usr/bin/env bash
# Installs whatever the project needs that is missing, from Debian 12 packages.
# Idempotent and quiet when everything is there; a clear error when it cannot.
set -euo pipefail

PACKAGES=(
  g++ make cmake git pkg-config          # toolchain (CMake 3.25, GCC 12)
  ninja-build                            # Ninja: the generator of a new build tree (scripts/build.sh)
  libeigen3-dev                          # linear algebra (dense + sparse)
  libnlopt-cxx-dev                       # NLopt: derivative-free / SLSQP optimizers
  coinor-libipopt-dev                    # Ipopt: interior-point NLP solver
  libceres-dev                           # Ceres: nonlinear least squares (soil identification)
  libboost-math-dev                      # Boost.Math: Student t quantile, Brent minimizer
  libgtest-dev libgmock-dev              # GoogleTest
  libbenchmark-dev                       # Google Benchmark
  libcli11-dev                           # CLI11: command-line parsing
  libtomlplusplus-dev                    # toml++: soil and study config files
  nlohmann-json3-dev                     # JSON for meta.json / fit.json
  libopenmpi-dev openmpi-bin             # optional MPI sweep runner
  gnuplot-nox                            # plots (PNG/SVG)
  libkainjow-mustache-dev                # Mustache templates of the HTML study report
  chromium                               # headless browser test of the HTML report
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if ! command -v apt-get >/dev/null 2>&1; then
  echo "setup: missing packages (${missing[*]}) and no apt-get: this project targets Debian 12" >&2
  exit 1
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages (${missing[*]}); run as root (or: sudo apt-get install -y ${missing[*]})" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
if ! apt-get update -qq >/tmp/rover-setup.log 2>&1 ||
   ! apt-get install -y -qq --no-install-recommends "${missing[@]}" >>/tmp/rover-setup.log 2>&1; then
  echo "setup: apt-get failed installing ${missing[*]}; see /tmp/rover-setup.log" >&2
  tail -n 5 /tmp/rover-setup.log >&2 || true
  exit 1
fi
