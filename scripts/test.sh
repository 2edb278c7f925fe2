#!/usr/bin/env bash
# The README's test command (and CI's): set up (install, build in Release), then run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cd "${STORM_BUILD_DIR:-build}"
ctest --output-on-failure -j2
cd ..
# The CI regression suite: every criterion of scenarios/suites/ci.yaml must hold (exit 1 names the
# failing one); JUnit XML and the per-job results land in build/ci-suite.
"${STORM_BUILD_DIR:-build}/harness/storm" suite scenarios/suites/ci.yaml --jobs 2 --out "${STORM_BUILD_DIR:-build}/ci-suite"
