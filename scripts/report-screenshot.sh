#!/usr/bin/env bash
# Screenshot of an HTML page (e.g. rgbd-eval's report.html) with headless Chromium, to look at
# what a person sees. Chromium is not a project dependency: install it by hand for this check
# (apt-get install -y chromium).
#   bash scripts/report-screenshot.sh OUT/report.html [PNG (default /tmp/report.png)] [WIDTH,HEIGHT (default 1200,2000)]
set -euo pipefail
if [[ $# -lt 1 || $1 == -h || $1 == --help ]]; then
  echo "usage: $0 PAGE.html [OUT.png] [WIDTH,HEIGHT]"
  exit $([[ $# -lt 1 ]] && echo 2 || echo 0)
fi
page=$(realpath "$1")
png=${2:-/tmp/report.png}
size=${3:-1200,2000}
[[ -f $page ]] || { echo "$0: $1 is not a file" >&2; exit 1; }
browser=$(command -v chromium || command -v chromium-browser || true)
[[ -n $browser ]] || { echo "$0: chromium is not installed (apt-get install -y chromium)" >&2; exit 1; }
# --no-sandbox: we run as root in a container; a private profile keeps no state behind.
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$profile" \
  --screenshot="$png" --window-size="$size" "file://$page" 2>/dev/null
[[ -s $png ]] || { echo "$0: no screenshot written to $png" >&2; exit 1; }
echo "$png"
