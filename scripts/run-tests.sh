#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test.
# Tests run two at a time, except the integration tests (real processes over
# udpm in private network namespaces, 30 Hz streams), which run alone
# (RUN_SERIAL). Tests that need ../shared/data or root skip, saying why.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${RGBD_BUILD_DIR:-$here/build}
start=$(date +%s)
bash "$here/scripts/build.sh" "$@"
# The fuzzers, briefly (RGBD_FUZZ_SECONDS each; scripts/fuzz.sh 3600 for a long run
# with a new seed each time). A fixed seed makes this brief run the same on every
# machine, so a crash it finds is found here first, not by chance in CI.
RGBD_FUZZ_SEED=${RGBD_FUZZ_SEED:-1} bash "$here/scripts/fuzz.sh" "${RGBD_FUZZ_SECONDS:-10}"
cd "$build"
echo "run-tests: installed and built in $(( $(date +%s) - start )) s; running the tests"
exec ctest --output-on-failure -j2
