#!/bin/bash
# The soak test (issue 7 part 6; `make soak`, not in CI): 64 robots in 4
# agent processes that live for the whole run, and builds of random
# structures (`termes generate`, seeded) one after another, each with a
# fresh world and coordinator, for SOAK_SECONDS (default 600) over loopback.
# Every 10 s the RSS and CPU time of every fleet process go to a CSV.
# Fails if any build does not finish, if the world's record of any build
# fails termes_fault_check (target reached, nothing applied twice, no block
# lost or doubled, no rejection), or if an agent's RSS after the last build
# is more than SOAK_RSS_GROWTH_KB (default 16384, i.e. 16 MiB) above its
# RSS after the first build.
#
#   soak.sh TERMES CHECKER OUT_DIR
termes=$1 checker=$2 out=$3
name=soak no_record_check=1
results=$out
linker=/bin/false data= profiles= domain=${SOAK_DOMAIN:-200}
. "$(dirname "$0")/lib.sh"
fault_init
seconds=${SOAK_SECONDS:-600}
bound=${SOAK_RSS_GROWTH_KB:-16384}
robots=64 agents=4
csv=$out/soak.csv
echo "time_s,build,process,pid,rss_kb,cpu_s" > "$csv"
record injects "$robots robots, random structures built one after another for $seconds s"
record holds "every build reaches its target, nothing applied twice, no block lost or doubled; agent RSS growth <= $bound KiB"

common=(--domain "$domain" --profile loopback --partition "soak-$$")
begin=$(now_ms)
declare -A proc
for ((a = 0; a < agents; ++a)); do
  first=$((a * robots / agents))
  start "agent$a" - agent --id $first --count $((robots / agents)) --time-scale 0.0005 "${common[@]}" --max-seconds $((seconds + 120))
  proc[agent$a]=$last_pid
done

tick_hz=$(getconf CLK_TCK)
sample() {  # sample BUILD: one CSV line per live fleet process
  local t
  t=$(secs "$begin" "$(now_ms)")
  for p in "${!proc[@]}"; do
    local pid=${proc[$p]} rss cpu
    [ -r "/proc/$pid/status" ] || continue
    rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status")
    cpu=$(awk -v hz="$tick_hz" '{ sub(/^.*\) /, ""); printf "%.2f", ($12 + $13) / hz }' "/proc/$pid/stat")
    echo "$t,$1,$p,$pid,$rss,$cpu" >> "$csv"
  done
}
rss_of() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status"; }

builds=0 ops=0 last_sample=0
declare -A rss_first
while [ $(($(now_ms) - begin)) -lt $((seconds * 1000)) ]; do
  builds=$((builds + 1))
  input=$dir/structure$builds.txt
  "$termes" generate --rows $((6 + RANDOM % 5)) --cols $((6 + RANDOM % 5)) --max-height $((2 + RANDOM % 4)) \
    --empty 0.$((3 + RANDOM % 5)) --seed $((seed * 1000 + builds)) -o "$input" || die "termes generate failed"
  rm -f "$dir/world.json" "$dir/world.json.journal"
  start world - world "$input" --state "$dir/world.json" "${common[@]}" --max-seconds 300
  world_pid=$last_pid
  proc[world]=$world_pid
  start coordinator - coordinator "$input" "${common[@]}" --max-seconds 280
  coordinator_pid=$last_pid
  proc[coordinator]=$coordinator_pid
  while kill -0 "$coordinator_pid" 2> /dev/null; do
    if [ $(($(now_ms) - last_sample)) -ge 10000 ]; then
      sample $builds
      last_sample=$(now_ms)
    fi
    sleep 0.2
  done
  wait "$coordinator_pid"
  status=$?
  [ $status -eq 0 ] || die "build $builds ($input) did not finish: the coordinator exited $status"
  unset 'proc[coordinator]'
  check_world "$input" > /dev/null
  unset 'proc[world]'
  n=$(value_of "$dir/check.out" journal_blocks)
  ops=$((ops + n))
  cp "$input" "$out/last-structure.txt"
  for ((a = 0; a < agents; ++a)); do
    [ $builds -eq 1 ] && rss_first[$a]=$(rss_of "${proc[agent$a]}")
  done
  echo "soak: build $builds: $(value_of "$dir/coordinator.out" robots_used) robots, $(value_of "$dir/coordinator.out" ticks) ticks, $n block actions, $(value_of "$dir/coordinator.out" wall_seconds) s"
done
sample $builds
growth=0
for ((a = 0; a < agents; ++a)); do
  kill -0 "${proc[agent$a]}" 2> /dev/null || die "agent $a died during the soak"
  g=$(($(rss_of "${proc[agent$a]}") - rss_first[$a]))
  [ $g -gt $growth ] && growth=$g
done
record builds "$builds"
record block_actions "$ops"
record robots "$robots"
record seconds "$(secs "$begin" "$(now_ms)")"
record max_agent_rss_growth_kb "$growth"
record csv "$csv"
[ "$growth" -le "$bound" ] || die "an agent's RSS grew by $growth KiB across $builds builds (bound $bound KiB)"
finish passed "$builds builds, $ops block actions, all checked; agent RSS growth at most $growth KiB (bound $bound)"
echo "soak: passed: $builds builds in $seconds s; max agent RSS growth $growth KiB; samples in $csv"
