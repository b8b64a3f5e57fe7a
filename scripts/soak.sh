#!/usr/bin/env bash
# The soak: runs the main pipeline (config/pipeline.yaml through rgbd-launch,
# capture at 30 Hz) for MINUTES (default 10) and samples every module's
# resident memory (VmRSS of /proc/PID/status) every --period seconds. Prints
# each module's RSS at the end of the baseline (default: minute 1) and at the
# end, with the ratio, and exits 1 when one grew by more than --limit percent
# (default 10) or a module was restarted (its memory would start afresh).
#
#   scripts/soak.sh [MINUTES] [--baseline S] [--period S] [--limit PCT] [--pipeline FILE] [--keep DIR]
#
# Environment: RGBD_BUILD_DIR (default build/). Needs root (private network namespace).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${RGBD_BUILD_DIR:-$here/build}
minutes=10 baseline=60 period=10 limit=10 pipeline=$here/config/pipeline.yaml keep=""
usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case $1 in
    -h|--help) usage; exit 0 ;;
    --baseline) baseline=$2; shift 2 ;;
    --period) period=$2; shift 2 ;;
    --limit) limit=$2; shift 2 ;;
    --pipeline) pipeline=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    -*) echo "soak: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) minutes=$1; shift ;;
  esac
done
[[ $minutes =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak: MINUTES must be a number, got '$minutes'" >&2; exit 2; }
duration=$(awk -v m="$minutes" 'BEGIN{printf "%d", m*60}')
(( duration > baseline )) || { echo "soak: the run ($duration s) must be longer than the baseline ($baseline s)" >&2; exit 2; }
[[ -x $build/bin/rgbd-launch ]] || { echo "soak: $build/bin/rgbd-launch not found (build first or set RGBD_BUILD_DIR)" >&2; exit 2; }
[[ -r $pipeline ]] || { echo "soak: pipeline file $pipeline cannot be read" >&2; exit 2; }

out=${keep:-$(mktemp -d /tmp/rgbd-soak.XXXXXX)}
mkdir -p "$out"
cleanup() {
  if [[ -n ${L:-} ]]; then kill -TERM "$L" 2>/dev/null || true; wait "$L" 2>/dev/null || true; fi
  if [[ -z $keep ]]; then rm -rf "$out"; fi
}
trap cleanup EXIT
# The LCM log of a long run is gigabytes; it lives in $out and goes with it.
# The launcher runs until this script stops it (SIGTERM) after the last sample.
"$build/bin/rgbd-launch" "$pipeline" --log-dir "$out/logs" --print-period 10 \
  --summary "$out/summary.json" >"$out/launch.txt" 2>&1 &
L=$!
echo "soak: $pipeline for $duration s (launcher pid $L), RSS every $period s, baseline at $baseline s, limit +$limit%"
samples=$out/samples.tsv
: >"$samples"
start=$(date +%s)
t=0
while (( t + period <= duration )) && kill -0 "$L" 2>/dev/null; do
  sleep "$period"
  t=$(( $(date +%s) - start ))
  for pid in $(pgrep -P "$L" || true); do
    name=$(cat "/proc/$pid/comm" 2>/dev/null) || continue
    rss=$(awk '/^VmRSS:/{print $2}' "/proc/$pid/status" 2>/dev/null) || continue
    [[ -n $rss ]] && printf '%s\t%s\t%s\t%s\n' "$t" "$name" "$pid" "$rss" >>"$samples"
  done
done
kill -0 "$L" 2>/dev/null || echo "soak: the launcher stopped early; see $out/launch.txt" >&2
kill -TERM "$L" 2>/dev/null || true
wait "$L" || true
L=""
echo "soak: launcher's last status table:"
awk '/^--- /{block=""} {block=block $0 "\n"} END{printf "%s", block}' "$out/launch.txt" | sed 's/^/  /'
# baseline = the first sample at or after $baseline s; end = the last sample; a changed pid = restarted.
awk -F'\t' -v base="$baseline" -v limit="$limit" '
  { if (!($2 in first_pid)) { first_pid[$2] = $3; order[++n] = $2 }
    if ($3 != first_pid[$2]) restarted[$2] = 1
    if ($1 >= base && !($2 in b)) { b[$2] = $4; bt[$2] = $1 }
    e[$2] = $4; et[$2] = $1 }
  END {
    printf "%-16s %12s %12s %8s\n", "module", "RSS@" base "s kB", "RSS@end kB", "ratio"
    bad = 0
    for (i = 1; i <= n; ++i) { m = order[i]
      if (!(m in b)) { printf "%-16s %12s %12d %8s  (no sample after the baseline)\n", m, "-", e[m], "-"; bad = 1; continue }
      r = e[m] / b[m]
      flag = r > 1 + limit / 100 ? "  GREW" : ""
      if (m in restarted) flag = flag "  RESTARTED"
      if (flag != "") bad = 1
      printf "%-16s %12d %12d %8.3f%s\n", m, b[m], e[m], r, flag }
    if (n == 0) { print "soak: no module was sampled"; bad = 1 }
    exit bad }' "$samples" && rc=0 || rc=1
echo "soak: samples in $samples${keep:+ (kept)}"
(( rc == 0 )) && echo "soak: PASS: no module grew by more than $limit%" || echo "soak: FAIL" >&2
exit $rc
