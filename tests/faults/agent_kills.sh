#!/bin/bash
# Fault 3: SIGKILL of a random agent process every few seconds during a
# build, over loopback. Six agents of one robot each; after each kill, once
# the coordinator has declared the robot lost, the agent is started again,
# with the same robot id after odd kills and a new one after even kills, and
# its robot joins mid-build from the reservoir. (A restarted agent may get its
# assignment before the world state; faults.late_world forces that case.)
#
#   agent_kills.sh TERMES CHECKER LINK DATA_DIR PROFILES_DIR RESULTS_DIR DOMAIN
termes=$1 checker=$2 linker=$3 data=$4 profiles=$5 results=$6 domain=$7
name=agent_kills
. "$(dirname "$0")/lib.sh"
fault_init
kills=${TERMES_FAULT_KILLS:-3} every=4
record injects "SIGKILL of a random one of 6 agent processes every $every s ($kills kills), each started again once the old robot is declared lost: with the same robot id after odd kills, a new id after even kills"
record holds "every kill detected; work reassigned; the restarted robot joins; build completes; target reached; nothing applied twice; no rejection"

input=$data/taj_mahal.txt
common=(--domain "$domain" --profile loopback --partition "faults-$$" --max-seconds 85)
begin=$(now_ms)
start world - world "$input" --state "$dir/world.json" "${common[@]}"
world_pid=$last_pid
declare -A agent id
next_id=6
for k in 0 1 2 3 4 5; do
  start "agent$k" - agent --id $k --time-scale 0.002 "${common[@]}"
  agent[$k]=$last_pid id[$k]=$k
done
start coordinator - coordinator "$input" "${common[@]}"
coordinator_pid=$last_pid
wait_tick 20 30 || die "the build did not start"
detect=() reassign=() rejoin=()
for ((i = 1; i <= kills; ++i)); do
  sleep $every
  kill -0 "$coordinator_pid" 2> /dev/null || die "the build ended before kill $i; make it longer"
  k=$((RANDOM % 6)) r=${id[$k]}
  lines=$(grep -c 'resumed at tick' "$dir/coordinator.err")
  losses=$(grep -c "robot $r lost" "$dir/coordinator.err")
  drops=$(grep -cE "robot $r (vanished|removed|was never)" "$dir/world.err")
  kill -KILL "${agent[$k]}"
  killed=$(now_ms)
  echo "agent_kills: kill $i: agent $k (robot $r) at world tick $(world_tick)"
  wait_more "$dir/coordinator.err" "robot $r lost" "$losses" 10 || die "robot $r was not declared lost"
  lost=$(grep "robot $r lost" "$dir/coordinator.err" | tail -1 | cut -d' ' -f1)
  detect+=("$(secs "$killed" "$lost")")
  # Reassigned: the coordinator resumes with the robots left.
  end=$(($(now_ms) + 10000))
  while [ "$(grep -c 'resumed at tick' "$dir/coordinator.err")" -le "$lines" ]; do
    [ "$(now_ms)" -lt $end ] || die "no resumption after the loss of robot $r"
    sleep 0.05
  done
  resumed=$(grep 'resumed at tick' "$dir/coordinator.err" | tail -1 | cut -d' ' -f1)
  reassign+=("$(secs "$killed" "$resumed")")
  wait_more "$dir/world.err" "robot $r (vanished|removed|was never)" "$drops" 10 ||
    die "the world never dropped robot $r"
  # The agent comes back, as the same robot or a replacement joining mid-build.
  if ((i % 2 == 0)); then r=$next_id id[$k]=$next_id next_id=$((next_id + 1)); fi
  joins=$(grep -c "robot $r joins at tick" "$dir/coordinator.err")
  restarted=$(now_ms)
  mv "$dir/agent$k.err" "$dir/agent$k.killed$i.err"
  start "agent$k" - agent --id $r --time-scale 0.002 "${common[@]}"
  agent[$k]=$last_pid
  end=$(($(now_ms) + 10000))
  while [ "$(grep -c "robot $r joins at tick" "$dir/coordinator.err")" -le "$joins" ]; do
    [ "$(now_ms)" -lt $end ] || break
    sleep 0.05
  done
  joined=$(grep "robot $r joins at tick" "$dir/coordinator.err" | tail -1 | cut -d' ' -f1)
  [ -n "$joined" ] && [ "$joined" -ge "$restarted" ] && rejoin+=("$(secs "$restarted" "$joined")")
done
wait "$coordinator_pid"
status=$?
end=$(now_ms)
cat "$dir/coordinator.out"
[ $status -eq 0 ] || die "the coordinator exited $status"
[ "$(value_of "$dir/coordinator.out" robots_lost)" = $kills ] ||
  die "robots_lost is $(value_of "$dir/coordinator.out" robots_lost), not $kills"
[ ${#rejoin[@]} -ge 1 ] || die "no restarted robot rejoined the build"
max() { printf '%s\n' "$@" | sort -g | tail -1; }
record kills "$kills"
record kill_every_s "$every"
record detect_s "$(IFS=,; echo "${detect[*]}")"
record reassign_s "$(IFS=,; echo "${reassign[*]}")"
record rejoin_s "$(IFS=,; echo "${rejoin[*]}")"
record wall_seconds "$(secs "$begin" "$end")"
record resent_assignments "$(value_of "$dir/coordinator.out" resent_assignments)"
for k in ticks operations robots_lost reassignments resumptions; do
  record "$k" "$(value_of "$dir/coordinator.out" $k)"
done
check_world "$input"
finish passed "$kills kills: detected in at most $(max "${detect[@]}") s, work reassigned in at most $(max "${reassign[@]}") s, ${#rejoin[@]} restarted robots joined (at most $(max "${rejoin[@]}") s); built in $(secs "$begin" "$end") s"
echo "agent_kills: passed"
