#!/usr/bin/env bash
# Installs every Debian 12 package valo's build, tests and benchmarks need (Mesa's EGL and
# llvmpipe included, so the OpenGL backend runs without a GPU; Vulkan's loader, lavapipe, the
# validation layers and glslang for the Vulkan backend; Chromium and python3-jsonschema for
# the report and results tests; clang and libFuzzer for the fuzz targets, clang-format for the layout check), then the report's Chart.js from the npm registry
# (package.json, package-lock.json) into node_modules/, which the build embeds.
# Idempotent: packages already present are left alone. Works as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libembree-dev libglm-dev libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
  libtbb-dev libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev libassimp-dev zlib1g-dev
  libepoxy-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-dev glslang-tools spirv-tools
  fonts-dejavu-core libxxhash-dev libpugixml-dev libtinygltf-dev
  chromium python3 python3-jsonschema python3-yaml
  clang-14 libclang-rt-14-dev clang-format-14
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm from Debian only where the machine has none of its own.
command -v npm >/dev/null || missing+=(nodejs npm)
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "install-deps: installing ${missing[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The exact versions package-lock.json records; skipped when they are already there.
cd "$(dirname "$0")/.."
if ! npm ls --depth=0 >/dev/null 2>&1; then
  npm ci --no-audit --no-fund --loglevel=error
fi
