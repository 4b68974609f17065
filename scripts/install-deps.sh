#!/usr/bin/env bash
# Installs the Debian packages gmi needs, only those missing. Safe to run again.
set -euo pipefail
pkgs=(cmake make g++ ninja-build pkg-config libeigen3-dev libcli11-dev nlohmann-json3-dev
      libtomlplusplus-dev libgtest-dev libgmock-dev libbenchmark-dev libcairo2-dev
      libcpp-httplib-dev libqhull-dev clang
      fonts-dejavu-core)  # plot text (gmi::plot asks fontconfig for DejaVu Sans)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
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
