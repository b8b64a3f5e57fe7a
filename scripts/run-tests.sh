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
# The fuzzers, briefly: 20000 inputs each from an empty corpus with seed 1, the same
# work on every machine (not input for input: libFuzzer's runs are not repeatable).
# Fuzz by hand for minutes before a submission (scripts/fuzz.sh 300, a new seed each time).
RGBD_FUZZ_SEED=${RGBD_FUZZ_SEED:-1} RGBD_FUZZ_RUNS=${RGBD_FUZZ_RUNS:-20000} RGBD_FUZZ_FRESH=1 \
  bash "$here/scripts/fuzz.sh" "${RGBD_FUZZ_SECONDS:-60}"
cd "$build"
echo "run-tests: installed and built in $(( $(date +%s) - start )) s; running the tests"
exec ctest --output-on-failure -j2
