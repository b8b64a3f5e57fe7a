#!/usr/bin/env bash
# Starts lcm-spy with the project's message types on Debian's OpenJDK 17.
# (The packaged lcm-spy wrapper passes -Xincgc, which Java 17 refuses, and
# misses jchart2d; see FACTS.md.) Extra arguments go to lcm-spy, e.g.
#   scripts/lcm-spy.sh --lcm-url 'udpm://239.255.76.67:7667?ttl=0'
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jar=${RGBD_LCMTYPES_JAR:-$here/build/share/java/rgbd-lcmtypes.jar}
if [[ ! -f $jar ]]; then
  echo "lcm-spy.sh: $jar not found: build the project first (scripts/build.sh)" >&2
  exit 1
fi
for dep in /usr/share/java/lcm.jar /usr/share/java/jchart2d.jar; do
  [[ -f $dep ]] || { echo "lcm-spy.sh: $dep missing: run scripts/install-deps.sh" >&2; exit 1; }
done
exec java -Djava.net.preferIPv4Stack=true \
  -cp "/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$jar" lcm.spy.Spy "$@"
