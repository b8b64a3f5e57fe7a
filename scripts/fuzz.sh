#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs
# each for SECONDS (default 60). CI runs it briefly (scripts/run-tests.sh);
# run it longer by hand: scripts/fuzz.sh 3600. Crashes land in build-fuzz/crashes/.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
build=${RGBD_FUZZ_BUILD_DIR:-$here/build-fuzz}
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DRGBD_FUZZ=ON -DRGBD_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target fuzz_messages fuzz_sequence_folder fuzz_config >"$build/build.log" 2>&1 || { tail -30 "$build/build.log" >&2; exit 1; }
mkdir -p "$build/crashes"
failed=0
for target in fuzz_messages fuzz_sequence_folder fuzz_config; do
  corpus="$build/corpus/$target"
  mkdir -p "$corpus"
  if "$build/bin/$target" "$corpus" -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 \
       -artifact_prefix="$build/crashes/$target-" -print_final_stats=1 >"$build/$target.log" 2>&1; then
    runs=$(grep -m1 'stat::number_of_executed_units' "$build/$target.log" | awk '{print $2}')
    echo "fuzz: $target: ${runs:-?} runs in ${seconds} s, no crash"
  else
    echo "fuzz: $target FAILED; see $build/$target.log and $build/crashes/" >&2
    tail -30 "$build/$target.log" >&2
    failed=1
  fi
done
exit $failed
