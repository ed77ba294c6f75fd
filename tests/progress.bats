#!/usr/bin/env bats
# Progress on standard error: a status line drawn over itself while a
# long step runs, only when stderr is a terminal and not -q (hodge.7).
# util-linux script(1) gives the commands a terminal (a pty); its
# typescript is what the terminal got.

load common

setup_file() {
	local d=$BATS_FILE_TMPDIR
	command -v script > /dev/null ||
		skip "script (util-linux) is not installed: no pty to test with"
	hodge-ops -q "$MESHES/torus-cavity.msh" > "$d/ops"
	hodge-field -i "$d/ops" 'z*y' 'x*z' 'sin(2*x)' > "$d/f"
}

# on_tty CMD: run the shell command CMD on a pty (stdout redirected
# inside CMD), what the terminal got in $T/tty, CMD's status returned
on_tty() {
	script -qefc "$1" /dev/null > "$T/tty" < /dev/null
}

# The status lines of a typescript, one a line (each is drawn from a
# "\r" up to the next "\r", erased by blanks between two), and the
# rest: the typescript without them, "\r\n" made "\n", which must be the
# messages of a run without a terminal, byte for byte (a message that
# drew over a status line would be cut here).
split_tty() { # typescript lines-out rest-out
	"$PYTHON" - "$@" <<'EOF'
import re, sys
t = open(sys.argv[1], "rb").read().decode().replace("\r\n", "\n")
status = re.findall(r"\r([^\r\n]*)(?=\r)", t)
with open(sys.argv[2], "w") as f:
    f.write("".join(s.rstrip() + "\n" for s in status if s.strip()))
rest = re.sub(r"\r[^\r\n]*(?=\r)", "", t).replace("\r", "")
open(sys.argv[3], "w").write(rest)
EOF
}

@test "progress: hodge-solve on a terminal draws its read, factor, solve and write steps, then clears them" {
	F=$BATS_FILE_TMPDIR
	on_tty "hodge-solve -i '$F/f' > '$T/pot'"
	split_tty "$T/tty" "$T/lines" "$T/rest"
	run cat "$T/lines"
	assert_line --regexp '^hodge-solve: read .*/f: [0-9]+ of [0-9]+ MiB$'
	assert_line --regexp '^hodge-solve: alpha: factor: [0-9]+ unknowns, ordering$'
	assert_line --regexp '^hodge-solve: alpha_t: factor: [0-9]+ unknowns, [0-9.]+ (million|thousand) entries$'
	assert_line --regexp '^hodge-solve: alpha_t: solve: [0-9]+ unknowns, 1 column, step 1$'
	assert_line --regexp '^hodge-solve: write: object [0-9]+ of [0-9]+, [a-z_0-9]+$'
	# erased at the end: the terminal's last line is blank
	"$PYTHON" -c 'import sys; t = open(sys.argv[1], "rb").read()
last = t.replace(b"\r\n", b"\n").split(b"\n")[-1].split(b"\r")
assert len(last) > 2 and last[-1] == b"" and last[-2].strip() == b"", last[-3:]' "$T/tty"
	# the same stream and, the status lines aside, the same messages as
	# a run whose stderr is a file
	hodge-solve -i "$F/f" > "$T/pot2" 2> "$T/err"
	cmp "$T/pot" "$T/pot2"
	cmp "$T/rest" "$T/err"
	grep -q "residual alpha" "$T/err"
	! grep -q $'\r' "$T/err"
}

@test "progress: -q on a terminal draws nothing; -v lines and notes are never drawn over" {
	F=$BATS_FILE_TMPDIR
	on_tty "hodge-solve -q -i '$F/f' > '$T/pot'"
	[ ! -s "$T/tty" ] || fail "-q wrote: $(od -c "$T/tty" | head -3)"
	on_tty "hodge-solve -q -v -i '$F/f' > '$T/pot'"
	split_tty "$T/tty" "$T/lines" "$T/rest"
	[ ! -s "$T/lines" ] || fail "-q -v drew: $(cat "$T/lines")"
	grep -q '^hodge-solve: phase factor ' "$T/rest"
	# without -q: every -v line starts a line of its own
	on_tty "hodge-solve -v -i '$F/f' > '$T/pot'"
	split_tty "$T/tty" "$T/lines" "$T/rest"
	[ -s "$T/lines" ]
	hodge-solve -v -i "$F/f" 2>&1 > /dev/null |
		sed 's/ [0-9.]* s, peak [0-9]* MiB/ T/' > "$T/err"
	sed 's/ [0-9.]* s, peak [0-9]* MiB/ T/' "$T/rest" | cmp - "$T/err"
}

@test "progress: hodge-harm's eigensolves, hodge-field's fields, hodge-split's bases, all named" {
	F=$BATS_FILE_TMPDIR
	on_tty "hodge-harm -N -i '$F/ops' > '$T/h'"
	split_tty "$T/tty" "$T/lines" "$T/rest"
	run cat "$T/lines"
	assert_line --regexp '^hodge-harm: H1t: eigen: the [0-9]+ lowest of [0-9]+, [0-9]+ solves$'
	assert_line --regexp '^hodge-harm: H2n: factor: [0-9]+ unknowns, ordering$'
	on_tty "hodge-field -N -i '$F/ops' x y z 1 0 0 > '$T/v'"
	split_tty "$T/tty" "$T/lines" "$T/rest"
	run cat "$T/lines"
	assert_line --regexp '^hodge-field: sample: field 2 of 2, [0-9]+ edges$'
	on_tty "hodge-split -N -i '$F/f' > '$T/s'"
	split_tty "$T/tty" "$T/lines" "$T/rest"
	run cat "$T/lines"
	assert_line --regexp '^hodge-split: H1n: factor: [0-9]+ unknowns, ordering$'
	assert_line --regexp '^hodge-split: alpha_t: solve: '
}

@test "progress: hodge-ops' read, complex, stars and objects; hodge-vtk's arrays and write" {
	on_tty "hodge-ops '$MESHES/torus-cavity.msh' > '$T/ops'"
	split_tty "$T/tty" "$T/lines" "$T/rest"
	run cat "$T/lines"
	assert_line --regexp "^hodge-ops: read /.*"   # cut at the width
	assert_line --regexp '^hodge-ops: complex: [0-9]+ vertices, [0-9]+ tets$'
	assert_line --regexp '^hodge-ops: stars: galerkin, [0-9]+ faces, [0-9]+ edges$'
	assert_line --regexp '^hodge-ops: write: object 1, betti$'
	hodge-ops "$MESHES/torus-cavity.msh" 2> "$T/err" | cmp - "$T/ops"
	cmp "$T/rest" "$T/err"
	on_tty "hodge-split -i '$BATS_FILE_TMPDIR/f' | hodge-vtk -o '$T/s.vtu'"
	split_tty "$T/tty" "$T/lines" "$T/rest"
	run cat "$T/lines"
	assert_line --regexp '^hodge-vtk: reconstruct delta_beta: [0-9]+ x 1$'
	assert_line --regexp '^hodge-vtk: write: [0-9]+ points, [0-9]+ tets, [0-9]+ arrays$'
}

@test "progress: into a pipe or a file, no status line from any stage" {
	F=$BATS_FILE_TMPDIR
	hodge-harm -N -i "$F/ops" 2> "$T/e1" > /dev/null
	hodge-split -N -i "$F/f" 2>&1 > /dev/null | cat > "$T/e2"
	hodge-field -N -i "$F/ops" x y z 2> "$T/e3" > /dev/null
	for e in e1 e2 e3; do
		[ -s "$T/$e" ] || [ "$e" = e3 ] || fail "$e: no notes at all"
		! grep -q $'\r' "$T/$e" || fail "$e: a carriage return"
	done
}
