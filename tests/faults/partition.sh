#!/bin/bash
# Fault 2: a network partition. Robots 0-1 (one agent) share namespace A
# with the world, the coordinator and the discovery server; robots 2-3 (the
# other agent) are in namespace B. Mid-build the link drops every packet
# both ways for 5 s, then heals. The partitioned robots
# must be declared lost and their work go to robots 0-1, must not act
# meanwhile, must not act on the stale assignments they find when the link
# comes back, and must rejoin the build; the build completes.
#
#   partition.sh TERMES CHECKER LINK DATA_DIR PROFILES_DIR RESULTS_DIR DOMAIN
termes=$1 checker=$2 linker=$3 data=$4 profiles=$5 results=$6 domain=$7
name=partition
. "$(dirname "$0")/lib.sh"
fault_init
record injects "robots 2-3 cut off for 5 s (every packet dropped both ways), then healed"
record holds "partitioned robots declared lost, idle while cut off, rejoin; build completes; target reached; nothing applied twice; no rejection"

two_namespaces 0 0 0
discovery_server
input=$data/taj_mahal.txt
common=(--profile "$dir/client.xml" --max-seconds 85)
begin=$(now_ms)
start world "$ns_a" world "$input" --state "$dir/world.json" "${common[@]}"
world_pid=$last_pid
start agent0 "$ns_a" agent --id 0 --count 2 --time-scale 0.001 "${common[@]}"
start agent2 "$ns_b" agent --id 2 --count 2 --time-scale 0.001 "${common[@]}"
agent2_pid=$last_pid
start coordinator "$ns_a" coordinator "$input" "${common[@]}"
coordinator_pid=$last_pid
cut_tick=$((40 + RANDOM % 40))
wait_tick $cut_tick 40 || die "the build did not reach tick $cut_tick"
link_cut
cut=$(now_ms)
echo "partition: cut robots 2-3 off at world tick $(world_tick)"
sleep 5
link_heal
heal=$(now_ms)
echo "partition: healed at world tick $(world_tick)"
wait "$coordinator_pid"
status=$?
end=$(now_ms)
cat "$dir/coordinator.out"
[ $status -eq 0 ] || die "the coordinator exited $status"
# The agent in B says what it did: refused stale work, went back to the
# reservoir when the world had dropped its robots.
kill -TERM "$agent2_pid"
wait "$agent2_pid" 2> /dev/null
record cut_at_tick "$cut_tick"
record partition_seconds "$(secs "$cut" "$heal")"
for r in 2 3; do
  lost=$(stamp_of "$dir/coordinator.err" "robot $r lost")
  [ -n "$lost" ] || die "robot $r was never declared lost"
  [ "$lost" -ge "$cut" ] || die "robot $r was declared lost before the cut"
  record "robot${r}_lost_after_s" "$(secs "$cut" "$lost")"
  joined=$(grep -E "robot $r joins at tick" "$dir/coordinator.err" | awk -v h="$heal" '$1 >= h { print $1; exit }')
  [ -n "$joined" ] || die "robot $r did not rejoin after the heal"
  record "robot${r}_rejoined_after_heal_s" "$(secs "$heal" "$joined")"
done
grep -q 'resumed at tick' "$dir/coordinator.err" || die "the coordinator never resumed without the lost robots"
summary=$(grep 'stop: executed' "$dir/agent2.err")
record agent_b_stale_refused "$(echo "$summary" | grep -o 'stale_refused=[0-9]*' | cut -d= -f2)"
record agent_b_resynced "$(echo "$summary" | grep -o 'resynced=[0-9]*' | cut -d= -f2)"
for k in ticks operations robots_used robots_lost reassignments; do
  record "$k" "$(value_of "$dir/coordinator.out" $k)"
done
# While cut off (from 3 s after the cut, when every tick they had answered
# before it is settled, to the heal) the world applies nothing of theirs.
# The cut was real: the link dropped what was sent across it meanwhile.
link_stats
[ "$(grep -m1 '^packets_cut_dropped=' "$result_file.tmp" | cut -d= -f2)" -gt 0 ] ||
  die "the link dropped nothing while cut: no partition happened"
check_world "$input" --robots 2,3 --quiet $((cut + 3000)) "$heal"

# And they worked again after the heal.
after=$(awk -v h="$heal" '($2 == 2 || $2 == 3) && $4 != "drop" && $8 > h' "$dir/world.json.journal" | wc -l)
record partitioned_actions_after_heal "$after"
[ "$after" -gt 0 ] || die "robots 2-3 did nothing after the heal"
first=$(awk -v h="$heal" '($2 == 2 || $2 == 3) && $4 != "drop" && $8 > h { print $8; exit }' "$dir/world.json.journal")
record resume_after_heal_s "$(secs "$heal" "$first")"
finish passed "robots 2-3 declared lost $(secs "$cut" "$(stamp_of "$dir/coordinator.err" "robot 2 lost")") s after the cut, their work reassigned; back at work $(secs "$heal" "$first") s after the heal ($after actions after it); built in $(secs "$begin" "$end") s"
echo "partition: passed"
