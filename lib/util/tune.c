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
 */
#define _DEFAULT_SOURCE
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

	if (getenv("GLIBC_TUNABLES") || (thp && strcmp(thp, "0") == 0))
		return;
	if (setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1) == 0)
		execv("/proc/self/exe", argv);
	/* no /proc, or no exec: go on as started */
	unsetenv("GLIBC_TUNABLES");
#else
	(void)argv;
#endif
}
