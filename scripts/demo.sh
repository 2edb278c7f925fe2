#!/usr/bin/env bash
# The README's main command: set up (install, build in Release), then run the built-in demo.
# Extra arguments go to `storm demo` (see `storm demo --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh storm   # only what the demo needs: the tests are built by scripts/test.sh
exec "${STORM_BUILD_DIR:-build}/cli/storm" demo "$@"
