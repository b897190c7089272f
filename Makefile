# The two commands of the README do all set-up: `make demo` and `make test`.
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CYTOQUAKE = $(BUILD)/apps/cytoquake

.PHONY: all deps build test demo sanitize bench references doc-figures clean

all: build

deps:
	bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The main job on the bundled default: 10 s of condition C33 (alpha-actinin 2.82 uM, NMIIA
# 0.04 uM) with the streaming stability analysis every 20 cycles, then its mode summary.
DEMO_DURATION ?= 10
demo: build
	@mkdir -p $(BUILD)/demo
	$(CYTOQUAKE) minimize data/networks/network50.json --out $(BUILD)/demo/network50.min.json --force
	$(CYTOQUAKE) simulate data/conditions/C33.toml --out $(BUILD)/demo/C33.h5 --duration $(DEMO_DURATION) \
	  --snapshot-every 20 --stability every=20 --force

# AddressSanitizer + UndefinedBehaviorSanitizer build of everything, then the full suite.
# LeakSanitizer is off: OpenMPI and PETSc keep allocations alive until exit by design.
sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCYTOQUAKE_SANITIZE=ON -DCYTOQUAKE_BUILD_BENCH=OFF
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS)

# Every Google Benchmark program (not part of `make test`); figures go to docs/performance.md.
BENCHMARKS = bench_mechanics bench_stability bench_simulation bench_trajectory
bench: build
	@for b in $(BENCHMARKS); do echo "== $$b"; $(BUILD)/bench/$$b --benchmark_counters_tabular=true || exit 1; done

# Rewrites the stored reference outputs (tests/reference/data) from the current build: only in
# a commit that changes the numbers on purpose and says why (tests/reference/README.md).
references: build
	/usr/bin/python3 tests/reference/check_references.py $(CYTOQUAKE) $(BUILD)/tests/reference_driver data --regenerate

# Rewrites the figures docs/ quotes from commands (scripts/doc_figures.py); the test
# doc_figures fails while a page differs from what the programs print.
doc-figures: build
	/usr/bin/python3 scripts/doc_figures.py $(BUILD) --update

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD)
