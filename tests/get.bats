#!/usr/bin/env bats
# hodge-get: listing, extraction, -d, scipy round trips, shortest
# printing, strict reading.

load common

check() {
	"$PYTHON" "$TESTS/lib/check_get.py" "$@"
}

# The streams are made once: hodge-ops is not under test here.  The
# diagonal star, whose entry counts the tests below know.
setup_file() {
	local d=$BATS_FILE_TMPDIR
	hodge-ops -q -s diagonal "$BATS_TEST_DIRNAME/meshes/torus.msh" > "$d/torus.hodge"
	hodge-ops -q -s diagonal "$BATS_TEST_DIRNAME/meshes/torus_tet.node" > "$d/tet.hodge"
	hodge-ops -q -s diagonal "$BATS_TEST_DIRNAME/meshes/one-tet.node" > "$d/one.hodge"
	hodge-ops -q -s diagonal "$BATS_TEST_DIRNAME/meshes/ball.msh" |
		hodge-lap 1t > "$d/ball.hodge"
	# matrices written by scipy.io.mmwrite, hard doubles (check_get.py)
	mkdir "$d/sw"
	"$PYTHON" "$BATS_TEST_DIRNAME/lib/check_get.py" fixtures "$d/sw"
}

S=$BATS_FILE_TMPDIR/torus.hodge
SW=$BATS_FILE_TMPDIR/sw

names_of() { # stream -> its object names in order, one a line
	sed -n 's/^%hodge name=\([^ ]*\).*/\1/p' "$1"
}

index_of() { # stream name -> the object's number in the stream, as 001
	printf '%03d' "$(names_of "$1" | grep -nx -m 1 "$2" | cut -d: -f1)"
}

split_stream() { # stream dir: each object's text as it stands, dir/001 ...
	mkdir -p "$2"
	awk -v d="$2" '/^%%MatrixMarket/ { if (f) close(f); f = sprintf("%s/%03d", d, ++k) }
		/^%hodge end/ { next } { print > f }' "$1"
}

expected_list() { # stream -> the listing of hodge-get.1, made with awk
	awk -v OFS='\t' '
	function flush() {
		if (k)
			print name, lay, fld, sym, size, nnz, "rows=" rows,
			    "cols=" cols, "kind=" kind
	}
	/^%%MatrixMarket/ {
		flush(); k++; lay = $3; fld = $4; sym = $5
		name = rows = cols = kind = ""; need = 1; next
	}
	/^%hodge / {
		for (i = 2; i <= NF; i++) {
			e = index($i, "="); key = substr($i, 1, e - 1)
			v = substr($i, e + 1)
			if (key == "name") name = v
			else if (key == "rows") rows = v
			else if (key == "cols") cols = v
			else if (key == "kind") kind = v
		}
		next
	}
	/^%/ { next }
	need { size = $1 "x" $2; nnz = lay == "coordinate" ? $3 : $1 * $2; need = 0 }
	END { flush() }' "$1"
}

# fails_quick STATUS CMD...: fails_cleanly without bats' run, which costs
# more than hodge-get itself, for the long loops; sets $stderr.
fails_quick() {
	local want=$1 st=0
	shift
	"$@" > "$T/fq.out" 2> "$T/fq.err" || st=$?
	stderr=$(< "$T/fq.err")
	[ "$st" -eq "$want" ] || fail "$*: status $st, want $want: $stderr"
	[ ! -s "$T/fq.out" ] || fail "$*: stdout not empty"
	[ -n "$stderr" ] || fail "$*: no message on stderr"
}

# ---- listing ----------------------------------------------------------

@test "hodge-get -l: every object of a hodge-ops stream, in order" {
	run --separate-stderr hodge-get -l -i "$S"
	assert_success
	assert_equal "$stderr" ""
	echo "$output" > "$T/list"
	# every object has a line (hodge-ops names them all)
	[ "$(wc -l < "$T/list")" -eq "$(grep -c '^%%MatrixMarket' "$S")" ]
	[ "$(wc -l < "$T/list")" -ge 21 ]
	diff <(cut -f 1 "$T/list") <(names_of "$S")
	# tab-separated, 9 fields: each one as the stream text says
	awk -F '\t' 'NF != 9 { print "line " NR ": " NF " fields"; bad = 1 }
		END { exit bad }' "$T/list"
	diff "$T/list" <(expected_list "$S")
	# and the same from standard input, with and without -i -
	hodge-get -l < "$S" | cmp - "$T/list"
	hodge-get -l -i - < "$S" | cmp - "$T/list"
}

@test "hodge-get -l: listing of a Laplacian stream (symmetric, off-diagonal)" {
	f=$BATS_FILE_TMPDIR/ball.hodge
	diff <(hodge-get -l -i "$f") <(expected_list "$f")
	run bash -c "hodge-get -l -i '$f' | grep '^L1t	'"
	assert_output --regexp '^L1t	coordinate	real	symmetric	2092x2092	[0-9]+	rows=edges	cols=edges	kind=$'
}

# ---- taking objects out -------------------------------------------------

@test "hodge-get NAME: writes exactly that object, for every object" {
	# TetGen input: a smaller stream than the torus, every object alone
	f=$BATS_FILE_TMPDIR/tet.hodge
	split_stream "$f" "$T/want"
	mkdir "$T/got"
	k=0
	for n in $(names_of "$f"); do
		k=$((k + 1))
		hodge-get -i "$f" "$n" > "$T/got/$(printf %03d $k)" 2> "$T/err" ||
			fail "$n: status $?"
		[ ! -s "$T/err" ] || fail "$n: $(cat "$T/err")"
	done
	[ "$k" -eq "$(grep -c '^%%MatrixMarket' "$f")" ]
	diff -r "$T/want" "$T/got"
	# a large object of the torus stream, stderr empty
	split_stream "$S" "$T/tobj"
	run --separate-stderr hodge-get -i "$S" D1
	assert_success
	assert_equal "$stderr" ""
	hodge-get -i "$S" D1 | cmp - "$T/tobj/$(index_of "$S" D1)"
}

@test "hodge-get: several names, in the order given" {
	split_stream "$S" "$T/obj"
	o() { echo "$T/obj/$(index_of "$S" "$1")"; }
	hodge-get -i "$S" S1 D0 vertices betti > "$T/got"
	# several objects are a stream: the end marker follows them
	{ cat "$(o S1)" "$(o D0)" "$(o vertices)" "$(o betti)"
		echo '%hodge end 4'; } | cmp - "$T/got"
	# a name given twice is written twice
	hodge-get -i "$S" betti betti |
		cmp - <(cat "$(o betti)" "$(o betti)"; echo '%hodge end 2')
}

@test "hodge-get: every object taken out and concatenated is the stream, byte for byte" {
	hodge-get -i "$S" $(names_of "$S") | cmp - "$S"
	f=$BATS_FILE_TMPDIR/tet.hodge
	hodge-get -i "$f" $(names_of "$f") | cmp - "$f"
	f=$BATS_FILE_TMPDIR/ball.hodge
	hodge-get -i "$f" $(names_of "$f") | cmp - "$f"
}

@test "hodge-lap, hodge-field: objects read from a file go on as from a pipe, from any offset, past the read buffer" {
	# read from a regular file, the objects a stage writes on unchanged
	# are copied from the file, found by their offset (stream/rawsrc.c):
	# 11 MB, past the reader's 4 MB buffer, from offset 0 and from the
	# offset a command before left the file at
	hodge-ops -q "$MESHES/torus-cavity-11k.msh" > "$T/big"
	[ "$(wc -c < "$T/big")" -gt 8388608 ] || fail "the stream is too small"
	cat "$T/big" | hodge-lap 1t > "$T/pipe"
	hodge-lap 1t < "$T/big" > "$T/file"
	cmp "$T/pipe" "$T/file"
	hodge-lap -i "$T/big" 1t | cmp - "$T/pipe"
	n=$(wc -c < "$S")
	cat "$S" "$T/big" > "$T/two"
	{ dd bs="$n" count=1 of=/dev/null status=none; hodge-lap 1t; } \
	    < "$T/two" > "$T/off"
	cmp "$T/pipe" "$T/off"
	cat "$T/big" | hodge-field 'y' 'z' 'x' > "$T/fpipe"
	hodge-field 'y' 'z' 'x' < "$T/big" | cmp - "$T/fpipe"
}

@test "hodge-get: a name twice in the stream refers to its last object" {
	cat > "$T/s" <<'EOF'
%%MatrixMarket matrix array real general
%hodge name=A
1 1
1
%%MatrixMarket matrix array real general
%hodge name=B
1 1
2
%%MatrixMarket matrix array real general
%hodge name=A
1 1
3
EOF
	run hodge-get -i "$T/s" A
	assert_success
	assert_output "$(tail -n 4 "$T/s")"
	# -l lists both
	run bash -c "hodge-get -l -i '$T/s' | cut -f 1 | tr '\n' ' '"
	assert_output "A B A "
	hodge-get -d "$T/d" -i "$T/s"
	tail -n 4 "$T/s" | cmp - "$T/d/A.mtx"
}

# ---- -d ---------------------------------------------------------------

@test "hodge-get -d: one file per object, stdout empty, files concatenate to the stream" {
	run --separate-stderr hodge-get -d "$T/ops" -i "$S"
	assert_success
	assert_equal "$output" ""
	assert_equal "$stderr" ""
	diff <(ls "$T/ops") <(names_of "$S" | sed 's/$/.mtx/' | sort)
	# (with the stream's end marker, which no lone object has)
	{ cat $(names_of "$S" | sed "s|^|$T/ops/|; s|\$|.mtx|"); tail -n 1 "$S"; } |
		cmp - "$S"
	# each file is what hodge-get NAME writes
	hodge-get -i "$S" S2 | cmp - "$T/ops/S2.mtx"
	# an existing directory is fine; the files are rewritten
	echo junk > "$T/ops/S0.mtx"
	hodge-get -d "$T/ops" -i "$S"
	hodge-get -i "$S" S0 | cmp - "$T/ops/S0.mtx"
}

@test "hodge-get -d with names: only the named objects" {
	hodge-get -d "$T/ops" -i "$S" D0 D1 D2 S0 S1 S2 S3
	run ls "$T/ops"
	assert_output "D0.mtx
D1.mtx
D2.mtx
S0.mtx
S1.mtx
S2.mtx
S3.mtx"
	hodge-get -i "$S" D1 | cmp - "$T/ops/D1.mtx"
	# a missing name is an error
	fails_cleanly 1 hodge-get -d "$T/x" -i "$S" D0 nosuch
	[[ "$stderr" == *"no object named 'nosuch'"* ]] || fail "$stderr"
}

@test "hodge-get -d: refuses an object without a name, skips it when names are given" {
	# a named stream with a scipy matrix (no name, no mesh) in the middle
	{ hodge-get -i "$S" betti; cat "$SW/coo.mtx"; hodge-get -i "$S" S3
		echo '%hodge end 3'; } > "$T/s"
	fails_cleanly 1 hodge-get -d "$T/d" -i "$T/s"
	[[ "$stderr" == "hodge-get: $T/s:8: object without a name: -d needs names"* ]] ||
		fail "$stderr"
	fails_cleanly 1 hodge-get -d "$T/e" -i "$SW/coo.mtx"
	[[ "$stderr" == *"coo.mtx:1: object without a name"* ]] || fail "$stderr"
	# with names the nameless object is skipped
	run --separate-stderr hodge-get -d "$T/f" -i "$T/s" betti S3
	assert_success
	run ls "$T/f"
	assert_output "S3.mtx
betti.mtx"
	# the other forms skip it too
	hodge-get -i "$T/s" S3 | cmp - <(hodge-get -i "$S" S3)
	# a name that is no file name
	sed '2s/name=betti/name=a\/b/' "$T/s" > "$T/t"
	fails_cleanly 1 hodge-get -d "$T/g" -i "$T/t"
	[[ "$stderr" == *":1: object name 'a/b' cannot be a file name"* ]] ||
		fail "$stderr"
}

# ---- scipy ------------------------------------------------------------

@test "hodge-get + scipy: objects taken out read with mmread, bit-exact" {
	set --
	for n in S1 vertices D1 betti; do
		hodge-get -i "$S" "$n" > "$T/$n.mtx"
		set -- "$@" "$S" "$n" "$T/$n.mtx"
	done
	# a symmetric matrix with off-diagonal entries
	f=$BATS_FILE_TMPDIR/ball.hodge
	hodge-get -i "$f" L1t > "$T/L1t.mtx"
	# and a file of -d
	hodge-get -d "$T/d" -i "$S" S2
	run check same-as-stream "$@" "$f" L1t "$T/L1t.mtx" "$S" S2 "$T/d/S2.mtx"
	assert_success
}

@test "hodge-get + scipy: matrices written by scipy.io.mmwrite are listed" {
	for c in "coo:coordinate	real	general	4x3	8" \
	    "arr:array	real	general	4x2	8" \
	    "int:array	integer	general	3x2	6" \
	    "icoo:coordinate	integer	general	3x2	3" \
	    "sym:coordinate	real	symmetric	3x3	5"; do
		f=${c%%:*}
		run --separate-stderr hodge-get -l -i "$SW/$f.mtx"
		assert_success
		# no %hodge line: an empty name and empty fields
		assert_output "	${c#*:}	rows=	cols=	kind="
	done
	run --separate-stderr hodge-get -l -i "$SW/symarr.mtx"
	assert_success
	assert_output --regexp '^	array	real	symmetric	3x3	[0-9]+	rows=	cols=	kind=$'
	# an object without a name cannot be asked for: '' is a usage error
	fails_cleanly 2 hodge-get -i "$SW/coo.mtx" ''
	[[ "$stderr" == *"empty object name"* ]] || fail "$stderr"
	fails_cleanly 1 hodge-get -i "$SW/coo.mtx" coo
	[[ "$stderr" == *"no object named 'coo' (objects: none with a name)"* ]] ||
		fail "$stderr"
}

@test "hodge-get + scipy: a scipy matrix given a name comes back as scipy wrote it" {
	set --
	for f in coo arr int icoo sym symarr; do
		# hodge.5: give it a name with a %hodge line
		sed '1a\
%hodge name=m' "$SW/$f.mtx" > "$T/$f.hodge"
		hodge-get -i "$T/$f.hodge" m > "$T/$f.out" || fail "$f: hodge-get failed"
		head -n 1 "$T/$f.out" | cmp - <(head -n 1 "$SW/$f.mtx") ||
			fail "$f: banner changed"
		# and hodge-get reads its own output to the same bytes
		hodge-get -i "$T/$f.out" m | cmp - "$T/$f.out" || fail "$f: not stable"
		set -- "$@" "$SW/$f.mtx" "$T/$f.out"
	done
	run check same "$@"
	assert_success
}

@test "hodge-get: banner words in any case, %hodge lines merged" {
	cat > "$T/s" <<'EOF'
%%matrixmarket MATRIX Coordinate REAL Symmetric
% a comment
%hodge name=A
%hodge mesh=0123456789abcdef kind=k
%hodge name=A
2 2 2
1 1 0.5
2 1 -3
EOF
	run hodge-get -i "$T/s" A
	assert_success
	assert_output "%%MatrixMarket matrix coordinate real symmetric
%hodge name=A mesh=0123456789abcdef kind=k
2 2 2
1 1 0.5
2 1 -3"
}

# ---- shortest printing ---------------------------------------------------

@test "hodge-get: real values in shortest round-trip form (S0..S3, vertices)" {
	set --
	for f in torus tet; do
		s=$BATS_FILE_TMPDIR/$f.hodge
		# hodge-get's output is hodge-ops' text, so the same holds for it
		hodge-get -i "$s" S0 S1 S2 S3 vertices > "$T/$f.o"
		set -- "$@" "$s" S0 S1 S2 S3 vertices -- "$T/$f.o" --
	done
	# the signed circumcentric and the barycentric stars, a Laplacian
	hodge-ops -q -I -s circumcentric "$MESHES/torus_tet.node" > "$T/c"
	hodge-ops -q -s barycentric "$MESHES/two-tets.node" > "$T/b"
	run check shortest "$@" "$T/c" S1 S2 -- "$T/b" S0 S1 S2 S3 vertices -- \
	    "$BATS_FILE_TMPDIR/ball.hodge" L1t
	assert_success
	# values checked per stream: V + E + F + T + 3 V
	[ "${#lines[@]}" -eq 7 ] || fail "$output"
	[ "${lines[0]}" -eq $((640 + 3327 + 4880 + 2193 + 3 * 640)) ] &&
	    [ "${lines[2]}" -eq $((204 + 986 + 1374 + 592 + 3 * 204)) ] ||
		fail "$output"
}

@test "hodge-get: doubles hard to print come back in shortest form" {
	# every power of two and its neighbours, subnormals, random bits,
	# written with 17 digits: hodge-get rewrites them shortest (hodge.5)
	hodge-get -i "$SW/doubles.mtx" x > "$T/y.mtx"
	run check same "$SW/doubles.mtx" "$T/y.mtx"
	assert_success
	run check shortest "$T/y.mtx" x
	assert_success
}

@test "hodge-get: decimals of 16 to 40 digits, ties and near ties are read to the nearest double" {
	# read by the 128-bit path (lib/stream/decimal.c) or strtod; the
	# shortest form written back names the double that was read
	hodge-get -i "$SW/decimals.mtx" x > "$T/y.mtx"
	run check nearest "$SW/decimals.mtx" "$T/y.mtx"
	assert_success
	[ "$output" -gt 6000 ] || fail "only $output values checked"
}

# ---- malformed streams -----------------------------------------------------

# malformed LINE OBJECT WHY: hodge-get -i $T/bad.mtx A fails with status
# 1, empty stdout and one message "hodge-get: FILE:LINE: ..." that names
# OBJECT (unless empty) and says WHY.
malformed() {
	fails_quick 1 hodge-get -i "$T/bad.mtx" A
	[[ "$stderr" == "hodge-get: $T/bad.mtx:$1: "* ]] ||
		fail "expected file:line $1: $stderr"
	[ -z "$2" ] || [[ "$stderr" == *"object '$2'"* ]] ||
		fail "object '$2' not named: $stderr"
	[[ "$stderr" == *"$3"* ]] || fail "expected '$3': $stderr"
	[ "$(printf '%s\n' "$stderr" | wc -l)" -eq 1 ] || fail "not one line: $stderr"
	# -l reads as strictly (and -d: see the truncated torus stream)
	fails_quick 1 hodge-get -l -i "$T/bad.mtx"
}

# The objects of bad.mtx follow a good object of 5 lines, so that the
# line numbers count across objects.
good() {
	cat <<'EOF'
%%MatrixMarket matrix array integer general
%hodge name=G
2 1
1
2
EOF
}

@test "hodge-get: malformed entries fail cleanly with file:line and object" {
	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate real general
%hodge name=A
2 2 3
1 1 1.5
2 2 3
EOF
	malformed 11 A "expected 3 entries, got 2"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate real general
%hodge name=A
2 2 1
1 1 1.5
2 2 3
EOF
	malformed 10 A "expected a banner or the end of input"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate real general
%hodge name=A
2 3 2
1 1 1.5
3 1 2
EOF
	malformed 10 A "row index 3 out of range 1..2"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate real general
%hodge name=A
2 3 2
1 4 1.5
2 1 2
EOF
	malformed 9 A "column index 4 out of range 1..3"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate real general
%hodge name=A
2 3 1
0 1 1.5
EOF
	malformed 9 A "row index 0 out of range"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate real general
%hodge name=A
2 3 3
1 1 1.5
2 3 2
1 1 2
EOF
	malformed 11 A "duplicate entry (1,1), first at line 9"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate real symmetric
%hodge name=A
3 3 2
2 1 1.5
2 3 2
EOF
	malformed 10 A "entry (2,3) above the diagonal"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix array integer general
%hodge name=A
2 1
1
1.5
EOF
	malformed 10 A "value '1.5' is not an integer"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate integer general
%hodge name=A
2 2 1
1 1 1.0
EOF
	malformed 9 A "value '1.0' is not an integer"

	for v in nan NaN -nan inf -Infinity 1e400; do
		{ good; cat <<EOF; } > "$T/bad.mtx"
%%MatrixMarket matrix array real general
%hodge name=A
2 1
1
$v
EOF
		malformed 10 A "value '$v' is not finite"
	done

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix array real general
%hodge name=A
3 1
1

2
EOF
	malformed 10 A "blank line where entry 2 of 3 was expected"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix array real general
%hodge name=A

3 1
1
EOF
	malformed 8 A "blank line in the header"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate real general
%hodge name=A
2 2 1
1 1 1.5 7
EOF
	malformed 9 A "expected 3 fields (row column value), got 4"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix array real general
%hodge name=A
2 1
1
0x1p3
EOF
	malformed 10 A "bad value '0x1p3'"
}

@test "hodge-get: a truncated object at the end of a real stream" {
	# the last line is the end marker, the one before it S3's last entry
	n=$(grep -c '' "$S")
	head -n $((n - 2)) "$S" > "$T/bad.mtx"
	l=$(grep -n '^%%MatrixMarket' "$S" | tail -n 1 | cut -d: -f1)
	for args in S1 -l "-d $T/d"; do
		fails_quick 1 hodge-get -i "$T/bad.mtx" $args
		assert_equal "$stderr" "hodge-get: $T/bad.mtx:$((n - 1)): object 'S3' (line $l): expected 2193 entries, got 2192"
	done
	# without its end marker the stream is a prefix: refused too
	head -n $((n - 1)) "$S" > "$T/cut.mtx"
	for args in S1 -l "-d $T/d"; do
		fails_quick 1 hodge-get -i "$T/cut.mtx" $args
		assert_equal "$stderr" "hodge-get: $T/cut.mtx:$((n - 1)): the stream ends before its end marker ('%hodge end N' after object 'S3' (line $l)): the stage that wrote it failed, or the stream was cut"
	done
}

@test "hodge-get: an object cut short before the next banner is reported as missing entries" {
	# torus.hodge with the last entry line of D1 deleted.  hodge.5
	# (Strictness) documents the message "object 'D1' (line N): expected
	# 14640 entries, got ..."; the first build tested parsed the next banner
	# as an entry of D1 and said "expected 3 fields (row column value),
	# got 5".
	d2=$(grep -n '^%hodge name=D2 ' "$S" | cut -d: -f1)
	d1=$(grep -n '^%hodge name=D1 ' "$S" | cut -d: -f1)
	sed "$((d2 - 2))d" "$S" > "$T/bad.mtx"
	fails_cleanly 1 hodge-get -i "$T/bad.mtx" D1
	[[ "$stderr" == "hodge-get: $T/bad.mtx:$((d2 - 2)): object 'D1'"* ]] ||
		fail "file:line or object: $stderr"
	[[ "$stderr" == *"object 'D1' (line $((d1 - 1))): expected 14640 entries, got 14639"* ]] ||
		fail "does not say entries are missing: $stderr"
	# the next banner in other letter case (hodge.5: "The words are read
	# without regard to case"; %%MatrixMarket too, as is_banner reads it)
	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix array real general
%hodge name=A
3 1
1
2
%%matrixmarket matrix array real general
%hodge name=B
1 1
1
EOF
	fails_quick 1 hodge-get -i "$T/bad.mtx" A
	[[ "$stderr" == "hodge-get: $T/bad.mtx:11: object 'A' (line 6): expected 3 entries, got 2"* ]] ||
		fail "lower-case banner: $stderr"
}

@test "hodge-get: malformed headers and stream structure fail cleanly" {
	# the banner comes before the name: the line says which object
	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix coordinate pattern general
%hodge name=A
2 2 1
1 1
EOF
	malformed 6 "" "unsupported field 'pattern'"

	for w in "matrix array complex general:field 'complex'" \
	    "matrix array real skew-symmetric:symmetry 'skew-symmetric'" \
	    "matrix array real hermitian:symmetry 'hermitian'" \
	    "matrix tensor real general:format 'tensor'" \
	    "vector array real general:object 'vector'" \
	    "matrix array real:incomplete banner" \
	    "matrix array real general extra:extra word 'extra'"; do
		{ good; printf '%%%%MatrixMarket %s\n%%hodge name=A\n1 1\n1\n' \
		    "${w%%:*}"; } > "$T/bad.mtx"
		malformed 6 "" "${w#*:}"
	done

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix array real general
%hodge name=A rows=edges colour=red
1 1
1
EOF
	malformed 7 A "unknown %hodge key 'colour'"

	{ good; cat <<'EOF'; } > "$T/bad.mtx"
%%MatrixMarket matrix array real general
%hodge name=A mesh=XYZ
1 1
1
EOF
	malformed 7 A "bad mesh id 'XYZ'"

	# junk where a banner must be: first line, and after an object (whose
	# name and size line the message gives)
	{ echo 'this is not a banner'; good; } > "$T/bad.mtx"
	malformed 1 "" "expected a Matrix Market banner"
	{ good; echo 'junk'; } > "$T/bad.mtx"
	malformed 6 G "expected a banner or the end of input after object 'G' (line 1)"
	{ good; echo; } > "$T/bad.mtx"
	malformed 6 G "blank line after object 'G' (line 1)"
	{ good; echo '%hodge name=A'; } > "$T/bad.mtx"
	malformed 6 G "expected a banner"

	# a header that ends with the input
	{ good; printf '%%%%MatrixMarket matrix array real general\n%%hodge name=A\n'; } > "$T/bad.mtx"
	malformed 8 A "unexpected end of input before the size line"
	{ good; printf '%%%%MatrixMarket matrix array real general\n%%hodge name=A\n2 x\n'; } > "$T/bad.mtx"
	malformed 8 A "bad size line '2 x'"
}

@test "hodge-get: objects of two meshes in one stream" {
	{ cat "$S"; hodge-get -i "$BATS_FILE_TMPDIR/one.hodge" S1; } > "$T/ab"
	ida=$(grep -o -m 1 'mesh=[0-9a-f]*' "$S" | cut -d= -f2)
	idb=$(grep -o -m 1 'mesh=[0-9a-f]*' "$BATS_FILE_TMPDIR/one.hodge" | cut -d= -f2)
	line=$(($(grep -c '' "$S") + 1))
	for args in "betti" "-l" "-d $T/d"; do
		fails_quick 1 hodge-get -i "$T/ab" $args
		assert_equal "$stderr" "hodge-get: $T/ab:$line: object 'S1' belongs to mesh $idb, but the stream so far is mesh $ida"
	done
	# objects without a mesh go with any mesh
	cat "$SW/arr.mtx" "$S" "$SW/sym.mtx" > "$T/ok"
	hodge-get -i "$T/ok" S1 | cmp - <(hodge-get -i "$S" S1)
}

@test "hodge-get: an empty stream, a missing name" {
	: > "$T/empty"
	for args in "S1" "-l" "-d $T/d"; do
		fails_quick 1 hodge-get -i "$T/empty" $args
		assert_equal "$stderr" "hodge-get: $T/empty: empty stream"
	done
	run --separate-stderr hodge-get S1 < /dev/null
	assert_equal "$status" 1
	assert_equal "$stderr" "hodge-get: <stdin>: empty stream"
	# a missing name: nothing written, the message lists the objects
	fails_cleanly 1 hodge-get -i "$S" S1 nosuch S2
	assert_equal "$stderr" "hodge-get: $S: no object named 'nosuch' (objects: $(names_of "$S" | paste -s -d ',' | sed 's/,/, /g'))"
	# a bad stream after the objects asked for: nothing written either
	{ hodge-get -i "$S" S1; echo junk; } > "$T/late"
	fails_cleanly 1 hodge-get -i "$T/late" S1
}

@test "hodge-get: usage errors exit 2 with empty stdout; -h prints usage" {
	fails_cleanly 2 hodge-get -x
	[[ "$stderr" == "hodge-get: unknown option -x"* ]] || fail "$stderr"
	fails_cleanly 2 hodge-get -l -i "$S" S1
	[[ "$stderr" == *"-l takes no names"* ]] || fail "$stderr"
	fails_cleanly 2 hodge-get -i "$S"
	[[ "$stderr" == *"no object names given"* ]] || fail "$stderr"
	fails_cleanly 2 hodge-get < "$S"
	fails_cleanly 2 hodge-get -l -d "$T/d" -i "$S"
	fails_cleanly 2 hodge-get -i
	fails_cleanly 2 hodge-get -d
	fails_cleanly 2 hodge-get -i "$S" S1 ''
	# usage errors are found before the input is read
	fails_cleanly 2 hodge-get -x -i "$T/nonexistent"
	run --separate-stderr hodge-get -h
	assert_success
	assert_equal "$stderr" ""
	[[ "$output" == "usage: hodge-get "* ]] || fail "$output"
}

@test "hodge-get: a missing input exits 4; a write error exits 4" {
	fails_cleanly 4 hodge-get -i "$T/nonexistent" S1
	[[ "$stderr" == "hodge-get: $T/nonexistent: No such file or directory" ]] ||
		fail "$stderr"
	fails_cleanly 4 hodge-get -l -i "$T/nonexistent"
	[ -w /dev/full ] || fail "no writable /dev/full to test write errors"
	for args in "S1" "betti" "-l" "$(names_of "$S" | tr '\n' ' ')"; do
		run bash -c "hodge-get -i '$S' $args > /dev/full"
		assert_equal "$status" 4
		assert_output "hodge-get: write error: No space left on device"
	done
	# -d: a file that cannot be written (a 64 kB file size limit; EFBIG,
	# not SIGXFSZ), a directory that cannot be made
	mkdir "$T/d"
	echo old > "$T/d/D1.mtx"
	fails_cleanly 4 bash -c "trap '' XFSZ; ulimit -f 64; hodge-get -d '$T/d' -i '$S'"
	[[ "$stderr" =~ ^"hodge-get: "(.*)"$T/d/"[A-Za-z0-9_]+".mtx: write error".*": File too large"$ ]] ||
		fail "$stderr"
	# the files are written whole or not at all: the old D1 is left
	# as it was, and no temporary file
	assert_equal "$(cat "$T/d/D1.mtx")" old
	run bash -c "ls '$T/d' | grep -c tmp"
	assert_output 0
	# a symbolic link is replaced by the file, not written through
	ln -s /dev/full "$T/d/S1.mtx"
	hodge-get -d "$T/d" -i "$S" S1
	[ -f "$T/d/S1.mtx" ] && [ ! -L "$T/d/S1.mtx" ]
	fails_cleanly 4 hodge-get -d /dev/full/d -i "$S"
	[[ "$stderr" == "hodge-get: /dev/full/d: "* ]] || fail "$stderr"
}

# ---- line ends ------------------------------------------------------------

@test "hodge-get: CRLF line ends and trailing blanks are accepted" {
	names=$(names_of "$S")
	sed 's/$/\r/' "$S" > "$T/crlf"
	hodge-get -i "$T/crlf" $names | cmp - "$S"
	hodge-get -l -i "$T/crlf" | cmp - <(hodge-get -l -i "$S")
	# the smaller stream for the other forms
	f=$BATS_FILE_TMPDIR/tet.hodge
	names=$(names_of "$f")
	sed 's/$/ \t  /' "$f" > "$T/blanks"
	hodge-get -i "$T/blanks" $names | cmp - "$f"
	sed 's/$/\t \r/' "$f" > "$T/both"
	hodge-get -i "$T/both" $names | cmp - "$f"
	hodge-get -d "$T/d" -i "$T/both"
	hodge-get -i "$f" D2 | cmp - "$T/d/D2.mtx"
	# but a last line without its newline is an input cut short (a
	# 0.10352382881045141 cut to 0.1035238288 would read as a number)
	printf '%%%%MatrixMarket matrix array real general\r\n%%hodge name=x  \r\n1 1\r\n0.25' > "$T/nonl"
	fails_cleanly 1 hodge-get -i "$T/nonl" x
	assert_equal "$stderr" "hodge-get: $T/nonl:4: object 'x': the input is cut short: its last line '0.25' (entry 1 of 1) has no newline"
}
