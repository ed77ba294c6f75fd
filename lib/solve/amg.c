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
hodge_amg_setup(hodge_ctx *c, const hodge_csr *A, double tol,
    const hodge_auxspace *aux)
{
	hodge_fail(c, HODGE_EUSAGE, "the AMG solver is not built in (it "
	    "needs libhypre-dev; make HYPRE=0 was used)");
	return NULL;
}

int
hodge_amg_solve(hodge_ctx *c, hodge_amg *a, double *B, int m, double tol,
    long *iters, long *blocked)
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
	int kind;             /* the preconditioner: 0 BoomerAMG, 1 AMS,
	                       * 2 ADS (hodge_auxspace's k) */
	double tol;
	signed char *sign;    /* E: the system solved is E L E (NULL: L) */
	int balanced;         /* E L E has no positive off-diagonal */
	HYPRE_IJMatrix ij;
	HYPRE_ParCSRMatrix A;
	HYPRE_IJVector bij, xij;
	HYPRE_ParVector b, x;
	/* AMS, ADS: the discrete gradient and curl, the coordinates */
	HYPRE_IJMatrix gij, cij;
	HYPRE_IJVector xyz[3];
	HYPRE_Solver pcg, amg;
	/* BoomerAMG's hierarchy for blocks of columns (made at the first
	 * solve of enough columns; noblk: it cannot be) */
	hodge_amgblock *blk;
	int noblk;
};

int
hodge_amg_available(void)
{
	return 1;
}

void
hodge_amg_free(hodge_amg *a)
{
	int i;

	if (!a)
		return;
	hodge_amgblock_free(a->blk);
	if (a->pcg)
		HYPRE_ParCSRPCGDestroy(a->pcg);
	if (a->amg)
		(a->kind == 1 ? HYPRE_AMSDestroy : a->kind == 2 ?
		    HYPRE_ADSDestroy : HYPRE_BoomerAMGDestroy)(a->amg);
	for (i = 0; i < 3; i++)
		if (a->xyz[i])
			HYPRE_IJVectorDestroy(a->xyz[i]);
	if (a->gij)
		HYPRE_IJMatrixDestroy(a->gij);
	if (a->cij)
		HYPRE_IJMatrixDestroy(a->cij);
	if (a->ij)
		HYPRE_IJMatrixDestroy(a->ij);
	if (a->bij)
		HYPRE_IJVectorDestroy(a->bij);
	if (a->xij)
		HYPRE_IJVectorDestroy(a->xij);
	free(a->sign);
	free(a);
}

/* A hypre matrix of n rows and ncols columns: cnt[i] entries in row i,
 * their columns and values one row after the other. */
static int
ij_rows(hodge_ctx *c, int n, int ncols, int *cnt, int *cols, double *val,
    HYPRE_IJMatrix *ij)
{
	int i, *rows = hodge_malloc(c, n + 1, sizeof *rows);

	if (!rows)
		return -1;
	for (i = 0; i < n; i++)
		rows[i] = i;
	HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, ncols - 1, ij);
	HYPRE_IJMatrixSetObjectType(*ij, HYPRE_PARCSR);
	HYPRE_IJMatrixInitialize(*ij);
	HYPRE_IJMatrixSetValues(*ij, n, cnt, rows, cols, val);
	HYPRE_IJMatrixAssemble(*ij);
	free(rows);
	return 0;
}

/* A hypre matrix of the general CSR M, row i times sign[i] (NULL: 1),
 * for AMS's and ADS's discrete gradient and curl. */
static int
ij_matrix(hodge_ctx *c, const hodge_csr *M, const signed char *sign,
    HYPRE_IJMatrix *ij)
{
	int n = M->nrows, i, *cnt, rc = -1;
	long t, nnz = M->p[n];
	double *val;

	cnt = hodge_malloc(c, n + 1, sizeof *cnt);
	val = hodge_malloc(c, nnz + 1, sizeof *val);
	if (cnt && val) {
		for (i = 0; i < n; i++) {
			cnt[i] = (int)(M->p[i + 1] - M->p[i]);
			for (t = M->p[i]; t < M->p[i + 1]; t++)
				val[t] = sign ? sign[i] * M->x[t] : M->x[t];
		}
		rc = ij_rows(c, n, M->ncols, cnt, M->j, val, ij);
	}
	free(cnt);
	free(val);
	return rc;
}

/* A hypre vector of n values x[i * stride] (x NULL: zeros). */
static HYPRE_ParVector
ij_vector(hodge_ctx *c, int n, const double *x, int stride,
    HYPRE_IJVector *ij)
{
	HYPRE_ParVector v;
	int *idx = NULL, i;
	double *val = NULL;

	HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, ij);
	HYPRE_IJVectorSetObjectType(*ij, HYPRE_PARCSR);
	HYPRE_IJVectorInitialize(*ij);
	if (x) {
		idx = hodge_malloc(c, n + 1, sizeof *idx);
		val = hodge_malloc(c, n + 1, sizeof *val);
		if (!idx || !val) {
			free(idx);
			free(val);
			return NULL;
		}
		for (i = 0; i < n; i++) {
			idx[i] = i;
			val[i] = x[(size_t)i * stride];
		}
		HYPRE_IJVectorSetValues(*ij, n, idx, val);
		free(idx);
		free(val);
	}
	HYPRE_IJVectorAssemble(*ij);
	HYPRE_IJVectorGetObject(*ij, (void **)&v);
	return v;
}

/* BoomerAMG as the solves of the scalar Laplacians want it. */
static void
boomer(HYPRE_Solver *amg)
{
	HYPRE_BoomerAMGCreate(amg);
	HYPRE_BoomerAMGSetPrintLevel(*amg, 0);
	HYPRE_BoomerAMGSetCoarsenType(*amg, 10);	/* HMIS */
	HYPRE_BoomerAMGSetInterpType(*amg, 6);	/* extended+i */
	HYPRE_BoomerAMGSetPMaxElmts(*amg, 4);
	/* measured on the tet-graph Laplacian at 290K tets: threshold 0.5
	 * or no aggressive level cost more time for the same iterations */
	HYPRE_BoomerAMGSetAggNumLevels(*amg, 1);
	HYPRE_BoomerAMGSetStrongThreshold(*amg, 0.25);
	/* V(1,1) with one l1-Gauss-Seidel sweep forward down and one
	 * backward up (13, 14: a symmetric cycle, as CG and MINRES need).
	 * One symmetric sweep (8) each way took 11% fewer iterations but
	 * twice the smoothing: the Galerkin vertex Laplacians' solves of a
	 * 1-form split at 743K tets (Gmsh) 0.43-0.49 s against 0.53-0.62 s
	 * (split 3.3 s against 3.5-4.2 s), the 2-form's MINRES at 23K tets
	 * 187 steps against 168 and the split 0.85 s against 0.92 s. */
	HYPRE_BoomerAMGSetRelaxType(*amg, 8);
	HYPRE_BoomerAMGSetNumSweeps(*amg, 1);
	HYPRE_BoomerAMGSetCycleRelaxType(*amg, 13, 1);
	HYPRE_BoomerAMGSetCycleRelaxType(*amg, 14, 2);
	/* the coarsest level relaxed too (symmetric l1-GS), not solved by
	 * hypre's Gaussian elimination: the singular systems are not
	 * pinned, and a coarse matrix with a kernel eliminated took the
	 * Galerkin Neumann vertex Laplacian at 954K tets from 27 to 46 CG
	 * iterations (PETSc's BoomerAMG, set up so, showed it) */
	HYPRE_BoomerAMGSetCycleRelaxType(*amg, 8, 3);
	HYPRE_BoomerAMGSetTol(*amg, 0.0);
	HYPRE_BoomerAMGSetMaxIter(*amg, 1);
}

/*
 * AMS (aux->k = 1) or ADS (2): hypre's auxiliary-space preconditioners,
 * one cycle.  They are made for curl-curl (div-div) plus a mass term;
 * the Hodge Laplacians have grad-div (curl-curl) in its place, and still
 * converge in a number of iterations that stays flat with the mesh,
 * where BoomerAMG's grows.  Measured (PCG to 1e-10, Galerkin star,
 * genmesh -H): L_{2,t} at 23K tets (48K faces) 23 iterations against
 * BoomerAMG's 100, at 100K (204K) 25 against 150, 7.1 s against 13.6 s
 * with setup; L_{1,n} at 100K (109K edges) 35 against 78, 7.3 s
 * against 9.9 s.  Cycle 13 (subspaces first and last) and BoomerAMG's
 * own settings for the subspaces were the best of those tried.
 */
static int
auxiliary(hodge_ctx *c, hodge_amg *a, const hodge_auxspace *aux)
{
	HYPRE_ParCSRMatrix G, C = NULL;
	HYPRE_ParVector x[3];
	int i, nv = aux->G.ncols;

	/* E L E's unknowns are E's: so are the rows of G (edges) or C */
	if (ij_matrix(c, &aux->G, aux->k == 1 ? a->sign : NULL, &a->gij) < 0 ||
	    (aux->k == 2 && ij_matrix(c, &aux->C, a->sign, &a->cij) < 0))
		return -1;
	HYPRE_IJMatrixGetObject(a->gij, (void **)&G);
	if (a->cij)
		HYPRE_IJMatrixGetObject(a->cij, (void **)&C);
	for (i = 0; i < 3; i++)
		if (!(x[i] = ij_vector(c, nv, aux->xyz + i, 3, &a->xyz[i])))
			return -1;
	a->kind = aux->k;
	if (aux->k == 1) {
		HYPRE_AMSCreate(&a->amg);
		HYPRE_AMSSetDimension(a->amg, 3);
		HYPRE_AMSSetDiscreteGradient(a->amg, G);
		HYPRE_AMSSetCoordinateVectors(a->amg, x[0], x[1], x[2]);
		HYPRE_AMSSetMaxIter(a->amg, 1);
		HYPRE_AMSSetTol(a->amg, 0.0);
		HYPRE_AMSSetCycleType(a->amg, 13);
		HYPRE_AMSSetPrintLevel(a->amg, 0);
		/* l1-scaled symmetric Gauss-Seidel */
		HYPRE_AMSSetSmoothingOptions(a->amg, 2, 1, 1.0, 1.0);
		HYPRE_AMSSetAlphaAMGOptions(a->amg, 10, 1, 8, 0.25, 6, 4);
		HYPRE_AMSSetBetaAMGOptions(a->amg, 10, 1, 8, 0.25, 6, 4);
		HYPRE_PCGSetPrecond(a->pcg, (HYPRE_PtrToSolverFcn)HYPRE_AMSSolve,
		    (HYPRE_PtrToSolverFcn)HYPRE_AMSSetup, a->amg);
	} else {
		HYPRE_ADSCreate(&a->amg);
		HYPRE_ADSSetDiscreteCurl(a->amg, C);
		HYPRE_ADSSetDiscreteGradient(a->amg, G);
		HYPRE_ADSSetCoordinateVectors(a->amg, x[0], x[1], x[2]);
		HYPRE_ADSSetMaxIter(a->amg, 1);
		HYPRE_ADSSetTol(a->amg, 0.0);
		HYPRE_ADSSetCycleType(a->amg, 13);
		HYPRE_ADSSetPrintLevel(a->amg, 0);
		HYPRE_ADSSetSmoothingOptions(a->amg, 2, 1, 1.0, 1.0);
		HYPRE_ADSSetAMSOptions(a->amg, 14, 10, 1, 8, 0.25, 6, 4);
		HYPRE_ADSSetAMGOptions(a->amg, 10, 1, 8, 0.25, 6, 4);
		HYPRE_PCGSetPrecond(a->pcg, (HYPRE_PtrToSolverFcn)HYPRE_ADSSolve,
		    (HYPRE_PtrToSolverFcn)HYPRE_ADSSetup, a->amg);
	}
	return 0;
}

hodge_amg *
hodge_amg_setup(hodge_ctx *c, const hodge_csr *L, double tol,
    const hodge_auxspace *aux)
{
	hodge_amg *a;
	int n = L->nrows, *cnt = NULL, *cols = NULL;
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
	if (ij_rows(c, n, n, cnt, cols, val, &a->ij) < 0)
		goto fail;
	HYPRE_IJMatrixGetObject(a->ij, (void **)&a->A);
	if (!(a->b = ij_vector(c, n, NULL, 1, &a->bij)) ||
	    !(a->x = ij_vector(c, n, NULL, 1, &a->xij)))
		goto fail;

	HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &a->pcg);
	HYPRE_PCGSetTol(a->pcg, tol);
	HYPRE_PCGSetMaxIter(a->pcg, 500);
	HYPRE_PCGSetTwoNorm(a->pcg, 1);
	HYPRE_PCGSetRelChange(a->pcg, 0);
	HYPRE_PCGSetPrintLevel(a->pcg, 0);
	if (aux && aux->k) {
		if (auxiliary(c, a, aux) < 0)
			goto fail;
	} else {
		boomer(&a->amg);
		HYPRE_PCGSetPrecond(a->pcg,
		    (HYPRE_PtrToSolverFcn)HYPRE_BoomerAMGSolve,
		    (HYPRE_PtrToSolverFcn)HYPRE_BoomerAMGSetup, a->amg);
	}
	/* hypre's error flag is one global (hypre__global_error), which the
	 * other chain's thread (stage/chains.c) sets when a solve stops
	 * short of its tolerance (HYPRE_ERROR_CONV, which refinement
	 * handles) and clears after it: only the other bits are a setup's
	 * failure.  A failure cleared by the other thread is caught by the
	 * true residual after the solve. */
	if ((HYPRE_ParCSRPCGSetup(a->pcg, a->A, a->b, a->x) &
	    ~HYPRE_ERROR_CONV) != 0) {
		hodge_fail(c, HODGE_ENUM, "hypre: %s setup failed",
		    a->kind == 1 ? "AMS" : a->kind == 2 ? "ADS" : "AMG");
		HYPRE_ClearAllErrors();
		goto fail;
	}
	free(cnt);
	free(cols);
	free(val);
	return a;
fail:
	free(cnt);
	free(cols);
	free(val);
	hodge_amg_free(a);
	return NULL;
}

/* Columns from which PCG runs on blocks of HODGE_AMG_BLOCK
 * (solve/amgblock.c): on the vertex Laplacian at 954K tets a block of 8
 * took 0.65-0.71 s against 1.67 s for 8 of hypre's solves (0.21 s a
 * column).  Fewer than 8 are padded to 8 and cost as much: worth it
 * from 4 columns, not for 3 or fewer. */
#define HODGE_AMG_BLOCK_FROM 4

/* Flip the k columns col[] of B by E (a->sign). */
static void
flip(const hodge_amg *a, double *B, const int *col, int k)
{
	int q, i;

	for (q = 0; a->sign && q < k; q++)
		for (i = 0; i < a->n; i++)
			B[(size_t)col[q] * a->n + i] *= a->sign[i];
}

/* The m columns of B in place: PCG to the setup's tolerance (*iters
 * its steps, *blocked += the columns solved in blocks), or (iters
 * NULL) one V-cycle from 0, a fixed symmetric linear map (boomer()'s
 * cycle is symmetric) for MINRES. */
static int
run(hodge_ctx *c, hodge_amg *a, double *B, int m, long *iters, long *blocked)
{
	int j, i, n = a->n, *idx, *col, nc = 0, done = 0, it;
	double zero = 0;

	if (iters)
		*iters = 0;
	idx = hodge_malloc(c, n + 1, sizeof *idx);
	col = hodge_malloc(c, m + 1, sizeof *col);
	if (!idx || !col) {
		free(idx);
		free(col);
		return -1;
	}
	for (i = 0; i < n; i++)
		idx[i] = i;
	/* a zero column (one that refinement is done with) is its own
	 * solution */
	for (j = 0; j < m; j++) {
		const double *bj = B + (size_t)j * n;
		for (i = 0; i < n && bj[i] == 0; i++)
			;
		if (i < n)
			col[nc++] = j;
	}
	if (iters && a->kind == 0 && nc >= HODGE_AMG_BLOCK_FROM && !a->noblk &&
	    !a->blk && !(a->blk = hodge_amgblock_make(c, a->amg))) {
		if (c->status != HODGE_OK)
			goto fail;
		a->noblk = 1;
	}
	while (a->blk && iters && nc - done >= HODGE_AMG_BLOCK_FROM) {
		int k = nc - done < HODGE_AMG_BLOCK ? nc - done :
		    HODGE_AMG_BLOCK;
		flip(a, B, col + done, k);
		if (hodge_amgblock_pcg(c, a->blk, B, n, col + done, k, a->tol,
		    500, iters) < 0)
			goto fail;
		flip(a, B, col + done, k);
		done += k;
		if (blocked)
			*blocked += k;
	}
	for (; done < nc; done++) {
		double *bj = B + (size_t)col[done] * n;

		flip(a, B, col + done, 1);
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
			(a->kind == 1 ? HYPRE_AMSSolve : a->kind == 2 ?
			    HYPRE_ADSSolve : HYPRE_BoomerAMGSolve)(a->amg,
			    a->A, a->b, a->x);
		HYPRE_ClearAllErrors();	/* not converged: refinement decides */
		HYPRE_IJVectorGetValues(a->xij, n, idx, bj);
		flip(a, B, col + done, 1);
	}
	free(idx);
	free(col);
	return 0;
fail:
	free(idx);
	free(col);
	return -1;
}

int
hodge_amg_solve(hodge_ctx *c, hodge_amg *a, double *B, int m, double tol,
    long *iters, long *blocked)
{
	if (tol > 0 && tol != a->tol) {
		HYPRE_PCGSetTol(a->pcg, tol);
		a->tol = tol;
	}
	return run(c, a, B, m, iters, blocked);
}

int
hodge_amg_vcycle(hodge_ctx *c, hodge_amg *a, double *B, int m)
{
	return run(c, a, B, m, NULL, NULL);
}

#endif
