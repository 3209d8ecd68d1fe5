#!/usr/bin/env bash
# palpate's one entry point for newcomers and CI.
#   ./dev.sh experiment   install the Debian packages (apt-get), build, run the paper's experiment into out/experiment
#   ./dev.sh test         install what is missing, build, run the whole test suite (ctest)
#   ./dev.sh build        install what is missing and build only
# Environment: BUILD_DIR (default build), JOBS (default: number of cores).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake ninja-build g++ pkg-config libsimbody-dev libsundials-dev libeigen3-dev libfmt-dev libyaml-cpp-dev
  libcli11-dev zlib1g-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev liborocos-kdl-dev
  graphviz gnuplot-nox)
# node and npm for the viewer (viewer/): Debian's, unless the machine has them already (NodeSource's nodejs ships its
# own npm and conflicts with Debian's npm package).
command -v node >/dev/null && command -v npm >/dev/null || PACKAGES+=(nodejs npm)
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "palpate: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The viewer's npm packages (three, esbuild, puppeteer-core) at the versions of viewer/package-lock.json; again only
# when the lock file changed. puppeteer-core never downloads a browser (the test uses Debian's chromium).
install_npm_packages() {
  local stamp=viewer/node_modules/.palpate-lock
  if [ -f "$stamp" ] && cmp -s viewer/package-lock.json "$stamp"; then return 0; fi
  echo "palpate: npm ci in viewer/"
  (cd viewer && npm ci --no-audit --no-fund --loglevel=error)
  cp viewer/package-lock.json "$stamp"
}

build() {
  install_packages
  install_npm_packages
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

case "${1:-}" in
  experiment)
    build
    mkdir -p out
    "$BUILD_DIR"/examples/palpate experiment --out out/experiment
    echo "palpate: results in out/experiment (results.md, figures *.png, one folder per press with its 3D page view.html)"
    ;;
  test)
    build
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    ;;
  build)
    build
    ;;
  *)
    echo "usage: ./dev.sh experiment | test | build" >&2
    exit 2
    ;;
esac
