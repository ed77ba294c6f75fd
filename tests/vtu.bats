#!/usr/bin/env bats
# hodge-field -P/-C file.vtu:NAME: the point and cell data of a .vtu read
# directly, from hodge-vtk's files (raw appended) and from VTK's own
# writer (ascii, inline base64, appended base64 and raw, UInt64 headers,
# big-endian), against the expressions and scripts/vtu-data; and the
# files it must refuse, each with its one-line message.

load common

assert_stderr_has() {
	case "$stderr" in
	*"$1"*) ;;
	*) fail "stderr lacks '$1': $stderr" ;;
	esac
}

# maxdiff A B: the largest |a - b| / max |b| of two one-column objects,
# "" if either has no values
maxdiff() {
	paste <(grep -v '^%' "$1" | tail -n +2) <(grep -v '^%' "$2" | tail -n +2) |
		awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > m) m = d
			b = $2 < 0 ? -$2 : $2; if (b > s) s = b; n++ }
			END { if (n) printf "%.3g\n", (s > 0 ? m / s : m) }'
}

# below D TOL: D is a number below TOL
below() {
	awk -v d="$1" -v t="$2" 'BEGIN { exit !(d != "" && d + 0 < t + 0) }' ||
		fail "difference '$1', not below $2"
}

setup_file() {
	local d=$BATS_FILE_TMPDIR m
	"$PYTHON" -c 'import vtk' 2> /dev/null ||
		skip "VTK's Python bindings (python3-vtk9) are not installed"
	hodge-ops -q "$MESHES/torus.msh" > "$d/ops"
	for m in ascii binary appended raw uint64 bigendian zlib zlib-raw \
	    zlib-appended lz4; do
		"$PYTHON" "$TESTS/lib/write_vtu.py" "$d/ops" "$d/$m.vtu" $m
	done
}

@test "hodge-field -P/-C: a .vtu of hodge-vtk (raw appended) round trip: constant 1- and 2-forms, a 0-form, a 3-form" {
	F=$BATS_FILE_TMPDIR
	# a linear scalar as a 0-form, a density as a 3-form, from samples
	"$PYTHON" - "$F/ops" "$T" <<'EOF'
import sys, numpy as np, hodgeio
o = hodgeio.load(sys.argv[1])
X = np.asarray(o["vertices"][1]); T = np.asarray(o["tets"][1]).astype(int) - 1
for name, v in (("f", 1 + 2 * X[:, 0] - X[:, 1] + 0.25 * X[:, 2]),
                ("rho", 1 + X[T].mean(axis=1)[:, 0])):
    with open(sys.argv[2] + "/" + name + ".mtx", "w") as f:
        f.write("%%%%MatrixMarket matrix array real general\n%d 1\n" % len(v))
        f.write("".join(repr(float(x)) + "\n" for x in v))
EOF
	hodge-field -i "$F/ops" -- 1 -2 0.5 | hodge-field -k 2 -n B -- 0.3 1 -4 |
		hodge-field -k 0 -n f -P "$T/f.mtx" |
		hodge-field -k 3 -n rho -C "$T/rho.mtx" > "$T/s"
	hodge-vtk -q -i "$T/s" -o "$T/s.vtu" V B f rho
	for k in 1 2; do
		name=$([ $k = 1 ] && echo V || echo B)
		hodge-get -i "$T/s" $name > "$T/want"
		for at in P C; do
			hodge-field -N -k $k -i "$F/ops" -$at "$T/s.vtu:$name" |
				hodge-get V > "$T/got"
			below "$(maxdiff "$T/got" "$T/want")" 1e-13
			# as scripts/vtu-data and the Matrix Market samples give it
			site=$([ $at = P ] && echo -p || echo -c)
			"$TOP/scripts/vtu-data" $site "$T/s.vtu" $name > "$T/samples"
			hodge-field -N -k $k -i "$F/ops" -$at "$T/samples" |
				hodge-get V > "$T/via"
			cmp "$T/got" "$T/via"
		done
	done
	# the 0-form's values are the point scalars, bit for bit; the
	# 3-form's cochain comes back from its density to rounding
	hodge-field -N -k 0 -i "$F/ops" -P "$T/s.vtu:f" | hodge-get V > "$T/got"
	hodge-get -i "$T/s" f | sed 's/name=f/name=V/' > "$T/want"
	cmp <(grep -v '^%' "$T/got") <(grep -v '^%' "$T/want")
	hodge-field -N -k 3 -i "$F/ops" -C "$T/s.vtu:rho" | hodge-get V > "$T/got"
	hodge-get -i "$T/s" rho > "$T/want"
	below "$(maxdiff "$T/got" "$T/want")" 1e-14
}

@test "hodge-field -P: VTK's ascii, base64, appended, UInt64 and big-endian .vtu: a linear field's exact 1- and 2-forms" {
	F=$BATS_FILE_TMPDIR
	grep -q 'format="ascii"' "$F/ascii.vtu"
	grep -q 'format="binary"' "$F/binary.vtu"
	grep -q 'encoding="base64"' "$F/appended.vtu"
	grep -aq 'encoding="raw"' "$F/raw.vtu"
	grep -aq 'header_type="UInt64"' "$F/uint64.vtu"
	grep -q 'byte_order="BigEndian"' "$F/bigendian.vtu"
	for k in 1 2; do
		hodge-field -N -k $k -i "$F/ops" '1 + 2*x - y + 3*z' '0.5*x + z' \
		    '2 - y' | hodge-get V > "$T/want"
		for m in ascii binary appended raw uint64 bigendian; do
			hodge-field -N -k $k -i "$F/ops" -P "$F/$m.vtu:L" |
				hodge-get V > "$T/$m"
			below "$(maxdiff "$T/$m" "$T/want")" 1e-13
			"$TOP/scripts/vtu-data" -p "$F/$m.vtu" L > "$T/samples"
			hodge-field -N -k $k -i "$F/ops" -P "$T/samples" |
				hodge-get V > "$T/via"
			cmp "$T/$m" "$T/via" || fail "$m, k=$k: not as scripts/vtu-data"
		done
	done
}

@test "hodge-field -C: VTK's ascii and base64 cell data: a constant field exact, a density integrated, a 0-form from points" {
	F=$BATS_FILE_TMPDIR
	for m in ascii binary; do
		for k in 1 2; do
			hodge-field -N -k $k -i "$F/ops" 0.3 -1.5 2 |
				hodge-get V > "$T/want"
			hodge-field -N -k $k -i "$F/ops" -C "$F/$m.vtu:K" |
				hodge-get V > "$T/got"
			below "$(maxdiff "$T/got" "$T/want")" 1e-13
		done
		# scalars: as scripts/vtu-data and Matrix Market samples give them
		for s in "3 C rho" "0 P f"; do
			set -- $s
			"$TOP/scripts/vtu-data" "$F/$m.vtu" $3 > "$T/samples"
			hodge-field -N -k $1 -i "$F/ops" -$2 "$F/$m.vtu:$3" |
				hodge-get V > "$T/got"
			hodge-field -N -k $1 -i "$F/ops" -$2 "$T/samples" |
				hodge-get V > "$T/via"
			cmp "$T/got" "$T/via"
		done
	done
}

@test "hodge-field: a .vtu without its array name, a wrong name, the other site, a vector for a scalar" {
	F=$BATS_FILE_TMPDIR
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$F/binary.vtu"
	assert_equal "$stderr" "hodge-field: $F/binary.vtu:5: a .vtu: name the point array, as -P $F/binary.vtu:NAME (point arrays: L, f)"
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$F/binary.vtu:W"
	assert_equal "$stderr" "hodge-field: $F/binary.vtu:5: no point array 'W' (point arrays: L, f)"
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$F/binary.vtu:K"
	assert_stderr_has "no point array 'K' (point arrays: L, f); 'K' is cell data, for -C"
	fails_cleanly 1 hodge-field -i "$F/ops" -C "$F/raw.vtu:L"
	assert_stderr_has "no cell array 'L' (cell arrays: K, rho); 'L' is point data, for -P"
	fails_cleanly 1 hodge-field -i "$F/ops" -k 3 -C "$F/ascii.vtu:K"
	assert_equal "$stderr" "hodge-field: $F/ascii.vtu: cell array 'K' has 3 components; a 3-form from samples wants 1 (a scalar)"
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$F/ascii.vtu:f"
	assert_stderr_has "point array 'f' has 1 component; a 1-form from samples wants 3 (a vector)"
	# a .vtu on stdin: -:NAME, and without a name the same listing
	hodge-field -N -i "$F/ops" -P -:L < "$F/binary.vtu" > "$T/a"
	hodge-field -N -i "$F/ops" -P "$F/binary.vtu:L" > "$T/b"
	cmp "$T/a" "$T/b"
	run --separate-stderr hodge-field -N -i "$F/ops" -P - < "$F/binary.vtu"
	assert_equal "$status" 1
	assert_equal "$stderr" "hodge-field: <stdin>:5: a .vtu: name the point array, as -P -:NAME (point arrays: L, f)"
	# usage: an empty name, a name with expressions
	fails_cleanly 2 hodge-field -i "$F/ops" -P "$F/ascii.vtu:"
	assert_stderr_has "no array name after the colon"
	fails_cleanly 2 hodge-field -i "$F/ops" -P "$F/ascii.vtu:L" x y z
	# a Matrix Market file named as a .vtu, and a .vtu that is not there
	hodge-field -N -i "$F/ops" 1 0 0 > "$T/m.vtu"
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$T/m.vtu:V"
	assert_stderr_has "$T/m.vtu:1: text before the root element (not an XML file)"
	fails_cleanly 4 hodge-field -i "$F/ops" -P "$T/none.vtu:V"
	assert_equal "$stderr" "hodge-field: cannot open $T/none.vtu: No such file or directory"
}

@test "hodge-field: a .vtu of another mesh, or of this one numbered otherwise, is refused" {
	F=$BATS_FILE_TMPDIR
	hodge-ops -q "$MESHES/ball.msh" > "$T/ball.ops"
	"$PYTHON" "$TESTS/lib/write_vtu.py" "$T/ball.ops" "$T/ball.vtu" binary
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$T/ball.vtu:L"
	run hodge-get -i "$F/ops" -l
	nv=$(echo "$output" | awk '$1 == "vertices" { split($5, a, "x"); print a[1] }')
	nt=$(echo "$output" | awk '$1 == "tets" { split($5, a, "x"); print a[1] }')
	bnv=$(hodge-get -i "$T/ball.ops" -l | awk '$1 == "vertices" { split($5, a, "x"); print a[1] }')
	bnt=$(hodge-get -i "$T/ball.ops" -l | awk '$1 == "tets" { split($5, a, "x"); print a[1] }')
	assert_equal "$stderr" "hodge-field: $T/ball.vtu:4: $bnv points and $bnt cells, the stream's mesh $nv vertices and $nt tets: not the mesh of the stream"
	"$PYTHON" "$TESTS/lib/write_vtu.py" "$F/ops" "$T/p.vtu" ascii swap-points
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$T/p.vtu:L"
	assert_stderr_has "point 1 is ("
	assert_stderr_has "not the mesh of the stream, or numbered otherwise"
	"$PYTHON" "$TESTS/lib/write_vtu.py" "$F/ops" "$T/c.vtu" raw swap-cells
	fails_cleanly 1 hodge-field -i "$F/ops" -C "$T/c.vtu:K"
	assert_stderr_has "cell 1 is the tet of vertices"
	# the same file unchanged passes (the check is not always failing)
	"$PYTHON" "$TESTS/lib/write_vtu.py" "$F/ops" "$T/ok.vtu" raw
	hodge-field -N -i "$F/ops" -C "$T/ok.vtu:K" > /dev/null
}

@test "hodge-field: zlib-compressed .vtu (VTK's default) in every encoding give the values of the uncompressed file" {
	F=$BATS_FILE_TMPDIR
	grep -q 'compressor="vtkZLibDataCompressor"' "$F/zlib.vtu"
	for a in P:L C:K; do
		hodge-field -N -i "$F/ops" -${a%:*} "$F/binary.vtu:${a#*:}" | hodge-get V > "$T/b"
		for m in zlib zlib-raw zlib-appended; do
			hodge-field -N -i "$F/ops" -${a%:*} "$F/$m.vtu:${a#*:}" | hodge-get V > "$T/a"
			cmp "$T/a" "$T/b" || fail "$m, $a: not the values of binary.vtu"
		done
	done
	# VTK's ascii files say compressor= too: their ascii arrays are read
	grep -q 'compressor=' "$F/ascii.vtu" || skip "this VTK writes no compressor= in ascii files"
	hodge-field -N -i "$F/ops" -P "$F/ascii.vtu:L" > /dev/null
}

@test "hodge-field: other compressors are refused by name, damaged zlib data fail, and scripts/vtu-data reads them" {
	F=$BATS_FILE_TMPDIR
	grep -q 'compressor="vtkLZ4DataCompressor"' "$F/lz4.vtu"
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$F/lz4.vtu:L"
	assert_equal "$stderr" "hodge-field: $F/lz4.vtu:6: point array 'L' is compressed with vtkLZ4DataCompressor, which hodge-field does not read (it reads vtkZLibDataCompressor): take it out with hodge-vtu-data (scripts/vtu-data), or write the file with zlib or uncompressed"
	"$TOP/scripts/vtu-data" -p "$F/lz4.vtu" L > "$T/samples"
	hodge-field -N -i "$F/ops" -P "$T/samples" | hodge-get V > "$T/a"
	hodge-field -N -i "$F/ops" -P "$F/binary.vtu:L" | hodge-get V > "$T/b"
	cmp "$T/a" "$T/b"
	# raw appended zlib data of L (offset 0), several blocks of 1000
	# bytes: a byte of the first block changed, then the block size
	edit() { "$PYTHON" - "$F/zlib-raw.vtu" "$@" <<'EOF'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
at = b.index(b"_", b.index(b"<AppendedData")) + 1
nb = struct.unpack_from("<I", b, at)[0]
assert nb > 1, "L is one block: the test wants several"
if sys.argv[3] == "block":
    b[at + 4 * (3 + nb) + 5] ^= 0xff
elif sys.argv[3] == "size":
    struct.pack_into("<I", b, at + 4, 1)
else:   # blocks of one byte, as many as the array's bytes
    want = 3 * 8 * int(sys.argv[4])
    struct.pack_into("<III", b, at, want, 1, 1)
open(sys.argv[2], "wb").write(b)
print(nb)
EOF
	}
	edit "$T/z.vtu" block > /dev/null
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$T/z.vtu:L"
	assert_stderr_has "hodge-field: $T/z.vtu:5: point array 'L': block 1 does not inflate to its 1000 bytes"
	nb=$(edit "$T/h.vtu" size)
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$T/h.vtu:L"
	assert_stderr_has "point array 'L': compressed header of $nb blocks of 1 bytes"
	# blocks of one byte, as many as the array has: their sizes, read
	# from what follows, run past the file
	edit "$T/c.vtu" count "$(hodge-get -i "$F/ops" -l | awk '$1 == "vertices" { split($5, a, "x"); print a[1] }')" > /dev/null
	fails_cleanly 1 hodge-field -i "$F/ops" -P "$T/c.vtu:L"
	assert_stderr_has "hodge-field: $T/c.vtu:5: point array 'L': "
	assert_stderr_has "more than the file"
}

# broken FILE: a variant of $F/ascii.vtu, $F/binary.vtu or $F/raw.vtu made by a
# sed or a truncation, then hodge-field on it must fail with status 1,
# empty stdout and the message given
@test "hodge-field: malformed .vtu files fail with one line naming the file and the line" {
	F=$BATS_FILE_TMPDIR
	check() { # file site:array message
		fails_cleanly 1 hodge-field -i "$F/ops" -${2%%:*} "$1:${2#*:}"
		assert_equal "${#lines[@]}" 0
		[ "$(printf '%s\n' "$stderr" | wc -l)" = 1 ] || fail "not one line: $stderr"
		assert_stderr_has "hodge-field: $1:$3"
	}
	# XML: a mismatched end tag, an attribute twice, no quotes, the end
	sed 's#</PointData>#</CellData>#' "$F/ascii.vtu" > "$T/a.vtu"
	check "$T/a.vtu" P:L "$(grep -n '</PointData>' "$F/ascii.vtu" | cut -d: -f1): </CellData> where </PointData> was expected"
	sed '4s/NumberOfPoints/NumberOfCells="1" NumberOfPoints/' "$F/ascii.vtu" > "$T/b.vtu"
	check "$T/b.vtu" P:L "4: an attribute given twice"
	sed '4s/NumberOfPoints="\([0-9]*\)"/NumberOfPoints=\1/' "$F/ascii.vtu" > "$T/c.vtu"
	check "$T/c.vtu" P:L "4: an attribute value without quotes"
	head -c 2000 "$F/ascii.vtu" > "$T/d.vtu"
	check "$T/d.vtu" P:L "6: the file ends inside <DataArray>"
	sed 's/<!DOCTYPE x>//; 1a<!DOCTYPE x>' "$F/ascii.vtu" > "$T/e.vtu"
	check "$T/e.vtu" P:L "2: a '<!' declaration"
	# VTK: another type, two pieces, a bad count
	sed 's/type="UnstructuredGrid"/type="PolyData"/' "$F/ascii.vtu" > "$T/f.vtu"
	check "$T/f.vtu" P:L "2: a VTK file of type=\"PolyData\", not UnstructuredGrid"
	sed 's#</Piece>#</Piece><Piece NumberOfPoints="0" NumberOfCells="0"/>#' "$F/ascii.vtu" > "$T/g.vtu"
	check "$T/g.vtu" P:L "3: more than one Piece"
	sed '4s/NumberOfPoints="[0-9]*"/NumberOfPoints="12x"/' "$F/ascii.vtu" > "$T/h.vtu"
	check "$T/h.vtu" P:L "4: a Piece without NumberOfPoints= and NumberOfCells= counts"
	# ascii values: not a number, one missing, one too many
	awk 'done || !/format="ascii"/ { print; next } { print; getline; sub(/[^ ]+/, "1.5x"); print; done = 1 }' \
	    "$F/ascii.vtu" > "$T/i.vtu"
	check "$T/i.vtu" P:L "6: point array 'L': value 1 '1.5x' is not a finite decimal number"
	awk 'done || !/format="ascii"/ { print; next } { print; getline; sub(/[^ ]+ /, ""); print; done = 1 }' \
	    "$F/ascii.vtu" > "$T/j.vtu"
	check "$T/j.vtu" P:L "6: point array 'L': "
	assert_stderr_has "values, $(($(hodge-get -i "$F/ops" -l | awk '$1 == "vertices" { split($5, a, "x"); print a[1] }') * 3)) expected"
	awk 'done || !/format="ascii"/ { print; next } { print; getline; print "1 " $0; done = 1 }' \
	    "$F/ascii.vtu" > "$T/k.vtu"
	check "$T/k.vtu" P:L "6: point array 'L': more than its"
	# base64: a character outside the alphabet, a block cut short
	awk 'done || !/format="binary"/ { print; next } { print; getline; sub(/A/, "*"); print; done = 1 }' \
	    "$F/binary.vtu" > "$T/l.vtu"
	check "$T/l.vtu" P:L "6: point array 'L': a character that is not base64"
	for cut in 400 401; do
		awk -v n=$cut 'done || !/format="binary"/ { print; next }
		    { print; getline; match($0, /^ */); print substr($0, 1, RLENGTH + n); done = 1 }' \
		    "$F/binary.vtu" > "$T/m.vtu"
		check "$T/m.vtu" P:L "6: point array 'L': $([ $cut = 400 ] &&
		    echo "fewer bytes than the array needs" ||
		    echo "base64 text cut inside a quad")"
	done
	# raw appended: the file cut inside a block, an offset out of range
	head -c $(($(wc -c < "$F/raw.vtu") - 1000)) "$F/raw.vtu" > "$T/n.vtu"
	check "$T/n.vtu" C:K "$(grep -an 'Name="types"' "$F/raw.vtu" | cut -d: -f1): array 'types': the file ends inside its block"
	sed '0,/offset="[0-9]*"/s//offset="99999999"/' "$F/raw.vtu" > "$T/o.vtu"
	check "$T/o.vtu" P:L "$(grep -an 'Name="L"' "$F/raw.vtu" | cut -d: -f1): point array 'L': offset=\"99999999\" is past the end of the file"
	# and the unbroken files pass
	for f in ascii binary raw; do
		hodge-field -N -i "$F/ops" -P "$F/$f.vtu:L" > /dev/null
	done
}
