# hodge - Hodge decompositions of discrete forms on tetrahedral meshes.
#
#   make            build lib/libhodge.a and the commands in cmd/ (with
#                   links cmd/hodge-render, cmd/hodge-vtu-data to scripts/)
#   make check      the bats suite three times: on cmd/, on the minimal
#                   build in build/min/ (no hypre, PETSc, MPI), then on a
#                   build with AddressSanitizer, UBSan and LeakSanitizer in
#                   build/asan/ (both made here, beside the normal build);
#                   one closing line "N passed, N failed" for all, and it
#                   fails if any does
#   make check SANITIZE=1  the sanitized suite alone (MINIMAL=1: the
#                   minimal one; SANITIZE=0: the normal one)
#   make SANITIZE=1 only builds build/asan/ (lib/, cmd/ stay as they are);
#   make MINIMAL=1 only builds build/min/
#   make bench      benchmarks (not part of check)
#   make demo       the README's main job on a bundled mesh
#   make fuzz       libFuzzer targets in fuzz/ (clang), run each FUZZTIME s
#   make install PREFIX=/usr/local [DESTDIR=...]
#   make clean

PREFIX ?= /usr/local
BINDIR ?= $(PREFIX)/bin
LIBDIR ?= $(PREFIX)/lib
INCDIR ?= $(PREFIX)/include
MANDIR ?= $(PREFIX)/share/man

CC ?= cc
CFLAGS ?= -O2 -g
WARN = -Wall -Wextra -Wshadow -Wno-unused-parameter -Wno-missing-field-initializers
PKG_CONFIG ?= pkg-config

# SuiteSparse 5.x on Debian ships no .pc files: try pkg-config first,
# then the Debian include path.
SS_CFLAGS := $(shell $(PKG_CONFIG) --cflags cholmod 2>/dev/null || echo -I/usr/include/suitesparse)
SS_LIBS := $(shell $(PKG_CONFIG) --libs cholmod umfpack 2>/dev/null || echo -lumfpack -lcholmod -lsuitesparseconfig)
ARPACK_CFLAGS := $(shell $(PKG_CONFIG) --cflags arpack 2>/dev/null)
ARPACK_LIBS := $(shell $(PKG_CONFIG) --libs arpack 2>/dev/null || echo -larpack)
BLAS_LIBS := $(shell $(PKG_CONFIG) --libs lapack blas 2>/dev/null || echo -llapack -lblas)

# MINIMAL=1: the small dependency set alone (SuiteSparse, ARPACK-ng,
# OpenMP: no hypre, no PETSc, no MPI), in build/min/ (B); make check
# tests it too (tests/run -m), so that what the optional solvers leave
# out is seen to work without them.
ifeq ($(MINIMAL),1)
HYPRE := 0
PETSC := 0
B = build/min/
endif

# The AMG solver (hypre's BoomerAMG-CG, Debian libhypre-dev, which
# brings Open MPI; hypre ships no .pc file): built in when its header is
# there, as scripts/install-deps makes sure; make HYPRE=0 leaves it out.
# MPI starts only when an AMG solve runs (the large tet-graph systems,
# hodge(7) SOLVERS).  Switching it rebuilds everything (lib/.flags).
HYPRE ?= $(if $(wildcard /usr/include/hypre/HYPRE.h),1,0)
ifeq ($(HYPRE),1)
HYPRE_CFLAGS := -DHODGE_HYPRE -I/usr/include/hypre \
	$(shell $(PKG_CONFIG) --cflags mpi-c 2>/dev/null)
HYPRE_LIBS := -lHYPRE $(shell $(PKG_CONFIG) --libs mpi-c 2>/dev/null || echo -lmpi)
endif

# The PETSc solver (--solver petsc: CG with hypre's BoomerAMG through
# PETSc, distributed under mpirun; Debian libpetsc-real-dev, which
# scripts/install-deps installs): built when PETSc's pkg-config file or
# /usr/lib/petsc is there, make PETSC=0 leaves it out.  It is a plugin,
# lib/hodge-petsc.so, that the commands load only when they need it
# (solve/plugin.c): linked in, PETSc's hundred libraries cost every
# start of every command 0.09 s.  It needs hypre's MPI (HYPRE=1).
ifndef PETSC
PETSC := $(if $(or $(shell $(PKG_CONFIG) --exists PETSc 2>/dev/null && echo y),$(wildcard /usr/lib/petsc/include/petsc.h)),1,0)
endif
ifeq ($(PETSC),1)
ifneq ($(HYPRE),1)
$(error PETSC=1 needs HYPRE=1 (hypre brings the MPI both use))
endif
PETSC_CFLAGS := -DHODGE_PETSC $(shell $(PKG_CONFIG) --cflags PETSc 2>/dev/null || echo -I/usr/lib/petsc/include)
PETSC_LIBS := $(shell $(PKG_CONFIG) --libs PETSc 2>/dev/null || echo -L/usr/lib/petsc/lib -lpetsc_real)
PLUGIN = $(B)lib/hodge-petsc.so
endif

# SANITIZE=1: every error of ASan/UBSan is fatal, leaks too (tests/run
# sets the options).  Its objects, library and commands go to build/asan/
# (B), so the normal build in lib/ and cmd/ stays as it is.
ifeq ($(SANITIZE),1)
SAN_FLAGS = -fsanitize=address,undefined,float-cast-overflow \
	-fno-sanitize-recover=all -fno-omit-frame-pointer
B = build/asan/
endif

ALL_CFLAGS = $(SAN_FLAGS) -std=c11 -D_POSIX_C_SOURCE=200809L -fopenmp $(WARN) -Ilib \
	$(SS_CFLAGS) $(ARPACK_CFLAGS) $(HYPRE_CFLAGS) -DHODGE_LIBDIR='"$(LIBDIR)"' \
	$(CFLAGS)
# zlib: the compressed arrays of .vtu files (VTK's default compressor).
# -rdynamic: the PETSc plugin calls back into the command.
LDLIBS = $(SS_LIBS) $(ARPACK_LIBS) $(HYPRE_LIBS) $(BLAS_LIBS) -lz -fopenmp -lm \
	-ldl -rdynamic $(SAN_FLAGS)

LIBDIRS = util mesh dec solve split field stream stage vtk
# petsc.c is the plugin's only source, not part of libhodge.a
LIBSRC = $(filter-out lib/solve/petsc.c,$(foreach d,$(LIBDIRS),$(wildcard lib/$(d)/*.c)))
LIBOBJ = $(addprefix $(B),$(LIBSRC:.c=.o))
CMDSRC = $(wildcard cmd/*.c)
CMDS = $(addprefix $(B),$(CMDSRC:.c=))
# Python commands of scripts/, in cmd/ as hodge-NAME (links) beside the C
# ones, and installed so, each with its page man/hodge-NAME.1
SCRIPTS = render vtu-data
SCRIPTCMDS = $(SCRIPTS:%=$(B)cmd/hodge-%)
MAN1 = $(wildcard man/*.1)
MAN57 = $(wildcard man/*.5) $(wildcard man/*.7)

all: $(CMDS) $(SCRIPTCMDS) $(PLUGIN)

LIBHDR = lib/hodge.h lib/hodge_stage.h lib/impl.h $(wildcard lib/*/*.h) \
	$(B)lib/.flags

# The compiler and flags of the last build in this tree (lib/ or
# build/asan/lib/): a change of CC, CFLAGS, HYPRE or PETSC rebuilds
# everything.
FLAGS_NOW := $(CC) $(ALL_CFLAGS) $(LDLIBS) $(LDFLAGS)
ifneq ($(FLAGS_NOW),$(shell cat $(B)lib/.flags 2>/dev/null))
$(shell mkdir -p $(B)lib && printf '%s\n' '$(FLAGS_NOW)' > $(B)lib/.flags)
endif

$(B)lib/%.o: lib/%.c $(LIBHDR)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(FILE_CFLAGS) -c -o $@ $<

# The block V-cycle's loops over 8 columns are vectorized at -O3 only:
# with GCC 12, CG on 8 columns of the vertex Laplacian at 954K tets took
# 0.65-0.71 s against 1.03-1.07 s at -O2 (and -O2 -ftree-vectorize).
# After CFLAGS, so it sets this file's level whatever CFLAGS says.
$(B)lib/solve/amgblock.o: FILE_CFLAGS = -O3

$(B)lib/hodge-petsc.so: lib/solve/petsc.c $(LIBHDR)
	$(CC) $(ALL_CFLAGS) $(PETSC_CFLAGS) -fPIC -shared -o $@ $< \
		$(PETSC_LIBS) $(SAN_FLAGS)

$(B)lib/libhodge.a: $(LIBOBJ)
	rm -f $@
	ar rcs $@ $(LIBOBJ)

$(B)cmd/%: cmd/%.c $(B)lib/libhodge.a lib/hodge.h lib/hodge_stage.h $(B)lib/.flags
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -o $@ $< $(B)lib/libhodge.a $(LDLIBS) $(LDFLAGS)

# relative links: ../scripts from cmd/, ../../../scripts from build/asan/cmd/
$(SCRIPTCMDS): $(B)cmd/hodge-%: scripts/%
	@mkdir -p $(dir $@)
	ln -sf $(if $(B),../../../scripts,../scripts)/$* $@

scripts/genmesh: scripts/genmesh.c
	$(CC) -std=c11 -O2 $(WARN) -o $@ $< -lm

# make check: the suite on cmd/, on build/min/cmd/ (MINIMAL=1: no hypre,
# PETSc or MPI) and on build/asan/cmd/ (SANITIZE=1), each made by a
# recursive make, with one closing count for all three (tests/run -m -s).
# SANITIZE=1 runs the sanitized suite alone, MINIMAL=1 the minimal one,
# SANITIZE=0 the normal one.
ifeq ($(SANITIZE)$(MINIMAL),11)
$(error SANITIZE=1 and MINIMAL=1 are two builds: one at a time)
endif
ifeq ($(SANITIZE),1)
check: all scripts/genmesh
	HODGE_BIN=$(CURDIR)/build/asan/cmd HODGE_SANITIZE=1 tests/run
else ifeq ($(MINIMAL),1)
check: all scripts/genmesh
	HODGE_BIN=$(CURDIR)/build/min/cmd tests/run
else ifeq ($(SANITIZE),0)
check: all scripts/genmesh
	tests/run
else
check: all asan minimal scripts/genmesh
	tests/run -m $(CURDIR)/build/min/cmd -s $(CURDIR)/build/asan/cmd
endif

asan:
	$(MAKE) SANITIZE=1 all

minimal:
	$(MAKE) MINIMAL=1 all

bench: all scripts/genmesh
	scripts/bench

demo: all
	scripts/demo

install: all
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCDIR) \
		$(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5 $(DESTDIR)$(MANDIR)/man7
	install -m 755 $(CMDS) $(SCRIPTCMDS) $(DESTDIR)$(BINDIR)
	install -m 644 lib/libhodge.a $(DESTDIR)$(LIBDIR)
	$(if $(PLUGIN),install -m 755 $(PLUGIN) $(DESTDIR)$(LIBDIR))
	install -m 644 lib/hodge.h lib/hodge_stage.h $(DESTDIR)$(INCDIR)
	install -m 644 $(MAN1) $(DESTDIR)$(MANDIR)/man1
	for f in $(MAN57); do \
		s=$${f##*.}; install -m 644 $$f $(DESTDIR)$(MANDIR)/man$$s; done

clean:
	rm -f lib/*.o lib/*/*.o lib/libhodge.a lib/hodge-petsc.so lib/.flags \
		$(CMDSRC:.c=) \
		$(SCRIPTS:%=cmd/hodge-%) scripts/genmesh
	rm -rf build tests/tmp fuzz/obj fuzz/bin

.PHONY: all asan minimal check bench demo install clean fuzz fuzz-build
.SECONDARY: $(LIBOBJ)

# ---- fuzzing (clang's libFuzzer; not part of check) ----------------------
# make fuzz: build fuzz/bin/* and run each for FUZZTIME seconds from its
# seed corpus (tests/meshes, the tests' streams); crashers land in
# fuzz/crash-*, to be kept in tests/fuzz-crashers/ (tests/fuzz.bats).
FUZZCC ?= clang
FUZZTIME ?= 60
FUZZ_FLAGS = -g -O1 -fsanitize=fuzzer-no-link,address,undefined \
	-fno-sanitize-recover=all -std=c11 -D_GNU_SOURCE -fopenmp=libgomp \
	-Ilib $(SS_CFLAGS) $(ARPACK_CFLAGS)
FUZZ_TARGETS = stream roundtrip expr mesh-tetgen mesh-gmsh mesh-medit vtu
FUZZOBJ = $(patsubst lib/%.c,fuzz/obj/%.o,$(LIBSRC))

fuzz/obj/%.o: lib/%.c $(LIBHDR)
	@mkdir -p $(dir $@)
	$(FUZZCC) $(FUZZ_FLAGS) -c -o $@ $<

fuzz/bin/%: fuzz/fuzz_%.c $(FUZZOBJ)
	@mkdir -p fuzz/bin
	$(FUZZCC) $(FUZZ_FLAGS) -fsanitize=fuzzer -o $@ $< $(FUZZOBJ) $(LDLIBS)
fuzz/bin/mesh-tetgen: fuzz/fuzz_mesh.c $(FUZZOBJ)
	@mkdir -p fuzz/bin
	$(FUZZCC) $(FUZZ_FLAGS) -DFUZZ_FORMAT=HODGE_FMT_TETGEN -fsanitize=fuzzer -o $@ $< $(FUZZOBJ) $(LDLIBS)
fuzz/bin/mesh-gmsh: fuzz/fuzz_mesh.c $(FUZZOBJ)
	@mkdir -p fuzz/bin
	$(FUZZCC) $(FUZZ_FLAGS) -DFUZZ_FORMAT=HODGE_FMT_GMSH -fsanitize=fuzzer -o $@ $< $(FUZZOBJ) $(LDLIBS)
fuzz/bin/mesh-medit: fuzz/fuzz_mesh.c $(FUZZOBJ)
	@mkdir -p fuzz/bin
	$(FUZZCC) $(FUZZ_FLAGS) -DFUZZ_FORMAT=HODGE_FMT_MEDIT -fsanitize=fuzzer -o $@ $< $(FUZZOBJ) $(LDLIBS)

fuzz-build: $(addprefix fuzz/bin/,$(FUZZ_TARGETS))

fuzz: fuzz-build
	scripts/fuzz $(FUZZTIME) $(FUZZ_TARGETS)
