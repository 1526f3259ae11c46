#!/usr/bin/env bash
# The push-recovery controller's tuning as an experiment: a coordinate-wise grid search on TRAINING seeds only.
#
#   scripts/tune-push-recovery.sh <pat-sim> <config> <out folder>
#
# Every grid point is one `pat-sim sweep` of the proposed strategy (extended region + collision RMPs) over the
# training set: forces 20-100 N (20 N apart) x 25 directions x T1-T4 x seeds 101-102 (1,000 trials), with the
# point's values given by --set. The stages search one group of parameters each, starting from the best point of
# the stage before (the config's values first):
#   1. tvr.replan_velocity_error (disturbance replanning threshold)
#   2. collision.kd (the collision RMP's damping)
#   3. collision.r and collision.mu (its range and priority)
#   4. tvr.crossing_clearance (the keep-out's fore-aft margin around the stance foot for a crossed footstep)
#   5. tvr.max_outward (how far outward a foot may land)
#   6. tvr.max_position_error (the saturation of TVR's pull toward the reference position)
# [first stage] starts at a later stage from the config's values (which hold the earlier stages' winners once
# they are chosen): `... <out> 4` runs stages 4 to 6.
# Selection rule, per stage: the highest success rate (the paper's measure: a trial fails when the robot falls or
# its legs collide); among the points within 0.2 points of it, the fewest trials with a leg collision (then the
# higher success rate, then the earlier point). A first rule (success only under a cap of 0.5 % collision trials) chose collision.r 0.12 at
# 86.4 % success against 89.4 % and was dropped: most collision trials fall anyway, their collision within 40 ms of
# the fall (docs/results/push-tuning/README.md; a later check of every collision trial of the 10,000-trial run found most
# first touch during the crossing swing, before the fall: scripts/collision-onset.sh). Reported results use other seeds: the push sweep's seeds 1-5 (make sweep) and
# the Fig. 4(b) check on seeds 201-220; neither is ever run here.
# Writes <out>/tune.csv (one row per point), <out>/tune.md and <out>/chosen.txt (the --set list of the winner).
# Resumable: a point whose sweep folder is complete is not run again. About 2-3 min per point on 2 cores.
set -euo pipefail
if [ $# -lt 3 ] || [ $# -gt 4 ]; then
  echo "usage: $0 <pat-sim> <config> <out folder> [first stage 1-6]" >&2
  exit 2
fi
sim=$1
config=$2
out=$3
first_stage=${4:-1}
case $first_stage in 1|2|3|4|5|6) ;; *) echo "$0: first stage must be 1-6, not '$first_stage'" >&2; exit 2 ;; esac
[ -x "$sim" ] || { echo "$0: $sim is not an executable" >&2; exit 2; }
[ -f "$config" ] || { echo "$0: no configuration file $config" >&2; exit 2; }
mkdir -p "$out"
grid=(--forces 20:100:20 --directions 0:345.6:14.4 --instants T1,T2,T3,T4 --strategies proposed --seeds 2
      --first-seed 101)

# Runs one point (its --set arguments) and prints "success% collisions% crossing success_among_crossing% trials".
run_point() {
  local name=$1
  shift
  local folder="$out/points/$name"
  mkdir -p "$out/points"
  if [ ! -f "$folder/sweep.csv" ]; then
    "$sim" sweep --config "$config" "${grid[@]}" "$@" --out "$folder" > "$folder.log" 2>&1 ||
      { echo "$0: point $name failed, see $folder.log" >&2; exit 1; }
  fi
  awk -F, 'NR > 1 { n++; s += $7; if ($11 > 0) c++; if ($12 > 0) { x++; xs += $7 } }
           END { printf "%.2f %.2f %d %.1f %d\n", 100 * s / n, 100 * c / n, x, x ? 100 * xs / x : 0, n }' \
      "$folder/sweep.csv"
}

# The paper's Fig. 4(b) case on training seeds 101-120 (T1, toward the stance leg, 40-120 N): the most seeds on
# which it holds at any force (the baseline falls, no-avoidance collides, the proposed strategy crosses cleanly and
# recovers). Stages from 6 on keep only points where it holds on at least 15 of 20, issue 29's criterion: the
# whole grid's success alone chose max_position_error 0.075, which lost the case (docs/results/push-tuning/).
fig4b_gate_from_stage=6
fig4b_case() {
  local folder="$out/points/$1.fig4b"
  shift
  if [ ! -f "$folder/sweep_fig4b.md" ]; then
    "$sim" sweep --config "$config" --forces 40:120:10 --directions 90 --instants T1 \
      --strategies baseline,proposed,no-avoidance --seeds 20 --first-seed 101 "$@" --out "$folder" > "$folder.log" 2>&1 ||
      { echo "$0: Fig. 4(b) check of $folder failed, see $folder.log" >&2; exit 1; }
  fi
  awk -F'|' '$2 ~ /T1/ { split($5, a, " "); if (a[1] + 0 > m) m = a[1] + 0 } END { print m + 0 }' "$folder/sweep_fig4b.md"
}

echo "stage,point,settings,trials,success_pct,collision_pct,crossing_trials,success_among_crossing_pct,fig4b_t1_best_case_of_20" > "$out/tune.csv"
best=()  # the --set arguments of the best point so far
stage() {
  local number=$1
  shift
  local chosen=() points=() point_sets=()
  for point in "$@"; do
    # A point is "key=value[;key=value...]", applied on top of the best point of the earlier stages.
    local sets=("${best[@]}")
    IFS=';' read -ra kv <<< "$point"
    for a in "${kv[@]}"; do
      local key=${a%%=*}
      local kept=()
      for ((i = 0; i < ${#sets[@]}; i += 2)); do
        [ "${sets[i+1]%%=*}" = "$key" ] || kept+=("${sets[i]}" "${sets[i+1]}")
      done
      sets=("${kept[@]}" --set "$a")
    done
    local name
    name=$(printf '%s' "${sets[*]}" | tr ' =;/' '__+-' | sed 's/--set_//g')
    [ -n "$name" ] || name=config
    read -r success collisions crossing among trials < <(run_point "$name" "${sets[@]}")
    local case="" eligible=$success
    if [ "$number" -ge "$fig4b_gate_from_stage" ]; then
      case=$(fig4b_case "$name" "${sets[@]}")
      [ "$case" -ge 15 ] || eligible=-1
    fi
    echo "$number,$name,\"${sets[*]}\",$trials,$success,$collisions,$crossing,$among,$case" >> "$out/tune.csv"
    printf 'stage %s  %-70s success %6.2f %%  collisions %5.2f %%  crossing %4d (%5.1f %% recovered)%s\n' \
      "$number" "${sets[*]:-(config)}" "$success" "$collisions" "$crossing" "$among" "${case:+  Fig. 4(b) case $case of 20}"
    points+=("$eligible $collisions")
    point_sets+=("${sets[*]}")
  done
  # The best success, then within 0.2 points of it the fewest collisions (ties: higher success, then earlier).
  local best_success
  best_success=$(printf '%s\n' "${points[@]}" | awk '{ if (NR == 1 || $1 > b) b = $1 } END { print b }')
  local chosen_index=-1 chosen_collisions="" chosen_success=""
  for i in "${!points[@]}"; do
    read -r s c <<< "${points[i]}"
    if awk -v s="$s" -v b="$best_success" 'BEGIN { exit !(s >= b - 0.2) }'; then
      if [ -z "$chosen_collisions" ] ||
         awk -v c="$c" -v k="$chosen_collisions" -v s="$s" -v t="$chosen_success" \
             'BEGIN { exit !(c < k || (c == k && s > t)) }'; then
        chosen_index=$i
        chosen_collisions=$c
        chosen_success=$s
      fi
    fi
  done
  [ "$chosen_index" -ge 0 ] && awk -v b="$best_success" 'BEGIN { exit !(b >= 0) }' ||
    { echo "$0: stage $number: no point passed the Fig. 4(b) check" >&2; exit 1; }
  read -ra chosen <<< "${point_sets[chosen_index]}"
  best=("${chosen[@]}")
  echo "stage $number chose: ${best[*]:-(config values)}"
}

# The replanning threshold's grid starts at 1.5 times the largest deviation from the plan's pendulum that stepping in
# place shows on training seeds (0.046 m/s, seeds 101-103, 30 s: pat-sim step --steps, column dev), so that an
# undisturbed swing is never planned twice.
[ "$first_stage" -gt 1 ] || stage 1 "tvr.replan_velocity_error=0.07" "tvr.replan_velocity_error=0.08" "tvr.replan_velocity_error=0.10" \
        "tvr.replan_velocity_error=0.12" "tvr.replan_velocity_error=0.16"
[ "$first_stage" -gt 2 ] || stage 2 "collision.kd=30" "collision.kd=60" "collision.kd=120"
[ "$first_stage" -gt 3 ] || stage 3 "collision.r=0.08;collision.mu=0.05" "collision.r=0.12;collision.mu=0.05" "collision.r=0.08;collision.mu=0.2" \
        "collision.r=0.12;collision.mu=0.2"
# Most collision trials first touch in the last 35 ms of a crossing swing, the foot coming down beside the stance
# shank (scripts/collision-onset.sh): the keep-out left 5 mm between the legs of a static crossed stance, none for
# a swing foot still in the air or landing short. The margin's grid: the derived 0.06 m, then 1, 2 and 4 cm more.
[ "$first_stage" -gt 4 ] || stage 4 "tvr.crossing_clearance=0.06" "tvr.crossing_clearance=0.07" "tvr.crossing_clearance=0.08" "tvr.crossing_clearance=0.10"
# The crossing steps that collide are mostly the third swing after the push (pat-sim push --steps): the first
# lands 0.39-0.44 m outward with the friction cone saturated (fric 1.00) and the orbital energy about it strongly
# negative, the CoM comes back faster than the next step's pendulum predicts, and the step after that must cross by
# 0.38-0.45 m (clamped to 0.13). At the body height 0.40 m and friction 0.5, a point foot holds the CoM at most about
# 0.20 m to its side. The grid: the configured 0.45 m down to 0.30 m.
[ "$first_stage" -gt 5 ] || stage 5 "tvr.max_outward=0.45" "tvr.max_outward=0.40" "tvr.max_outward=0.35" "tvr.max_outward=0.30"
# The steps table's planner columns (steps.csv: predicted switch state, unclamped footstep) of the same trials: the
# step before the crossing one is planned under the CoM (p - s = 0.002 m), because TVR's pull toward the reference,
# kappa sat(d - s) with the push's 0.25 m displacement saturated at max_position_error 0.25, takes 4 cm off the
# nominal offset and the velocity term (the CoM slower than the nominal orbit) most of the rest: the CoM passes over
# that foot with positive energy and reaches the next switch at 1 m/s, more than any footstep can catch without a
# deep crossing. A smaller saturation makes the robot walk back more slowly. The grid: 0.25 m down to 0.05 m.
stage 6 "tvr.max_position_error=0.25" "tvr.max_position_error=0.15" "tvr.max_position_error=0.10" \
        "tvr.max_position_error=0.075" "tvr.max_position_error=0.05"
printf '%s\n' "${best[@]}" > "$out/chosen.txt"
{
  echo "# Push-recovery tuning (training seeds 101-102)"
  echo
  echo "Configuration: \`$config\`; grid: \`${grid[*]}\`. Selection, one stage at a time: the highest success rate;"
  echo "within 0.2 points of it, the fewest trials with a leg collision; from stage $fig4b_gate_from_stage on, only points whose Fig. 4(b) case"
  echo "(T1, 90 deg, 40-120 N, training seeds 101-120) holds on at least 15 of 20 seeds at some force."
  echo
  echo "| stage | settings | trials | success | collisions | crossing trials | recovered among crossing | Fig. 4(b) case (of 20) |"
  echo "|---|---|---|---|---|---|---|---|"
  awk -F, 'NR > 1 { gsub(/"/, "", $3); printf "| %s | %s | %s | %s %% | %s %% | %s | %s %% | %s |\n", $1, $3, $4, $5, $6, $7, $8, ($9 == "" ? "-" : $9) }' \
    "$out/tune.csv"
  echo
  echo "Chosen: \`${best[*]}\`"
} > "$out/tune.md"
echo "chosen: ${best[*]} (written to $out/chosen.txt, table in $out/tune.md)"
