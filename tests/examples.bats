#!/usr/bin/env bats
# examples/: the small version of the convergence study, run as a user runs
# it (make SMALL=1, the committed coarse meshes, no gmsh), and the errors
# and orders it finds checked against what was measured (see
# examples/convergence/README: with its default STAR=auto (diagonal) the errors
# do not converge on these Gmsh meshes, and those checks guard the
# measured levels; with the Galerkin star they converge, and its test
# checks the orders); examples/fig1.

load common

setup_file() {
	local d=$BATS_FILE_TMPDIR
	"$PYTHON" -c 'import numpy, scipy' 2> /dev/null ||
		skip "numpy and scipy (python3-numpy, python3-scipy) are missing"
	targets=orders
	command -v gnuplot > /dev/null && targets=all
	make -s -C "$TOP/examples/convergence" SMALL=1 OUT="$d/out" \
		BIN="$HODGE_BIN" PYTHON="$PYTHON" $targets > "$d/log" 2>&1 ||
		{ cat "$d/log" >&3; return 1; }
}

@test "examples/convergence SMALL=1: every stage cached, errors for 3 meshes x 2 shapes x 2 degrees x 4 parts" {
	O=$BATS_FILE_TMPDIR/out
	for s in torus shell; do
		for h in 0.3 0.22 0.16; do
			for f in msh ops harm k1.field k1.exact k1.pot k1.parts \
			    k1.report k1.err k2.parts k2.err; do
				[ -s "$O/$s-$h.$f" ] || fail "no $s-$h.$f"
			done
		done
	done
	run grep -vc '^#' "$O/errors.dat"
	assert_output 48
	run grep -c "^[a-z]" "$O/orders.txt"
	assert_output 16
	if command -v gnuplot > /dev/null; then
		run "$PYTHON" -c 'import sys; sys.stdout.write(repr(open(sys.argv[1], "rb").read(8)))' "$O/convergence.png"
		assert_output "b'\\x89PNG\\r\\n\\x1a\\n'"
	fi
}

@test "examples/convergence SMALL=1: the parts add up and are orthogonal in every split" {
	O=$BATS_FILE_TMPDIR/out
	# the report's largest |<a,b>| / (|a| |b|) per column
	# and the relative residual of the potentials' systems
	run awk '$3 == "max_inner" && ($4 + 0 > 1e-10 || $6 + 0 > 1e-10) {
	    print FILENAME, $0 }' \
		"$O"/*.report
	assert_output ""
	run grep -c max_inner "$O"/torus-0.16.k1.report
	assert_output 1
}

@test "examples/convergence SMALL=1: errors and orders at the measured levels" {
	O=$BATS_FILE_TMPDIR/out
	# measured on the committed meshes (README): largest error on the
	# finest mesh 0.53 (the shell's 2-form d_alpha), smallest fitted slope
	# -1.41 (the torus' 1-form d_alpha, from a lucky coarsest mesh); the
	# shell's eta decreases with slope 0.67 (1-form) and 0.89 (2-form).
	run "$PYTHON" "$TOP/examples/convergence/errors.py" orders -e 0.6 \
		-m -1.6 -p shell:eta=0.5 "$O/errors.dat"
	assert_success
	# the harmonic parts, 1-forms: within 12% on the finest small mesh
	run awk '$2 == 1 && ($4 == "h_t" || $4 == "h_n") && $3 < 0.2 && $6 > 0.12' \
		"$O/errors.dat"
	assert_output ""
}

@test "examples/convergence SMALL=1 STAR=galerkin: the parts converge with the Galerkin star, where the diagonal star's level off" {
	O=$T/gal
	make -s -C "$TOP/examples/convergence" SMALL=1 STAR=galerkin OUT="$O" \
		BIN="$HODGE_BIN" PYTHON="$PYTHON" orders > "$T/log" 2>&1 ||
		fail "$(cat "$T/log")"
	# measured (README): median fitted slope 1.29 over the 16 cases and
	# parts, every finest error below 0.27, and these decrease at every
	# refinement; the torus' 1-form d_alpha is the exception (its
	# coarsest mesh is lucky), checked by the median only
	run "$PYTHON" "$TOP/examples/convergence/errors.py" orders -e 0.3 -M 1.2 \
		-p shell:eta=1 -p shell:delta_beta=1 -p shell:h_t=1.5 \
		-p torus:eta=1 -p torus:h_t=1 -p torus:h_n=1.2 "$O/errors.dat"
	assert_success
	# the same check fails on the diagonal star's errors
	run "$PYTHON" "$TOP/examples/convergence/errors.py" orders -M 1.2 \
		"$BATS_FILE_TMPDIR/out/errors.dat"
	assert_failure
	assert_output --partial "median slope"
}

@test "examples/convergence: a changed field file rebuilds the fields and what follows, not the meshes or operators" {
	O=$BATS_FILE_TMPDIR/out
	run make -C "$TOP/examples/convergence" -n SMALL=1 OUT="$O" \
		BIN="$HODGE_BIN" PYTHON="$PYTHON" orders
	assert_success
	refute_output --partial hodge-
	run make -C "$TOP/examples/convergence" -n -W fields.mk SMALL=1 \
		OUT="$O" BIN="$HODGE_BIN" PYTHON="$PYTHON" orders
	assert_success
	assert_output --partial hodge-field
	assert_output --partial hodge-split
	refute_output --partial hodge-ops
	refute_output --partial hodge-harm
}

@test "examples/fig1: the five parts and all their potentials, a .vtu for ParaView and three pictures" {
	"$PYTHON" -c 'import vtk' 2> /dev/null ||
		skip "VTK's Python bindings (python3-vtk9) are not installed"
	O=$T/fig1
	make -s -C "$TOP/examples/fig1" OUT="$O" BIN="$HODGE_BIN" > "$T/log" 2>&1 ||
		fail "$(cat "$T/log")"
	for f in fig1-parts fig1-potentials fig1-more-potentials; do
		run "$PYTHON" -c 'import sys; sys.stdout.write(repr(open(sys.argv[1], "rb").read(8)))' "$O/$f.png"
		assert_output "b'\\x89PNG\\r\\n\\x1a\\n'"
	done
	run awk '$3 == "max_inner" && $4 + 0 > 1e-12 { print }' "$O/report"
	assert_output ""
	# every array the Makefile names, read back by VTK, of the mesh's size
	"$PYTHON" - "$O/fig1.vtu" <<'PY'
import sys, vtk
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(sys.argv[1]); r.Update()
g = r.GetOutput()
assert g.GetNumberOfCells() == 11488, g.GetNumberOfCells()
pd = g.GetPointData()
have = {pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())}
want = "V d_alpha delta_beta h_t h_n eta alpha beta phi_h_n psi_h_t e_scalar e_vector".split()
missing = [w for w in want if w not in have]
assert not missing, missing
for w in want:
    a = pd.GetArray(w)
    assert a.GetNumberOfTuples() == g.GetNumberOfPoints(), w
    lo, hi = a.GetRange(-1)
    assert hi > 0, w + ": all zero"
PY
}
