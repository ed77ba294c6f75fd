# examples/accuracy - eigenvalues of the scalar and Maxwell operators of
# each Hodge star against exact ones, on the cube [0,pi]^3 and Dauge's
# thick L, at several resolutions, and the paper's Fig. 13 experiment;
# see README.
#
#   make                 the study: out/accuracy.dat, out/orders.txt,
#                        out/summary.txt, out/accuracy.png, out/fig13.dat,
#                        out/xcheck.txt
#                        (meshes by gmsh from the .geo)
#   make SMALL=1         the small version the test suite runs: three
#                        coarse meshes per shape, committed in meshes/
#                        (no gmsh needed), into out-small/
#   make H_cube='0.45 0.3' H_lshape='0.2 0.1'   other mesh sizes
#                        (gmsh -setnumber h)
#   make BIN=dir         the hodge commands of dir (default ../../cmd, the
#                        build tree); BIN= takes them from PATH
#   make STARS='galerkin barycentric'   fewer stars (hodge-ops -s)
#   make orders xcheck fig13   the tables without the PNG (no gnuplot)
#   make meshes          regenerate meshes/ (the SMALL meshes) with gmsh
#   make clean
#
# Every stage is cached in a file, as hodge(7) shows, one file a stage:
#   NAME.msh -> NAME.STAR.ops -> NAME.STAR.eig (scipy: spectra.py eig)
#     -> accuracy.dat, orders.txt, summary.txt (tables.py) -> accuracy.png
#   diagonal stars also: NAME.STAR.ops -> NAME.STAR.spec (hodge-harm -S)
#     -> NAME.STAR.xcheck (against the .eig); NAME.STAR.ops ->
#     NAME.STAR.field -> NAME.STAR.parts -> NAME.STAR.fig13 (fig13.py, with
#     NAME.galerkin.ops); make rebuilds only what changed.

BIN ?= ../../cmd
HB = $(if $(BIN),$(BIN)/,)
PYTHON ?= /usr/bin/python3
GMSH ?= gmsh
GNUPLOT ?= gnuplot
STARS ?= auto barycentric galerkin
SHAPES = cube lshape
include field.mk
SMALL_H_cube = 0.64 0.45 0.32
SMALL_H_lshape = 0.35 0.25 0.18

ifdef SMALL
OUT ?= out-small
H_cube ?= $(SMALL_H_cube)
H_lshape ?= $(SMALL_H_lshape)
else
OUT ?= out
H_cube ?= 0.45 0.32 0.225 0.16 0.1125
H_lshape ?= 0.2 0.14 0.1 0.071 0.052
endif

DIAG := $(filter-out galerkin,$(STARS))
NAMES := $(foreach s,$(SHAPES),$(foreach h,$(H_$(s)),$(s)-$(h)))
EIGS := $(foreach n,$(NAMES),$(foreach s,$(STARS),$(OUT)/$(n).$(s).eig))
XCHECKS := $(foreach n,$(NAMES),$(foreach s,$(DIAG),$(OUT)/$(n).$(s).xcheck))
FIG13 := $(strip $(if $(filter galerkin,$(STARS)),$(foreach n,$(NAMES),\
	$(foreach s,$(DIAG),$(OUT)/$(n).$(s).fig13))))
# shape of a stem cube-0.45 or cube-0.45.galerkin
shape = $(firstword $(subst -, ,$(notdir $1)))
# mesh name of a stem cube-0.45.galerkin
mesh = $(basename $(notdir $1))

all: $(OUT)/orders.txt $(OUT)/summary.txt $(OUT)/accuracy.png $(OUT)/xcheck.txt \
	$(if $(FIG13),$(OUT)/fig13.dat)

.PHONY: all clean meshes orders xcheck fig13
.DELETE_ON_ERROR:
.SECONDARY:

$(OUT):
	mkdir -p $@

# meshes: by gmsh from the study's .geo, or the committed small ones
ifdef SMALL
$(OUT)/%.msh: meshes/%.msh.gz | $(OUT)
	gzip -dc $< > $@
else
define meshrule
$(OUT)/$1-%.msh: $1.geo | $(OUT)
	$$(GMSH) -v 0 -3 -setnumber h $$* $$< -format msh22 -o $$@
endef
$(foreach s,$(SHAPES),$(eval $(call meshrule,$(s))))
endif

meshes:
	mkdir -p meshes
	for s in $(SHAPES); do \
		case $$s in cube) hs='$(SMALL_H_cube)';; *) hs='$(SMALL_H_lshape)';; esac; \
		for h in $$hs; do \
		$(GMSH) -v 0 -3 -setnumber h $$h $$s.geo -format msh22 \
			-o meshes/$$s-$$h.msh && gzip -9nf meshes/$$s-$$h.msh; \
	done; done

# one rule per star: the stem is the mesh's name
define star
$(OUT)/%.$1.ops: $(OUT)/%.msh
	$$(HB)hodge-ops -q -s $1 $$< > $$@
endef
$(foreach s,$(STARS),$(eval $(call star,$(s))))

$(OUT)/%.eig: $(OUT)/%.ops spectra.py
	$(PYTHON) spectra.py eig $< $(call shape,$*) $(call mesh,$*) > $@

# diagonal stars: the suite's own spectra (L0n, L0t, L1n, L1t) against
# the scipy ones, and the Fig. 13 inputs (the stages take these stars)
$(OUT)/%.spec: $(OUT)/%.ops
	$(HB)hodge-harm -q -N -S 8 -i $< 0n 0t 1n 1t -o $@

$(OUT)/%.xcheck: $(OUT)/%.eig $(OUT)/%.spec tables.py
	$(PYTHON) tables.py xcheck $(OUT)/$*.eig $(OUT)/$*.spec > $@

$(OUT)/%.field: $(OUT)/%.ops field.mk
	$(HB)hodge-field -q -i $< -o $@ -- $(FIELD)

$(OUT)/%.parts: $(OUT)/%.field
	$(HB)hodge-split -q -N -i $< -o $@

.SECONDEXPANSION:
$(OUT)/%.fig13: $(OUT)/%.field $(OUT)/%.parts fig13.py spectra.py \
		$$(OUT)/$$(basename $$*).galerkin.ops
	$(PYTHON) fig13.py dev $(OUT)/$(call mesh,$*).galerkin.ops \
		$(OUT)/$*.field $(OUT)/$*.parts $(call mesh,$*) > $@

$(OUT)/accuracy.dat: $(EIGS) tables.py
	$(PYTHON) tables.py table $(EIGS) > $@

$(OUT)/orders.txt: $(OUT)/accuracy.dat tables.py
	$(PYTHON) tables.py orders $< > $@
	cat $@

$(OUT)/summary.txt: $(OUT)/accuracy.dat tables.py
	$(PYTHON) tables.py summary $< > $@

orders: $(OUT)/orders.txt $(OUT)/summary.txt
xcheck: $(OUT)/xcheck.txt
fig13: $(OUT)/fig13.dat

$(OUT)/xcheck.txt: $(XCHECKS)
	for f in $(XCHECKS); do sed "s|^|$$(basename $$f .xcheck) |" $$f; \
		done > $@

$(OUT)/fig13.dat: $(FIG13) fig13.py
	$(PYTHON) fig13.py table $(FIG13) > $@
	cat $@

$(OUT)/accuracy.png: $(OUT)/accuracy.dat plot.gp
	$(GNUPLOT) -e "dat='$<'; out='$@.tmp'" plot.gp && mv $@.tmp $@

clean:
	rm -rf out out-small
