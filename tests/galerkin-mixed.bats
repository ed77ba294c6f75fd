#!/usr/bin/env bats
# Mixed boundary conditions (paper Sec. 5.3) with the Galerkin star of
# hodge-ops -s galerkin (Sec. 5.5): the split, the bases of hodge-harm
# -b by both routes and the potentials of hodge-solve -b, against scipy
# with the same sparse S_k restricted to each region.

load common

galcheck() { "$PYTHON" "$TESTS/lib/check_galerkin.py" "$@"; }
mixcheck() { "$PYTHON" "$TESTS/lib/check_mixed.py" "$@"; }
field() { "$PYTHON" "$TESTS/lib/make_field.py" "$@"; }
relbetti() { "$PYTHON" "$TESTS/lib/relbetti.py" "$@"; }

# gops MESH: the Galerkin operators of tests/meshes/MESH.msh in $T/MESH.g
gops() {
	[ -f "$T/$1.g" ] || hodge-ops -q -s galerkin "$MESHES/$1.msh" > "$T/$1.g"
}

# regions WORDS: the -b options of the words in $args
regions() {
	args=()
	for r in $1; do args+=(-b "$r"); done
}

# the five parts orthogonal to 1e-12 in every column of $T/rep
orthogonal() {
	awk '$3 == "max_inner" { n++; if (!($4 <= 1e-12)) bad = 1 }
		END { exit bad || !n }' "$T/rep" || fail "not orthogonal: $(grep max_inner "$T/rep")"
}

# mesh : regions : tags of N : tags of N+U
CASES=("torus-cut:t=1 u=2:-:2" "torus-cut:n=2 t=1:2:2" "tube:t=1 u=2,3:-:2,3"
    "tee:t=rest u=2,3,4:-:2,3,4" "shell2:n=2 t=1:2:2")

@test "galerkin mixed split: 1- and 2-forms agree with scipy's, orthogonal in the sparse S_k, kernels of the exact relative Betti numbers" {
	for c in "${CASES[@]}"; do
		IFS=: read -r m regs an anu <<< "$c"
		gops "$m"
		regions "$regs"
		# numpy's ranks: beta_k(M, N), then beta_k(M, N+U)
		want="$(relbetti "$T/$m.g" "$an") $(relbetti "$T/$m.g" "$anu")"
		for k in 1 2; do
			field random "$T/$m.g" "$T/V.mtx" 2 "$k"
			hodge-split -N -F "$T/V.mtx" "${args[@]}" -r "$T/rep" -i "$T/$m.g" > "$T/out"
			orthogonal
			cat "$T/$m.g" "$T/out" > "$T/all"
			run galcheck mixed "$T/all" "$T/V.mtx" "$an" "$anu"
			assert_success
			echo "$m $regs, $k-form: $output" >&3
			# betti_mixed, whose counts scipy's kernels matched, is
			# numpy's rank computation
			got=$(hodge-get -i "$T/out" betti_mixed | grep -v '^%' | tail -n +2 | paste -sd ' ')
			[ "$got" = "$want" ] || fail "$m: betti_mixed $got, numpy $want"
		done
	done
}

@test "galerkin mixed split: the check can fail: the diagonal of S_k is not the Galerkin split" {
	# the same field and regions, split with the stream's S1 made
	# diagonal (its diagonal only): scipy with the true S1 disagrees
	gops torus-cut
	field random "$T/torus-cut.g" "$T/V.mtx" 1 1
	"$PYTHON" - "$T/torus-cut.g" "$T/diag" <<-'EOF'
	import sys
	out, skip = [], False
	lines = open(sys.argv[1]).read().split("\n")
	i = 0
	while i < len(lines):
	    l = lines[i]
	    if l.startswith("%hodge name=S1 "):
	        out.append(l)
	        r, c, nnz = map(int, lines[i + 1].split())
	        ent = [x for x in lines[i + 2:i + 2 + nnz] if len(set(x.split()[:2])) == 1]
	        out.append("%d %d %d" % (r, c, len(ent)))
	        out += ent
	        i += 2 + nnz
	        continue
	    out.append(l)
	    i += 1
	open(sys.argv[2], "w").write("\n".join(out))
	EOF
	hodge-split -q -N -F "$T/V.mtx" -b t=1 -b u=2 -i "$T/diag" > "$T/out"
	cat "$T/torus-cut.g" "$T/out" > "$T/all"
	run galcheck mixed "$T/all" "$T/V.mtx" - 2
	assert_failure
	[[ "$output" == *"differs from scipy's"* ]] || fail "$output"
}

@test "galerkin hodge-harm -b: both routes give S_k-orthonormal bases of ker L_{k,A} of the exact dimension, the same spaces" {
	# mesh : regions : tags of N : tags of N+U : dims 1t 1n 2t 2n
	for c in "tube:t=1 u=2,3:-:2,3:0 1 0 0" "tee:t=rest u=2,3,4:-:2,3,4:0 2 0 0" \
	    "torus-cut:t=1 u=2:-:2:1 1 0 1" "torus-cut:n=2 t=1:2:2:1 1 1 1" \
	    "shell2:t=1 u=2:-:2:0 0 1 0"; do
		IFS=: read -r m regs an anu dims <<< "$c"
		gops "$m"
		regions "$regs"
		for a in eigen free; do
			hodge-harm -q -N -a "$a" "${args[@]}" -i "$T/$m.g" > "$T/$a"
		done
		read -r d1t d1n d2t d2n <<< "$dims"
		for a in eigen free; do
			mixcheck basis "$T/$m.g" "$T/$a" H1t_mixed "$an" "$d1t"
			mixcheck basis "$T/$m.g" "$T/$a" H1n_mixed "$anu" "$d1n"
			mixcheck basis "$T/$m.g" "$T/$a" H2t_mixed "$an" "$d2t"
			mixcheck basis "$T/$m.g" "$T/$a" H2n_mixed "$anu" "$d2n"
		done
		for h in H1t_mixed H1n_mixed H2t_mixed H2n_mixed; do
			mixcheck angles "$T/$m.g" "$T/eigen" "$T/free" "$h" 1e-8
		done
	done
	# a basis of the diagonal star's is not S-orthonormal in the
	# Galerkin one, nor coclosed there
	hodge-ops -q -s diagonal "$MESHES/torus-cut.msh" > "$T/d"
	hodge-harm -q -N -b t=1 -b n=2 -i "$T/d" > "$T/x"
	run mixcheck basis "$T/torus-cut.g" "$T/x" H2n_mixed 2 1
	assert_failure
}

@test "galerkin hodge-split: takes the mixed bases of hodge-harm -b from the stream, the same split" {
	gops torus-cut
	for k in 1 2; do
		field random "$T/torus-cut.g" "$T/V.mtx" 2 "$k"
		hodge-split -q -N -F "$T/V.mtx" -b t=1 -b u=2 -i "$T/torus-cut.g" > "$T/a"
		for a in eigen free; do
			hodge-harm -q -a "$a" -b t=1 -b u=2 -i "$T/torus-cut.g" > "$T/h"
			hodge-split -N -F "$T/V.mtx" -b t=1 -b u=2 -r "$T/rep" -i "$T/h" > "$T/b"
			grep -q "^bases .*(mixed, stream:" "$T/rep" || fail "$(cat "$T/rep")"
			orthogonal
			"$PYTHON" "$TESTS/lib/check_split.py" same "$T/a" "$T/b"
		done
	done
}

@test "galerkin hodge-solve -b: the potentials reproduce their parts; hodge-split with them equals the split without" {
	for c in "torus-cut:t=1 u=2:-:2" "tube:t=1 u=2,3:-:2,3" "shell2:n=2 t=1:2:2"; do
		IFS=: read -r m regs an anu <<< "$c"
		gops "$m"
		regions "$regs"
		for k in 1 2; do
			field random "$T/$m.g" "$T/V.mtx" 2 "$k"
			hodge-split -q -N -F "$T/V.mtx" "${args[@]}" -i "$T/$m.g" > "$T/a"
			hodge-solve -q -F "$T/V.mtx" "${args[@]}" -i "$T/$m.g" > "$T/pot"
			hodge-split -N -F "$T/V.mtx" "${args[@]}" -r "$T/rep" -i "$T/pot" > "$T/b"
			grep -q "potentials stream; residual alpha" "$T/rep" || fail "$(cat "$T/rep")"
			awk '$1 == "bases" { for (i = 1; i < NF; i++) if ($i == "residual") {
				if (!($(i + 2) + 0 <= 1e-12 && $(i + 4) + 0 <= 1e-12)) bad = 1 } }
				END { exit bad }' "$T/rep" || fail "$(cat "$T/rep")"
			orthogonal
			"$PYTHON" "$TESTS/lib/check_split.py" same "$T/a" "$T/b"
			# D alpha = d_alpha, S_N delta beta = D_N^T S_N beta
			cat "$T/pot" "$T/a" > "$T/all"
			run galcheck mixpot "$T/all" "$an" "$anu"
			assert_success
		done
	done
	# the check can fail: beta of a scaled field is not this one's
	"$PYTHON" - "$T/pot" "$T/bad" <<-'EOF'
	import sys
	lines = open(sys.argv[1]).read().split("\n")
	out, i = [], 0
	while i < len(lines):
	    out.append(lines[i])
	    if lines[i].startswith("%hodge name=beta_mixed "):
	        r, c = map(int, lines[i + 1].split())
	        out.append(lines[i + 1])
	        out += ["%r" % (1.5 * float(v)) for v in lines[i + 2:i + 2 + r * c]]
	        i += 2 + r * c
	        continue
	    i += 1
	open(sys.argv[2], "w").write("\n".join(out))
	EOF
	cat "$T/bad" "$T/a" > "$T/all"
	run galcheck mixpot "$T/all" "$an" "$anu"
	assert_failure
}

@test "galerkin hodge-harm, hodge-solve, hodge-split -B: regions from an object, the same split as by tags" {
	gops tube
	field random "$T/tube.g" "$T/V.mtx" 1 1
	# wall (tag 1) T, both ends U, as an object bc
	{
		cat "$T/tube.g"
		id=$(grep -o 'mesh=[0-9a-f]*' "$T/tube.g" | head -n 1)
		echo '%%MatrixMarket matrix array integer general'
		echo "%hodge name=bc $id rows=faces cols=region"
		hodge-get -i "$T/tube.g" face_tag | grep -v '^%' |
			awk 'NR == 1 { print; next } { print ($1 == 0 ? 0 : $1 == 1 ? 1 : 3) }'
		echo '%hodge end 1'
	} > "$T/lab"
	hodge-harm -q -B bc -i "$T/lab" | hodge-solve -q -F "$T/V.mtx" -B bc > "$T/st"
	hodge-split -N -F "$T/V.mtx" -B bc -r "$T/rep" -i "$T/st" > "$T/a"
	grep -q "(mixed, stream:.*potentials stream;" "$T/rep" || fail "$(cat "$T/rep")"
	orthogonal
	hodge-split -q -N -F "$T/V.mtx" -b t=1 -b u=2,3 -i "$T/tube.g" > "$T/b"
	"$PYTHON" "$TESTS/lib/check_split.py" same "$T/a" "$T/b"
}
