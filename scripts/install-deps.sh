#!/usr/bin/env bash
# The one place that lists what sph2d needs from Debian 12 (bookworm).
# Installs only what is missing, so a second run costs a few seconds.
# Usage: scripts/install-deps.sh               (as root, or with sudo available)
#        scripts/install-deps.sh --validation  also the optional group that only
#                                              scripts/validate.sh needs (PySPH)
set -euo pipefail

WITH_VALIDATION=0
for arg in "$@"; do
  case "$arg" in
    --validation) WITH_VALIDATION=1 ;;
    -h | --help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "install-deps: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config clang-format
  # the scene fuzzer (scripts/fuzz.sh): clang++ with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  # SPH core, scenes and tests
  libtomlplusplus-dev libmuparser-dev libeigen3-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  # headless rendering: the OSMesa context, and the EGL one (SPH_GL=egl; the only one
  # where Mesa >= 25.1 has no OSMesa): EGL, glvnd's libOpenGL and the GL headers
  libosmesa6-dev libegl-dev libegl-mesa0 libopengl-dev libgl-dev
  libglm-dev libpng-dev libfreetype-dev fonts-dejavu-core
  # video and plots
  ffmpeg python3 python3-matplotlib python3-numpy
)

# Optional: PySPH run side by side with sph-render on the Taylor-Green vortex
# (scripts/validate.sh). PySPH compiles its kernels with Cython at run time, so it needs
# a C compiler (build-essential, above) and the Python headers.
VALIDATION_PACKAGES=(
  python3-pysph python3-dev cython3 python3-mako python3-h5py python3-scipy
)
if [ "$WITH_VALIDATION" -eq 1 ]; then
  PACKAGES+=("${VALIDATION_PACKAGES[@]}")
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
