#!/usr/bin/env bash
# Installs every Debian 12 package Cairn needs to build, run and test.
# Idempotent and non-interactive; runs as root or through sudo.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git clang libclang-rt-14-dev
  # the firmware's layout tables are generated at build time (firmware/tools/layout_tables.py)
  python3
  # libraries
  qt6-base-dev qt6-base-dev-tools qt6-serialport-dev libqt6sql6-sqlite libqt6sql6-psql
  libqt6opengl6-dev libgl-dev
  libvtk9-dev libeigen3-dev libopencv-dev libsdl2-dev libnanoflann-dev libbenchmark-dev
  # the control center's datagram authentication (core/center)
  libsodium-dev
  # headless GUI tests, screenshots, the database server used by the tests
  xvfb xauth xfonts-base imagemagick postgresql
  # libpq itself: the PostgreSQL ingest by binary COPY (core/store/postgres_copy.h)
  libpq-dev
  # packaging (.deb through CPack)
  dpkg-dev file
)

if [ "$(id -u)" -eq 0 ]; then SUDO=(); else SUDO=(sudo); fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
