# rtsim top-level Makefile.
#   make deps   install the Debian packages that are missing (apt-get, as root)
#   make build  C model, BVH builder, tests and Verilated units into build/
#   make run    deps + build + a short self-check + rtsim on the Cornell box (out/cornell)
#   make test   deps + build + every test suite; ends with "N passed, N failed"
#   make bench  C-model and Verilated throughput, BVH build speed, traversal cost per scheme,
#               the frame on both engines, the execution schemes (BENCH_QUICK=1: tiny inputs)
#   make area   yosys synthesis of each unit, cell and flip-flop counts (AREA_UNITS=...)
#   make lint   Verilator -Wall lint of every unit (make test runs it first)
#   make calibrate-cpu  the control CPU's cost per firmware kernel, under qemu-riscv32
#   make clean  remove build/ and out/

SHELL := /bin/bash
BUILD := build
# SystemC's banner stays out of rtsim's and the tests' output.
export SYSTEMC_DISABLE_COPYRIGHT_MESSAGE := 1
ROOT  := $(abspath .)

# Everything rtsim builds with or will build with, as Debian package names.
DEB_PACKAGES := build-essential pkg-config verilator yosys libsystemc-dev \
                libopenimageio-dev libassimp-dev libcjson-dev clang \
                gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf \
                gnuplot-nox chromium openimageio-tools slurm-wlm munge qemu-user

CC     := gcc
CXX    := g++
# Bit-exact arithmetic: no contraction into FMA, never -ffast-math.
CFLAGS := -std=c11 -O2 -Wall -Wextra -Werror -ffp-contract=off \
          -Irtl_model/cmodel -I$(BUILD)/gen -Itests/common -Ifirmware/bvh
LDLIBS := -lm
CXXFLAGS := -std=c++17 -O2 -Wall -Wextra -Werror -Isim/mem -Itests/sim

JOBS      ?= $(shell nproc 2>/dev/null || echo 2)
VERILATOR := verilator
# The C++ of a Verilated model is compiled by Verilator's generated makefile,
# whose OPT_FAST (the per-cycle code) defaults to -Os; -O2 gives faster
# per-cycle code (docs/benchmarks.md has the measured ratios of these flags).
# The unit testbenches pass it through -MAKEFLAGS, so keep it one word for
# them; the accelerator library (rtsim, the platform test) takes any flags,
# and ACCEL_LIB_OPT adds its own: no control-flow protection instrumentation
# (Debian's gcc enables -fcf-protection by default; it costs time per cycle).
ACCEL_OPT ?= -O2
ACCEL_LIB_OPT ?= $(ACCEL_OPT) -fcf-protection=none
VFLAGS    := --cc --exe --build -Wall --assert +define+RT_ASSERTIONS -O3 --x-assign fast --x-initial fast -MAKEFLAGS OPT_FAST=$(ACCEL_OPT) \
             rtl_model/rtl/lint_waivers.vlt -f rtl_model/rtl/rt_files.f
VCFLAGS   := -I$(ROOT)/tests/common -I$(ROOT)/rtl_model/cmodel -I$(ROOT)/$(BUILD)/gen -I$(ROOT)/tests/rtl \
             -I$(ROOT)/firmware/bvh -I$(ROOT)/firmware/hal \
             -O2 -Wall -Wextra -Werror -ffp-contract=off

# The flags of the Verilated builds, one line (STAMP_TEXT) in a file that
# changes only when a flag does (make ACCEL_OPT=-O3, ACCEL_VFLAGS=...): the
# Verilated builds depend on it and start from an empty directory, so a new
# flag rebuilds them (make itself tracks files, not flags). One stamp for
# the testbenches, one for rtsim's accelerator library (and the RTL cache's
# builds, which repeat its flags).
VL_FLAGS_STAMP := $(BUILD)/vl/flags
ACCEL_FLAGS_STAMP := $(BUILD)/vl/accel_flags
$(VL_FLAGS_STAMP): STAMP_TEXT = $(VFLAGS) $(VCFLAGS)
$(ACCEL_FLAGS_STAMP): STAMP_TEXT = $(ACCEL_VFLAGS) | $(ACCEL_PARAMS) | $(ACCEL_LIB_OPT)
# The source tree rtsim is built from: its commit (git describe), +dirty when
# the tree differs from it, "unknown" outside a git checkout; rtsim --version
# and config.json name it (a stamp as above, so a new commit recompiles one file).
SOURCE_ID := $(shell git -C $(ROOT) describe --always --dirty=+dirty 2>/dev/null || echo unknown)
SOURCE_STAMP := $(BUILD)/source_id
$(SOURCE_STAMP): STAMP_TEXT = $(SOURCE_ID)
$(VL_FLAGS_STAMP) $(ACCEL_FLAGS_STAMP) $(SOURCE_STAMP): FORCE
	@mkdir -p $(@D)
	@printf '%s\n' '$(STAMP_TEXT)' > $@.new; \
	if cmp -s $@.new $@; then rm -f $@.new; else mv $@.new $@; fi
FORCE:
RTL_SRC   := $(wildcard rtl_model/rtl/*.sv) rtl_model/rtl/rt_files.f rtl_model/rtl/lint_waivers.vlt

# The path tracer's sampling, light and material library (firmware/render).
PT_MATH_SRC := firmware/render/rt_sample.c firmware/render/rt_light.c firmware/render/rt_bsdf.c
CMODEL_SRC := rtl_model/cmodel/rt_fp.c rtl_model/cmodel/rt_isect.c rtl_model/cmodel/rt_trav.c \
              rtl_model/cmodel/rt_exec.c
FIRMWARE_SRC := firmware/bvh/rt_bvh_build.c
TESTLIB_SRC := tests/common/rt_testgen.c tests/common/rt_scenes.c
CMODEL_LIB := $(BUILD)/librtcm.a

# Verilated testbenches: unit -> testbench source and defines.
FP_UNITS   := add mul div det2 cmp
UNIT_TBS   := $(foreach u,$(FP_UNITS),$(BUILD)/tb_fp_$(u)) $(BUILD)/tb_box_unit $(BUILD)/tb_tri_unit \
              $(BUILD)/tb_ray_setup $(BUILD)/tb_trav_core $(BUILD)/tb_trav_core_ungated $(BUILD)/tb_trav_core_units \
              $(BUILD)/tb_trav_core_simd \
              $(BUILD)/tb_packet_core \
              $(BUILD)/tb_trav_latency \
              $(BUILD)/tb_accel
C_TESTS    := $(BUILD)/test_exec $(BUILD)/test_fp_ieee $(BUILD)/test_isect $(BUILD)/test_isect_fast $(BUILD)/test_bvh_build \
              $(BUILD)/test_trav $(BUILD)/test_pt_math
BENCHES    := $(BUILD)/bench_cmodel $(BUILD)/bench_bvh $(BUILD)/bench_trav
SIM_TESTS  := $(BUILD)/test_mem_model $(BUILD)/test_platform $(BUILD)/test_cli $(BUILD)/test_image \
              $(BUILD)/test_scene $(BUILD)/test_spd $(BUILD)/test_render $(BUILD)/test_dump

.PHONY: all deps build run test bench area calibrate-cpu clean lint asan-build fuzz FORCE
all: build

deps:
	@missing=""; \
	for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "deps: all $(words $(DEB_PACKAGES)) Debian packages present"; exit 0; fi; \
	if [ "$$(id -u)" != 0 ]; then \
	  echo "deps: missing Debian packages:$$missing"; \
	  echo "deps: as root, run: apt-get update && apt-get install -y$$missing"; \
	  exit 1; \
	fi; \
	echo "deps: installing$$missing"; \
	apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $$missing

# The codes software shares with the accelerator, written from the RTL's
# package (rtl_model/rt_pkg_codes.awk says what each item becomes); every C
# and C++ build includes it from $(BUILD)/gen.
CODES_H := $(BUILD)/gen/rt_pkg_codes.h
$(CODES_H): rtl_model/rtl/rt_pkg.sv rtl_model/rt_pkg_codes.awk
	@mkdir -p $(@D)
	awk -f rtl_model/rt_pkg_codes.awk $< > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; exit 1; }

build: $(CODES_H) $(CMODEL_LIB) $(C_TESTS) $(UNIT_TBS) $(BENCHES) $(SIM_TESTS) $(BUILD)/rtsim $(BUILD)/spd_gen

# The Verilated accelerator top as a library, shared by the platform test and
# rtsim, and Verilator's runtime. -fno-split keeps each slot's state machine
# one block of C++; --output-split 0 puts the model in one C++ file, so the
# compiler inlines its functions into the scheduler (one compile job instead
# of several); -fno-dfg skips Verilator's data-flow graph pass and -fno-table
# its case-to-table conversion. Each makes the frame faster
# (docs/benchmarks.md).
VL_ROOT   := $(shell $(VERILATOR) --getenv VERILATOR_ROOT 2>/dev/null)
VL_INC    := $(VL_ROOT)/include
ACCEL_DIR := $(BUILD)/vl/accel_lib
ACCEL_LIB := $(ACCEL_DIR)/Vrt_accel__ALL.a
VL_DEFS   := -DVM_COVERAGE=0 -DVM_SC=0 -DVM_TRACE=1 -DVM_TRACE_FST=1 -DVM_TRACE_VCD=0
# ACCEL_SLOT_STATS=1 builds the core's slot-cycle counters into rtsim's
# accelerator (slots.* in stats.txt); they slow the frame's simulation
# (docs/benchmarks.md), so the default build leaves them out (the
# testbenches build and test them; docs/execution-schemes.md).
ACCEL_SLOT_STATS ?= 0
ACCEL_VFLAGS ?= -O3 -fno-split --output-split 0 --output-split-cfuncs 0 -fno-dfg -fno-table \
                --x-assign fast --x-initial fast --trace-fst
# The parameters of rtsim's linked accelerator (rt_accel.sv's names); any
# other set is built on demand into the RTL cache (rt_rtl_cache.h), with the
# same flags.
ACCEL_PARAMS := NumSlots=16 StackDepth=8 PacketSlots=2 BoxLanes=1 TriLanes=1 BoxUnits=1 TriUnits=1 SlotStats=$(ACCEL_SLOT_STATS)
ACCEL_PARAM_DEFS := $(addprefix -DRT_RTL_,$(ACCEL_PARAMS))
$(ACCEL_LIB): $(RTL_SRC) $(ACCEL_FLAGS_STAMP)
	@rm -rf $(ACCEL_DIR)
	$(VERILATOR) --cc -Wall $(ACCEL_VFLAGS) $(addprefix -G,$(ACCEL_PARAMS)) \
	  rtl_model/rtl/lint_waivers.vlt -f rtl_model/rtl/rt_files.f --top-module rt_accel \
	  -Mdir $(ACCEL_DIR) > $(BUILD)/vl_accel_lib.log 2>&1 || \
	  { cat $(BUILD)/vl_accel_lib.log; exit 1; }
	$(MAKE) --no-print-directory -C $(ACCEL_DIR) -f Vrt_accel.mk OPT_FAST="$(ACCEL_LIB_OPT)" \
	  Vrt_accel__ALL.a >> $(BUILD)/vl_accel_lib.log 2>&1 || \
	  { cat $(BUILD)/vl_accel_lib.log; exit 1; }
$(BUILD)/obj/verilated.o: $(VL_INC)/verilated.cpp
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 $(VL_DEFS) -I$(VL_INC) -I$(VL_INC)/vltstd -c $< -o $@
$(BUILD)/obj/verilated_threads.o: $(VL_INC)/verilated_threads.cpp
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 $(VL_DEFS) -I$(VL_INC) -I$(VL_INC)/vltstd -c $< -o $@
$(BUILD)/obj/verilated_fst_c.o: $(VL_INC)/verilated_fst_c.cpp
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 $(VL_DEFS) -I$(VL_INC) -I$(VL_INC)/vltstd -c $< -o $@
VL_RUNTIME := $(BUILD)/obj/verilated.o $(BUILD)/obj/verilated_threads.o $(BUILD)/obj/verilated_fst_c.o

# Platform C++ (SystemC, OpenImageIO, cJSON, assimp), one object per source.
OIIO_CFLAGS := $(shell pkg-config --cflags OpenImageIO 2>/dev/null)
OIIO_LIBS   := $(shell pkg-config --libs OpenImageIO 2>/dev/null)
SIM_CXXFLAGS := -std=c++17 -O2 -Wall -Wextra -Werror $(VL_DEFS) \
                -Isim/platform -Isim/mem -Isim/cli -Isim/scene -Isim/image -Isim/io -Isim/report \
                -Ifirmware/hal -Ifirmware/bvh -Ifirmware/render -Itests/sim -Itests/common \
                -Irtl_model/cmodel -I$(BUILD)/gen -I$(ACCEL_DIR) -isystem $(VL_INC) -isystem $(VL_INC)/vltstd \
                $(OIIO_CFLAGS)
SIM_HDRS := $(wildcard sim/*/*.h firmware/*/*.h rtl_model/cmodel/*.h) $(CODES_H)
$(BUILD)/simobj/%.o: %.cpp $(SIM_HDRS) $(ACCEL_LIB)
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) -c $< -o $@
# The glue of the linked accelerator, told its parameters; the RTL cache,
# told where the sources are and how the linked one was built.
$(BUILD)/simobj/sim/platform/rt_rtl_model.o: SIM_CXXFLAGS += $(ACCEL_PARAM_DEFS)
$(BUILD)/simobj/sim/platform/rt_rtl_model.o $(BUILD)/simobj/sim/platform/rt_rtl_cache.o: $(ACCEL_FLAGS_STAMP)
$(BUILD)/simobj/sim/cli/rt_cli.o: SIM_CXXFLAGS += -DRTSIM_SOURCE_ID='"$(SOURCE_ID)"'
$(BUILD)/simobj/sim/cli/rt_cli.o: $(SOURCE_STAMP)
$(BUILD)/simobj/sim/platform/rt_rtl_cache.o: SIM_CXXFLAGS += -DRTSIM_SOURCE_DIR='"$(CURDIR)"' \
  -DRTSIM_ACCEL_VFLAGS='"$(ACCEL_VFLAGS)"' -DRTSIM_ACCEL_OPT='"$(ACCEL_LIB_OPT)"'
PLATFORM_OBJ := $(addprefix $(BUILD)/simobj/,sim/platform/rt_platform.o sim/platform/rt_rtl_model.o \
                sim/platform/rt_golden.o \
                sim/mem/rt_mem_model.o)
SIM_LIBS := $(ACCEL_LIB) -lsystemc -lpthread -lz

# Host builds of the firmware for the platform (the HAL is the platform's).
FW_SRC := firmware/hal/rt_launch.c firmware/render/rt_render.c $(PT_MATH_SRC)
$(BUILD)/fwobj/%.o: %.c $(wildcard firmware/*/*.h tests/sim/*.h rtl_model/cmodel/*.h) $(CODES_H)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Ifirmware/hal -Ifirmware/render -Itests/sim -c $< -o $@
$(BUILD)/libfw.a: $(patsubst %.c,$(BUILD)/fwobj/%.o,$(FW_SRC))
	ar rcs $@ $^
$(BUILD)/libfw_test.a: $(BUILD)/fwobj/tests/sim/fw_launch.o
	ar rcs $@ $^

$(BUILD)/test_platform: $(BUILD)/simobj/tests/sim/test_platform.o $(PLATFORM_OBJ) \
                        $(BUILD)/libfw_test.a $(BUILD)/libfw.a $(CMODEL_LIB) $(VL_RUNTIME)
	$(CXX) $(filter %.o,$^) $(BUILD)/libfw_test.a $(BUILD)/libfw.a $(CMODEL_LIB) $(SIM_LIBS) -o $@

# The rtsim command.
RTSIM_OBJ := $(BUILD)/simobj/sim/rtsim_main.o $(PLATFORM_OBJ) $(BUILD)/simobj/sim/platform/rt_rtl_cache.o \
             $(patsubst %.cpp,$(BUILD)/simobj/%.o,$(wildcard sim/cli/*.cpp sim/scene/*.cpp sim/image/*.cpp sim/io/*.cpp sim/report/*.cpp))
$(BUILD)/rtsim: $(RTSIM_OBJ) $(BUILD)/libfw.a $(CMODEL_LIB) $(VL_RUNTIME)
	$(CXX) $(filter %.o,$^) $(BUILD)/libfw.a $(CMODEL_LIB) $(SIM_LIBS) -lcjson -lassimp \
	  $(OIIO_LIBS) -ldl -o $@

# Bounded reads of every input file and checked writes of every output file.
IO_SRC := $(wildcard sim/io/*.cpp)
IO_DEPS := $(IO_SRC) $(wildcard sim/io/*.h)

# The rtsim command line, parameters, presets and statistics (no SystemC).
# (rtsim sweep draws its plots with report.html's gnuplot runner)
CLI_SRC := $(wildcard sim/cli/*.cpp) sim/report/rt_report.cpp
# (the name-to-code tables, rt_codes.cpp, read the C model's, the HAL's and the firmware's codes)
CLI_INC := -Isim/cli -Isim/io -Isim/report -Irtl_model/cmodel -I$(BUILD)/gen -Ifirmware/hal -Ifirmware/render
$(BUILD)/test_cli: tests/sim/test_cli.cpp $(CLI_SRC) $(wildcard sim/cli/*.h) sim/report/rt_report.h $(IO_DEPS) \
                   $(wildcard rtl_model/cmodel/*.h firmware/hal/*.h firmware/render/*.h) $(CMODEL_LIB)
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 -Wall -Wextra -Werror $(CLI_INC) $(CLI_SRC) $(IO_SRC) tests/sim/test_cli.cpp \
	  $(CMODEL_LIB) -lcjson -o $@

# The scene loader (cJSON, assimp).
$(BUILD)/test_scene: tests/sim/test_scene.cpp tests/sim/sim_check.h $(wildcard sim/scene/*.cpp sim/scene/*.h) \
                     $(IO_DEPS)
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 -Wall -Wextra -Werror -Isim/scene -Isim/io -Itests/sim $(wildcard sim/scene/*.cpp) \
	  $(IO_SRC) tests/sim/test_scene.cpp -lcjson -lassimp -o $@

# rtsim's hit and geometry dumps against the scene loader, the BVH builder
# and the C model (suite rtsim-dumps).
$(BUILD)/test_dump: tests/sim/test_dump.cpp tests/sim/sim_check.h sim/report/rt_hit_dump.h \
                    $(wildcard sim/scene/*.cpp sim/scene/*.h) $(IO_DEPS) $(CMODEL_LIB)
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 -Wall -Wextra -Werror -Isim/scene -Isim/io -Isim/report -Itests/sim -Irtl_model/cmodel \
	  -I$(BUILD)/gen -Ifirmware/bvh $(wildcard sim/scene/*.cpp) $(IO_SRC) tests/sim/test_dump.cpp $(CMODEL_LIB) -lcjson -lassimp \
	  -lm -o $@

# Haines' Standard Procedural Databases as scenes (scenes/spd/), and its test,
# which runs it and loads what it writes.
$(BUILD)/spd_gen: scenes/spd/spd_gen.c
	@mkdir -p $(@D)
	$(CC) -std=c11 -O2 -Wall -Wextra -Werror -ffp-contract=off $< -lm -o $@
$(BUILD)/test_spd: tests/sim/test_spd.cpp tests/sim/sim_check.h $(wildcard sim/scene/*.cpp sim/scene/*.h) \
                   $(IO_DEPS)
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 -Wall -Wextra -Werror -Isim/scene -Isim/io -Itests/sim $(wildcard sim/scene/*.cpp) \
	  $(IO_SRC) tests/sim/test_spd.cpp -lcjson -lassimp -o $@

# Image output through OpenImageIO.
$(BUILD)/test_image: tests/sim/test_image.cpp tests/sim/sim_check.h sim/image/rt_image.cpp sim/image/rt_image.h \
                     $(IO_DEPS)
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 -Wall -Wextra -Werror -Isim/image -Isim/io -Itests/sim $(OIIO_CFLAGS) tests/sim/test_image.cpp \
	  sim/image/rt_image.cpp $(IO_SRC) $(OIIO_LIBS) -o $@

# Physically based tests of the path tracer, through rtsim (OpenImageIO reads the images).
$(BUILD)/test_render: tests/sim/test_render.cpp tests/sim/sim_check.h sim/image/rt_image.cpp sim/image/rt_image.h \
                      $(IO_DEPS)
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 -Wall -Wextra -Werror -Isim/image -Isim/io -Itests/sim $(OIIO_CFLAGS) $< \
	  sim/image/rt_image.cpp $(IO_SRC) $(OIIO_LIBS) -pthread -o $@

# Platform pieces without SystemC: the cache and DRAM timing model.
$(BUILD)/test_mem_model: tests/sim/test_mem_model.cpp tests/sim/sim_check.h sim/mem/rt_mem_model.cpp sim/mem/rt_mem_model.h
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) tests/sim/test_mem_model.cpp sim/mem/rt_mem_model.cpp -o $@

$(BUILD)/obj/%.o: rtl_model/cmodel/%.c rtl_model/cmodel/*.h $(CODES_H)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/obj/%.o: tests/common/%.c tests/common/*.h rtl_model/cmodel/*.h firmware/bvh/*.h $(CODES_H)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/obj/%.o: firmware/bvh/%.c firmware/bvh/*.h rtl_model/cmodel/*.h $(CODES_H)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c $< -o $@

# The C model, the BVH builder and the test library in one archive.
$(CMODEL_LIB): $(patsubst %.c,$(BUILD)/obj/%.o,$(notdir $(CMODEL_SRC) $(FIRMWARE_SRC) $(TESTLIB_SRC)))
	ar rcs $@ $^

$(BUILD)/%: tests/cmodel/%.c $(CMODEL_LIB)
	$(CC) $(CFLAGS) $< $(CMODEL_LIB) $(LDLIBS) -o $@

# The path tracer's sampling, light and material library, host-built.
$(BUILD)/test_pt_math: tests/firmware/test_pt_math.c $(PT_MATH_SRC) $(wildcard firmware/render/rt_*.h) $(CODES_H)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Ifirmware/render $< $(PT_MATH_SRC) $(LDLIBS) -o $@

# The sanitizers suite's programs (tests/check_sanitizers.sh): the C-model,
# BVH-builder, path-tracer, CLI, scene and image tests and the fuzz corpus
# runner, under AddressSanitizer and UndefinedBehaviorSanitizer, one object
# per source in build/asan/obj/ (header dependencies by -MMD).
ASAN       := $(BUILD)/asan
ASAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -g -O1
ASAN_CFLAGS := $(filter-out -O2,$(CFLAGS)) $(ASAN_FLAGS) -Ifirmware/render -MMD -MP
ASAN_CXXFLAGS := -std=c++17 $(ASAN_FLAGS) -Wall -Wextra -Werror -MMD -MP $(CLI_INC) -Isim/scene \
                 -Isim/image -Itests/sim $(OIIO_CFLAGS)
$(ASAN)/obj/%.c.o: %.c | $(CODES_H)
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFLAGS) -c $< -o $@
$(ASAN)/obj/%.cpp.o: %.cpp | $(CODES_H)
	@mkdir -p $(@D)
	$(CXX) $(ASAN_CXXFLAGS) -c $< -o $@
asan_obj = $(patsubst %,$(ASAN)/obj/%.o,$(1))
ASAN_CMODEL := $(call asan_obj,$(CMODEL_SRC) $(FIRMWARE_SRC) $(TESTLIB_SRC))
ASAN_SCENE  := $(call asan_obj,$(wildcard sim/scene/*.cpp) $(IO_SRC))
ASAN_C_TESTS := $(addprefix $(ASAN)/,test_isect test_bvh_build test_trav test_exec)
$(ASAN_C_TESTS): $(ASAN)/%: $(ASAN)/obj/tests/cmodel/%.c.o $(ASAN_CMODEL)
	$(CC) $(ASAN_FLAGS) $^ $(LDLIBS) -o $@
$(ASAN)/test_pt_math: $(call asan_obj,tests/firmware/test_pt_math.c $(PT_MATH_SRC))
	$(CC) $(ASAN_FLAGS) $^ $(LDLIBS) -o $@
$(ASAN)/test_cli: $(call asan_obj,tests/sim/test_cli.cpp $(CLI_SRC) $(IO_SRC))
	$(CXX) $(ASAN_FLAGS) $^ -lcjson -o $@
$(ASAN)/test_cli: $(ASAN_CMODEL)
$(ASAN)/test_scene: $(call asan_obj,tests/sim/test_scene.cpp) $(ASAN_SCENE)
	$(CXX) $(ASAN_FLAGS) $^ -lcjson -lassimp -o $@
$(ASAN)/test_image: $(call asan_obj,tests/sim/test_image.cpp sim/image/rt_image.cpp $(IO_SRC))
	$(CXX) $(ASAN_FLAGS) $^ $(OIIO_LIBS) -o $@
$(ASAN)/fuzz_corpus: $(call asan_obj,tests/fuzz/fuzz_scene.cpp tests/fuzz/fuzz_main.cpp) $(ASAN_SCENE)
	$(CXX) $(ASAN_FLAGS) $^ -lcjson -lassimp -o $@
ASAN_PROGS := $(ASAN_C_TESTS) $(addprefix $(ASAN)/,test_pt_math test_cli test_scene test_image fuzz_corpus)
asan-build: $(ASAN_PROGS)
-include $(shell find $(ASAN)/obj -name '*.d' 2>/dev/null)

# One Verilator build per unit; the testbench links the C model.
$(BUILD)/tb_fp_%: tests/rtl/tb_fp_units.cpp tests/rtl/tb_pipe.h $(RTL_SRC) $(CMODEL_LIB) $(VL_FLAGS_STAMP)
	@rm -rf $(BUILD)/vl/rt_fp_$*
	$(VERILATOR) $(VFLAGS) --top-module rt_fp_$* -Mdir $(BUILD)/vl/rt_fp_$* \
	  $(ROOT)/$< -CFLAGS "$(VCFLAGS) -DTB_UNIT_$(shell echo $* | tr a-z A-Z)" \
	  -LDFLAGS "$(ROOT)/$(CMODEL_LIB)" -o tb > $(BUILD)/vl_rt_fp_$*.log 2>&1 || \
	  { cat $(BUILD)/vl_rt_fp_$*.log; exit 1; }
	cp $(BUILD)/vl/rt_fp_$*/tb $@

# Testbench tests/rtl/tb_X.cpp drives the unit rt_X.
$(BUILD)/tb_%: tests/rtl/tb_%.cpp tests/rtl/tb_pipe.h tests/rtl/tb_mem.h tests/rtl/tb_core.h $(RTL_SRC) $(CMODEL_LIB) $(VL_FLAGS_STAMP)
	@rm -rf $(BUILD)/vl/rt_$*
	$(VERILATOR) $(VFLAGS) --top-module rt_$* -Mdir $(BUILD)/vl/rt_$* \
	  $(ROOT)/$< -CFLAGS "$(VCFLAGS)" -LDFLAGS "$(ROOT)/$(CMODEL_LIB)" -o tb \
	  > $(BUILD)/vl_rt_$*.log 2>&1 || { cat $(BUILD)/vl_rt_$*.log; exit 1; }
	cp $(BUILD)/vl/rt_$*/tb $@

# The packet engine with 4 box lanes and 2 triangle lanes (rtsim's
# accelerator builds it with one of each).
$(BUILD)/tb_packet_core: tests/rtl/tb_packet_core.cpp tests/rtl/tb_mem.h $(RTL_SRC) $(CMODEL_LIB) $(VL_FLAGS_STAMP)
	@rm -rf $(BUILD)/vl/rt_packet_core
	$(VERILATOR) $(VFLAGS) --top-module rt_packet_core -GBoxLanes=4 -GTriLanes=2 -GNumPackets=2 \
	  -Mdir $(BUILD)/vl/rt_packet_core $(ROOT)/$< -CFLAGS "$(VCFLAGS)" -LDFLAGS "$(ROOT)/$(CMODEL_LIB)" -o tb \
	  > $(BUILD)/vl_rt_packet_core.log 2>&1 || { cat $(BUILD)/vl_rt_packet_core.log; exit 1; }
	cp $(BUILD)/vl/rt_packet_core/tb $@

# Variants of the traversal core's testbench, each a build of rt_trav_core
# with other parameters: $(call tb_core_variant,NAME,VERILATOR PARAMETERS,EXTRA CFLAGS)
TB_CORE_DEPS := tests/rtl/tb_trav_core.cpp tests/rtl/tb_pipe.h tests/rtl/tb_mem.h tests/rtl/tb_core.h $(RTL_SRC) \
                $(CMODEL_LIB) $(VL_FLAGS_STAMP)
define tb_core_variant
	@rm -rf $(BUILD)/vl/rt_trav_core_$(1)
	$(VERILATOR) $(VFLAGS) --top-module rt_trav_core $(2) -Mdir $(BUILD)/vl/rt_trav_core_$(1) \
	  $(ROOT)/$< -CFLAGS "$(VCFLAGS) $(3)" -LDFLAGS "$(ROOT)/$(CMODEL_LIB)" -o tb \
	  > $(BUILD)/vl_rt_trav_core_$(1).log 2>&1 || { cat $(BUILD)/vl_rt_trav_core_$(1).log; exit 1; }
	cp $(BUILD)/vl/rt_trav_core_$(1)/tb $@
endef

# The traversal core without clock gating, for tests/check_clock_gate.sh.
$(BUILD)/tb_trav_core_ungated: $(TB_CORE_DEPS)
	$(call tb_core_variant,ungated,-GClockGate=0,)

# The traversal core with 2 box units and 2 triangle units over its 4 slots
# (suite rtl-trav-units): the same results and counters as the C model.
$(BUILD)/tb_trav_core_units: $(TB_CORE_DEPS)
	$(call tb_core_variant,units,-GBoxUnits=2 -GTriUnits=2,)

# The traversal core with 16 slots (suite rtl-simd): simd:4, 8 and 16
# groups, several groups at once.
$(BUILD)/tb_trav_core_simd: $(TB_CORE_DEPS)
	$(call tb_core_variant,simd,-GNumSlots=16,-DTB_SLOTS=16)

# A testbench linked with the platform's memory timing model (the
# single-ray latencies, docs/timing.md): $(call vl_timed_tb,TOP,DIR).
TIMED_TB_DEPS := tests/rtl/tb_mem.h tests/rtl/tb_core.h tests/rtl/tb_latency.h sim/mem/rt_mem_model.cpp \
                 sim/mem/rt_mem_model.h $(RTL_SRC) $(CMODEL_LIB) $(VL_FLAGS_STAMP)
define vl_timed_tb
	@rm -rf $(BUILD)/vl/$(2)
	$(VERILATOR) $(VFLAGS) --top-module $(1) -Mdir $(BUILD)/vl/$(2) \
	  $(ROOT)/$< $(ROOT)/sim/mem/rt_mem_model.cpp -CFLAGS "$(VCFLAGS) -I$(ROOT)/sim/mem" \
	  -LDFLAGS "$(ROOT)/$(CMODEL_LIB)" -o tb > $(BUILD)/vl_$(2).log 2>&1 || \
	  { cat $(BUILD)/vl_$(2).log; exit 1; }
	cp $(BUILD)/vl/$(2)/tb $@
endef
# the traversal core behind the timed port; the accelerator top likewise
$(BUILD)/tb_trav_latency: tests/rtl/tb_trav_latency.cpp $(TIMED_TB_DEPS)
	$(call vl_timed_tb,rt_trav_core,rt_trav_latency)
$(BUILD)/tb_accel: tests/rtl/tb_accel.cpp $(TIMED_TB_DEPS)
	$(call vl_timed_tb,rt_accel,rt_accel)

# Verilator -Wall lint of every unit as a top (waivers: lint_waivers.vlt).
RTL_UNITS := $(foreach u,$(FP_UNITS),rt_fp_$(u)) rt_delay rt_valid_pipe rt_clk_gate rt_pipe_gate rt_rr_arb rt_step_sched rt_trav_stack rt_trav_trail rt_trav_climb rt_box_unit rt_tri_unit rt_ray_setup rt_trav_core rt_trav_packet rt_packet_core rt_accel
lint:
	@for top in $(RTL_UNITS); do \
	  $(VERILATOR) --lint-only -Wall +define+RT_ASSERTIONS rtl_model/rtl/lint_waivers.vlt -f rtl_model/rtl/rt_files.f \
	    --top-module $$top || exit 1; \
	done; echo "lint: $(words $(RTL_UNITS)) units clean under verilator -Wall"

# The suites `make test` runs: "name|command".
TEST_SUITES := \
  "rtl-cache|tests/sim/check_rtl_cache.sh" \
  "area|tests/check_area.sh" \
  "cmodel-fp-vs-host-ieee|$(BUILD)/test_fp_ieee 2000000" \
  "cmodel-isect|$(BUILD)/test_isect" \
  "cmodel-isect-fast|$(BUILD)/test_isect_fast" \
  "cmodel-bvh-build|$(BUILD)/test_bvh_build" \
  "cmodel-trav|$(BUILD)/test_trav" \
  "cmodel-exec|$(BUILD)/test_exec" \
  "firmware-rv32imf|tests/check_rv32.sh" \
  "cpu-calibration|tests/firmware/cpu/check_cpu_calibration.sh" \
  "calibrate-cpu|tests/firmware/cpu/check_calibrate.sh" \
  "firmware-pt-math|$(BUILD)/test_pt_math" \
  $(foreach u,$(FP_UNITS),"rtl-fp-$(u)|$(BUILD)/tb_fp_$(u) 2000000") \
  "rtl-box-unit|$(BUILD)/tb_box_unit 500000" \
  "rtl-tri-unit|$(BUILD)/tb_tri_unit 500000" \
  "rtl-ray-setup|$(BUILD)/tb_ray_setup 500000" \
  "rtl-trav-core|$(BUILD)/tb_trav_core 625" \
  "rtl-stencil|$(BUILD)/tb_trav_core 10000 stencil" \
  "rtl-trav-units|$(BUILD)/tb_trav_core_units 300" \
  "rtl-simd|$(BUILD)/tb_trav_core_simd 1300 simd" \
  "rtl-assertions|tests/rtl/check_assertions.sh" \
  "rtl-packet-core|$(BUILD)/tb_packet_core 400" \
  "rtl-packets|$(BUILD)/tb_packet_core 10082 long" \
  "rtl-clock-gate|tests/check_clock_gate.sh 300" \
  "rtl-trav-latency|$(BUILD)/tb_trav_latency 64" \
  "rtl-accel|$(BUILD)/tb_accel 300" \
  "regmap|tests/check_regmap.sh" \
  "codes|tests/check_codes.sh" \
  "sim-mem-model|$(BUILD)/test_mem_model --no-speed" \
  "sim-platform|tests/sim/check_platform.sh" \
  "sim-cli|$(BUILD)/test_cli sim/configs/presets.json" \
  "sim-image|$(BUILD)/test_image" \
  "sim-scene|$(BUILD)/test_scene" \
  "sanitizers|tests/check_sanitizers.sh" \
  "scenes-spd|$(BUILD)/test_spd $(BUILD)/spd_gen" \
  "rtsim-end-to-end|tests/sim/check_rtsim.sh" \
  "rtsim-sweep|tests/sim/check_sweep.sh" \
  "rtsim-slurm|tests/sim/check_slurm.sh" \
  "rtsim-report|tests/sim/check_report.sh" \
  "rtsim-dumps|tests/sim/check_dumps.sh" \
  "timing-goldens|tests/sim/check_timing_goldens.sh" \
  "bench|tests/check_bench.sh" \
  "render-physics|$(BUILD)/test_render"

# The self-check `make run` performs until the platform exists: a shorter
# pass of every RTL-vs-C-model suite.
RUN_SUITES := \
  $(foreach u,$(FP_UNITS),"rtl-fp-$(u)|$(BUILD)/tb_fp_$(u) 100000") \
  "rtl-box-unit|$(BUILD)/tb_box_unit 20000" \
  "rtl-tri-unit|$(BUILD)/tb_tri_unit 20000" \
  "rtl-ray-setup|$(BUILD)/tb_ray_setup 20000" \
  "rtl-trav-core|$(BUILD)/tb_trav_core 60" \
  "rtl-accel|$(BUILD)/tb_accel 40"

test: deps
	@$(MAKE) --no-print-directory lint
	@$(MAKE) --no-print-directory -j$(JOBS) build
	@tests/run_suites.sh $(TEST_SUITES)

run: deps
	@$(MAKE) --no-print-directory -j$(JOBS) build
	@echo "rtsim self-check: RTL units and the traversal core against the bit-exact C model"
	@tests/run_suites.sh $(RUN_SUITES)
	$(BUILD)/rtsim --scene scenes/cornell.json --out out/cornell

# make bench BENCH_QUICK=1: every part on a tiny input, once (suite bench).
bench: deps
	@$(MAKE) --no-print-directory -j$(JOBS) build
	@tests/bench.sh

# The scene-loader fuzzer (libFuzzer, clang) for FUZZ_SECONDS; crashing
# inputs go to tests/fuzz/corpus/, which the sanitizers suite replays.
FUZZ_SECONDS ?= 60
fuzz: deps
	@FUZZ_SECONDS=$(FUZZ_SECONDS) tests/fuzz/run_fuzz.sh

# yosys area of every unit by default; AREA_UNITS="rt_fp_cmp rt_trav_core:NumSlots=2"
# for others, AREA_BLACKBOX="rt_tri_unit ..." to leave modules out (tests/area.sh).
AREA_UNITS ?=
area: deps
	@tests/area.sh $(AREA_UNITS)

# The control CPU's cost table, sim/platform/rt_cpu_costs.h, measured under
# qemu-riscv32 on the firmware built for rv32imf (docs/timing.md); rebuild
# rtsim after it.
calibrate-cpu: deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(BUILD)/rtsim
	@tests/firmware/cpu/calibrate_cpu.sh

clean:
	rm -rf $(BUILD) out
