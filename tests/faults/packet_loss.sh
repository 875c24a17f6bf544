#!/bin/bash
# Fault 1: 10 % packet loss and 50 ms +- 50 ms of delay (jitter) on the link
# between two network namespaces, both directions, for the whole build
# (termes_fault_link, as tc netem would; see lib.sh): world, coordinator
# and the discovery server in namespace A, four robots (two agent
# processes) in namespace B.
#
#   packet_loss.sh TERMES CHECKER LINK DATA_DIR PROFILES_DIR RESULTS_DIR DOMAIN
termes=$1 checker=$2 linker=$3 data=$4 profiles=$5 results=$6 domain=$7
name=packet_loss
. "$(dirname "$0")/lib.sh"
fault_init
record injects "10 % loss and 50 ms +- 50 ms delay on the link between two namespaces, both ways"
record holds "build completes; target reached; nothing applied twice; no rejection"

two_namespaces 10 50 50
discovery_server
input=$data/stepped_pyramid.txt
common=(--profile "$dir/client.xml" --max-seconds 85)
begin=$(now_ms)
start world "$ns_a" world "$input" --state "$dir/world.json" "${common[@]}"
world_pid=$last_pid
for first in 0 2; do
  start "agent$first" "$ns_b" agent --id $first --count 2 --time-scale 0.0005 "${common[@]}"
done
run_coordinator "$ns_a" "$input" "${common[@]}"
record loss_percent 10
record delay_ms 50
record jitter_ms 50
link_stats
[ "$(grep -m1 '^packets_dropped=' "$result_file.tmp" | cut -d= -f2)" -gt 0 ] ||
  die "the link dropped no packet: no loss was injected"

record wall_seconds "$(secs "$begin" "$end")"
for k in ticks operations robots_used robots_lost rtt_p50_ms rtt_p99_ms; do
  record "$k" "$(value_of "$dir/coordinator.out" $k)"
done
[ "$(value_of "$dir/coordinator.out" robots_used)" = 4 ] || die "not every robot across the link took part"
check_world "$input"
got() { grep -m1 "^$1=" "$result_file.tmp" | cut -d= -f2; }
lost=$(got packets_dropped) sent=$(($(got packets_dropped) + $(got packets_forwarded)))
finish passed "built in $(secs "$begin" "$end") s with $lost of $sent packets lost ($(awk -v l="$lost" -v s="$sent" 'BEGIN { printf "%.1f", 100 * l / s }') %); assignment round trip p50 $(got rtt_p50_ms) ms, p99 $(got rtt_p99_ms) ms; robots lost $(got robots_lost)"
echo "packet_loss: passed"
