/*
 * eig.c - a few eigenpairs of A x = lambda M x, M = diag(m) or a sparse
 * symmetric positive definite M (the Galerkin S_k), nearest a shift sigma: ARPACK (dsaupd/dseupd through arpack-ng's C binding) in
 * shift-invert mode over a CHOLMOD factor, or LAPACK's dsygv when the
 * problem is too small for a Krylov method.
 *
 * Shift convention: the factor is of A - sigma M, taken as
 * hodge_factor_chol(c, A, -sigma, m), i.e. A + (-sigma) diag(m).  A is
 * semidefinite (Laplacians have the harmonic forms as null space), so
 * sigma must be < 0 for A - sigma M to be definite: with sigma = 0 on a
 * singular A the Cholesky either fails or, through rounding, yields a
 * near-singular factor and ARPACK returns NaNs.  A small negative sigma
 * still finds the zero eigenvalues first, as they are nearest to it.
 */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <arpack.h>

#include "impl.h"

/* ARPACK keeps its iteration state in SAVE variables: one run at a time
 * per process. */
static pthread_mutex_t arpack_lock = PTHREAD_MUTEX_INITIALIZER;

static int
check_args(hodge_ctx *c, const hodge_csr *A, const hodge_wt *W, int nev,
    double sigma)
{
	int i, n = A->nrows;
	long q;

	if (A->nrows != A->ncols)
		return hodge_fail(c, HODGE_EDATA, "eigenproblem: matrix is "
		    "%d x %d, not square", A->nrows, A->ncols);
	if (nev < 1 || nev > n)
		return hodge_fail(c, HODGE_EDATA, "eigenproblem: cannot "
		    "compute %d eigenpairs of a %d x %d matrix", nev, n, n);
	if (!isfinite(sigma))
		return hodge_fail(c, HODGE_EDATA, "eigenproblem: shift is "
		    "not finite");
	if (W->n != n)
		return hodge_fail(c, HODGE_EDATA, "eigenproblem: mass of order "
		    "%d for a matrix of order %d", W->n, n);
	for (i = 0; i < n; i++) {
		double d = W->w ? W->w[i] : 0;
		for (q = W->w ? 0 : W->M.p[i]; !W->w && q < W->M.p[i + 1]; q++)
			if (W->M.j[q] == i)
				d = W->M.x[q];
		if (!(d > 0) || !isfinite(d))
			return hodge_fail(c, HODGE_ENUM, "eigenproblem: mass "
			    "entry %d is %g, not positive", i + 1, d);
	}
	return 0;
}

double
hodge_eig_shift(double trl, double trs)
{
	return -1e-6 * (trs > 0 ? trl / trs : 1);
}

/*
 * Small problems: dense A and B = diag(m) for dsygv, which returns all
 * eigenvalues ascending and B-orthonormal vectors; the nev nearest sigma
 * are then a contiguous run of them.
 */
static int
eig_dense(hodge_ctx *c, const hodge_csr *A, const hodge_wt *W, int nev,
    double sigma, double *vals, double *vecs)
{
	double *a, *b, *w = NULL, *work = NULL, q;
	int n = A->nrows, itype = 1, lwork = -1, info, i, lo, hi;
	char jobz = vecs ? 'V' : 'N', uplo = 'L';
	long k;

	a = hodge_calloc(c, (size_t)n * n, sizeof *a);
	b = hodge_calloc(c, (size_t)n * n, sizeof *b);
	w = hodge_malloc(c, n, sizeof *w);
	if (!a || !b || !w)
		goto fail;
	/* CSR row i, column j <= i is (i,j) of the lower triangle */
	for (i = 0; i < n; i++) {
		for (k = A->p[i]; k < A->p[i + 1]; k++)
			a[i + (size_t)A->j[k] * n] = A->x[k];
		if (W->w)
			b[i + (size_t)i * n] = W->w[i];
		else
			for (k = W->M.p[i]; k < W->M.p[i + 1]; k++)
				b[i + (size_t)W->M.j[k] * n] = W->M.x[k];
	}
	hodge_blas_lock();
	dsygv_(&itype, &jobz, &uplo, &n, a, &n, b, &n, w, &q, &lwork, &info,
	    1, 1);
	hodge_blas_unlock();
	lwork = info == 0 && q > 3 * n ? (int)q : 3 * n;
	if (!(work = hodge_malloc(c, lwork, sizeof *work)))
		goto fail;
	hodge_blas_lock();
	dsygv_(&itype, &jobz, &uplo, &n, a, &n, b, &n, w, work, &lwork, &info,
	    1, 1);
	hodge_blas_unlock();
	if (info != 0) {
		hodge_fail(c, HODGE_ENUM, "eigenproblem: LAPACK dsygv failed "
		    "(info %d)", info);
		goto fail;
	}
	for (lo = 0; lo < n && w[lo] < sigma; lo++)
		;
	for (hi = lo; hi - lo < nev;)
		if (lo > 0 && (hi == n || sigma - w[lo - 1] <= w[hi] - sigma))
			lo--;
		else
			hi++;
	memcpy(vals, w + lo, nev * sizeof *vals);
	if (vecs)
		memcpy(vecs, a + (size_t)lo * n, (size_t)n * nev * sizeof *vecs);
	free(a);
	free(b);
	free(w);
	free(work);
	return 0;
fail:
	free(a);
	free(b);
	free(w);
	free(work);
	return -1;
}

/* ARPACK's info codes, in its own words, shortened. */
static const char *
arpack_why(int info)
{
	switch (info) {
	case 3:
		return "no shifts could be applied (ncv too small)";
	case -1:
		return "n must be positive";
	case -2:
		return "nev must be positive";
	case -3:
		return "ncv must be in (nev, n]";
	case -4:
		return "the maximum number of iterations must be positive";
	case -5:
		return "invalid which";
	case -6:
		return "invalid bmat";
	case -7:
		return "workl too short";
	case -8:
		return "the tridiagonal eigenvalue problem failed";
	case -9:
		return "the starting vector is zero";
	case -10:
		return "invalid mode";
	case -11:
		return "mode and bmat do not agree";
	case -14:
		return "no eigenvalue to sufficient accuracy";
	case -17:
		return "the count of converged Ritz values changed";
	case -9999:
		return "could not build a Lanczos factorization";
	default:
		return "invalid argument";
	}
}

/*
 * Shift-invert mode 3 with bmat 'G': OP = (A - sigma M)^-1 M, and the
 * largest |theta| of OP are the lambda = sigma + 1/theta nearest sigma.
 * Ritz values land in d, Ritz vectors in z (n x nev) unless z is NULL;
 * v is the n x ncv Lanczos basis, the rest ARPACK's workspace.  Called
 * with arpack_lock held.
 */
static int
arpack_run(hodge_ctx *c, hodge_factor *f, const hodge_wt *W, int n, int nev,
    int ncv, double sigma, double *d, double *z, double *v, double *resid,
    double *workd, double *workl, int *select)
{
	int iparam[11], ipntr[11], ido = 0, info = 1, i;
	long nop = 0;
	int lworkl = ncv * (ncv + 8);
	uint64_t s = 0x9e3779b97f4a7c15u;

	/* a fixed pseudo-random start (info = 1), not ARPACK's own random
	 * one: the same input gives the same vectors every run */
	for (i = 0; i < n; i++) {
		s ^= s << 13;
		s ^= s >> 7;
		s ^= s << 17;
		resid[i] = (double)(s >> 11) * 0x1p-52 - 1;
	}
	memset(iparam, 0, sizeof iparam);
	memset(ipntr, 0, sizeof ipntr);
	iparam[0] = 1;    /* exact shifts */
	iparam[2] = 1000; /* maximum restarts */
	iparam[6] = 3;    /* shift-invert */
	for (;;) {
		double *x, *y;

		dsaupd_c(&ido, "G", n, "LM", nev, 0, resid, ncv, v, n,
		    iparam, ipntr, workd, workl, lworkl, &info);
		if (ido != -1 && ido != 1 && ido != 2)
			break;
		/* ipntr holds 1-based Fortran indices into workd */
		x = workd + ipntr[0] - 1;
		y = workd + ipntr[1] - 1;
		if (ido == 1) /* M x is already at ipntr[2] */
			memcpy(y, workd + ipntr[2] - 1, n * sizeof *y);
		else
			hodge_wt_mul(W, x, 1, y);
		if (ido != 2 && hodge_factor_solve(c, f, y, 1) < 0)
			return -1;
		if (ido != 2)
			hodge_progress_update(c, "eigen: the %d lowest of %d, %ld "
			    "solves", nev, n, ++nop);
	}
	if (info < 0 || info > 1)
		return hodge_fail(c, HODGE_ENUM, "ARPACK: dsaupd failed: %s "
		    "(info %d)", arpack_why(info), info);
	/* info 1 is the maximum number of restarts: enough if nev converged */
	if (iparam[4] < nev)
		return hodge_fail(c, HODGE_ENUM, "ARPACK: only %d of %d "
		    "eigenvalues converged", iparam[4], nev);
	dseupd_c(z != NULL, "A", select, d, z ? z : v, n, sigma, "G", n, "LM",
	    nev, 0, resid, ncv, v, n, iparam, ipntr, workd, workl, lworkl,
	    &info);
	if (info != 0)
		return hodge_fail(c, HODGE_ENUM, "ARPACK: dseupd failed: %s "
		    "(info %d)", arpack_why(info), info);
	return 0;
}

static int
eig_arpack(hodge_ctx *c, hodge_factor *f, const hodge_wt *W, int n, int nev,
    int ncv, double sigma, double *vals, double *z, double *v)
{
	double *resid, *workd, *workl;
	int *select, rc = -1;

	resid = hodge_malloc(c, n, sizeof *resid);
	workd = hodge_malloc(c, 3 * (size_t)n, sizeof *workd);
	workl = hodge_malloc(c, (size_t)ncv * (ncv + 8), sizeof *workl);
	select = hodge_calloc(c, ncv, sizeof *select);
	if (resid && workd && workl && select) {
		/* ARPACK's own LAPACK calls: under the BLAS lock */
		pthread_mutex_lock(&arpack_lock);
		hodge_blas_lock();
		rc = arpack_run(c, f, W, n, nev, ncv, sigma, vals, z, v, resid,
		    workd, workl, select);
		hodge_blas_unlock();
		pthread_mutex_unlock(&arpack_lock);
	}
	free(resid);
	free(workd);
	free(workl);
	free(select);
	return rc;
}

/*
 * x' diag(m) y, compensated (Neumaier): a plain sum of n like terms, as
 * for the constant null vector, is off by about n * eps, which on 1e5
 * unknowns would show as a 1e-11 error in the normalization.
 */
static double
mdot(const hodge_wt *W, const double *x, const double *y, int n)
{
	const double *m = W->w;
	double s = 0, e = 0, t, a;
	int i;
	long q;

	for (i = 0; i < n; i++) {
		if (m)
			a = m[i] * x[i] * y[i];
		else {
			/* x_i (M y)_i */
			a = 0;
			for (q = W->M.p[i]; q < W->M.p[i + 1]; q++)
				a += W->M.x[q] * y[W->M.j[q]];
			a *= x[i];
		}
		t = s + a;
		e += fabs(s) >= fabs(a) ? (s - t) + a : (a - t) + s;
		s = t;
	}
	return s + e;
}

/* Modified Gram-Schmidt in the m-inner product, once. */
static int
m_orthonormalize(hodge_ctx *c, const hodge_wt *m, int n, int nev, double *V)
{
	int i, j, k;

	for (k = 0; k < nev; k++) {
		double *vk = V + (size_t)k * n, r, before, after;

		before = mdot(m, vk, vk, n);
		for (j = 0; j < k; j++) {
			const double *vj = V + (size_t)j * n;
			r = mdot(m, vj, vk, n);
			for (i = 0; i < n; i++)
				vk[i] -= r * vj[i];
		}
		after = mdot(m, vk, vk, n);
		/* what is left of a vector that repeats earlier ones is
		 * noise, not an eigenvector */
		if (!(after > 1e-12 * before) || !isfinite(after))
			return hodge_fail(c, HODGE_ENUM, "eigenproblem: "
			    "eigenvector %d of %d is not independent of the "
			    "others", k + 1, nev);
		after = 1 / sqrt(after);
		for (i = 0; i < n; i++)
			vk[i] *= after;
	}
	return 0;
}

int
hodge_eig_near(hodge_ctx *c, const hodge_csr *A, const double *m, int nev,
    double sigma, double *vals, double *vecs)
{
	hodge_wt W;

	hodge_wt_diag(&W, m, A->nrows);
	return hodge_eig_near_wt(c, A, &W, nev, sigma, vals, vecs);
}

/* The factor of A - sigma M, both lower triangles (M: W's). */
static hodge_factor *
shifted_factor(hodge_ctx *c, const hodge_csr *A, const hodge_wt *W,
    double sigma)
{
	hodge_csr Ml, B;
	hodge_factor *f;

	if (W->w)
		return hodge_factor_chol(c, A, -sigma, W->w);
	if (hodge_csr_lower(c, &W->M, -sigma, &Ml) < 0)
		return NULL;
	if (hodge_csr_add(c, A, &Ml, &B) < 0) {
		hodge_csr_free(&Ml);
		return NULL;
	}
	hodge_csr_free(&Ml);
	f = hodge_factor_chol(c, &B, 0, NULL);
	hodge_csr_free(&B);
	return f;
}

int
hodge_eig_near_wt(hodge_ctx *c, const hodge_csr *A, const hodge_wt *m,
    int nev, double sigma, double *vals, double *vecs)
{
	hodge_factor *f = NULL;
	double *v = NULL;
	int n = A->nrows, ncv, i, j, *perm = NULL, rc = -1;

	if (check_args(c, A, m, nev, sigma) < 0 || hodge_blas_reserve(c) < 0)
		return -1;
	ncv = 2 * nev + 1 > nev + 20 ? 2 * nev + 1 : nev + 20;
	/* ARPACK needs nev < ncv <= n; when the Krylov space would be the
	 * whole space, dense is cheaper and surer */
	if (n < 50 || ncv >= n) {
		if (eig_dense(c, A, m, nev, sigma, vals, vecs) < 0)
			return -1;
		return vecs ? m_orthonormalize(c, m, n, nev, vecs) : 0;
	}
	if (ncv > 46000) /* ARPACK's workl length is a 32-bit int */
		return hodge_fail(c, HODGE_EDATA, "eigenproblem: %d eigenpairs "
		    "are too many", nev);

	if (!(f = shifted_factor(c, A, m, sigma)))
		return -1;
	v = hodge_malloc(c, (size_t)n * ncv, sizeof *v);
	perm = hodge_malloc(c, nev, sizeof *perm);
	if (!v || !perm)
		goto out;
	if (eig_arpack(c, f, m, n, nev, ncv, sigma, vals, vecs, v) < 0)
		goto out;
	for (i = 0; i < nev; i++)
		if (!isfinite(vals[i])) {
			hodge_fail(c, HODGE_ENUM, "ARPACK: eigenvalue %d of %d "
			    "is not finite", i + 1, nev);
			goto out;
		}

	/* ascending, the vectors following their values */
	for (i = 0; i < nev; i++)
		perm[i] = i;
	for (i = 1; i < nev; i++)
		for (j = i; j > 0 && vals[perm[j - 1]] > vals[perm[j]]; j--) {
			int t = perm[j];
			perm[j] = perm[j - 1];
			perm[j - 1] = t;
		}
	/* the Lanczos basis v is free now: scratch for the permutation */
	if (vecs) {
		memcpy(v, vecs, (size_t)n * nev * sizeof *v);
		for (i = 0; i < nev; i++)
			memcpy(vecs + (size_t)i * n, v + (size_t)perm[i] * n,
			    n * sizeof *vecs);
	}
	for (i = 0; i < nev; i++)
		v[i] = vals[perm[i]];
	memcpy(vals, v, nev * sizeof *vals);
	rc = vecs ? m_orthonormalize(c, m, n, nev, vecs) : 0;
out:
	hodge_factor_free(f);
	free(v);
	free(perm);
	return rc;
}

int
hodge_eig_star(hodge_ctx *c, const hodge_csr *A, const hodge_ops *op,
    const hodge_restrict *r, int k, int nev, double sigma, double *vals,
    double *vecs)
{
	hodge_wt W;
	int rc;

	if (hodge_wt_make(c, op, r, k, &W) < 0)
		return -1;
	rc = hodge_eig_near_wt(c, A, &W, nev, sigma, vals, vecs);
	hodge_wt_free(&W);
	return rc;
}
