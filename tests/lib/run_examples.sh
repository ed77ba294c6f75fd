#!/bin/bash
# run_examples.sh PAGE DIR - run the EXAMPLES of a man page, for docs.bats.
#
# Every command of the EXAMPLES of PAGE (see man_examples.py) runs, in
# order, with bash -e -o pipefail in the scratch directory DIR/work, where
# tests/ and scripts/ are the source tree's, python3 is $PYTHON (with scipy) and the
# commands are $HODGE_BIN's.  Each must exit 0 with nothing on stderr but
# the commands' own "hodge-CMD: " lines; output the page shows after a
# "$ " prompt must be what the command prints, word for word.
#
# Prints one paragraph per problem; exits 1 if any, 0 otherwise.  Needs
# TESTS, MESHES, PYTHON and HODGE_BIN in the environment.
set -u
page=$1 d=$2
name=$(basename "$page")
mkdir -p "$d/bin" "$d/work" || exit 1
ln -s "$TESTS" "$d/work/tests"
ln -s "$TESTS/../scripts" "$d/work/scripts"
ln -s "$PYTHON" "$d/bin/python3"
"$PYTHON" "$TESTS/lib/man_examples.py" "$page" "$d/cmds" || {
	echo "$name: the examples cannot be extracted"
	exit 1
}

# Inputs that some examples take for granted, made only for the pages
# that need them (docs.bats and the report say which):
#  - hodge-get.1 and hodge.5 run "hodge-ops torus.msh": the bundled
#    tests/meshes/torus.msh (the D1 shape they print, (4880, 3327), is
#    its).
#  - hodge.5 names a scipy file u.mtx in its sed example: a 1-form on the
#    edges of that torus written by scipy.io.mmwrite, 3327 x 1.
cd "$d/work" || exit 1
case $name in
hodge-get.1)
	cp "$MESHES/torus.msh" . ;;
hodge-split.1)
	# its mpirun example: Open MPI refuses root without these, and
	# 2 ranks may be more than the machine's cores
	export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
	export OMPI_MCA_rmaps_base_oversubscribe=1 ;;
hodge.5)
	cp "$MESHES/torus.msh" .
	"$PYTHON" -c 'import numpy, scipy.io
scipy.io.mmwrite("u.mtx", numpy.linspace(0, 1, 3327).reshape(-1, 1))' ;;
esac

n=0 bad=0
words() { tr -s ' \t\n' '   ' < "$1"; }
# examples of the optional solvers run only where they are built in
# (make PETSC=0, HYPRE=0, MINIMAL=1 leave them out: hodge(7), SOLVERS)
has() {
	! PATH="$HODGE_BIN:$PATH" hodge-split -q --solver "$1" -N -i /dev/null \
	    -F /dev/null 2>&1 | grep -q 'not built in\|not available'
}
skip_petsc=0 skip_amg=0
has petsc || skip_petsc=1
has amg || skip_amg=1
for f in "$d"/cmds/*.sh; do
	[ -f "$f" ] || break
	n=$((n + 1))
	at="$name:$(basename "$f" .sh)"
	if { [ $skip_petsc = 1 ] &&
	    grep -qE 'mpirun|--solver (petsc|mumps)' "$f"; } ||
	    { [ $skip_amg = 1 ] && grep -qE -- '--solver amg' "$f"; }; then
		echo "$at: skipped (its solver is not built in)" >&2
		continue
	fi
	if ! bash -n "$f" 2> "$d/err"; then
		printf '%s: not a shell command:\n%s\n' "$at" "$(cat "$f")"
		bad=1
		continue
	fi
	st=0
	PATH="$d/bin:$HODGE_BIN:$PATH" bash -e -o pipefail "$f" \
	    > "$d/out" 2> "$d/err" < /dev/null || st=$?
	if [ "$st" -ne 0 ]; then
		printf '%s: status %d:\n%s\n%s\n' "$at" "$st" "$(cat "$f")" \
		    "$(cat "$d/err")"
		bad=1
	elif grep -qvE '^hodge-[a-z-]+: ' "$d/err"; then
		printf '%s: stderr:\n%s\n%s\n' "$at" "$(cat "$f")" \
		    "$(grep -vE '^hodge-[a-z-]+: ' "$d/err")"
		bad=1
	fi
	if [ -f "${f%.sh}.out" ] && [ "$(words "${f%.sh}.out")" != "$(words "$d/out")" ]; then
		printf "%s: shows '%s', prints '%s'\n" "$at" \
		    "$(cat "${f%.sh}.out")" "$(cat "$d/out")"
		bad=1
	fi
done
if [ "$n" -eq 0 ]; then
	echo "$name: no examples"
	bad=1
fi
exit $bad
