#!/usr/bin/env bats
# The inputs of tests/fuzz-crashers/ through the real commands: a
# documented exit status, never a crash (see the README there).

load common

runs_cleanly() { # CMD...: status 0..5; on failure empty stdout, one line
	run --separate-stderr "$@"
	[ "$status" -le 5 ] || fail "$*: status $status: $stderr"
	if [ "$status" -ne 0 ]; then
		assert_equal "$output" ""
		[ "$(printf '%s\n' "$stderr" | wc -l)" -eq 1 ] ||
			fail "$*: stderr: $stderr"
	fi
}

@test "fuzz crashers: streams through hodge-get and hodge-lap" {
	for f in "$TESTS"/fuzz-crashers/stream-*; do
		[ -e "$f" ] || continue
		runs_cleanly hodge-get -l -i "$f"
		runs_cleanly hodge-lap -i "$f" 1t
	done
}

@test "fuzz crashers: meshes through hodge-ops" {
	for f in "$TESTS"/fuzz-crashers/mesh-*.msh "$TESTS"/fuzz-crashers/mesh-*.mesh \
	    "$TESTS"/fuzz-crashers/mesh-*.node; do
		[ -e "$f" ] || continue
		if [ "${f##*.}" = node ]; then
			cp "$f" "$T/m.node"
			: > "$T/m.ele"
			runs_cleanly hodge-ops -q "$T/m.node"
		else
			runs_cleanly hodge-ops -q "$f"
		fi
	done
}
