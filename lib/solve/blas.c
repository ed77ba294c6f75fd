/*
 * blas.c - memory that the BLAS and the factorizations will need,
 * checked against the limits (ulimit -v, ulimit -d) while a failure can
 * still be reported.
 *
 * OpenBLAS (0.3.21, Debian 12) takes a work buffer of 128 MiB per thread
 * on its first call (blas_memory_alloc) and, when malloc and mmap fail,
 * retries for ever: a stage under ulimit -v spun inside dpotrf, called
 * by CHOLMOD.  So before the first BLAS call the buffer is taken here,
 * by a 1 x 1 dpotrf, and only if the limit leaves room for it; OpenBLAS
 * keeps it and every later call reuses it (the library calls BLAS from
 * one thread at a time).  Other BLAS libraries take no such buffer; the
 * 1 x 1 call costs nothing there.
 */
#include <sys/resource.h>

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <unistd.h>

#include "impl.h"

/* BUFFER_SIZE of OpenBLAS on x86_64 (32 << 22) and a page; the malloc
 * that spun asked for 134221824 bytes. */
#define HODGE_OPENBLAS_BUFFER ((128L << 20) + 4096)

static int blas_ready;

/*
 * One BLAS-heavy call at a time in the process.  Two threads (the
 * chains of stage/chains.c) that each factored and solved with CHOLMOD
 * got wrong parts or "not positive definite" in 4 to 10 runs of 10 to
 * 16 on cube-pi-2 (13K tets; 0 of 20 with the lock), whether CHOLMOD
 * ordered with METIS or AMD, with OPENBLAS_NUM_THREADS=1, and with
 * OpenBLAS started beforehand.  So CHOLMOD's numeric work over Debian's
 * OpenBLAS (pthreads) is not safe in two threads at once here; which
 * of the two is at fault was not found.  Every call into
 * CHOLMOD's and UMFPACK's numeric work and into LAPACK holds this
 * lock.  hypre as amg.c sets it up (the coarsest level relaxed, not
 * eliminated) and the suite's own Krylov loops showed no BLAS in a
 * profile of the 23K-tet 2-form split, and run side by side.
 */
static pthread_mutex_t blas_mutex;
static pthread_once_t blas_once = PTHREAD_ONCE_INIT;

/* recursive: ARPACK's loop (eig.c) holds it and calls CHOLMOD */
static void
blas_init(void)
{
	pthread_mutexattr_t a;

	pthread_mutexattr_init(&a);
	pthread_mutexattr_settype(&a, PTHREAD_MUTEX_RECURSIVE);
	pthread_mutex_init(&blas_mutex, &a);
	pthread_mutexattr_destroy(&a);
}

void
hodge_blas_lock(void)
{
	pthread_once(&blas_once, blas_init);
	pthread_mutex_lock(&blas_mutex);
}

void
hodge_blas_unlock(void)
{
	pthread_mutex_unlock(&blas_mutex);
}

double
hodge_mem_left(const char **which)
{
	struct rlimit as, data;
	unsigned long size, skip, dat;
	double page = sysconf(_SC_PAGESIZE), left = -1, l;
	FILE *f;
	int ok;

	if (getrlimit(RLIMIT_AS, &as) < 0)
		as.rlim_cur = RLIM_INFINITY;
	if (getrlimit(RLIMIT_DATA, &data) < 0)
		data.rlim_cur = RLIM_INFINITY;
	if (as.rlim_cur == RLIM_INFINITY && data.rlim_cur == RLIM_INFINITY)
		return -1;
	/* statm, in pages: the address space in use (first field), data
	 * and stack (sixth), what RLIMIT_AS and RLIMIT_DATA count (the
	 * latter without the stack: a little pessimistic) */
	if (!(f = fopen("/proc/self/statm", "r")))
		return -1;
	ok = fscanf(f, "%lu %lu %lu %lu %lu %lu", &size, &skip, &skip, &skip,
	    &skip, &dat) == 6;
	fclose(f);
	if (!ok)
		return -1;
	if (as.rlim_cur != RLIM_INFINITY) {
		left = (double)as.rlim_cur - size * page;
		*which = "the address-space limit (ulimit -v)";
	}
	if (data.rlim_cur != RLIM_INFINITY &&
	    ((l = (double)data.rlim_cur - dat * page) < left ||
	    as.rlim_cur == RLIM_INFINITY)) {
		left = l;
		*which = "the data-size limit (ulimit -d)";
	}
	return left < 0 ? 0 : left;
}

static int
is_openblas(void)
{
	void *self = dlopen(NULL, RTLD_LAZY);
	int yes;

	if (!self)
		return 0;
	yes = dlsym(self, "openblas_get_config") != NULL;
	dlclose(self);
	return yes;
}

int
hodge_blas_reserve(hodge_ctx *c)
{
	double a = 1, left;
	const char *lim = "";
	int n = 1, info = 0, rc = 0;

	hodge_blas_lock();
	if (!blas_ready) {
		left = hodge_mem_left(&lim);
		if (left >= 0 && left < HODGE_OPENBLAS_BUFFER + (8L << 20) &&
		    is_openblas())
			rc = hodge_fail(c, HODGE_ENOMEM, "out of memory: "
			    "OpenBLAS needs a %.0f MiB work buffer, %s leaves "
			    "%.0f MiB", HODGE_OPENBLAS_BUFFER / 1048576.0, lim,
			    left / 1048576.0);
		else {
			dpotrf_("L", &n, &a, &n, &info, 1);
			blas_ready = 1;
		}
	}
	hodge_blas_unlock();
	return rc;
}
