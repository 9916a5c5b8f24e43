# The README's two commands: `make demo` and `make test`. Both install what they need first.
# `make fuzz` builds the fuzz targets with clang in a folder of their own and runs each until it
# has had FUZZ_SECONDS of CPU time, FUZZ_JOBS at once (scripts/fuzz); FUZZ_TARGETS picks some.
BUILD_DIR ?= build
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_SECONDS ?= 180
FUZZ_TARGETS ?=
FUZZ_JOBS ?= 1
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DGRASPSCOPE_WERROR=ON

.PHONY: all deps test-deps fuzz-deps configure build demo test fuzz install clean

all: build

deps:
	@scripts/install-deps

test-deps:
	@scripts/install-deps --test

fuzz-deps:
	@scripts/install-deps --fuzz

configure:
	@cmake -S . -B $(BUILD_DIR) $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)

build: deps configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@$(BUILD_DIR)/bin/graspscope demo --out out/demo
	@echo "Open it in the viewer: $(BUILD_DIR)/bin/graspscope serve out/   (then the URL it prints;"
	@echo "on a server, first: ssh -L 8765:127.0.0.1:8765 YOU@SERVER)"

test: test-deps configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

fuzz: fuzz-deps
	@cmake -S . -B $(FUZZ_BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
	  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DGRASPSCOPE_FUZZ=ON \
	  -DGRASPSCOPE_BUILD_TESTS=OFF -DGRASPSCOPE_BUILD_BENCH=OFF -DBUILD_SHARED_LIBS=OFF \
	  > $(FUZZ_BUILD_DIR).configure.log 2>&1 || (cat $(FUZZ_BUILD_DIR).configure.log; exit 1)
	@cmake --build $(FUZZ_BUILD_DIR) -j $(JOBS) --target fuzz_all
	@FUZZ_BUILD_DIR=$(FUZZ_BUILD_DIR) FUZZ_JOBS=$(FUZZ_JOBS) scripts/fuzz $(FUZZ_SECONDS) $(FUZZ_TARGETS)

install: build
	@cmake --install $(BUILD_DIR) --prefix $(or $(PREFIX),/usr/local)

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log $(FUZZ_BUILD_DIR) $(FUZZ_BUILD_DIR).configure.log out
