#!/usr/bin/env bash
# The fleet's speed figures (issue 5 targets), measured, not asserted:
#   1. assignment round trip (coordinator -> agent -> result) on one host,
#      p50 and p99, with instant robots (--time-scale 0), and coordinator CPU
#      per action: Taj Mahal, 8 agent processes;
#   2. 64 simulated robots in one agent process plus the coordinator building
#      Giza at a time scale that keeps it under a minute;
#   3. failure detection: kill -9 one of 8 agent processes mid-build and
#      time how long the coordinator takes to notice.
#
#   deploy/bench-fleet.sh [TERMES_BINARY] [DATA_DIR]     (DOMAIN=N to move off domains 120-122)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
termes=${1:-$here/build/release/cli/termes}
data=${2:-$here/data}
domain=${DOMAIN:-120}
common=(--profile loopback --max-seconds 240)

echo "# 1. round trip: taj_mahal, 8 robots in 8 agent processes, --time-scale 0"
"$termes" launch "$data/taj_mahal.txt" --robots 8 --agents 8 --time-scale 0 --domain "$domain" \
  "${common[@]}" 2> /dev/null | grep '^coordinator:'

echo "# 2. giza, 64 robots in one agent process, --time-scale 0.004"
/usr/bin/env time -f "elapsed_seconds=%e" "$termes" launch "$data/giza.txt" --robots 64 --agents 1 \
  --time-scale 0.004 --domain $((domain + 1)) "${common[@]}" 2>&1 | grep -E '^coordinator:|^elapsed'

echo "# 3. failure detection: kill -9 one of 8 agent processes after 3 s"
dir=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$dir"' EXIT
d=(--domain $((domain + 2)) "${common[@]}")
"$termes" world "$data/taj_mahal.txt" "${d[@]}" > "$dir/world.out" 2> "$dir/world.err" &
world=$!
agents=()
for k in 0 1 2 3 4 5 6 7; do
  "$termes" agent --id $k --time-scale 0.0005 "${d[@]}" 2> /dev/null &
  agents+=($!)
done
"$termes" coordinator "$data/taj_mahal.txt" "${d[@]}" > "$dir/coordinator.out" 2> "$dir/coordinator.err" &
coordinator=$!
sleep 3
killed=$(date +%s.%N)
kill -9 "${agents[3]}"
wait "$coordinator" || true
noticed=$(grep -o 'robot 3 lost ([a-z ]*) at wall [0-9.]*' "$dir/coordinator.err" | awk '{print $NF}')
awk -v k="$killed" -v n="$noticed" 'BEGIN { printf "detection_seconds=%.3f\n", n - k }'
grep '^coordinator:' "$dir/coordinator.out"
kill -TERM "$world" "${agents[@]}" 2> /dev/null || true
wait 2> /dev/null || true
