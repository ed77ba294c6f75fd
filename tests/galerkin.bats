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
	hodge-ops -q -s diagonal "$MESHES/cube-pi-2.msh" > "$T/d2"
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

# A Galerkin stream of MESH ($1) with the 1-form V and the 2-form W, in $2.
galstream() {
	hodge-ops -q -s galerkin "$MESHES/$1" |
		hodge-field 'y + x*z' 'z*x - 1' 'sin(2*x) + y*y' |
		hodge-field -k 2 -n W 'x*y' 'z' 'sin(z) + x' > "$2"
}

@test "galerkin: hodge-split of a 1-form (scalar route) agrees with an independent scipy decomposition" {
	# (b0 b1 b2) = (1 1 1), (1 2 0), (2 0 0), (1 0 1)
	for m in torus-cavity.msh two-tunnels.msh two-balls.msh shell.mesh; do
		galstream $m "$T/s"
		hodge-split -i "$T/s" -r "$T/rep" > "$T/p"
		run galcheck split "$T/p"
		echo "$m: $output" >&3
		assert_success
		# the report: S1 inner products, the Betti numbers as dims
		awk '/max_inner/ { if ($4 > 1e-12) exit 1 }' "$T/rep"
		set -- $(hodge-get -i "$T/s" betti | grep -v '^%' | tail -n +2)
		grep -q "bases H1t $2 H1n $3 (computed)" "$T/rep"
	done
}

@test "galerkin: the paper route (beta by the modified system of Sec. 5.5) gives the scalar route's parts" {
	galstream torus-cavity.msh "$T/s"
	hodge-split -q -i "$T/s" > "$T/scalar"
	hodge-split -a paper -i "$T/s" -r "$T/rep" > "$T/paper"
	grep -q 'potentials computed, paper route' "$T/rep"
	run galcheck routes "$T/scalar" "$T/paper"
	echo "scalar vs paper: $output" >&3
	assert_success
	run galcheck split "$T/paper"
	assert_success
	# beta solves its system to round-off
	awk '/residual alpha/ { x = $15; sub(";", "", x); if (!(x + 0 < 1e-12)) exit 1 }' "$T/rep"
}

@test "galerkin: harmonic bases by both routes, in S1; the eigen route counts the Betti numbers" {
	galstream torus-cavity.msh "$T/s"
	for a in eigen free; do
		hodge-harm -q -a $a -i "$T/s" 1t 1n > "$T/h$a"
		run galcheck harm "$T/h$a"
		assert_success
	done
	# a split with the stream's eigen bases: the parts of its own
	hodge-split -q -i "$T/heigen" > "$T/p1"
	hodge-split -q -i "$T/s" > "$T/p2"
	run galcheck routes "$T/p1" "$T/p2"
	assert_success
	# one near-zero eigenvalue each (b1 = b2 = 1), then the gap
	run --separate-stderr hodge-harm -i "$T/s" 1t 1n
	assert_success
	[[ "$stderr" == *"H1t: dim 1, 3997 rows, eigen: "*" | "*"H1n: dim 1, "*" | "* ]] ||
		fail "$stderr"
}

@test "galerkin: hodge-harm -S: the Maxwell eigenvalues are scipy's, the Dirichlet one too" {
	hodge-ops -q -s galerkin "$MESHES/cube-pi-1.msh" > "$T/s"
	want=$(galcheck spectrum "$T/s" 5)
	hodge-harm -q -S 8 -i "$T/s" 1n 0n > "$T/h"
	got=$(hodge-get -i "$T/h" spec1n_values | grep -v '^%' | tail -n +2 | tr '\n' ' ')
	d=$(hodge-get -i "$T/h" spec0n_values | grep -v '^%' | sed -n 2p)
	echo "scipy: $want" >&3
	echo "hodge-harm: $got | $d" >&3
	# every Maxwell value of scipy is among them (the others are the
	# gradients of the substitute for S0^-1), and the Dirichlet one
	awk -v w="$want" -v g="$got" -v d="$d" 'BEGIN {
		n = split(w, x, " "); m = split(g, y, " ")
		for (i = 2; i <= 6; i++) { ok = 0
			for (j = 1; j <= m; j++) { r = y[j] / x[i] - 1
				if (r < 1e-6 && r > -1e-6) ok = 1 }
			if (!ok) exit 1 }
		r = d / x[8] - 1; exit !(r < 1e-6 && r > -1e-6) }'
}

@test "galerkin: hodge-lap: the true sparse stars and, for S_{k-1}^-1, the substitute (kind subst-S)" {
	galstream torus-cavity.msh "$T/s"
	hodge-lap -q -i "$T/s" 0t 1t 1n 2t > "$T/l"
	run galcheck lap "$T/l"
	assert_success
	grep -q '^%hodge name=L1t .*kind=subst-S0' "$T/l"
	grep -q '^%hodge name=L2t .*kind=subst-S1' "$T/l"
	run grep -c '^%hodge name=L0t .*kind=' "$T/l"
	assert_output 0
}

@test "galerkin: hodge-solve's 1-form potentials, read back by hodge-split" {
	galstream torus-cavity.msh "$T/s"
	hodge-split -q -i "$T/s" > "$T/p2"
	for a in scalar paper; do
		hodge-solve -q -a $a -i "$T/s" > "$T/pot"
		hodge-split -i "$T/pot" -r "$T/rep" > "$T/p1"
		grep -q "potentials stream, $a route" "$T/rep"
		run galcheck routes "$T/p1" "$T/p2"
		assert_success
	done
}

@test "galerkin: hodge-split of a 2-form (mixed tet-graph solves) agrees with an independent scipy decomposition" {
	for m in torus-cavity.msh two-tunnels.msh two-balls.msh shell.mesh; do
		galstream $m "$T/s"
		hodge-split -v -f W -i "$T/s" -r "$T/rep" > "$T/p" 2> "$T/err"
		# torus-cavity has both bases: the potentials' solves reuse the
		# preconditioner factored for them
		[ $m != torus-cavity.msh ] ||
			[ "$(grep -c 'MINRES steps in [1-9] rounds.*preconditioner cholmod (reused)' "$T/err")" = 2 ] ||
			fail "$(cat "$T/err")"
		run galcheck split2 "$T/p"
		echo "$m: $output" >&3
		assert_success
		awk '/max_inner/ { if ($4 > 1e-12) exit 1 }' "$T/rep"
		set -- $(hodge-get -i "$T/s" betti | grep -v '^%' | tail -n +2)
		grep -q "bases H2t $3 H2n $2 (computed)" "$T/rep"
		# the paper route: the same parts
		hodge-split -q -a paper -f W -i "$T/s" > "$T/pp"
		run galcheck routes "$T/p" "$T/pp"
		assert_success
	done
}

@test "galerkin: 2-form bases by both routes, and potentials read back from hodge-solve" {
	galstream torus-cavity.msh "$T/s"
	for a in eigen free; do
		hodge-harm -q -a $a -i "$T/s" 2t 2n > "$T/h$a"
		run galcheck harm "$T/h$a"
		assert_success
		assert_output "H2t H2n"
	done
	hodge-split -q -f W -i "$T/s" > "$T/p2"
	for a in scalar paper; do
		hodge-solve -q -a $a -f W -i "$T/heigen" > "$T/pot"
		hodge-split -f W -i "$T/pot" -r "$T/rep" > "$T/p1"
		grep -q "bases H2t 1 H2n 1 (stream); potentials stream, $a route" "$T/rep"
		# the stream potentials' residuals, checked without S2^-1
		awk '/residual/ { for (i = 1; i <= NF; i++) if ($i == "beta") {
			x = $(i + 1); sub(";", "", x); if (!(x + 0 < 1e-12)) exit 1 } }' "$T/rep"
		run galcheck routes "$T/p1" "$T/p2"
		assert_success
	done
}

@test "galerkin: the potentials of eta and of the harmonic parts (hodge-solve -e -p) reproduce their fields" {
	galstream torus-cavity.msh "$T/s"
	hodge-split -q -i "$T/s" | hodge-solve -q -e -p > "$T/e1"
	run galcheck extra "$T/e1" 1
	assert_success
	hodge-split -q -f W -i "$T/s" | hodge-solve -q -f W -e -p > "$T/e2"
	run galcheck extra "$T/e2" 2
	assert_success
}

@test "galerkin: -m tangential and normal give the five parts' sums (1- and 2-forms)" {
	galstream torus-cavity.msh "$T/s"
	for k in 1 2; do
		f=V; [ $k = 1 ] || f=W
		hodge-split -q -f $f -i "$T/s" > "$T/five"
		hodge-split -q -m tangential -f $f -i "$T/s" > "$T/t"
		run galcheck newton "$T/five" "$T/t" $k tangential
		assert_success
		# a normal field: d_alpha + h_n of the five parts
		"$PYTHON" -c "import sys, numpy, scipy.io, hodgeio
a = hodgeio.load(sys.argv[1])
scipy.io.mmwrite(sys.argv[2], numpy.asarray(a['d_alpha'][1], float) +
                 numpy.asarray(a['h_n'][1], float))" "$T/five" "$T/x.mtx"
		hodge-split -q -m normal -k $k -F "$T/x.mtx" -i "$T/s" > "$T/n"
		run galcheck newton "$T/five" "$T/n" $k normal
		assert_success
	done
}

@test "galerkin: a sparse star that is not symmetric, or lacks a diagonal entry, is refused" {
	hodge-ops -q -s galerkin "$MESHES/torus.msh" | hodge-field 1 0 0 > "$T/s"
	galcheck corrupt "$T/s" asym > "$T/asym" 2> "$T/which"
	read -r _ ij < "$T/which"	# "changed (i,j)"
	ij=${ij#(}; ri=${ij%,*}; rj=${ij#*,}; rj=${rj%)}
	fails_cleanly 1 hodge-split -i "$T/asym"
	[[ "$stderr" == *"object 'S1' (line "*", kind galerkin): entry ($rj,$ri) is "*" but ($ri,$rj) is "*": a star is symmetric" ]] ||
		fail "$stderr"
	galcheck corrupt "$T/s" nodiag > "$T/nodiag"
	fails_cleanly 1 hodge-split -i "$T/nodiag"
	[[ "$stderr" == *"object 'S1' (line "*", kind galerkin): row 6 has no diagonal entry" ]] ||
		fail "$stderr"
	# hodge-get and scipy still read a good one
	hodge-get -i "$T/s" S1 > "$T/S1.mtx"
	"$PYTHON" -c "import scipy.io, sys; m = scipy.io.mmread(sys.argv[1]); assert m.shape == (3327, 3327)" "$T/S1.mtx"
}

@test "galerkin: the Helmholtz and Friedrichs modes group the five parts of the sparse S1" {
	galstream torus-cavity.msh "$T/s"
	hodge-split -q -N -i "$T/s" > "$T/five"
	for m in helmholtz-grad helmholtz-curl friedrichs-t friedrichs-n; do
		hodge-split -q -N -m $m -i "$T/s" > "$T/$m"
	done
	"$PYTHON" - "$T" <<'EOF'
import sys
import numpy as np
import hodgeio
t = sys.argv[1]
f = {n: np.asarray(m, float) for n, (_, m) in hodgeio.load(t + "/five").items()}
want = {"helmholtz-grad": {"grad": ["d_alpha", "h_n", "eta"],
                           "curl": ["delta_beta", "h_t"]},
        "helmholtz-curl": {"grad": ["d_alpha", "h_n"],
                           "curl": ["delta_beta", "h_t", "eta"]},
        "friedrichs-t": {"h_t_eta": ["h_t", "eta"], "h_n": ["h_n"]},
        "friedrichs-n": {"h_n_eta": ["h_n", "eta"], "h_t": ["h_t"]}}
for mode, groups in want.items():
    g = hodgeio.load(t + "/" + mode)
    for name, parts in groups.items():
        d = np.asarray(g[name][1], float) - sum(f[p] for p in parts)
        assert abs(d).max() <= 1e-15 * abs(f["eta"]).max(), (mode, name)
EOF
}

# hodge-solve -w t and n of V (a 1-form) and W (a 2-form) in $T/s,
# each checked against the true system; $1 names the case.
wpot_all() {
	local k f w mode
	for k in 1 2; do
		f=V; [ $k = 1 ] || f=W
		for w in t n; do
			mode=tangential; [ $w = t ] || mode=normal
			hodge-solve -q -w $w -f $f -i "$T/s" > "$T/w"
			run galcheck wpot "$T/w" $k $mode $f
			echo "$1 $f -w $w: $output" >&3
			assert_success
		done
	done
}

@test "galerkin: hodge-solve -w t|n, the true Newtonian potential (true S_{k-1}^-1), 1- and 2-forms" {
	# b = (1 1 1), (1 2 0), (1 0 1): harmonic parts to take off in both
	for m in torus-cavity.msh two-tunnels.msh shell.mesh; do
		hodge-ops -q -s galerkin "$MESHES/$m" |
			hodge-field 'y + x*z' 'z*x - 1' 'sin(2*x) + y*y' x 'y*y' z |
			hodge-field -k 2 -n W 'x*y' 'z' 'sin(z) + x' > "$T/s"
		wpot_all "$m"
	done
	# the kernel from the stream's bases (hodge-harm) instead
	hodge-ops -q -s galerkin "$MESHES/two-tunnels.msh" | hodge-harm -q -a free |
		hodge-field 'y + x*z' 'z*x - 1' 'sin(2*x) + y*y' |
		hodge-field -k 2 -n W 'x*y' 'z' 'sin(z) + x' > "$T/s"
	wpot_all "two-tunnels, bases read,"
}

@test "galerkin: a sliver (volume ratio 6e-8): the S2 solves Jacobi-CG cannot finish are factored, the split keeps its targets" {
	"$PYTHON" "$TESTS/lib/grid_mesh.py" ring "$T/ring"
	"$PYTHON" "$TESTS/lib/sliver.py" "$T/ring" "$T/sl"
	hodge-ops -q -s galerkin "$T/sl.node" |
		hodge-field -k 2 x 'y*z' 'z+x' > "$T/s"
	hodge-split -v -i "$T/s" -r "$T/rep" 2> "$T/err" > /dev/null
	# at least one S2 solve went to the factorization
	awk 'match($0, /[0-9]+ by Cholesky/) { n += substr($0, RSTART) + 0 }
	    END { exit !(n > 0) }' "$T/err" || fail "$(cat "$T/err")"
	awk '/max_inner/ { if (!($4 <= 1e-12 && $6 <= 1e-11)) exit 1 }' \
	    "$T/rep" || fail "$(cat "$T/rep")"
}

@test "galerkin: the 2-form tet-graph MINRES with one AMG V-cycle as preconditioner (--solver amg), refined, gives scipy's parts" {
	galstream torus-cavity.msh "$T/s"
	if ! hodge-split -v --solver amg -f W -i "$T/s" 2> "$T/err" > "$T/p" &&
	    grep -q 'not built in' "$T/err"; then
		skip "built without hypre (make HYPRE=0)"
	fi
	grep -q "MINRES steps in [2-9] rounds.*preconditioner amg, [1-9][0-9]* V-cycles" \
	    "$T/err" || fail "$(cat "$T/err")"
	run galcheck split2 "$T/p"
	echo "$output" >&3
	assert_success
}
