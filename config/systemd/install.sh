#!/usr/bin/env bash
# Installs the pipeline as systemd services on a robot's computer: a thin wrapper over
# the package. It builds the .deb in the build folder (cpack) and installs it with apt,
# which creates the `rgbd` user, keeps edited /etc/rgbd files on upgrade and removes
# everything again with `apt remove rgbd-detect`.
#
#   sudo config/systemd/install.sh [--build DIR]           # cpack + apt install ./rgbd-detect_*.deb
#   config/systemd/install.sh [--build DIR] --destdir DIR   # stage the files only (cmake --install)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$here/build destdir=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --destdir) destdir=$2; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -f $build/CPackConfig.cmake ]] || { echo "install: $build is not a configured build: build first (scripts/build.sh) or pass --build" >&2; exit 1; }
if [[ -n $destdir ]]; then
  DESTDIR=$destdir cmake --install "$build" --prefix /usr
  echo "install: staged under $destdir"
  exit 0
fi
[[ $(id -u) -eq 0 ]] || { echo "install: run as root (or stage with --destdir DIR)" >&2; exit 1; }
(cd "$build" && cpack -G DEB --config CPackConfig.cmake >/dev/null)
deb=$(ls "$build"/packaging/rgbd-detect_*_amd64.deb | head -1)
apt-get install -y "$deb"
echo "install: $(basename "$deb") installed. Start: systemctl enable --now rgbd-pipeline.target   Status: systemctl status 'rgbd-*'"
