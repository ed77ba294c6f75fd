# common.bash - loaded by every .bats file.
bats_require_minimum_version 1.5.0
load /usr/lib/bats/bats-support/load
load /usr/lib/bats/bats-assert/load

export LC_ALL=C
TESTS=$(cd "$BATS_TEST_DIRNAME" && pwd)
TOP=$(cd "$TESTS/.." && pwd)
HODGE_BIN=${HODGE_BIN:-$TOP/cmd}
export PATH="$HODGE_BIN:$PATH"
MESHES=$TESTS/meshes
# Debian's python3 has scipy; a python3 earlier on PATH may not.
PYTHON=${PYTHON:-/usr/bin/python3}
export PYTHONPATH="$TESTS/lib${PYTHONPATH:+:$PYTHONPATH}"

setup() {
	T=$BATS_TEST_TMPDIR
}

# run_ok CMD...: status 0 (stderr kept apart so stdout is pure data)
# fails_cleanly STATUS CMD...: given status, empty stdout, message on stderr
fails_cleanly() {
	local want=$1
	shift
	run --separate-stderr "$@"
	assert_equal "$status" "$want"
	assert_equal "$output" ""
	[ -n "$stderr" ] || fail "no message on stderr"
}

# has_solver NAME: 0 if --solver NAME is built in (make HYPRE=0, PETSC=0
# or MINIMAL=1 leave amg, petsc and mumps out: a usage error then)
has_solver() {
	! hodge-split -q --solver "$1" -N -i /dev/null -F /dev/null 2>&1 |
	    grep -q 'not built in\|not available'
}
