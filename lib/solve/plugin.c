/*
 * plugin.c - the PETSc backend (solve/petsc.c) as a plugin,
 * hodge-petsc.so, loaded with dlopen only when a command needs it:
 * --solver petsc, or a start under mpirun.  PETSc and what it pulls in
 * are some hundred shared libraries: linked into every command they
 * cost each start 0.09 s (hodge-get -h 0.11 s against 0.02 s), a quarter
 * of the test suite's time and a tenth of a 25K-tet pipe.
 *
 * Where: $HODGE_PLUGIN_DIR if set, else ../lib/ beside the running
 * executable (cmd/ -> lib/ in the build tree, bin/ -> lib/ installed),
 * else the LIBDIR the commands were built for.  The plugin calls back
 * into the executable (hodge_malloc, hodge_fail, ...), which exports its
 * symbols for it (-rdynamic).
 */
#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "impl.h"
#include "hodge_stage.h"

#ifndef HODGE_LIBDIR
#define HODGE_LIBDIR "/usr/local/lib"
#endif
#define PLUGIN "hodge-petsc.so"

static const hodge_petsc_plugin *pl;
static char why[PATH_MAX + 128]; /* why it did not load */
static int tried;

static int
try_dir(const char *dir, size_t len)
{
	char path[PATH_MAX];
	void *h;
	const char *e;

	if (snprintf(path, sizeof path, "%.*s/%s", (int)len, dir, PLUGIN) >=
	    (int)sizeof path)
		return -1;
	if (access(path, F_OK) != 0)
		return -1;
	if (!(h = dlopen(path, RTLD_NOW | RTLD_LOCAL))) {
		e = dlerror();
		snprintf(why, sizeof why, "%s", e ? e : path);
		return -1;
	}
	pl = dlsym(h, "hodge_petsc_plugin_v2");
	if (!pl) {
		snprintf(why, sizeof why, "%s has no hodge_petsc_plugin_v2",
		    path);
		dlclose(h);
		return -1;
	}
	return 0;
}

static const hodge_petsc_plugin *
load(void)
{
	const char *env = getenv("HODGE_PLUGIN_DIR");
	char exe[PATH_MAX], *s;
	ssize_t n;

	if (tried)
		return pl;
	tried = 1;
	if (env && *env) {
		snprintf(why, sizeof why, "no %s in HODGE_PLUGIN_DIR (%s)",
		    PLUGIN, env);
		try_dir(env, strlen(env));
		return pl;
	}
	snprintf(why, sizeof why, "no %s beside the command (../lib) or in "
	    "%s: built with make PETSC=0, or without libpetsc-real-dev",
	    PLUGIN, HODGE_LIBDIR);
	n = readlink("/proc/self/exe", exe, sizeof exe - 8);
	if (n > 0) {
		exe[n] = 0;
		/* .../cmd/hodge-x -> .../cmd/../lib */
		if ((s = strrchr(exe, '/'))) {
			strcpy(s, "/../lib");
			if (try_dir(exe, strlen(exe)) == 0)
				return pl;
		}
	}
	try_dir(HODGE_LIBDIR, strlen(HODGE_LIBDIR));
	return pl;
}

const char *
hodge_petsc_why(void)
{
	load();
	return pl ? NULL : why;
}

int
hodge_petsc_available(void)
{
	return load() != NULL;
}

hodge_petsc *
hodge_petsc_setup(hodge_ctx *c, const hodge_csr *A, double tol,
    const hodge_auxspace *aux, int *ranks, long *halo)
{
	if (!load()) {
		hodge_fail(c, HODGE_EUSAGE, "the PETSc solver is not "
		    "available: %s", why);
		return NULL;
	}
	return pl->setup(c, A, tol, aux, ranks, halo);
}

int
hodge_petsc_solve(hodge_ctx *c, hodge_petsc *p, double *B, int m,
    double tol, long *iters)
{
	return pl->solve(c, p, B, m, tol, iters);
}

int
hodge_petsc_vcycle(hodge_ctx *c, hodge_petsc *p, double *B, int m)
{
	return pl->vcycle(c, p, B, m);
}

void
hodge_petsc_free(hodge_petsc *p)
{
	if (p)
		pl->free(p);
}

/* The world size a launcher announced (1 if none). */
static long
world_size(void)
{
	static const char *const v[] = { "OMPI_COMM_WORLD_SIZE", "PMI_SIZE" };
	size_t i;

	for (i = 0; i < sizeof v / sizeof v[0]; i++)
		if (getenv(v[i]))
			return strtol(getenv(v[i]), NULL, 10);
	return 1;
}

int
hodge_petsc_start(const char *prog)
{
	if (!hodge_mpi_launched())
		return -1;
	if (load())
		return pl->start();
	/* every rank would run the command and read stdin: refuse it, on
	 * every rank alike (each finds the plugin missing) */
	if (world_size() > 1) {
		fprintf(stderr, "%s: started by mpirun on %ld ranks, but the "
		    "PETSc solver that shares the work among them is not "
		    "available: %s\n", prog, world_size(), why);
		return HODGE_EUSAGE;
	}
	return -1;
}

int
hodge_petsc_finish(int rc)
{
	return pl ? pl->finish(rc) : rc;
}
