#!/usr/bin/env bash
# Installs the pipeline as systemd services on a robot's computer: the built
# programs, their config files (/etc/rgbd, existing ones kept), the units
# (/etc/systemd/system), the environment file and the sysctl for LCM's buffer.
#
#   sudo config/systemd/install.sh [--build DIR] [--prefix /usr/local] [--destdir DIR]
#
# --destdir stages everything under DIR instead of / (no user, no daemon-reload),
# e.g. to check the units: systemd-analyze verify --root=DIR DIR/etc/systemd/system/rgbd-*
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$here/build prefix=/usr/local destdir=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --prefix) prefix=$2; shift 2 ;;
    --destdir) destdir=$2; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
programs=(kinect-capture cloud-filter segmenter hog-detector rgbd-monitor rgbd-viewer rgbd-launch)
for p in "${programs[@]}"; do
  [[ -x $build/bin/$p ]] || { echo "install: $build/bin/$p not found: build first (scripts/build.sh) or pass --build" >&2; exit 1; }
done
[[ -z $destdir && $(id -u) -ne 0 ]] && { echo "install: run as root (or stage with --destdir DIR)" >&2; exit 1; }
root=${destdir%/}
install -d "$root$prefix/bin" "$root$prefix/share/rgbd" "$root$prefix/share/doc/rgbd" "$root/etc/rgbd" \
  "$root/etc/systemd/system" "$root/etc/sysctl.d"
for p in "${programs[@]}"; do install -m 755 "$build/bin/$p" "$root$prefix/bin/$p"; done
[[ -d $build/share/rgbd ]] && cp -r "$build/share/rgbd/." "$root$prefix/share/rgbd/"
install -m 644 "$here/config/systemd/README.md" "$root$prefix/share/doc/rgbd/systemd.md"
# Config files: the shipped defaults, never over the robot's own edits.
for f in "$here"/config/*.yaml "$here/config/systemd/rgbd.env"; do
  [[ -e $root/etc/rgbd/$(basename "$f") ]] || install -m 644 "$f" "$root/etc/rgbd/"
done
# The detector's default prototype lives in the build folder; point it at the installed copy.
if [[ ! -e $root/etc/rgbd/hog-detector.env && -e $root$prefix/share/rgbd/prototype_backpack.png ]]; then
  echo "RGBD_ARGS=--prototype $prefix/share/rgbd/prototype_backpack.png" >"$root/etc/rgbd/hog-detector.env"
fi
for u in "$here"/config/systemd/*.service "$here"/config/systemd/*.target; do
  sed "s|/usr/local/|$prefix/|g" "$u" >"$root/etc/systemd/system/$(basename "$u")"
  chmod 644 "$root/etc/systemd/system/$(basename "$u")"
done
install -m 644 "$here/config/systemd/60-rgbd-lcm.conf" "$root/etc/sysctl.d/"
if [[ -z $destdir ]]; then
  if ! id rgbd >/dev/null 2>&1; then
    groups=$(for g in plugdev video; do getent group "$g" >/dev/null && printf '%s,' "$g"; done)
    useradd --system --no-create-home --shell /usr/sbin/nologin ${groups:+--groups "${groups%,}"} rgbd
  fi
  sysctl -q --system >/dev/null || true
  systemctl daemon-reload
  echo "install: done. Start: systemctl enable --now rgbd-pipeline.target   Status: systemctl status 'rgbd-*'"
else
  echo "install: staged under $destdir"
fi
