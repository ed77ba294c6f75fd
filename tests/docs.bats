#!/usr/bin/env bats
# The manual pages: lint, sections, commands and their usage, and the
# EXAMPLES of every page run as written.

load common

MAN=$TOP/man

# The examples of the pages run in the background from setup_file, in as
# many lanes as there are processors (up to 4), while the other tests run;
# each examples test below waits for its page.  lib/run_examples.sh runs
# them (and makes the inputs some examples take for granted).
examples_page() { # page: run its examples, leave PAGE.log and PAGE.rc
	local r=$BATS_FILE_TMPDIR/ex/$(basename "$1") st=0
	bash "$TESTS/lib/run_examples.sh" "$1" "$r" > "$r.log" 2>&1 || st=$?
	echo "$st" > "$r.tmp" && mv "$r.tmp" "$r.rc"
}

setup_file() {
	local lanes k p
	export TESTS MESHES PYTHON HODGE_BIN
	mkdir -p "$BATS_FILE_TMPDIR/ex"
	lanes=$(nproc 2> /dev/null || echo 1)
	[ "$lanes" -le 4 ] || lanes=4
	echo "$lanes" > "$BATS_FILE_TMPDIR/ex/lanes"
	for ((k = 0; k < lanes; k++)); do
		{
			for p in $(pages | awk -v k=$k -v n=$lanes 'NR % n == k'); do
				examples_page "$p"
			done
			: > "$BATS_FILE_TMPDIR/ex/lane-$k.done"
		} 3>&- < /dev/null &
	done
}

teardown_file() {
	wait
}

pages() { # every page of man/, one path a line
	ls "$MAN"/*.[1-9]
}

# The commands of the suite, one name a line: hodge-NAME for each
# cmd/hodge-NAME.c, and for each script of the Makefile's SCRIPTS
# (scripts/NAME, linked and installed as hodge-NAME).
commands() {
	local c s
	for c in "$TOP"/cmd/hodge-*.c; do
		basename "$c" .c
	done
	for s in $(sed -n 's/^SCRIPTS = //p' "$TOP/Makefile"); do
		echo "hodge-$s"
	done
}

@test "docs: every page passes groff -mdoc -ww -z and mandoc -Tlint -W warning silently" {
	command -v groff > /dev/null || fail "groff is not installed"
	command -v mandoc > /dev/null || fail "mandoc is not installed"
	bad= n=0
	for p in $(pages); do
		n=$((n + 1))
		out=$(groff -mdoc -ww -z "$p" 2>&1) || out="(status $?) $out"
		[ -z "$out" ] || bad="$bad
$(basename "$p"): groff: $out"
		out=$(mandoc -Tlint -W warning "$p" 2>&1) || out="(status $?) $out"
		[ -z "$out" ] || bad="$bad
$(basename "$p"): mandoc: $out"
	done
	[ "$n" -ge 6 ] || fail "only $n pages"
	[ -z "$bad" ] || fail "$bad"
}

# Rendered as ASCII (LC_ALL=C: awk counts bytes), which is never narrower
# than UTF-8 ("<=" for the one-column sign).  Both renderers: groff lays
# out .Bl -column from its width strings, mandoc from the cells.
@test "docs: every page renders within 80 columns with mandoc and groff" {
	command -v groff > /dev/null || fail "groff is not installed"
	command -v mandoc > /dev/null || fail "mandoc is not installed"
	bad= n=0
	for p in $(pages); do
		n=$((n + 1))
		for r in mandoc groff; do
			if [ $r = mandoc ]; then
				out=$(mandoc -Tascii -Owidth=80 "$p" 2>&1) ||
					fail "$(basename "$p"): mandoc: status $?"
			else
				out=$(groff -mdoc -Tascii -rLL=80n -P-c -P-b -P-u \
				    "$p" 2>&1) ||
					fail "$(basename "$p"): groff: status $?"
			fi
			long=$(printf '%s\n' "$out" | sed 's/.\x08//g' |
			    awk -v p="$(basename "$p")" -v r=$r 'length($0) > 80 {
				printf "%s: %s: output line %d has %d columns: %s\n",
				    p, r, NR, length($0), $0 }')
			[ -z "$long" ] || bad="$bad
$long"
		done
	done
	[ "$n" -ge 6 ] || fail "only $n pages"
	[ -z "$bad" ] || fail "$bad"
}

mancheck() {
	"$PYTHON" "$TESTS/lib/check_man.py" "$@"
}

@test "docs: every page has its sections, and the name of its file" {
	run mancheck sections "$MAN"
	assert_success
}

@test "docs: every .Xr of a hodge page names a page of man/" {
	run mancheck xr "$MAN"
	assert_success
}

@test "docs: every command has a page, every section 1 page a command" {
	n=0 ns=0
	for cmd in $(commands); do
		n=$((n + 1))
		[ -f "$MAN/$cmd.1" ] || fail "$cmd: no man/$cmd.1"
	done
	[ "$n" -ge 4 ] || fail "only $n commands"
	# a script's page: the script is there, and in SCRIPTS (installed)
	for p in "$MAN"/*.1; do
		cmd=$(basename "$p" .1)
		[ ! -f "$TOP/cmd/$cmd.c" ] || continue
		s=${cmd#hodge-}
		[ -x "$TOP/scripts/$s" ] ||
			fail "$(basename "$p"): no cmd/$cmd.c and no scripts/$s"
		commands | grep -qx "$cmd" ||
			fail "$(basename "$p"): scripts/$s is not in the Makefile's SCRIPTS"
		ns=$((ns + 1))
	done
	[ "$ns" -ge 2 ] || fail "only $ns pages of scripts"
}

@test "docs: make install puts every command and every page in place, the scripts under their hodge- names" {
	# in a copy of the built tree (make rewrites lib/.flags when the
	# flags differ); a test does not build
	mkdir "$T/tree"
	cp -a "$TOP/Makefile" "$TOP/lib" "$TOP/cmd" "$TOP/scripts" "$TOP/man" "$T/tree"
	make -s -q -C "$T/tree" all 2> /dev/null || skip "the tree is not built (make)"
	run make -s -C "$T/tree" install DESTDIR="$T/inst" PREFIX=/usr
	assert_success
	n=0
	for cmd in $(commands); do
		[ -x "$T/inst/usr/bin/$cmd" ] && [ ! -L "$T/inst/usr/bin/$cmd" ] ||
			fail "$cmd: not installed as a file in /usr/bin"
		n=$((n + 1))
	done
	for p in $(pages); do
		s=${p##*.}
		cmp "$p" "$T/inst/usr/share/man/man$s/$(basename "$p")" ||
			fail "$(basename "$p"): not installed"
	done
	for s in render vtu-data; do
		run --separate-stderr "$T/inst/usr/bin/hodge-$s" -h
		assert_success
		[[ "${lines[0]}" == "usage: hodge-$s "* ]] || fail "hodge-$s -h: ${lines[0]}"
		cmp "$TOP/scripts/$s" "$T/inst/usr/bin/hodge-$s"
	done
	[ "$n" -ge 10 ] || fail "only $n commands"
}

@test "docs: -h of every command prints 'usage: CMD' on stdout and exits 0" {
	for cmd in $(commands); do
		run --separate-stderr "$cmd" -h
		[ "$status" -eq 0 ] || fail "$cmd -h: status $status"
		[ -z "$stderr" ] || fail "$cmd -h: stderr: $stderr"
		[[ "${lines[0]}" == "usage: $cmd "* ]] ||
			fail "$cmd -h: first line '${lines[0]}'"
	done
}

@test "docs: the options of each page's OPTIONS are those of its command's usage" {
	run mancheck options "$MAN" $(commands)
	assert_success
}

# ---- EXAMPLES -------------------------------------------------------------

@test "docs: the examples extractor (prompts, output, continuations)" {
	cat > "$T/x.1" <<'EOF'
.Sh DESCRIPTION
.Bd -literal
not an example
.Ed
.Sh EXAMPLES
.Bd -literal -offset indent
$ echo a \e
    b
a b
$ printf '%s\en' x |
    tr x y
y
.Ed
.Bd -literal
$ sed '1a\e
z' /dev/null
.Ed
.Sh SEE ALSO
EOF
	"$PYTHON" "$TESTS/lib/man_examples.py" "$T/x.1" "$T/x"
	run ls "$T/x"
	assert_output "0007.out
0007.sh
0010.out
0010.sh
0015.sh"
	run cat "$T/x/0007.sh" "$T/x/0007.out" "$T/x/0010.sh" "$T/x/0015.sh"
	assert_output "echo a \\
    b
a b
printf '%s\\n' x |
    tr x y
sed '1a\\
z' /dev/null"
	# without prompts every line is a command
	printf '.Sh EXAMPLES\n.Bd -literal\nls\npwd\n.Ed\n' > "$T/y.1"
	"$PYTHON" "$TESTS/lib/man_examples.py" "$T/y.1" "$T/y"
	run cat "$T/y/0003.sh" "$T/y/0004.sh"
	assert_output "ls
pwd"
	# a display without a prompt in a page with prompts, an unknown escape
	printf '.Sh EXAMPLES\n.Bd -literal\n$ ls\n.Ed\n.Bd -literal\npwd\n.Ed\n' > "$T/z.1"
	run "$PYTHON" "$TESTS/lib/man_examples.py" "$T/z.1" "$T/z"
	assert_failure
	assert_output --partial "without a '\$ ' prompt"
	printf '.Sh EXAMPLES\n.Bd -literal\nls \\(xx\n.Ed\n' > "$T/w.1"
	run "$PYTHON" "$TESTS/lib/man_examples.py" "$T/w.1" "$T/w"
	assert_failure
	assert_output --partial "unknown roff escape"
}

# run_examples PAGE: wait for the examples of man/PAGE, fail with their
# problems; then cd to the scratch directory they ran in.
run_examples() {
	local r=$BATS_FILE_TMPDIR/ex/$1 k=0
	[ -f "$MAN/$1" ] || fail "no page man/$1"
	while [ ! -f "$r.rc" ]; do
		set -- "$1" "$BATS_FILE_TMPDIR"/ex/lane-*.done
		[ ! -f "$2" ] || [ $(($# - 1)) -lt "$(cat "$BATS_FILE_TMPDIR/ex/lanes")" ] ||
			fail "$1: the examples were not run"
		sleep 0.2
		k=$((k + 1))
		[ "$k" -lt 1500 ] || fail "$1: examples still running after 300 s"
	done
	[ "$(cat "$r.rc")" -eq 0 ] || fail "$(cat "$r.log")"
	cd "$r/work"
}

@test "docs: examples of hodge-ops.1" {
	run_examples hodge-ops.1
	hodge-get -l -i ball.ops > /dev/null
	[ -f ops/S1.mtx ] && [ -f D1.mtx ]
}

@test "docs: examples of hodge-get.1" {
	run_examples hodge-get.1
	[ -f ops/S3.mtx ] && [ -f a.mtx ]
}

@test "docs: examples of hodge-lap.1" {
	run_examples hodge-lap.1
	[ -f lap/L1n.mtx ] && [ -f lap/L1n_rows.mtx ]
}

@test "docs: examples of hodge-harm.1" {
	run_examples hodge-harm.1
	[ -s h.mtx ]
}

@test "docs: examples of hodge-field.1" {
	run_examples hodge-field.1
	# VTK's zlib file read directly gives what its LZ4 twin gives via VTK
	grep -q 'compressor="vtkZLibDataCompressor"' z.vtu
	grep -q 'compressor="vtkLZ4DataCompressor"' l.vtu
	cmp V2.mtx V3.mtx
}

@test "docs: examples of hodge-solve.1" {
	run_examples hodge-solve.1
}

@test "docs: examples of hodge-split.1" {
	run_examples hodge-split.1
}

@test "docs: examples of hodge.5" {
	run_examples hodge.5
	# the sed example gives the scipy file a name it can be taken by
	run --separate-stderr hodge-get -l -i u.hodge
	assert_success
	assert_output "u	array	real	general	3327x1	3327	rows=edges	cols=	kind="
	hodge-get -i u.hodge u > /dev/null
}

@test "docs: examples of hodge.7" {
	run_examples hodge.7
	[ -s m.parts ] && [ -s S1.mtx ]
}

@test "docs: examples of hodge-vtk.1" {
	run_examples hodge-vtk.1
	[ -s torus.vtu ] && [ -s harm.vtu ] && [ -s F.vtu ]
}

@test "docs: examples of hodge-render.1" {
	run_examples hodge-render.1
	for f in torus.png pot.png ball.png; do
		[ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" = "211PNG" ] ||
			fail "$f: not a PNG"
	done
}

@test "docs: examples of hodge-vtu-data.1" {
	run_examples hodge-vtu-data.1
	grep -q 'compressor="vtkLZ4DataCompressor"' z.vtu
	[ -s mag.mtx ]
}

# Keep last: a page added to man/ without its test above still runs.
@test "docs: examples of every other page" {
	known=" hodge-ops.1 hodge-get.1 hodge-lap.1 hodge-harm.1 hodge-field.1
	    hodge-solve.1 hodge-split.1 hodge-vtk.1 hodge-render.1
	    hodge-vtu-data.1 hodge.5 hodge.7 "
	for p in $(pages); do
		page=$(basename "$p")
		[[ "$known" == *" $page"[[:space:]]* ]] && continue
		run_examples "$page"
	done
}
