#!/bin/bash
# The checker can fail: a small loopback build (the stepped pyramid, 4
# robots), whose world record termes_fault_check must pass, then the same
# record tampered with in each way the fault tests must catch, each of which
# it must refuse: an action applied twice, a block that went missing, a
# final state off the target, a rejection, and a robot that acted in a
# window where it had to be quiet.
#
#   checker_selftest.sh TERMES CHECKER LINK DATA_DIR PROFILES_DIR RESULTS_DIR DOMAIN
termes=$1 checker=$2 linker=$3 data=$4 profiles=$5 results=$6 domain=$7
name=checker_selftest
. "$(dirname "$0")/lib.sh"
fault_init
record injects "tampered copies of a real build's world record"
record holds "the checker passes the real record and refuses every tampered one"

input=$data/stepped_pyramid.txt
common=(--domain "$domain" --profile loopback --partition "faults-$$" --max-seconds 60)
start world - world "$input" --state "$dir/world.json" "${common[@]}"
world_pid=$last_pid
start agent0 - agent --id 0 --count 4 --time-scale 0 "${common[@]}"
start coordinator - coordinator "$input" "${common[@]}"
wait "$last_pid" || die "the build failed"
check_world "$input" > /dev/null

state=$dir/world.json journal=$dir/world.json.journal
# refuses CASE: the checker must exit 1 on the tampered copy in $dir/t.
refuses() {
  "$checker" "$input" "$dir/t.json" "${@:2}" > "$dir/t.out" 2> "$dir/t.err"
  local status=$?
  [ $status -ne 0 ] || die "the checker passed a record with $1"
  [ $status -eq 1 ] || die "the checker could not judge a record with $1: $(cat "$dir/t.err")"
  echo "checker_selftest: refused $1: $(cat "$dir/t.err")"
}
fresh() { cp "$state" "$dir/t.json" && cp "$journal" "$dir/t.json.journal"; }

fresh
"$checker" "$input" "$dir/t.json" > /dev/null || die "the checker refused an untouched copy"
# An action applied twice: a place line repeated in a later tick of its own.
fresh
line=$(grep -m1 ' place ' "$journal")
last=$(tail -1 "$journal" | cut -d' ' -f1)
echo "$line" | awk -v t=$((last + 1)) '{ $1 = t; print }' >> "$dir/t.json.journal"
refuses "an action applied twice"
# A block gone missing: a place line removed.
fresh
grep -v -F -x "$line" "$journal" > "$dir/t.json.journal"
refuses "a block lost"
# Off the target: one cell's final height changed.
fresh
sed -i -E 's/"heights":\[\[([0-9]+),/"heights":[[9\1,/' "$dir/t.json"
refuses "heights off the target"
# A rejection counted by the world.
fresh
sed -i 's/"rejected":0/"rejected":1/' "$dir/t.json"
refuses "a rejection"
# A robot that acted in a window that had to be quiet.
fresh
robot=$(echo "$line" | cut -d' ' -f2) at=$(echo "$line" | cut -d' ' -f8)
refuses "a robot acting while it had to be quiet" --robots "$robot" --quiet $((at - 1)) $((at + 1))
finish passed "passes the real record; refuses an action applied twice, a lost block, heights off target, a rejection and an action in a quiet window"
echo "checker_selftest: passed"
