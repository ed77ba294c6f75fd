/*
 * lu.c - sparse LU with pivoting (UMFPACK, long-integer interface) for
 * the symmetric indefinite saddle-point systems of the Galerkin 2-forms
 * (solve/saddle.c), kept behind hodge_lu so no other file sees UMFPACK.
 * UMFPACK prints nothing unless asked (Control[UMFPACK_PRL] = 0).
 */
#include <stdlib.h>
#include <string.h>

#include <umfpack.h>

#include "impl.h"

struct hodge_lu {
	long n;
	SuiteSparse_long *p, *i;  /* the matrix as UMFPACK reads it */
	double *x, *b;
	void *num;
	double control[UMFPACK_CONTROL];
};

static int
lu_fail(hodge_ctx *c, SuiteSparse_long st, const char *what)
{
	if (st == UMFPACK_ERROR_out_of_memory)
		return hodge_fail(c, HODGE_ENOMEM, "UMFPACK: out of memory in "
		    "the %s", what);
	if (st == UMFPACK_WARNING_singular_matrix)
		return hodge_fail(c, HODGE_ENUM, "UMFPACK: the matrix is "
		    "singular (%s)", what);
	return hodge_fail(c, HODGE_ENUM, "UMFPACK: the %s failed (status "
	    "%ld)", what, (long)st);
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
	free(f->b);
	free(f);
}

/* A is read as CSC, so UMFPACK holds A^T; the solves ask for its
 * transpose (UMFPACK_At), which is A. */
hodge_lu *
hodge_lu_factor(hodge_ctx *c, const hodge_csr *A)
{
	hodge_lu *f;
	void *sym = NULL;
	double info[UMFPACK_INFO];
	long n = A->nrows, nnz = A->p[A->nrows], k;
	SuiteSparse_long st;

	if (A->nrows != A->ncols) {
		hodge_fail(c, HODGE_EDATA, "matrix to factor is %d x %d, not "
		    "square", A->nrows, A->ncols);
		return NULL;
	}
	if (hodge_blas_reserve(c) < 0 || !(f = hodge_calloc(c, 1, sizeof *f)))
		return NULL;
	f->n = n;
	f->p = hodge_malloc(c, n + 1, sizeof *f->p);
	f->i = hodge_malloc(c, nnz + 1, sizeof *f->i);
	f->x = hodge_malloc(c, nnz + 1, sizeof *f->x);
	f->b = hodge_malloc(c, n + 1, sizeof *f->b);
	if (!f->p || !f->i || !f->x || !f->b)
		goto fail;
	for (k = 0; k <= n; k++)
		f->p[k] = A->p[k];
	for (k = 0; k < nnz; k++) {
		f->i[k] = A->j[k];
		f->x[k] = A->x[k];
	}
	umfpack_dl_defaults(f->control);
	f->control[UMFPACK_PRL] = 0;
	hodge_progress(c, "factor: %ld unknowns, LU", n);
	st = umfpack_dl_symbolic(n, n, f->p, f->i, f->x, &sym, f->control,
	    info);
	if (st != UMFPACK_OK) {
		lu_fail(c, st, "analysis");
		goto fail;
	}
	st = umfpack_dl_numeric(f->p, f->i, f->x, sym, &f->num, f->control,
	    info);
	umfpack_dl_free_symbolic(&sym);
	if (st != UMFPACK_OK) {
		lu_fail(c, st, "factorization");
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
	double info[UMFPACK_INFO];
	int j;

	/* no refinement inside: the caller refines on its own residual */
	f->control[UMFPACK_IRSTEP] = 0;
	for (j = 0; j < ncol; j++) {
		double *x = B + (size_t)j * f->n;
		SuiteSparse_long st;

		memcpy(f->b, x, f->n * sizeof *x);
		st = umfpack_dl_solve(UMFPACK_At, f->p, f->i, f->x, x, f->b,
		    f->num, f->control, info);
		if (st != UMFPACK_OK)
			return lu_fail(c, st, "solve");
	}
	return 0;
}
