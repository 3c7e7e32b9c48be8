#!/usr/bin/env bash
# The main job: the paper's two experiments on a simulated walker through the real stack (scripts/trial):
# five virtual one-handed users, the three courses, Experiment 1 (conventional controller, rosbags), the
# analysis and thresholds, Experiment 2 (fuzzy controller), and the report with Tables I-III.
# Three seeds by default (one run each, then seeds.md with mean +- sd over them, about 15 minutes here);
# --seed N runs one seed. Extra arguments go to the trial runner, e.g. --full (five repetitions per task),
# --variants ablation or --rviz.
# Output: a new timestamped folder under ${FW_TRIALS_DIR:-<workspace>/trials}.
set -euo pipefail
source "$(dirname "$0")/common.sh"
use_built_workspace
seeds=(--seeds 1,2,3)
for a in "$@"; do
  case "$a" in --seed|--seed=*|--seeds|--seeds=*) seeds=() ;; esac
done
exec rosrun fuzzy_walker trial --out-root "${FW_TRIALS_DIR:-$state/trials}" "${seeds[@]}" "$@"
