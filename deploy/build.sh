#!/usr/bin/env bash
# Configures and builds AAM-VDT in build/ (Release with debug info, Ninja). Extra arguments go to cmake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VDT_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja "$@" >/dev/null
cmake --build "$build" --parallel "${VDT_BUILD_JOBS:-$(nproc)}"
