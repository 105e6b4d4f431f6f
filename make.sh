#!/bin/sh
# SPDX-License-Identifier: MIT
# The README's entry point on a bare Debian/Ubuntu: installs make with apt if it is missing, then runs
# `make TARGET...` here (the Makefile installs everything else). ./make.sh sweep | ./make.sh test | ...
set -eu
cd "$(dirname "$0")"
if ! command -v make >/dev/null 2>&1; then
  sudo=$([ "$(id -u)" = 0 ] || echo sudo)
  $sudo apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends make
fi
exec make "$@"
