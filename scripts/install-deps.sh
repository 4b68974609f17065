#!/usr/bin/env bash
# Installs the Debian packages gmi needs, only those missing. Safe to run again.
#   bash scripts/install-deps.sh [extra packages...]
# (make fuzz adds clang and libclang-rt-14-dev: clang only recommends its libFuzzer and sanitizer
# runtimes, and the install below skips recommendations)
set -euo pipefail
pkgs=(cmake make g++ ninja-build pkg-config libeigen3-dev libcli11-dev nlohmann-json3-dev
      libtomlplusplus-dev libgtest-dev libgmock-dev libbenchmark-dev libcairo2-dev
      libcpp-httplib-dev libqhull-dev
      libtinygltf-dev  # glTF 2.0 in and out (gmi::gltf; its implementation is compiled with nlohmann-json)
      fonts-dejavu-core  # plot text (gmi::plot asks fontconfig for DejaVu Sans)
      # the Python package gmi (python/, docs/python.md): pybind11 and Python's headers to build
      # it; numpy, pytest, dask and distributed (gmi.dask) for it and its tests; venv to install it
      python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-dask
      python3-distributed python3-venv
      "$@")
# The page of gmi serve and its browser tests: chromium (driven headless by Playwright), and node
# with npm for `npm ci` in web/ (three.js, playwright-core, gltf-validator). A node already installed from
# elsewhere (its own npm included) is used as it is.
pkgs+=(chromium)
# The page's runtime in WebAssembly (make wasm): Debian's emscripten (with its clang, lld, binaryen
# and prebuilt system libraries).
pkgs+=(emscripten)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  missing+=(nodejs npm)
fi
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "gmi: installing missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "gmi: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
