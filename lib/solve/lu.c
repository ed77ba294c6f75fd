/*
 * lu.c - sparse LU with pivoting (UMFPACK, long-integer interface) of a
 * symmetric matrix given by its lower triangle, kept behind hodge_lu so
 * no other file sees UMFPACK.  The backend of symmetric indefinite
 * systems: the Laplacians of a signed circumcentric star with negative
 * entries, on which Cholesky has no pivot to stand on.
 *
 * UMFPACK prints only from its report functions, which are never
 * called here, and its print level is set to 0 as well: nothing reaches
 * stdout.  Its status is checked after every call; a singular or
 * numerically singular matrix (rcond, Info[UMFPACK_RCOND], below
 * HODGE_LU_RCOND) is an error naming the estimate.
 */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include <umfpack.h>

#include "impl.h"

/* Below this estimate (min |U_ii| / max |U_ii|) the pinned system is
 * taken as singular: a kernel larger than the pins remove. */
#define HODGE_LU_RCOND (1e3 * DBL_EPSILON)

struct hodge_lu {
	SuiteSparse_long n, *p, *i;  /* the whole matrix, CSC (= CSR) */
	double *x;
	void *num;
	double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
	double *y;                    /* one column of the solution */
};

static int
um_fail(hodge_ctx *c, int status, const char *what)
{
	if (status == UMFPACK_ERROR_out_of_memory)
		return hodge_fail(c, HODGE_ENOMEM, "out of memory in UMFPACK "
		    "(%s)", what);
	return hodge_fail(c, HODGE_ENUM, "UMFPACK: %s failed (status %d)",
	    what, status);
}

/* Both triangles from the lower one: the matrix is symmetric, so its
 * CSR arrays are its CSC arrays too. */
static int
full_copy(hodge_ctx *c, const hodge_csr *A, hodge_lu *f)
{
	long n = A->nrows, r, k;
	SuiteSparse_long *cnt;

	if (!(cnt = hodge_calloc(c, (size_t)n + 1, sizeof *cnt)))
		return -1;
	for (r = 0; r < n; r++)
		for (k = A->p[r]; k < A->p[r + 1]; k++) {
			if (A->j[k] < 0 || A->j[k] > r ||
			    (k > A->p[r] && A->j[k] <= A->j[k - 1])) {
				free(cnt);
				return hodge_fail(c, HODGE_EDATA, "matrix to "
				    "factor: row %ld is not a sorted "
				    "lower-triangle row", r + 1);
			}
			cnt[r]++;
			if (A->j[k] != r)
				cnt[A->j[k]]++;
		}
	f->p = hodge_malloc(c, (size_t)n + 1, sizeof *f->p);
	f->i = hodge_malloc(c, (size_t)(2 * A->p[n]) + 1, sizeof *f->i);
	f->x = hodge_malloc(c, (size_t)(2 * A->p[n]) + 1, sizeof *f->x);
	if (!f->p || !f->i || !f->x) {
		free(cnt);
		return -1;
	}
	f->p[0] = 0;
	for (r = 0; r < n; r++)
		f->p[r + 1] = f->p[r] + cnt[r];
	memcpy(cnt, f->p, (size_t)n * sizeof *cnt);
	/* rows in ascending order: row r's entries of columns below r come
	 * while sweeping the lower rows, then (r, c >= r) from the upper */
	for (r = 0; r < n; r++)
		for (k = A->p[r]; k < A->p[r + 1]; k++) {
			long col = A->j[k];
			f->i[cnt[col]] = r;
			f->x[cnt[col]++] = A->x[k];
			if (col != r) {
				f->i[cnt[r]] = col;
				f->x[cnt[r]++] = A->x[k];
			}
		}
	free(cnt);
	return 0;
}

hodge_lu *
hodge_lu_factor(hodge_ctx *c, const hodge_csr *A, double *rcond)
{
	hodge_lu *f;
	void *sym = NULL;
	int st;

	*rcond = 0;
	if (A->nrows != A->ncols) {
		hodge_fail(c, HODGE_EDATA, "matrix to factor is %d x %d, not "
		    "square", A->nrows, A->ncols);
		return NULL;
	}
	if (!(f = hodge_calloc(c, 1, sizeof *f)))
		return NULL;
	f->n = A->nrows;
	if (full_copy(c, A, f) < 0 ||
	    !(f->y = hodge_malloc(c, (size_t)f->n + 1, sizeof *f->y)))
		goto fail;
	umfpack_dl_defaults(f->control);
	f->control[UMFPACK_PRL] = 0;
	/* the pattern is symmetric: AMD on A + A', diagonal pivots
	 * preferred, as for a symmetric indefinite matrix */
	f->control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
	/* refinement is done outside, on the singular system */
	f->control[UMFPACK_IRSTEP] = 0;
	hodge_progress(c, "factor: %ld unknowns, LU (UMFPACK)", (long)f->n);
	st = umfpack_dl_symbolic(f->n, f->n, f->p, f->i, f->x, &sym,
	    f->control, f->info);
	if (st != UMFPACK_OK) {
		um_fail(c, st, "symbolic analysis");
		goto fail;
	}
	hodge_blas_lock();
	st = umfpack_dl_numeric(f->p, f->i, f->x, sym, &f->num, f->control,
	    f->info);
	hodge_blas_unlock();
	umfpack_dl_free_symbolic(&sym);
	*rcond = f->info[UMFPACK_RCOND];
	if (st == UMFPACK_WARNING_singular_matrix || (st == UMFPACK_OK &&
	    !(*rcond >= HODGE_LU_RCOND))) {
		/* the step names the system: "alpha", "H1t", ... */
		hodge_fail(c, HODGE_ENUM, "the %ld x %ld indefinite system%s%s "
		    "is singular in LU (UMFPACK rcond %.3g, below %.0e): its "
		    "kernel is larger than the Betti numbers say",
		    (long)f->n, (long)f->n, c->pstep[0] ? " of " : "",
		    c->pstep, *rcond, HODGE_LU_RCOND);
		goto fail;
	}
	if (st != UMFPACK_OK) {
		um_fail(c, st, "numeric factorization");
		goto fail;
	}
	return f;
fail:
	hodge_lu_free(f);
	return NULL;
}

int
hodge_lu_solve(hodge_ctx *c, hodge_lu *f, double *B, int ncol)
{
	int j, st;

	for (j = 0; j < ncol; j++) {
		double *b = B + (size_t)j * f->n;
		hodge_blas_lock();
		st = umfpack_dl_solve(UMFPACK_A, f->p, f->i, f->x, f->y, b,
		    f->num, f->control, f->info);
		hodge_blas_unlock();
		if (st != UMFPACK_OK)
			return um_fail(c, st, "solve");
		memcpy(b, f->y, (size_t)f->n * sizeof *b);
	}
	return 0;
}

void
hodge_lu_free(hodge_lu *f)
{
	if (!f)
		return;
	if (f->num)
		umfpack_dl_free_numeric(&f->num);
	free(f->p);
	free(f->i);
	free(f->x);
	free(f->y);
	free(f);
}
