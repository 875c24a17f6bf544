#!/bin/bash
# Shared by the fault-injection tests (tests/faults/*.sh): a scratch
# directory, fleet nodes as background processes (stderr lines stamped with
# the wall time), two network namespaces joined by a lossy link, the independent
# check of the world's record, and the results file for `make reliability`.
#
# A test sources this after setting: name (the test), termes, checker,
# data, profiles, results (a directory), and calls fault_init.
set -u

# Wall time in milliseconds since the epoch.
now_ms() { local t=$EPOCHREALTIME; echo $((${t%.*} * 1000 + 10#${t#*.} / 1000)); }
# Prefixes every line of stdin with the wall time in ms.
stamp() { while IFS= read -r l; do printf '%s %s\n' "$(now_ms)" "$l"; done; }

pids=()
namespaces=()
fault_init() {
  dir=$(mktemp -d "/tmp/termes-fault-$name-XXXXXX")
  mkdir -p "$results"
  result_file=$results/$name.txt
  : > "$result_file.tmp"
  trap fault_cleanup EXIT
  # Randomness is seeded, so a failure reproduces: FAULT_SEED=N ctest ...
  seed=${FAULT_SEED:-7}
  RANDOM=$seed
  record seed "$seed"
}

fault_cleanup() {
  local status=$?
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -KILL "$p" 2> /dev/null; done
  for ns in "${namespaces[@]}"; do ip netns del "$ns" 2> /dev/null; done
  if [ -n "${keep:-}" ] || [ $status -ne 0 ] && [ $status -ne 77 ]; then
    echo "the run's files are in $dir"
  else
    rm -rf "$dir"
  fi
}

# key=value for the results file, written whole at the end.
record() { echo "$1=$2" >> "$result_file.tmp"; }
finish() {  # finish passed|failed|skipped "one-line result"
  record status "$1"
  record result "$2"
  mv "$result_file.tmp" "$result_file"
}
skip() {
  echo "SKIPPED: $*"
  finish skipped "skipped: $*"
  exit 77
}
die() {
  echo "FAILED: $*"
  for f in "$dir"/*.err; do
    echo "--- $f"
    grep -v 'RTPS_\|^$' "$f" | tail -n 15
  done
  finish failed "FAILED: $*"
  exit 1
}

# start NAME [NETNS|-] ARGS...: a termes node in the background, stdout in
# NAME.out, stamped stderr in NAME.err; its pid in $last_pid.
start() {
  local node=$1 ns=$2
  shift 2
  if [ "$ns" = - ]; then
    "$termes" "$@" > "$dir/$node.out" 2> >(stamp > "$dir/$node.err") &
  else
    ip netns exec "$ns" "$termes" "$@" > "$dir/$node.out" 2> >(stamp > "$dir/$node.err") &
  fi
  last_pid=$!
  pids+=("$last_pid")
}

# run_coordinator NS ARGS...: runs the coordinator to its end, prints its
# summary, sets $end (ms), and dies unless it exited 0.
run_coordinator() {
  local ns=$1 status
  shift
  start coordinator "$ns" coordinator "$@"
  coordinator_pid=$last_pid
  wait "$coordinator_pid"
  status=$?
  end=$(now_ms)
  cat "$dir/coordinator.out"
  [ $status -eq 0 ] || die "the coordinator exited $status"
}

# The world's last saved tick (0 before it saved one).
world_tick() {
  local t
  t=$(grep -o '"tick":[0-9]*' "$dir/world.json" 2> /dev/null | head -1 | cut -d: -f2)
  echo "${t:-0}"
}
# wait_tick T SECONDS: until the world has settled T ticks; false on timeout.
wait_tick() {
  local end=$(($(now_ms) + $2 * 1000))
  while [ "$(world_tick)" -lt "$1" ]; do
    [ "$(now_ms)" -lt $end ] || return 1
    sleep 0.1
  done
}
# wait_log FILE REGEX SECONDS: until a line of FILE matches.
wait_log() {
  local end=$(($(now_ms) + $3 * 1000))
  until grep -qE "$2" "$1" 2> /dev/null; do
    [ "$(now_ms)" -lt $end ] || return 1
    sleep 0.05
  done
}
# restart_fleet COORDINATOR_LOG_NAME: the fleet of the restart tests on
# Taj Mahal over loopback: a world with a state file, 2 agents of 3 robots
# and a coordinator. Sets input, want (the plan's operations), common,
# begin, world_pid and coordinator_pid.
restart_fleet() {
  input=$data/taj_mahal.txt
  want=$(plan_operations "$input")
  common=(--domain "$domain" --profile loopback --partition "faults-$$" --max-seconds 85)
  begin=$(now_ms)
  start world - world "$input" --state "$dir/world.json" "${common[@]}"
  world_pid=$last_pid
  for k in 0 3; do start "agent$k" - agent --id $k --count 3 --time-scale 0.002 "${common[@]}"; done
  start "$1" - coordinator "$input" "${common[@]}"
  coordinator_pid=$last_pid
}
# wait_more FILE REGEX COUNT SECONDS: until more than COUNT lines of FILE
# match REGEX (a robot id used again logs the same lines again).
wait_more() {
  local end=$(($(now_ms) + $4 * 1000))
  until [ "$(grep -cE "$2" "$1" 2> /dev/null)" -gt "$3" ]; do
    [ "$(now_ms)" -lt $end ] || return 1
    sleep 0.05
  done
}
# The stamp (ms) of the first line of FILE matching REGEX, or empty.
stamp_of() { grep -E "$2" "$1" 2> /dev/null | head -1 | cut -d' ' -f1; }
# The value of KEY in the "name: k=v ..." summary line of FILE.
value_of() { grep -o "\b$2=[^ ]*" "$1" | head -1 | cut -d= -f2; }
# Seconds with three decimals between two ms stamps.
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", (b - a) / 1000 }'; }
# Sets resumed_s to the seconds from wall time $1 (ms) to the first action
# the world's journal records after it; dies, naming $2, if none comes
# within 20 s. (A variable, not output: die must end the script itself.)
first_action_after() {
  local from=$1 what=$2 end first=
  end=$(($(now_ms) + 20000))
  while [ -z "$first" ]; do
    first=$(awk -v r="$from" '$4 != "drop" && $8 > r { print $8; exit }' "$dir/world.json.journal")
    [ -n "$first" ] || [ "$(now_ms)" -lt $end ] || die "nothing happened after $what"
    [ -n "$first" ] || sleep 0.05
  done
  resumed_s=$(secs "$from" "$first")
}

# The plan's operations for INPUT, from the planner (the coordinator plans
# the same way by default).
plan_operations() { "$termes" plan "$1" -o /dev/null | grep -o 'operations=[0-9]*' | head -1 | cut -d= -f2; }

# Stops the world cleanly (it saves its state) and judges the record:
# check_world INPUT [checker options]; its key=value lines are recorded.
check_world() {
  local input=$1
  shift
  kill -TERM "$world_pid" 2> /dev/null
  wait "$world_pid" 2> /dev/null
  "$checker" "$input" "$dir/world.json" "$@" > "$dir/check.out" 2> "$dir/check.err"
  local status=$?
  cat "$dir/check.out"
  [ -n "${no_record_check:-}" ] || while IFS== read -r k v; do record "$k" "$v"; done < "$dir/check.out"
  [ $status -eq 0 ] || die "the world's record fails the check: $(cat "$dir/check.err")"
}

# two_namespaces LOSS_PCT DELAY_MS JITTER_MS: network namespaces A and B
# joined by termes_fault_link, a seeded user-space wire that drops and
# delays packets as tc netem would (this machine's kernel has no sch_netem:
# CONFIG_NET_SCH_NETEM is not set). A is $subnet.1, B $subnet.2. Exits 77
# (skipped) where namespaces or TUN devices cannot be made.
two_namespaces() {
  command -v ip > /dev/null || skip "no ip(8) on this machine"
  [ -c /dev/net/tun ] || skip "no /dev/net/tun on this machine"
  local tag=$$
  ns_a=termes_fa_$tag ns_b=termes_fb_$tag
  dev_a=tfa$((tag % 100000)) dev_b=tfb$((tag % 100000))
  subnet=10.202.$((tag % 250))
  ip netns add "$ns_a" 2> "$dir/netns.err" || skip "cannot make network namespaces: $(cat "$dir/netns.err")"
  namespaces+=("$ns_a")
  ip netns add "$ns_b" || skip "cannot make a second network namespace"
  namespaces+=("$ns_b")
  "$linker" "$dev_a" "$dev_b" --loss "$1" --delay "$2" --jitter "$3" --seed "$seed" \
    > "$dir/link.out" 2> "$dir/link.err" &
  link_pid=$!
  pids+=("$link_pid")
  wait_log "$dir/link.out" '^ready' 5 || skip "cannot make the link: $(cat "$dir/link.err")"
  ip link set "$dev_a" netns "$ns_a" && ip link set "$dev_b" netns "$ns_b" ||
    skip "cannot move the link's devices into the namespaces"
  ip -n "$ns_a" addr add "$subnet.1" peer "$subnet.2" dev "$dev_a"
  ip -n "$ns_b" addr add "$subnet.2" peer "$subnet.1" dev "$dev_b"
  for ns in "$ns_a" "$ns_b"; do ip -n "$ns" link set lo up; done
  ip -n "$ns_a" link set "$dev_a" up
  ip -n "$ns_b" link set "$dev_b" up
  ip -n "$ns_b" route get "$subnet.1" > /dev/null 2>&1 || skip "namespace B has no route to namespace A"
  record link "termes_fault_link (user-space TUN wire, seeded)"
}
link_cut() { kill -USR1 "$link_pid"; }
link_heal() { kill -USR2 "$link_pid"; }
# Ends the link and records what it did: forwarded, dropped, cut_dropped.
link_stats() {
  kill -TERM "$link_pid" 2> /dev/null
  wait "$link_pid" 2> /dev/null
  for k in forwarded dropped cut_dropped; do
    record "packets_$k" "$(grep -o " $k=[0-9]*" "$dir/link.out" | cut -d= -f2)"
  done
}
# A discovery server in namespace A and the client profile pointing at it
# (deploy/profiles/discovery-client.xml): no multicast across the link.
discovery_server() {
  # The server binary itself, not the fastdds wrapper: that is a Python
  # script whose child server outlived the wrapper's kill, one per run.
  command -v fast-discovery-server > /dev/null ||
    skip "no fast-discovery-server (fastdds-tools) on this machine"
  sed "s/<address>127.0.0.1<\/address>/<address>$subnet.1<\/address>/" \
    "$profiles/discovery-client.xml" > "$dir/client.xml"
  ip netns exec "$ns_a" fast-discovery-server --server-id 0 --ip-address "$subnet.1" --port 11811 \
    > "$dir/server.log" 2>&1 &
  pids+=($!)
  sleep 1
}
