#!/usr/bin/env bats
# Binary objects (hodge.5): the same objects as text, bit for bit, through
# every stage; the output follows the input unless told; bad binary
# objects fail as bad text does.

load common

binedit() { "$PYTHON" "$TESTS/lib/binedit.py" "$@"; }

# astext STREAM: every object of STREAM, as text, in one order
astext() {
	hodge-get -i "$1" $(hodge-get -l -i "$1" | cut -f1 | sort -u)
}

# banners STREAM: the first words of its banners, counted
banners() {
	grep -a -o '^%%[A-Za-z]*' "$1" | sort | uniq -c | awk '{ print $2, $1 }'
}

@test "binary: the README's long pipe, binary from hodge-ops on, gives the text pipe's objects bit for bit" {
	m=$MESHES/torus-cavity.msh
	for k in 1 2; do
		hodge-ops -q "$m" | hodge-lap all | hodge-harm -q |
		    hodge-field -k "$k" 'z*y' 'x*z' 'sin(2*x)' | hodge-solve -q |
		    hodge-split -q -N > "$T/t"
		hodge-ops -q --binary "$m" | hodge-lap all | hodge-harm -q |
		    hodge-field -k "$k" 'z*y' 'x*z' 'sin(2*x)' | hodge-solve -q |
		    hodge-split -q -N > "$T/b"
		# every object binary, none text
		run banners "$T/b"
		assert_output --regexp '^%%HodgeBinary [0-9]+$'
		astext "$T/t" > "$T/tt"
		astext "$T/b" > "$T/bt"
		cmp "$T/tt" "$T/bt" || fail "$k-form: the parts differ"
		[ "$(wc -c < "$T/b")" -lt "$(wc -c < "$T/t")" ] ||
			fail "the binary stream is not smaller"
	done
}

@test "binary: each stage follows its input; --text and --binary decide; hodge-get writes text unless --binary" {
	hodge-ops -q --binary "$MESHES/torus.msh" > "$T/b"
	hodge-ops -q "$MESHES/torus.msh" > "$T/t"
	hodge-field -q 1 0 0 < "$T/b" > "$T/fb"
	hodge-field -q --text 1 0 0 < "$T/b" > "$T/ft"
	hodge-field -q --binary 1 0 0 < "$T/t" > "$T/fb2"
	run banners "$T/fb"
	assert_output --regexp '^%%HodgeBinary [0-9]+$'
	run banners "$T/ft"
	assert_output --regexp '^%%MatrixMarket [0-9]+$'
	cmp "$T/fb" "$T/fb2"
	# hodge-get: text from a binary stream, for scipy; binary on request
	hodge-get -i "$T/b" D1 > "$T/D1.mtx"
	hodge-get -i "$T/t" D1 | cmp - "$T/D1.mtx"
	"$PYTHON" -c 'import scipy.io, sys; assert scipy.io.mmread(sys.argv[1]).shape == (4880, 3327)' "$T/D1.mtx"
	hodge-get --binary -i "$T/t" D1 > "$T/D1.bin"
	head -n 1 "$T/D1.bin" | grep -q '^%%HodgeBinary matrix coordinate integer general$'
	hodge-get -i "$T/D1.bin" D1 | cmp - "$T/D1.mtx"
	# the listing is the same for both
	diff <(hodge-get -l -i "$T/b") <(hodge-get -l -i "$T/t")
}

@test "binary: a binary stream with a text field file (-F), and a text object after binary ones" {
	hodge-ops -q --binary "$MESHES/torus.msh" > "$T/b"
	hodge-ops -q "$MESHES/torus.msh" > "$T/t"
	hodge-field -q 'y' '-x' 'z' < "$T/t" | hodge-get V > "$T/V.mtx"
	hodge-split -q -F "$T/V.mtx" -i "$T/b" > "$T/pb"
	hodge-split -q -F "$T/V.mtx" -i "$T/t" > "$T/pt"
	cmp <(astext "$T/pb") <(astext "$T/pt")
	# a binary stream, then a text object without a mesh id (as scipy
	# writes one), taken by name
	sed '/^%hodge /s/ mesh=[0-9a-f]*//' "$T/V.mtx" > "$T/V0.mtx"
	cat "$T/b" "$T/V0.mtx" > "$T/mixed"
	cat "$T/t" "$T/V0.mtx" > "$T/alltext"
	hodge-split -q -i "$T/mixed" > "$T/pm"
	hodge-split -q -i "$T/alltext" > "$T/pa"
	cmp <(astext "$T/pm") <(astext "$T/pa")
}

@test "binary: damaged binary objects fail cleanly, naming the input, the object and the entry" {
	hodge-ops -q --binary "$MESHES/torus.msh" > "$T/b"
	hodge-field -q 1 0 0 < "$T/b" > "$T/f"
	binedit "$T/b" "$T/x" D1 7 col 3328
	fails_cleanly 1 hodge-lap -i "$T/x" 1t
	[[ "$stderr" =~ ^hodge-lap:\ $T/x:[0-9]+:\ object\ \'D1\':\ binary\ entry\ 7\ of\ 14640:\ column\ index\ 3328\ out\ of\ range\ 1\.\.3327$ ]] ||
		fail "$stderr"
	binedit "$T/b" "$T/x" D1 1 row 0
	fails_cleanly 1 hodge-lap -i "$T/x" 1t
	[[ "$stderr" == *"binary entry 1 of 14640: row index 0 out of range 1..4880" ]] || fail "$stderr"
	binedit "$T/b" "$T/x" S1 3 value nan
	fails_cleanly 1 hodge-split -q -i "$T/x"
	[[ "$stderr" == *"object 'S1': binary entry 3 of "*": value is nan" ]] || fail "$stderr"
	binedit "$T/b" "$T/x" S1 3 value inf
	fails_cleanly 1 hodge-get -i "$T/x" S1
	[[ "$stderr" == *": value is infinite" ]] || fail "$stderr"
	# S1 is symmetric: (1,2) is above its diagonal
	binedit "$T/b" "$T/x" S1 1 col 2
	fails_cleanly 1 hodge-get -i "$T/x" S1
	[[ "$stderr" == *"binary entry 1 of "*": entry (1,2) above the diagonal"* ]] || fail "$stderr"
	# an integer object: edges (array integer)
	binedit "$T/b" "$T/x" edges 5 value 2.5
	fails_cleanly 1 hodge-get -i "$T/x" edges
	[[ "$stderr" == *"object 'edges': binary entry 5 of "*": value 2.5 is not an integer"* ]] || fail "$stderr"
	# two entries at one place: D1's entry 2 moved onto entry 1
	read -r row <<< "$(hodge-get -i "$T/b" D1 | grep -v '^%' | sed -n 2p | cut -d' ' -f1)"
	read -r col <<< "$(hodge-get -i "$T/b" D1 | grep -v '^%' | sed -n 2p | cut -d' ' -f2)"
	binedit "$T/b" "$T/x" D1 2 col "$col"
	binedit "$T/x" "$T/y" D1 2 row "$row"
	binedit "$T/y" "$T/x" D1 1 col "$col"
	fails_cleanly 1 hodge-get -i "$T/x" D1
	[[ "$stderr" == *"object 'D1': binary entry 2: duplicate entry ($row,$col), first as entry 1" ]] ||
		fail "$stderr"
	# cut inside the entries of the last object
	binedit "$T/f" "$T/x" V cut 3
	fails_cleanly 1 hodge-split -q -i "$T/x"
	[[ "$stderr" == *"object 'V' (line "*"): the input is cut short: 3326 of its 3327 binary entries are there" ]] ||
		fail "$stderr"
}

@test "binary: --binary and --text exclude each other; hodge-vtk writes no stream" {
	fails_cleanly 2 hodge-ops --binary --text "$MESHES/torus.msh"
	[[ "$stderr" == *"--binary and --text exclude each other"* ]] || fail "$stderr"
	hodge-ops -q --binary "$MESHES/torus.msh" > "$T/b"
	fails_cleanly 2 hodge-vtk --binary -i "$T/b" -o "$T/x.vtu"
	[[ "$stderr" == *"hodge-vtk writes a .vtu, not a stream"* ]] || fail "$stderr"
	# hodge-vtk reads binary streams
	hodge-ops -q "$MESHES/torus.msh" > "$T/t"
	hodge-vtk -q -i "$T/b" -o "$T/b.vtu"
	hodge-vtk -q -i "$T/t" -o "$T/t.vtu"
	cmp "$T/b.vtu" "$T/t.vtu"
}
