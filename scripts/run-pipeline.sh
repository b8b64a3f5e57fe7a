#!/usr/bin/env bash
# The main job: installs what is missing, builds, then runs the whole pipeline
# (config/pipeline.yaml) as separate processes on the project's generated
# office scene, inside a private network namespace, for DURATION seconds
# (default 30; 0 = until Ctrl-C). Further arguments go to rgbd-launch.
# Output: out/pipeline/ (module logs, pipeline.lcmlog, viewer PNGs, summary.json).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${RGBD_BUILD_DIR:-$here/build}
duration=${1:-30}
[[ $# -gt 0 ]] && shift
bash "$here/scripts/build.sh" >/dev/null
out=${RGBD_OUT:-$here/out/pipeline}
rm -rf "$out"
mkdir -p "$out"
"$build/bin/rgbd-launch" "$here/config/pipeline.yaml" --log-dir "$out" --duration "$duration" \
  --summary "$out/summary.json" "$@"
echo
echo "run-pipeline: outputs in $out"
echo "  replay:  LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304' lcm-logplayer $out/pipeline.lcmlog"
echo "  viewer:  $(ls "$out/viewer" 2>/dev/null | wc -l) PNGs in $out/viewer"
