#!/usr/bin/env bats
# The manual pages: lint, sections, commands and their usage, and the
# EXAMPLES of every page run as written.

load common

MAN=$TOP/man

pages() { # every page of man/, one path a line
	ls "$MAN"/*.[1-9]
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
	n=0
	for c in "$TOP"/cmd/hodge-*.c; do
		n=$((n + 1))
		cmd=$(basename "$c" .c)
		[ -f "$MAN/$cmd.1" ] || fail "$cmd: no man/$cmd.1"
	done
	[ "$n" -ge 4 ] || fail "only $n commands"
	for p in "$MAN"/*.1; do
		[ -f "$TOP/cmd/$(basename "$p" .1).c" ] ||
			fail "$(basename "$p"): no cmd/$(basename "$p" .1).c"
	done
}

@test "docs: -h of every command prints 'usage: CMD' on stdout and exits 0" {
	for c in "$TOP"/cmd/hodge-*.c; do
		cmd=$(basename "$c" .c)
		run --separate-stderr "$cmd" -h
		[ "$status" -eq 0 ] || fail "$cmd -h: status $status"
		[ -z "$stderr" ] || fail "$cmd -h: stderr: $stderr"
		[[ "${lines[0]}" == "usage: $cmd "* ]] ||
			fail "$cmd -h: first line '${lines[0]}'"
	done
}

@test "docs: the options of each page's OPTIONS are those of its command's usage" {
	run mancheck options "$MAN" "$TOP/cmd"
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

# Inputs that some examples take for granted, made only for the pages that
# need them (they are reported, not hidden):
#  - hodge-get.1 and hodge.5 run "hodge-ops torus.msh": the bundled
#    tests/meshes/torus.msh (the D1 shape they print, (4880, 3327), is its).
#  - hodge.5 names a scipy file u.mtx with sed: a 1-form on the edges of that
#    torus written by scipy.io.mmwrite, 3327 x 1.
example_inputs() { # page, in the scratch directory
	case $1 in
	hodge-get.1)
		cp "$MESHES/torus.msh" . ;;
	hodge.5)
		cp "$MESHES/torus.msh" .
		"$PYTHON" -c 'import numpy, scipy.io
scipy.io.mmwrite("u.mtx", numpy.linspace(0, 1, 3327).reshape(-1, 1))' ;;
	esac
}

# run_examples PAGE: every command of the EXAMPLES of man/PAGE, in order,
# with bash -e -o pipefail in one scratch directory where tests/ is the
# source tree's, python3 is $PYTHON (with scipy), the commands are the
# build tree's.  Each must exit 0 with nothing on stderr but the commands'
# own "hodge-CMD: " lines; output a page shows after a "$ " prompt must
# be what the command prints, word for word.
run_examples() {
	local page=$1 d=$T/examples-$1 f n=0 bad= st
	mkdir -p "$d/bin" "$d/work"
	ln -s "$TESTS" "$d/work/tests"
	ln -s "$PYTHON" "$d/bin/python3"
	"$PYTHON" "$TESTS/lib/man_examples.py" "$MAN/$page" "$d/cmds" ||
		fail "$page: the examples cannot be extracted"
	(cd "$d/work" && example_inputs "$page")
	for f in "$d"/cmds/*.sh; do
		[ -f "$f" ] || break
		n=$((n + 1))
		bash -n "$f" 2> "$d/err" || {
			bad="$bad
$page:$(basename "$f" .sh): not a shell command: $(cat "$f")"
			continue
		}
		st=0
		(cd "$d/work" && PATH="$d/bin:$HODGE_BIN:$PATH" \
		    bash -e -o pipefail "$f") > "$d/out" 2> "$d/err" < /dev/null || st=$?
		[ "$st" -eq 0 ] || bad="$bad
$page:$(basename "$f" .sh): status $st: $(cat "$f")
$(cat "$d/err")"
		if grep -qvE '^hodge-[a-z]+: ' "$d/err"; then
			bad="$bad
$page:$(basename "$f" .sh): stderr: $(cat "$f")
$(grep -vE '^hodge-[a-z]+: ' "$d/err")"
		fi
		if [ -f "${f%.sh}.out" ] &&
		    [ "$(tr -s ' \t\n' '   ' < "${f%.sh}.out")" != "$(tr -s ' \t\n' '   ' < "$d/out")" ]; then
			bad="$bad
$page:$(basename "$f" .sh): shows '$(cat "${f%.sh}.out")', prints '$(cat "$d/out")'"
		fi
	done
	[ "$n" -gt 0 ] || bad="$bad
$page: no examples"
	[ -z "$bad" ] || fail "${bad#?}"
	cd "$d/work"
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

# Keep last: a page added to man/ without its test above still runs.
@test "docs: examples of every other page" {
	known=" hodge-ops.1 hodge-get.1 hodge-lap.1 hodge-harm.1 hodge-field.1
	    hodge-solve.1 hodge-split.1 hodge.5 hodge.7 "
	for p in $(pages); do
		page=$(basename "$p")
		[[ "$known" == *" $page"[[:space:]]* ]] && continue
		(run_examples "$page") || fail "$page: see above"
	done
}
