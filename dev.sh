#!/usr/bin/env bash
# palpate's one entry point for newcomers and CI.
#   ./dev.sh experiment   install the Debian packages (apt-get), build, run the paper's experiment into out/experiment
#   ./dev.sh test         install what is missing, build, run the whole test suite (ctest)
#   ./dev.sh build        install what is missing and build only
#   ./dev.sh format       rewrite the C++ sources to .clang-format (the suite's lint.clang_format test checks them)
#   ./dev.sh tidy [FOLDER...] clang-tidy (.clang-tidy's checks) on the library sources of each FOLDER (default
#                             TIDY_FOLDERS below, what CI checks), with the headers of the tree; fails on any finding
#   ./dev.sh fuzz [SECONDS]   build the fuzz targets (clang, build-fuzz/) and run each SECONDS (default 300);
#                             fails if any finds a crash (its input is kept in build-fuzz/crashes/)
#   ./dev.sh sanitize [quick] build under ASan+UBSan (build-asan/) and run the test suite, then the hardware tests
#                             under TSan (build-tsan/); quick: only the parsers', the hardware's and the bad-input
#                             tests under ASan+UBSan (what CI runs); SANITIZE_TSAN=0 leaves TSan out
# Environment: BUILD_DIR (default build), JOBS (default: number of cores), FUZZ_JOBS (fuzz targets run at once,
# default JOBS), FUZZ_TARGETS (fuzz only these targets, by name, space-separated), CI (true: the build has
# -Wpedantic -Werror, PALPATE_WERROR).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake ninja-build g++ pkg-config libsimbody-dev libsundials-dev libeigen3-dev libfmt-dev libyaml-cpp-dev
  libcli11-dev zlib1g-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev liborocos-kdl-dev
  liburdfdom-dev liburdfdom-headers-dev graphviz gnuplot-nox clang-format clang-tidy
  munge slurmctld slurmd slurm-client)  # the last four: the real-Slurm test (tests/integration/slurm_cluster_test.sh)
# node and npm for the viewer (viewer/): Debian's, unless the machine has them already (NodeSource's nodejs ships its
# own npm and conflicts with Debian's npm package).
command -v node >/dev/null && command -v npm >/dev/null || PACKAGES+=(nodejs npm)
# The folders `./dev.sh tidy` checks when given none (CI's): the framework, its blocks and solvers, the parsers and
# the sensor models, whose files include no Simbody and are cheap to analyse (.ci/run says what the step costs).
TIDY_FOLDERS=(systems/framework systems/common systems/primitives systems/analysis systems/sensors)
# The fuzz targets' compiler, linker and runtime (clang's libFuzzer and sanitizers), and its symbolizer.
FUZZ_PACKAGES=(clang lld libclang-rt-14-dev llvm-14)
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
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

# CI=true (set by CI): palpate's own code is compiled with -Wpedantic and every warning an error (PALPATE_WERROR).
werror() { [ "${CI:-}" = true ] && echo ON || echo OFF; }

build() {
  install_packages
  install_npm_packages
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPALPATE_WERROR="$(werror)" >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

# tidy [FOLDER...]: clang-tidy on every .cc of the FOLDERs that the build's compile database holds, JOBS at a time,
# each file's report printed whole. Findings in the tree's own headers count, Debian's headers' do not.
tidy() {
  install_packages
  local folders=("${@%/}")
  [ ${#folders[@]} -eq 0 ] && folders=("${TIDY_FOLDERS[@]}")
  local f sources=()
  for f in "${folders[@]}"; do
    if [ ! -d "$f" ]; then
      echo "palpate tidy: no folder $f in $(pwd)" >&2
      return 2
    fi
  done
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
  # systems/common/version.cc includes the generated palpate_version.h.
  cmake --build "$BUILD_DIR" --target palpate_version_header >/dev/null
  local known=() files=()
  mapfile -t known < <(sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$BUILD_DIR/compile_commands.json" | sort -u)
  mapfile -t sources < <(git ls-files "${folders[@]/%//*.cc}")
  for f in "${sources[@]}"; do
    if printf '%s\n' "${known[@]}" | grep -qxF "$(pwd)/$f"; then
      files+=("$f")
    else
      echo "palpate tidy: $f is not in $BUILD_DIR/compile_commands.json (not built by this configuration); skipped"
    fi
  done
  if [ ${#files[@]} -eq 0 ]; then
    echo "palpate tidy: no built source file in ${folders[*]}" >&2
    return 2
  fi
  local clang_tidy
  clang_tidy=$(command -v clang-tidy-14 || command -v clang-tidy)
  local t0=$SECONDS
  # One clang-tidy per file; its output is held until it ends, so two files' reports never interleave. GCC-only
  # options of the compile database (the -Werror build's -Wno-error=stringop-overflow) are unknown to clang's
  # front end: -Wno-unknown-warning-option keeps them from being reported as findings.
  if ! printf '%s\n' "${files[@]}" | xargs -P "$JOBS" -I{} bash -c '
      out=$("$0" -p "$1" --quiet --extra-arg=-Wno-unknown-warning-option --warnings-as-errors="*" --header-filter="^$(pwd)/(systems|plant|hardware|diagrams|examples|tests)/" "$2" 2>&1)
      rc=$?
      [ -z "$out" ] || printf "%s\n" "$out" | grep -vE "^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$" || true
      [ $rc -eq 0 ] || echo "palpate tidy: $2: findings (above)"
      exit $rc' "$clang_tidy" "$BUILD_DIR" {}; then
    echo "palpate tidy: FAILED: findings in ${folders[*]} (each file's are above)" >&2
    return 1
  fi
  echo "palpate tidy: ${#files[@]} files of ${folders[*]} clean ($((SECONDS - t0)) s)"
}

# The sanitizers' reports are fatal (a test that triggers one fails) and name the source line.
sanitizer_env() {
  export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
}

# fuzz [SECONDS]: every target of build-fuzz/fuzz_targets.txt for SECONDS, FUZZ_JOBS at a time, each with its seed
# corpus (tests/fuzz/corpus/<target>, read only) and a working corpus in build-fuzz/corpus/<target>.
fuzz() {
  local seconds=${1:-300}
  local dir=${FUZZ_BUILD_DIR:-build-fuzz}
  install_packages "${FUZZ_PACKAGES[@]}"
  CC=clang CXX=clang++ cmake -S . -B "$dir" -G Ninja -DPALPATE_FUZZ=ON >/dev/null
  cmake --build "$dir" -j "$JOBS" --target palpate_fuzzers
  [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ] && export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
  sanitizer_env
  mkdir -p "$dir/crashes" "$dir/logs"
  local targets=() pids=() failed=()
  mapfile -t targets < "$dir/fuzz_targets.txt"
  if [ -n "${FUZZ_TARGETS:-}" ]; then  # a subset, by name
    local known=" ${targets[*]} "
    for t in $FUZZ_TARGETS; do
      [[ $known == *" $t "* ]] || { echo "palpate fuzz: FUZZ_TARGETS: no target '$t' (targets:${known% })" >&2; exit 2; }
    done
    read -r -a targets <<<"$FUZZ_TARGETS"
  fi
  local at_once=${FUZZ_JOBS:-$JOBS}
  for t in "${targets[@]}"; do
    mkdir -p "$dir/corpus/$t"
    # -timeout: one input running this long is a hang; -rss_limit_mb: a reader that runs away with memory is one too.
    "$dir/tests/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$dir/crashes/$t-" "$dir/corpus/$t" "tests/fuzz/corpus/$t" >"$dir/logs/$t.log" 2>&1 &
    pids+=("$!:$t")
    if [ ${#pids[@]} -ge "$at_once" ]; then
      wait_fuzz "${pids[0]}" || failed+=("${pids[0]#*:}")
      pids=("${pids[@]:1}")
    fi
  done
  for p in "${pids[@]}"; do wait_fuzz "$p" || failed+=("${p#*:}"); done
  if [ ${#failed[@]} -ne 0 ]; then
    echo "palpate fuzz: FAILED: ${failed[*]} (logs in $dir/logs, inputs in $dir/crashes)" >&2
    return 1
  fi
  echo "palpate fuzz: ${#targets[@]} targets ran $seconds s each, no crash (logs in $dir/logs)"
}

wait_fuzz() {
  local pid=${1%%:*} t=${1#*:}
  if wait "$pid"; then
    echo "palpate fuzz: $t: $(grep -E '^stat::number_of_executed_units' "${FUZZ_BUILD_DIR:-build-fuzz}/logs/$t.log" | awk '{print $2}') runs, no crash"
    return 0
  fi
  echo "palpate fuzz: $t found a defect:" >&2
  grep -E -A30 '^==[0-9]+==ERROR|runtime error|^SUMMARY|deadly signal|ERROR: libFuzzer' \
    "${FUZZ_BUILD_DIR:-build-fuzz}/logs/$t.log" | head -60 >&2
  return 1
}

# The programs of the quick sanitizer pass: the readers of files and values (common, sensors, perception), the
# hardware (bridge, executor, safety, emulator) and the bad-input cases (every command's refusals, through the
# sanitized palpate program). ctest runs the tests of the programs that are built, and no _NOT_BUILT placeholder.
QUICK_ASAN_TESTS=(common_tests sensors_tests perception_tests hardware_tests bad_input_tests custom_diagram)

# sanitize [quick]: ASan+UBSan on the suite (quick: on QUICK_ASAN_TESTS), then TSan on the hardware tests.
sanitize() {
  install_packages
  sanitizer_env
  local asan=${ASAN_BUILD_DIR:-build-asan} tsan=${TSAN_BUILD_DIR:-build-tsan}
  cmake -S . -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPALPATE_SANITIZE=address,undefined \
    -DPALPATE_BUILD_BENCHMARKS=OFF >/dev/null
  if [ "${1:-}" = quick ]; then
    cmake --build "$asan" -j "$JOBS" --target "${QUICK_ASAN_TESTS[@]}"
    # examples.readme_snippet's program (a whole press) is not among them.
    ctest --test-dir "$asan" --output-on-failure -j "$JOBS" -E '_NOT_BUILT$|^examples\.readme_snippet$'
  else
    cmake --build "$asan" -j "$JOBS"
    ctest --test-dir "$asan" --output-on-failure -j "$JOBS"
  fi
  [ "${SANITIZE_TSAN:-1}" = 0 ] && return 0
  cmake -S . -B "$tsan" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPALPATE_SANITIZE=thread \
    -DPALPATE_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$tsan" -j "$JOBS" --target hardware_tests
  # The threads: the executor and its watchdog, the bridge's receiver thread and seqlocks, the SPSC ring, the
  # emulator's world thread.
  "$tsan"/tests/hardware_tests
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
  format)
    install_packages
    git ls-files '*.cc' '*.h' | xargs "$(command -v clang-format-14 || command -v clang-format)" -i
    ;;
  tidy)
    shift
    tidy "$@"
    ;;
  fuzz)
    fuzz "${2:-300}"
    ;;
  sanitize)
    sanitize "${2:-}"
    ;;
  *)
    echo "usage: ./dev.sh experiment | test | build | format | tidy [FOLDER...] | fuzz [SECONDS] | sanitize [quick]" >&2
    exit 2
    ;;
esac
