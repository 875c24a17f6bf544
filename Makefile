# Thin wrapper over the CMake presets. `make demo` and `make test` are all the
# set-up a fresh Debian 12 machine needs.
PRESET ?= $(if $(CI),ci,release)
JOBS   ?= $(shell nproc)
BIN     = build/$(PRESET)/cli/termes

.PHONY: deps configure build test demo bench docs clean format

deps:
	@./deploy/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	ctest --preset $(PRESET) -j $(JOBS)

demo: build
	$(BIN) plan data/eiffel.txt --tree rmst -o build/eiffel-plan.json
	$(BIN) check build/eiffel-plan.json
	$(BIN) bench table2

# The README's picture, regenerated from the current code: 8 robots building
# the Giza pyramid, seen at tick 300.
docs: build
	@mkdir -p docs build/docs
	$(BIN) sim data/giza.txt --robots 8 -o build/docs/giza8.json -q
	$(BIN) render build/docs/giza8.json --at 300 -o docs/giza8-tick300.png

bench: build
	$(BIN) bench table1
	$(BIN) bench table2
	build/$(PRESET)/bench/termes_microbench

format:
	@git ls-files '*.hpp' '*.cpp' | xargs clang-format -i

clean:
	rm -rf build
