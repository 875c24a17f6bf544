#!/bin/bash
# Several hosts, simulated: the world, the coordinator and a Fast DDS
# discovery server in one network namespace, two agent processes in
# another, joined by a veth pair, with the discovery-server profile of
# deploy/profiles and no multicast. Skips (exit 77) where namespaces cannot
# be made, saying so.
#
#   multi_host.sh TERMES_BINARY DATA_DIR PROFILES_DIR
set -u
termes=$1 data=$2 profiles=$3
tag=$$
ns_a=termes_a_$tag ns_b=termes_b_$tag
veth_a=tva$((tag % 100000)) veth_b=tvb$((tag % 100000))
subnet=10.201.$((tag % 250))
dir=$(mktemp -d /tmp/termes-multi-host-XXXXXX)
pids=()

cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  ip netns del "$ns_a" 2>/dev/null
  ip netns del "$ns_b" 2>/dev/null
  rm -rf "$dir"
}
trap cleanup EXIT

skip() { echo "SKIPPED: $*"; exit 77; }
command -v ip > /dev/null || skip "no ip(8) on this machine"
# The server binary itself, not the fastdds wrapper: that is a Python
# script whose child server outlived the wrapper's kill, one per run.
command -v fast-discovery-server > /dev/null ||
  skip "no fast-discovery-server (fastdds-tools) on this machine"
ip netns add "$ns_a" 2> "$dir/netns.err" || skip "cannot make network namespaces: $(cat "$dir/netns.err")"
ip netns add "$ns_b" || skip "cannot make a second network namespace"
ip link add "$veth_a" type veth peer name "$veth_b" 2> "$dir/veth.err" ||
  skip "cannot make a veth pair: $(cat "$dir/veth.err")"
ip link set "$veth_a" netns "$ns_a" && ip link set "$veth_b" netns "$ns_b" || skip "cannot move veth ends"
ip -n "$ns_a" addr add "$subnet.1/24" dev "$veth_a"
ip -n "$ns_b" addr add "$subnet.2/24" dev "$veth_b"
for ns in "$ns_a" "$ns_b"; do ip -n "$ns" link set lo up; done
ip -n "$ns_a" link set "$veth_a" up
ip -n "$ns_b" link set "$veth_b" up
ip -n "$ns_b" route get "$subnet.1" > /dev/null 2>&1 || skip "namespace B has no route to namespace A"

# The client profile, pointed at the server in namespace A.
sed "s/<address>127.0.0.1<\/address>/<address>$subnet.1<\/address>/" \
  "$profiles/discovery-client.xml" > "$dir/client.xml"
common=(--profile "$dir/client.xml" --max-seconds 90)
input=$data/stepped_pyramid.txt

ip netns exec "$ns_a" fast-discovery-server --server-id 0 --ip-address "$subnet.1" --port 11811 \
  > "$dir/server.log" 2>&1 &
pids+=($!)
sleep 1
ip netns exec "$ns_a" "$termes" world "$input" "${common[@]}" > "$dir/world.out" 2> "$dir/world.err" &
world=$!
pids+=($world)
for first in 0 2; do
  ip netns exec "$ns_b" "$termes" agent --id $first --count 2 --time-scale 0.0005 "${common[@]}" \
    2> "$dir/agent$first.err" &
  pids+=($!)
done
ip netns exec "$ns_a" "$termes" coordinator "$input" "${common[@]}" > "$dir/coordinator.out" \
  2> "$dir/coordinator.err"
status=$?
kill -TERM "$world"
wait "$world"
cat "$dir/coordinator.out" "$dir/world.out"
if [ $status -ne 0 ]; then
  echo "FAILED: the coordinator exited $status"
  tail -n 20 "$dir"/*.err "$dir/server.log"
  exit 1
fi
grep -q "rejected=0 robots_on_grid=0 target=reached" "$dir/world.out" ||
  { echo "FAILED: the world's final state is wrong"; tail -n 20 "$dir/world.err"; exit 1; }
grep -q "robots_used=4" "$dir/coordinator.out" ||
  { echo "FAILED: not every robot across the link took part"; exit 1; }
echo "multi-host: world and coordinator in $ns_a ($subnet.1), 4 robots in $ns_b ($subnet.2): built"
