#!/usr/bin/env bash
# The main job: the paper's two experiments on a simulated walker through the real stack (scripts/trial):
# five virtual one-handed users, the three courses, Experiment 1 (conventional controller, rosbags), the
# analysis and thresholds, Experiment 2 (the fuzzy controllers), and the report with Tables I-III.
# Three seeds by default (one run each, then seeds.md with mean +- sd over them, about 35 minutes on two busy cores, with the repeatability check);
# --seed N runs one seed. Extra arguments go to the trial runner, e.g. --full (five repetitions per task),
# --variants ablation or --rviz.
# Then its repeatability check: one trial set (user 5, the three tasks, CC and PC-improved, seed 1) run twice
# and compared (fuzzy_walker.repeat: every reduction within +-3 points, every path error within +-0.02 m);
# FW_REPEAT_CHECK=0 leaves it out.
# Output: a new timestamped folder under ${FW_TRIALS_DIR:-<workspace>/trials}, and its tables and the check as
# a dated results file, with the commit and the host's steal time over the run, in results/simulation/
# (FW_RESULTS_DIR). Exit status: the trial runner's (non-zero when a trial did not run), else 0; the targets'
# verdicts, the repeatability check's among them, are in the tables and the results file, met or not.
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
run_folder() { sed -n 's/^trial: seeds .* in \(.*\)$/\1/p; s/^trial: output in \(.*\)$/\1/p' "$1" | head -n 1; }
folder="$(run_folder "$log")"
check=""; check_rc=0
if [ "${FW_REPEAT_CHECK:-1}" != 0 ]; then
  summaries=()
  for k in 1 2; do
    rosrun fuzzy_walker trial --out-root "${FW_TRIALS_DIR:-$state/trials}" --users 5 --seed 1 \
      --variants PC-improved > "$state/main_job_repeat_$k.log" 2>&1 || { echo "main_job: the repeat run $k failed" \
      "(see $state/main_job_repeat_$k.log)" >&2; exit 1; }
    summaries+=("$(run_folder "$state/main_job_repeat_$k.log")/summary.json")
  done
  set +e
  check="$(/usr/bin/env PATH="/usr/bin:$PATH" python3 -m fuzzy_walker.repeat "${summaries[@]}")"
  check_rc=$?
  set -e
  echo "$check"
fi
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
    if [ -n "$check" ]; then
      echo
      echo "## Repeatability"
      echo
      echo "User 5, tasks S, SL, SR, CC and PC-improved, seed 1, run twice after the main run on the same host" \
           "(\`python3 -m fuzzy_walker.repeat\` on the two summary.json):"
      echo
      echo '```'
      echo "$check"
      echo '```'
    fi
  } > "$out"
  echo "main_job: tables written to $out"
fi
[ "$check_rc" -eq 0 ] || echo "main_job: the repeatability check was NOT MET (see the results file)" >&2
