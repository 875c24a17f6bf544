#!/bin/bash
# Fault 6: the world state reaches the agents after their first
# assignments, as it can for an agent (re)started on a busy machine: the
# world is paused (SIGSTOP, shorter than the 1 s discovery lease) while the
# agents start and the coordinator publishes tick 0 to them. Robot 1 (one
# agent) is the first of the tick's six assignments, robots 2..6 (another
# agent) come after it. Each robot must act on its assignment when the
# world state comes, without waiting for the coordinator to publish it
# again (which it did only after max(1 s, 2x the action's unscaled time),
# and now does after 1 s if the robot has not acknowledged it: not needed
# here, so the test still wants no re-send).
#
#   late_world.sh TERMES CHECKER LINK DATA_DIR PROFILES_DIR RESULTS_DIR DOMAIN
termes=$1 checker=$2 linker=$3 data=$4 profiles=$5 results=$6 domain=$7
name=late_world
. "$(dirname "$0")/lib.sh"
fault_init
record injects "the world paused (SIGSTOP) for 0.8 s while 2 agents (robots 1 and 2..6) start, so tick 0's assignments reach them before any world state"
record holds "every robot acts on its first assignment once the world state comes, none is published twice; build completes; target reached; no rejection"

input=$data/taj_mahal.txt
common=(--domain "$domain" --profile loopback --partition "faults-$$" --max-seconds 40)
begin=$(now_ms)
start world - world "$input" --state "$dir/world.json" "${common[@]}"
world_pid=$last_pid
wait_log "$dir/world.err" "world up on domain" 10 || die "the world did not start"
start coordinator - coordinator "$input" "${common[@]}"
coordinator_pid=$last_pid
wait_log "$dir/coordinator.err" "operations on a" 10 || die "the coordinator did not start"
sleep 0.7  # it has read the world state and waits for robots
kill -STOP "$world_pid"
start agent1 - agent --id 1 --time-scale 0 "${common[@]}"
start agent2 - agent --id 2 --count 5 --time-scale 0 "${common[@]}"
sleep 0.8  # the coordinator gathers robots for 0.5 s, then publishes tick 0
kill -CONT "$world_pid"
wait "$coordinator_pid"
status=$?
end=$(now_ms)
cat "$dir/coordinator.out"
[ $status -eq 0 ] || die "the coordinator exited $status"
resent=$(value_of "$dir/coordinator.out" resent_assignments)
[ "$resent" = 0 ] || die "$resent assignments were published again: a robot sat on one it had taken"
[ "$(value_of "$dir/coordinator.out" robots_used)" = 6 ] || die "not all 6 robots took part"
record wall_seconds "$(secs "$begin" "$end")"
for k in ticks operations resent_assignments robots_used; do
  record "$k" "$(value_of "$dir/coordinator.out" $k)"
done
check_world "$input"
finish passed "6 robots got tick 0 before the world state; all acted without a re-send; built in $(secs "$begin" "$end") s"
echo "late_world: passed"
