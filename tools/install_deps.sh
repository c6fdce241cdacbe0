#!/bin/sh
# Install what stenofsi needs from Debian 12's archive, if it is missing (idempotent).
#   tools/install_deps.sh
set -e
pkgs="build-essential pkg-config meson ninja-build python3 petsc-dev libsundials-dev libmetis-dev gmsh libgmsh-dev libopenblas0-serial python3-matplotlib valgrind"
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -z "$missing" ]; then
  echo "install_deps: all packages present"
  exit 0
fi
echo "install_deps: installing$missing"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq $missing
