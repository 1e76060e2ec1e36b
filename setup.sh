#!/usr/bin/env bash
# auf set-up: installs missing Debian 12 packages, builds, then runs one job.
#
#   ./setup.sh demo [auf demo options]   build, run the embedded default scenario, print the run folder
#   ./setup.sh test [--sanitize]         build, run the whole test suite (--sanitize: ASan+UBSan build)
#
# Idempotent: packages already installed are skipped, an existing build is reused incrementally.
# Without root it prints the exact apt-get line to run and stops.
set -euo pipefail
cd "$(dirname "$0")"

readonly PACKAGES=(
  cmake g++ make pkg-config git ca-certificates
  libeigen3-dev libopencv-dev libosmesa6-dev libpcl-dev libcgal-dev
  libsvm-dev liblbfgspp-dev libopenblas-dev libcairo2-dev fonts-dejavu-core
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libsqlite3-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)

install_packages() {
  local missing=()
  for package in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$package")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local line="apt-get update && apt-get install -y --no-install-recommends ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "auf needs these Debian packages; run as root:" >&2
    echo "  $line" >&2
    exit 1
  fi
  echo "installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build() {
  local dir=$1
  shift
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DAUF_WERROR=ON "$@" >/dev/null
  fi
  # Progress lines hidden; warnings and errors shown; pipefail keeps cmake's exit status.
  if ! cmake --build "$dir" -j "$(nproc)" 2>&1 | { grep -vE '^\[ *[0-9]+%\] ' || true; }; then
    echo "build failed" >&2
    exit 1
  fi
}

job=${1:-}
[ $# -gt 0 ] && shift
case "$job" in
  demo)
    install_packages
    build build
    build/gui-headless/auf demo --out out/demo "$@"
    ;;
  test)
    install_packages
    if [ "${1:-}" = "--sanitize" ]; then
      # -Werror stays with the release build: sanitizer instrumentation makes GCC 12 emit
      # false -Wmaybe-uninitialized warnings inside libstdc++ (<regex>); they are shown, not fatal.
      build build-asan -DAUF_SANITIZE=ON -DAUF_WERROR=OFF
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        LSAN_OPTIONS="suppressions=$PWD/tests/support/lsan.supp:print_suppressions=0" \
        ctest --test-dir build-asan --output-on-failure -j "$(nproc)"
    else
      build build
      ctest --test-dir build --output-on-failure -j "$(nproc)"
    fi
    ;;
  *)
    sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
