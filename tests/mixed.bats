#!/usr/bin/env bats
# Mixed boundary conditions (paper Sec. 5.3): exact relative Betti
# numbers, and the stages under T, N, U regions.

load common

field() { "$PYTHON" "$TESTS/lib/make_field.py" "$@"; }
splitcheck() { "$PYTHON" "$TESTS/lib/check_split.py" "$@"; }
relbetti() { "$PYTHON" "$TESTS/lib/relbetti.py" "$@"; }

# ops MESH: the operators of tests/meshes/MESH.msh in $T/MESH.ops, with
# the diagonal star that check_split.py models (galerkin-mixed.bats: the
# Galerkin one)
ops() {
	[ -f "$T/$1.ops" ] || hodge-ops -q -s diagonal "$MESHES/$1.msh" > "$T/$1.ops"
}

# betti MESH K REGION...: the mixed split of a random K-form with the
# regions given (-b words); prints betti_mixed as "N: b0 b1 b2 b3 NU: ...",
# the stream in $T/out, the report in $T/rep
betti() {
	local m=$1 k=$2
	shift 2
	ops "$m"
	field random "$T/$m.ops" "$T/V.mtx" 2 "$k"
	local args=()
	for r in "$@"; do args+=(-b "$r"); done
	hodge-split -N -F "$T/V.mtx" "${args[@]}" -r "$T/rep" -i "$T/$m.ops" > "$T/out"
	hodge-get -i "$T/out" betti_mixed | grep -v '^%' | tail -n +2 |
		paste -sd ' ' - | awk '{ print "N:", $1, $2, $3, $4, "NU:", $5, $6, $7, $8 }'
}

# the five parts orthogonal to 1e-12 in every column of $T/rep
orthogonal() {
	awk '$3 == "max_inner" { n++; if (!($4 <= 1e-12)) bad = 1 }
		END { exit bad || !n }' "$T/rep" || fail "not orthogonal: $(grep max_inner "$T/rep")"
}

@test "relative Betti numbers: equal to an independent rank computation (tube, torus with a cut, shell)" {
	# A = tags; the C numbers come with N = A (both columns) and with
	# U = A (the second), the rest T
	for c in tube:2,3 torus-cut:2 torus-cut:1 shell2:2; do
		IFS=: read -r m a <<< "$c"
		ops "$m"
		want=$(relbetti "$T/$m.ops" "$a")
		abs=$(relbetti "$T/$m.ops" -)
		got=$(betti "$m" 1 n="$a" t=rest)
		[ "$got" = "N: $want NU: $want" ] || fail "$m A=$a: got $got, numpy $want"
		orthogonal
		got=$(betti "$m" 2 u="$a" t=rest)
		[ "$got" = "N: $abs NU: $want" ] || fail "$m U=$a: got $got, numpy $abs / $want"
		orthogonal
	done
}

@test "relative Betti numbers: a tube with k openings, ends unconstrained and wall tangential, has k - 1" {
	for c in tube:2,3:1 tee:2,3,4:2 tee:2,3:1; do
		IFS=: read -r m open want <<< "$c"
		got=$(betti "$m" 1 t=rest u="$open")
		[ "$got" = "N: 1 0 0 0 NU: 0 $want 0 0" ] || fail "$m U=$open: $got"
		grep -q "^dims h_t 0 h_n $want " "$T/rep" || fail "$(cat "$T/rep")"
		orthogonal
	done
}

@test "relative Betti numbers: U, T or N everywhere are the standard settings' Betti numbers" {
	for m in torus-cut shell2; do
		ops "$m"
		b=$(hodge-get -i "$T/$m.ops" betti | grep -v '^%' | tail -n +2 | paste -sd ' ' -)
		r=$(echo "$b" | awk '{ print $4, $3, $2, $1 }')	# beta_{3-k}
		for k in 1 2; do
			got=$(betti "$m" "$k" u=rest)
			[ "$got" = "N: $b NU: $r" ] || fail "$m U: $got, betti $b"
			orthogonal
			got=$(betti "$m" "$k" t=rest)
			[ "$got" = "N: $b NU: $b" ] || fail "$m T: $got, betti $b"
			orthogonal
			got=$(betti "$m" "$k" n=rest)
			[ "$got" = "N: $r NU: $r" ] || fail "$m N: $got, betti $b"
			orthogonal
		done
	done
}

@test "mixed split: a shell with the inner sphere normal and the outer tangential" {
	for k in 1 2; do
		got=$(betti shell2 "$k" n=2 t=1)
		[ "$got" = "N: 0 0 0 0 NU: 0 0 0 0" ] || fail "$got"
		grep -q '^dims h_t 0 h_n 0 ' "$T/rep" || fail "$(cat "$T/rep")"
		orthogonal
		cat "$T/shell2.ops" "$T/out" > "$T/all"
		splitcheck parts "$T/all" "$T/V.mtx"
	done
	# tangential everywhere keeps the cavity's harmonic field
	betti shell2 2 t=rest > /dev/null
	grep -q '^dims h_t 1 h_n 0 ' "$T/rep" || fail "$(cat "$T/rep")"
}

@test "mixed split: T everywhere and N everywhere give the standard h_t and h_n" {
	ops torus-cut
	for k in 1 2; do
		field random "$T/torus-cut.ops" "$T/V.mtx" 2 "$k"
		hodge-split -q -N -F "$T/V.mtx" -i "$T/torus-cut.ops" > "$T/std"
		hodge-split -q -N -F "$T/V.mtx" -b t=rest -i "$T/torus-cut.ops" > "$T/t"
		hodge-split -q -N -F "$T/V.mtx" -b n=rest -i "$T/torus-cut.ops" > "$T/n"
		"$PYTHON" - "$T/std" "$T/t" "$T/n" <<-'EOF'
		import sys, numpy as np, hodgeio
		std, t, n = (hodgeio.load(p) for p in sys.argv[1:])
		part = lambda o, p: np.asarray(o[p][1], float)
		scale = abs(part(std, "h_t")).max() + abs(part(std, "h_n")).max()
		for got, want in ((part(t, "h_t"), part(std, "h_t")),
		                  (part(n, "h_t"), part(std, "h_n")),
		                  (part(t, "h_n"), 0 * part(std, "h_n")),
		                  (part(n, "h_n"), 0 * part(std, "h_n"))):
		    d = abs(got - want).max()
		    if not d <= 1e-10 * scale:
		        sys.exit("harmonic parts differ by %g of %g" % (d, scale))
		EOF
	done
}

@test "mixed split: an eigen count that disagrees with the exact relative Betti number is an error naming both" {
	ops tube
	field random "$T/tube.ops" "$T/V.mtx" 1 1
	# S0 times 1e10 on a third of the vertices: L_{1,N+U}'s eigenvalues
	# span so many orders that the gap test no longer sees its kernel
	"$PYTHON" - "$T/tube.ops" "$T/bad" <<-'EOF2'
	import sys
	lines = open(sys.argv[1]).read().split("\n")
	out, i = [], 0
	while i < len(lines):
	    out.append(lines[i])
	    if lines[i].startswith("%hodge name=S0 "):
	        n = int(lines[i + 1].split()[0])
	        out.append(lines[i + 1])
	        for j in range(n):
	            a, b, v = lines[i + 2 + j].split()
	            out.append("%s %s %r" % (a, b, float(v) * (1e10 if int(a) <= n // 3 else 1)))
	        i += 2 + n
	        continue
	    i += 1
	open(sys.argv[2], "w").write("\n".join(out))
	EOF2
	hodge-split -q -N -F "$T/V.mtx" -b t=1 -b u=2,3 -i "$T/tube.ops" > /dev/null
	fails_cleanly 3 hodge-split -q -N -F "$T/V.mtx" -b t=1 -b u=2,3 -i "$T/bad"
	[[ "$stderr" == *"ker L_{1,N+U}: 0 of the 5 lowest eigenvalues"*"relative Betti number beta_1(M, N+U) is 1"* ]] || fail "$stderr"
}

@test "hodge-harm -b: both routes give bases of ker L_{k,A} of the exact dimension, the same spaces (principal angles)" {
	mixcheck() { "$PYTHON" "$TESTS/lib/check_mixed.py" "$@"; }
	# mesh : regions : tags of N : tags of N+U : dims 1t 1n 2t 2n
	for c in "tube:t=1 u=2,3:-:2,3:0 1 0 0" "tee:t=rest u=2,3,4:-:2,3,4:0 2 0 0" \
	    "torus-cut:t=1 u=2:-:2:1 1 0 1" "torus-cut:n=2 t=1:2:2:1 1 1 1" \
	    "shell2:t=1 u=2:-:2:0 0 1 0"; do
		IFS=: read -r m regs an anu dims <<< "$c"
		ops "$m"
		args=()
		for r in $regs; do args+=(-b "$r"); done
		for a in eigen free; do
			hodge-harm -q -N -a "$a" "${args[@]}" -i "$T/$m.ops" > "$T/$a"
		done
		read -r d1t d1n d2t d2n <<< "$dims"
		for a in eigen free; do
			mixcheck basis "$T/$m.ops" "$T/$a" H1t_mixed "$an" "$d1t"
			mixcheck basis "$T/$m.ops" "$T/$a" H1n_mixed "$anu" "$d1n"
			mixcheck basis "$T/$m.ops" "$T/$a" H2t_mixed "$an" "$d2t"
			mixcheck basis "$T/$m.ops" "$T/$a" H2n_mixed "$anu" "$d2n"
		done
		for h in H1t_mixed H1n_mixed H2t_mixed H2n_mixed; do
			mixcheck angles "$T/$m.ops" "$T/eigen" "$T/free" "$h" 1e-8
		done
	done
	# the checks can fail: a basis of another region is not this one
	hodge-harm -q -N -b t=1 -b u=2 -i "$T/torus-cut.ops" 1n > "$T/x"
	hodge-harm -q -N -b t=1 -b n=2 -i "$T/torus-cut.ops" 1n > "$T/y"
	run mixcheck basis "$T/torus-cut.ops" "$T/x" H1n_mixed - 1
	assert_failure
	run mixcheck basis "$T/torus-cut.ops" "$T/y" H1n_mixed 1 1
	assert_failure
}

@test "hodge-harm -b: usage" {
	ops tube
	fails_cleanly 2 hodge-harm -b t=1 -b u=2,3 -i "$T/tube.ops" 0t
	fails_cleanly 2 hodge-harm -b t=1 -S 3 -i "$T/tube.ops"
	fails_cleanly 2 hodge-harm -b t=1 -B x -i "$T/tube.ops"
	fails_cleanly 1 hodge-harm -b u=2,3 -i "$T/tube.ops"
	[[ "$stderr" == *"is in no region"* ]] || fail "$stderr"
}

@test "hodge-split: takes the mixed bases of hodge-harm from the stream, the same split; not those of other regions" {
	ops torus-cut
	for k in 1 2; do
		field random "$T/torus-cut.ops" "$T/V.mtx" 2 "$k"
		hodge-split -q -N -F "$T/V.mtx" -b t=1 -b u=2 -i "$T/torus-cut.ops" > "$T/a"
		for a in eigen free; do
			hodge-harm -q -a "$a" -b t=1 -b u=2 -i "$T/torus-cut.ops" > "$T/h"
			hodge-split -N -F "$T/V.mtx" -b t=1 -b u=2 -r "$T/rep" -i "$T/h" > "$T/b"
			grep -q "^bases .*(mixed, stream:" "$T/rep" || fail "$(cat "$T/rep")"
			orthogonal
			splitcheck same "$T/a" "$T/b"
		done
		# bases of other regions are not these: computed
		hodge-harm -q -b t=1 -b n=2 -i "$T/torus-cut.ops" > "$T/h"
		hodge-split -N -F "$T/V.mtx" -b t=1 -b u=2 -r "$T/rep" -i "$T/h" > "$T/b"
		grep -q "^bases .*(mixed, computed:" "$T/rep" || fail "$(cat "$T/rep")"
		splitcheck same "$T/a" "$T/b"
	done
}

@test "hodge-solve -b: the Sec. 5.3 potentials; hodge-split with them equals the split without" {
	for c in "torus-cut:t=1 u=2" "tube:t=1 u=2,3" "shell2:n=2 t=1"; do
		IFS=: read -r m regs <<< "$c"
		ops "$m"
		args=()
		for r in $regs; do args+=(-b "$r"); done
		for k in 1 2; do
			field random "$T/$m.ops" "$T/V.mtx" 2 "$k"
			hodge-split -q -N -F "$T/V.mtx" "${args[@]}" -i "$T/$m.ops" > "$T/a"
			hodge-solve -q -F "$T/V.mtx" "${args[@]}" -i "$T/$m.ops" > "$T/pot"
			run hodge-get -l -i "$T/pot"
			assert_output --partial "alpha_mixed"
			assert_output --partial "beta_mixed_rows"
			hodge-split -N -F "$T/V.mtx" "${args[@]}" -r "$T/rep" -i "$T/pot" > "$T/b"
			grep -q "potentials stream; residual alpha" "$T/rep" || fail "$(cat "$T/rep")"
			awk '$1 == "bases" { for (i = 1; i < NF; i++) if ($i == "residual") {
				if (!($(i + 2) + 0 <= 1e-12 && $(i + 4) + 0 <= 1e-12)) bad = 1 } }
				END { exit bad }' "$T/rep" || fail "$(cat "$T/rep")"
			orthogonal
			splitcheck same "$T/a" "$T/b"
		done
	done
	# the split does use them: potentials made half again as large
	# show in its residual and its parts
	"$PYTHON" - "$T/pot" "$T/bad" <<-'EOF2'
	import sys
	lines = open(sys.argv[1]).read().split("\n")
	out, i = [], 0
	while i < len(lines):
	    out.append(lines[i])
	    if lines[i].startswith("%hodge name=alpha_mixed "):
	        r, c = map(int, lines[i + 1].split())
	        out.append(lines[i + 1])
	        out += ["%r" % (1.5 * float(v)) for v in lines[i + 2:i + 2 + r * c]]
	        i += 2 + r * c
	        continue
	    i += 1
	open(sys.argv[2], "w").write("\n".join(out))
	EOF2
	hodge-split -N -F "$T/V.mtx" "${args[@]}" -r "$T/rep" -i "$T/bad" > "$T/b"
	grep -q "potentials stream" "$T/rep"
	run splitcheck same "$T/a" "$T/b"
	assert_failure
	# potentials of other regions are not these: computed
	hodge-split -N -F "$T/V.mtx" -b t=rest -r "$T/rep" -i "$T/pot" > /dev/null
	grep -q "potentials computed" "$T/rep" || fail "$(cat "$T/rep")"
}

@test "hodge-solve -b: usage" {
	ops tube
	field random "$T/tube.ops" "$T/V.mtx" 1 1
	fails_cleanly 2 hodge-solve -e -b t=1 -b u=2,3 -F "$T/V.mtx" -i "$T/tube.ops"
	fails_cleanly 2 hodge-solve -b t=1 -B x -F "$T/V.mtx" -i "$T/tube.ops"
	fails_cleanly 1 hodge-solve -b u=2,3 -F "$T/V.mtx" -i "$T/tube.ops"
	[[ "$stderr" == *"is in no region"* ]] || fail "$stderr"
}

@test "hodge-lap: the same region words; -b t= may name the rest, -b u= has no meaning for one Laplacian" {
	ops torus-cut
	hodge-lap -q -N -b n=2 -i "$T/torus-cut.ops" 1A 2A > "$T/a"
	hodge-lap -q -N -b n=2 -b t=1 -i "$T/torus-cut.ops" 1A 2A > "$T/b"
	cmp "$T/a" "$T/b"
	hodge-lap -q -N -b n=2 -b t=rest -i "$T/torus-cut.ops" 1A 2A > "$T/b"
	cmp "$T/a" "$T/b"
	fails_cleanly 2 hodge-lap -b n=2 -b u=1 -i "$T/torus-cut.ops" 1A
	[[ "$stderr" == *"U is a region of the split"* ]] || fail "$stderr"
	# the kernel of L_{1,A} written by hodge-lap has the exact dimension
	"$PYTHON" - "$T/a" <<-'EOF2'
	import sys, numpy as np, hodgeio
	L = hodgeio.load(sys.argv[1])["L1A"][1].toarray()
	L = L + np.tril(L, -1).T
	ev = np.linalg.eigvalsh(L)
	n = int((abs(ev) < 1e-9 * abs(ev).max()).sum())
	if n != 1:
	    sys.exit("dim ker L1A = %d, beta_1(M, band) = 1" % n)
	EOF2
}

@test "mixed split: torus with a cut region, T rest and U band: h_t and h_n overlap and are made orthogonal" {
	for k in 1 2; do
		got=$(betti torus-cut "$k" t=1 u=2)
		[ "$got" = "N: 1 1 0 0 NU: 0 1 1 0" ] || fail "$got"
		orthogonal
		cat "$T/torus-cut.ops" "$T/out" > "$T/all"
		splitcheck parts "$T/all" "$T/V.mtx"
	done
	# 2-forms: h_t none (beta_2(M) = 0), h_n one; 1-forms: one each,
	# nearly parallel (the harmonic field around the torus), so h_n is
	# what is left of the second outside the first
	betti torus-cut 1 t=1 u=2 > /dev/null
	grep -q '^dims h_t 1 h_n 1 ' "$T/rep" || fail "$(cat "$T/rep")"
	awk '$1 == "bases" { for (i = 1; i <= NF; i++) if ($i == "orthogonalizing")
		x = $(i + 1) + 0 } END { exit !(x > 0.5) }' "$T/rep" || fail "$(cat "$T/rep")"
}

@test "hodge-harm, hodge-solve, hodge-split -B: the same labels match, another object of the same name does not" {
	ops tube
	field random "$T/tube.ops" "$T/V.mtx" 1 1
	# lab T: wall T, ends U; lab2 T: wall T, inlet N, outlet U (same name)
	for c in "lab:1:3:3" "lab2:1:2:3"; do
		IFS=: read -r f w i o <<< "$c"
		{
			cat "$T/tube.ops"
			id=$(grep -o 'mesh=[0-9a-f]*' "$T/tube.ops" | head -n 1)
			echo '%%MatrixMarket matrix array integer general'
			echo "%hodge name=bc $id rows=faces cols=region"
			hodge-get -i "$T/tube.ops" face_tag | grep -v '^%' |
				awk -v w="$w" -v i="$i" -v o="$o" 'NR == 1 { print; next }
				{ print ($1 == 0 ? 0 : $1 == 1 ? w : $1 == 2 ? i : o) }'
			echo '%hodge end 1'
		} > "$T/$f"
	done
	hodge-harm -q -B bc -i "$T/lab" | hodge-solve -q -F "$T/V.mtx" -B bc > "$T/st"
	hodge-split -N -F "$T/V.mtx" -B bc -r "$T/rep" -i "$T/st" > "$T/a"
	grep -q "(mixed, stream:.*potentials stream;" "$T/rep" || fail "$(cat "$T/rep")"
	hodge-split -q -N -F "$T/V.mtx" -b t=1 -b u=2,3 -i "$T/tube.ops" > "$T/b"
	splitcheck same "$T/a" "$T/b"
	# lab's objects in a stream whose bc is lab2's: N+U is the same set
	# (both ends), so H1n_mixed is still ker L_{1,N+U} and is used; N
	# is not, so the potentials (beta: L_{2,N}) are computed
	{
		cat "$T/lab2"
		hodge-get -i "$T/st" H1n_mixed H1n_mixed_rows alpha_mixed \
			alpha_mixed_rows beta_mixed beta_mixed_rows
	} > "$T/mix"
	hodge-split -N -F "$T/V.mtx" -B bc -r "$T/rep" -i "$T/mix" > "$T/c"
	grep -q "(mixed, stream:.*potentials computed;" "$T/rep" || fail "$(cat "$T/rep")"
	hodge-split -q -N -F "$T/V.mtx" -B bc -i "$T/lab2" > "$T/d"
	splitcheck same "$T/c" "$T/d"
}

@test "mixed split: each part vanishes where its region makes it normal (d_alpha, h_n on N+U; delta_beta, h_t on N)" {
	mixcheck() { "$PYTHON" "$TESTS/lib/check_mixed.py" "$@"; }
	for c in "torus-cut:n=2 t=1:2:2" "torus-cut:u=2 t=1:-:2" \
	    "tee:t=1 n=4 u=2,3:4:2,3,4" "shell2:n=2 u=1:2:all"; do
		IFS=: read -r m regs an anu <<< "$c"
		set -- $regs
		for k in 1 2; do
			betti "$m" "$k" "$@" > /dev/null
			mixcheck vanish "$T/$m.ops" "$T/out" "$an" "$anu"
			orthogonal
		done
	done
	# the check can fail: the parts of another setting
	betti torus-cut 1 t=rest > /dev/null
	run mixcheck vanish "$T/torus-cut.ops" "$T/out" 2 2
	assert_failure
}
