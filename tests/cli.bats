#!/usr/bin/env bats
# The command line every command shares (hodge.7, OPTIONS).

load common

CMDS="hodge-ops hodge-lap hodge-harm hodge-field hodge-solve hodge-split hodge-get hodge-vtk"

@test "cli: -h and --help print the same help on stdout, exit 0" {
	for c in $CMDS; do
		run --separate-stderr "$c" -h
		assert_success
		[[ "$output" == "usage: $c "* ]] || fail "$c -h: $output"
		assert_equal "$stderr" ""
		h=$output
		run --separate-stderr "$c" --help
		assert_success
		assert_equal "$output" "$h"
		# the help fits 80 columns
		while IFS= read -r line; do
			[ "${#line}" -le 80 ] || fail "$c -h: overlong line: $line"
		done <<< "$h"
	done
}

@test "cli: help or version into a full disk is exit 4" {
	[ -w /dev/full ] || skip "no /dev/full"
	for c in $CMDS; do
		run --separate-stderr bash -c "$c -h > /dev/full"
		assert_equal "$status" 4
		run --separate-stderr bash -c "$c --version > /dev/full"
		assert_equal "$status" 4
	done
}

@test "cli: -V names the command and the suite" {
	for c in $CMDS; do
		run --separate-stderr "$c" -V
		assert_success
		[[ "$output" == "$c (hodge) "* ]] || fail "$output"
	done
}

@test "cli: a usage error is one line, names the option, says try -h, exit 2" {
	for c in $CMDS; do
		fails_cleanly 2 "$c" -Z
		assert_equal "$stderr" "$c: unknown option -Z; try '$c -h'"
		fails_cleanly 2 "$c" --no-such-option
		assert_equal "$stderr" "$c: unknown option --no-such-option; try '$c -h'"
		[ "$c" = hodge-ops ] && continue	# reads a mesh, not a stream
		fails_cleanly 2 "$c" -i
		assert_equal "$stderr" "$c: -i wants an argument (file); try '$c -h'"
		fails_cleanly 2 "$c" --input
		assert_equal "$stderr" "$c: --input wants an argument (file); try '$c -h'"
	done
}

@test "cli: long options are aliases of the short ones" {
	hodge-ops -q "$MESHES/torus.msh" > "$T/a"
	hodge-ops --quiet --mesh-format=gmsh --star barycentric "$MESHES/torus.msh" > "$T/b"
	hodge-ops -q -M gmsh -s barycentric "$MESHES/torus.msh" > "$T/c"
	cmp "$T/b" "$T/c"
	hodge-lap --new-only --input "$T/a" 1t > "$T/d"
	hodge-lap -N -i "$T/a" 1t > "$T/e"
	cmp "$T/d" "$T/e"
	hodge-field --new-only --degree 2 --name W --input "$T/a" x 0 0 > "$T/f"
	hodge-field -N -k 2 -n W -i "$T/a" x 0 0 > "$T/g"
	cmp "$T/f" "$T/g"
}

@test "cli: -q is honoured from the first message (hodge-ops' dropped vertices)" {
	run --separate-stderr hodge-ops "$MESHES/bad/unused-vertex.node"
	assert_success
	[[ "$stderr" == *"dropped"* ]] || fail "no warning without -q: $stderr"
	run --separate-stderr hodge-ops -q "$MESHES/bad/unused-vertex.node"
	assert_success
	assert_equal "$stderr" ""
}

@test "cli: old spellings work with a warning, which -q silences" {
	hodge-ops -q "$MESHES/torus.msh" > "$T/a"
	run --separate-stderr hodge-ops -F gmsh "$MESHES/torus.msh"
	assert_success
	cmp - "$T/a" <<< "$output"
	[[ "$stderr" == "hodge-ops: warning: -F is an old spelling"* ]] || fail "$stderr"
	run --separate-stderr hodge-ops -q -F gmsh "$MESHES/torus.msh"
	assert_equal "$stderr" ""
	hodge-harm -q -N -a free -i "$T/a" 1t > "$T/b"
	run --separate-stderr hodge-harm -N -r free -i "$T/a" 1t
	assert_success
	cmp - "$T/b" <<< "$output"
	[[ "$stderr" == *"hodge-harm: warning: -r is an old spelling"* ]] || fail "$stderr"
}

# env_of [-v NAME] VAR...: start hodge-get on a fifo that stays open,
# print NAME (GLIBC_TUNABLES) as the running command has it ("(unset)"
# if it has none)
env_of() {
	local pid name=GLIBC_TUNABLES
	if [ "$1" = -v ]; then
		name=$2
		shift 2
	fi
	rm -f "$T/fifo"
	mkfifo "$T/fifo"
	env "$@" hodge-get -l -i "$T/fifo" > /dev/null 2>&1 &
	pid=$!
	exec 7> "$T/fifo"
	sleep 0.5
	tr '\0' '\n' < "/proc/$pid/environ" | sed -n "s/^$name=//p" | grep . || echo "(unset)"
	exec 7>&-
	wait "$pid" || true
}

@test "cli: commands run with glibc's malloc in huge pages, unless HODGE_THP=0 or the user set GLIBC_TUNABLES, and OpenMP's idle threads asleep" {
	[ "${HODGE_SANITIZE-}" != 1 ] || skip "sanitizer build: ASan's allocator, no retune"
	[ -r /proc/self/environ ] || skip "no /proc"
	run env_of -u GLIBC_TUNABLES -u HODGE_THP
	assert_output "glibc.malloc.hugetlb=1"
	run env_of -u GLIBC_TUNABLES HODGE_THP=0
	assert_output "(unset)"
	run env_of GLIBC_TUNABLES=glibc.malloc.arena_max=2
	assert_output "glibc.malloc.arena_max=2"
	# OpenMP's idle threads sleep, unless the user chose otherwise
	run env_of -v OMP_WAIT_POLICY -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT
	assert_output "passive"
	run env_of -v OMP_WAIT_POLICY -u GOMP_SPINCOUNT GLIBC_TUNABLES=x=1 \
	    OMP_WAIT_POLICY=active
	assert_output "active"
	run env_of -v OMP_WAIT_POLICY -u OMP_WAIT_POLICY GOMP_SPINCOUNT=1000
	assert_output "(unset)"
	run env_of -v OMP_WAIT_POLICY -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT \
	    GLIBC_TUNABLES=glibc.malloc.arena_max=2
	assert_output "passive"
	# and started again, a command reads the same stdin and argv
	hodge-ops -q "$MESHES/torus.msh" | env -u GLIBC_TUNABLES hodge-get -l > "$T/a"
	hodge-ops -q "$MESHES/torus.msh" | HODGE_THP=0 hodge-get -l > "$T/b"
	cmp "$T/a" "$T/b"
	grep -q '^D1' "$T/a"
}

# every stream command and its arguments, one a line: on the torus
# (stream $T/ops, field $T/f), or (o_cases bad) with empty inputs
o_cases() {
	local ops=$T/ops f=$T/f msh=$MESHES/torus.msh

	hodge-ops -q "$msh" > "$T/ops"
	hodge-field -q 'y' '-x' 'z' < "$T/ops" > "$T/f"
	if [ "${1-}" = bad ]; then
		: > "$T/empty.msh"
		ops=/dev/null f=/dev/null msh=$T/empty.msh
	fi
	cat <<-LIST
	hodge-ops $msh
	hodge-lap -i $ops 1t
	hodge-harm -a free -i $ops
	hodge-field -i $ops y -x z
	hodge-solve -i $f
	hodge-split -N -i $f
	hodge-get -i $f V
	hodge-vtk -i $f
	LIST
}

@test "cli: -o writes what stdout would, and nothing goes to stdout" {
	o_cases | while read -r c args; do
		# shellcheck disable=SC2086
		"$c" -q $args > "$T/want" || fail "$c $args"
		rm -f "$T/got"
		# shellcheck disable=SC2086
		run --separate-stderr "$c" -q -o "$T/got" $args
		assert_success
		assert_equal "$output" ""
		cmp "$T/want" "$T/got" || fail "$c -o: not what stdout had"
		# --output is its long spelling; "-" is stdout
		# shellcheck disable=SC2086
		"$c" -q --output - $args | cmp - "$T/want" ||
			fail "$c -o -: not stdout"
	done
	[ -z "$(find "$T" -name '*.tmp.*')" ] || fail "a temporary was left"
}

@test "cli: a command that fails with -o leaves the old file as it was, and no temporary" {
	o_cases bad | while read -r c args; do
		echo "old content" > "$T/got"
		# shellcheck disable=SC2086
		run --separate-stderr "$c" -q -o "$T/got" $args
		# a data error (1), not a usage error
		assert_equal "$status" 1
		assert_equal "$output" ""
		[ -n "$stderr" ] || fail "$c: no message"
		assert_equal "$(cat "$T/got")" "old content"
	done
	# an output that cannot be made: exit 4 before any work, naming it
	fails_cleanly 4 hodge-split -o "$T/no/such/dir/p" -i "$T/f"
	[[ "$stderr" == *"$T/no/such/dir/p"* ]] || fail "$stderr"
	fails_cleanly 2 hodge-split -o '' -i "$T/f"
	[ -z "$(find "$T" -name '*.tmp.*')" ] || fail "a temporary was left"
}

@test "cli: -o and -r into a FIFO write it in place, and through a symbolic link replace the file it names" {
	o_cases > /dev/null
	# a FIFO (as /dev/null or a terminal): not replaced by a file
	mkfifo "$T/fifo"
	# (timeout: a FIFO replaced would leave its reader waiting)
	timeout 60 cat "$T/fifo" > "$T/read" &
	hodge-split -q -N -i "$T/f" -o "$T/fifo"
	wait
	[ -p "$T/fifo" ] || fail "the FIFO was replaced"
	hodge-split -q -N -i "$T/f" | cmp - "$T/read"
	timeout 60 cat "$T/fifo" > "$T/rep" &
	hodge-split -N -i "$T/f" -r "$T/fifo" -o "$T/p"
	wait
	[ -p "$T/fifo" ] || fail "the FIFO was replaced by -r"
	grep -q max_inner "$T/rep" || fail "$(cat "$T/rep")"
	# a link to a file: the file gets the stream, the link stays
	echo old > "$T/target"
	ln -s target "$T/link"
	hodge-split -q -N -i "$T/f" -o "$T/link"
	[ -L "$T/link" ] || fail "the link was replaced"
	cmp "$T/target" "$T/p"
	[ -z "$(find "$T" -name '*.tmp.*')" ] || fail "a temporary was left"
}

@test "cli: a command that a signal ends leaves the old file of -o, and no temporary" {
	o_cases > /dev/null
	echo "old content" > "$T/got"
	mkfifo "$T/in"
	# blocked opening its input, a FIFO with no writer, -o's temporary made
	hodge-split -q -N -i "$T/in" -o "$T/got" &
	pid=$!
	for i in $(seq 100); do
		[ -z "$(find "$T" -name 'got.tmp.*')" ] || break
		sleep 0.1
	done
	[ -n "$(find "$T" -name 'got.tmp.*')" ] || fail "no temporary made"
	kill -TERM "$pid"
	st=0
	wait "$pid" || st=$?
	assert_equal "$st" 143
	assert_equal "$(cat "$T/got")" "old content"
	[ -z "$(find "$T" -name '*.tmp.*')" ] || fail "a temporary was left"
}
