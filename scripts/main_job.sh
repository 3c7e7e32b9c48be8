#!/usr/bin/env bash
# The main job: builds fuzzy_walker and runs the core's left/straight/right decision demo for every paper user.
set -euo pipefail
source "$(dirname "$0")/common.sh"
"$here/scripts/build.sh" all >/dev/null
for user in 1 2 3 4 5; do
  "$ws/devel/lib/fuzzy_walker/decision_demo" "$user"
  echo
done
