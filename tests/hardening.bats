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
	hodge-ops -q "$MESHES/torus.msh" > "$T/s"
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
	hodge-ops -q "$MESHES/torus.msh" > "$T/s"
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
