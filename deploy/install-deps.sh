#!/usr/bin/env bash
# Installs every Debian 12 package the project needs. Idempotent: installs only what is missing.
# Runs apt-get directly as root, through sudo otherwise.
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config git ccache
  libeigen3-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libsimbody-dev liburdfdom-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev
  libcairo2-dev
  libglpk-dev
  libwebsocketpp-dev libasio-dev
  cyclonedds-dev cyclonedds-tools
  clang libclang-rt-14-dev
  iproute2 openssl procps psmisc util-linux python3
)
# Node.js and npm (for the Foxglove decoding test) only when the machine has none: a Node.js from
# another source (e.g. nodesource) conflicts with Debian's npm package.
if ! command -v node >/dev/null 2>&1; then PACKAGES+=(nodejs); fi
if ! command -v npm >/dev/null 2>&1; then PACKAGES+=(npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; fi
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
