/*
 * mixed.c - the decomposition under mixed boundary conditions (paper
 * Sec. 5.3).  The boundary is split into regions T (every part
 * tangential there), N (every part normal there) and U (unconstrained;
 * U everywhere is the standard five-part split).  With L_{k,A} normal on
 * A and tangential elsewhere:
 *   alpha from L_{k-1,N+U},  beta from L_{k+1,N},
 *   h_n in ker L_{k,N+U},    h_t in ker L_{k,N},   eta the rest.
 * h_t and h_n need not be orthogonal any more: h_n is taken in the
 * S-orthogonal complement of h_t within their span, so the five parts
 * stay orthogonal.  The kernels' dimensions are the relative Betti
 * numbers beta_k(M, N) and beta_k(M, N+U), known exactly from the
 * complex (relbetti.c); the eigen route must find as many near-zero
 * eigenvalues, and a disagreement is an error naming both numbers.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* Near-zero eigenvalues, relative to the largest computed. */
#define ZERO_TOL 1e-8

/*
 * ker L_{k,r} by the eigen route when its dimension is known exactly
 * (expect, the relative Betti number; what names the region, "N" or
 * "N+U"): expect + HODGE_HARM_EXTRA eigenpairs, and the count below
 * ZERO_TOL of the largest must be expect.
 */
int
hodge_kernel_basis_exact(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int k, int expect, const char *what,
    double **K)
{
	hodge_csr L;
	double *w = NULL, *vals = NULL, *vecs = NULL, trl = 0, trs = 0;
	int n = r->n[k], nev = expect + HODGE_HARM_EXTRA, i, nz, rc = -1;
	long q;

	*K = NULL;
	memset(&L, 0, sizeof L);
	if (expect < 0 || expect > n)
		return hodge_fail(c, HODGE_ENUM, "ker L_{%d,%s}: relative "
		    "Betti number %d for %d unknowns", k, what, expect, n);
	if (expect == 0 && n == 0) {
		*K = hodge_malloc(c, 1, sizeof **K);
		return *K ? 0 : -1;
	}
	if (nev > n)
		nev = n;
	if (!(w = hodge_star_kept(c, op, r, k, 0)) ||
	    hodge_laplacian(c, op, r, k, &L) < 0)
		goto out;
	for (i = 0; i < n; i++) {
		trs += w[i];
		for (q = L.p[i]; q < L.p[i + 1]; q++)
			if (L.j[q] == i)
				trl += L.x[q];
	}
	vals = hodge_malloc(c, nev, sizeof *vals);
	vecs = hodge_malloc(c, (size_t)n * nev, sizeof *vecs);
	if (!vals || !vecs || hodge_eig_near(c, &L, w, nev,
	    -1e-6 * (trs > 0 ? trl / trs : 1), vals, vecs) < 0)
		goto out;
	for (nz = 0; nz < nev; nz++)
		if (fabs(vals[nz]) > ZERO_TOL * fabs(vals[nev - 1]))
			break;
	if (nz != expect) {
		hodge_fail(c, HODGE_ENUM, "ker L_{%d,%s}: %d of the %d lowest "
		    "eigenvalues are below %g of the largest (%.3g), but the "
		    "relative Betti number beta_%d(M, %s) is %d", k, what,
		    nz, nev, ZERO_TOL, fabs(vals[nev - 1]), k, what, expect);
		goto out;
	}
	if (!(*K = hodge_malloc(c, (size_t)n * expect + 1, sizeof **K)))
		goto out;
	memcpy(*K, vecs, (size_t)n * expect * sizeof **K);
	rc = hodge_orthonormalize(c, *K, n, expect, w);
out:
	if (rc < 0) {
		free(*K);
		*K = NULL;
	}
	hodge_csr_free(&L);
	free(w);
	free(vals);
	free(vecs);
	return rc;
}

/* Restriction for region A (faces flagged), or none when A is empty. */
static int
region(hodge_ctx *c, const hodge_ops *op, const unsigned char *faces,
    hodge_restrict *r)
{
	int f, any = 0;

	for (f = 0; f < op->n[2]; f++)
		any |= faces[f];
	return hodge_restrict_make(c, op, any ? HODGE_BC_REGION :
	    HODGE_BC_TANGENTIAL, faces, r);
}

/* Scatter the rows of x (kept by r in dimension d) to all simplices. */
static void
scatter(const hodge_restrict *r, int d, int nfull, const double *x, int m,
    double *y)
{
	int j, i;

	memset(y, 0, (size_t)nfull * m * sizeof *y);
	for (j = 0; j < m; j++)
		for (i = 0; i < r->n[d]; i++)
			y[(size_t)j * nfull + r->idx[d][i]] =
			    x[(size_t)j * r->n[d] + i];
}

/* Gather the rows kept by r from a full vector. */
static void
gather(const hodge_restrict *r, int d, int nfull, const double *y, int m,
    double *x)
{
	int j, i;

	for (j = 0; j < m; j++)
		for (i = 0; i < r->n[d]; i++)
			x[(size_t)j * r->n[d] + i] =
			    y[(size_t)j * nfull + r->idx[d][i]];
}

/* Solve L_{d,r} x = b (b gathered, m columns), its kernel (of the
 * exact dimension expect, region what) found first; the relative
 * residual of each column in resid (m), the refinement solves in
 * *steps. */
static int
solve(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r, int d,
    int expect, const char *what, double *b, int m, int *qout,
    double *resid, int *steps)
{
	hodge_csr L;
	double *K = NULL, *w = NULL;
	int q, rc = -1;

	memset(&L, 0, sizeof L);
	memset(resid, 0, m * sizeof *resid);
	*steps = 0;
	if (r->n[d] == 0)
		return 0;
	q = expect;
	if (hodge_kernel_basis_exact(c, op, r, d, expect, what, &K) < 0 ||
	    !(w = hodge_star_kept(c, op, r, d, 0)) ||
	    hodge_laplacian(c, op, r, d, &L) < 0 ||
	    hodge_solve_refined(c, &L, K, q, w, b, m, resid, steps) < 0)
		goto out;
	*qout = q;
	rc = 0;
out:
	hodge_csr_free(&L);
	free(K);
	free(w);
	return rc;
}

/* solve(), or a given solution x0 taken (b becomes x0) once its
 * residuals against b are known. */
static int
solve_or_take(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int d, int expect, const char *what, const double *x0, double *b,
    int m, int *qout, double *resid, int *steps)
{
	hodge_csr L;
	double *y = NULL;
	size_t n = r->n[d];
	int j, rc = -1;

	if (!x0)
		return solve(c, op, r, d, expect, what, b, m, qout, resid,
		    steps);
	memset(&L, 0, sizeof L);
	*qout = expect;
	*steps = 0;
	memset(resid, 0, m * sizeof *resid);
	if (n == 0)
		return 0;
	if (!(y = hodge_malloc(c, n * m, sizeof *y)) ||
	    hodge_laplacian(c, op, r, d, &L) < 0 ||
	    hodge_symv(c, &L, x0, b, m, y) < 0)
		goto out;
	for (j = 0; j < m; j++) {
		double nb = hodge_norm2(b + j * n, (int)n);

		resid[j] = nb > 0 ? hodge_norm2(y + j * n, (int)n) / nb : 0;
	}
	memcpy(b, x0, n * m * sizeof *b);
	rc = 0;
out:
	hodge_csr_free(&L);
	free(y);
	return rc;
}

/* A copy of the m columns of x (n rows) in *out, when keep. */
static int
keep_copy(hodge_ctx *c, int keep, const double *x, int n, int m,
    double **out, int *nout)
{
	if (!keep)
		return 0;
	if (!(*out = hodge_malloc(c, (size_t)n * m + 1, sizeof **out)))
		return -1;
	memcpy(*out, x, (size_t)n * m * sizeof **out);
	*nout = n;
	return 0;
}

/* A kernel basis given (copied) or computed (exact dimension q). */
static int
basis(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r, int k,
    int q, const char *what, const double *in, double **K)
{
	if (!in)
		return hodge_kernel_basis_exact(c, op, r, k, q, what, K);
	if (!(*K = hodge_malloc(c, (size_t)r->n[k] * q + 1, sizeof **K)))
		return -1;
	memcpy(*K, in, (size_t)r->n[k] * q * sizeof **K);
	return 0;
}

int
hodge_split_mixed(hodge_ctx *c, const hodge_ops *op, int k, const double *V,
    int m, const unsigned char *nfaces, const unsigned char *ufaces,
    const hodge_mixed_given *given, hodge_split *s, hodge_mixed_info *info)
{
	hodge_restrict ra, rb;
	unsigned char *nu = NULL;
	double *full = NULL, *t1 = NULL, *x = NULL, *Ht = NULL, *Hn = NULL;
	double *res = NULL;
	const double *w;
	int n = op->n[k], nbig, j, i, a, b, qt = 0, qn = 0, rc = -1;

	memset(s, 0, sizeof *s);
	memset(info, 0, sizeof *info);
	memset(&ra, 0, sizeof ra);
	memset(&rb, 0, sizeof rb);
	s->k = k;
	s->n = n;
	s->m = m;
	for (i = k - 1; i <= k + 1; i++)
		if (hodge_star_diagonal(c, op, i, "mixed boundary "
		    "conditions") < 0)
			return -1;
	if (!(nu = hodge_malloc(c, op->n[2], 1)))
		return -1;
	for (i = 0; i < op->n[2]; i++)
		nu[i] = nfaces[i] | ufaces[i];
	/* ra: normal on N+U (alpha, h_n); rb: normal on N (beta, h_t) */
	if (region(c, op, nu, &ra) < 0 || region(c, op, nfaces, &rb) < 0 ||
	    hodge_betti_relative(c, op, nfaces, info->betti_n) < 0 ||
	    hodge_betti_relative(c, op, nu, info->betti_nu) < 0)
		goto out;
	for (i = 0; i < HODGE_NPARTS; i++)
		if (!(s->part[i] = hodge_calloc(c, (size_t)n * m + 1,
		    sizeof *s->part[i])))
			goto out;
	nbig = op->n[0];
	for (i = 1; i < 4; i++)
		if (op->n[i] > nbig)
			nbig = op->n[i];
	full = hodge_malloc(c, (size_t)nbig * m + 1, sizeof *full);
	t1 = hodge_malloc(c, (size_t)nbig * m + 1, sizeof *t1);
	x = hodge_malloc(c, (size_t)nbig * m + 1, sizeof *x);
	res = hodge_malloc(c, 2 * (size_t)m + 1, sizeof *res);
	if (!full || !t1 || !x || !res)
		goto out;

	/* alpha: L_{k-1,N+U} alpha = D^T P_{k,N+U} S_k V, gathered */
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			t1[(size_t)j * n + i] = ra.map[k][i] >= 0 ?
			    op->S[k][i] * V[(size_t)j * n + i] : 0;
	hodge_csr_tmul(&op->D[k - 1], t1, m, full);
	gather(&ra, k - 1, op->n[k - 1], full, m, x);
	if (solve_or_take(c, op, &ra, k - 1, info->betti_nu[k - 1], "N+U",
	    given ? given->alpha : NULL, x, m, &info->qalpha, res,
	    &info->steps[0]) < 0 || keep_copy(c, given && given->keep, x,
	    ra.n[k - 1], m, &info->alpha, &info->na) < 0)
		goto out;
	scatter(&ra, k - 1, op->n[k - 1], x, m, full);
	hodge_csr_mul(&op->D[k - 1], full, m, s->part[0]);

	/* beta: L_{k+1,N} beta = S_{k+1,N} D_{k,N} P_{k,N} V */
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			t1[(size_t)j * n + i] = rb.map[k][i] >= 0 ?
			    V[(size_t)j * n + i] : 0;
	hodge_csr_mul(&op->D[k], t1, m, full);
	gather(&rb, k + 1, op->n[k + 1], full, m, x);
	for (j = 0; j < m; j++)
		for (i = 0; i < rb.n[k + 1]; i++)
			x[(size_t)j * rb.n[k + 1] + i] *=
			    op->S[k + 1][rb.idx[k + 1][i]];
	if (solve_or_take(c, op, &rb, k + 1, info->betti_n[k + 1], "N",
	    given ? given->beta : NULL, x, m, &info->qbeta, res + m,
	    &info->steps[1]) < 0 || keep_copy(c, given && given->keep, x,
	    rb.n[k + 1], m, &info->beta, &info->nb) < 0)
		goto out;
	/* delta beta = S_k^{-1} P_{k,N}^T D_{k,N}^T S_{k+1,N} beta */
	for (j = 0; j < m; j++)
		for (i = 0; i < rb.n[k + 1]; i++)
			x[(size_t)j * rb.n[k + 1] + i] *=
			    op->S[k + 1][rb.idx[k + 1][i]];
	scatter(&rb, k + 1, op->n[k + 1], x, m, full);
	hodge_csr_tmul(&op->D[k], full, m, t1);
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			s->part[1][(size_t)j * n + i] = rb.map[k][i] >= 0 ?
			    t1[(size_t)j * n + i] / op->S[k][i] : 0;

	/* harmonic parts: bases scattered to all k-simplices */
	{
		double *Kt, *Kn;
		qt = info->betti_n[k];
		qn = info->betti_nu[k];
		if (basis(c, op, &rb, k, qt, "N", given ? given->Ht : NULL,
		    &Kt) < 0)
			goto out;
		if (basis(c, op, &ra, k, qn, "N+U", given ? given->Hn : NULL,
		    &Kn) < 0) {
			free(Kt);
			goto out;
		}
		Ht = hodge_calloc(c, (size_t)n * qt + 1, sizeof *Ht);
		Hn = hodge_calloc(c, (size_t)n * qn + 1, sizeof *Hn);
		if (Ht && Hn) {
			scatter(&rb, k, n, Kt, qt, Ht);
			scatter(&ra, k, n, Kn, qn, Hn);
		}
		free(Kt);
		free(Kn);
		if (!Ht || !Hn)
			goto out;
	}
	info->qt = qt;
	info->qn = qn;
	w = op->S[k];
	/* the largest |<h_t, h_n>| of the bases, before orthogonalizing */
	for (a = 0; a < qt; a++)
		for (b = 0; b < qn; b++) {
			double d = 0;
			for (i = 0; i < n; i++)
				d += Ht[(size_t)a * n + i] * w[i] *
				    Hn[(size_t)b * n + i];
			if (fabs(d) > info->tn_inner)
				info->tn_inner = fabs(d);
		}
	/* h_n in the complement of span(H_t): Gram-Schmidt against H_t */
	for (b = 0; b < qn; b++)
		for (a = 0; a < qt; a++) {
			double d = 0;
			for (i = 0; i < n; i++)
				d += Ht[(size_t)a * n + i] * w[i] *
				    Hn[(size_t)b * n + i];
			for (i = 0; i < n; i++)
				Hn[(size_t)b * n + i] -= d * Ht[(size_t)a * n + i];
		}
	/* drop what became dependent, orthonormalize the rest */
	{
		int keep = 0;
		for (b = 0; b < qn; b++) {
			double *h = Hn + (size_t)b * n, nn = 0;
			for (a = 0; a < keep; a++) {
				double d = 0, *g = Hn + (size_t)a * n;
				for (i = 0; i < n; i++)
					d += g[i] * w[i] * h[i];
				for (i = 0; i < n; i++)
					h[i] -= d * g[i];
			}
			for (i = 0; i < n; i++)
				nn += h[i] * w[i] * h[i];
			if (nn < 1e-16)
				continue;
			nn = sqrt(nn);
			for (i = 0; i < n; i++)
				Hn[(size_t)keep * n + i] = h[i] / nn;
			keep++;
		}
		info->qn_kept = keep;
		qn = keep;
	}
	for (j = 0; j < m; j++) {
		const double *v = V + (size_t)j * n;
		for (a = 0; a < qt + qn; a++) {
			const double *h = a < qt ? Ht + (size_t)a * n :
			    Hn + (size_t)(a - qt) * n;
			double d = 0;
			for (i = 0; i < n; i++)
				d += h[i] * w[i] * v[i];
			for (i = 0; i < n; i++)
				s->part[a < qt ? 2 : 3][(size_t)j * n + i] +=
				    d * h[i];
		}
		for (i = 0; i < n; i++) {
			size_t z = (size_t)j * n + i;
			s->part[4][z] = V[z] - s->part[0][z] - s->part[1][z] -
			    s->part[2][z] - s->part[3][z];
		}
	}
	rc = hodge_split_measure(c, op, k, V, m, s);
	for (j = 0; rc == 0 && j < m; j++) {
		for (a = 0; a < 2; a++)
			if (res[(size_t)a * m + j] > info->resid[a])
				info->resid[a] = res[(size_t)a * m + j];
		s->resid[j] = res[j] > res[m + j] ? res[j] : res[m + j];
	}
out:
	free(res);
	hodge_restrict_free(&ra);
	hodge_restrict_free(&rb);
	free(nu);
	free(full);
	free(t1);
	free(x);
	free(Ht);
	free(Hn);
	if (rc < 0) {
		hodge_split_free(s);
		free(info->alpha);
		free(info->beta);
		info->alpha = info->beta = NULL;
	}
	return rc;
}
