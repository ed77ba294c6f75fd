/*
 * extra.c - the potentials of eta and of the harmonic parts (Sec. 3.8)
 * and the Newtonian potential of specialized inputs (Sec. 5.2).
 */
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/*
 * The potentials of Sec. 3.8 and 5.2 that go through one more Laplacian
 * with a known kernel.  For a k-form x (n_k x m):
 *   scalar (k = 1): L0t e = D0^T S1 x               (x = D0 e)
 *   scalar (k = 2): L3n e = S3 D2int P2 x           (x = delta e inside)
 *   vector (k = 1): L2n e = S2int D1int P1 x        (x = delta e inside)
 *   vector (k = 2): L1t e = D1^T S2 x               (x = D1 e)
 *   newton t: L_{k,t} w = S_k x            (a tangential k-form)
 *   newton n: L_{k,n} w = P_k S_k x        (a normal k-form)
 * in the form convention: the paper's Sec. 5.2 speaks of vector fields,
 * and a tangential vector field is a tangential 1-form but a normal
 * 2-form.
 * K (q columns, S-orthonormal on the kept d-simplices) is the basis of
 * the system's kernel, or NULL to compute it by the eigen-free route.
 * The right-hand side is projected off the kernel (for the Newtonian
 * potential that removes the harmonic part, as Sec. 5.2 asks).
 * out gets r->n[d] x m values, r the restriction of its rows.
 */
void
hodge_extra_system(int k, hodge_extra which, int *d, hodge_bc *bc)
{
	switch (which) {
	case HODGE_EXTRA_SCALAR:
		*d = k == 1 ? 0 : 3;
		*bc = k == 1 ? HODGE_BC_TANGENTIAL : HODGE_BC_NORMAL;
		break;
	case HODGE_EXTRA_VECTOR:
		*d = k == 1 ? 2 : 1;
		*bc = k == 1 ? HODGE_BC_NORMAL : HODGE_BC_TANGENTIAL;
		break;
	case HODGE_EXTRA_NEWTON_T:
		*d = k;
		*bc = HODGE_BC_TANGENTIAL;
		break;
	default:
		*d = k;
		*bc = HODGE_BC_NORMAL;
		break;
	}
}

/*
 * The potentials of Sec. 3.8 with sparse (Galerkin) stars, on the
 * (restricted) operators of r, none needing an inverse of a star:
 *   scalar k = 1: L0t e = D0^T S1 x, as it is (L_0 has no inverse);
 *   vector k = 2: L1t e = D1^T S2 x with the substitute for S0^{-1} of
 *          hodge_laplacian: D0^T applied to the system gives
 *          L0t S~^{-1} D0^T S1 e = 0, so D0^T S1 e = 0 and e is the
 *          true potential;
 *   vector k = 1: the modified system of Sec. 5.5 on interior faces,
 *          (D2^T S3 D2 + S2 D1 S~ D1^T S2)_X e = S2_X D1_X S~ (S1 x)_X,
 *          (S1 x)_X = D1_X^T S2_X e holding it exactly whatever S~ is;
 *   scalar k = 2: (S2 x)_X = D2_X^T S3 e, i.e. K (S3 e) = D2_X S2_X^{-1}
 *          (S2 x)_X, in mixed form (solve/saddle.c): f = (S2 x)_X,
 *          x = 0 gives g = S3 e.
 * X: the simplices r keeps (the interior ones: the system is normal).
 */
static int
sparse_extra(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int k, int dd, const double *x, int m, const double *Kin, int qin,
    double **out)
{
	hodge_csr L, Dx;
	double *K = NULL, *w = NULL, *xk = NULL, *t = NULL, *ws = NULL, resid;
	int nk = op->n[k], nx = r->n[k], n = r->n[dd], q, i, j, rc = -1;

	memset(&L, 0, sizeof L);
	memset(&Dx, 0, sizeof Dx);
	*out = hodge_malloc(c, (size_t)n * m + 1, sizeof **out);
	xk = hodge_malloc(c, (size_t)nk * m + 1, sizeof *xk);
	t = hodge_malloc(c, (size_t)(nx > n ? nx : n) * m + 1, sizeof *t);
	if (!*out || !xk || !t)
		goto out;
	/* t = (S_k x)_X: the relation on the kept rows is S_k x = D^T S e
	 * there, with the whole S_k (a sparse one couples the kept rows
	 * to the dropped) */
	hodge_star_apply(op, k, x, m, xk);
	for (j = 0; j < m; j++)
		for (i = 0; i < nx; i++)
			t[(size_t)j * nx + i] = xk[(size_t)j * nk + r->idx[k][i]];
	if (dd == 3) {
		/* scalar k = 2 */
		rc = hodge_saddle_solve(c, op, r, t, NULL, m, NULL, *out, NULL);
		if (rc < 0)
			goto out;
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				(*out)[(size_t)j * n + i] /= op->S[3][i];
		goto out;
	}
	if (dd < k) {
		/* D_{k-1,X}^T S_{k,X} x_X */
		if (hodge_csr_select(c, &op->D[k - 1], r->map[k], nx,
		    r->map[dd], n, &Dx) < 0)
			goto out;
		hodge_csr_tmul(&Dx, t, m, *out);
	} else {
		/* S2_X D1_X S~ S1_X x_X */
		double *u = hodge_malloc(c, (size_t)op->n[2] * m + 1, sizeof *u);
		hodge_wt W2;

		memset(&W2, 0, sizeof W2);
		if (!u || !(ws = hodge_star_subst(c, op, r, k, 1)) ||
		    hodge_csr_select(c, &op->D[k], r->map[dd], n, r->map[k], nx,
		    &Dx) < 0 || hodge_wt_make(c, op, r, dd, &W2) < 0) {
			free(u);
			goto out;
		}
		for (j = 0; j < m; j++)
			for (i = 0; i < nx; i++)
				t[(size_t)j * nx + i] *= ws[i];
		hodge_csr_mul(&Dx, t, m, u);
		hodge_wt_mul(&W2, u, m, *out);
		hodge_wt_free(&W2);
		free(u);
	}
	if (!(w = hodge_star_subst(c, op, r, dd, 0)))
		goto out;
	if (!Kin) {
		hodge_harm_info info;
		if (hodge_harm_basis(c, op, dd, r->bc, HODGE_HARM_FREE, &info,
		    &K) < 0)
			goto out;
		q = info.dim;
		hodge_harm_info_free(&info);
	} else
		q = qin;
	if (hodge_laplacian(c, op, r, dd, &L) < 0 ||
	    hodge_solve_kernel(c, &L, Kin ? Kin : K, q, w, *out, m,
	    &resid) < 0)
		goto out;
	rc = 0;
out:
	if (rc < 0) {
		free(*out);
		*out = NULL;
	}
	hodge_csr_free(&L);
	hodge_csr_free(&Dx);
	free(K);
	free(w);
	free(xk);
	free(t);
	free(ws);
	return rc;
}

/*
 * The Newtonian system with sparse stars, step one, on the rows r keeps
 * (r->n[k] x m arrays): h = H H^T S_{k,X} x, the harmonic part of x (H:
 * q columns, S_{k,X}-orthonormal), and w~ with
 *   L~_{k,X} w~ = S_{k,X} (x - h),
 * L~ = hodge_laplacian's, the substitute S~ in place of S_{k-1}^{-1}.
 * Multiplied by S_{k,X}^{-1} this is the split of x - h into
 * S^{-1} D_k^T S_{k+1} D_k w~ and D_{k-1} u~, u~ = S~ D_{k-1}^T S_k w~:
 * whatever S~ is, the two are the unique parts of x - h, so D_k w~ and
 * D_{k-1} u~ are the true potential's; w~ itself is not.
 */
int
hodge_newton_subst(hodge_ctx *c, const hodge_ops *op,
    const hodge_restrict *r, int k, const double *x, int m, const double *H,
    int q, double *h, double *w)
{
	hodge_csr L;
	hodge_wt W;
	double *t = NULL, *wk = NULL, resid;
	int nx = r->n[k], i, j, a, rc = -1;

	memset(&L, 0, sizeof L);
	if (hodge_wt_make(c, op, r, k, &W) < 0)
		return -1;
	if (!(t = hodge_malloc(c, (size_t)nx * m + 1, sizeof *t)))
		goto out;
	hodge_wt_mul(&W, x, m, t);
	memset(h, 0, (size_t)nx * m * sizeof *h);
	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++) {
			const double *ha = H + (size_t)a * nx;
			double d = 0;
			for (i = 0; i < nx; i++)
				d += ha[i] * t[(size_t)j * nx + i];
			for (i = 0; i < nx; i++)
				h[(size_t)j * nx + i] += d * ha[i];
		}
	for (size_t z = 0; z < (size_t)nx * m; z++)
		t[z] = x[z] - h[z];
	hodge_wt_mul(&W, t, m, w);
	if (!(wk = hodge_star_subst(c, op, r, k, 0)) ||
	    hodge_laplacian(c, op, r, k, &L) < 0 ||
	    hodge_solve_kernel(c, &L, H, q, wk, w, m, &resid) < 0)
		goto out;
	rc = 0;
out:
	hodge_csr_free(&L);
	hodge_wt_free(&W);
	free(t);
	free(wk);
	return rc;
}

/* X -= K K^T W X: off the span of the W-orthonormal K (q columns). */
static void
wt_project(const hodge_wt *W, const double *K, int q, double *X, int m,
    double *t)
{
	int n = W->n, j, a, i;

	hodge_wt_mul(W, X, m, t);
	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++) {
			const double *ka = K + (size_t)a * n;
			double *xj = X + (size_t)j * n, d = 0;
			for (i = 0; i < n; i++)
				d += ka[i] * t[(size_t)j * n + i];
			for (i = 0; i < n; i++)
				xj[i] -= d * ka[i];
		}
}

/* An S_{d,X}-orthonormal basis of the kernel of L_{d,X}, q columns. */
static int
kernel_wt(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r, int d,
    const hodge_wt *W, double **K, int *q)
{
	hodge_harm_info info;

	*K = NULL;
	if (hodge_harm_basis(c, op, d, r->bc, HODGE_HARM_FREE, &info, K) < 0)
		return -1;
	*q = info.dim;
	hodge_harm_info_free(&info);
	return *q > 0 ? hodge_orthonormalize_wt(c, *K, *q, W) : 0;
}

/*
 * The true Newtonian potential with sparse stars, L_{k,X} w = S_{k,X}
 * (x - h) with the true S_{k-1}^{-1} in L, and no inverse formed.  w~ of
 * hodge_newton_subst has the right D_k w~ and D_{k-1} u~ (u~ = S~ g, g =
 * D_{k-1,X}^T S_{k,X} w~); w = w~ + D_{k-1,X} y with
 *   L~_{k-1,X} y = S_{k-1,X} u - g,   u = u~ off its S_{k-1}-harmonic part
 * (which makes the right side orthogonal to the kernel of L~_{k-1}).
 * Then D_{k-1}^T S_k D_{k-1} y = S_{k-1} u' - g, u' = u - D_{k-2} S~'
 * D_{k-2}^T S_{k-1} y: so D_{k-1}^T S_k w = S_{k-1} u', the true delta w
 * is u', and D_{k-1} u' = D_{k-1} u~; L w = L~ w~ follows.  (The S~'
 * term takes the gradient part of u~, so only its harmonic part is
 * removed; without that removal D_{k-1} u' would lose the harmonic
 * field the solver's own projection takes off in the wrong inner
 * product.)  Finally w is made S_{k,X}-orthogonal to H, the kernel of
 * L_{k,X}.  x, *out: on the kept rows.
 */
static int
newton_sparse(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int k, const double *x, int m, const double *Kin, int qin, double **out)
{
	hodge_csr Dm, L;
	hodge_wt Wk, Wm;
	double *H = NULL, *Km = NULL, *h = NULL, *t = NULL, *g = NULL;
	double *u = NULL, *ws = NULL, *wm = NULL, resid;
	int nx = r->n[k], nm = r->n[k - 1], q = qin, qm, rc = -1;
	size_t z, big;

	memset(&Dm, 0, sizeof Dm);
	memset(&L, 0, sizeof L);
	memset(&Wk, 0, sizeof Wk);
	memset(&Wm, 0, sizeof Wm);
	big = (size_t)(nx > nm ? nx : nm) * m + 1;
	*out = hodge_malloc(c, (size_t)nx * m + 1, sizeof **out);
	h = hodge_malloc(c, big, sizeof *h);
	t = hodge_malloc(c, big, sizeof *t);
	g = hodge_malloc(c, (size_t)nm * m + 1, sizeof *g);
	u = hodge_malloc(c, (size_t)nm * m + 1, sizeof *u);
	if (!*out || !h || !t || !g || !u ||
	    hodge_wt_make(c, op, r, k, &Wk) < 0 ||
	    hodge_wt_make(c, op, r, k - 1, &Wm) < 0)
		goto out;
	/* H S_{k,X}-orthonormal again: a basis read from the stream is so
	 * only to its printed digits */
	if (Kin) {
		if (!(H = hodge_malloc(c, (size_t)nx * q + 1, sizeof *H)))
			goto out;
		memcpy(H, Kin, (size_t)nx * q * sizeof *H);
		if (q > 0 && hodge_orthonormalize_wt(c, H, q, &Wk) < 0)
			goto out;
	} else if (kernel_wt(c, op, r, k, &Wk, &H, &q) < 0)
		goto out;
	if (hodge_newton_subst(c, op, r, k, x, m, H, q, h, *out) < 0)
		goto out;
	/* g = D_{k-1,X}^T S_{k,X} w~; u~ = S~ g */
	if (hodge_csr_select(c, &op->D[k - 1], r->map[k], nx, r->map[k - 1],
	    nm, &Dm) < 0 || !(ws = hodge_star_subst(c, op, r, k - 1, 1)))
		goto out;
	hodge_wt_mul(&Wk, *out, m, t);
	hodge_csr_tmul(&Dm, t, m, g);
	for (z = 0; z < (size_t)nm * m; z++)
		u[z] = g[z] * ws[z % nm];
	if (kernel_wt(c, op, r, k - 1, &Wm, &Km, &qm) < 0)
		goto out;
	wt_project(&Wm, Km, qm, u, m, t);
	/* the correction y, in u: L~_{k-1,X} y = S_{k-1,X} u - g */
	hodge_wt_mul(&Wm, u, m, t);
	for (z = 0; z < (size_t)nm * m; z++)
		u[z] = t[z] - g[z];
	if (!(wm = hodge_star_subst(c, op, r, k - 1, 0)) ||
	    hodge_laplacian(c, op, r, k - 1, &L) < 0 ||
	    hodge_solve_kernel(c, &L, Km, qm, wm, u, m, &resid) < 0)
		goto out;
	hodge_csr_mul(&Dm, u, m, t);
	for (z = 0; z < (size_t)nx * m; z++)
		(*out)[z] += t[z];
	wt_project(&Wk, H, q, *out, m, t);
	rc = 0;
out:
	if (rc < 0) {
		free(*out);
		*out = NULL;
	}
	hodge_csr_free(&Dm);
	hodge_csr_free(&L);
	hodge_wt_free(&Wk);
	hodge_wt_free(&Wm);
	free(H);
	free(Km);
	free(h);
	free(t);
	free(g);
	free(u);
	free(ws);
	free(wm);
	return rc;
}

int
hodge_potential_extra(hodge_ctx *c, const hodge_ops *op, int k,
    hodge_extra which, const double *x, int m, const double *Kin, int qin,
    double **out, int *d, hodge_bc *bc)
{
	const hodge_csr *D;
	hodge_restrict r;
	hodge_csr L;
	double *K = NULL, *w = NULL, *full = NULL, resid;
	int nk = op->n[k], q, i, j, n, rc = -1, dd;
	hodge_bc b;

	memset(&L, 0, sizeof L);
	*out = NULL;
	hodge_extra_system(k, which, &dd, &b);
	*d = dd;
	*bc = b;
	if (hodge_restrict_make(c, op, b, NULL, &r) < 0)
		return -1;
	if (dd == k && (hodge_star_sparse(op, k - 1) ||
	    hodge_star_sparse(op, k) || hodge_star_sparse(op, k + 1))) {
		/* x on the kept rows (a normal input's boundary values are
		 * not its own, as with the diagonal stars) */
		double *xk = hodge_malloc(c, (size_t)r.n[k] * m + 1,
		    sizeof *xk);

		rc = -1;
		if (xk) {
			for (j = 0; j < m; j++)
				for (i = 0; i < r.n[k]; i++)
					xk[(size_t)j * r.n[k] + i] =
					    x[(size_t)j * nk + r.idx[k][i]];
			rc = newton_sparse(c, op, &r, k, xk, m, Kin, qin, out);
		}
		free(xk);
		hodge_restrict_free(&r);
		return rc;
	}
	if (dd != k && (hodge_star_sparse(op, 0) || hodge_star_sparse(op, 1) ||
	    hodge_star_sparse(op, 2))) {
		rc = sparse_extra(c, op, &r, k, dd, x, m, Kin, qin, out);
		hodge_restrict_free(&r);
		return rc;
	}
	n = r.n[dd];
	full = hodge_calloc(c, (size_t)op->n[dd] * m + (size_t)nk * m + 1,
	    sizeof *full);
	*out = hodge_malloc(c, (size_t)n * m + 1, sizeof **out);
	if (!full || !*out)
		goto fail;
	if (dd == k) {
		/* Newtonian: S_k x on the kept rows */
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				(*out)[(size_t)j * n + i] = op->S[k][r.idx[k][i]] *
				    x[(size_t)j * nk + r.idx[k][i]];
	} else {
		double *y = full + (size_t)op->n[dd] * m;
		int up = dd > k;	/* D_k x, or D_{k-1}^T S_k x */

		D = up ? &op->D[k] : &op->D[k - 1];
		/* the interior restriction of x where the system is normal */
		for (j = 0; j < m; j++)
			for (i = 0; i < nk; i++)
				y[(size_t)j * nk + i] = (b == HODGE_BC_NORMAL &&
				    op->bnd[k][i]) ? 0 : x[(size_t)j * nk + i] *
				    (up ? 1 : op->S[k][i]);
		if (up)
			hodge_csr_mul(D, y, m, full);
		else
			hodge_csr_tmul(D, y, m, full);
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				(*out)[(size_t)j * n + i] =
				    full[(size_t)j * op->n[dd] + r.idx[dd][i]] *
				    (up ? op->S[dd][r.idx[dd][i]] : 1);
	}
	if (!(w = hodge_malloc(c, n + 1, sizeof *w)))
		goto fail;
	for (i = 0; i < n; i++)
		w[i] = op->S[dd][r.idx[dd][i]];
	if (!Kin) {
		hodge_harm_info info;
		if (hodge_harm_basis(c, op, dd, b, HODGE_HARM_FREE, &info,
		    &K) < 0)
			goto fail;
		q = info.dim;
		hodge_harm_info_free(&info);
	} else
		q = qin;
	/*
	 * The Newtonian right-hand side B = S_k x less S_k h, h = K K^T
	 * S_k x the harmonic part of x in S_k itself (K S_k-orthonormal,
	 * signed weights w): B -= W K K^T B.  The solver's own projection
	 * makes B compatible with |S_k| (solve/solver.c), which for an
	 * indefinite star takes off S_k^{-1} |S_k| K c, not a harmonic
	 * vector: -w t of a 1-form on tests/meshes/torus.msh with -s
	 * circumcentric solved its system to a relative residual of 5e-5
	 * only.  After this, that projection finds nothing to take off.
	 */
	if (dd == k)
		hodge_kproject(Kin ? Kin : K, n, q, w, *out, m, 1);
	if (hodge_laplacian(c, op, &r, dd, &L) < 0 ||
	    hodge_solve_kernel(c, &L, Kin ? Kin : K, q, w, *out, m,
	    &resid) < 0)
		goto fail;
	rc = 0;
fail:
	if (rc < 0) {
		free(*out);
		*out = NULL;
	}
	hodge_restrict_free(&r);
	hodge_csr_free(&L);
	free(K);
	free(w);
	free(full);
	return rc;
}
