#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs the whole suite with CTest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VDT_BUILD_DIR:-$root/build}"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
# Two tests at a time on a 2-core machine; each test binary has its own DDS domain.
ctest --test-dir "$build" --output-on-failure --parallel "${VDT_TEST_JOBS:-2}" --timeout 600 "$@"
