#!/usr/bin/env bats
# hodge-lap: Laplacians against hand values and an independent scipy build.

load common

lapcheck() {
	"$PYTHON" "$TESTS/lib/check_lap.py" "$@"
}

entries() { # object of a stream file -> its data lines
	hodge-get -i "$1" "$2" | grep -v '^%' | tail -n +2
}

@test "hodge-lap: one tet, by hand" {
	hodge-ops -q -s diagonal "$MESHES/one-tet.node" | hodge-lap all > "$T/s"
	# every simplex is on the boundary: the normal Laplacians of k < 3 are empty
	for k in 0 1 2; do
		run bash -c "hodge-get -i '$T/s' L${k}n | grep -v '^%' | head -n 1"
		assert_output "0 0 0"
	done
	# L3n: no interior face, the 1x1 zero matrix
	run bash -c "hodge-get -i '$T/s' L3n | grep -v '^%'"
	assert_output "1 1 0"
	# L3t = S3 D2 S2^-1 D2^T S3 = S3^2 sum_f 1/S2_f
	s3=$(entries "$T/s" S3 | awk '{print $3}')
	want=$(entries "$T/s" S2 | awk -v s3="$s3" '{ t += 1 / $3 } END { printf "%.12g", s3 * s3 * t }')
	got=$(entries "$T/s" L3t | awk '{ printf "%.12g", $3 }')
	assert_equal "$got" "$want"
	# L0t = D0^T S1 D0: rows sum to zero, diagonal = sum of S1 at the vertex
	entries "$T/s" L0t | awk '{ r[$1] += $3; if ($1 != $2) r[$2] += $3 }
		END { for (i in r) if (r[i] > 1e-12 || r[i] < -1e-12) exit 1 }'
}

@test "hodge-lap: two tets sharing a face, by hand" {
	hodge-ops -q "$MESHES/two-tets.node" | hodge-lap -N 2n 3n > "$T/s"
	# one interior face: L2n = S3_1 + S3_2 (D2 entries are +-1)
	want=$(hodge-ops -q "$MESHES/two-tets.node" | hodge-get S3 | grep -v '^%' |
		tail -n +2 | awk '{ t += $3 } END { printf "%.12g", t }')
	got=$(entries "$T/s" L2n | awk '{ printf "%.12g", $3 }')
	assert_equal "$got" "$want"
	# L3n is 2x2 with a negative coupling: the face is + for one tet, - for the other
	run bash -c "hodge-get -i '$T/s' L3n | grep -v '^%' | awk 'NR > 1 && \$1 != \$2 { print (\$3 < 0) }'"
	assert_output "1"
}

# (check_lap.py builds the diagonal stars' Laplacians; the Galerkin ones
# are checked in galerkin.bats)
@test "hodge-lap: all L_{k,t} and L_{k,n} match a scipy recomputation on every fixture" {
	for f in ball.msh torus.msh shell.mesh torus-cavity.msh two-tunnels.msh \
	    two-balls.msh torus_tet.node; do
		hodge-ops -q -s diagonal "$MESHES/$f" | hodge-lap all > "$T/s"
		run lapcheck "$T/s"
		assert_success
		assert_output "8"
	done
}

@test "hodge-lap: L_{k,A} on a tagged region matches scipy; a wrong region does not" {
	hodge-ops -q -s diagonal "$MESHES/tee.msh" | hodge-lap -b n=2,3 0A 1A 2A 3A > "$T/s"
	run lapcheck "$T/s" 2,3
	assert_success
	assert_output "4"
	run lapcheck "$T/s" 2
	assert_failure
	grep -q '^%hodge name=L1A .*kind=A=tags:2,3' "$T/s"
}

@test "hodge-lap: region from a label object equals region from tags" {
	hodge-ops -q "$MESHES/tube.msh" > "$T/ops"
	# a label object built with awk: faces tagged 2 or 3
	{
		cat "$T/ops"
		id=$(grep -o 'mesh=[0-9a-f]*' "$T/ops" | head -n 1)
		echo '%%MatrixMarket matrix array integer general'
		echo "%hodge name=openings $id rows=faces cols=mask"
		hodge-get -i "$T/ops" face_tag | grep -v '^%' |
			awk 'NR == 1 { print; next } { print ($1 == 2 || $1 == 3) }'
		# the same region as labels: 2 (N) on A, 1 (T) on the rest
		echo '%%MatrixMarket matrix array integer general'
		echo "%hodge name=regions $id rows=faces cols=region"
		hodge-get -i "$T/ops" face_tag | grep -v '^%' |
			awk 'NR == 1 { print; next } { print ($1 == 0 ? 0 : $1 == 2 || $1 == 3 ? 2 : 1) }'
		# objects with a mesh id are closed by an end marker (hodge.5)
		echo '%hodge end 2'
	} > "$T/lab"
	hodge-lap -N -B regions -i "$T/lab" 1A | hodge-get L1A | grep -v '^%' > "$T/a"
	hodge-lap -N -b n=2,3 -i "$T/ops" 1A | hodge-get L1A | grep -v '^%' > "$T/b"
	cmp "$T/a" "$T/b"
	# the old spellings: -a with 0/1 flags, -A with tags, each with a warning
	run --separate-stderr bash -c "hodge-lap -N -a openings -i '$T/lab' 1A | hodge-get L1A | grep -v '^%'"
	assert_success
	cmp - "$T/a" <<< "$output"
	[[ "$stderr" == *"hodge-lap: warning: -a is an old spelling"* ]]
	run --separate-stderr bash -c "hodge-lap -N -A 2,3 -i '$T/ops' 1A | hodge-get L1A | grep -v '^%'"
	cmp - "$T/a" <<< "$output"
	[[ "$stderr" == *"hodge-lap: warning: -A is an old spelling"* ]]
	# -q silences the warning
	run --separate-stderr hodge-lap -q -N -A 2,3 -i "$T/ops" 1A
	assert_equal "$stderr" ""
}

@test "hodge-lap: passes its input through unless -N" {
	hodge-ops -q "$MESHES/ball.msh" > "$T/ops"
	hodge-lap -i "$T/ops" 1t > "$T/s"
	# all but the input's end marker, then the new objects and a marker
	sed '$d' "$T/ops" > "$T/body"
	head -c "$(wc -c < "$T/body")" "$T/s" | cmp - "$T/body"
	[ "$(tail -n 1 "$T/s")" = "%hodge end $(($(grep -c '^%%MatrixMarket' "$T/ops") + 1))" ]
	run bash -c "hodge-lap -N -i '$T/ops' 1t | hodge-get -l | cut -f 1"
	assert_output "L1t"
}

@test "hodge-lap: bad requests fail cleanly" {
	hodge-ops -q "$MESHES/tube.msh" > "$T/ops"
	fails_cleanly 2 hodge-lap -i "$T/ops"
	fails_cleanly 2 hodge-lap -i "$T/ops" 4t
	fails_cleanly 2 hodge-lap -i "$T/ops" 1A
	fails_cleanly 2 hodge-lap -i "$T/ops" -b n=2 1t
	fails_cleanly 2 hodge-lap -i "$T/ops" -b n=x 1A
	fails_cleanly 2 hodge-lap -i "$T/ops" -b u=2 1A
	fails_cleanly 2 hodge-lap -i "$T/ops" -b 2 1A
	fails_cleanly 1 hodge-lap -i "$T/ops" -b n=9 1A
	[[ "$stderr" == *"no boundary face has tag 9"* ]]
	# a stream without the operators
	hodge-get -i "$T/ops" betti > "$T/b"
	fails_cleanly 1 hodge-lap -i "$T/b" 1t
	[[ "$stderr" == *"no object named 'D0'"* ]] || fail "$stderr"
	fails_cleanly 4 hodge-lap -i "$T/nonexistent" 1t
}

@test "hodge-lap: refuses to mix objects of two meshes, even of equal sizes" {
	# the same tets on coordinates scaled by 2: every size agrees
	awk 'NR == 1 || /^#/ { print; next } { print $1, 2 * $2, 2 * $3, 2 * $4 }' \
		"$MESHES/torus_tet.node" > "$T/big.node"
	cp "$MESHES/torus_tet.ele" "$T/big.ele"
	hodge-ops -q "$MESHES/torus_tet.node" > "$T/a"
	hodge-ops -q "$T/big.node" | hodge-get S1 > "$T/b"
	cat "$T/a" "$T/b" > "$T/ab"
	fails_cleanly 1 hodge-lap -i "$T/ab" 1t
	[[ "$stderr" == *"belongs to mesh"* ]] || fail "$stderr"
	# while the unmixed stream works
	hodge-lap -i "$T/a" 1t > /dev/null
}
