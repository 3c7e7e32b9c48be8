#!/usr/bin/env bash
# The main job: the paper's two experiments on a simulated walker through the real stack (scripts/trial):
# five virtual one-handed users, the three courses, Experiment 1 (conventional controller, rosbags), the
# analysis and thresholds, Experiment 2 (the fuzzy controllers), and the report with Tables I-III.
# Three seeds by default (one run each, then seeds.md with mean +- sd over them, about 15 minutes here);
# --seed N runs one seed. Extra arguments go to the trial runner, e.g. --full (five repetitions per task),
# --variants ablation or --rviz.
# Output: a new timestamped folder under ${FW_TRIALS_DIR:-<workspace>/trials}, and its tables as a dated results
# file, with the commit and the host's steal time over the run, in results/simulation/ (FW_RESULTS_DIR).
set -euo pipefail
source "$(dirname "$0")/common.sh"
use_built_workspace
seeds=(--seeds 1,2,3)
for a in "$@"; do
  case "$a" in --seed|--seed=*|--seeds|--seeds=*) seeds=() ;; esac
done
steal() { awk '/^cpu /{print $9}' /proc/stat; }  # jiffies the hypervisor took from this guest
steal0="$(steal)"; t0="$(date +%s)"
log="$state/main_job.log"
set +e
rosrun fuzzy_walker trial --out-root "${FW_TRIALS_DIR:-$state/trials}" "${seeds[@]}" "$@" 2>&1 | tee "$log"
rc="${PIPESTATUS[0]}"
set -e
[ "$rc" -eq 0 ] || exit "$rc"
# the run's folder and its tables: seeds.md over several seeds, report.md for one
folder="$(sed -n 's/^trial: seeds .* in \(.*\)$/\1/p; s/^trial: output in \(.*\)$/\1/p' "$log" | head -n 1)"
tables="$folder/seeds.md"
[ -f "$tables" ] || tables="$folder/report.md"
if [ -f "$tables" ]; then
  results="${FW_RESULTS_DIR:-$here/results/simulation}"
  mkdir -p "$results"
  describe="$(git -C "$here" describe --always --dirty 2>/dev/null || echo unknown)"
  hz="$(getconf CLK_TCK)"
  out="$results/$(date +%Y-%m-%d)-$describe.md"
  {
    echo "# Simulated walker trials, $(date '+%Y-%m-%d %H:%M')"
    echo
    echo "Commit \`$describe\`; \`scripts/main_job.sh $*\`; $(( $(date +%s) - t0 )) s on $(nproc) cores, of which" \
         "$(( ($(steal) - steal0) / hz )) s of steal time (CPU the hypervisor gave to others). The run's folder:" \
         "\`$folder\` (bags, figures, per-seed reports)."
    echo
    cat "$tables"
  } > "$out"
  echo "main_job: tables written to $out"
fi
