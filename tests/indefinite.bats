#!/usr/bin/env bats
# The signed circumcentric star where it is indefinite (negative dual
# volumes on non-Delaunay Gmsh meshes): written when asked for, split with
# LU (UMFPACK), no eigen route.  Sizes in |S_k|, products in S_k
# (tests/lib/check_indef.py).
load common

indef() { "$PYTHON" "$TESTS/lib/check_indef.py" "$@"; }
field() { "$PYTHON" "$TESTS/lib/make_field.py" "$@"; }

# ops MESH: the signed star of MESH in $T/ops (no -I)
ops() { hodge-ops -q -s circumcentric "$MESHES/$1" > "$T/ops"; }

@test "indefinite: -s circumcentric writes the star with negative entries, saying so; -s diagonal (or auto) never picks it" {
	run --separate-stderr hodge-ops -s circumcentric "$MESHES/torus-cavity.msh"
	assert_success
	printf '%s\n' "$output" > "$T/ops"
	[[ "$stderr" == *"star: circumcentric, indefinite (asked for explicitly); negative entries: S1: 31 of 3997, S2: 54 of 5930;"*"LU"*"eigen route"* ]] ||
		fail "$stderr"
	run indef negative "$T/ops"
	assert_success
	assert_output $'S0 0 of 748\nS1 31 of 3997\nS2 54 of 5930\nS3 0 of 2680'
	# diagonal (also spelt auto) takes the first positive kind of its
	# chain: not this one
	run --separate-stderr hodge-ops -s diagonal "$MESHES/torus-cavity.msh"
	assert_success
	printf '%s\n' "$output" > "$T/auto"
	[[ "$stderr" == *"star: circumcentric-unsigned, chosen by -s diagonal;"* ]] || fail "$stderr"
	hodge-ops -q -s auto "$MESHES/torus-cavity.msh" | cmp - "$T/auto"
	run indef negative "$T/auto"
	assert_output $'S0 0 of 748\nS1 0 of 3997\nS2 0 of 5930\nS3 0 of 2680'
}

@test "indefinite: entries of 0 (a Kuhn cube: cospherical) are still refused without -I" {
	printf '8 3 0 0\n' > "$T/k.node"
	for i in 0 1 2 3 4 5 6 7; do
		echo "$((i + 1)) $((i & 1)) $(((i >> 1) & 1)) $(((i >> 2) & 1))"
	done >> "$T/k.node"
	printf '6 4 0\n1 1 2 4 8\n2 1 2 6 8\n3 1 3 4 8\n4 1 3 7 8\n5 1 5 6 8\n6 1 5 7 8\n' > "$T/k.ele"
	fails_cleanly 3 hodge-ops -s circumcentric "$T/k.node"
	[[ "$stderr" == "hodge-ops: "*"S1 has 7 of 19 entries 0 or not finite"*"-I"* ]] || fail "$stderr"
	# with -I it is written, and a stage refuses the zeros by name
	hodge-ops -q -I -s circumcentric "$T/k.node" > "$T/ops"
	hodge-field -q -i "$T/ops" 1 0 0 > "$T/f"
	fails_cleanly 3 hodge-split -q -i "$T/f"
	[[ "$stderr" == "hodge-split: S1 has non-positive entries: edge "*" is 0, with no finite inverse"* ]] ||
		fail "$stderr"
}

@test "indefinite: split of 1- and 2-forms, both routes: parts sum to V, S-orthogonal to 1e-12 of |V|^2_|S|, equal to scipy's splu decomposition" {
	# torus with a cavity: beta1 = beta2 = 1, so both harmonic spaces
	# and both singular potential systems (H2t, H1n kernels) are there
	ops torus-cavity.msh
	for k in 1 2; do
		field random "$T/ops" "$T/V.mtx" 2 "$k"
		for a in scalar paper; do
			hodge-split -q -a "$a" -F "$T/V.mtx" -i "$T/ops" > "$T/out"
			run indef inner "$T/out" "$T/V.mtx" 1e-12
			assert_success
			run indef scipy "$T/out" "$T/V.mtx" 1e-11
			assert_success
		done
	done
}

@test "indefinite: the report says the form is indefinite and names umfpack; CHOLMOD is not used" {
	ops torus-cavity.msh
	field random "$T/ops" "$T/V.mtx" 1 1
	run --separate-stderr hodge-split -v -F "$T/V.mtx" -i "$T/ops"
	assert_success
	[[ "$stderr" == *"S1 (circumcentric) has 31 negative entries of 3997 (first: edge "*"): the Laplacians are indefinite, solved by LU (umfpack)"* ]] ||
		fail "$stderr"
	if [[ "$stderr" == *"star indefinite: S0"* ]]; then fail "S0 listed: $stderr"; fi
	[[ "$stderr" == *"hodge-split: star indefinite: S1 circumcentric 31 negative of 3997, S2 circumcentric 54 negative of 5930; solves umfpack (LU with pivoting); energy and inner are in the indefinite S1 form, normalized by |S1|: not an energy or a norm"* ]] ||
		fail "$stderr"
	# every solve line names umfpack with its condition estimate
	run grep -c "; umfpack.* rcond " <<< "$stderr"
	[ "$output" -ge 3 ] || fail "$stderr"
	if grep -q "cholmod\|; amg" <<< "$stderr"; then fail "$stderr"; fi
	# the report file carries the same line, and its energies are
	# <p,p>_S / |V|^2_|S|
	hodge-split -q -r "$T/rep" -F "$T/V.mtx" -i "$T/ops" > "$T/out"
	grep -q "^star indefinite: S1 circumcentric 31 negative of 3997, " "$T/rep"
	run indef energy "$T/out" "$T/V.mtx" "$T/rep"
	assert_success
	# a positive star has no such line
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/pos"
	hodge-split -q -r "$T/rep2" -F "$T/V.mtx" -i "$T/pos" > /dev/null
	if grep -q "indefinite" "$T/rep2"; then fail "$(cat "$T/rep2")"; fi
}

@test "indefinite: a definite-only solver is refused, umfpack forced works" {
	ops torus.msh
	field random "$T/ops" "$T/V.mtx" 1 1
	for s in cholmod amg; do
		if ! has_solver "$s"; then
			# not built in: the usage error of any build without it
			fails_cleanly 2 hodge-split -q --solver "$s" \
			    -F "$T/V.mtx" -i "$T/ops"
			continue
		fi
		fails_cleanly 3 hodge-split -q --solver "$s" -F "$T/V.mtx" -i "$T/ops"
		[[ "$stderr" == "hodge-split: --solver $s needs a definite system, but the star has negative entries"* ]] ||
			fail "$stderr"
	done
	hodge-split -q --solver umfpack -F "$T/V.mtx" -i "$T/ops" > "$T/out"
	run indef inner "$T/out" "$T/V.mtx" 1e-12
	assert_success
	# and on a positive star umfpack is a solver like the others
	hodge-ops -q "$MESHES/torus.msh" > "$T/pos"
	run --separate-stderr hodge-split -v --solver umfpack -F "$T/V.mtx" -i "$T/pos"
	assert_success
	[[ "$stderr" == *"; umfpack n "* ]] || fail "$stderr"
}

@test "indefinite: the eigen route is refused naming the star and the entry; the eigen-free bases have the Betti dimensions" {
	ops torus-cavity.msh
	fails_cleanly 3 hodge-harm -i "$T/ops" 1t
	[[ "$stderr" == "hodge-harm: "*"S1 (circumcentric) has 31 negative entries (first: edge "*", -"*"): L1t would be indefinite, and the eigen route needs a definite mass S1 (shift-invert): use -a free"* ]] ||
		fail "$stderr"
	fails_cleanly 3 hodge-harm -S 4 -i "$T/ops" 1n
	[[ "$stderr" == *"-S needs a definite mass S1"* ]] || fail "$stderr"
	run --separate-stderr hodge-harm -a free -i "$T/ops" 1t 1n 2t 2n
	assert_success
	for b in "H1t: dim 1" "H1n: dim 1" "H2t: dim 1" "H2n: dim 1"; do
		[[ "$stderr" == *"$b, "*"eigen-free"* ]] || fail "$b: $stderr"
	done
}

@test "indefinite: hodge-solve's potentials; Newtonian inputs and mixed conditions refused" {
	ops torus.msh
	field random "$T/ops" "$T/V.mtx" 1 1
	run --separate-stderr hodge-solve -F "$T/V.mtx" -i "$T/ops"
	assert_success
	[[ "$stderr" == *"indefinite, solved by LU (umfpack)"* ]] || fail "$stderr"
	for m in tangential normal; do
		fails_cleanly 3 hodge-split -q -m "$m" -F "$T/V.mtx" -i "$T/ops"
		[[ "$stderr" == *"-m $m with a star that has negative entries is not supported"* ]] ||
			fail "$stderr"
	done
}

@test "indefinite: hodge-solve -w t|n, 1- and 2-forms, equal to scipy's Newtonian potential (the harmonic part off in S_k)" {
	# torus: kernels of L1t and L2n (b = 1 1 0); torus-cavity: all four
	for m in torus.msh torus-cavity.msh; do
		ops "$m"
		for k in 1 2; do
			field random "$T/ops" "$T/V.mtx" 2 $k
			for w in t n; do
				hodge-solve -q -N -w $w -k $k -F "$T/V.mtx" \
				    -i "$T/ops" > "$T/w"
				run indef newton "$T/ops" "$T/V.mtx" "$T/w" $w 1e-10
				echo "$m k=$k -w $w: $output" >&3
				assert_success
			done
		done
	done
}

@test "indefinite: a kernel the Betti numbers do not account for is a singular LU, refused naming the system" {
	# one interior vertex (a tet split at a point inside): L0n is 1 x 1,
	# the sum of S1 over its 4 edges, which +1 -1 +1 -1 makes 0
	printf '5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 0.25 0.25 0.25\n' > "$T/m.node"
	printf '4 4 0\n1 5 2 3 4\n2 1 5 3 4\n3 1 2 5 4\n4 1 2 3 5\n' > "$T/m.ele"
	hodge-ops -q -s diagonal "$T/m.node" > "$T/pos"
	indef singular "$T/pos" "$T/ops"
	hodge-field -q -i "$T/ops" 1 0 0 > "$T/f"
	fails_cleanly 3 hodge-split -q -k 1 -i "$T/f"
	[[ "$stderr" == "hodge-split: the 1 x 1 indefinite system of alpha is singular in LU (UMFPACK rcond 0, below 2e-13): its kernel is larger than the Betti numbers say" ]] ||
		fail "$stderr"
	# the same mesh with its positive star splits
	hodge-field -q -i "$T/pos" 1 0 0 | hodge-split -q -k 1 > /dev/null
}

@test "indefinite: a nearly singular indefinite Laplacian (cube-pi-2's tet graph) is refused, not passed on" {
	# S2 entries near 0 make S3 D2 S2^-1 D2^T S3 nearly singular: LU's
	# rcond estimate passes (1.7e-12), refinement stalls at 2.6e-6.  The
	# system is L_{3,t}, beta's (named beta_n here until 2026-12-22)
	ops cube-pi-2.msh
	field random "$T/ops" "$T/V2.mtx" 1 2
	fails_cleanly 3 hodge-split -q -F "$T/V2.mtx" -i "$T/ops"
	[[ "$stderr" == "hodge-split: the 13167 x 13167 indefinite system of beta is ill-conditioned: refinement stopped at a relative residual of "*" (UMFPACK rcond "*"): it is nearly singular" ]] ||
		fail "$stderr"
	# the 1-form's scalar route needs only the vertex Laplacians, which
	# are well conditioned there
	field random "$T/ops" "$T/V1.mtx" 1 1
	hodge-split -q -F "$T/V1.mtx" -i "$T/ops" > "$T/out"
	run indef inner "$T/out" "$T/V1.mtx" 1e-12
	assert_success
}
