#!/usr/bin/env bats
# --solver petsc: CG with BoomerAMG through PETSc, in one process and
# under mpirun -np 2 (rank 0 reads and writes the stream, rank 1 holds
# half of each system's rows), against the CHOLMOD path.

load common

splitcheck() { "$PYTHON" "$TESTS/lib/check_split.py" "$@"; }
galcheck() { "$PYTHON" "$TESTS/lib/check_galerkin.py" "$@"; }

# Open MPI refuses root without these; 2 ranks may be more than cores
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# a hang (a rank left waiting) fails the test instead of the suite
mpi2() { timeout 300 mpirun -np 2 --oversubscribe "$@"; }

# skip unless PETSc is built in (and, for mpi2, mpirun is there)
need_petsc() {
	if hodge-split -q --solver petsc -N -i /dev/null -F /dev/null 2>&1 |
	    grep -q 'not available'; then
		skip "built without PETSc (make PETSC=0, or no libpetsc-real-dev)"
	fi
	command -v mpirun > /dev/null || skip "no mpirun (Open MPI)"
}

# petsc_ok REPORT ERR RANKS [SOLVER]: the exactness targets of the
# report, and every solve of the -v log by SOLVER (petsc) over RANKS
# ranks
petsc_ok() {
	local sv=${4-petsc}
	awk '$3 == "max_inner" && $4 > 1e-12 { bad = 1 } END { exit bad }' \
	    "$1" || fail "max_inner: $(cat "$1")"
	grep -q 'solve.*; '"$sv"' n .* ranks '"$3"' ' "$2" || fail "$(cat "$2")"
	! grep -q 'solve.*; \(cholmod\|amg\|umfpack\) n' "$2" ||
		fail "$(cat "$2")"
	! grep -q 'ranks [^'"$3"']' "$2" || fail "$(cat "$2")"
}

# split12 SOLVER K [INPUT...]: a K-form on $T/ops as $T/in, split by
# CHOLMOD ($T/out.c) and by SOLVER in one process and on 2 ranks ($T/out.R,
# -v log $T/errR, report $T/repR), from stdin or from INPUT (-i FILE);
# each run checked by petsc_ok and its parts equal to CHOLMOD's to 1e-10
split12() {
	local sv=$1 k=$2 r
	shift 2
	hodge-field -k "$k" 'sin(3*x)*y+z' 'cos(2*y)*x' 'x*y*z+exp(z)' \
	    < "$T/ops" > "$T/in"
	hodge-split -q --solver cholmod < "$T/in" > "$T/out.c"
	hodge-split -v --solver "$sv" -r "$T/rep1" "$@" < "$T/in" \
	    > "$T/out.1" 2> "$T/err1"
	mpi2 hodge-split -v --solver "$sv" -r "$T/rep2" "$@" < "$T/in" \
	    > "$T/out.2" 2> "$T/err2"
	for r in 1 2; do
		petsc_ok "$T/rep$r" "$T/err$r" "$r" "$sv"
		run splitcheck routes "$T/out.$r" "$T/out.c" 1e-10
		[ "$status" -eq 0 ] || fail "$sv, $k-form, $r ranks: $output"
	done
}

@test "petsc: hodge-split of 1- and 2-forms (diagonal star) at 1 and 2 ranks gives CHOLMOD's parts" {
	need_petsc
	hodge-ops -q -s diagonal "$MESHES/torus-cavity-11k.msh" > "$T/ops"
	for k in 1 2; do
		split12 petsc "$k"
		# the rows as PT-Scotch partitions them: every system's halo
		# at most that of contiguous blocks of the mesh's numbering,
		# and under half of it for one at least (Gmsh's numbering)
		awk 'match($0, /halo [0-9]+ \(blocks [0-9]+\)/) {
			split(substr($0, RSTART, RLENGTH), a, /[ ()]+/)
			n++; if (a[2] + 0 > a[4] + 0) bad = 1
			if (2 * a[2] < a[4] + 0) half = 1 }
		    END { exit !(n > 0 && !bad && half) }' "$T/err2" ||
			fail "$(cat "$T/err2")"
		# rank 1 wrote nothing: the stream is rank 0's alone
		[ "$(tail -n 1 "$T/out.2")" = "$(tail -n 1 "$T/out.c")" ]
		[ "$(wc -l < "$T/out.2")" = "$(wc -l < "$T/out.c")" ]
	done
}

@test "petsc: --solver mumps (MUMPS's Cholesky through PETSc) at 1 and 2 ranks gives CHOLMOD's parts, 1- and 2-forms" {
	need_petsc
	hodge-ops -q -s diagonal "$MESHES/torus-cavity-11k.msh" > "$T/ops"
	for k in 1 2; do
		split12 mumps "$k" -i "$T/in"
	done
}

@test "petsc: the Galerkin 2-form's MINRES takes a PETSc V-cycle as preconditioner, at 1 and 2 ranks" {
	need_petsc
	hodge-ops -q "$MESHES/torus-cavity-11k.msh" |
	    hodge-field -k 2 'sin(3*x)*y+z' 'cos(2*y)*x' 'x*y*z+exp(z)' \
	    > "$T/in"
	hodge-split -q --solver cholmod < "$T/in" > "$T/out.c"
	hodge-split -v --solver petsc -r "$T/rep1" < "$T/in" > "$T/out.1" \
	    2> "$T/err1"
	mpi2 hodge-split -v --solver petsc -r "$T/rep2" < "$T/in" \
	    > "$T/out.2" 2> "$T/err2"
	for r in 1 2; do
		grep -q 'MINRES steps.*preconditioner petsc' "$T/err$r" ||
			fail "$(cat "$T/err$r")"
		awk '$3 == "max_inner" && $4 > 1e-12 { bad = 1 }
		    END { exit bad }' "$T/rep$r" || fail "$(cat "$T/rep$r")"
		run galcheck routes "$T/out.$r" "$T/out.c" 1e-10
		[ "$status" -eq 0 ] || fail "$r ranks: $output"
	done
}

@test "petsc: hodge-solve's potentials at 1 and 2 ranks are CHOLMOD's, and split as they do" {
	need_petsc
	hodge-ops -q -s diagonal "$MESHES/torus-cavity.msh" > "$T/ops"
	for k in 1 2; do
		if [ "$k" = 1 ]; then pots="alpha alpha_t"; else pots="beta beta_n"; fi
		hodge-field -k "$k" 'sin(3*x)*y+z' 'cos(2*y)*x' \
		    'x*y*z+exp(z)' < "$T/ops" > "$T/in"
		hodge-solve -q --solver cholmod < "$T/in" > "$T/pot.c"
		hodge-split -q -N -i "$T/pot.c" > "$T/parts.c"
		hodge-solve -v --solver petsc < "$T/in" > "$T/pot.1" 2> "$T/err1"
		mpi2 hodge-solve -v --solver petsc < "$T/in" > "$T/pot.2" \
		    2> "$T/err2"
		for r in 1 2; do
			grep -q 'solve.*; petsc n .* ranks '"$r"' ' "$T/err$r" ||
				fail "$(cat "$T/err$r")"
			# shellcheck disable=SC2086
			run splitcheck close "$T/pot.c" "$T/pot.$r" 1e-10 $pots
			[ "$status" -eq 0 ] || fail "$k-form, $r ranks: $output"
			hodge-split -q -i "$T/pot.$r" > "$T/parts.$r"
			run splitcheck routes "$T/parts.$r" "$T/parts.c" 1e-10
			[ "$status" -eq 0 ] || fail "$k-form, $r ranks: $output"
		done
	done
}

@test "petsc: hodge-harm's eigen-free bases with PETSc's solves at 1 and 2 ranks span CHOLMOD's" {
	need_petsc
	hodge-ops -q -s diagonal "$MESHES/torus-cavity-11k.msh" > "$T/ops"
	hodge-harm -q -a free --solver cholmod < "$T/ops" > "$T/h.c"
	hodge-harm -v -a free --solver petsc < "$T/ops" > "$T/h.1" 2> "$T/err1"
	mpi2 hodge-harm -v -a free --solver petsc < "$T/ops" > "$T/h.2" \
	    2> "$T/err2"
	for r in 1 2; do
		grep -q 'solve.*; petsc n .* ranks '"$r"' ' "$T/err$r" ||
			fail "$(cat "$T/err$r")"
		run "$PYTHON" "$TESTS/lib/check_harm.py" "$T/h.$r" "$T/h.c"
		[ "$status" -eq 0 ] || fail "$r ranks: $output"
	done
}

@test "petsc: under mpirun -np 2, -o writes rank 0's stream to the file, whole; a failing run leaves the old one" {
	need_petsc
	hodge-ops -q -s diagonal "$MESHES/torus-cavity-11k.msh" |
	    hodge-field 'sin(3*x)*y+z' 'cos(2*y)*x' 'x*y*z+exp(z)' > "$T/in"
	hodge-split -q --solver cholmod < "$T/in" > "$T/out.c"
	run --separate-stderr mpi2 hodge-split -q --solver petsc -i "$T/in" \
	    -o "$T/out.o" < /dev/null
	assert_success
	assert_equal "$output" ""
	run splitcheck routes "$T/out.o" "$T/out.c" 1e-10
	[ "$status" -eq 0 ] || fail "$output"
	echo "old content" > "$T/out.o"
	run --separate-stderr mpi2 hodge-split -q --solver petsc -o "$T/out.o" \
	    < /dev/null
	assert_equal "$status" 1
	assert_equal "$(cat "$T/out.o")" "old content"
	[ -z "$(find "$T" -name '*.tmp.*')" ] || fail "a temporary was left"
}

@test "petsc: refused on an indefinite star; a failing stage under mpirun exits with rank 0's status, stdout empty, no rank left waiting" {
	need_petsc
	hodge-ops -q -s circumcentric "$MESHES/torus.msh" > "$T/ops"
	hodge-field -k 1 'y' 'z' 'x' < "$T/ops" > "$T/in"
	fails_cleanly 3 hodge-split -q --solver petsc -i "$T/in"
	[[ "$stderr" == "hodge-split: --solver petsc needs a definite system, but the star has negative entries"* ]] ||
		fail "$stderr"
	# the same refusal on rank 0 under mpirun: both ranks quit with 3
	run --separate-stderr mpi2 hodge-split -q --solver petsc -i "$T/in" < /dev/null
	assert_equal "$status" 3
	assert_equal "$output" ""
	[[ "$stderr" == *"hodge-split: --solver petsc needs a definite system"* ]] ||
		fail "$stderr"
	# bad input on rank 0's stdin, and a usage error
	run --separate-stderr mpi2 hodge-split -q --solver petsc < /dev/null
	assert_equal "$status" 1
	assert_equal "$output" ""
	[[ "$stderr" == *"hodge-split: <stdin>: no object named"* ]] ||
		fail "$stderr"
	run --separate-stderr mpi2 hodge-solve --solver petsc -k 3 < /dev/null
	assert_equal "$status" 2
	assert_equal "$output" ""
	# CG cut short (2 Jacobi-CG steps a refinement step): refused with
	# its residual, not passed on with a report that shows it
	hodge-ops -q "$MESHES/torus.msh" | hodge-field 'y' 'z' 'x' > "$T/in2"
	export PETSC_OPTIONS="-pc_type jacobi -ksp_max_it 2"
	fails_cleanly 3 hodge-split -q --solver petsc -i "$T/in2"
	unset PETSC_OPTIONS
	[[ "$stderr" == "hodge-split: the petsc CG solve of the "*" system of "*" did not converge: refinement stopped at a relative residual of "* ]] ||
		fail "$stderr"
	# a MUMPS factorization that fails (1 MB of working memory, too
	# little at 11K tets): PETSc flags it instead of returning an error;
	# refused with its reason
	hodge-ops -q "$MESHES/torus-cavity-11k.msh" |
	    hodge-field 'y' 'z' 'x' > "$T/in3"
	export PETSC_OPTIONS="-mat_mumps_icntl_23 1"
	fails_cleanly 3 hodge-split -q --solver mumps -i "$T/in3"
	unset PETSC_OPTIONS
	[[ "$stderr" == "hodge-split: PETSc: the setup of MUMPS's Cholesky factorization on the "*" system failed (FACTOR_OTHER)"* ]] ||
		fail "$stderr"
}

@test "petsc: without the plugin, --solver petsc is a usage error saying where it was looked for, and mpirun with 2 ranks is refused on both" {
	# HODGE_PLUGIN_DIR names where hodge-petsc.so is looked for: an
	# empty directory is a build without it (make PETSC=0)
	mkdir "$T/none"
	export HODGE_PLUGIN_DIR="$T/none"
	for c in hodge-split hodge-solve hodge-harm; do
		fails_cleanly 2 "$c" -q --solver petsc -i /dev/null
		[[ "$stderr" == "$c: --solver petsc: not available (no hodge-petsc.so in HODGE_PLUGIN_DIR ($T/none)); try '$c -h'" ]] ||
			fail "$stderr"
	done
	# the default solvers need no plugin
	hodge-ops -q "$MESHES/torus.msh" | hodge-field 'y' 'z' 'x' |
	    hodge-split -q > "$T/parts"
	[ -s "$T/parts" ]
	command -v mpirun > /dev/null || skip "no mpirun (Open MPI)"
	run --separate-stderr timeout 300 mpirun -np 2 --oversubscribe \
	    -x HODGE_PLUGIN_DIR hodge-split -q < /dev/null
	assert_equal "$status" 2
	assert_equal "$output" ""
	[[ "$stderr" == *"hodge-split: started by mpirun on 2 ranks, but the PETSc solver that shares the work among them is not available: no hodge-petsc.so in HODGE_PLUGIN_DIR ($T/none)"* ]] ||
		fail "$stderr"
}

@test "petsc: hodge-split -a paper at 1 and 2 ranks, its vector Laplacians on AMS and ADS, gives CHOLMOD's parts" {
	need_petsc
	hodge-ops -q "$MESHES/torus-cavity-11k.msh" > "$T/ops"
	# the 1-form's beta on the 24533 faces by ADS, the 2-form's alpha
	# on the 11048 interior edges by AMS; on 2 ranks their rows
	# partitioned, D1's or D0's rows moved with them: the halo is a
	# fifth of that of the blocks or less (19682 and 11048 here)
	split12 petsc 1 -a paper
	for r in 1 2; do
		grep -q "solve.*; petsc+ads n 24533 .* ranks $r " "$T/err$r" ||
		    fail "$(cat "$T/err$r")"
		# about 18 CG iterations a solve; 55 with a G of ones
		awk '/; petsc\+ads n/ { for (i = 1; i < NF; i++) {
			if ($i == "iterations") it = $(i + 1)
			if ($i == "refinement") st = $(i + 1) }
			if (it / (st + 1) > 30) bad = 1 }
		    END { exit bad }' "$T/err$r" || fail "$(cat "$T/err$r")"
	done
	awk '/; petsc\+ads n/ && match($0, /halo [0-9]+ \(blocks [0-9]+\)/) {
		split(substr($0, RSTART, RLENGTH), a, /[ ()]+/); n++
		if (5 * a[2] > a[4] + 0) bad = 1 }
	    END { exit bad || !n }' "$T/err2" || fail "$(cat "$T/err2")"
	split12 petsc 2 -a paper
	for r in 1 2; do
		grep -q "solve.*; petsc+ams n 11048 .* ranks $r " "$T/err$r" ||
		    fail "$(cat "$T/err$r")"
	done
	awk '/; petsc\+ams n/ && match($0, /halo [0-9]+ \(blocks [0-9]+\)/) {
		split(substr($0, RSTART, RLENGTH), a, /[ ()]+/); n++
		if (5 * a[2] > a[4] + 0) bad = 1 }
	    END { exit bad || !n }' "$T/err2" || fail "$(cat "$T/err2")"
}
