/*
 * amg.c - BoomerAMG-preconditioned conjugate gradients (hypre), one MPI
 * rank, behind hodge_amg so no other file sees hypre or MPI.  Built only
 * with HYPRE=1 (make HYPRE=1: Debian libhypre-dev and Open MPI); without
 * it hodge_amg_available() is 0 and the rest are stubs.
 */
#include <stdlib.h>
#include <string.h>

#include "impl.h"

#ifndef HODGE_HYPRE

int
hodge_amg_available(void)
{
	return 0;
}

hodge_amg *
hodge_amg_setup(hodge_ctx *c, const hodge_csr *A, double tol)
{
	hodge_fail(c, HODGE_EUSAGE, "the AMG solver is not built in (make "
	    "HYPRE=1)");
	return NULL;
}

int
hodge_amg_solve(hodge_ctx *c, hodge_amg *a, double *B, int m, long *iters)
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

/* MPI once per process, a single rank; finalized at exit. */
static void
fin(void)
{
	int f = 0;

	MPI_Finalized(&f);
	if (!f)
		MPI_Finalize();
}

static int
mpi_once(hodge_ctx *c)
{
	int ok = 0;

	MPI_Initialized(&ok);
	if (ok)
		return 0;
	if (MPI_Init(NULL, NULL) != MPI_SUCCESS)
		return hodge_fail(c, HODGE_ENUM, "MPI_Init failed");
	atexit(fin);
	return 0;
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
	free(a);
}

hodge_amg *
hodge_amg_setup(hodge_ctx *c, const hodge_csr *L, double tol)
{
	hodge_amg *a;
	hodge_csr U;
	int n = L->nrows, i, *cnt = NULL, *rows = NULL, *cols = NULL;
	double *val = NULL;
	long t, nnz;

	if (mpi_once(c) < 0 || !(a = hodge_calloc(c, 1, sizeof *a)))
		return NULL;
	a->n = n;
	a->tol = tol;
	/* the full matrix from its lower triangle: L + L^T - diag */
	if (hodge_csr_transpose(c, L, &U) < 0) {
		free(a);
		return NULL;
	}
	nnz = 2 * L->p[n];
	cnt = hodge_malloc(c, n + 1, sizeof *cnt);
	rows = hodge_malloc(c, n + 1, sizeof *rows);
	cols = hodge_malloc(c, nnz + 1, sizeof *cols);
	val = hodge_malloc(c, nnz + 1, sizeof *val);
	if (!cnt || !rows || !cols || !val)
		goto fail;
	for (nnz = 0, i = 0; i < n; i++) {
		long k0 = nnz;
		rows[i] = i;
		for (t = L->p[i]; t < L->p[i + 1]; t++) {
			cols[nnz] = L->j[t];
			val[nnz++] = L->x[t];
		}
		for (t = U.p[i]; t < U.p[i + 1]; t++)
			if (U.j[t] != i) {
				cols[nnz] = U.j[t];
				val[nnz++] = U.x[t];
			}
		cnt[i] = (int)(nnz - k0);
	}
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
	HYPRE_BoomerAMGSetAggNumLevels(a->amg, 1);
	HYPRE_BoomerAMGSetStrongThreshold(a->amg, 0.25);
	HYPRE_BoomerAMGSetRelaxType(a->amg, 8);	/* symmetric l1-GS */
	HYPRE_BoomerAMGSetNumSweeps(a->amg, 1);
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
	hodge_csr_free(&U);
	return a;
fail:
	free(cnt);
	free(rows);
	free(cols);
	free(val);
	hodge_csr_free(&U);
	hodge_amg_free(a);
	return NULL;
}

int
hodge_amg_solve(hodge_ctx *c, hodge_amg *a, double *B, int m, long *iters)
{
	int j, i, n = a->n, *idx, it;
	double zero = 0;

	*iters = 0;
	if (!(idx = hodge_malloc(c, n + 1, sizeof *idx)))
		return -1;
	for (i = 0; i < n; i++)
		idx[i] = i;
	for (j = 0; j < m; j++) {
		double *bj = B + (size_t)j * n;
		HYPRE_IJVectorInitialize(a->bij);
		HYPRE_IJVectorSetValues(a->bij, n, idx, bj);
		HYPRE_IJVectorAssemble(a->bij);
		HYPRE_IJVectorGetObject(a->bij, (void **)&a->b);
		HYPRE_ParVectorSetConstantValues(a->x, zero);
		HYPRE_ParCSRPCGSolve(a->pcg, a->A, a->b, a->x);
		HYPRE_PCGGetNumIterations(a->pcg, &it);
		*iters += it;
		HYPRE_ClearAllErrors();	/* not converged: refinement decides */
		HYPRE_IJVectorGetValues(a->xij, n, idx, bj);
	}
	free(idx);
	return 0;
}

#endif
