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
# Selection rule, per stage: the highest success rate (the paper's measure: a trial fails when the robot falls or
# its legs collide); among the points within 0.2 points of it, the fewest trials with a leg collision (then the
# higher success rate, then the earlier point). A first rule (success only under a cap of 0.5 % collision trials) chose collision.r 0.12 at
# 86.4 % success against 89.4 % and was dropped: most collision trials fall anyway, their collision within 40 ms of
# the fall (docs/results/push-tuning/README.md). Reported results use other seeds: the push sweep's seeds 1-5 (make sweep) and
# the Fig. 4(b) check on seeds 201-220; neither is ever run here.
# Writes <out>/tune.csv (one row per point), <out>/tune.md and <out>/chosen.txt (the --set list of the winner).
# Resumable: a point whose sweep folder is complete is not run again. About 2-3 min per point on 2 cores.
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 <pat-sim> <config> <out folder>" >&2
  exit 2
fi
sim=$1
config=$2
out=$3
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

echo "stage,point,settings,trials,success_pct,collision_pct,crossing_trials,success_among_crossing_pct" > "$out/tune.csv"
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
    echo "$number,$name,\"${sets[*]}\",$trials,$success,$collisions,$crossing,$among" >> "$out/tune.csv"
    printf 'stage %s  %-70s success %6.2f %%  collisions %5.2f %%  crossing %4d (%5.1f %% recovered)\n' \
      "$number" "${sets[*]:-(config)}" "$success" "$collisions" "$crossing" "$among"
    points+=("$success $collisions")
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
  read -ra chosen <<< "${point_sets[chosen_index]}"
  best=("${chosen[@]}")
  echo "stage $number chose: ${best[*]:-(config values)}"
}

# The replanning threshold's grid starts at 1.5 times the largest deviation from the plan's pendulum that stepping in
# place shows on training seeds (0.046 m/s, seeds 101-103, 30 s: pat-sim step --steps, column dev), so that an
# undisturbed swing is never planned twice.
stage 1 "tvr.replan_velocity_error=0.07" "tvr.replan_velocity_error=0.08" "tvr.replan_velocity_error=0.10" \
        "tvr.replan_velocity_error=0.12" "tvr.replan_velocity_error=0.16"
stage 2 "collision.kd=30" "collision.kd=60" "collision.kd=120"
stage 3 "collision.r=0.08;collision.mu=0.05" "collision.r=0.12;collision.mu=0.05" "collision.r=0.08;collision.mu=0.2" \
        "collision.r=0.12;collision.mu=0.2"
printf '%s\n' "${best[@]}" > "$out/chosen.txt"
{
  echo "# Push-recovery tuning (training seeds 101-102)"
  echo
  echo "Configuration: \`$config\`; grid: \`${grid[*]}\`. Selection, one stage at a time: the highest success rate;"
  echo "within 0.2 points of it, the fewest trials with a leg collision."
  echo
  echo "| stage | settings | trials | success | collisions | crossing trials | recovered among crossing |"
  echo "|---|---|---|---|---|---|---|"
  awk -F, 'NR > 1 { gsub(/"/, "", $3); printf "| %s | %s | %s | %s %% | %s %% | %s | %s %% |\n", $1, $3, $4, $5, $6, $7, $8 }' \
    "$out/tune.csv"
  echo
  echo "Chosen: \`${best[*]}\`"
} > "$out/tune.md"
echo "chosen: ${best[*]} (written to $out/chosen.txt, table in $out/tune.md)"
