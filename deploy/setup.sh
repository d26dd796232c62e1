#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a built cfsnav: installs every Debian package
# the project builds or runs with, then configures and builds build/. Idempotent: packages
# already present are not reinstalled, and a second run only rebuilds what changed.
#
#   deploy/setup.sh                 install packages, configure, build (Release)
#   deploy/setup.sh --no-build      install packages only
#   deploy/setup.sh --no-test-tools without the tools only tests use (promtool, chromium):
#                                   the container build (deploy/Dockerfile)
#   BUILD_DIR=... CMAKE_ARGS=...    build elsewhere / pass extra CMake options
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$repo/build}
build=1
test_tools=1
for arg in "$@"; do
  case "$arg" in
    --no-build) build=0 ;;
    --no-test-tools) test_tools=0 ;;
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "setup.sh: unknown argument \"$arg\" (see --help)" >&2; exit 2 ;;
  esac
done

step() { printf '\n==> %s\n' "$*"; }
trap 'echo "setup.sh: FAILED at line $LINENO: $BASH_COMMAND" >&2' ERR

# Build tools, then one line per library of the stack (README "Stack").
packages=(
  cmake ninja-build g++ pkg-config git ca-certificates
  cyclonedds-dev cyclonedds-tools                        # DDS C API, idlc, ddsperf
  libbullet-dev                                          # physics and collisions
  libegl-dev libgl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri  # headless EGL + GL (Mesa llvmpipe)
  libembree-dev                                          # Embree: the CPU depth cameras (camera.backend)
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev  # images and plots
  libprotobuf-dev protobuf-compiler                      # configs, checkpoints
  libspdlog-dev libeigen3-dev zlib1g-dev                 # logging, NN math, CRC32
  libdnnl-dev                                            # oneDNN: the bf16 precision mode (sac.precision)
  libonnx-dev                                            # the ONNX schema cfsnav-export writes (onnx.proto)
  nlohmann-json3-dev                                     # JSON documents (the raw policy file's header)
  libgtest-dev libgmock-dev libbenchmark-dev             # tests and benchmarks
  libcpp-httplib-dev libjs-chart.js                      # the learner's dashboard and /metrics
  gnuplot-nox                                            # charts (common/plot: cfsnav-plot, eval)
  openssl                                                # deploy/make-certs.sh (DDS Security)
)
if [ "$test_tools" -eq 1 ]; then
  packages+=(prometheus chromium curl python3)           # tests: promtool, headless page, HTTP, layout check
  packages+=(libopencv-dnn-dev python3-onnx)             # tests: runtimes cfsnav did not write read its ONNX export
  packages+=(python3-kubernetes python3-yaml)           # tests: deploy/k8s checked against the API's types
  packages+=(clang-format)                               # .ci/run: the formatting check
  packages+=(clang libclang-rt-14-dev libomp-14-dev)     # sanitized and libFuzzer trees (.ci/run)
fi

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

step "checking Debian packages (${#packages[@]})"
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  step "installing: ${missing[*]}"
  as_root apt-get update -q
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "all present"
fi

if [ "$build" -eq 0 ]; then
  exit 0
fi

step "configuring $build_dir"
# shellcheck disable=SC2086
cmake -S "$repo" -B "$build_dir" -G Ninja ${CMAKE_ARGS:-}

step "building with $(nproc) jobs"
cmake --build "$build_dir" -j "$(nproc)"

step "done: binaries in $build_dir/bin"
ls "$build_dir/bin"
