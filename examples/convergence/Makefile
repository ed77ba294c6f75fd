# examples/convergence - errors of the five parts against exact ones, on a
# solid torus and a spherical shell at several resolutions; see README.
#
#   make                 the study: out/errors.dat, out/orders.txt,
#                        out/convergence.png (meshes by gmsh from the .geo)
#   make SMALL=1         the small version the test suite runs: three
#                        coarse meshes per shape, committed in meshes/
#                        (no gmsh needed), into out-small/
#   make H='0.2 0.1'     other mesh sizes (gmsh -setnumber h)
#   make BIN=dir         the hodge commands of dir (default ../../cmd, the
#                        build tree); BIN= takes them from PATH
#   make STAR=galerkin   another Hodge star (hodge-ops -s; the default
#                        auto is -s diagonal, whose levels the README gives)
#   make meshes          regenerate meshes/ (the SMALL meshes) with gmsh
#   make clean
#
# Every stage is cached in a file, as hodge(7) shows, one file a stage:
#   NAME.msh -> NAME.ops -> NAME.harm -> NAME.kK.field -> NAME.kK.pot ->
#   NAME.kK.parts (+ NAME.kK.report); NAME.kK.exact (the exact parts) and
#   NAME.kK.err (their errors) beside; make rebuilds only what changed.

BIN ?= ../../cmd
HB = $(if $(BIN),$(BIN)/,)
PYTHON ?= /usr/bin/python3
GMSH ?= gmsh
GNUPLOT ?= gnuplot
STAR ?= auto
SHAPES = torus shell
DEGREES = 1 2
SMALL_H = 0.3 0.22 0.16

ifdef SMALL
OUT ?= out-small
H ?= $(SMALL_H)
else
OUT ?= out
H ?= 0.2 0.14 0.1 0.07
endif

include fields.mk

NAMES := $(foreach s,$(SHAPES),$(foreach h,$(H),$(s)-$(h)))
ERRS := $(foreach n,$(NAMES),$(foreach k,$(DEGREES),$(OUT)/$(n).k$(k).err))
# shape of a stem torus-0.2 or torus-0.2.k1
shape = $(firstword $(subst -, ,$(notdir $1)))

all: $(OUT)/orders.txt $(OUT)/convergence.png

.PHONY: all clean meshes orders
.DELETE_ON_ERROR:
.SECONDARY:

$(OUT):
	mkdir -p $@

# meshes: by gmsh from the study's .geo, or the committed small ones
ifdef SMALL
$(OUT)/%.msh: meshes/%.msh.gz | $(OUT)
	gzip -dc $< > $@
else
define mesh
$(OUT)/$1-%.msh: $1.geo | $(OUT)
	$$(GMSH) -v 0 -3 -setnumber h $$* $$< -format msh22 -o $$@
endef
$(foreach s,$(SHAPES),$(eval $(call mesh,$(s))))
endif

meshes:
	mkdir -p meshes
	for s in $(SHAPES); do for h in $(SMALL_H); do \
		$(GMSH) -v 0 -3 -setnumber h $$h $$s.geo -format msh22 \
			-o meshes/$$s-$$h.msh && gzip -9nf meshes/$$s-$$h.msh; \
	done; done

$(OUT)/%.ops: $(OUT)/%.msh
	$(HB)hodge-ops -q -s $(STAR) $< -o $@

$(OUT)/%.harm: $(OUT)/%.ops
	$(HB)hodge-harm -q -a free -i $< -o $@

# one rule per degree: the stem is the mesh's name
define degree
$(OUT)/%.k$1.field: $(OUT)/%.harm fields.mk
	$$(HB)hodge-field -k $1 -i $$< -- $$(V_$$(call shape,$$*)) > $$@

$(OUT)/%.k$1.exact: $(OUT)/%.ops fields.mk
	$$(HB)hodge-field -N -k $1 -n exact -i $$< -- \
		$$(EXACT_$$(call shape,$$*)) > $$@

$(OUT)/%.k$1.pot: $(OUT)/%.k$1.field
	$$(HB)hodge-solve -q -i $$< > $$@

$(OUT)/%.k$1.parts: $(OUT)/%.k$1.pot
	$$(HB)hodge-split -N -r $(OUT)/$$*.k$1.report -i $$< > $$@

$(OUT)/%.k$1.err: $(OUT)/%.ops $(OUT)/%.k$1.parts $(OUT)/%.k$1.exact errors.py
	$$(PYTHON) errors.py part $(OUT)/$$*.ops $(OUT)/$$*.k$1.parts \
		$(OUT)/$$*.k$1.exact $$(NAMES_$$(call shape,$$*)_k$1) $$* > $$@
endef
$(foreach k,$(DEGREES),$(eval $(call degree,$(k))))

$(OUT)/errors.dat: $(ERRS) errors.py
	$(PYTHON) errors.py table $(ERRS) > $@

$(OUT)/orders.txt: $(OUT)/errors.dat
	$(PYTHON) errors.py orders $< > $@
	cat $@

orders: $(OUT)/orders.txt

$(OUT)/convergence.png: $(OUT)/errors.dat plot.gp
	$(GNUPLOT) -e "dat='$<'; out='$@.tmp'" plot.gp && mv $@.tmp $@

clean:
	rm -rf out out-small
