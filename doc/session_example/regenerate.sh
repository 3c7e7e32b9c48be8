#!/usr/bin/env bash
# Writes this folder again: a session of the paper's protocol (one repetition per task) with the simulated
# participant (virtual user 5, sim_participant) and a scripted experimenter who answers the readiness checklist,
# redoes the first trial, records an adverse event mid-trial, rests between the blocks with a Borg rating and
# rates both controllers. Copies the session's report, figures, manifest, profile and walker file here (not its
# bags), and the tool's output as terminal.txt. After a build (./scripts/build.sh); about 5 minutes.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
set +u
source "$repo/scripts/env.sh" > /dev/null
set -u
work="$(mktemp -d)"
export ROS_HOME="$work/ros_home"
participant=""
cleanup() {
  # the participant's own process group: it stops the graph it started
  if [ -n "$participant" ] && kill -0 "$participant" 2>/dev/null; then
    kill -INT -- "-$participant" 2>/dev/null || true
    for _ in $(seq 1 60); do kill -0 "$participant" 2>/dev/null || break; sleep 1; done
    kill -KILL -- "-$participant" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT
setsid rosrun fuzzy_walker sim_participant --user 5 --speed 2.0 --out "$work" > "$work/participant.log" 2>&1 &
participant=$!
for _ in $(seq 1 180); do [ -f "$work/master_uri" ] && break; sleep 1; done
[ -f "$work/master_uri" ] || { tail -30 "$work/participant.log"; echo "regenerate: no simulated participant"; exit 1; }
export ROS_MASTER_URI="$(cat "$work/master_uri")"
trial="s wait_idle e walked_steadily k"
{
  printf '%s\n' y y y y                                               # the readiness checklist
  printf '%s\n' s wait_idle e "stumbled at the start" r "the participant stumbled"   # redone
  printf '%s\n' s wait_moving v 3 1 wait_idle e "paused, then carried on" "walked steadily" k  # an adverse event
  for _ in 1 2; do printf '%s\n' $trial; done
  printf '%s\n' 4 r c 3 y                                             # CC's rating, a rest, Borg 3, the profile
  for _ in 1 2 3; do printf '%s\n' $trial; done
  printf '%s\n' 5                                                     # PC's rating
} | sed 's/walked_steadily/walked steadily/' > "$work/keys.txt"
rosrun fuzzy_walker session --participant P07 --side right --tasks S,SL,SR --reps 1 --out-root "$work/sessions" \
  --preflight "--ft-rate 100 --duration 1 --camera external" --script "$work/keys.txt" | tee "$work/terminal.txt"
session="$(ls -d "$work"/sessions/*/)"
rm -f "$here"/*.png "$here"/report.md "$here"/manifest.json "$here"/profile.yaml "$here"/walker.yaml \
  "$here"/summary.json "$here"/terminal.txt
cp "$session"/report.md "$session"/manifest.json "$session"/profile.yaml "$session"/walker.yaml \
  "$session"/summary.json "$session"/*.png "$here"/
cp "$work/terminal.txt" "$here/terminal.txt"
echo "regenerate: $here written"
