#!/usr/bin/env bash
# The README's test command (and CI's): set up (install, build in Release), then run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cd "${STORM_BUILD_DIR:-build}"
ctest --output-on-failure -j2
