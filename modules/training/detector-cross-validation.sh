#!/usr/bin/env bash
# Cross-validation of whitened-hog training options on the train side of config/composite.yaml,
# by photo and by background, so that options are chosen without the unseen split:
# fold k of 5 holds out the train photos 2k and 2k+1 (in instances.csv order) and every 5th
# train background from the k-th; the unseen photos and backgrounds are in no fold.
# Per fold: rgbd-composite seeds 11 (templates) and CALIB_SEEDS (calibration) on the fold's
# fitting side, seed 1 on its held-out side; rgbd-train-detector with the given options; then
# its --evaluate on the held-out side. Prints the pooled found / false-positive figures.
# HELDOUT_SEEDS (default "1"): more held-out composite seeds give more frames with a bag (pooled
# on a second line); their bare frames repeat seed 1's, so false positives are counted on seed 1.
# Usage: modules/training/detector-cross-validation.sh OUT_DIR "21 22" [rgbd-train-detector options...]
# e.g.   modules/training/detector-cross-validation.sh out/cv-forest "21 22 23 24" --combiner forest --fp-weight 4
# Needs a build (build/bin) and the shared data; ~2 min a fold on 2 cores.
# RGBD_SEGMENTER_CONFIG: the segmenter YAML the detector trains and is evaluated with (default config/segmenter.yaml).
# CALIB_TINY=1: each calibration seed also composites the fit side's 32-px photos far away
# (--instances tiny --max-upscale 2.5) into the calibration, as the build does.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)  # the project root
bin=${RGBD_BUILD_DIR:-$here/build}/bin
[[ $# -ge 2 ]] || { sed -n '2,14p' "$0"; exit 2; }
out=$1 seeds=$2
shift 2
heldout_seeds=${HELDOUT_SEEDS:-1}
[[ " $heldout_seeds " == *" 1 "* ]] || { echo "detector-cross-validation: HELDOUT_SEEDS must include 1" >&2; exit 2; }
data=${RGBD_DATA_DIR:-$here/../shared/data}
[[ -f $data/backpacks/instances.csv ]] || { echo "detector-cross-validation: no real data in $data" >&2; exit 1; }
segmenter_config=${RGBD_SEGMENTER_CONFIG:-$here/config/segmenter.yaml}
[[ -f $segmenter_config ]] || { echo "detector-cross-validation: no segmenter config $segmenter_config" >&2; exit 1; }
mkdir -p "$out"
# The fold configs, from the split's own lists.
"$bin/rgbd-composite" --split train --list --data-dir "$data" > "$out/train.list"
python3 - "$here/config/composite.yaml" "$out" "$data" <<'PY'
import re, sys
cfg, out, data = sys.argv[1], sys.argv[2], sys.argv[3]
text = open(cfg).read()
unseen_photos = re.findall(r'^    - (\S+)', text[text.index('unseen_photos:'):text.index('tiny:')], re.M)
bg = text[text.index('backgrounds:'):]
# The train list's entries: a line "    - ..." and the lines indented under it (an entry may span lines).
train, entry = [], None
for line in bg[bg.index('train:'):bg.index('unseen:')].split('\n')[1:]:
    code = line.split('#')[0].rstrip() if '"' not in line.split('#')[0] else line.rstrip()
    if line.startswith('    - '):
        if entry is not None: train.append(entry)
        entry = code[6:].strip()
    elif entry is not None and line.startswith('      ') and code.strip():
        entry += ' ' + code.strip()
if entry is not None: train.append(entry)
train = [re.sub(r'\s*#[^"]*$', '', t) for t in train]
instances = open(out + '/train.list').read().split('instances:')[1].split('\n')[0].split()
photos = []
for i in instances:
    p = i.rsplit('_', 1)[0]
    if p not in photos: photos.append(p)
for k in range(5):
    y = 'data_dir: %s\nbackpacks:\n  instances: backpacks/instances.csv\n  unseen_photos:\n' % data
    y += ''.join('    - %s\n' % p for p in photos[2 * k:2 * k + 2])
    y += '  excluded_photos:\n' + ''.join('    - %s\n' % p for p in unseen_photos)
    y += 'tiny:\n  boxes: backpacks-32px/boxes.csv\n  unseen_modulus: 5\nbackgrounds:\n  train:\n'
    y += ''.join('    - %s\n' % b for i, b in enumerate(train) if i % 5 != k) + '  unseen:\n'
    y += ''.join('    - %s\n' % b for i, b in enumerate(train) if i % 5 == k)
    open('%s/fold%d.yaml' % (out, k), 'w').write(y)
PY
cfg="--filter-config $here/config/cloud-filter.yaml --segmenter-config $segmenter_config"
# composite DIR ARGS...: rgbd-composite into DIR unless a finished DIR is there. It writes to DIR.part
# and renames, so a stopped run leaves no half-written folder for the next run to take as done.
composite() {
  local dir=$1
  shift
  [[ -d $dir ]] && return
  rm -rf "$dir.part"
  "$bin/rgbd-composite" "$@" --out "$dir.part" > /dev/null
  mv "$dir.part" "$dir"
}
for k in 0 1 2 3 4; do
  f=$out/fold$k
  calib=()
  for s in 11 $seeds; do
    composite $f-fit-$s --split train --config $f.yaml --seed $s
    [[ $s == 11 ]] || calib+=("$f-fit-$s")
    if [[ $s != 11 && ${CALIB_TINY:-0} == 1 ]]; then
      composite $f-fit-tiny-$s --split train --config $f.yaml --seed $s --instances tiny --max-upscale 2.5 \
        --negatives-per-background 0
      calib+=("$f-fit-tiny-$s")
    fi
  done
  composite $f-heldout --split unseen --config $f.yaml --seed 1
  "$bin/rgbd-train-detector" --out $f.json --split-config $f.yaml --real-templates $f-fit-11 --real-calib "${calib[@]}" \
    --real-frame-weight 3 $cfg "$@" > $f.log 2>&1
  "$bin/rgbd-train-detector" --evaluate $f.json $cfg $f-heldout/* > $f.eval 2>&1
  grep '^| all' $f.eval | sed "s/^/fold $k /"
  for s in $heldout_seeds; do
    [[ $s == 1 ]] && continue
    composite $f-heldout-$s --split unseen --config $f.yaml --seed $s
    "$bin/rgbd-train-detector" --evaluate $f.json $cfg $f-heldout-$s/* > $f-s$s.eval 2>&1
  done
done
# The sequence rows: not the header, the rule or "all" (a name may hold "all": milk_cartoon_all_...).
rows='$2 !~ /^ (all|sequence) $/ && $2 !~ /---/ && NF > 5'
cat "$out"/fold?.eval | awk -F'|' "$rows"' { l += $3; f += $3 * $4; b += $5; fp += $5 * $6 }
  END { printf "pooled: found %.3f of %d frames with a backpack, %.3f false positives per frame without (%d)\n", f / l, l, fp / b, b }'
if [[ $heldout_seeds != 1 ]]; then
  evals=("$out"/fold?.eval)
  for s in $heldout_seeds; do [[ $s == 1 ]] || evals+=("$out"/fold?-s$s.eval); done
  cat "${evals[@]}" | awk -F'|' -v seeds="$heldout_seeds" "$rows"' { l += $3; f += $3 * $4 }
    END { printf "pooled over held-out seeds %s: found %.3f of %d frames with a backpack\n", seeds, f / l, l }'
fi
