#!/usr/bin/env bash
# The main job (until the simulated trials land): the core's decision demo, then the whole nodelet graph on the
# bundled synthetic inputs for left / straight / right intent under the fuzzy and the admittance law.
set -euo pipefail
source "$(dirname "$0")/common.sh"
"$here/scripts/build.sh" all >/dev/null
"$ws/devel/lib/fuzzy_walker/decision_demo" "${FW_USER:-5}"
echo
echo "nodelet graph (walker.launch, synthetic inputs, user ${FW_USER:-5}, 16 N push):"
"$here/scripts/graph_demo.sh"
