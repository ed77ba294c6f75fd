#!/usr/bin/env bats
# hodge-solve and hodge-split: the five parts and their checks.

load common

FIXTURES="ball.msh torus.msh shell.mesh torus-cavity.msh two-tunnels.msh
two-balls.msh torus_tet.node"

field() { "$PYTHON" "$TESTS/lib/make_field.py" "$@"; }
splitcheck() { "$PYTHON" "$TESTS/lib/check_split.py" "$@"; }
# check_split.py and check_extra.py model the diagonal stars: the tests
# that use them take -s diagonal (galerkin*.bats check the Galerkin star)

# split FIELD.mtx [options]: ops in $T/ops, all objects out in $T/out
split() {
	local f=$1
	shift
	hodge-split -q -F "$f" "$@" -i "$T/ops" > "$T/out"
}

@test "hodge-split: orthogonal parts that add up to the input, every fixture, 1- and 2-forms" {
	for m in $FIXTURES; do
		hodge-ops -q -s diagonal "$MESHES/$m" > "$T/ops"
		for k in 1 2; do
			field random "$T/ops" "$T/V.mtx" 3 "$k"
			split "$T/V.mtx"
			run splitcheck parts "$T/out" "$T/V.mtx"
			[ "$status" -eq 0 ] || fail "$m, $k-form: $output"
		done
	done
}

@test "hodge-split: the report's inner products agree with an independent check" {
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/ops"
	field random "$T/ops" "$T/V.mtx" 2 1
	hodge-split -N -F "$T/V.mtx" -r "$T/rep" -i "$T/ops" > /dev/null
	grep -c '^column [12] max_inner' "$T/rep" | grep -qx 2
	awk '$3 == "max_inner" && $4 > 1e-10 { bad = 1 } END { exit bad }' "$T/rep"
	# every part is present in a generic field
	awk '$3 == "energy" { for (i = 5; i <= NF; i += 2) if ($i <= 0) bad = 1 } END { exit bad }' "$T/rep"
	grep -q '^dims d_alpha 176 delta_beta 3249 h_t 1 h_n 1 eta 570$' "$T/rep"
}

@test "hodge-split: each part's space has the dimension of the paper's Table 1" {
	for shape in ring hollow; do
		"$PYTHON" "$TESTS/lib/grid_mesh.py" "$shape" "$T/$shape"
		hodge-ops -q "$T/$shape.node" > "$T/ops"
		for k in 1 2; do
			field identity "$T/ops" "$T/I.mtx" "$k"
			split "$T/I.mtx"
			want=$(splitcheck table1 "$T/ops" "$k")
			got=$(splitcheck ranks "$T/out" "$T/I.mtx")
			[ "$got" = "$want" ] || fail "$shape $k-form: ranks $got, Table 1 $want"
		done
	done
}

@test "hodge-split: fields built to lie in one part land there" {
	hodge-ops -q -s diagonal "$MESHES/torus-cavity.msh" | hodge-harm -q > "$T/ops"
	field grad0 "$T/ops" "$T/V.mtx"
	split "$T/V.mtx"
	splitcheck slot "$T/out" d_alpha
	for h in H1t:h_t H1n:h_n; do
		field harmonic "$T/ops" "$T/V.mtx" "${h%%:*}"
		split "$T/V.mtx"
		splitcheck slot "$T/out" "${h#*:}" || fail "$h"
	done
	field eta "$T/ops" "$T/V.mtx"
	split "$T/V.mtx"
	splitcheck slot "$T/out" eta
	# 2-forms: the harmonic bases of faces
	for h in H2t:h_t H2n:h_n; do
		field harmonic "$T/ops" "$T/V.mtx" "${h%%:*}"
		split "$T/V.mtx"
		splitcheck slot "$T/out" "${h#*:}" || fail "$h"
	done
}

@test "hodge-split: splitting a part returns it whole in its own slot" {
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/ops"
	for k in 1 2; do
		field random "$T/ops" "$T/V.mtx" 1 "$k"
		split "$T/V.mtx"
		for p in d_alpha delta_beta h_t h_n eta; do
			hodge-get -i "$T/out" "$p" > "$T/P.mtx"
			hodge-split -q -N -F "$T/P.mtx" -i "$T/ops" > "$T/again"
			splitcheck slot "$T/again" "$p" || fail "$k-form: $p"
		done
	done
}

@test "hodge-split: several columns give what one column at a time gives" {
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/ops"
	field random "$T/ops" "$T/V.mtx" 3 1
	split "$T/V.mtx"
	"$PYTHON" -c "
import scipy.io, numpy as np
V = np.asarray(scipy.io.mmread('$T/V.mtx'))
for j in range(3):
    scipy.io.mmwrite('$T/V%d.mtx' % j, V[:, j:j+1])
"
	for j in 0 1 2; do
		hodge-split -q -N -F "$T/V$j.mtx" -i "$T/ops" > "$T/one$j"
	done
	"$PYTHON" -c "
import sys; sys.path.insert(0, '$TESTS/lib')
import hodgeio, numpy as np
a = hodgeio.load('$T/out')
for p in ['d_alpha', 'delta_beta', 'h_t', 'h_n', 'eta']:
    for j in range(3):
        b = hodgeio.load('$T/one%d' % j)
        x, y = np.asarray(a[p][1])[:, j], np.asarray(b[p][1])[:, 0]
        assert abs(x - y).max() <= 1e-10 * max(abs(x).max(), 1e-300), (p, j)
"
}

@test "hodge-split: Helmholtz and Friedrichs groupings are orthogonal and complete" {
	hodge-ops -q -s diagonal "$MESHES/torus-cavity.msh" > "$T/ops"
	field random "$T/ops" "$T/V.mtx" 1 1
	for mode in helmholtz-grad helmholtz-curl friedrichs-t friedrichs-n; do
		split "$T/V.mtx" -m "$mode"
		run splitcheck parts "$T/out" "$T/V.mtx" "$mode"
		[ "$status" -eq 0 ] || fail "$mode: $output"
	done
}

@test "hodge-solve | hodge-split: potentials passed down the pipe are used, and agree" {
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/ops"
	field random "$T/ops" "$T/V.mtx" 2 2
	hodge-split -q -N -F "$T/V.mtx" -i "$T/ops" > "$T/b"
	for a in paper scalar; do
		hodge-solve -q -a "$a" -F "$T/V.mtx" -i "$T/ops" > "$T/pot.$a"
		run --separate-stderr hodge-split -N -F "$T/V.mtx" -i "$T/pot.$a"
		[[ "$stderr" == *"potentials stream, $a route"* ]] || fail "$stderr"
		echo "$output" > "$T/a"
		splitcheck same "$T/a" "$T/b"
	done
	# alpha vanishes nowhere it should not exist: one row per interior edge
	run bash -c "hodge-get -l -i '$T/pot.paper' | awk '\$1 == \"alpha\" { print \$5 }'"
	assert_output "2287x2"
	# the scalar route of a 2-form: beta and beta_n on the tets, no alpha
	run bash -c "hodge-get -l -i '$T/pot.scalar' | awk '\$1 ~ /^(alpha|beta|beta_n)\$/ { print \$1, \$5 }' | sort"
	assert_output "beta 2680x2
beta_n 2680x2"
}

@test "hodge-split -a scalar|paper: the two routes give the same parts on every fixture" {
	# the scalar route solves only L0n, L0t (1-forms), L3t, L3n
	# (2-forms); the paper's needs L2t or L1n.  Same parts to 1e-10 of
	# |V| in S_k, and the exactness targets on both
	for m in ball.msh cube-pi-2.msh tee.msh torus.msh torus-cavity.msh \
	    tube.msh two-balls.msh two-tunnels.msh shell.mesh torus_tet.node; do
		hodge-ops -q -s auto "$MESHES/$m" > "$T/ops"
		for k in 1 2; do
			hodge-field -k "$k" 'sin(3*x)*y+z' 'cos(2*y)*x' \
			    'x*y*z+exp(z)' < "$T/ops" > "$T/in"
			for a in scalar paper; do
				hodge-split -a "$a" -r "$T/rep.$a" < "$T/in" > "$T/out.$a"
				awk '$3 == "max_inner" && ($4 > 1e-12 ||
				    $8 > 1e-10 || $10 > 1e-10) { bad = 1 }
				    END { exit bad }' "$T/rep.$a" ||
				    fail "$m $k-form $a: $(cat "$T/rep.$a")"
			done
			grep -q "scalar route" "$T/rep.scalar" || fail "$(cat "$T/rep.scalar")"
			run splitcheck routes "$T/out.scalar" "$T/out.paper" 1e-10
			[ "$status" -eq 0 ] || fail "$m $k-form: $output"
		done
	done
}

@test "hodge-split: the whole pipeline works in one pipe" {
	field random <(hodge-ops -q "$MESHES/torus.msh") "$T/V.mtx" 1 1
	run bash -c "hodge-ops -q '$MESHES/torus.msh' | hodge-lap all | hodge-harm -q |
		hodge-solve -q -F '$T/V.mtx' | hodge-split -q -N -F '$T/V.mtx' | hodge-get -l | cut -f 1"
	assert_success
	assert_output "d_alpha
delta_beta
h_t
h_n
eta"
}

@test "hodge-split: bad fields and options fail cleanly" {
	hodge-ops -q "$MESHES/ball.msh" > "$T/ops"
	"$PYTHON" -c "import scipy.io, numpy as np; scipy.io.mmwrite('$T/bad.mtx', np.ones((7, 1)))"
	fails_cleanly 1 hodge-split -F "$T/bad.mtx" -i "$T/ops"
	[[ "$stderr" == *"7 rows"* ]] || fail "$stderr"
	fails_cleanly 1 hodge-split -i "$T/ops"
	[[ "$stderr" == *"no object named 'V'"* ]] || fail "$stderr"
	fails_cleanly 4 hodge-split -F "$T/none.mtx" -i "$T/ops"
	fails_cleanly 2 hodge-split -m nosuch -i "$T/ops"
	fails_cleanly 2 hodge-split -k 3 -i "$T/ops"
	fails_cleanly 2 hodge-solve -k 0 -i "$T/ops"
	# a star with an entry of 0 (an indefinite one is split:
	# tests/indefinite.bats)
	hodge-ops -q "$MESHES/torus_tet.node" | awk '/name=S1 /{s = 1}
		s && /^[0-9]+ [0-9]+ / {if (++n == 2) {$3 = 0; s = 0}} 1' > "$T/bad"
	field random "$T/bad" "$T/V.mtx" 1 1
	fails_cleanly 3 hodge-split -F "$T/V.mtx" -i "$T/bad"
	run hodge-split -h
	assert_success
	assert_output --partial "usage: hodge-split"
}

@test "hodge-split: mixed conditions, openings unconstrained and walls tangential: dim = openings - 1" {
	for c in tube.msh:2,3:1 tee.msh:2,3,4:2; do
		IFS=: read -r m open want <<< "$c"
		hodge-ops -q -s diagonal "$MESHES/$m" > "$T/ops"
		field random "$T/ops" "$T/V.mtx" 2 1
		hodge-split -N -F "$T/V.mtx" -b t=1 -b u="$open" -r "$T/rep" -i "$T/ops" > "$T/out"
		grep -q "^dims h_t 0 h_n $want " "$T/rep" || fail "$m: $(cat "$T/rep")"
		cat "$T/ops" "$T/out" > "$T/all"
		run splitcheck parts "$T/all" "$T/V.mtx"
		[ "$status" -eq 0 ] || fail "$m: $output"
		# the harmonic part is really there and really harmonic-sized
		awk '$3 == "energy" && $11 <= 0 { bad = 1 } END { exit bad }' "$T/rep"
	done
}

@test "hodge-split: mixed conditions with everything unconstrained are the standard split" {
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/ops"
	field random "$T/ops" "$T/V.mtx" 1 2
	hodge-split -q -N -F "$T/V.mtx" -b u=rest -i "$T/ops" > "$T/a"
	hodge-split -q -N -F "$T/V.mtx" -i "$T/ops" > "$T/b"
	splitcheck same "$T/a" "$T/b"
}

@test "hodge-split: mixed regions must cover the boundary once" {
	hodge-ops -q "$MESHES/tube.msh" > "$T/ops"
	field random "$T/ops" "$T/V.mtx" 1 1
	fails_cleanly 1 hodge-split -F "$T/V.mtx" -b u=2,3 -i "$T/ops"
	[[ "$stderr" == *"is in no region"* ]] || fail "$stderr"
	fails_cleanly 1 hodge-split -F "$T/V.mtx" -b u=2,9 -b t=rest -i "$T/ops"
	[[ "$stderr" == *"no boundary face has tag 9"* ]] || fail "$stderr"
	fails_cleanly 2 hodge-split -F "$T/V.mtx" -b u=2 -b t=2,rest -i "$T/ops"
	fails_cleanly 2 hodge-split -F "$T/V.mtx" -b u=rest -b t=rest -i "$T/ops"
}

@test "hodge-solve -e -p -w t: the potentials of eta, of the harmonic parts, and Newtonian" {
	hodge-ops -q -s diagonal "$MESHES/torus-cavity.msh" > "$T/ops"
	for k in 1 2; do
		field random "$T/ops" "$T/V.mtx" 2 "$k"
		hodge-solve -q -e -p -w t -F "$T/V.mtx" -i "$T/ops" > "$T/pot"
		hodge-split -q -N -F "$T/V.mtx" -i "$T/pot" > "$T/parts"
		run "$PYTHON" "$TESTS/lib/check_extra.py" "$T/pot" "$T/parts" "$T/V.mtx" "$k"
		[ "$status" -eq 0 ] || fail "$k-form: $output"
	done
	# the check can fail: potentials of another field do not reproduce
	field random "$T/ops" "$T/W.mtx" 2 1
	hodge-solve -q -e -p -w t -F "$T/W.mtx" -i "$T/ops" > "$T/potw"
	"$PYTHON" -c "import scipy.io, numpy as np
W = np.asarray(scipy.io.mmread('$T/W.mtx'))
scipy.io.mmwrite('$T/V.mtx', W[:, ::-1] + 0.5)"
	hodge-split -q -N -F "$T/V.mtx" -i "$T/ops" > "$T/parts"
	run "$PYTHON" "$TESTS/lib/check_extra.py" "$T/potw" "$T/parts" "$T/V.mtx" 1
	assert_failure
}

@test "hodge-solve -e -p: the bases it computes reuse the potentials' factorizations" {
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/ops"
	for k in 1 2; do
		field random "$T/ops" "$T/V.mtx" 1 "$k"
		hodge-solve -v -e -p -N -F "$T/V.mtx" -i "$T/ops" 2> "$T/err" > /dev/null
		# each scalar Laplacian (n, kernel) is set up once, then reused
		awk '/phase solve/ && / n [0-9]+ kernel/ {
			key = $0; sub(/.* n /, "", key); sub(/ columns.*/, "", key)
			if ($0 ~ /factored before/) again[key]++; else first[key]++ }
		    END { for (k in first) if (first[k] > 1) bad = 1
			for (k in again) { if (!(k in first)) bad = 1; n++ }
			exit bad || n < 2 }' "$T/err" || fail "$k-form: $(cat "$T/err")"
	done
}

@test "hodge-split -m tangential|normal: three orthogonal parts of specialized inputs" {
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/ops"
	# form convention: any k-form is tangential in the discrete sense; a
	# normal one vanishes on the boundary k-simplices
	for c in 1:tangential:all 1:normal:inner 2:tangential:all 2:normal:inner; do
		IFS=: read -r k mode rows <<< "$c"
		field random "$T/ops" "$T/V.mtx" 2 "$k"
		if [ "$rows" = inner ]; then
			"$PYTHON" -c "
import sys; sys.path.insert(0, '$TESTS/lib')
import hodgeio, numpy as np, scipy.io
o = hodgeio.load('$T/ops')
b = o['boundary$k'][1].ravel().astype(bool)
V = np.asarray(scipy.io.mmread('$T/V.mtx')); V[b] = 0
scipy.io.mmwrite('$T/V.mtx', V)"
		fi
		hodge-split -N -m "$mode" -F "$T/V.mtx" -r "$T/rep" -i "$T/ops" > "$T/out"
		# nothing left over, parts orthogonal
		awk '$3 == "energy" && $13 > 1e-20 { bad = 1 }
			$3 == "max_inner" && $4 > 1e-10 { bad = 1 } END { exit bad }' "$T/rep" ||
			fail "$k-form $mode: $(cat "$T/rep")"
		run bash -c "hodge-get -l -i '$T/out' | cut -f 1 | tr '\n' ' '"
		[[ "$output" == "grad curl "* || "$output" == "curl grad "* ]] || fail "$output"
	done
	# a random 1-form is not normal: what it has on the boundary is left over
	field random "$T/ops" "$T/V.mtx" 1 1
	hodge-split -N -m normal -F "$T/V.mtx" -r "$T/rep" -i "$T/ops" > /dev/null
	awk '$3 == "energy" && $13 > 0.01 { ok = 1 } END { exit !ok }' "$T/rep"
}

@test "hodge-split -b: regions from a label object equal regions from tags" {
	hodge-ops -q "$MESHES/tube.msh" > "$T/ops"
	field random "$T/ops" "$T/V.mtx" 1 1
	{
		cat "$T/ops"
		id=$(grep -o 'mesh=[0-9a-f]*' "$T/ops" | head -n 1)
		echo '%%MatrixMarket matrix array integer general'
		echo "%hodge name=bc $id rows=faces cols=region"
		hodge-get -i "$T/ops" face_tag | grep -v '^%' |
			awk 'NR == 1 { print; next } { print ($1 == 0 ? 0 : $1 == 1 ? 1 : 3) }'
		echo '%hodge end 1'	# it has a mesh id: closed (hodge.5)
	} > "$T/lab"
	hodge-split -q -N -F "$T/V.mtx" -B bc -i "$T/lab" > "$T/a"
	hodge-split -q -N -F "$T/V.mtx" -b t=1 -b u=2,3 -i "$T/ops" > "$T/b"
	splitcheck same "$T/a" "$T/b"
	# the old spellings still work, with one warning each
	run --separate-stderr hodge-split -N -F "$T/V.mtx" -t 1 -u 2,3 -r "$T/rep" -i "$T/ops"
	assert_success
	cmp - "$T/b" <<< "$output"
	assert_equal "$(printf '%s\n' "$stderr" | grep -c 'warning: -[tu] is an old spelling')" 2
	run --separate-stderr hodge-split -q -N -F "$T/V.mtx" -b bc -i "$T/lab"
	cmp - "$T/a" <<< "$output"
	assert_equal "$stderr" ""
	# a face with a bad region
	sed '$s/.*/7/' "$T/lab" > "$T/bad"
	fails_cleanly 1 hodge-split -F "$T/V.mtx" -B bc -i "$T/bad"
	fails_cleanly 2 hodge-split -F "$T/V.mtx" -B bc -b u=2 -i "$T/lab"
	fails_cleanly 2 hodge-split -F "$T/V.mtx" -b x=2 -i "$T/lab"
}

@test "hodge-split: round-off exactness of the singular potential solves (torus with a cavity, 11K tets)" {
	# pinning one random unknown of L2t (1-forms) and L1n (2-forms)
	# lost 5 to 8 digits here: eta_curl 3e-5, eta_div 2e-9 (issue 7)
	for s in barycentric auto; do
		hodge-ops -q -s "$s" "$MESHES/torus-cavity-11k.msh" > "$T/ops"
		for k in 1 2; do
			hodge-field -k "$k" 'sin(3*x)*y+z' 'cos(2*y)*x' \
			    'x*y*z+exp(z)' < "$T/ops" > "$T/in"
			hodge-split -r "$T/rep" < "$T/in" > "$T/out.$s.$k"
			awk '$3 == "max_inner" && ($4 > 1e-12 || $6 > 1e-12 ||
			    $8 > 1e-10 || $10 > 1e-10) { bad = 1 }
			    /refinement steps/ && !/residual [a-z_]+ [0-9.e-]+ [a-z_]+ [0-9.e-]+; refinement steps [0-9]+ [0-9]+$/ { bad = 1 }
			    END { exit bad }' "$T/rep" ||
			    fail "$s $k-form: $(cat "$T/rep")"
		done
	done
	# an independent scipy decomposition agrees to 1e-11 of |V|
	run splitcheck scipy "$T/out.barycentric.2" V 1e-11
	[ "$status" -eq 0 ] || fail "$output"
}

@test "hodge-split --solver amg: the parts of CHOLMOD, few iterations on the tet graph (11K tets)" {
	hodge-ops -q -s diagonal "$MESHES/torus-cavity-11k.msh" > "$T/ops"
	if hodge-split -q --solver amg -N -i "$T/ops" -F /dev/null 2>&1 |
	    grep -q 'not built in'; then
		skip "built without hypre (make HYPRE=0)"
	fi
	for k in 1 2; do
		hodge-field -k "$k" 'sin(3*x)*y+z' 'cos(2*y)*x' \
		    'x*y*z+exp(z)' < "$T/ops" > "$T/in"
		hodge-split --solver cholmod -q < "$T/in" > "$T/out.c"
		hodge-split --solver amg -v -r "$T/rep" < "$T/in" > "$T/out.a" \
		    2> "$T/err"
		# exactness targets, and every system solved by AMG-CG
		awk '$3 == "max_inner" && ($4 > 1e-12 || $8 > 1e-10 ||
		    $10 > 1e-10) { bad = 1 } END { exit bad }' "$T/rep" ||
		    fail "$k-form: $(cat "$T/rep")"
		grep -q 'solve.*; amg n' "$T/err" || fail "$(cat "$T/err")"
		! grep -q 'solve.*; cholmod' "$T/err" || fail "$(cat "$T/err")"
		run splitcheck routes "$T/out.a" "$T/out.c" 1e-10
		[ "$status" -eq 0 ] || fail "$k-form: $output"
	done
	# the tet-graph Laplacians have off-diagonals of both signs (tets
	# keep their vertex order); balanced to an M-matrix, CG needs about
	# 26 (L3t) and 50 (L3n) iterations a solve here; unbalanced, the
	# AMG hierarchy saw no strong connection (hundreds, issue 7)
	awk '/; amg n/ { for (i = 1; i < NF; i++) if ($i == "iterations")
		it = $(i + 1); for (i = 1; i < NF; i++) if ($i == "refinement")
		st = $(i + 1); if (it / (st + 1) > 80) bad = 1 }
	    END { exit bad }' "$T/err" || fail "$(grep amg "$T/err")"
}

@test "hodge-split --solver amg: 6 fields at once, CG on blocks of columns with one V-cycle for all, give CHOLMOD's parts" {
	has_solver amg || skip "built without hypre (make HYPRE=0)"
	hodge-ops -q -s diagonal "$MESHES/torus-cavity-11k.msh" > "$T/ops"
	for k in 1 2; do
		field random "$T/ops" "$T/V.mtx" 6 "$k"
		hodge-split -q --solver cholmod -F "$T/V.mtx" < "$T/ops" > "$T/out.c"
		hodge-split --solver amg -v -r "$T/rep" -F "$T/V.mtx" \
		    < "$T/ops" > "$T/out.a" 2> "$T/err"
		cp "$T/err" "$T/err6.$k"
		[ "$(grep -c max_inner "$T/rep")" = 6 ] || fail "$(cat "$T/rep")"
		awk '$3 == "max_inner" && ($4 > 1e-12 || $8 > 1e-10 ||
		    $10 > 1e-10) { bad = 1 } END { exit bad }' "$T/rep" ||
		    fail "$k-form: $(cat "$T/rep")"
		run splitcheck routes "$T/out.a" "$T/out.c" 1e-10
		[ "$status" -eq 0 ] || fail "$k-form: $output"
		# every system of the 6 columns took them as one block
		# (padded to 8), in its refinement too
		awk '/; amg.* columns 6 / { n++; if (!match($0, /\([0-9]+ columns in blocks\)/) ||
			substr($0, RSTART + 1) + 0 < 6) bad = 1 }
		    END { exit bad || !n }' "$T/err" || fail "$(cat "$T/err")"
	done
	# 3 columns: hypre's PCG, one column after the other
	field random "$T/ops" "$T/V.mtx" 3 1
	hodge-split --solver amg -v -N -F "$T/V.mtx" < "$T/ops" 2> "$T/err" > /dev/null
	grep -q '; amg n' "$T/err" || fail "$(cat "$T/err")"
	! grep -q 'in blocks' "$T/err" || fail "$(cat "$T/err")"
	# the block's cycle is hypre's: as many CG steps a column solve
	# (12.5 on both systems here; more with a cycle that is not)
	awk 'function f(w) { for (i = 1; i < NF; i++) if ($i == w) return $(i + 1) }
	    /; amg.* columns 3 / { h[f("n")] = f("iterations") / (3 * (f("refinement") + 1)) }
	    /; amg.* columns 6 / && match($0, /\([0-9]+ columns/) {
		b = f("iterations") / substr($0, RSTART + 1); n++
		if (!(f("n") in h) || b > 1.15 * h[f("n")]) bad = 1 }
	    END { exit bad || n != 2 }' "$T/err" "$T/err6.1" ||
	    fail "$(grep 'columns [36] ' "$T/err" "$T/err6.1")"
}

@test "hodge-split -a paper --solver amg: the vector Laplacians on ADS (L2t) and AMS (L1n) give the scalar route's parts (11K tets)" {
	has_solver amg || skip "built without hypre (make HYPRE=0)"
	hodge-ops -q "$MESHES/torus-cavity-11k.msh" > "$T/ops"
	for k in 1 2; do
		hodge-field -k "$k" 'sin(3*x)*y+z' 'cos(2*y)*x' \
		    'x*y*z+exp(z)' < "$T/ops" > "$T/in"
		hodge-split -q < "$T/in" > "$T/out.s"
		hodge-split -a paper --solver amg -v -r "$T/rep" < "$T/in" \
		    > "$T/out.p" 2> "$T/err"
		awk '$3 == "max_inner" && ($4 > 1e-12 || $8 > 1e-10 ||
		    $10 > 1e-10) { bad = 1 } END { exit bad }' "$T/rep" ||
		    fail "$k-form: $(cat "$T/rep")"
		run splitcheck routes "$T/out.s" "$T/out.p" 1e-10
		[ "$status" -eq 0 ] || fail "$k-form: $output"
	done
	# the 2-form's alpha on the 11048 interior edges, by AMS
	grep -q 'solve.*; amg+ams n 11048 ' "$T/err" || fail "$(cat "$T/err")"
	hodge-field -k 1 'sin(3*x)*y+z' 'cos(2*y)*x' 'x*y*z+exp(z)' \
	    < "$T/ops" > "$T/in"
	hodge-split -a paper --solver amg -v -N < "$T/in" 2> "$T/err" > /dev/null
	# the 1-form's beta on the 24533 faces, by ADS: about 15 CG
	# iterations a solve, where BoomerAMG took 65
	awk '/; amg\+ads n 24533 / { n++; for (i = 1; i < NF; i++) {
		if ($i == "iterations") it = $(i + 1)
		if ($i == "refinement") st = $(i + 1) }
		if (it / (st + 1) > 30) bad = 1 }
	    END { exit bad || n != 1 }' "$T/err" || fail "$(cat "$T/err")"
	# auto: ADS for one or two columns; for more, CHOLMOD's factor
	# (one ADS solve a column costs about a factorization here)
	hodge-split -a paper -v -N < "$T/in" 2> "$T/err" > /dev/null
	grep -q 'solve.*; amg+ads n 24533 ' "$T/err" || fail "$(cat "$T/err")"
	hodge-field -k 1 'sin(3*x)*y+z' 'cos(2*y)*x' 'x*y*z+exp(z)' x y z \
	    y z x < "$T/ops" | hodge-split -a paper -v -N 2> "$T/err" > /dev/null
	grep -q 'solve.*; cholmod n 24533 .* columns 3 ' "$T/err" ||
	    fail "$(cat "$T/err")"
	# without coordinates in the stream, BoomerAMG, the same parts
	"$PYTHON" -c '
import sys
lines = open(sys.argv[1]).read().split("\n")
out, skip, dropped = [], False, 0
for i, l in enumerate(lines):
    if l.startswith("%%MatrixMarket"):
        skip = " name=vertices " in lines[i + 1] + " "
        dropped += skip
    if l.startswith("%hodge end "):
        skip = False
        l = "%hodge end " + str(int(l.split()[2]) - dropped)
    if not skip:
        out.append(l)
sys.stdout.write("\n".join(out))' "$T/in" > "$T/nov"
	hodge-split -a paper --solver amg -v < "$T/nov" 2> "$T/err" > "$T/out.b"
	grep -q 'solve.*; amg n 24533 ' "$T/err" || fail "$(cat "$T/err")"
	hodge-split -a paper --solver amg -q < "$T/in" > "$T/out.a"
	run splitcheck routes "$T/out.a" "$T/out.b" 1e-10
	[ "$status" -eq 0 ] || fail "$output"
}

@test "hodge-split, hodge-solve: the two chains at once give one thread's parts, run after run; -v shows them chain by chain" {
	# the tangential and normal chains run on two threads (stage/
	# chains.c).  Two threads each factoring with CHOLMOD got wrong
	# factors or "not positive definite" in 9 runs of 16 on this mesh
	# before CHOLMOD and LAPACK were put under one lock (solve/blas.c)
	hodge-ops -q "$MESHES/cube-pi-2.msh" > "$T/ops"
	hodge-field 'sin(3*x)*y+z' 'cos(2*y)*x' 'x*y*z+exp(z)' < "$T/ops" > "$T/in"
	OMP_NUM_THREADS=1 hodge-split -q < "$T/in" > "$T/ref"
	OMP_NUM_THREADS=1 hodge-solve -q -N < "$T/in" > "$T/pref"
	for r in 1 2 3 4 5 6; do
		OMP_NUM_THREADS=2 hodge-split -q < "$T/in" > "$T/out" ||
		    fail "run $r: exit $?"
		run splitcheck routes "$T/ref" "$T/out" 1e-12
		[ "$status" -eq 0 ] || fail "run $r: $output"
		OMP_NUM_THREADS=2 hodge-solve -q -N < "$T/in" > "$T/pot"
		cmp -s "$T/pref" "$T/pot" || fail "hodge-solve run $r differs"
	done
	# the order of the systems: the chains' (T, T, N, N) on two
	# threads, one after the other (T, N, T, N) on one; with hypre's
	# AMG in both chains at once too
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/ops"
	hodge-field -k 2 'sin(3*x)*y+z' 'cos(2*y)*x' 'x*y*z+exp(z)' < "$T/ops" > "$T/in"
	solvers=cholmod
	! has_solver amg || solvers="cholmod amg"
	for s in $solvers; do
		OMP_NUM_THREADS=1 hodge-split -q --solver "$s" < "$T/in" > "$T/ref"
		for t in 1 2; do
			OMP_NUM_THREADS=$t hodge-split -v --solver "$s" \
			    < "$T/in" 2> "$T/err" > "$T/out"
			run sh -c "sed -n 's/.*tet-graph solve: \([0-9]*\) faces.*/\1/p' '$T/err' | tr '\n' ' '"
			if [ "$t" = 1 ]; then
				assert_output "5930 4790 5930 4790 "
			else
				assert_output "5930 5930 4790 4790 "
			fi
			run splitcheck routes "$T/ref" "$T/out" 1e-12
			[ "$status" -eq 0 ] || fail "$s, $t threads: $output"
		done
	done
}
