#!/usr/bin/env bats
# hodge-ops -s galerkin: the Whitney mass matrices (paper Sec. 5.5).

load common

galcheck() {
	"$PYTHON" "$TESTS/lib/check_galerkin.py" "$@"
}

@test "galerkin: constant fields have their exact energy, S_k are SPD, S3 diagonal" {
	for m in torus.msh torus-cavity.msh shell.mesh two-tets.node; do
		hodge-ops -q -s galerkin "$MESHES/$m" |
			hodge-field 0.3 -1.5 2 | hodge-field -k 2 -n W 0.3 -1.5 2 > "$T/s"
		run galcheck energy "$T/s" 0.3 -1.5 2
		assert_success
		grep -q '^%hodge name=S1 .*kind=galerkin' "$T/s"
		grep -q '^%%MatrixMarket matrix coordinate real symmetric' "$T/s"
	done
}

@test "galerkin: Maxwell and Dirichlet eigenvalues of the cube [0,pi]^3 converge" {
	# exact: Maxwell 2 2 2 3 3, Dirichlet 3; the diagonal stars stay
	# 3-4% low on these meshes (hodge-ops.1, ACCURACY)
	hodge-ops -q -s galerkin "$MESHES/cube-pi-1.msh" > "$T/g1"
	hodge-ops -q -s galerkin "$MESHES/cube-pi-2.msh" > "$T/g2"
	hodge-ops -q "$MESHES/cube-pi-2.msh" > "$T/d2"
	e1=$(galcheck spectrum "$T/g1" 5)
	e2=$(galcheck spectrum "$T/g2" 5)
	d2=$(galcheck spectrum "$T/d2" 5)
	echo "galerkin 1.7K: $e1" >&3
	echo "galerkin 13K:  $e2" >&3
	echo "default 13K:   $d2" >&3
	# at 13K tets: within 0.5% (Maxwell) and 2.5% (Dirichlet)
	awk -v s="$e2" 'BEGIN { n = split(s, a, " ")
		split("2 2 2 3 3", w, " ")
		for (i = 1; i <= 5; i++) { r = a[i + 1] / w[i] - 1
			if (r < -0.005 || r > 0.005) exit 1 }
		r = a[8] / 3 - 1; if (r < -0.025 || r > 0.025) exit 1 }'
	# converging: the error of every value falls by more than 3x from
	# 1.7K to 13K tets (h halves: order 2 gives 4x)
	awk -v a="$e1" -v b="$e2" 'BEGIN { split(a, x, " "); split(b, y, " ")
		split("2 2 2 3 3 x 3", w, " ")
		for (i = 2; i <= 8; i++) { if (i == 7) continue
			ex = x[i] - w[i - 1]; ey = y[i] - w[i - 1]
			if (ex < 0) ex = -ex; if (ey < 0) ey = -ey
			if (!(ey * 3 < ex)) exit 1 } }'
	# and closer than the default diagonal star on the same mesh
	awk -v g="$e2" -v d="$d2" 'BEGIN { split(g, x, " "); split(d, y, " ")
		exit !((2 - x[2]) < (2 - y[2])) }'
}

@test "galerkin: the stages say they take diagonal stars only, for now" {
	hodge-ops -q -s galerkin "$MESHES/torus.msh" > "$T/s"
	fails_cleanly 1 hodge-lap -i "$T/s" 1t
	[[ "$stderr" == *"kind galerkin): off-diagonal entry"*"diagonal stars only"* ]] ||
		fail "$stderr"
	# hodge-get and scipy read them
	hodge-get -i "$T/s" S1 > "$T/S1.mtx"
	"$PYTHON" -c "import scipy.io, sys; m = scipy.io.mmread(sys.argv[1]); assert m.shape == (3327, 3327)" "$T/S1.mtx"
}
