#!/bin/sh
# Configure (once) and build stenofsi in build/ (or in $1).
#   tools/build.sh [builddir] [meson setup options...]
set -e
cd "$(dirname "$0")/.."
dir=${1:-build}
[ $# -gt 0 ] && shift
if [ ! -f "$dir/build.ninja" ]; then
  meson setup "$dir" "$@"
fi
ninja -C "$dir"
