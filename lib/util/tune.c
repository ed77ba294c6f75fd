/*
 * tune.c - the allocator's settings, before anything is allocated.
 *
 * A stage of a 1M-tet mesh touches gigabytes of fresh memory; with
 * glibc's malloc in transparent huge pages (2 MiB: a 512th of the page
 * faults and TLB misses) hodge-split of a 1-form at 954K tets took 31%
 * less CPU (7.6 -> 5.2 s user, 1.6 GB, bench/results/README.md).  glibc
 * reads that setting (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) once, at
 * start, from the environment: a command not given it starts itself
 * again with it.  Any GLIBC_TUNABLES the user set, or HODGE_THP=0, is
 * left as it is; so are sanitized builds (their allocator is ASan's).
 *
 * In the same start, OpenMP's idle threads are made to sleep
 * (OMP_WAIT_POLICY=passive) instead of spinning for a while after each
 * parallel loop: in a pipe the stages share the cores, and a spinning
 * thread takes one from its neighbour.  The 25K-tet 2-form pipe took
 * 1.56 s against 2.10 s beside a busy job, 1.40 against 1.46 s on a
 * quiet machine; a 954K-tet 1-form split as much wall time (4.4 s) and
 * 10-25% less CPU; the 2-form, whose MINRES runs in one thread, the
 * same (63-64 s).  Unless the user set OMP_WAIT_POLICY or GOMP_SPINCOUNT.
 *
 * And one malloc arena for all threads (M_ARENA_MAX 1): the second
 * chain of a split (stage/chains.c) allocated in an arena of its own,
 * whose fresh pages cost it 0.09 s more than the first chain at 23K
 * tets (its setup phase 0.147 s against 0.066 s in the main arena;
 * the 2-form split 0.83-0.95 s against 0.75-0.79 s).  The threads
 * allocate a few large blocks each, so the arena's lock is not
 * contended.  Unless the user set MALLOC_ARENA_MAX or an arena tunable.
 */
#define _DEFAULT_SOURCE
#include <malloc.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hodge_stage.h"

#if defined(__SANITIZE_ADDRESS__)
#define HODGE_NO_RETUNE 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HODGE_NO_RETUNE 1
#endif
#endif

void
hodge_tune(char **argv)
{
#if defined(__GLIBC__) && !defined(HODGE_NO_RETUNE)
	const char *thp = getenv("HODGE_THP");
	int thp_set = 0, omp_set = 0;

	if (!getenv("GLIBC_TUNABLES") && !(thp && strcmp(thp, "0") == 0))
		thp_set = setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1",
		    1) == 0;
	if (!getenv("OMP_WAIT_POLICY") && !getenv("GOMP_SPINCOUNT"))
		omp_set = setenv("OMP_WAIT_POLICY", "passive", 1) == 0;
	if (thp_set || omp_set)
		execv("/proc/self/exe", argv);
	/* no /proc, or no exec: go on as started */
	if (thp_set)
		unsetenv("GLIBC_TUNABLES");
	if (omp_set)
		unsetenv("OMP_WAIT_POLICY");
	if (!getenv("MALLOC_ARENA_MAX") && !(getenv("GLIBC_TUNABLES") &&
	    strstr(getenv("GLIBC_TUNABLES"), "arena_")))
		mallopt(M_ARENA_MAX, 1);
#else
	(void)argv;
#endif
}
