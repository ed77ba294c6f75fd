/*
 * chains.c - the bases and the potentials of a split, on two threads.
 *
 * On the scalar route the systems come in two chains that share
 * nothing: T, the basis H_kt and the potential alpha_t (k = 1) or beta
 * (k = 2), which solve one scalar Laplacian; and N, H_kn and alpha or
 * beta_n, which solve another.  The Krylov solves of each (hypre's
 * V-cycles, MINRES for a Galerkin 2-form) run in one thread: at 23K
 * tets the four MINRES solves of a 2-form split kept one core of two
 * idle for 0.97 s.  So each chain runs on its own thread, with its own
 * context (hodge_ctx_child): its own error, solver cache and buffered
 * log, joined in the order T, N.  The OpenMP loops within a chain then
 * run on its thread alone (no nested parallelism), which changes sums
 * in the last bits only.
 */
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"
#include "hodge_stage.h"

/* The chains' order in H, q and hf: T then N. */
static const hodge_bc chain_bc[2] = { HODGE_BC_TANGENTIAL,
    HODGE_BC_NORMAL };

/* Whether the chains may run at once: 1 yes, 0 no, -1 an error. */
static int
concurrent(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k, int m,
    const char *tag, hodge_route route)
{
	if (route != HODGE_ROUTE_SCALAR || omp_get_max_threads() < 2 ||
	    omp_in_parallel() || hodge_mpi_launched() ||
	    c->solver == HODGE_SOLVER_PETSC || c->solver == HODGE_SOLVER_MUMPS ||
	    hodge_potentials_in_stream(s, op, k, m, tag))
		return 0;
	/* hypre's calls on MPI_COMM_SELF from two threads want MPI
	 * started at MPI_THREAD_MULTIPLE, here, before the threads */
	if (!hodge_solver_may_use_hypre(c, op->n[k == 1 ? 0 : 3], m))
		return 1;
	if (hodge_mpi_once(c) < 0)
		return -1;
	return hodge_mpi_multiple();
}

/* Chain t (0: T, 1: N) in its context d. */
static void
chain(hodge_ctx *d, hodge_set *s, const hodge_ops *op, int k,
    const double *V, int m, int t, double **H, int *q, const char **hf,
    hodge_potentials *p)
{
	if (H) {
		if (hodge_harm_get(d, s, op, k, chain_bc[t], &H[t], &q[t],
		    &hf[t]) < 0)
			return;
		hodge_phase(d, "harmonic", NULL);
	}
	/* T solves alpha_t or beta (system 1), N alpha or beta_n (0) */
	hodge_potentials_scalar_one(d, op, k, V, m, p, t == 0);
}

int
hodge_stage_inputs(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    const double *V, int m, const char *tag, hodge_route route,
    double **H, int *q, const char **hf, hodge_potentials *p,
    const char **from)
{
	hodge_ctx d[2];
	int t, two;

	memset(p, 0, sizeof *p);
	if ((two = concurrent(c, s, op, k, m, tag, route)) < 0)
		return -1;
	if (H)
		H[0] = H[1] = NULL;
	if (two && hodge_ctx_child(&d[0], c) == 0) {
		if (hodge_ctx_child(&d[1], c) < 0) {
			hodge_ctx_join(c, &d[0]);
			two = 0;
		}
	} else
		two = 0;
	if (!two) {
		for (t = 0; H && t < 2; t++)
			if (hodge_harm_get(c, s, op, k, chain_bc[t], &H[t],
			    &q[t], &hf[t]) < 0)
				goto fail;
		if (H)
			hodge_phase(c, "harmonic", NULL);
		if (hodge_potentials_get(c, s, op, k, V, m, tag, route, p,
		    from) < 0)
			goto fail;
		return 0;
	}
	if (hodge_potentials_scalar_begin(c, op, k, m, p) < 0) {
		hodge_ctx_join(c, &d[0]);
		hodge_ctx_join(c, &d[1]);
		goto fail;
	}
#pragma omp parallel for num_threads(2) schedule(static, 1)
	for (t = 0; t < 2; t++)
		chain(&d[t], s, op, k, V, m, t, H, q, hf, p);
	hodge_ctx_join(c, &d[0]);
	hodge_ctx_join(c, &d[1]);
	if (c->status != HODGE_OK)
		goto fail;
	*from = "computed, scalar route";
	return 0;
fail:
	hodge_potentials_free(p);
	if (H) {
		free(H[0]);
		free(H[1]);
		H[0] = H[1] = NULL;
	}
	return -1;
}
