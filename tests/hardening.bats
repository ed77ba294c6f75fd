#!/usr/bin/env bats
# Inputs that used to crash a stage or corrupt its output: each must now
# fail cleanly (documented status, empty stdout, one line on stderr).

load common

# fails_one_line STATUS PATTERN CMD...: fails_cleanly, and stderr is one
# line matching PATTERN (an extended regular expression)
fails_one_line() {
	local want=$1 pat=$2
	shift 2
	fails_cleanly "$want" "$@"
	[ "$(printf '%s\n' "$stderr" | wc -l)" -eq 1 ] ||
		fail "more than one line on stderr: $stderr"
	[[ "$stderr" =~ $pat ]] || fail "stderr '$stderr' does not match '$pat'"
}

# set_star STREAM Sd VALUE: the stream with the first entry of Sd set to VALUE
set_star() {
	awk -v obj="$2" -v val="$3" '
		/^%%MatrixMarket/ { inobj = 0; size = 0 }
		/^%hodge / { inobj = ($0 ~ ("name=" obj "( |$)")) }
		inobj && !/^%/ { if (!size) size = 1; else if (!done) { $3 = val; done = 1 } }
		{ print }' "$1"
}

@test "hardening: an exact-zero star entry inverted by hodge-lap (unjittered Kuhn mesh)" {
	"$TOP/scripts/genmesh" -j 0 -n 48 -o "$T/kuhn" 2>/dev/null
	hodge-ops -q -I -s circumcentric "$T/kuhn.node" > "$T/s"
	fails_one_line 3 '^hodge-lap: S1 entry [0-9]+ is 0: its inverse' \
		hodge-lap -i "$T/s" 2t
}

@test "hardening: star entries of 0 and 1e308 into hodge-lap" {
	# set_star edits a diagonal star's entries
	hodge-ops -q -s diagonal "$MESHES/torus.msh" > "$T/s"
	set_star "$T/s" S0 0 > "$T/zero"
	fails_one_line 3 '^hodge-lap: S0 entry 1 is 0' hodge-lap -i "$T/zero" 1t
	# the same stream is refused by the stages that need positive stars
	hodge-field -i "$T/zero" 1 0 0 > "$T/zf"
	fails_one_line 3 '^hodge-split: S0 has non-positive' hodge-split -q -i "$T/zf"
	# 1e308 is finite, but S1 squared in L1t overflows: refused, naming the object
	set_star "$T/s" S1 1e308 > "$T/big"
	fails_one_line 3 "^hodge-lap: object 'L1t': entry \([0-9]+,[0-9]+\) is infinite" \
		hodge-lap -i "$T/big" 1t
	# the other Laplacians of that stream are fine and read back
	hodge-lap -N -i "$T/big" 0t 3t | hodge-get -l > "$T/list"
	grep -q '^L0t' "$T/list"
}

@test "hardening: a mesh scaled by 1e-75 overflows L3t, which is refused" {
	awk 'NR == 1 || /^#/ { print; next }
		{ printf "%s %.17g %.17g %.17g\n", $1, $2 * 1e-75, $3 * 1e-75, $4 * 1e-75 }' \
		"$MESHES/two-tets.node" > "$T/tiny.node"
	cp "$MESHES/two-tets.ele" "$T/tiny.ele"
	hodge-ops -q "$T/tiny.node" > "$T/s"
	fails_one_line 3 "^hodge-lap: object 'L3t': entry \(1,1\) is infinite" \
		hodge-lap -i "$T/s" all
}

@test "hardening: a field of 1.7e308 into hodge-split and hodge-solve" {
	# a diagonal S1: S1 V overflows (the Galerkin S1's rows sum the
	# alternating signs, and its potentials are finite and right)
	hodge-ops -q -s diagonal "$MESHES/torus.msh" > "$T/s"
	n=$(hodge-get -i "$T/s" D0 | grep -v '^%' | head -n 1 | cut -d' ' -f1)
	awk -v n="$n" 'BEGIN { print "%%MatrixMarket matrix array real general"
		print n, 1; for (i = 0; i < n; i++) print (i % 2 ? "1.7e308" : "-1.7e308") }' \
		> "$T/V.mtx"
	# S1 V overflows: refused (it once gave all-zero potentials, exit 0)
	fails_one_line 3 "^hodge-split: the (right-hand side|solution|parts) \(column 1, row [0-9]+\) (is|are) not finite" \
		hodge-split -q -N -F "$T/V.mtx" -i "$T/s"
	fails_one_line 3 "^hodge-solve: the (right-hand side|solution) \(column 1, row [0-9]+\) is not finite" \
		hodge-solve -q -N -F "$T/V.mtx" -i "$T/s"
}

@test "hardening: a field times 2^996 splits into the parts times 2^996, bit for bit" {
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$T/s"
	hodge-field -N -i "$T/s" 'z*y' 'x*z' 'sin(2*x)' > "$T/v1"
	awk '/^%/ { print; next } !size { print; size = 1; next }
		{ printf "%.17g\n", $1 * 2^996 }' "$T/v1" > "$T/v2"
	hodge-split -N -F "$T/v1" -i "$T/s" > "$T/p1" 2> "$T/r1"
	hodge-split -N -F "$T/v2" -i "$T/s" > "$T/p2" 2> "$T/r2"
	# every value of every part, scaled back exactly
	paste <(grep -v '^%' "$T/p1") <(grep -v '^%' "$T/p2") |
		awk 'NF == 2 && $1 * 2^996 != $2 { bad++ } END { exit bad > 0 }'
	# and the report (energies, inner products) is the same, not nan
	cmp <(sed 's/v[12]//' "$T/r1") <(sed 's/v[12]//' "$T/r2")
	! grep -q nan "$T/r2"
}

# ---- issue 10: damaged data must not pass with exit 0 ------------------

@test "hardening: a stream cut inside its last value line" {
	hodge-ops -q "$MESHES/torus.msh" > "$T/s"
	hodge-field -N -i "$T/s" 'y' 0 0 > "$T/v"
	# 0.10352382881045141 read as 0.1035238288: no newline at the end
	printf '%%%%MatrixMarket matrix array real general\n%%hodge name=V\n2 1\n0.5\n0.1035238288' > "$T/cut"
	fails_one_line 1 "^hodge-get: $T/cut:5: object 'V': the input is cut short: its last line '0.1035238288' \(entry 2 of 2\) has no newline$" \
		hodge-get -i "$T/cut" V
	# a stage stream cut anywhere inside a line
	head -c 100000 "$T/s" > "$T/cut2"
	fails_one_line 1 'cut short|expected [0-9]+ entries' hodge-lap -i "$T/cut2" 1t
	# and a field file cut inside its last line
	head -c -2 "$T/v" | sed '$d' > "$T/vcut"
	head -c -3 "$T/vcut" > "$T/vcut2"
	fails_one_line 1 'cut short' hodge-split -q -N -F "$T/vcut2" -i "$T/s"
}

@test "hardening: a stage stream cut at an object boundary (no end marker)" {
	hodge-ops -q "$MESHES/torus.msh" > "$T/s"
	# what hodge-ops leaves when it dies after the objects up to faces
	l=$(grep -n '^%%MatrixMarket' "$T/s" | sed -n 6p | cut -d: -f1)
	head -n $((l - 1)) "$T/s" > "$T/prefix"
	fails_one_line 1 "^hodge-lap: $T/prefix:$((l - 1)): the stream ends before its end marker \('%hodge end N' after object 'faces' \(line [0-9]+\)\): the stage that wrote it failed, or the stream was cut$" \
		hodge-lap -i "$T/prefix" 1t
	fails_one_line 1 'the stream ends before its end marker' hodge-get -i "$T/prefix" edges
	fails_one_line 1 'the stream ends before its end marker' hodge-field -i "$T/prefix" 1 0 0
	# every stage ends its stream with the marker
	[ "$(tail -n 1 "$T/s")" = "%hodge end 21" ]
	hodge-lap -N -i "$T/s" 1t | tail -n 1 | grep -qx '%hodge end 1'
	# a marker that counts more objects than there are
	{ sed '$d' "$T/s"; echo '%hodge end 22'; } > "$T/more"
	fails_one_line 1 'the end marker counts 22 objects, but 21 precede it' \
		hodge-lap -i "$T/more" 1t
	# streams concatenate: each run's marker closes its own objects
	hodge-lap -N -i "$T/s" 1t > "$T/l"
	cat "$T/s" "$T/l" | hodge-get -l | grep -q '^L1t'
}

@test "hardening: -F with more after its one object" {
	hodge-ops -q "$MESHES/torus.msh" > "$T/s"
	hodge-field -N -i "$T/s" 'y' 0 0 > "$T/v"
	{ cat "$T/v"; echo garbage; } > "$T/vg"
	fails_one_line 1 "^hodge-split: $T/vg:[0-9]+: expected a banner or the end of input after the end marker of line [0-9]+, got 'garbage'$" \
		hodge-split -q -N -F "$T/vg" -i "$T/s"
	{ sed '$d' "$T/v"; echo garbage; } > "$T/vg2"
	fails_one_line 1 "got 'garbage'" hodge-solve -q -N -F "$T/vg2" -i "$T/s"
	cat "$T/v" "$T/v" > "$T/vv"
	fails_one_line 1 "a second object after the field: a field file holds one object$" \
		hodge-split -q -N -F "$T/vv" -i "$T/s"
	# a plain scipy file (no marker, no metadata) is still a field file
	"$PYTHON" -c "
import numpy, scipy.io, sys
n = int(sys.argv[1])
scipy.io.mmwrite(sys.argv[2], numpy.ones((n, 1)))" \
		"$(grep -A1 'name=D0' "$T/s" | tail -n 1 | cut -d' ' -f1)" "$T/plain.mtx"
	hodge-split -q -N -F "$T/plain.mtx" -i "$T/s" > /dev/null
}

@test "hardening: an incidence matrix D_k with a bad row" {
	hodge-ops -q "$MESHES/torus.msh" > "$T/s"
	# D0 row 1 as +1 +1: an edge that enters both its vertices
	set_star "$T/s" D0 1 > "$T/d0"
	fails_one_line 1 "^hodge-lap: <stdin>: object 'D0' \(line [0-9]+\): row 1 is not -1 and \+1" \
		bash -c "hodge-lap 1t < '$T/d0'"
	set_star "$T/s" D1 2 > "$T/d1"
	fails_one_line 1 "object 'D1' \(line [0-9]+\): row 1 has the value 2, an incidence matrix only \+1 and -1" \
		hodge-lap -i "$T/d1" 1t
	# D2 with a row of 3 entries: the first entry moved to another row
	awk '/name=D2/ { d = 1 } d && /^[0-9]+ [0-9]+ -?1$/ && !done { if (n++) { $1 = 2; done = 1 } }
		{ print }' "$T/s" > "$T/d2"
	fails_one_line 1 "object 'D2' \(line [0-9]+\): row 1 has 3 entries, an incidence matrix D2 has 4 in every row" \
		hodge-lap -i "$T/d2" 1t
}

@test "hardening: a vertices object of the wrong shape is named, not used" {
	hodge-ops -q "$MESHES/torus.msh" | hodge-field -q 1 0 0 > "$T/s"
	# the same 3 nv numbers as one column of 3 nv rows
	awk '/name=vertices/ { v = 1; print; next }
		v && !done { $0 = $1 * 3 " 1"; done = 1 } { print }' "$T/s" > "$T/x"
	hodge-split -q -N < "$T/s" > /dev/null
	fails_one_line 1 "^hodge-split: $T/x: object 'vertices' \\(line 8\\): expected an array of 640 x 3, got 1920 x 1$" \
		hodge-split -q -i "$T/x"
	fails_one_line 1 "object 'vertices' \\(line 8\\): expected an array of 640 x 3" \
		hodge-split -q -a paper -i "$T/x"
}

@test "hardening: hex floats and other non-decimal numbers in a mesh" {
	for tok in 0x1p0 0x10 1e 1.5f ".e5" "1_0"; do
		awk -v t="$tok" 'NR == 3 { $2 = t } { print }' "$MESHES/one-tet.node" > "$T/m.node"
		cp "$MESHES/one-tet.ele" "$T/m.ele"
		fails_one_line 1 "^hodge-ops: $T/m.node:3: expected an x coordinate \(a decimal number\), got '$tok'$" \
			hodge-ops "$T/m.node"
	done
	# the same in Gmsh and Medit meshes
	awk '/^\$Nodes/ { n = NR } n && NR == n + 4 { $2 = "0x1p-2" } { print }' \
		"$MESHES/torus.msh" > "$T/h.msh"
	fails_one_line 1 "got '0x1p-2'" hodge-ops "$T/h.msh"
	awk '$1 == "Vertices" { n = NR } n && NR == n + 2 { $1 = "0X1P0" } { print }' \
		"$MESHES/shell.mesh" > "$T/h.mesh"
	fails_one_line 1 "got '0X1P0'" hodge-ops "$T/h.mesh"
	# an integer field in hex
	awk 'NR == 2 { $2 = "0x2" } { print }' "$MESHES/one-tet.ele" > "$T/m.ele"
	cp "$MESHES/one-tet.node" "$T/m.node"
	fails_one_line 1 "got '0x2'" hodge-ops "$T/m.node"
}

@test "hardening: a closed pipe is a write error (exit 4, one line), not SIGPIPE" {
	hodge-ops -q "$MESHES/torus.msh" > "$T/s"
	hodge-field -i "$T/s" y 0 0 > "$T/sv"
	for c in "hodge-ops -q $MESHES/torus.msh" "hodge-get -i $T/s D1" \
	    "hodge-lap -i $T/s 1t" "hodge-field -i $T/s y 0 0" \
	    "hodge-harm -q -i $T/s 1t" "hodge-split -q -i $T/sv" \
	    "hodge-solve -q -i $T/sv" "hodge-vtk -q -i $T/sv"; do
		run bash -c "$c 2> '$T/err' | head -c 10 > /dev/null; echo \${PIPESTATUS[0]}"
		assert_output 4
		[ "$(wc -l < "$T/err")" -eq 1 ] || fail "$c: $(cat "$T/err")"
		grep -q '^hodge-[a-z]*: write error.*: Broken pipe$' "$T/err" ||
			fail "$c: $(cat "$T/err")"
	done
}

@test "hardening: hodge-split -r is written whole or not at all" {
	hodge-ops -q "$MESHES/torus.msh" > "$T/s"
	hodge-field -i "$T/s" y 0 0 z 0 0 x 0 0 > "$T/sv"
	mkdir "$T/d"
	echo old > "$T/d/rep"
	# a failing run (no such field) leaves the old report, no temporary
	fails_one_line 1 "no object named 'W'" hodge-split -q -f W -r "$T/d/rep" -i "$T/sv"
	# a stdout that takes nothing: the old report stays
	run --separate-stderr bash -c "hodge-split -q -N -r '$T/d/rep' -i '$T/sv' > /dev/full"
	assert_equal "$status" 4
	# the report's own write error (a 1 kB file size limit) is found
	# before the stream goes out: stdout empty
	fails_one_line 4 "^hodge-split: write error on $T/d/rep: File too large$" \
		bash -c "trap '' XFSZ; ulimit -f 1; hodge-split -q -N -r '$T/d/rep' -i '$T/sv'"
	assert_equal "$(cat "$T/d/rep")" old
	run ls "$T/d"
	assert_output rep
	# a report that cannot be created stops the run before any work
	fails_one_line 4 "^hodge-split: cannot create $T/nodir/rep.tmp.[A-Za-z0-9]+: No such file or directory$" \
		hodge-split -q -N -r "$T/nodir/rep" -i "$T/sv"
	# and a good run replaces it
	hodge-split -q -N -r "$T/d/rep" -i "$T/sv" > /dev/null
	grep -q '^field V: 1-form' "$T/d/rep"
	run ls "$T/d"
	assert_output rep
}

@test "hardening: messages keep their end; mesh tokens are escaped; a BOM is accepted" {
	hodge-ops -q "$MESHES/one-tet.node" > "$T/s"
	# a 3001-character expression: the reason and the column survive
	e=$(awk 'BEGIN { for (i = 0; i < 1500; i++) printf "x+"; printf ")" }')
	fails_one_line 2 "column 3001: expected an expression$" hodge-field -i "$T/s" "$e" 0 0
	# a control byte and a BOM in the middle of a token: shown as \xHH
	printf '4\001\357\273\277 3 0 0\n' > "$T/e.node"
	cp "$MESHES/one-tet.ele" "$T/e.ele"
	fails_one_line 1 "got '4\\\\x01\\\\xef\\\\xbb\\\\xbf'$" hodge-ops "$T/e.node"
	# a UTF-8 BOM at the start of a mesh (as Gmsh reads it) and a stream
	printf '\357\273\277' | cat - "$MESHES/torus.msh" > "$T/bom.msh"
	hodge-ops -q "$T/bom.msh" | cmp - <(hodge-ops -q "$MESHES/torus.msh")
	printf '\357\273\277' | cat - "$MESHES/one-tet.node" > "$T/bom.node"
	cp "$MESHES/one-tet.ele" "$T/bom.ele"
	hodge-ops -q "$T/bom.node" > /dev/null
	printf '\357\273\277' | cat - "$T/s" > "$T/bom.s"
	hodge-get -i "$T/bom.s" betti | cmp - <(hodge-get -i "$T/s" betti)
}

@test "hardening: hodge-ops of /dev/zero or binary data stops at once" {
	fails_one_line 1 "^hodge-ops: /dev/zero: a NUL byte at offset 0: this is not a text mesh$" \
		timeout 20 hodge-ops -M gmsh /dev/zero
	fails_one_line 1 "^hodge-get: <stdin>:1: NUL byte in the line$" \
		bash -c "head -c 1000 /dev/zero | hodge-get -l"
}

@test "hardening: hodge-harm -a eigen on the one- and two-tet meshes (empty bases)" {
	for m in one-tet two-tets; do
		hodge-ops -q "$MESHES/$m.node" > "$T/s"
		hodge-harm -q -N -a eigen -i "$T/s" 1t 1n 2t 2n > "$T/h"
		hodge-harm -q -N -a free -i "$T/s" 1t 1n 2t 2n > "$T/f"
		cmp <(hodge-get -l -i "$T/h" | cut -f 1,5) <(hodge-get -l -i "$T/f" | cut -f 1,5)
	done
}

@test "hardening: hodge-harm -S beyond the order or 1000 is refused at once" {
	hodge-ops -q "$MESHES/cube-pi-1.msh" > "$T/s"
	fails_one_line 1 "^hodge-harm: -S 9000: L1t has order 2493: at most 1000 eigenpairs$" \
		timeout 20 hodge-harm -S 9000 -i "$T/s" 1t
	hodge-ops -q "$MESHES/one-tet.node" > "$T/one"
	fails_one_line 1 "^hodge-harm: -S 7: L1t has order 6: at most 6 eigenpairs$" \
		hodge-harm -S 7 -i "$T/one" 1t
	hodge-harm -q -N -S 6 -i "$T/one" 1t | hodge-get -l | grep -q '^spec1t_values'
}

@test "hardening: under ulimit -v a stage fails with exit 5 and one line, not a spin in OpenBLAS" {
	# ASan reserves terabytes of address space: no ulimit -v for it
	[ "${HODGE_SANITIZE-}" != 1 ] || skip "sanitizer build: ulimit -v is not possible"
	"$TOP/scripts/genmesh" -n 3000 -o "$T/m" 2>/dev/null
	hodge-ops -q "$T/m.node" | hodge-field 1 0 0 > "$T/f"
	# 160 MB: the commands start in about 60 MB, OpenBLAS's 128 MiB
	# buffer does not fit after them; one thread each, else threaded
	# OpenBLAS takes a buffer per thread as it loads.  Before the fix
	# each of these spun in blas_memory_alloc until the timeout.
	for s in hodge-split hodge-solve hodge-harm; do
		fails_one_line 5 "^$s: out of memory: " timeout 20 bash -c \
			"ulimit -v 160000; OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 exec $s -N -q -i '$T/f'"
	done
	# the data-size limit spun the same way
	fails_one_line 5 "^hodge-split: out of memory: .*ulimit -d" timeout 20 bash -c \
		"ulimit -d 100000; OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 exec hodge-split -N -q -i '$T/f'"
	# through a pipe as in a pipeline: the limited stage's failure is the pipe's
	fails_one_line 5 "^hodge-split: out of memory: " timeout 20 bash -c \
		"set -o pipefail; hodge-ops -q '$T/m.node' | hodge-field 1 0 0 |
		(ulimit -v 160000; OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 exec hodge-split -N)"
}
