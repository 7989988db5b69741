#!/usr/bin/env bash
# Installs the Debian packages headforge needs (only those missing), then configures and builds into build/.
# Idempotent: a second run installs nothing and rebuilds only what changed.
#   bash scripts/setup.sh [--build-dir DIR] [--sanitize] [--test-subset] [--fuzz] [--fixture-tools] [--no-build]
# --test-subset builds only the sanitizer subset of the tests (HEADFORGE_TEST_SUBSET, what .ci/run runs under ASan);
# --fuzz also installs clang and its libFuzzer and OpenMP runtimes (scripts/fuzz.sh builds the targets).
# --fixture-tools also installs what the fixture scripts and scripts/convert_weights.py run with (Debian's python3-torch,
# -torchvision, -scipy, -h5py); the build and the tests never need them.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
build_type=Release
sanitize=OFF
do_build=1
test_subset=OFF
fuzz=0
fixture_tools=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --sanitize) sanitize=ON; build_type=RelWithDebInfo; shift ;;
    --no-build) do_build=0; shift ;;
    --test-subset) test_subset=ON; shift ;;
    --fuzz) fuzz=1; shift ;;
    --fixture-tools) fixture_tools=1; shift ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option $1" >&2; exit 1 ;;
  esac
done

# Every package the build, the tests and the benchmarks use.
packages=(
  build-essential cmake git pkg-config
  libeigen3-dev        # tensors' GEMM and sparse products
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev     # bench/ (headforge-bench)
  libopenblas-dev      # ../shared/bench/torch_ref/peak_flops.cpp, the FP32 peak the figures quote (experiments/superres_figures.sh)
  libcli11-dev         # the headforge CLI
  libopenimageio-dev   # framework/io/image: PNG, EXR, JPEG, TIFF reading/writing and filtered resizing
  openimageio-tools    # OpenImageIOTargets.cmake references /usr/bin/iconvert and friends
  libopenmesh-dev      # framework/io/mesh: OBJ/PLY reading with per-halfedge UVs
  libdnnl-dev          # oneDNN: the fast convolution kernels (ops/conv_onednn.cpp)
  ocl-icd-opencl-dev   # dnnl-config.cmake looks for OpenCL; libdnnl-dev only recommends it
  libyaml-cpp-dev      # framework/io/config: YAML configs
  nlohmann-json3-dev   # the CLI's --json output, stats.jsonl
  libhdf5-dev          # checkpoints (HDF5 C API)
  libssl-dev           # SHA-256 of checkpoint parameters (libcrypto)
  fonts-dejavu-core    # the font figures' labels are drawn with (OIIO render_text)
  libceres-dev         # eval/hsv_baseline: the HSV baseline's offset fit (Table 3)
  libzip-dev           # framework/io/npy: .npz archives (pytorch-fid's statistics files)
  libtinygltf-dev      # render/export_gltf: the .glb writer (and the tests' reader)
  nodejs               # runs the Khronos glTF-Validator in the export test (scripts/validate_gltf.mjs)
)
# npm installs the validator; a node that ships its own npm (not Debian's) needs no package for it.
command -v npm >/dev/null 2>&1 || packages+=(npm)
if [ "$fuzz" = 1 ]; then
  packages+=(clang libclang-rt-dev libomp-dev)  # scripts/fuzz.sh: libFuzzer and clang's OpenMP; never the default build
fi

if [ "$fixture_tools" = 1 ]; then
  packages+=(python3-torch python3-torchvision python3-scipy python3-h5py)  # scripts/make_*_fixtures.py, convert_weights.py
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# The Khronos glTF-Validator, pinned, into .tools/ (ignored by git); the export test skips without it. Without a
# network a developer's setup goes on, saying so; CI's fails.
validator_version=2.0.0-dev.3.10
if ! grep -qs "\"version\": \"$validator_version\"" "$root/.tools/node_modules/gltf-validator/package.json"; then
  echo "setup.sh: installing gltf-validator@$validator_version into .tools/" >&2
  if ! npm install --prefix "$root/.tools" --no-audit --no-fund --silent "gltf-validator@$validator_version" >&2; then
    if [ "${CI:-}" = true ]; then echo "setup.sh: npm install gltf-validator failed" >&2; exit 1; fi
    echo "setup.sh: warning: npm install gltf-validator failed; the glTF validation test will be skipped" >&2
  fi
fi

[ "$do_build" = 1 ] || exit 0
jobs="$(nproc 2>/dev/null || echo 2)"
# (The subset's -O1 -g1 is set in CMakeLists.txt.)
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" -DHEADFORGE_SANITIZE="$sanitize" \
  -DHEADFORGE_TEST_SUBSET="$test_subset" >/dev/null
if [ "$test_subset" = ON ]; then
  cmake --build "$build_dir" -j "$jobs" --target headforge-tests  # the library tests only: no CLI, no benchmarks
else
  cmake --build "$build_dir" -j "$jobs"
fi
