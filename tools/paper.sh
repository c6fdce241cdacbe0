#!/bin/sh
# Quick start, command 1: install what is missing, build, and run the paper case
# (cases/paper.opts, on the embedded mesh).  Extra arguments are passed to stenofsi.
#   tools/paper.sh [-option value ...]
set -e
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh build
exec build/stenofsi cases/paper.opts "$@"
