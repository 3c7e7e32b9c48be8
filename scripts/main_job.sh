#!/usr/bin/env bash
# The main job: builds fuzzy_walker and runs the core's left/straight/right decision demo for every paper user.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/build.sh" all >/dev/null
for user in 1 2 3 4 5; do
  "$here/build/ws/devel/lib/fuzzy_walker/decision_demo" "$user"
  echo
done
