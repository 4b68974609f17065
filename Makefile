# The front door. `make demo` and `make test` are the two README commands; everything else helps.
# Each target installs missing Debian packages first, so a fresh Debian 12 machine needs nothing else.

JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
RELEASE := build/release
ASAN    := build/asan
FUZZ    := build/fuzz
WASM    := build/wasm
PAGE    := out/page
FUZZ_SECONDS ?= 60
GMI     := $(RELEASE)/apps/gmi/gmi
CMAKE_GEN := $(shell command -v ninja >/dev/null 2>&1 && echo "-G Ninja")

.PHONY: all deps release asan wasm page demo test test-release test-asan bench experiments fuzz fuzz-build format clean serve install

all: release

deps:
	@bash scripts/install-deps.sh

# The unit tests run in the sanitizer tree (below); the Release tree builds the product and runs
# the tests of what it ships: the CLI, the page, Python, the glTF clients and the allocation
# counts (GMI_UNIT_TESTS, cmake/GmiModule.cmake). Compiling the unit tests a second time, with GCC
# at -O3, was about 290 s of CPU of a fresh make test (docs/results.md, "Build and test time").
$(RELEASE)/CMakeCache.txt: | deps
	cmake -S . -B $(RELEASE) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=Release -DGMI_UNIT_TESTS=OFF

# clang, and its sanitizer and libFuzzer runtimes (which clang only recommends).
CLANG_PKGS := clang libclang-rt-14-dev

# The sanitizer tree is built with clang: about 30% less compile time than GCC on the Eigen-heavy
# sources under ASan+UBSan (geostat's first batch 48 s against 73), the same tests passing.
$(ASAN)/CMakeCache.txt: | deps
	@bash scripts/install-deps.sh $(CLANG_PKGS)
	cmake -S . -B $(ASAN) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=Debug -DGMI_SANITIZE=ON -DGMI_BUILD_BENCH=OFF \
	  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang

# libFuzzer harnesses (fuzz/): a separate clang build, not part of 'make test' (which replays the
# committed corpus tests/data/fuzz through the ordinary test binaries).
$(FUZZ)/CMakeCache.txt: | deps
	@bash scripts/install-deps.sh $(CLANG_PKGS)
	cmake -S . -B $(FUZZ) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DGMI_FUZZ=ON -DGMI_BUILD_TESTS=OFF -DGMI_BUILD_BENCH=OFF

# gmi's runtime in WebAssembly for the page (web/wasm): its own emscripten tree. Debian's package
# ships its system libraries prebuilt (a frozen cache), so nothing is compiled on first use.
# Emscripten's JavaScript tools need Debian's node modules (acorn), which a node installed from
# elsewhere does not look for.
EMENV := NODE_PATH=/usr/share/nodejs$${NODE_PATH:+:$$NODE_PATH}
$(WASM)/CMakeCache.txt: | deps
	$(EMENV) emcmake cmake -S . -B $(WASM) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=Release

wasm: deps $(WASM)/CMakeCache.txt
	$(EMENV) cmake --build $(WASM) -j $(JOBS)

# The Release tree copies the WebAssembly runtime into its page (web/CMakeLists.txt).
release: deps wasm $(RELEASE)/CMakeCache.txt
	cmake --build $(RELEASE) -j $(JOBS)

asan: deps $(ASAN)/CMakeCache.txt
	cmake --build $(ASAN) -j $(JOBS)

demo: release
	$(GMI) demo

# The page of gmi serve on the demo family at N = 69 (generated and built once into out/serve, about
# half a minute), on http://127.0.0.1:$(PORT)/ until Ctrl-C.
PORT ?= 8080
SERVE := out/serve
$(SERVE)/reach.gmi: | release
	$(GMI) generate reach --samples 69 -q -o $(SERVE)/fam
	$(GMI) build $(SERVE)/fam/reach.toml -o $@ -q

serve: release $(SERVE)/reach.gmi
	$(GMI) serve $(SERVE)/reach.gmi --port $(PORT)

# The page without a server: out/page/ (the page, its WebAssembly runtime, three.js, and the demo
# model of make serve at api/model.gmi with its character at api/character.glb), for any static
# file server, e.g.
#   make page && python3 -m http.server -d out/page 8000
page: release $(SERVE)/reach.gmi
	rm -rf $(PAGE).tmp
	mkdir -p $(PAGE).tmp/api
	cp -R $(RELEASE)/page/. $(PAGE).tmp/
	cp $(SERVE)/reach.gmi $(PAGE).tmp/api/model.gmi
	$(GMI) character $(SERVE)/reach.gmi -o $(PAGE).tmp/api/character.glb
	rm -rf $(PAGE)
	mv $(PAGE).tmp $(PAGE)
	@echo "gmi: the page is in $(PAGE)/ (serve it with any static file server)"

test-release: release
	ctest --test-dir $(RELEASE) --output-on-failure -j $(JOBS)

test-asan: asan
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN) --output-on-failure -j $(JOBS) -LE slow

# Both trees build side by side (each -j$(JOBS)): one tree's serial stretches (configuring, the
# precompiled header, a module's last object before its dependents, the final links) leave a core
# idle that the other tree's compiles fill. Then the Release tests, then the sanitizer tests.
test:
	$(MAKE) --no-print-directory -j2 release asan
	$(MAKE) --no-print-directory test-release test-asan

fuzz-build: deps $(FUZZ)/CMakeCache.txt
	cmake --build $(FUZZ) -j $(JOBS) --target fuzz_bvh fuzz_manifest fuzz_model fuzz_csv fuzz_gltf

# Runs each harness FUZZ_SECONDS (default 60); crashes land in build/fuzz/crashes/<reader>/.
fuzz: fuzz-build
	bash fuzz/run.sh $(FUZZ) $(FUZZ_SECONDS)

# The CLI, libgmi.so (the C ABI), gmi/gmi.h, the CMake package and gmi.pc under PREFIX
# (docs/c-api.md): make install PREFIX=$$HOME/.local
PREFIX ?= /usr/local
install: release
	cmake --install $(RELEASE) --prefix $(PREFIX)

# The benchmark programs are outside the default build (bench/CMakeLists.txt).
bench: release
	cmake --build $(RELEASE) -j $(JOBS) --target benches
	bash bench/run.sh $(RELEASE)

# The experiment programs: built here only, never run (experiments/README.md says how to run each).
experiments: release
	cmake --build $(RELEASE) -j $(JOBS) --target experiments

format:
	find include src apps tests bench experiments -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf build
