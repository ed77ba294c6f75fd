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
 * The stars may be diagonal or sparse (Sec. 5.5; see hodge_split_mixed
 * and beta_part for what changes).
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
	hodge_wt W;
	double *vals = NULL, *vecs = NULL;
	int n = r->n[k], nev = expect + HODGE_HARM_EXTRA, nz, rc = -1;

	*K = NULL;
	memset(&L, 0, sizeof L);
	memset(&W, 0, sizeof W);
	if (expect < 0 || expect > n)
		return hodge_fail(c, HODGE_ENUM, "ker L_{%d,%s}: relative "
		    "Betti number %d for %d unknowns", k, what, expect, n);
	if (expect == 0 && n == 0) {
		*K = hodge_malloc(c, 1, sizeof **K);
		return *K ? 0 : -1;
	}
	if (nev > n)
		nev = n;
	/* the mass S_{k,r}, diagonal or sparse (L h = lambda S h); with a
	 * sparse star L holds the substitute of Sec. 5.5, which keeps the
	 * kernel (hodge_laplacian) */
	if (hodge_wt_make(c, op, r, k, &W) < 0 ||
	    hodge_laplacian(c, op, r, k, &L) < 0)
		goto out;
	vals = hodge_malloc(c, nev, sizeof *vals);
	vecs = hodge_malloc(c, (size_t)n * nev, sizeof *vecs);
	if (!vals || !vecs || hodge_eig_near_wt(c, &L, &W, nev,
	    hodge_eig_shift(hodge_csr_trace(&L), hodge_wt_trace(&W)), vals,
	    vecs) < 0)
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
	rc = hodge_orthonormalize_wt(c, *K, expect, &W);
out:
	if (rc < 0) {
		free(*K);
		*K = NULL;
	}
	hodge_csr_free(&L);
	hodge_wt_free(&W);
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
	/* the solver wants K orthonormal in a diagonal: S_d itself, or
	 * its substitute (the weight only picks which kernel component
	 * the solution carries, and the parts do not see it) */
	if (hodge_kernel_basis_exact(c, op, r, d, expect, what, &K) < 0 ||
	    !(w = hodge_star_subst(c, op, r, d, 0)) ||
	    (hodge_star_sparse(op, d) &&
	    hodge_orthonormalize(c, K, r->n[d], q, w) < 0) ||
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

/* W x = B in place (m columns): S_{d,r} diagonal or sparse (a sparse
 * solve by Jacobi-CG, solve/masscg.c), never an inverse formed. */
static int
wt_solve(hodge_ctx *c, const hodge_wt *W, double *B, int m)
{
	int j, i;

	if (W->n == 0)
		return 0;
	if (!W->M.p) {
		for (j = 0; j < m; j++)
			for (i = 0; i < W->n; i++)
				B[(size_t)j * W->n + i] /= W->w[i];
		return 0;
	}
	return hodge_mass_solve_once(c, &W->M, B, m);
}

/*
 * beta and delta beta for region N (restriction rb), from sv = S_k V
 * (all k-simplices) and the basis Kt of ker L_{k,N} (kept rows, qt):
 *   L_{k+1,N} beta = S_{k+1,N} D_{k,N} u,
 *   delta beta = P_N^T S_{k,N}^{-1} D_{k,N}^T S_{k+1,N} beta,
 * u = S_{k,N}^{-1} P_N S_k V the S_k-projection of V on the k-forms
 * that vanish on the closure of N (P_N V for a diagonal S_k; with a
 * sparse one interior and region rows are coupled, so dropping the
 * rows would not be a projection).  With a sparse S_k, L_{k+1,N}
 * holds the substitute S~ for S_{k,N}^{-1} (hodge_laplacian), and the
 * right-hand side is the modified one of Sec. 5.5,
 *   S_{k+1,N} D_{k,N} S~ S_{k,N} gamma,
 * gamma = u - D_{k-1,N} a - h_t the coexact part from the projections
 * on the closed forms off N (L_{k-1,N} a = D_{k-1,N}^T P_N S_k V, and
 * H_t): gamma is S_{k,N}^{-1} D_{k,N}^T S_{k+1,N} beta' for some beta',
 * so the solution has D_{k,N}^T S_{k+1,N} beta = S_{k,N} gamma for any
 * SPD S~ (the difference z = D^T S (beta - beta') has z^T S~ z = 0)
 * and delta beta is gamma, the true one.  beta in x (rb->n[k+1] x m),
 * delta beta in db (all k-simplices).
 */
static int
beta_part(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *rb,
    int k, const double *V, const double *sv, int m, const double *Kt,
    int qt, hodge_mixed_info *info, const hodge_mixed_given *given,
    double *x, double *db, double *res)
{
	hodge_csr Dk, Dm;
	hodge_wt Wn, W1;
	int n = op->n[k], nk = rb->n[k], nk1 = rb->n[k + 1];
	int nkm = rb->n[k - 1], sparse = hodge_star_sparse(op, k);
	int j, i, a, q, st, rc = -1;
	double *f = NULL, *u = NULL, *y = NULL, *al = NULL, *ws = NULL;
	double *ra = NULL;

	memset(&Dk, 0, sizeof Dk);
	memset(&Dm, 0, sizeof Dm);
	memset(&Wn, 0, sizeof Wn);
	memset(&W1, 0, sizeof W1);
	f = hodge_malloc(c, (size_t)nk * m + 1, sizeof *f);
	u = hodge_malloc(c, (size_t)nk * m + 1, sizeof *u);
	y = hodge_malloc(c, (size_t)(nk1 > nk ? nk1 : nk) * m + 1,
	    sizeof *y);
	if (!f || !u || !y ||
	    hodge_csr_select(c, &op->D[k], rb->map[k + 1], nk1, rb->map[k],
	    nk, &Dk) < 0 || hodge_wt_make(c, op, rb, k, &Wn) < 0 ||
	    hodge_wt_make(c, op, rb, k + 1, &W1) < 0)
		goto out;
	gather(rb, k, n, sv, m, f);
	if (!sparse)
		gather(rb, k, n, V, m, u);
	else {
		/* u = S_{k,N}^{-1} P_N S_k V */
		memcpy(u, f, (size_t)nk * m * sizeof *u);
		if (wt_solve(c, &Wn, u, m) < 0)
			goto out;
		/* minus D_{k-1,N} a, the projection on the exact forms */
		al = hodge_malloc(c, (size_t)nkm * m + 1, sizeof *al);
		ra = hodge_malloc(c, (size_t)m + 1, sizeof *ra);
		if (!al || !ra || hodge_csr_select(c, &op->D[k - 1],
		    rb->map[k], nk, rb->map[k - 1], nkm, &Dm) < 0)
			goto out;
		hodge_csr_tmul(&Dm, f, m, al);
		if (solve(c, op, rb, k - 1, info->betti_n[k - 1], "N", al, m,
		    &q, ra, &st) < 0)
			goto out;
		hodge_csr_mul(&Dm, al, m, y);
		for (size_t z = 0; z < (size_t)nk * m; z++)
			u[z] -= y[z];
		/* minus h_t (Kt is S_{k,N}-orthonormal: <h, V> = h^T f) */
		for (j = 0; j < m; j++)
			for (a = 0; a < qt; a++) {
				const double *h = Kt + (size_t)a * nk;
				double d = 0;
				for (i = 0; i < nk; i++)
					d += h[i] * f[(size_t)j * nk + i];
				for (i = 0; i < nk; i++)
					u[(size_t)j * nk + i] -= d * h[i];
			}
		/* u := S~ S_{k,N} gamma */
		if (!(ws = hodge_star_subst(c, op, rb, k, 1)))
			goto out;
		hodge_wt_mul(&Wn, u, m, y);
		for (j = 0; j < m; j++)
			for (i = 0; i < nk; i++)
				u[(size_t)j * nk + i] = ws[i] *
				    y[(size_t)j * nk + i];
	}
	/* x = S_{k+1,N} D_{k,N} u */
	hodge_csr_mul(&Dk, u, m, y);
	hodge_wt_mul(&W1, y, m, x);
	if (solve_or_take(c, op, rb, k + 1, info->betti_n[k + 1], "N",
	    given ? given->beta : NULL, x, m, &info->qbeta, res,
	    &info->steps[1]) < 0)
		goto out;
	/* delta beta = P_N^T S_{k,N}^{-1} D_{k,N}^T S_{k+1,N} beta */
	hodge_wt_mul(&W1, x, m, y);
	hodge_csr_tmul(&Dk, y, m, u);
	if (wt_solve(c, &Wn, u, m) < 0)
		goto out;
	scatter(rb, k, n, u, m, db);
	rc = 0;
out:
	hodge_csr_free(&Dk);
	hodge_csr_free(&Dm);
	hodge_wt_free(&Wn);
	hodge_wt_free(&W1);
	free(f);
	free(u);
	free(y);
	free(al);
	free(ws);
	free(ra);
	return rc;
}

/*
 * The split.  Every product with a star is S_k applied (diagonal or
 * sparse) or an inner product in the whole S_k: a part that vanishes
 * on a region is still measured against V on all k-simplices.  alpha's
 * system L_{k-1,N+U} alpha = D_{k-1,N+U}^T P S_k V is unchanged by a
 * sparse star except for the substitute S~ for S_{k-2}^{-1} in its
 * second term (k = 2): the right-hand side is in the range of
 * D_{k-1,X}^T and that term's range meets it only in 0 (D_{k-1} D_{k-2}
 * = 0), so the solution has D_{k-2,X}^T S_{k-1,X} alpha = 0 and the
 * same D alpha for any SPD S~.
 */
int
hodge_split_mixed(hodge_ctx *c, const hodge_ops *op, int k, const double *V,
    int m, const unsigned char *nfaces, const unsigned char *ufaces,
    const hodge_mixed_given *given, hodge_split *s, hodge_mixed_info *info)
{
	hodge_restrict ra, rb;
	hodge_wt W;
	unsigned char *nu = NULL;
	double *full = NULL, *t1 = NULL, *x = NULL, *Ht = NULL, *Hn = NULL;
	double *res = NULL, *sv = NULL, *Kt = NULL, *Kn = NULL;
	int n = op->n[k], nbig, j, i, a, b, qt = 0, qn = 0, rc = -1;

	memset(s, 0, sizeof *s);
	memset(info, 0, sizeof *info);
	memset(&ra, 0, sizeof ra);
	memset(&rb, 0, sizeof rb);
	memset(&W, 0, sizeof W);
	s->k = k;
	s->n = n;
	s->m = m;
	if (!(nu = hodge_malloc(c, op->n[2], 1)))
		return -1;
	for (i = 0; i < op->n[2]; i++)
		nu[i] = nfaces[i] | ufaces[i];
	/* ra: normal on N+U (alpha, h_n); rb: normal on N (beta, h_t) */
	if (region(c, op, nu, &ra) < 0 || region(c, op, nfaces, &rb) < 0 ||
	    hodge_betti_relative(c, op, nfaces, info->betti_n) < 0 ||
	    hodge_betti_relative(c, op, nu, info->betti_nu) < 0 ||
	    hodge_wt_make(c, op, NULL, k, &W) < 0)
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
	sv = hodge_malloc(c, (size_t)n * m + 1, sizeof *sv);
	res = hodge_malloc(c, 2 * (size_t)m + 1, sizeof *res);
	if (!full || !t1 || !x || !sv || !res)
		goto out;
	hodge_wt_mul(&W, V, m, sv);

	/* alpha: L_{k-1,N+U} alpha = D^T P_{k,N+U} S_k V, gathered (the
	 * (k-1)-simplices off N+U touch no k-simplex of its closure, so
	 * the rows dropped here are not seen) */
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			t1[(size_t)j * n + i] = ra.map[k][i] >= 0 ?
			    sv[(size_t)j * n + i] : 0;
	hodge_csr_tmul(&op->D[k - 1], t1, m, full);
	gather(&ra, k - 1, op->n[k - 1], full, m, x);
	if (solve_or_take(c, op, &ra, k - 1, info->betti_nu[k - 1], "N+U",
	    given ? given->alpha : NULL, x, m, &info->qalpha, res,
	    &info->steps[0]) < 0 || keep_copy(c, given && given->keep, x,
	    ra.n[k - 1], m, &info->alpha, &info->na) < 0)
		goto out;
	scatter(&ra, k - 1, op->n[k - 1], x, m, full);
	hodge_csr_mul(&op->D[k - 1], full, m, s->part[0]);

	/* the harmonic bases (before beta: a sparse S_k's needs H_t) */
	qt = info->betti_n[k];
	qn = info->betti_nu[k];
	if (basis(c, op, &rb, k, qt, "N", given ? given->Ht : NULL,
	    &Kt) < 0 || basis(c, op, &ra, k, qn, "N+U", given ? given->Hn :
	    NULL, &Kn) < 0)
		goto out;

	/* beta and delta beta */
	if (beta_part(c, op, &rb, k, V, sv, m, Kt, qt, info, given, x,
	    s->part[1], res + m) < 0 || keep_copy(c, given && given->keep, x,
	    rb.n[k + 1], m, &info->beta, &info->nb) < 0)
		goto out;

	/* harmonic parts: bases scattered to all k-simplices, where the
	 * S_k-inner products are taken (the whole S_k: with a sparse one
	 * a basis vector off a region still meets V there) */
	Ht = hodge_calloc(c, (size_t)n * qt + 1, sizeof *Ht);
	Hn = hodge_calloc(c, (size_t)n * qn + 1, sizeof *Hn);
	if (!Ht || !Hn)
		goto out;
	scatter(&rb, k, n, Kt, qt, Ht);
	scatter(&ra, k, n, Kn, qn, Hn);
	info->qt = qt;
	info->qn = qn;
	/* the largest |<h_t, h_n>| of the bases, before orthogonalizing */
	for (a = 0; a < qt; a++)
		for (b = 0; b < qn; b++) {
			double d = hodge_wt_dot(&W, Ht + (size_t)a * n,
			    Hn + (size_t)b * n);
			if (fabs(d) > info->tn_inner)
				info->tn_inner = fabs(d);
		}
	/* h_n in the complement of span(H_t): Gram-Schmidt against H_t */
	for (b = 0; b < qn; b++)
		for (a = 0; a < qt; a++) {
			double d = hodge_wt_dot(&W, Ht + (size_t)a * n,
			    Hn + (size_t)b * n);
			for (i = 0; i < n; i++)
				Hn[(size_t)b * n + i] -= d * Ht[(size_t)a * n + i];
		}
	/* drop what became dependent, orthonormalize the rest */
	{
		int keep = 0;
		for (b = 0; b < qn; b++) {
			double *h = Hn + (size_t)b * n, nn;
			for (a = 0; a < keep; a++) {
				double *g = Hn + (size_t)a * n;
				double d = hodge_wt_dot(&W, g, h);
				for (i = 0; i < n; i++)
					h[i] -= d * g[i];
			}
			nn = hodge_wt_dot(&W, h, h);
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
		const double *v = sv + (size_t)j * n;
		for (a = 0; a < qt + qn; a++) {
			const double *h = a < qt ? Ht + (size_t)a * n :
			    Hn + (size_t)(a - qt) * n;
			double d = 0;
			for (i = 0; i < n; i++)
				d += h[i] * v[i];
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
	hodge_wt_free(&W);
	free(nu);
	free(full);
	free(t1);
	free(x);
	free(sv);
	free(Kt);
	free(Kn);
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
