#!/usr/bin/env bash
# Installs the Debian 12 packages rockdem builds against. Idempotent: packages already present
# are skipped, so the README commands can call it every time at little cost.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libnlopt-dev openmpi-bin libopenmpi-dev
  libdeal.ii-dev petsc-dev libvtk9-dev libboost-math-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
# Known conflicts, named before apt stops with a bare "pkgProblemResolver::Resolve generated breaks":
# Debian 12's python3-paraview (ParaView's Python) ships its own VTK 9 modules, which conflict with
# libvtk9-dev; the paraview GUI package coexists with it.
if [[ " ${missing[*]} " == *" libvtk9-dev "* ]] &&
   dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null | grep -q "install ok installed"; then
  echo "install-deps: python3-paraview (installed) conflicts with libvtk9-dev, which rockdem builds against; remove it (apt-get remove python3-paraview) or build on another machine; the paraview package (GUI) can stay" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
  echo "install-deps: apt-get could not install ${missing[*]}; 'apt-get install --no-install-recommends ${missing[*]}' shows apt's reasons (a conflicting package already installed is the usual one)" >&2
  exit 1
fi
