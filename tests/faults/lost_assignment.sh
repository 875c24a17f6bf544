#!/bin/bash
# Fault 7: one assignment lost on its way to a robot. Assignments travel
# reliably, so no link fault loses exactly one; the agent's test hook
# TERMES_TEST_DROP_ASSIGNMENT=N throws its robots' N-th new assignment away
# on receipt, unacknowledged, as a lost sample would be (a mock of the loss,
# not of anything after it). The robot's state then does not acknowledge it
# (RobotState_.executing_sequence), and the coordinator must publish it
# again about a second after it first did, whatever the robots'
# --time-scale: before acknowledgements it waited max(1 s, 2 x the action's
# unscaled time), 15 s and more, while the whole fleet stalled.
#
#   lost_assignment.sh TERMES CHECKER LINK DATA_DIR PROFILES_DIR RESULTS_DIR DOMAIN
termes=$1 checker=$2 linker=$3 data=$4 profiles=$5 results=$6 domain=$7
name=lost_assignment
. "$(dirname "$0")/lib.sh"
fault_init
drop=$((3 + RANDOM % 6))
record injects "agent of robots 0..2 drops its robots' new assignment number $drop on receipt (TERMES_TEST_DROP_ASSIGNMENT), unacknowledged"
record holds "the coordinator publishes the lost assignment again within 3 s (kResendAfter 1 s); build completes; blocks applied = plan operations; target reached; no rejection"

input=$data/taj_mahal.txt
want=$(plan_operations "$input")
common=(--domain "$domain" --profile loopback --partition "faults-$$" --max-seconds 60)
begin=$(now_ms)
start world - world "$input" --state "$dir/world.json" "${common[@]}"
world_pid=$last_pid
export TERMES_TEST_DROP_ASSIGNMENT=$drop
start agent0 - agent --id 0 --count 3 --time-scale 0.002 "${common[@]}"
unset TERMES_TEST_DROP_ASSIGNMENT
start agent3 - agent --id 3 --count 3 --time-scale 0.002 "${common[@]}"
run_coordinator - "$input" "${common[@]}"

dropped=$(grep -m1 -o 'robot [0-9]*: dropping assignment [0-9]*' "$dir/agent0.err")
[ -n "$dropped" ] || die "the agent dropped no assignment: the test hook did not work"
robot=$(echo "$dropped" | cut -d' ' -f2 | tr -d :)
seq=$(echo "$dropped" | awk '{print $NF}')
echo "lost_assignment: agent dropped robot $robot's assignment $seq"
again="robot $robot has not answered assignment $seq \(tick [0-9]+\) after [0-9.]+ s.*publishing it again"
line=$(grep -m1 -E "$again" "$dir/coordinator.err")
[ -n "$line" ] || die "the coordinator never published robot $robot's assignment $seq again"
echo "lost_assignment: $line"
after=$(echo "$line" | grep -o 'after [0-9.]* s' | cut -d' ' -f2)
lost_at=$(stamp_of "$dir/agent0.err" "dropping assignment $seq ")
again_at=$(stamp_of "$dir/coordinator.err" "$again")
gap=$(secs "$lost_at" "$again_at")
awk -v a="$after" -v g="$gap" 'BEGIN { exit !(a < 3 && g < 3) }' ||
  die "the lost assignment was published again only after $after s ($gap s after the drop); want under 3 s"
resent=$(value_of "$dir/coordinator.out" resent_assignments)
[ "${resent:-0}" -ge 1 ] || die "the coordinator counts $resent re-sent assignments"
[ "$(value_of "$dir/coordinator.out" robots_used)" = 6 ] || die "not all 6 robots took part"
record dropped "robot $robot assignment $seq"
record resent_after_s "$after"
record resent_after_drop_s "$gap"
record wall_seconds "$(secs "$begin" "$end")"
for k in ticks operations resent_assignments stale_acknowledgements; do
  record "$k" "$(value_of "$dir/coordinator.out" $k)"
done
check_world "$input"
blocks=$(value_of "$dir/check.out" journal_blocks)
[ "$blocks" = "$want" ] || die "the world applied $blocks block actions; the plan has $want"
finish passed "robot $robot's assignment $seq dropped; published again after $after s ($gap s after the drop); built in $(secs "$begin" "$end") s"
echo "lost_assignment: passed"
