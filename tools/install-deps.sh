#!/usr/bin/env bash
# Installs the Debian 12 packages angiofuse needs to build, test and run headless.
# Only packages that are missing are installed; nothing is downloaded outside apt.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools spirv-tools
  libglm-dev libglfw3-dev libopencv-dev catch2 zlib1g-dev
  libnifti2-dev libgdcm-dev libgdcm-tools nlohmann-json3-dev libcli11-dev
  xvfb xauth  # a display for the viewer's tests
)
# Peers measured beside angiofuse in benchmarks; only with --peers (tests do not need them).
peers=(python3-vtk9 python3-skimage elastix plastimatch python3-numpy python3-nibabel)

if [[ "${1:-}" == "--peers" ]]; then packages+=("${peers[@]}"); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
