#!/bin/bash
# Fault 4: SIGKILL of the coordinator at a random tick, twice, each time
# restarted a second later; over loopback, 2 agents of 3 robots. The
# restarted coordinator must read where the build stands from the world and
# go on with the plan's remaining actions: nothing redone, so the world
# applies exactly the plan's operations.
#
#   coordinator_restart.sh TERMES CHECKER LINK DATA_DIR PROFILES_DIR RESULTS_DIR DOMAIN
termes=$1 checker=$2 linker=$3 data=$4 profiles=$5 results=$6 domain=$7
name=coordinator_restart
. "$(dirname "$0")/lib.sh"
fault_init
record injects "SIGKILL of the coordinator at a random tick, twice, restarted after 1 s"
record holds "restart resumes the plan's remaining actions; blocks applied = plan operations (nothing redone); target reached; nothing applied twice; no rejection"

restart_fleet coordinator1
resume=() at=()
for i in 1 2; do
  t=$((i * 80 + RANDOM % 60))
  wait_tick $t 40 || die "the build did not reach tick $t"
  kill -KILL "$coordinator_pid"
  wait "$coordinator_pid" 2> /dev/null
  at+=("$(world_tick)")
  echo "coordinator_restart: killed coordinator $i at world tick $(world_tick)"
  sleep 1
  restarted=$(now_ms)
  start "coordinator$((i + 1))" - coordinator "$input" "${common[@]}"
  coordinator_pid=$last_pid
  log=$dir/coordinator$((i + 1)).err
  wait_log "$log" "resuming at world tick" 20 || die "coordinator $((i + 1)) did not resume"
  grep -q "actions are done" "$log" || die "coordinator $((i + 1)) did not go on with the plan's own remaining actions"
  # Resumed: the first action the world applies after the restart.
  first_action_after "$restarted" "restart $i"
  resume+=("$resumed_s")
done
wait "$coordinator_pid"
status=$?
end=$(now_ms)
cat "$dir/coordinator3.out"
[ $status -eq 0 ] || die "the last coordinator exited $status"
record killed_at_ticks "$(IFS=,; echo "${at[*]}")"
record resume_s "$(IFS=,; echo "${resume[*]}")"
record plan_operations "$want"
record wall_seconds "$(secs "$begin" "$end")"
check_world "$input"
blocks=$(value_of "$dir/check.out" journal_blocks)
[ "$blocks" = "$want" ] || die "the world applied $blocks block actions; the plan has $want: work redone or lost"
finish passed "killed at ticks $(IFS=,; echo "${at[*]}"); building again $(IFS=,; echo "${resume[*]}") s after each restart; $blocks block actions = the plan's $want; built in $(secs "$begin" "$end") s"
echo "coordinator_restart: passed"
