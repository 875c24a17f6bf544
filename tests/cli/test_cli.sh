#!/usr/bin/env bash
# End-to-end tests of the termes command line: exit codes, messages, files.
# Usage: test_cli.sh TERMES_BINARY DATA_DIR
set -u

if [ $# -ne 2 ]; then
  echo "usage: $0 TERMES_BINARY DATA_DIR" >&2
  exit 2
fi
TERMES=$1
DATA=$2
GIZA="$DATA/giza.txt"

TMP=$(mktemp -d "${TMPDIR:-/tmp}/termes_cli.XXXXXX") || exit 2
trap 'rm -rf "$TMP"' EXIT

passed=0
failed=0
pass() { passed=$((passed + 1)); echo "PASS: $1"; }
fail() { failed=$((failed + 1)); echo "FAIL: $1"; }
# check NAME COMMAND...: passes if the command succeeds.
check() {
  local name=$1
  shift
  if "$@"; then pass "$name"; else fail "$name"; fi
}

# run ARGS...: runs termes with stdout, stderr and exit status captured in
# $TMP/out, $TMP/err and $rc.
rc=0
run() {
  "$TERMES" "$@" >"$TMP/out" 2>"$TMP/err"
  rc=$?
}

# expect_bad_input NAME ARGS... -- EXPECTED_SUBSTRING: exit 2, exactly one
# line on stderr that contains EXPECTED_SUBSTRING, nothing on stdout.
expect_bad_input() {
  local name=$1
  shift
  local args=()
  while [ "$1" != "--" ]; do args+=("$1"); shift; done
  local want=$2
  run "${args[@]}"
  local lines
  lines=$(wc -l <"$TMP/err")
  if [ "$rc" -eq 2 ] && [ "$lines" -eq 1 ] && grep -qF -- "$want" "$TMP/err" && [ ! -s "$TMP/out" ]; then
    pass "$name"
  else
    fail "$name (exit $rc, $lines stderr lines: $(head -c 300 "$TMP/err"))"
  fi
}

# --- plan with every tree ----------------------------------------------------
for tree in tbt rbr rbr-last cbc cbc-last mst rmst; do
  run plan "$GIZA" --tree "$tree"
  if [ "$rc" -eq 0 ] && grep -q '^tree=' "$TMP/out" && grep -q 'operations=' "$TMP/out"; then
    pass "plan giza --tree $tree"
  else
    fail "plan giza --tree $tree (exit $rc: $(head -c 300 "$TMP/err"))"
  fi
  if [ "$rc" -eq 0 ] && grep -q "^tree=$tree " "$TMP/out"; then
    pass "plan giza --tree $tree names its tree"
  else
    fail "plan giza --tree $tree names its tree"
  fi
done

for tree in rbr mst rmst; do
  run plan "$GIZA" --tree "$tree"
  if [ "$rc" -eq 0 ] && grep -qE '(^| )operations=680( |$)' "$TMP/out"; then
    pass "giza under $tree takes 680 operations"
  else
    fail "giza under $tree takes 680 operations ($(cat "$TMP/out"))"
  fi
done

run plan "$GIZA"
check "plan uses a default tree" [ "$rc" -eq 0 ]

# --- plan -o, then check ------------------------------------------------------
for tree in rbr tbt rmst; do
  PLAN="$TMP/giza_$tree.json"
  run plan "$GIZA" --tree "$tree" -o "$PLAN"
  check "plan -o writes a $tree plan file" [ "$rc" -eq 0 -a -s "$PLAN" ]
  check "the $tree plan file has the format tag" grep -q '"format":"termes-plan/1"' "$PLAN"
  run check "$PLAN"
  if [ "$rc" -eq 0 ] && grep -q '^legal:' "$TMP/out"; then
    pass "check accepts the $tree plan"
  else
    fail "check accepts the $tree plan (exit $rc: $(cat "$TMP/out" "$TMP/err"))"
  fi
done

PLAN="$TMP/giza_rbr.json"
for mode in always never auto; do
  run check "$PLAN" --reachability "$mode"
  check "check --reachability $mode accepts a legal plan" [ "$rc" -eq 0 ]
done
run check "$PLAN" --reachability always
check "check --reachability always reports it checked" grep -q 'reachability=checked' "$TMP/out"
run check "$PLAN" --reachability never
check "check --reachability never reports it skipped" grep -q 'reachability=skipped' "$TMP/out"

run plan "$GIZA" --tree rbr -o - -q
check "plan -o - writes the JSON to stdout" grep -q '"format":"termes-plan/1"' "$TMP/out"
"$TERMES" plan "$GIZA" --tree rbr -o - -q | "$TERMES" check - >"$TMP/out" 2>"$TMP/err"
rc=$?
check "check - reads a plan from stdin" [ "$rc" -eq 0 ]

# --- a tampered plan ------------------------------------------------------------
# Delete the first action line and fix the stats to match, so the file is still
# valid JSON that the reader accepts; but the block it placed is now missing,
# so the plan is illegal: check must exit 1, not 2.
TAMPERED="$TMP/tampered.json"
first=$(grep -n -A1 '^"actions":\[$' "$PLAN" | sed -n '2p')
line=${first%%-*}
action=${first#*-}
adds=$(sed -n 's/.*"stats":{"adds":\([0-9]*\),.*/\1/p' "$PLAN")
removes=$(sed -n 's/.*"removes":\([0-9]*\),.*/\1/p' "$PLAN")
ops=$(sed -n 's/.*"operations":\([0-9]*\),.*/\1/p' "$PLAN")
case "$action" in
  '["+"'*) adds=$((adds - 1)) ;;
  *) removes=$((removes - 1)) ;;
esac
sed -e "${line}d" \
    -e "s/\"stats\":{\"adds\":[0-9]*,\"removes\":[0-9]*,\"operations\":[0-9]*,/\"stats\":{\"adds\":$adds,\"removes\":$removes,\"operations\":$((ops - 1)),/" \
    "$PLAN" >"$TAMPERED"
check "the tampered plan is one line shorter" [ "$(wc -l <"$TAMPERED")" -eq $(($(wc -l <"$PLAN") - 1)) ]
run check "$TAMPERED"
if [ "$rc" -eq 1 ] && grep -q '^illegal' "$TMP/out"; then
  pass "check rejects a tampered plan with exit 1"
else
  fail "check rejects a tampered plan with exit 1 (exit $rc: $(cat "$TMP/out" "$TMP/err"))"
fi
run check "$TAMPERED" --reachability always
check "check --reachability always rejects the tampered plan" [ "$rc" -eq 1 ]

# Deleting an action without fixing the stats is a malformed file: exit 2.
sed -e "${line}d" "$PLAN" >"$TMP/bad_stats.json"
expect_bad_input "check of a plan whose stats disagree" check "$TMP/bad_stats.json" -- "bad_stats.json: stats."
expect_bad_input "check of a missing plan file" check "$TMP/no_such_plan.json" -- "$TMP/no_such_plan.json"
head -c 500 "$PLAN" >"$TMP/truncated.json"
expect_bad_input "check of a truncated plan" check "$TMP/truncated.json" -- "$TMP/truncated.json"

# --- check-schedule ----------------------------------------------------------------
STAIR="$DATA/schedules/staircase.json"
run check-schedule "$STAIR"
if [ "$rc" -eq 0 ] && grep -q '^legal: makespan=14 operations=6 robots=2 ' "$TMP/out"; then
  pass "check-schedule accepts the bundled staircase"
else
  fail "check-schedule accepts the bundled staircase (exit $rc: $(cat "$TMP/out" "$TMP/err"))"
fi
check "check-schedule says the staircase is restart-safe" grep -qxF 'restart-safe: yes' "$TMP/out"
run check-schedule "$DATA/schedules/reconfigure.json"
check "check-schedule accepts a schedule with an initial state" grep -q '^legal: .*start=initial' "$TMP/out"
"$TERMES" check-schedule - <"$STAIR" >"$TMP/out" 2>"$TMP/err"
rc=$?
check "check-schedule - reads a schedule from stdin" [ "$rc" -eq 0 ]
# Robot 1 enters the cell robot 0 moves onto: a legal file, an illegal schedule.
sed 's/^\[3,1,"enter",0,0,1\]/[3,1,"enter",0,1,1]/' "$STAIR" >"$TMP/collide.json"
run check-schedule "$TMP/collide.json"
if [ "$rc" -eq 1 ] && grep -qxF 'illegal: tick 3 robot 1: collision: robot 0 also arrives on (0, 1)' "$TMP/out"; then
  pass "check-schedule rejects a collision with exit 1, naming tick, robot and rule"
else
  fail "check-schedule rejects a collision with exit 1 (exit $rc: $(cat "$TMP/out" "$TMP/err"))"
fi
# Legal, but robot 1 takes away the step robot 0 climbed for a tick.
run check-schedule "$DATA/schedules/stranded.json"
check "check-schedule accepts a legal schedule that a restart would strand a robot in" [ "$rc" -eq 0 ]
check "and says where and when" grep -qxF 'restart-safe: no: at tick 3 robot 0 stands on (1, 1) at height 2 with no walk off the grid on the heights then' "$TMP/out"
run check-schedule --restart-safe "$DATA/schedules/stranded.json"
check "check-schedule --restart-safe rejects it with exit 1" [ "$rc" -eq 1 ]
run check-schedule --restart-safe "$STAIR"
check "check-schedule --restart-safe accepts the staircase" [ "$rc" -eq 0 ]
sed 's/"makespan":14/"makespan":15/' "$STAIR" >"$TMP/long.json"
run check-schedule "$TMP/long.json"
check "check-schedule rejects a wrong makespan with exit 1" [ "$rc" -eq 1 ]
check "and names the rule" grep -q '^illegal: tick 14: makespan-mismatch: ' "$TMP/out"
sed 's/^\[3,1,"enter",0,0,1\]/[2,1,"enter",0,0,1]/' "$STAIR" >"$TMP/unsorted.json"
expect_bad_input "check-schedule of unsorted events" check-schedule "$TMP/unsorted.json" -- \
  "unsorted.json:10:20: events[5]: (tick 2, robot 1) comes after (tick 3, robot 0)"
sed 's/^\[3,1,"enter",0,0,1\]/[3,0,"enter",0,0,1]/' "$STAIR" >"$TMP/twice.json"
expect_bad_input "check-schedule of two events for one robot in one tick" check-schedule "$TMP/twice.json" -- \
  "twice.json:10:20: events[5]: a second event for robot 0 at tick 3"
sed 's/"move"/"hop"/' "$STAIR" >"$TMP/hop.json"
expect_bad_input "check-schedule of an unknown action" check-schedule "$TMP/hop.json" -- \
  'hop.json:9:11: events[4][2]: unknown action "hop"'
sed 's/"robots":2/"robots":1/' "$STAIR" >"$TMP/robots.json"
expect_bad_input "check-schedule of a robot id out of range" check-schedule "$TMP/robots.json" -- \
  "robots.json:6:5: events[1][1]: robot 1 is outside [0, 1) robots"
expect_bad_input "check-schedule of a missing file" check-schedule "$TMP/no_such_schedule.json" -- \
  "$TMP/no_such_schedule.json"
expect_bad_input "check-schedule of a plan file" check-schedule "$PLAN" -- \
  'unsupported format "termes-plan/1"'

# --- sim ---------------------------------------------------------------------
TAJ="$DATA/taj_mahal.txt"
run sim "$TAJ" --robots 3 -o "$TMP/taj3.json"
if [ "$rc" -eq 0 ] && grep -q '^robots=3 tree=rmst operations=278 makespan=' "$TMP/out" &&
  grep -q 'checked=yes restart_safe=yes' "$TMP/out"; then
  pass "sim taj_mahal with 3 robots"
else
  fail "sim taj_mahal with 3 robots (exit $rc: $(head -c 300 "$TMP/out" "$TMP/err"))"
fi
makespan=$(sed -n 's/.* makespan=\([0-9]*\) .*/\1/p' "$TMP/out")
run check-schedule "$TMP/taj3.json"
check "check-schedule accepts what sim wrote, with the same makespan" \
  grep -q "^legal: makespan=$makespan operations=278 robots=3" "$TMP/out"
run plan "$TAJ" -o "$TMP/taj_plan.json" -q
run sim "$TMP/taj_plan.json" -k 2 --leave 100:0 --join 200 --restart 300
check "sim of a plan file with a departure, a join and a restart" \
  grep -q '^robots=3 tree=rmst operations=278 .*resumptions=1 .*checked=yes' "$TMP/out"
expect_bad_input "sim --leave without a robot" sim "$TAJ" --leave 12 -- '--leave: "12" is not TICK:ROBOT'
expect_bad_input "sim --leave of a robot that never exists" sim "$TAJ" -k 2 --leave 5:7 -- \
  "robot 7 never exists"
expect_bad_input "sim --objective makespan with --tree" sim "$TAJ" --objective makespan --tree mst -- \
  "--objective makespan chooses the tree itself"
expect_bad_input "sim when every robot leaves" sim "$TAJ" -k 1 --leave 0:0 -- \
  "every robot left before the build was done"

# --- summaries for scripts ---------------------------------------------------
run plan "$GIZA" --json
check "plan --json prints one JSON object" grep -qx '{"tree":"rmst","operations":680,"adds":680,"removes":0,"lower_bound":680,"ratio":1.000,"workspace":"15x15","time_ms":[0-9.]*,"checked":"yes"}' "$TMP/out"
run plan "$GIZA" --tree search --time-limit 1
check "no progress line when stderr is not a terminal" [ ! -s "$TMP/err" ]
run sim "$TAJ" -k 2 --json
check "sim --json prints one JSON object" grep -q '^{"robots":2,"tree":"rmst","operations":278,"makespan":[0-9]*,' "$TMP/out"

# --- render and replay ---------------------------------------------------------
run render "$TMP/taj3.json" --at 100 -o "$TMP/taj3.png"
if [ "$rc" -eq 0 ] && [ "$(head -c 8 "$TMP/taj3.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; then
  pass "render a schedule at a tick to PNG"
else
  fail "render a schedule at a tick to PNG (exit $rc: $(head -c 300 "$TMP/err"))"
fi
run render "$GIZA" -o "$TMP/giza.svg"
check "render a structure to SVG" grep -q '<svg' "$TMP/giza.svg"
run replay "$TMP/taj3.json" -o "$TMP/taj3.html"
check "replay writes one offline HTML page" grep -q "default-src 'none'" "$TMP/taj3.html"
expect_bad_input "render --at past the end of a schedule" render "$TMP/taj3.json" --at 99999999 -o "$TMP/x.svg" -- \
  "taj3.json"

# --- bad structure files ------------------------------------------------------
expect_bad_input "missing structure file" plan "$TMP/no_such_file.txt" -- "$TMP/no_such_file.txt"
printf '1 2\n3 -4\n' >"$TMP/negative.txt"
expect_bad_input "negative height" plan "$TMP/negative.txt" -- "$TMP/negative.txt:2:3"
printf '1 2 3\n4 5\n' >"$TMP/ragged.txt"
expect_bad_input "ragged rows" plan "$TMP/ragged.txt" -- "$TMP/ragged.txt:2"
printf '\000\377\001' >"$TMP/garbage.bin"
expect_bad_input "binary garbage" plan "$TMP/garbage.bin" -- "$TMP/garbage.bin:1:1"
printf '1.5\n' >"$TMP/fraction.txt"
expect_bad_input "non-integer height" plan "$TMP/fraction.txt" -- "$TMP/fraction.txt:1:2"
printf '# nothing here\n\n' >"$TMP/empty.txt"
expect_bad_input "empty matrix" plan "$TMP/empty.txt" -- "$TMP/empty.txt"
printf '1 1001\n' >"$TMP/tall.txt"
expect_bad_input "height above the limit" plan "$TMP/tall.txt" -- "$TMP/tall.txt:1:3"
expect_bad_input "unknown --tree" plan "$GIZA" --tree no-such-tree -- "--tree"
run plan "$GIZA" --tree no-such-tree
check "unknown --tree names the bad value" grep -q 'no-such-tree' "$TMP/err"

# --- stdin --------------------------------------------------------------------
"$TERMES" plan - --tree rbr <"$GIZA" >"$TMP/out" 2>"$TMP/err"
rc=$?
if [ "$rc" -eq 0 ] && grep -q 'operations=680' "$TMP/out"; then
  pass "plan - reads the structure from stdin"
else
  fail "plan - reads the structure from stdin (exit $rc)"
fi
printf '1 -2\n' | "$TERMES" plan - >"$TMP/out" 2>"$TMP/err"
rc=$?
if [ "$rc" -eq 2 ] && grep -q '<stdin>:1:3' "$TMP/err"; then
  pass "bad input on stdin is named <stdin>"
else
  fail "bad input on stdin is named <stdin> (exit $rc: $(cat "$TMP/err"))"
fi

# --- help -----------------------------------------------------------------------
for sub in plan check check-schedule bench generate optimal; do
  run "$sub" --help
  if [ "$rc" -eq 0 ] && grep -q 'Usage' "$TMP/out"; then
    pass "$sub --help"
  else
    fail "$sub --help (exit $rc)"
  fi
done
run --help
check "--help" [ "$rc" -eq 0 ]

# --- generate -------------------------------------------------------------------
run generate --rows 5 --cols 4 --seed 3
if [ "$rc" -eq 0 ] && [ "$(wc -l <"$TMP/out")" -eq 5 ] &&
   awk 'NF != 4 { bad = 1 } { for (i = 1; i <= NF; i++) if ($i !~ /^[0-9]+$/) bad = 1 } END { exit bad }' "$TMP/out"; then
  pass "generate --rows 5 --cols 4 writes 5 lines of 4 numbers"
else
  fail "generate --rows 5 --cols 4 writes 5 lines of 4 numbers (exit $rc)"
fi
cp "$TMP/out" "$TMP/gen1.txt"
run generate --rows 5 --cols 4 --seed 3
check "generate is reproducible for a seed" cmp -s "$TMP/out" "$TMP/gen1.txt"
run generate --rows 5 --cols 4 --seed 3 -o "$TMP/gen2.txt"
check "generate -o writes the same structure to a file" cmp -s "$TMP/gen1.txt" "$TMP/gen2.txt"
run plan "$TMP/gen2.txt"
check "a generated structure can be planned" [ "$rc" -eq 0 ]

# --- beyond the paper ---------------------------------------------------------------
run plan "$DATA/eiffel.txt" --tree search --iterations 500 --seed 4 -o "$TMP/s1.json"
check "plan --tree search exits 0" [ "$rc" -eq 0 ]
check "search prints its own line" grep -q '^search: seed_operations=' "$TMP/out"
run plan "$DATA/eiffel.txt" --tree search --iterations 500 --seed 4 -o "$TMP/s2.json"
check "search is deterministic for a seed and an iteration budget" cmp -s "$TMP/s1.json" "$TMP/s2.json"
run check "$TMP/s1.json"
check "the searched plan passes check" [ "$rc" -eq 0 ]
run plan "$DATA/tower.txt" --tree rbr
check "the lone tower's lower bound is h^2" grep -q 'lower_bound=25 ratio=1.000' "$TMP/out"
run plan "$DATA/eiffel.txt" --inner paper
check "--inner paper reproduces Algorithm 3 (427 on our Eiffel)" grep -q 'operations=427' "$TMP/out"
run plan "$DATA/eiffel.txt" --reuse -o "$TMP/reuse.json"
check "--reuse reports trips and distance" grep -q '^reuse: carried=[0-9]* trips=[0-9]*->[0-9]* distance=' "$TMP/out"
run check "$TMP/reuse.json"
check "a plan with carried blocks passes check" [ "$rc" -eq 0 ]
expect_bad_input "sim refuses a plan with carried blocks" sim "$TMP/reuse.json" -- \
  'reuse.json: plans with carried blocks (--reuse) are single-robot'
expect_bad_input "sim names every tree for an unknown --tree" sim "$GIZA" --tree no-such-tree -- \
  'unknown tree "no-such-tree"; choose one of tbt, rbr, rbr-last, cbc, cbc-last, mst, rmst, search'
run plan "$DATA/eiffel.txt" --trim -o "$TMP/trim.json"
check "--trim cuts Eiffel's 29x29 workspace to what the rmst ramps use" grep -q 'operations=389 .*workspace=18x9 ' "$TMP/out"
run check "$TMP/trim.json"
check "the trimmed plan passes check" [ "$rc" -eq 0 ]
run plan "$DATA/eiffel.txt" -q -o "$TMP/padded.json"
run sim "$TMP/padded.json" -k 2 --trim
trimmed_makespan=$(grep -o ' makespan=[0-9]*' "$TMP/out" | cut -d= -f2)
run sim "$TMP/padded.json" -k 2
padded_makespan=$(grep -o ' makespan=[0-9]*' "$TMP/out" | cut -d= -f2)
check "sim --trim trims a plan file too, and the team finishes sooner" \
  [ -n "$trimmed_makespan" ] && [ "${trimmed_makespan:-0}" -lt "${padded_makespan:-0}" ]
expect_bad_input "--reservoir too small" plan "$DATA/eiffel.txt" --reservoir 3 -- "--reservoir: 3 blocks are too few"
run plan "$DATA/giza.txt" --from "$DATA/giza.txt" -o "$TMP/same.json"
check "reconfiguring a structure into itself costs 0" grep -q 'operations=0 ' "$TMP/out"
printf '1 2 3\n0 0 0\n' >"$TMP/a.txt"
printf '0 1 0\n3 2 1\n' >"$TMP/b.txt"
run plan "$TMP/b.txt" --from "$TMP/a.txt" -o "$TMP/ab.json"
check "--from plans a reconfiguration" [ "$rc" -eq 0 ]
run check "$TMP/ab.json"
check "the reconfiguration plan passes check" [ "$rc" -eq 0 ]
check "the plan file carries the initial state" grep -q '"initial":' "$TMP/ab.json"
run plan "$TMP/a.txt" --from "$TMP/b.txt"
check "and back again" [ "$rc" -eq 0 ]
expect_bad_input "--from with a different size" plan "$DATA/giza.txt" --from "$DATA/tower.txt" -- "must match"
printf '0 1\n2 3\n' >"$TMP/gap.txt"
run optimal "$TMP/gap.txt"
check "optimal finds 8 on [[0,1],[2,3]] (6 would strand the robot)" grep -q 'optimal operations=8 .*best_tree=8' "$TMP/out"
printf '1 3\n2 0\n' >"$TMP/below.txt"
run optimal "$TMP/below.txt"
check "optimal beats every tree on [[1,3],[2,0]]" grep -q 'optimal operations=8 .*best_tree=10' "$TMP/out"
run optimal "$DATA/giza.txt"
check "optimal refuses a large input with exit 2" [ "$rc" -eq 2 ]
check "and says why" grep -q 'too large' "$TMP/err"
run optimal "$DATA/column_2x2x3.txt" --max-expansions 3
check "optimal out of budget exits 4" [ "$rc" -eq 4 ]

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
