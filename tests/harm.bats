#!/usr/bin/env bats
# hodge-harm: harmonic bases by both routes, their checks, spectra.

load common

FIXTURES="ball.msh torus.msh shell.mesh torus-cavity.msh two-tunnels.msh
two-balls.msh torus_tet.node"

harmcheck() {
	"$PYTHON" "$TESTS/lib/check_harm.py" "$@"
}

@test "hodge-harm: dimensions = Betti numbers, H^T S H = I, L H = 0, both routes agree" {
	for f in $FIXTURES; do
		# check_harm.py models the diagonal stars; the Galerkin
		# bases are checked in galerkin.bats
		hodge-ops -q -s diagonal "$MESHES/$f" > "$T/ops"
		hodge-harm -q -i "$T/ops" 0t 0n 1t 1n 2t 2n 3t 3n > "$T/e" ||
			fail "$f: eigen route failed"
		hodge-harm -q -a free -i "$T/ops" 0t 0n 1t 1n 2t 2n 3t 3n > "$T/f" ||
			fail "$f: free route failed"
		run harmcheck "$T/e" "$T/f"
		[ "$status" -eq 0 ] || fail "$f: $output"
	done
}

@test "hodge-harm: the torus with a cavity has one field in each space" {
	hodge-ops -q "$MESHES/torus-cavity.msh" | hodge-harm -q -N > "$T/h"
	run bash -c "hodge-get -l -i '$T/h' | cut -f 1,5"
	assert_output "H1t	3997x1
H1n	2287x1
H1n_rows	2287x1
H2t	5930x1
H2n	4790x1
H2n_rows	4790x1"
}

@test "hodge-harm: -a auto (the default) is the eigen route on a bundled mesh, the free route above 30,000 k-simplices" {
	"$TOP/scripts/genmesh" -H -n 30000 -o "$T/m" 2>/dev/null
	hodge-ops -q "$T/m.node" > "$T/ops"
	n=$(hodge-get -i "$T/ops" -l | awk '$1 == "edges" { split($5, a, "x"); print a[1] }')
	[ "$n" -gt 30000 ] || fail "$n edges"
	hodge-harm -N -q -i "$T/ops" > "$T/auto"
	hodge-harm -N -q -a free -i "$T/ops" | cmp - "$T/auto"
	run grep -c '^%hodge name=H[12][tn] .*kind=free$' "$T/auto"
	assert_output 4
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/small"
	hodge-harm -N -q -i "$T/small" > "$T/auto"
	hodge-harm -N -q -a eigen -i "$T/small" | cmp - "$T/auto"
	run grep -c '^%hodge name=H[12][tn] .*kind=eigen$' "$T/auto"
	assert_output 4
	# -S is the eigen route's whatever the size
	hodge-harm -N -q -S 3 -i "$T/small" 1t | hodge-get -l | grep -q '^spec1t_values' ||
		fail "no spectrum"
}

@test "hodge-harm: a wrong Betti number is caught by both routes" {
	# claim beta1 = 2 on a solid torus (beta0 and beta2 stay consistent)
	hodge-ops -q "$MESHES/torus.msh" |
		awk '/^%hodge name=betti/ { b = 1 } b && /^[0-9]+$/ && ++n == 2 { $0 = 2 } { print }' > "$T/ops"
	hodge-get -i "$T/ops" betti | tail -n 4 | tr '\n' ' ' | grep -q '^1 2 0 0 '
	fails_cleanly 3 hodge-harm -i "$T/ops" 1t
	[[ "$stderr" == *"1 near-zero eigenvalues"*"Betti number says 2"* ]] || fail "$stderr"
	fails_cleanly 3 hodge-harm -a free -i "$T/ops" 1t
	[[ "$stderr" == *"expected 2"* ]] || fail "$stderr"
}

@test "hodge-harm: an indefinite star is refused by the eigen route, saying why" {
	hodge-ops -q -s circumcentric "$MESHES/torus_tet.node" > "$T/ops"
	fails_cleanly 3 hodge-harm -i "$T/ops" 1t
	[[ "$stderr" == "hodge-harm: "*"S1 (circumcentric) has 24 negative entries (first: edge 1, "*"): L1t would be indefinite, and the eigen route needs a definite mass S1 (shift-invert): use -a free"* ]] ||
		fail "$stderr"
}

@test "hodge-harm: the report gives dimension, eigenvalues and gap" {
	run --separate-stderr bash -c "hodge-ops -q '$MESHES/torus.msh' | hodge-harm -N 1t"
	assert_success
	[[ "$stderr" == "hodge-harm: H1t: dim 1, 3327 rows, eigen: "*" | "*"; gap "* ]] || fail "$stderr"
}

@test "hodge-harm: L1n spectrum on the cube [0,pi]^3 approaches the Maxwell and Dirichlet eigenvalues" {
	# exact: 2 2 2 3 3 3 5 5 5 5 5 5 (curl: 2 x3, 3 x2, 5 x6; grad: 3)
	# tolerance 6%: the diagonal unsigned star is 3-5% low on these meshes
	# (measured at 1.7K, 13K, 105K tets; see hodge-harm.1, ACCURACY)
	hodge-ops -q "$MESHES/cube-pi-2.msh" | hodge-harm -q -N -S 12 1n > "$T/s"
	run bash -c "hodge-get -i '$T/s' spec1n_values | grep -v '^%' | tail -n +2"
	echo "$output" | awk 'BEGIN { split("2 2 2 3 3 3 5 5 5 5 5 5", x) }
		{ r = ($1 - x[NR]) / x[NR]; if (r < 0) r = -r; if (r > 0.06) bad = 1 }
		END { exit bad || NR != 12 }' || fail "eigenvalues: $output"
}

@test "hodge-harm: usage errors exit 2 with empty stdout" {
	hodge-ops -q "$MESHES/ball.msh" > "$T/ops"
	fails_cleanly 2 hodge-harm -i "$T/ops" 4t
	fails_cleanly 2 hodge-harm -i "$T/ops" -a nosuch
	fails_cleanly 2 hodge-harm -i "$T/ops" -S 0
	fails_cleanly 2 hodge-harm -i "$T/ops" -a free -S 3
	fails_cleanly 2 hodge-harm -i "$T/ops" --route
	assert_equal "$stderr" "hodge-harm: --route wants an argument (route); try 'hodge-harm -h'"
	run hodge-harm -h
	assert_success
	assert_output --partial "usage: hodge-harm"
}
