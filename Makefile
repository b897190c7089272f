# The two commands of the README do all set-up: `make demo` and `make test`.
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 300
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CYTOQUAKE = $(BUILD)/apps/cytoquake

.PHONY: all deps build test demo figures sanitize fuzz-build fuzz bench references doc-figures clean

all: build

deps:
	bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# The whole suite, then the sanitized part (docs/reliability.md): sim/ and io/ built with clang,
# ASan and UBSan, their unit tests, and each libFuzzer target for 10 s with a fixed seed.
test: build fuzz-build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(FUZZ_BUILD) --output-on-failure -j $(JOBS)

$(FUZZ_BUILD)/CMakeCache.txt: | deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCYTOQUAKE_FUZZ=ON

fuzz-build: deps $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS)

# Each fuzz target for FUZZ_SECONDS (default 300) from its stored corpus; a finding is left in
# $(FUZZ_BUILD)/tests/fuzz/scratch_<target>/findings/ and fails the run.
FUZZ_TARGETS = network_json condition_toml matrix_market trajectory
fuzz: fuzz-build
	@for t in $(FUZZ_TARGETS); do echo "== fuzz_$$t ($(FUZZ_SECONDS) s)"; \
	  ASAN_OPTIONS=detect_leaks=0 tests/fuzz/run_fuzz_target.sh $(FUZZ_BUILD)/tests/fuzz/fuzz_$$t tests/fuzz/corpus/$$t \
	    tests/fuzz/$$t.dict $(FUZZ_BUILD)/tests/fuzz/long_$$t $(FUZZ_SECONDS) $${FUZZ_SEED:-1} || exit 1; done

# The main job on the bundled default: 10 s of condition C33 (alpha-actinin 2.82 uM, NMIIA
# 0.04 uM) with the streaming stability analysis every 20 cycles, then its mode summary.
DEMO_DURATION ?= 10
demo: build
	@mkdir -p $(BUILD)/demo
	$(CYTOQUAKE) minimize data/networks/network50.json --out $(BUILD)/demo/network50.min.json --force
	$(CYTOQUAKE) simulate data/conditions/C33.toml --out $(BUILD)/demo/C33.h5 --duration $(DEMO_DURATION) \
	  --snapshot-every 20 --stability every=20 --force

# The study's panels end to end on a short bundled example (docs/figures.md): 60 s of C33 with
# a snapshot and the streaming stability analysis every 10 cycles, its statistics from 20 s on,
# and every panel of scripts/figures.py into $(BUILD)/figures/.
FIGURES_DURATION ?= 60
figures: build
	@mkdir -p $(BUILD)/figures
	$(CYTOQUAKE) simulate data/conditions/C33.toml --out $(BUILD)/figures/example.h5 --duration $(FIGURES_DURATION) \
	  --snapshot-every 10 --stability every=10 --quiet --force
	$(CYTOQUAKE) stats $(BUILD)/figures/example.h5 --qss-start 20 --out $(BUILD)/figures/example_report.h5 --force
	/usr/bin/python3 scripts/figures.py $(BUILD)/figures/example_report.h5 --out $(BUILD)/figures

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
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD)
