# The README's two commands, plus `make check` (CI), `make install` and `make bench`. Each installs what is missing, configures and builds.
BUILD ?= build
SAN_BUILD ?= build-san
FUZZ_SECONDS ?= 600
JOBS  ?= $(shell nproc)
CLUMPKIT = $(BUILD)/tools/clumpkit

.PHONY: all deps configure build install run test test-fast check sanitize fuzz bench clean

all: build

deps:
	@bash scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The clumpkit command into PREFIX/bin (default /usr/local), the libraries, headers and CMake
# package into PREFIX/lib, PREFIX/include and PREFIX/lib/cmake/clumpkit, the Python package beside
# the interpreter's own (PREFIX/lib/python3.X/dist-packages for Debian's).
PREFIX ?= /usr/local
install: build
	@cmake --install $(BUILD) --prefix $(PREFIX)

run: build
	@bash scripts/run-sesame $(CLUMPKIT)

# What a newcomer runs: the Release build and every one of its tests.
test: test-fast

# What CI runs: `make test`, then the sanitizer build's fast tests and 20 s of each fuzz harness
# (scripts/sanitize, scripts/fuzz; SAN_BUILD folder).
check: test-fast sanitize
	@bash scripts/fuzz $(SAN_BUILD) 20

# ctest runs two tests at once on two cores, so a two-thread test shares a core: OpenMP's spinning
# barriers then cost 2-4x (Threads.PourOfClumps... 12.4 s against 6.7 s passive beside a busy core;
# 5.2 against 7.2 s on an idle machine). The tests wait passively; users' runs keep the default.
test-fast: build
	@cd $(BUILD) && OMP_WAIT_POLICY=PASSIVE ctest --output-on-failure -j $(JOBS)

sanitize: deps
	@bash scripts/sanitize $(SAN_BUILD) $(JOBS)

# Long fuzz runs: FUZZ_SECONDS (600) per harness on its corpus; what they find is in $(SAN_BUILD)/fuzz-artifacts.
fuzz: sanitize
	@FUZZ_SEED=0 bash scripts/fuzz $(SAN_BUILD) $(FUZZ_SECONDS)

bench: build
	@bash bench/run-all $(BUILD)

clean:
	rm -rf $(BUILD)
