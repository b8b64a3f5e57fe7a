#!/usr/bin/env bash
# Builds a one-frame labelled sequence folder (TUM layout, ../shared/data/README.md) from the
# shared TUM frame and the project's own label (config/labels/tum-plastic-bag.csv), without
# copying the data: the images are symbolic links into the shared data folder.
#   bash scripts/tum-labelled-sequence.sh OUT_DIR [SHARED_DATA_DIR]
#   build/bin/rgbd-eval --out /tmp/tum-eval OUT_DIR
set -euo pipefail
if [[ $# -lt 1 || $1 == -h || $1 == --help ]]; then
  echo "usage: $0 OUT_DIR [SHARED_DATA_DIR (default: ../shared/data beside the repository, or \$RGBD_SHARED_DATA)]"
  exit $([[ $# -lt 1 ]] && echo 2 || echo 0)
fi
repo=$(cd "$(dirname "$0")/.." && pwd)
data=${2:-${RGBD_SHARED_DATA:-$repo/../shared/data}}
color=$data/tum/TUM_color.png
depth=$data/tum/TUM_depth.png
labels=$repo/config/labels/tum-plastic-bag.csv
for f in "$color" "$depth" "$labels"; do
  [[ -f $f ]] || { echo "$0: $f is missing" >&2; exit 1; }
done
out=$1
mkdir -p "$out/rgb" "$out/depth"
t=1.000000  # the timestamp of the label file
ln -sfn "$(realpath "$color")" "$out/rgb/$t.png"
ln -sfn "$(realpath "$depth")" "$out/depth/$t.png"
printf '# colour: %s\n# timestamp filename\n%s rgb/%s.png\n' "$color" "$t" "$t" > "$out/rgb.txt"
printf '# depth: %s (16-bit, metres = value / 5000)\n# timestamp filename\n%s depth/%s.png\n' "$depth" "$t" "$t" > "$out/depth.txt"
# TUM's default intrinsics (shared/data/README.md).
printf 'fx: 525\nfy: 525\ncx: 319.5\ncy: 239.5\nwidth: 640\nheight: 480\ndepth_scale: 5000\n' > "$out/camera.yaml"
cp "$labels" "$out/labels.csv"
echo "$out: 1 labelled frame (links into $data/tum)"
