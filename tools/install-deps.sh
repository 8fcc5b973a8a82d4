#!/usr/bin/env bash
# Installs the Debian 12 packages angiofuse needs to build, test and run headless.
# Only packages that are missing are installed; nothing is downloaded outside apt.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools spirv-tools
  libglm-dev libglfw3-dev libx11-dev libopencv-dev catch2 zlib1g-dev libpng-dev
  libnifti2-dev libgdcm-dev libgdcm-tools nlohmann-json3-dev libcli11-dev
  # The viewer's panels: Dear ImGui from Debian (a well-kept packaged library rather than a copy
  # in the repository); its GLFW and Vulkan backends ship as sources in the package's examples
  # and are compiled from there (engine/platform/CMakeLists.txt). Required: the viewer needs it.
  libimgui-dev
)
# A virtual display for the viewer's window tests. Wanted, not required: without it those tests
# say "SKIPPED" and everything else runs, so a machine whose apt cannot fetch it still builds.
wanted=(xvfb xauth)
# Peers measured beside angiofuse in benchmarks; only with --peers (tests do not need them).
peers=(python3-vtk9 python3-skimage elastix plastimatch python3-numpy python3-nibabel python3-matplotlib)

if [[ "${1:-}" == "--peers" ]]; then packages+=("${peers[@]}"); fi

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for p in "${packages[@]}"; do installed "$p" || missing+=("$p"); done
missingWanted=()
for p in "${wanted[@]}"; do installed "$p" || missingWanted+=("$p"); done

if [[ ${#missing[@]} -eq 0 && ${#missingWanted[@]} -eq 0 ]]; then
  echo "install-deps: all $((${#packages[@]} + ${#wanted[@]})) packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq || echo "install-deps: apt-get update failed; trying with the cached package lists"
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if [[ ${#missingWanted[@]} -gt 0 ]]; then
  echo "install-deps: installing ${missingWanted[*]} (for the viewer's window tests)"
  $SUDO apt-get install -y -qq --no-install-recommends "${missingWanted[@]}" ||
    echo "install-deps: WARNING: could not install ${missingWanted[*]}; the viewer's window tests will be skipped"
fi
