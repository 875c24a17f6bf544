#!/bin/bash
# Fault 5: SIGKILL of the world at a random tick, twice, each time restarted
# a second later from its durable state (--state, written to a temporary
# file, fsync'd and renamed, with its journal of applied actions cut back to
# what that state includes); over loopback, 2 agents of 3 robots. Robots
# answer again a world that has forgotten their results, so the build goes
# on: no block lost or doubled, so the world applies exactly the plan's
# operations.
#
#   world_restart.sh TERMES CHECKER LINK DATA_DIR PROFILES_DIR RESULTS_DIR DOMAIN
termes=$1 checker=$2 linker=$3 data=$4 profiles=$5 results=$6 domain=$7
name=world_restart
. "$(dirname "$0")/lib.sh"
fault_init
record injects "SIGKILL of the world at a random tick, twice, restarted after 1 s from its state file"
record holds "world resumes from disk; blocks applied = plan operations (none lost or doubled); journal replays to the saved heights; target reached; no rejection"

restart_fleet coordinator
resume=() at=()
for i in 1 2; do
  t=$((i * 80 + RANDOM % 60))
  wait_tick $t 40 || die "the build did not reach tick $t"
  kill -KILL "$world_pid"
  wait "$world_pid" 2> /dev/null
  at+=("$(world_tick)")
  echo "world_restart: killed world $i at saved tick $(world_tick)"
  sleep 1
  restarted=$(now_ms)
  mv "$dir/world.err" "$dir/world.killed$i.err"
  start world - world "$input" --state "$dir/world.json" "${common[@]}"
  world_pid=$last_pid
  wait_log "$dir/world.err" "resumed from" 10 || die "world $((i + 1)) did not resume from its state"
  first_action_after "$restarted" "restart $i"
  resume+=("$resumed_s")
done
wait "$coordinator_pid"
status=$?
end=$(now_ms)
cat "$dir/coordinator.out"
[ $status -eq 0 ] || die "the coordinator exited $status"
record killed_at_ticks "$(IFS=,; echo "${at[*]}")"
record resume_s "$(IFS=,; echo "${resume[*]}")"
record plan_operations "$want"
record robots_lost "$(value_of "$dir/coordinator.out" robots_lost)"
record wall_seconds "$(secs "$begin" "$end")"
record journal_bytes_cut "$(cat "$dir"/world*.err | grep -o 'cut [0-9]* uncommitted' | awk '{ s += $2 } END { print s + 0 }')"
check_world "$input"
blocks=$(value_of "$dir/check.out" journal_blocks)
[ "$blocks" = "$want" ] || die "the world applied $blocks block actions; the plan has $want: a block lost or doubled"
finish passed "killed at ticks $(IFS=,; echo "${at[*]}"); building again $(IFS=,; echo "${resume[*]}") s after each restart; $blocks block actions = the plan's $want; $(grep -m1 "^journal_bytes_cut=" "$result_file.tmp" | cut -d= -f2) journal bytes of a half-saved tick cut off; built in $(secs "$begin" "$end") s"
echo "world_restart: passed"
