#!/usr/bin/env bash
# packaging_check.sh deb|programs|example|lintian|systemd  (run by ctest: test/packaging)
#   deb:      cpack in the build tree, then dpkg-deb -x into $RGBD_BUILD/packaging/root
#   programs: every program of the build is in the package, and its --help runs from there
#   example:  examples/detections_consumer built against the unpacked package alone, and
#             run on a log of rgbd-test-publisher's detections
#   lintian:  lintian on the .deb (errors fail, warnings are printed)
#   systemd:  systemd-analyze verify on the packaged units
# Exit 77 = skipped (ctest SKIP_RETURN_CODE), with the reason on stdout.
set -euo pipefail
build=${RGBD_BUILD:?} source=${RGBD_SOURCE:?} bin=${RGBD_BIN:-$RGBD_BUILD/bin}
out=$build/packaging root=$build/packaging/root
skip() { echo "SKIPPED: $*"; exit 77; }
need() { for t in "$@"; do command -v "$t" >/dev/null || skip "$t is not installed (scripts/install-deps.sh)"; done; }
deb() { ls "$out"/rgbd-detect_*_amd64.deb 2>/dev/null | head -1; }

case ${1:-} in
deb)
  need cpack dpkg-deb dpkg-shlibdeps
  rm -f "$out"/rgbd-detect_*.deb
  (cd "$build" && cpack -G DEB --config CPackConfig.cmake) >"$out/cpack.log" 2>&1 || { cat "$out/cpack.log"; exit 1; }
  pkg=$(deb); [[ -n $pkg ]] || { echo "cpack made no rgbd-detect_*_amd64.deb in $out"; exit 1; }
  rm -rf "$root" && dpkg-deb -x "$pkg" "$root"
  echo "$pkg: $(du -h "$pkg" | cut -f1), $(dpkg-deb -c "$pkg" | wc -l) entries"
  dpkg-deb -f "$pkg" Package Version Architecture Depends
  depends=$(dpkg-deb -f "$pkg" Depends)
  wanted=(liblcm1 adduser)  # and what the pipeline's modules link, when they are in this build
  grep -qx hog-detector "$out/programs.txt" && wanted+=(libopencv-core libopencv-imgproc)
  grep -qx cloud-filter "$out/programs.txt" && wanted+=(libpcl-common libpcl-filters)
  for d in "${wanted[@]}"; do
    [[ $depends == *"$d"* ]] || { echo "Depends lacks $d: $depends"; exit 1; }
  done
  # Every file under /etc is a conffile (kept on upgrade).
  conffiles=$(dpkg-deb -I "$pkg" conffiles)
  while read -r f; do
    grep -qx "${f#.}" <<<"$conffiles" || { echo "not a conffile: ${f#.}"; exit 1; }
  done < <(cd "$root" && find ./etc -type f)
  for s in postinst prerm postrm; do dpkg-deb -I "$pkg" "$s" >/dev/null || { echo "no $s script"; exit 1; }; done
  ;;
programs)
  [[ -d $root ]] || skip "no unpacked package (packaging.deb did not run)"
  n=0
  while read -r p; do
    [[ -z $p ]] && continue
    [[ -x $root/usr/bin/$p ]] || { echo "program $p is not in the package"; exit 1; }
    help=$(env -u LD_LIBRARY_PATH "$root/usr/bin/$p" --help 2>&1) || { echo "$p --help failed: $help"; exit 1; }
    grep -qi "usage\|options" <<<"$help" || { echo "$p --help printed no usage: $help"; exit 1; }
    n=$((n + 1))
  done <"$out/programs.txt"
  echo "$n programs run --help from $root/usr/bin"
  grep -qx hog-detector "$out/programs.txt" || exit 0
  # The installed config names the installed model and prototype, and both are there.
  config=$(RGBD_CONFIG_DIR=$root/etc/rgbd "$root/usr/bin/hog-detector" --print-config)
  for f in /usr/share/rgbd/whitened_hog_model.json /usr/share/rgbd/prototype_backpack.png; do
    grep -q "$f" <<<"$config" || { echo "hog-detector's installed config lacks $f: $config"; exit 1; }
    [[ -s $root$f ]] || { echo "$f is not in the package"; exit 1; }
  done
  ;;
example)
  [[ -d $root ]] || skip "no unpacked package (packaging.deb did not run)"
  need cmake c++
  work=$out/example && rm -rf "$work"
  cmake -S "$source/examples/detections_consumer" -B "$work" -DCMAKE_PREFIX_PATH="$root/usr" \
    -DCMAKE_BUILD_TYPE=Release >"$out/example.log" 2>&1 && cmake --build "$work" >>"$out/example.log" 2>&1 ||
    { cat "$out/example.log"; exit 1; }
  grep -q "$root/usr/share/cmake/rgbd_lcmtypes" "$work/CMakeCache.txt" ||
    { echo "the example did not use the unpacked package"; exit 1; }
  [[ -x $bin/rgbd-test-publisher ]] || skip "built, not run: no $bin/rgbd-test-publisher to make a log"
  log=$work/detections.lcmlog
  "$bin/rgbd-test-publisher" --mode all-types --lcm-url "file://$log?mode=w" >/dev/null
  printed=$("$work/detections_consumer" "file://$log?speed=0")
  echo "$printed"
  # rgbd-test-publisher's detections: 3, the best the third (segment 3, score 0.7 * 0.9, box 20,5 30x40).
  grep -q "frame 1: 3 detections, best: segment 3 score 0.630 box 20,5 30x40" <<<"$printed" ||
    { echo "the consumer did not print the published detections"; exit 1; }
  ;;
lintian)
  need lintian
  pkg=$(deb); [[ -n $pkg ]] || skip "no package (packaging.deb did not run)"
  # Exit status 1 means an error tag (or lintian's own failure); warnings only print.
  lintian --tag-display-limit 0 --fail-on error "$pkg"
  echo "lintian: no errors"
  ;;
systemd)
  need systemd-analyze
  [[ -d $root/lib/systemd/system ]] || skip "no unpacked package (packaging.deb did not run)"
  # The units' programs are the scratch root's: point /usr/bin/<program> there for the
  # check (the other paths, lcm-logger and ip, are the system's).
  work=$out/units && rm -rf "$work" && mkdir -p "$work"
  for p in kinect-capture cloud-filter segmenter hog-detector rgbd-monitor; do
    [[ -x $root/usr/bin/$p ]] || skip "$p is not in this build (RGBD_MODULES), its unit cannot be checked"
  done
  rewrite=()
  for p in "$root"/usr/bin/*; do rewrite+=(-e "s#=/usr/bin/$(basename "$p")( |\$)#=$p\\1#"); done
  for u in "$root"/lib/systemd/system/rgbd-*; do sed -E "${rewrite[@]}" "$u" >"$work/$(basename "$u")"; done
  (cd "$work" && systemd-analyze verify ./rgbd-*) 2>&1 | tee "$out/systemd-verify.log"
  [[ ! -s $out/systemd-verify.log ]] || { echo "systemd-analyze verify printed the above"; exit 1; }
  echo "systemd-analyze verify: $(ls "$work" | wc -l) units, no output"
  ;;
*) echo "usage: packaging_check.sh deb|programs|example|lintian|systemd" >&2; exit 2 ;;
esac
