# The README's two commands, plus `make bench`. Each installs what is missing, configures and builds.
BUILD ?= build
JOBS  ?= $(shell nproc)
CLUMPKIT = $(BUILD)/tools/clumpkit

.PHONY: all deps configure build run test bench clean

all: build

deps:
	@bash scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

run: build
	@bash scripts/run-sesame $(CLUMPKIT)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	@bash bench/run-all $(BUILD)

clean:
	rm -rf $(BUILD)
