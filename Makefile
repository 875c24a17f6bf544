# Thin wrapper over the CMake presets. `make demo` and `make test` are all the
# set-up a fresh Debian 12 machine needs.
PRESET ?= $(if $(CI),ci,release)
JOBS   ?= $(shell nproc)
BIN     = build/$(PRESET)/cli/termes

.PHONY: deps configure build test test-asan test-tsan reliability soak fuzz demo bench docs clean format

deps:
	@./deploy/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	ctest --preset $(PRESET) -j $(JOBS)

# The main job on this machine: a DDS fleet of 8 simulated robots (world,
# coordinator and agents as separate processes, loopback UDP only) builds the
# Taj Mahal at a time-scale that takes about a minute; the schedule it issued
# is checked, replayed and drawn.
# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (issue 7; .ci/run runs it after `make test`). Leaks in Fast DDS and
# fontconfig, which are not ours, are suppressed by name in
# deploy/sanitizers/lsan.supp; the test preset turns off
# new-delete-type-mismatch, which only Fast DDS's own code trips.
test-asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	LSAN_OPTIONS=suppressions=$(CURDIR)/deploy/sanitizers/lsan.supp ctest --preset asan -j $(JOBS)

# The fault-injection tests (tests/faults, label `faults`: lost packets, a
# partition, SIGKILLs of agents, coordinator and world; the network ones
# need root), then the README's "Reliability and security" table, rewritten
# from their results (build/$(PRESET)/reliability/*.txt), with the fuzzing
# and ASan figures where those have been run. Not in CI: about 4 minutes.
reliability: build
	@ctest --test-dir build/$(PRESET) -L faults --output-on-failure; status=$$?; \
	  ./deploy/reliability/table.sh build/$(PRESET) README.md; exit $$status

# The soak test (issue 7 part 6; not in CI): 64 robots building random
# structures one after another for SOAK_SECONDS (default 600), RSS and CPU
# of every process sampled every 10 s into build/$(PRESET)/reliability/soak.csv.
soak: build
	./tests/faults/soak.sh $(BIN) build/$(PRESET)/tests/faults/termes_fault_check \
	  build/$(PRESET)/reliability

# Fuzzing (issue 7): builds the libFuzzer targets (the fuzz preset, clang)
# and runs each for FUZZ_SECONDS (default 60) on a copy of its seed corpus;
# one line per target in build/fuzz/stats.txt, crash inputs in
# build/fuzz/crashes/<target>/. The logic is fuzz/run.sh, which CI calls.
FUZZ_SECONDS ?= 60
fuzz: deps
	./fuzz/run.sh $(FUZZ_SECONDS)

# ThreadSanitizer on the multi-threaded code: the DDS nodes (coordinator,
# world and agent processes, each under TSan), the dashboard's server
# thread, the coordinator core and the planner's search threads. Fast DDS
# itself is not instrumented; deploy/sanitizers/tsan.supp names only it.
# Single-threaded tests are left to make test and make test-asan (under TSan
# the exact solver runs out of its time budget, and librsvg's fontconfig,
# also uninstrumented, looks racy). Not in CI, for time (see the README).
TSAN_TESTS = ^(dds\.|Dashboard|HttpAddress|TreeSearch|Coordinator|TripPlanner|Robots/|Resumption|WorldModel|TaskGraph|fuzz\.replay\.dds)
test-tsan: deps
	@cmake --preset tsan >/dev/null
	@cmake --build --preset tsan -j $(JOBS)
	ctest --preset tsan -j $(JOBS) -LE browser -R '$(TSAN_TESTS)'

demo: build
	@mkdir -p build/demo
	$(BIN) launch data/taj_mahal.txt --robots 8 --time-scale 0.004 --profile loopback \
	  --schedule build/demo/taj8.json
	$(BIN) check-schedule build/demo/taj8.json
	$(BIN) replay build/demo/taj8.json -o build/demo/replay.html
	$(BIN) render build/demo/taj8.json -o build/demo/taj8.png
	@echo "replay:  file://$(CURDIR)/build/demo/replay.html"
	@echo "picture: $(CURDIR)/build/demo/taj8.png"

# The README's pictures, regenerated from the current code: 8 robots building
# the Giza pyramid, seen at tick 300, and the Table 1 chart.
docs: build
	@mkdir -p docs build/docs
	$(BIN) sim data/giza.txt --robots 8 -o build/docs/giza8.json -q
	$(BIN) render build/docs/giza8.json --at 300 -o docs/giza8-tick300.png
	$(BIN) bench table1 --plot docs/table1.png > build/docs/table1.md

bench: build
	$(BIN) bench table1
	$(BIN) bench table2
	build/$(PRESET)/bench/termes_microbench

format:
	@git ls-files '*.hpp' '*.cpp' | xargs clang-format -i

clean:
	rm -rf build
