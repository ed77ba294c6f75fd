#!/usr/bin/env bats
# hodge-ops: complex, topology, stars, validation.

load common

# fixture and its Betti numbers beta0..beta3 (known topology)
FIXTURES="ball.msh:1_0_0_0 torus.msh:1_1_0_0 shell.mesh:1_0_1_0
torus-cavity.msh:1_1_1_0 two-tunnels.msh:1_2_0_0 two-balls.msh:2_0_0_0
torus_tet.node:1_1_0_0 tube.msh:1_0_0_0 tee.msh:1_0_0_0 cube-pi-1.msh:1_0_0_0"

check() {
	"$PYTHON" "$TESTS/lib/check_ops.py" "$@"
}

betti_of() { # stream -> "b0 b1 b2 b3" from the betti object
	hodge-get -i "$1" betti | grep -v '^%' | tail -n 4 | tr '\n' ' ' |
		sed 's/ $//'
}

@test "hodge-ops: Betti numbers of every fixture" {
	for fb in $FIXTURES; do
		f=${fb%%:*} want=$(echo "${fb#*:}" | tr _ ' ')
		hodge-ops -q "$MESHES/$f" > "$T/s"
		got=$(betti_of "$T/s")
		[ "$got" = "$want" ] || fail "$f: betti '$got', want '$want'"
		# and an independent count from the tet list
		got=$(check betti "$T/s")
		[ "$got" = "$want" ] || fail "$f: recount '$got', want '$want'"
	done
}

@test "hodge-ops: D1 D0 = 0 and D2 D1 = 0 exactly, orientation by sorted vertices" {
	for fb in $FIXTURES; do
		f=${fb%%:*}
		hodge-ops -q "$MESHES/$f" > "$T/s"
		check exact "$T/s" || fail "$f"
	done
	hodge-ops -q "$MESHES/torus_tet.node" > "$T/s"
	check orient "$T/s"
}

@test "hodge-ops: signed circumcentric star satisfies the exact identities" {
	for fb in $FIXTURES; do
		f=${fb%%:*}
		hodge-ops -q -I -s circumcentric "$MESHES/$f" > "$T/s"
		check identities "$T/s" || fail "$f"
	done
}

@test "hodge-ops: the identities fail for the unsigned and barycentric stars" {
	# proves the identity check can fail
	hodge-ops -q -s circumcentric-unsigned "$MESHES/torus_tet.node" > "$T/s"
	run check identities "$T/s"
	assert_failure
	hodge-ops -q -s barycentric "$MESHES/torus_tet.node" > "$T/s"
	run check identities "$T/s"
	assert_failure
}

@test "hodge-ops: the default star (galerkin) and -s diagonal are positive on every fixture" {
	for fb in $FIXTURES; do
		f=${fb%%:*}
		hodge-ops -q "$MESHES/$f" > "$T/s"
		check positive "$T/s" || fail "$f"
		hodge-ops -q -s diagonal "$MESHES/$f" > "$T/s"
		check positive "$T/s" || fail "$f -s diagonal"
	done
}

@test "hodge-ops: the default star is galerkin: sparse symmetric S0..S2, as -s galerkin writes them" {
	run --separate-stderr hodge-ops "$MESHES/torus-cavity.msh"
	assert_success
	[[ "$stderr" == *"star: galerkin, the Whitney mass matrices"* ]] ||
		fail "$stderr"
	printf '%s\n' "$output" > "$T/def"
	hodge-ops -q -s galerkin "$MESHES/torus-cavity.msh" | cmp - "$T/def"
	for k in 0 1 2 3; do
		hodge-get -i "$T/def" "S$k" > "$T/S"
		grep -q '^%%MatrixMarket matrix coordinate real symmetric$' "$T/S" ||
			fail "S$k: $(head -n 2 "$T/S")"
		grep -q '^%hodge .*kind=galerkin' "$T/S" || fail "S$k kind"
	done
	# off-diagonal entries in S1 (a diagonal star has none)
	hodge-get -i "$T/def" S1 | awk '!/^%/ && NF == 3 && $1 != $2 { n++ }
	    END { exit !(n > 0) }'
}

@test "hodge-ops: reports the true non-positive counts of a real mesh" {
	# torus_tet (PyDEC) is not well-centred
	hodge-ops -q -I -s circumcentric "$MESHES/torus_tet.node" > "$T/s"
	read -r _ n1 _ n2 <<< "$(check nonpos "$T/s")"
	[ "$n1" -gt 0 ] && [ "$n2" -gt 0 ]
	run --separate-stderr hodge-ops -s diagonal "$MESHES/torus_tet.node"
	assert_success
	[[ "$stderr" == *"star: circumcentric-unsigned, chosen by -s diagonal"* ]]
	[[ "$stderr" == *"S1: $n1 of 986, S2: $n2 of 1374"* ]] ||
		fail "stderr: $stderr"
	# and the stream says which kind it holds
	hodge-get -i <(echo "$output") S1 | grep -q '^%hodge .*kind=circumcentric-unsigned'
}

@test "hodge-ops: an explicit circumcentric star with negative entries is written, saying so" {
	# asked for by name: written without -I (tests/indefinite.bats
	# covers the stages, and the zero entries that still need -I)
	run --separate-stderr hodge-ops -s circumcentric "$MESHES/torus_tet.node"
	assert_success
	[[ "$stderr" == *"star: circumcentric, indefinite (asked for explicitly); negative entries: S1: 24 of 986, S2: 20 of 1374;"* ]] ||
		fail "$stderr"
	# a non-positive entry of another kind still needs -I
	hodge-ops -q -I -s barycentric "$MESHES/torus_tet.node" > /dev/null
}

@test "hodge-ops: non-positive counts on the finer cube mesh" {
	hodge-ops -q -I -s circumcentric "$MESHES/cube-pi-2.msh" > "$T/s"
	run check nonpos "$T/s"
	assert_output "S1 157 S2 319"
	run --separate-stderr hodge-ops -s diagonal "$MESHES/cube-pi-2.msh"
	[[ "$stderr" == *"S1: 157 of 17406, S2: 319 of 27725"* ]]
}

@test "hodge-ops: star accuracy on the cube [0,pi]^3 (Dirichlet eigenvalue 3)" {
	# the numbers of hodge-ops.1, ACCURACY, finer mesh
	for s in circumcentric:2.965 circumcentric-unsigned:2.996 barycentric:3.573; do
		hodge-ops -q -I -s "${s%%:*}" "$MESHES/cube-pi-2.msh" > "$T/s"
		run "$PYTHON" "$TESTS/lib/lambda0.py" "$T/s"
		assert_success
		awk -v got="$output" -v want="${s#*:}" 'BEGIN {
			d = got - want; if (d < 0) d = -d; exit !(d <= 1e-3) }' ||
			fail "${s%%:*}: lambda $output, documented ${s#*:}"
	done
}

@test "hodge-ops: the same mesh read from every format gives the same complex" {
	hodge-ops -q "$MESHES/torus_tet.node" > "$T/ref"
	for fmt in tetgen0 tetgen1 gmsh22 gmsh41 medit; do
		"$PYTHON" "$TESTS/lib/write_mesh.py" "$fmt" "$T/ref" "$T/m"
		case $fmt in
		tetgen*) in=$T/m.node ;;
		gmsh*) in=$T/m.msh ;;
		medit) in=$T/m.mesh ;;
		esac
		hodge-ops -q "$in" > "$T/s"
		for o in vertices edges faces tets D0 D1 D2 S0 S1 S2 S3 betti boundary2; do
			cmp -s <(hodge-get -i "$T/ref" "$o" | grep -v '^%') \
			    <(hodge-get -i "$T/s" "$o" | grep -v '^%') ||
				fail "$fmt: object $o differs"
		done
	done
}

@test "hodge-ops: reads a mesh from stdin" {
	hodge-ops -q "$MESHES/ball.msh" > "$T/a"
	hodge-ops -q < "$MESHES/ball.msh" > "$T/b"
	cmp "$T/a" "$T/b"
	hodge-ops -q - < "$MESHES/shell.mesh" > "$T/c"
	hodge-ops -q "$MESHES/shell.mesh" | cmp - "$T/c"
	# TetGen on stdin: the .node section, then the .ele section
	cat "$MESHES/torus_tet.node" "$MESHES/torus_tet.ele" | hodge-ops -q > "$T/d"
	hodge-ops -q "$MESHES/torus_tet" | cmp - "$T/d"
}

@test "hodge-ops: every object carries the mesh id, which depends on the mesh" {
	hodge-ops -q "$MESHES/ball.msh" > "$T/a"
	hodge-ops -q "$MESHES/torus.msh" > "$T/b"
	ida=$(grep -o 'mesh=[0-9a-f]*' "$T/a" | sort -u)
	idb=$(grep -o 'mesh=[0-9a-f]*' "$T/b" | sort -u)
	[ "$(echo "$ida" | wc -l)" -eq 1 ]
	[ "$(grep -c '^%%MatrixMarket' "$T/a")" -eq "$(grep -c '^%hodge .*mesh=' "$T/a")" ]
	[ "$ida" != "$idb" ]
	# the star kind is not part of the mesh
	hodge-ops -q -s barycentric "$MESHES/ball.msh" | grep -q "$ida"
}

@test "hodge-ops: Gmsh physical tags of boundary triangles are kept" {
	hodge-ops -q "$MESHES/tube.msh" > "$T/s"
	run bash -c "hodge-get -i '$T/s' face_tag | grep -v '^%' | tail -n +2 | sort | uniq -c | awk '{print \$2}' | tr '\n' ' '"
	assert_output "0 1 2 3 "
	# tags only on boundary faces
	paste <(hodge-get -i "$T/s" face_tag | grep -v '^%' | tail -n +2) \
	      <(hodge-get -i "$T/s" boundary2 | grep -v '^%' | tail -n +2) |
		awk '$1 != 0 && $2 != 1 { bad++ } END { exit bad > 0 }'
}

@test "hodge-ops: unused vertices are dropped with a warning, the map kept" {
	run --separate-stderr hodge-ops "$MESHES/bad/unused-vertex.node"
	assert_success
	[[ "$stderr" == *"dropped 1 vert"* ]] || fail "$stderr"
	echo "$output" > "$T/s"
	run bash -c "hodge-get -i '$T/s' betti | grep -v '^%' | tail -n 4 | tr '\n' ' '"
	assert_output "1 0 0 0 "
}

@test "hodge-ops: invalid meshes fail with file, line and reason, stdout empty" {
	for c in "oob:out of range" "repeated-index:repeat" "zero-volume:degenerate" \
	    "duplicate-tet:duplicate" "nan:finite" "nonmanifold-face:more than two" \
	    "truncated:"; do
		f=${c%%:*} why=${c#*:}
		fails_cleanly 1 hodge-ops "$MESHES/bad/$f.node"
		[[ "$stderr" == "hodge-ops: "*"$f."* ]] || fail "$f: no file named: $stderr"
		[[ "$stderr" == *"$why"* ]] || fail "$f: reason missing: $stderr"
	done
	fails_cleanly 1 hodge-ops "$MESHES/bad/hex.msh"
	fails_cleanly 1 hodge-ops "$MESHES/bad/nodes-count.msh"
	[[ "$stderr" == *"nodes-count.msh:"[0-9]* ]] || fail "$stderr"
}

@test "hodge-ops: a 1-based TetGen mesh reads" {
	run --separate-stderr hodge-ops "$MESHES/bad/one-based.node"
	assert_success
}

@test "hodge-ops: usage errors exit 2 with empty stdout; -h prints usage" {
	fails_cleanly 2 hodge-ops -x
	fails_cleanly 2 hodge-ops -s nosuchstar "$MESHES/ball.msh"
	fails_cleanly 2 hodge-ops -M nosuchformat "$MESHES/ball.msh"
	fails_cleanly 2 hodge-ops "$MESHES/ball.msh" "$MESHES/ball.msh"
	run hodge-ops -h
	assert_success
	assert_output --partial "usage: hodge-ops"
}

@test "hodge-ops: a missing file exits 4, a write error exits 4" {
	fails_cleanly 4 hodge-ops "$T/nonexistent.msh"
	[[ "$stderr" == *"nonexistent.msh"* ]]
	if [ -w /dev/full ]; then
		run bash -c "hodge-ops -q '$MESHES/ball.msh' > /dev/full"
		assert_equal "$status" 4
		[[ "$output" == "hodge-ops: write error"* ]] || fail "$output"
	fi
}
