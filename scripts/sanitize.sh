#!/usr/bin/env bash
# The sanitizer run: configures build-asan/ with -DRGBD_SANITIZE=ON (ASan + UBSan,
# every module and test folder), builds it, and runs the whole ctest suite there,
# integration tests included (their processes are instrumented too).
#
#   scripts/sanitize.sh [--build-only] [extra ctest arguments]
#
# Excluded, each for a reason outside our code (docs/STACK-NOTES.md):
#   - tests that run PCL's MovingLeastSquares (paper mode): every MLS call aborts
#     with "AddressSanitizer: bad-free" inside libpcl_surface (an aligned vector
#     grown by our instantiation and freed by the library's); see KNOWN_PCL_ABORTS.
#   - SlowDetector: it asserts rates and a flat RSS; instrumented, the synthetic
#     capture runs at 1.5 Hz (no frame to drop) and ASan's quarantine of freed
#     memory grows every RSS. Its pipeline is sanitized by the other robustness tests.
# UBSan stops at the first report (halt_on_error), so undefined behaviour fails the
# test that hit it. LeakSanitizer is off: Debian's LCM, OpenNI2 and glib keep
# process-lifetime allocations it would report as leaks at every exit.
# Environment: RGBD_ASAN_BUILD_DIR (default build-asan), RGBD_ASAN_JOBS (default 2),
# RGBD_ASAN_FLAGS (default -O1 -g1); RGBD_ASAN_MODULES / RGBD_ASAN_TEST_DIRS (default: all)
# for a partial run, e.g. RGBD_ASAN_MODULES="monitor;launcher" RGBD_ASAN_TEST_DIRS="common;tools;integration;launcher".
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${RGBD_ASAN_BUILD_DIR:-$here/build-asan}
jobs=${RGBD_ASAN_JOBS:-2}
build_only=0
if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
if [[ ${1:-} == --build-only ]]; then build_only=1; shift; fi
# Tests whose code path reaches MovingLeastSquares::process (found by this script's first run).
KNOWN_PCL_ABORTS=${RGBD_ASAN_EXCLUDE:-'PaperMode|paper|UnorganizedCloudHasNoNaN|SlowDetector'}
start=$(date +%s)
mkdir -p "$build"
# -O1 -g1: what ASan recommends (line numbers in reports), and half the compile time of -O2 -g.
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="${RGBD_ASAN_FLAGS:--O1 -g1}" \
  -DCMAKE_C_FLAGS="${RGBD_ASAN_FLAGS:--O1 -g1}" -DRGBD_SANITIZE=ON -DRGBD_MODULES="${RGBD_ASAN_MODULES:-}" -DRGBD_TEST_DIRS="${RGBD_ASAN_TEST_DIRS:-}" \
  -DRGBD_BUILD_BENCHMARKS=OFF >"$build/cmake.log" 2>&1 || { tail -20 "$build/cmake.log" >&2; exit 1; }
cmake --build "$build" -j"$jobs" >"$build/build.log" 2>&1 || { grep -m5 -B2 -A5 'error' "$build/build.log" >&2; exit 1; }
echo "sanitize: built $build in $(( $(date +%s) - start )) s"
(( build_only )) && exit 0
# No strict_string_checks: libxkbcommon-x11 (HighGUI's Qt window) strndup()s a counted,
# unterminated buffer, which is legal and which that check reports as an overflow.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:detect_stack_use_after_return=0}
# UBSan's vptr check is off in the build (top CMakeLists.txt, -fno-sanitize=vptr): GCC's
# check reports every callback of LCM's member-pointer subscription (lcm-cpp-impl.hpp:108).
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Tests that pace a pipeline by wall time slow it down this much (instrumented modules
# take ~4x longer a frame; test/robustness/two_hosts_test.cpp).
export RGBD_TEST_SLOWDOWN=${RGBD_TEST_SLOWDOWN:-4}
cd "$build"
echo "sanitize: ctest, excluding '$KNOWN_PCL_ABORTS' (PCL MLS aborts under ASan inside libpcl_surface; SlowDetector's rates)"
set +e  # a failing ctest must still reach the summary below
ctest --output-on-failure -j2 -E "$KNOWN_PCL_ABORTS" "$@" 2>&1 | tee "$build/ctest.log"
rc=${PIPESTATUS[0]}
set -e
echo "sanitize: ctest exit $rc; sanitizer reports in the output: $(grep -c -E 'ERROR: (Address|Undefined)Sanitizer|runtime error:' "$build/ctest.log" || true)"
exit "$rc"
