# snowdem -- 2D DEM numerical propagation saw test (C11 + OpenMP)
# ---- user block -------------------------------------------------------------
CC      ?= gcc
OPT     ?= -O3 -march=x86-64-v2
OPENMP  ?= 1
GSL_LIBS ?= -lgsl -lgslcblas
# ------------------------------------------------------------------------------
CSTD     = -std=c11 -D_POSIX_C_SOURCE=200809L
WARN     = -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter
XML_CFLAGS ?= $(shell pkg-config --cflags libxml-2.0 2>/dev/null || echo -I/usr/include/libxml2)
XML_LIBS   ?= -lxml2
CFLAGS  += $(CSTD) $(WARN) $(OPT) -g -ffp-contract=off -fno-math-errno -fno-trapping-math -fopenmp-simd -Isrc -I. $(XML_CFLAGS) -MMD -MP
LDLIBS  += -linih -ljansson $(XML_LIBS) $(GSL_LIBS) -lm
ifeq ($(OPENMP),1)
CFLAGS  += -fopenmp
LDFLAGS += -fopenmp
endif
ifeq ($(CC),gcc)
endif

LIB_SRC  = $(filter-out src/main.c,$(wildcard src/*.c src/*/*.c analysis/*.c))
LIB_OBJ  = $(LIB_SRC:%.c=build/%.o)
TEST_SRC = $(wildcard tests/test_*.c)
TEST_BIN = $(TEST_SRC:tests/%.c=build/tests/%)

.PHONY: all deps run test golden circles test-slurm test-paraview test-asan test-hard bench accuracy reproduce reproduce-quick advise-table fuzz clean
all: bin/pst

deps:
	@tools/deps.sh

# The pair kernels: GCC's sinking pass would put a broken pair's arithmetic
# under a branch that the vectoriser cannot turn back into selects (simd.h).
KERNEL_OBJ = build/src/bond/bond.o build/src/contact/contact.o
$(KERNEL_OBJ): CFLAGS += -fno-tree-sink

build/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

build/libsnowdem.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

bin/pst: build/src/main.o build/libsnowdem.a
	@mkdir -p bin
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

build/tests/%: tests/%.c tests/testutil.h tests/fsutil.h tests/child.h tests/golden.h build/libsnowdem.a
	@mkdir -p build/tests
	$(CC) $(CFLAGS) -Itests $(LDFLAGS) -o $@ $< build/libsnowdem.a $(LDLIBS) -lcmocka

# The fuzz harness's reader entry points, with every seed and crash input (fuzz/).
build/tests/test_fuzz_inputs: tests/test_fuzz_inputs.c fuzz/readers.c fuzz/readers.h tests/testutil.h tests/fsutil.h tests/child.h build/libsnowdem.a
	@mkdir -p build/tests
	$(CC) $(CFLAGS) -Itests $(LDFLAGS) -o $@ $< fuzz/readers.c build/libsnowdem.a $(LDLIBS) -lcmocka

# Call circles between object files (A -> B when A uses a symbol B defines).
circles: $(LIB_OBJ) build/src/main.o
	@tools/circles.sh $^

# The default scene's golden run (tests/golden.h): rerun it and rewrite
# tests/golden/default/, for a change that moves the outputs on purpose.
golden: deps bin/pst build/tests/golden_tool
	@build/tests/golden_tool

# The default scene, end to end: outputs and pictures in runs/default/.
run: deps bin/pst
	bin/pst run params/pst_default.ini --out runs/default

test: deps bin/pst $(TEST_BIN)
	@tests/run_tests.sh $(TEST_BIN)

# The emitted Slurm job arrays of a small sweep on a throwaway one-node Slurm
# cluster started and stopped here (tools/test_slurm.sh; root, ~10 s).
test-slurm: deps bin/pst
	@tools/test_slurm.sh

# A short run's grains.pvd and bonds.pvd opened with ParaView's own reader,
# every time step checked (tools/test_paraview.sh; installs Debian's paraview
# and python3-paraview, about 1 GB, 4.4 min here).
test-paraview: bin/pst
	@tools/deps.sh paraview
	@tools/test_paraview.sh

# Same tests built with address/undefined-behaviour sanitizers.
test-asan:
	$(MAKE) clean-build-asan
	$(MAKE) BUILD_ASAN=1 OPT="-O1 -fsanitize=address,undefined -fno-omit-frame-pointer" \
	        LDFLAGS="-fsanitize=address,undefined -fopenmp" test

# AFL++ campaigns on the file readers, FUZZ_SECONDS each (default 25: the
# smoke run, about 5 minutes with the build); tools/fuzz.sh, fuzz/README.md.
fuzz: bin/pst
	@tools/deps.sh fuzz
	@tools/fuzz.sh

bench: deps bin/pst
	@tools/bench.sh

# The hard cases of params/hard/ in full, with their energy-balance errors.
test-hard: deps bin/pst
	@tools/hard.sh

# Accuracy against cost (docs/ACCURACY.md): writes plots/accuracy_cost.{csv,png}.
accuracy: deps bin/pst
	@tools/accuracy.sh

# The paper's sweeps (params/sweeps/) and their figures in plots/repro/ (REPRODUCTION.md).
reproduce: deps bin/pst
	@tools/reproduce.sh
	@tools/advise_table.sh
	@tools/repro_report.sh

reproduce-quick: deps bin/pst
	@tools/reproduce.sh --quick
	@tools/repro_report.sh

# The fracture-arrest regime map behind `pst advise` (params/advise/arrest_table.csv,
# plots/advise/regime_map.png): 50 PSTs over density x thickness at psi = 0 and 23 deg.
advise-table: deps bin/pst
	@tools/advise_table.sh

clean:
	rm -rf build bin

clean-build-asan:
	rm -rf build bin

-include $(LIB_OBJ:.o=.d) build/src/main.d
