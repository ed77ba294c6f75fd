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

# env_of VAR...: start hodge-get on a fifo that stays open, print
# GLIBC_TUNABLES as the running command has it ("(unset)" if it has none)
env_of() {
	local pid
	rm -f "$T/fifo"
	mkfifo "$T/fifo"
	env "$@" hodge-get -l -i "$T/fifo" > /dev/null 2>&1 &
	pid=$!
	exec 7> "$T/fifo"
	sleep 0.5
	tr '\0' '\n' < "/proc/$pid/environ" | sed -n 's/^GLIBC_TUNABLES=//p' | grep . || echo "(unset)"
	exec 7>&-
	wait "$pid" || true
}

@test "cli: commands run with glibc's malloc in huge pages, unless HODGE_THP=0 or the user set GLIBC_TUNABLES" {
	[ "${HODGE_SANITIZE-}" != 1 ] || skip "sanitizer build: ASan's allocator, no retune"
	[ -r /proc/self/environ ] || skip "no /proc"
	run env_of -u GLIBC_TUNABLES -u HODGE_THP
	assert_output "glibc.malloc.hugetlb=1"
	run env_of -u GLIBC_TUNABLES HODGE_THP=0
	assert_output "(unset)"
	run env_of GLIBC_TUNABLES=glibc.malloc.arena_max=2
	assert_output "glibc.malloc.arena_max=2"
	# and started again, a command reads the same stdin and argv
	hodge-ops -q "$MESHES/torus.msh" | env -u GLIBC_TUNABLES hodge-get -l > "$T/a"
	hodge-ops -q "$MESHES/torus.msh" | HODGE_THP=0 hodge-get -l > "$T/b"
	cmp "$T/a" "$T/b"
	grep -q '^D1' "$T/a"
}
