# examples/fig1 - the layout of the paper's Fig. 1 on a torus with a
# spherical cavity (Betti numbers 1 1 1): a field, its five parts and the
# potentials alpha (a 0-form) and beta (a 2-form), those of the harmonic
# parts and of eta (hodge-solve -p -e), as pictures; see README.
#
#   make                 out/fig1-parts.png, out/fig1-potentials.png,
#                        out/fig1-more-potentials.png, out/fig1.vtu (for
#                        ParaView), out/report
#   make MESH=file.msh   another mesh (default: the bundled 11K-tet one)
#   make FINE=1          a finer mesh by gmsh from the fixture's .geo
#                        (scripts/fixtures/torus-cavity.geo, -clscale 0.5)
#   make BIN=dir         the hodge commands of dir (default ../../cmd, the
#                        build tree); BIN= takes them from PATH
#   make SLICE=y         slice through another axis (render -p)
#   make clean
#
# One file a stage, as hodge(7) shows; make rebuilds only what changed:
#   mesh -> out/m.ops -> out/m.harm -> out/m.field -> out/m.pot ->
#   out/m.parts (+ out/report) -> out/fig1.vtu -> the PNGs

BIN ?= ../../cmd
HB = $(if $(BIN),$(BIN)/,)
GMSH ?= gmsh
RENDER ?= ../../scripts/render
SLICE ?= z
OUT ?= out
ifdef FINE
MESH ?= $(OUT)/torus-cavity-fine.msh
else
MESH ?= ../../tests/meshes/torus-cavity-11k.msh
endif

include field.mk

all: $(OUT)/fig1-parts.png $(OUT)/fig1-potentials.png \
	$(OUT)/fig1-more-potentials.png

.PHONY: all clean
.DELETE_ON_ERROR:

$(OUT):
	mkdir -p $@

$(OUT)/torus-cavity-fine.msh: ../../scripts/fixtures/torus-cavity.geo | $(OUT)
	$(GMSH) -v 0 -3 -clscale 0.5 $< -format msh22 -o $@

$(OUT)/m.ops: $(MESH) | $(OUT)
	$(HB)hodge-ops -q $< -o $@

$(OUT)/m.harm: $(OUT)/m.ops
	$(HB)hodge-harm -q -i $< -o $@

$(OUT)/m.field: $(OUT)/m.harm field.mk
	$(HB)hodge-field -i $< -o $@ -- '$(VX)' '$(VY)' '$(VZ)'

$(OUT)/m.pot: $(OUT)/m.field
	$(HB)hodge-solve -q -a paper -p -e -i $< -o $@

$(OUT)/m.parts: $(OUT)/m.pot
	$(HB)hodge-split -r $(OUT)/report -i $< -o $@
	grep -v inner $(OUT)/report

$(OUT)/fig1.vtu: $(OUT)/m.parts
	$(HB)hodge-vtk -q -i $< -o $@ V d_alpha delta_beta h_t h_n eta alpha beta \
		phi_h_n psi_h_t e_scalar e_vector

$(OUT)/fig1-parts.png: $(OUT)/fig1.vtu
	$(RENDER) -p $(SLICE) -s 1800x1000 -a V,d_alpha,delta_beta,h_t,h_n,eta \
		-o $@ $<

$(OUT)/fig1-potentials.png: $(OUT)/fig1.vtu
	$(RENDER) -p $(SLICE) -s 1600x700 -a alpha,beta -o $@ $<

# h_n = D0 phi_h_n, h_t = S1^-1 D1^T S2 psi_h_t, eta = D0 e_scalar =
# S1^-1 D1^T S2 e_vector (Sec. 3.8: the harmonic parts and eta have both
# kinds of potential)
$(OUT)/fig1-more-potentials.png: $(OUT)/fig1.vtu
	$(RENDER) -p $(SLICE) -s 1800x1000 \
		-a phi_h_n,psi_h_t,e_scalar,e_vector -o $@ $<

clean:
	rm -rf $(OUT)
