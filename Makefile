# Convenience front end over CMake.  `make run` and `make check` are the two
# set-up commands of the README: each installs missing Debian packages first
# (once: the stamp $(DEPS_STAMP) is remade only when scripts/install-deps.sh
# changes; `make deps` forces the check).
BUILD ?= build
JOBS ?= 2
CMAKE_EXTRA ?=
DEPS_STAMP := .deps-stamp
# Tests that run threads: the sweep pool, the signal analysis threads and the
# shared envelope tables (test_sweep also matches test_sweep_dataset; the MPI
# sweep, test_mpi_sweep, is left out: Open MPI is not built for TSan).
TSAN_TESTS := test_sweep|test_sweep_grid|test_signal_threads|test_envelope_cache

.PHONY: deps configure build run check check-asan check-tsan check-clang fuzz bench docs install clean

$(DEPS_STAMP): scripts/install-deps.sh
	@./scripts/install-deps.sh
	@touch $@

deps:
	@./scripts/install-deps.sh
	@touch $(DEPS_STAMP)

configure: $(DEPS_STAMP)
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_EXTRA) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The main job needs only the program: no tests, no shared library.
run: configure
	@cmake --build $(BUILD) -j $(JOBS) --target dentsim_cli >/dev/null
	./$(BUILD)/dentsim run --force -o out

check: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The suite under ASan and UBSan, at -O1 (the sanitizers' advice: -O0 made
# test_fit alone take 11 minutes).
check-asan: $(DEPS_STAMP)
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_C_FLAGS_DEBUG=-g -O1" -DDENTSIM_SANITIZE=ON $(CMAKE_EXTRA) >/dev/null
	@cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/.ci/lsan.supp UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS)

# ThreadSanitizer over the tests that run threads.
check-tsan: $(DEPS_STAMP)
	@cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Debug -DDENTSIM_TSAN=ON $(CMAKE_EXTRA) >/dev/null
	@cmake --build build-tsan -j $(JOBS)
	cd build-tsan && TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/.ci/tsan.supp" \
	  ctest --output-on-failure -j $(JOBS) -R '$(TSAN_TESTS)'

# The whole suite built by clang beside gcc.
check-clang: $(DEPS_STAMP)
	@CC=clang cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Release $(CMAKE_EXTRA) >/dev/null
	@cmake --build build-clang -j $(JOBS)
	cd build-clang && ctest --output-on-failure -j $(JOBS)

# Install the program, man page, libraries, headers, pkg-config file, CMake
# package and Python package under PREFIX (default /usr/local).
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# libFuzzer harnesses (tests/fuzz/README.md), each for FUZZ_SECONDS (default 60).
fuzz: $(DEPS_STAMP)
	FUZZ_SECONDS=$(or $(FUZZ_SECONDS),60) JOBS=$(JOBS) ./scripts/fuzz.sh

bench: build
	./bench/run.sh

# Regenerate every generated block, table and figure of the documents
# (docs/model.md's blocks with its tolerance table, docs/study.md, docs/validation.md
# with its confusion and sizing sections; about an hour on 2 cores).  The CWRU
# records are the repository's excerpts unless DS_DATA_DIR points at a full
# copy (DS_DATA_DIR/cwru); the sizing section reads DS_CWRU_DIR (default
# ../shared/data/cwru) for its CWRU estimates.
docs: build
	@./scripts/install-deps.sh --docs
	/usr/bin/python3 examples/physics_notes.py $(BUILD)/dentsim
	JOBS=$(JOBS) examples/study.sh $(BUILD)/dentsim
	examples/cwru/validate.sh $(BUILD)/dentsim
	/usr/bin/python3 examples/fit_validation.py -j$(JOBS) $(BUILD)/dentsim

clean:
	rm -rf $(BUILD) build-asan build-fuzz build-tsan build-clang $(DEPS_STAMP)
