/*
 * factor.c - sparse Cholesky factorizations with CHOLMOD (long-integer
 * interface), kept behind hodge_factor so no other file sees CHOLMOD.
 *
 * CHOLMOD reports to stdout by default, which would corrupt a stream on
 * a pipe: printing is switched off, its error handler writes into the
 * hodge_ctx of the call in progress, and CHOLMOD's status is checked
 * after every call as well.
 */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <cholmod.h>

#include "impl.h"

struct hodge_factor {
	cholmod_common cm;      /* one per factor: settings and workspace */
	cholmod_factor *L;
	cholmod_dense *X, *Y, *E; /* cholmod_l_solve2 workspace, reused */
	long n;
};

/* The error handler has no user pointer: the context of the CHOLMOD call
 * in progress on this thread. */
static _Thread_local hodge_ctx *cm_ctx;

static int
cm_printf(const char *fmt, ...)
{
	va_list ap;
	int r;

	va_start(ap, fmt);
	r = vfprintf(stderr, fmt, ap);
	va_end(ap);
	return r;
}

static int
cm_code(int status)
{
	if (status == CHOLMOD_OUT_OF_MEMORY || status == CHOLMOD_TOO_LARGE)
		return HODGE_ENOMEM;
	return HODGE_ENUM;
}

static void
cm_error(int status, const char *file, int line, const char *msg)
{
	/* warnings (status > 0) are not errors; a matrix that is not
	 * positive definite is reported by the caller, with its pivot */
	if (!cm_ctx || status >= 0)
		return;
	if (status == CHOLMOD_OUT_OF_MEMORY)
		hodge_fail(cm_ctx, HODGE_ENOMEM, "out of memory in CHOLMOD");
	else if (status == CHOLMOD_TOO_LARGE)
		hodge_fail(cm_ctx, HODGE_ENOMEM, "CHOLMOD: %s", msg);
	else
		hodge_fail(cm_ctx, HODGE_ENUM, "CHOLMOD: %s (%s line %d)", msg,
		    file, line);
}

/* After a CHOLMOD call: fail if it failed, in case the handler did not
 * get to say so. */
static int
cm_check(hodge_ctx *c, const cholmod_common *cm, const char *what)
{
	if (cm->status >= CHOLMOD_OK)
		return 0;
	return hodge_fail(c, cm_code(cm->status), "CHOLMOD: %s failed "
	    "(status %d)", what, cm->status);
}

static void
cm_setup(cholmod_common *cm)
{
	cholmod_l_start(cm);
	cm->print = 0;
	cm->error_handler = cm_error;
	/*
	 * Supernodal always: a simplicial factorization is LDL', which
	 * goes through an indefinite matrix without a word, and then
	 * NOT_POSDEF could not be trusted.
	 */
	cm->supernodal = CHOLMOD_SUPERNODAL;
	/* SuiteSparse 5 prints through one process-wide pointer, printf by
	 * default: send it to stderr, unless someone chose otherwise. */
	if (SuiteSparse_config.printf_func == printf)
		SuiteSparse_config.printf_func = cm_printf;
}

/*
 * The CSR lower triangle of A read as CSC is the upper triangle
 * (stype +1) with the same arrays; the copy adds shift*d[i] to the
 * diagonal, inserting the entry in rows that have none.
 */
static cholmod_sparse *
upper_copy(hodge_ctx *c, cholmod_common *cm, const hodge_csr *A,
    double shift, const double *d)
{
	cholmod_sparse *S;
	SuiteSparse_long *Sp, *Si;
	double *Sx;
	long n = A->nrows, nnz = A->p[A->nrows], k, q = 0;
	long i;

	for (i = 0; i < n; i++) {
		long lo = A->p[i], hi = A->p[i + 1];
		for (k = lo; k < hi; k++)
			if (A->j[k] < 0 || A->j[k] > i ||
			    (k > lo && A->j[k] <= A->j[k - 1])) {
				hodge_fail(c, HODGE_EDATA, "matrix to factor: "
				    "row %ld is not a sorted lower-triangle "
				    "row", i + 1);
				return NULL;
			}
		if (d && (hi == lo || A->j[hi - 1] != i))
			nnz++;
	}
	S = cholmod_l_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, cm);
	if (!S) {
		cm_check(c, cm, "allocate");
		return NULL;
	}
	Sp = S->p;
	Si = S->i;
	Sx = S->x;
	for (i = 0; i < n; i++) {
		Sp[i] = q;
		for (k = A->p[i]; k < A->p[i + 1]; k++) {
			Si[q] = A->j[k];
			Sx[q++] = A->x[k];
		}
		if (!d)
			continue;
		/* sorted, so the diagonal is the last entry if present */
		if (q == Sp[i] || Si[q - 1] != i) {
			Si[q] = i;
			Sx[q++] = 0;
		}
		Sx[q - 1] += shift * d[i];
	}
	Sp[n] = q;
	return S;
}

/*
 * The numeric factorization's memory, from the analysis, against the
 * memory limits: the values of L (xsize of a supernodal factor,
 * lnz of a simplicial one) and the update matrix of the largest
 * supernode (maxcsize); CHOLMOD's smaller workspaces are left out.
 * A clear message now, rather than CHOLMOD's bare "out of memory"
 * after the time spent.
 */
static int
fits(hodge_ctx *c, const hodge_factor *f)
{
	const cholmod_factor *L = f->L;
	const char *lim = "";
	double need, left = hodge_mem_left(&lim);

	if (left < 0)
		return 0;
	if (L->is_super)
		need = ((double)L->xsize + (double)L->maxcsize) * sizeof(double);
	else
		need = f->cm.lnz * (sizeof(double) + sizeof(SuiteSparse_long));
	if (need <= left)
		return 0;
	return hodge_fail(c, HODGE_ENOMEM, "out of memory: the Cholesky factor "
	    "of a %ld x %ld matrix needs %.0f MiB (%.4g nonzeros), %s leaves "
	    "%.0f MiB", f->n, f->n, need / 1048576, f->cm.lnz, lim,
	    left / 1048576);
}

hodge_factor *
hodge_factor_chol(hodge_ctx *c, const hodge_csr *A, double shift,
    const double *d)
{
	hodge_factor *f;
	cholmod_sparse *S = NULL;
	hodge_ctx *saved = cm_ctx;

	if (A->nrows != A->ncols) {
		hodge_fail(c, HODGE_EDATA, "matrix to factor is %d x %d, not "
		    "square", A->nrows, A->ncols);
		return NULL;
	}
	if (hodge_blas_reserve(c) < 0 || !(f = hodge_calloc(c, 1, sizeof *f)))
		return NULL;
	f->n = A->nrows;
	cm_ctx = c;
	cm_setup(&f->cm);
	if (!(S = upper_copy(c, &f->cm, A, shift, d)))
		goto fail;
	hodge_progress(c, "factor: %ld unknowns, ordering", f->n);
	if (!(f->L = cholmod_l_analyze(S, &f->cm))) {
		cm_check(c, &f->cm, "analyze");
		goto fail;
	}
	if (cm_check(c, &f->cm, "analyze") < 0 || fits(c, f) < 0)
		goto fail;
	hodge_progress(c, "factor: %ld unknowns, %.3g million entries", f->n,
	    f->cm.lnz / 1e6);
	hodge_blas_lock();
	cholmod_l_factorize(S, f->L, &f->cm);
	hodge_blas_unlock();
	if (f->cm.status == CHOLMOD_NOT_POSDEF && (long)f->L->minor < f->n) {
		/* minor counts in CHOLMOD's fill-reducing order */
		hodge_fail(c, HODGE_ENUM, "matrix is not positive definite "
		    "(pivot %ld of %ld failed)", (long)f->L->minor + 1, f->n);
		goto fail;
	}
	if (cm_check(c, &f->cm, "factorize") < 0)
		goto fail;
	cholmod_l_free_sparse(&S, &f->cm);
	cm_ctx = saved;
	return f;
fail:
	cholmod_l_free_sparse(&S, &f->cm);
	cm_ctx = saved;
	hodge_factor_free(f);
	return NULL;
}

int
hodge_factor_solve(hodge_ctx *c, hodge_factor *f, double *B, int ncol)
{
	cholmod_dense b;
	hodge_ctx *saved = cm_ctx;
	int ok;

	if (f->n == 0 || ncol <= 0)
		return 0;
	/* a wrapper, not a copy: CHOLMOD only reads B */
	memset(&b, 0, sizeof b);
	b.nrow = f->n;
	b.ncol = ncol;
	b.nzmax = f->n * (size_t)ncol;
	b.d = f->n;
	b.x = B;
	b.xtype = CHOLMOD_REAL;
	b.dtype = CHOLMOD_DOUBLE;
	cm_ctx = c;
	hodge_blas_lock();
	ok = cholmod_l_solve2(CHOLMOD_A, f->L, &b, NULL, &f->X, NULL, &f->Y,
	    &f->E, &f->cm);
	hodge_blas_unlock();
	cm_ctx = saved;
	if (cm_check(c, &f->cm, "solve") < 0)
		return -1;
	if (!ok)
		return hodge_fail(c, HODGE_ENUM, "CHOLMOD: solve failed");
	memcpy(B, f->X->x, f->n * (size_t)ncol * sizeof *B);
	return 0;
}

void
hodge_factor_free(hodge_factor *f)
{
	if (!f)
		return;
	cholmod_l_free_factor(&f->L, &f->cm);
	cholmod_l_free_dense(&f->X, &f->cm);
	cholmod_l_free_dense(&f->Y, &f->cm);
	cholmod_l_free_dense(&f->E, &f->cm);
	cholmod_l_finish(&f->cm);
	free(f);
}
