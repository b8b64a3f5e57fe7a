#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs
# each for SECONDS (default 60), one after another. CI runs it briefly
# (scripts/run-tests.sh: 10 s each); run it longer by hand, e.g.
#   scripts/fuzz.sh 300            # 5 minutes per target
#   scripts/fuzz.sh 3600 fuzz_messages
# Further arguments name the targets to run (default: all). The corpus grows in
# build-fuzz/corpus/<target>/ across runs; crashes land in build-fuzz/crashes/.
# RGBD_FUZZ_SEED fixes libFuzzer's random seed (default: a new one each run);
# RGBD_FUZZ_RUNS stops each target after that many inputs (SECONDS still caps it);
# RGBD_FUZZ_FRESH=1 starts from an empty corpus (build-fuzz/fresh/<target>/) instead
# of the grown one. The test command uses all three (seed 1, 20000 runs, fresh), so
# its brief run does the same amount of work from the same start on every machine.
# It is still not repeatable input for input (coverage feedback differs between runs:
# the same seed gave 43 and 52 corpus inputs), so fuzz by hand for minutes before a
# submission. Prints, per target, the executions, the corpus size and whether it crashed.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
all_targets=(fuzz_messages fuzz_sequence_folder fuzz_config fuzz_pipeline_config fuzz_channel_monitor)
if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; echo "targets: ${all_targets[*]}"; exit 0; fi
seconds=${1:-60}
seed=${RGBD_FUZZ_SEED:-0}
[[ $seed =~ ^[0-9]+$ ]] || { echo "fuzz: RGBD_FUZZ_SEED must be a whole number, got '$seed'" >&2; exit 2; }
runs_limit=${RGBD_FUZZ_RUNS:--1}
[[ $runs_limit =~ ^-?[0-9]+$ ]] || { echo "fuzz: RGBD_FUZZ_RUNS must be a whole number, got '$runs_limit'" >&2; exit 2; }
fresh=${RGBD_FUZZ_FRESH:-0}
[[ $seconds =~ ^[0-9]+$ ]] || { echo "fuzz: SECONDS must be a whole number, got '$seconds'" >&2; exit 2; }
[[ $# -gt 0 ]] && shift
targets=("${@:-${all_targets[@]}}")
for t in "${targets[@]}"; do
  [[ " ${all_targets[*]} " == *" $t "* ]] || { echo "fuzz: unknown target '$t' (known: ${all_targets[*]})" >&2; exit 2; }
done
build=${RGBD_FUZZ_BUILD_DIR:-$here/build-fuzz}
mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DRGBD_FUZZ=ON -DRGBD_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target "${targets[@]}" >"$build/build.log" 2>&1 || { tail -30 "$build/build.log" >&2; exit 1; }
mkdir -p "$build/crashes"
failed=0
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  [[ $fresh == 1 ]] && corpus="$build/fresh/$target" && rm -rf "$corpus"
  mkdir -p "$corpus"
  if "$build/bin/$target" "$corpus" -max_total_time="$seconds" -runs="$runs_limit" -seed="$seed" -max_len=4096 -rss_limit_mb=2048 \
       -artifact_prefix="$build/crashes/$target-" -print_final_stats=1 >"$build/$target.log" 2>&1; then
    runs=$(grep -m1 'stat::number_of_executed_units' "$build/$target.log" | awk '{print $2}')
    seed_text="seed $seed"; [[ $seed == 0 ]] && seed_text="a new seed"
    echo "fuzz: $target: ${runs:-?} runs ($seed_text, at most ${seconds} s), corpus $(ls "$corpus" | wc -l) inputs, no crash"
  else
    echo "fuzz: $target FAILED; see $build/$target.log and $build/crashes/" >&2
    tail -30 "$build/$target.log" >&2
    failed=1
  fi
done
exit $failed
