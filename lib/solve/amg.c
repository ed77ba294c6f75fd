/*
 * amg.c - BoomerAMG-preconditioned conjugate gradients (hypre), one MPI
 * rank (MPI started by mpi.c), behind hodge_amg so no other file sees
 * hypre.  Built only with HYPRE=1 (the default when Debian's
 * libhypre-dev, with Open MPI, is installed); without it
 * hodge_amg_available() is 0 and the rest are stubs.
 */
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/*
 * Classical AMG takes a negative off-diagonal entry for a strong
 * connection and a positive one for a weak one.  The tet-graph
 * Laplacians have off-diagonals of either sign (tets are oriented by
 * their sorted vertices, not by space), so BoomerAMG saw no strong
 * connection and CG took hundreds of iterations.  A diagonal of signs
 * E (E_j = -sign(L_ij) E_i along a spanning forest, by breadth first)
 * makes every off-diagonal of E L E non-positive when the signs are
 * balanced, as they are for any scalar Laplacian of an orientable
 * graph; then L x = b is solved as (E L E)(E x) = E b (here and in
 * petsc.c).  U: the transpose of L.  Returns the signs, or NULL with
 * *balanced = 0 if some cycle disagrees (L is then given to AMG as it
 * is) or on no memory (an error recorded); NULL with *balanced = 1 if
 * no sign needs flipping.
 */
signed char *
hodge_amg_balance_signs(hodge_ctx *c, const hodge_csr *L, const hodge_csr *U,
    int *balanced)
{
	int n = L->nrows, *queue, head, tail, r, flip = 0;
	signed char *e = hodge_calloc(c, n + 1, sizeof *e);
	long t;

	*balanced = 0;
	queue = hodge_malloc(c, n + 1, sizeof *queue);
	if (!e || !queue) {
		free(e);
		free(queue);
		return NULL;
	}
	for (r = 0; r < n; r++) {
		if (e[r])
			continue;
		e[r] = 1;
		queue[0] = r;
		for (head = 0, tail = 1; head < tail; head++) {
			int u = queue[head], pass;
			for (pass = 0; pass < 2; pass++) {
				const hodge_csr *M = pass ? U : L;
				for (t = M->p[u]; t < M->p[u + 1]; t++) {
					int v = M->j[t];
					signed char want;
					if (v == u || M->x[t] == 0)
						continue;
					want = (signed char)(M->x[t] > 0 ?
					    -e[u] : e[u]);
					if (!e[v]) {
						e[v] = want;
						queue[tail++] = v;
						flip |= want < 0;
					} else if (e[v] != want) {
						free(queue);
						free(e);
						return NULL;
					}
				}
			}
		}
	}
	free(queue);
	*balanced = 1;
	if (!flip) {
		/* already an M-matrix pattern (vertex Laplacians) */
		free(e);
		return NULL;
	}
	return e;
}

/*
 * The whole rows of E L E, E = *sign of hodge_amg_balance_signs (NULL:
 * none needed or none exists, *balanced says which), from L's lower
 * triangle: L + L^T - diag, row by row, cnt[i] entries in row i, for
 * the backends that take whole rows (hypre's IJ matrices, PETSc's AIJ).
 */
int
hodge_amg_rows(hodge_ctx *c, const hodge_csr *L, signed char **sign,
    int *balanced, int **cnt, int **cols, double **val)
{
	hodge_csr U;
	const signed char *e;
	int n = L->nrows, i;
	long t, nnz = 2 * L->p[n];

	*cnt = *cols = NULL;
	*val = NULL;
	if (hodge_csr_transpose(c, L, &U) < 0)
		return -1;
	e = *sign = hodge_amg_balance_signs(c, L, &U, balanced);
	if (!*sign && c->status != HODGE_OK)
		goto fail;
	*cnt = hodge_malloc(c, n + 1, sizeof **cnt);
	*cols = hodge_malloc(c, nnz + 1, sizeof **cols);
	*val = hodge_malloc(c, nnz + 1, sizeof **val);
	if (!*cnt || !*cols || !*val)
		goto fail;
	for (nnz = 0, i = 0; i < n; i++) {
		long k0 = nnz;
		for (t = L->p[i]; t < L->p[i + 1]; t++) {
			(*cols)[nnz] = L->j[t];
			(*val)[nnz++] = e ? L->x[t] * e[i] * e[L->j[t]] :
			    L->x[t];
		}
		for (t = U.p[i]; t < U.p[i + 1]; t++)
			if (U.j[t] != i) {
				(*cols)[nnz] = U.j[t];
				(*val)[nnz++] = e ? U.x[t] * e[i] * e[U.j[t]] :
				    U.x[t];
			}
		(*cnt)[i] = (int)(nnz - k0);
	}
	hodge_csr_free(&U);
	return 0;
fail:
	hodge_csr_free(&U);
	free(*sign);
	free(*cnt);
	free(*cols);
	free(*val);
	*sign = NULL;
	*cnt = *cols = NULL;
	*val = NULL;
	return -1;
}

#ifndef HODGE_HYPRE

int
hodge_amg_available(void)
{
	return 0;
}

hodge_amg *
hodge_amg_setup(hodge_ctx *c, const hodge_csr *A, double tol)
{
	hodge_fail(c, HODGE_EUSAGE, "the AMG solver is not built in (it "
	    "needs libhypre-dev; make HYPRE=0 was used)");
	return NULL;
}

int
hodge_amg_solve(hodge_ctx *c, hodge_amg *a, double *B, int m, double tol,
    long *iters)
{
	return hodge_fail(c, HODGE_EUSAGE, "the AMG solver is not built in");
}

int
hodge_amg_vcycle(hodge_ctx *c, hodge_amg *a, double *B, int m)
{
	return hodge_fail(c, HODGE_EUSAGE, "the AMG solver is not built in");
}

void
hodge_amg_free(hodge_amg *a)
{
}

#else

#include <mpi.h>
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <HYPRE_krylov.h>

struct hodge_amg {
	int n;
	double tol;
	signed char *sign;    /* E: the system solved is E L E (NULL: L) */
	int balanced;         /* E L E has no positive off-diagonal */
	HYPRE_IJMatrix ij;
	HYPRE_ParCSRMatrix A;
	HYPRE_IJVector bij, xij;
	HYPRE_ParVector b, x;
	HYPRE_Solver pcg, amg;
};

int
hodge_amg_available(void)
{
	return 1;
}

void
hodge_amg_free(hodge_amg *a)
{
	if (!a)
		return;
	if (a->pcg)
		HYPRE_ParCSRPCGDestroy(a->pcg);
	if (a->amg)
		HYPRE_BoomerAMGDestroy(a->amg);
	if (a->ij)
		HYPRE_IJMatrixDestroy(a->ij);
	if (a->bij)
		HYPRE_IJVectorDestroy(a->bij);
	if (a->xij)
		HYPRE_IJVectorDestroy(a->xij);
	free(a->sign);
	free(a);
}

hodge_amg *
hodge_amg_setup(hodge_ctx *c, const hodge_csr *L, double tol)
{
	hodge_amg *a;
	int n = L->nrows, i, *cnt = NULL, *rows = NULL, *cols = NULL;
	int balanced;
	double *val = NULL;

	if (hodge_mpi_once(c) < 0 || !(a = hodge_calloc(c, 1, sizeof *a)))
		return NULL;
	a->n = n;
	a->tol = tol;
	if (hodge_amg_rows(c, L, &a->sign, &balanced, &cnt, &cols,
	    &val) < 0)
		goto fail;
	a->balanced = balanced;
	if (!(rows = hodge_malloc(c, n + 1, sizeof *rows)))
		goto fail;
	for (i = 0; i < n; i++)
		rows[i] = i;
	HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &a->ij);
	HYPRE_IJMatrixSetObjectType(a->ij, HYPRE_PARCSR);
	HYPRE_IJMatrixInitialize(a->ij);
	HYPRE_IJMatrixSetValues(a->ij, n, cnt, rows, cols, val);
	HYPRE_IJMatrixAssemble(a->ij);
	HYPRE_IJMatrixGetObject(a->ij, (void **)&a->A);
	HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &a->bij);
	HYPRE_IJVectorSetObjectType(a->bij, HYPRE_PARCSR);
	HYPRE_IJVectorInitialize(a->bij);
	HYPRE_IJVectorAssemble(a->bij);
	HYPRE_IJVectorGetObject(a->bij, (void **)&a->b);
	HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &a->xij);
	HYPRE_IJVectorSetObjectType(a->xij, HYPRE_PARCSR);
	HYPRE_IJVectorInitialize(a->xij);
	HYPRE_IJVectorAssemble(a->xij);
	HYPRE_IJVectorGetObject(a->xij, (void **)&a->x);

	HYPRE_BoomerAMGCreate(&a->amg);
	HYPRE_BoomerAMGSetPrintLevel(a->amg, 0);
	HYPRE_BoomerAMGSetCoarsenType(a->amg, 10);	/* HMIS */
	HYPRE_BoomerAMGSetInterpType(a->amg, 6);	/* extended+i */
	HYPRE_BoomerAMGSetPMaxElmts(a->amg, 4);
	/* measured on the tet-graph Laplacian at 290K tets: threshold 0.5
	 * or no aggressive level cost more time for the same iterations */
	HYPRE_BoomerAMGSetAggNumLevels(a->amg, 1);
	HYPRE_BoomerAMGSetStrongThreshold(a->amg, 0.25);
	HYPRE_BoomerAMGSetRelaxType(a->amg, 8);	/* symmetric l1-GS */
	HYPRE_BoomerAMGSetNumSweeps(a->amg, 1);
	/* the coarsest level relaxed too, not solved by hypre's Gaussian
	 * elimination: the singular systems are not pinned, and a coarse
	 * matrix with a kernel eliminated took the Galerkin Neumann vertex
	 * Laplacian at 954K tets from 27 to 46 CG iterations (PETSc's
	 * BoomerAMG, set up so, showed it) */
	HYPRE_BoomerAMGSetCycleRelaxType(a->amg, 8, 3);
	HYPRE_BoomerAMGSetTol(a->amg, 0.0);
	HYPRE_BoomerAMGSetMaxIter(a->amg, 1);
	HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &a->pcg);
	HYPRE_PCGSetTol(a->pcg, tol);
	HYPRE_PCGSetMaxIter(a->pcg, 500);
	HYPRE_PCGSetTwoNorm(a->pcg, 1);
	HYPRE_PCGSetRelChange(a->pcg, 0);
	HYPRE_PCGSetPrintLevel(a->pcg, 0);
	HYPRE_PCGSetPrecond(a->pcg, (HYPRE_PtrToSolverFcn)HYPRE_BoomerAMGSolve,
	    (HYPRE_PtrToSolverFcn)HYPRE_BoomerAMGSetup, a->amg);
	if (HYPRE_ParCSRPCGSetup(a->pcg, a->A, a->b, a->x) != 0) {
		hodge_fail(c, HODGE_ENUM, "hypre: AMG setup failed");
		HYPRE_ClearAllErrors();
		goto fail;
	}
	free(cnt);
	free(rows);
	free(cols);
	free(val);
	return a;
fail:
	free(cnt);
	free(rows);
	free(cols);
	free(val);
	hodge_amg_free(a);
	return NULL;
}

/* The m columns of B in place: PCG to the setup's tolerance (*iters
 * its steps), or (iters NULL) one V-cycle from 0, a fixed symmetric
 * linear map (relaxation type 8 is symmetric) for MINRES. */
static int
run(hodge_ctx *c, hodge_amg *a, double *B, int m, long *iters)
{
	int j, i, n = a->n, *idx, it;
	double zero = 0;

	if (iters)
		*iters = 0;
	if (!(idx = hodge_malloc(c, n + 1, sizeof *idx)))
		return -1;
	for (i = 0; i < n; i++)
		idx[i] = i;
	for (j = 0; j < m; j++) {
		double *bj = B + (size_t)j * n;

		/* a zero column (one that refinement is done with) is its
		 * own solution */
		for (i = 0; i < n && bj[i] == 0; i++)
			;
		if (i == n)
			continue;
		if (a->sign)
			for (i = 0; i < n; i++)
				bj[i] *= a->sign[i];
		HYPRE_IJVectorInitialize(a->bij);
		HYPRE_IJVectorSetValues(a->bij, n, idx, bj);
		HYPRE_IJVectorAssemble(a->bij);
		HYPRE_IJVectorGetObject(a->bij, (void **)&a->b);
		HYPRE_ParVectorSetConstantValues(a->x, zero);
		if (iters) {
			HYPRE_ParCSRPCGSolve(a->pcg, a->A, a->b, a->x);
			HYPRE_PCGGetNumIterations(a->pcg, &it);
			*iters += it;
		} else
			HYPRE_BoomerAMGSolve(a->amg, a->A, a->b, a->x);
		HYPRE_ClearAllErrors();	/* not converged: refinement decides */
		HYPRE_IJVectorGetValues(a->xij, n, idx, bj);
		if (a->sign)
			for (i = 0; i < n; i++)
				bj[i] *= a->sign[i];
	}
	free(idx);
	return 0;
}

int
hodge_amg_solve(hodge_ctx *c, hodge_amg *a, double *B, int m, double tol,
    long *iters)
{
	if (tol > 0 && tol != a->tol) {
		HYPRE_PCGSetTol(a->pcg, tol);
		a->tol = tol;
	}
	return run(c, a, B, m, iters);
}

int
hodge_amg_vcycle(hodge_ctx *c, hodge_amg *a, double *B, int m)
{
	return run(c, a, B, m, NULL);
}

#endif
