/*
 * solve.c - the potentials of the decomposition (paper Sec. 3.7):
 *   1-form V:  L_{0,n} alpha^0 = D_{0,int}^T P1 S1 V,  L_{2,t} beta^2 = S2 D1 V
 *   2-form V:  L_{1,n} alpha^1 = D_{1,int}^T P2 S2 V,  L_{3,t} beta^3 = S3 D2 V
 * and the singular solves they need: a Laplacian whose kernel is known
 * (a harmonic basis, or constants per component) is made definite by
 * dropping as many unknowns as the kernel has dimensions, where the
 * kernel is largest, and the solution is refined on the residual of the
 * singular system itself.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

static int aux_system(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_csr *L, double **rhs, int *nrows);

/* Singular values of the q x q block K[idx, :] (K is n x q). */
static int
block_svd(const double *K, int n, int q, const int *idx, double *sv)
{
	double a[64 * 64], work[64 * 8];
	int i, j, lwork = 64 * 8, info, one = 1;
	double dummy;

	for (j = 0; j < q; j++)
		for (i = 0; i < q; i++)
			a[j * q + i] = K[(size_t)j * n + idx[i]];
	hodge_blas_lock();
	dgesvd_("N", "N", &q, &q, a, &q, sv, &dummy, &one, &dummy, &one, work,
	    &lwork, &info, 1, 1);
	hodge_blas_unlock();
	return info;
}

/*
 * Pins by the size of the kernel's entries: greedy pivoting, the row of
 * largest magnitude of each column after eliminating the rows taken.
 * The paper's heuristic (random sets, lowest block condition) is blind
 * for q = 1, where every block has condition 1: a pin where the kernel
 * vector is tiny makes the pinned solution x_r = x + c k with c ~ 1/k_p
 * huge, and projecting c k away afterwards leaves its rounding errors,
 * eps |x_r|, in the potential (digits lost were 1e-7 of |V| on a torus
 * with a cavity).  Largest entries keep x_r of the size of x.
 * *cond: the condition of the pinned block of K (1 when q = 1).
 */
int
hodge_pick_pins(hodge_ctx *c, const double *K, int n, int q, int *idx,
    double *cond)
{
	enum { MAXQ = 64 };
	double sv[MAXQ], *R;
	int i, j, a;

	*cond = 1;
	if (q == 0)
		return 0;
	if (q > MAXQ)
		return hodge_fail(c, HODGE_ENUM, "kernel of dimension %d: at "
		    "most %d supported", q, MAXQ);
	if (n < q)
		return hodge_fail(c, HODGE_ENUM, "kernel of dimension %d in a "
		    "space of dimension %d", q, n);
	if (!(R = hodge_malloc(c, (size_t)n * q, sizeof *R)))
		return -1;
	memcpy(R, K, (size_t)n * q * sizeof *R);
	for (j = 0; j < q; j++) {
		double *rj = R + (size_t)j * n, big = -1;
		int bi = 0;
		for (i = 0; i < n; i++)
			if (fabs(rj[i]) > big) {
				big = fabs(rj[i]);
				bi = i;
			}
		idx[j] = bi;
		for (a = j + 1; a < q && big > 0; a++) {
			double *ra = R + (size_t)a * n, f = ra[bi] / rj[bi];
			for (i = 0; i < n; i++)
				ra[i] -= f * rj[i];
		}
	}
	free(R);
	if (hodge_blas_reserve(c) < 0)
		return -1;
	if (block_svd(K, n, q, idx, sv) != 0 || !(sv[q - 1] > 0))
		return hodge_fail(c, HODGE_ENUM, "no set of %d unknowns makes "
		    "the kernel block invertible", q);
	*cond = sv[0] / sv[q - 1];
	return 0;
}

void
hodge_potentials_free(hodge_potentials *p)
{
	free(p->alpha);
	free(p->beta);
	free(p->scal);
	free(p->resid);
	memset(p, 0, sizeof *p);
}

/*
 * The right-hand side of beta for a 1-form with a sparse S1, the
 * modified system of Sec. 5.5:
 *   (D2^T S3 D2 + S2 D1 S~ D1^T S2) beta = S2 D1 S~ S1 gamma
 * with S~ the diagonal standing for S1^{-1} (hodge_star_subst, the
 * matrix hodge_laplacian builds) and gamma = V - D0 alpha_t - h_t the
 * coexact part, from the S1-projections on im D0 (L0t alpha_t =
 * D0^T S1 V) and on H_{1,t}.  gamma lies in the image of S1^{-1} D1^T
 * S2 on tangential 2-forms, so D1^T S2 beta = S1 gamma holds exactly
 * whatever S~ is.  rhs: n2 x m.
 */
static int
galerkin_beta_rhs(hodge_ctx *c, const hodge_ops *op, const double *V, int m,
    double *rhs)
{
	hodge_restrict rt;
	hodge_harm_info info;
	hodge_wt W;
	double *at = NULL, *g = NULL, *sg = NULL, *Ht = NULL, *ws = NULL;
	int ne = op->n[1], nv = op->n[0], j, a, i, rc = -1;

	memset(&info, 0, sizeof info);
	memset(&W, 0, sizeof W);
	if (hodge_restrict_make(c, op, HODGE_BC_TANGENTIAL, NULL, &rt) < 0)
		return -1;
	at = hodge_malloc(c, (size_t)nv * m + 1, sizeof *at);
	g = hodge_malloc(c, (size_t)ne * m + 1, sizeof *g);
	sg = hodge_malloc(c, (size_t)ne * m + 1, sizeof *sg);
	if (!at || !g || !sg)
		goto out;
	/* D0 alpha_t, the S1-projection on im D0 */
	hodge_star_apply(op, 1, V, m, sg);
	hodge_csr_tmul(&op->D[0], sg, m, at);
	if (hodge_scalar_solve(c, op, &rt, 0, at, m, NULL, NULL, 0) < 0)
		goto out;
	hodge_csr_mul(&op->D[0], at, m, g);
	for (size_t z = 0; z < (size_t)ne * m; z++)
		g[z] = V[z] - g[z];
	/* minus h_t */
	if (hodge_harm_basis(c, op, 1, HODGE_BC_TANGENTIAL, HODGE_HARM_FREE,
	    &info, &Ht) < 0 || hodge_wt_make(c, op, NULL, 1, &W) < 0)
		goto out;
	for (j = 0; j < m; j++)
		for (a = 0; a < info.dim; a++) {
			const double *h = Ht + (size_t)a * ne;
			double s = hodge_wt_dot(&W, h, V + (size_t)j * ne);
			for (i = 0; i < ne; i++)
				g[(size_t)j * ne + i] -= s * h[i];
		}
	/* S2 D1 S~ S1 gamma */
	if (!(ws = hodge_star_subst(c, op, &rt, 1, 1)))
		goto out;
	hodge_star_apply(op, 1, g, m, sg);
	for (j = 0; j < m; j++)
		for (i = 0; i < ne; i++)
			sg[(size_t)j * ne + i] *= ws[i];
	free(g);
	if (!(g = hodge_malloc(c, (size_t)op->n[2] * m + 1, sizeof *g)))
		goto out;
	hodge_csr_mul(&op->D[1], sg, m, g);
	hodge_star_apply(op, 2, g, m, rhs);
	rc = 0;
out:
	hodge_restrict_free(&rt);
	hodge_harm_info_free(&info);
	hodge_wt_free(&W);
	free(at);
	free(g);
	free(sg);
	free(Ht);
	free(ws);
	return rc;
}

/*
 * The two systems of a k-form V (n_k x m): which = 0 for alpha,
 *   L_{k-1,n} alpha = D_{k-1,int}^T P_k S_k V   (interior (k-1)-simplices),
 * which = 1 for beta,
 *   L_{k+1,t} beta = S_{k+1} D_k V              (all (k+1)-simplices);
 * L and the right-hand side (*rhs, rows x m, allocated) out, and (sp
 * not NULL) L's complex for AMS and ADS (hodge_auxspace_make).
 */
static int
potential_system(hodge_ctx *c, const hodge_ops *op, int k, int which,
    const double *V, int m, hodge_csr *L, double **rhs, int *rows,
    hodge_auxspace *sp)
{
	hodge_restrict r;
	double *sk = NULL, *full = NULL;
	int nk = op->n[k], i, j, n, rc = -1;

	memset(L, 0, sizeof *L);
	if (sp)
		memset(sp, 0, sizeof *sp);
	*rhs = NULL;
	if (hodge_restrict_make(c, op, which ? HODGE_BC_TANGENTIAL :
	    HODGE_BC_NORMAL, NULL, &r) < 0)
		return -1;
	n = *rows = which ? op->n[k + 1] : r.n[k - 1];
	if (!(*rhs = hodge_malloc(c, (size_t)n * m + 1, sizeof **rhs)))
		goto out;
	if (which && k == 1 && hodge_star_sparse(op, 1)) {
		if (galerkin_beta_rhs(c, op, V, m, *rhs) < 0)
			goto out;
	} else if (which) {
		/* S_{k+1} D_k V */
		if (!(full = hodge_malloc(c, (size_t)n * m + 1, sizeof *full)))
			goto out;
		hodge_csr_mul(&op->D[k], V, m, full);
		hodge_star_apply(op, k + 1, full, m, *rhs);
	} else {
		/* S_k V, then P_k: interior rows only; D_{k-1}^T of that,
		 * restricted to the interior (k-1)-simplices */
		sk = hodge_malloc(c, (size_t)nk * m + 1, sizeof *sk);
		full = hodge_malloc(c, (size_t)op->n[k - 1] * m + 1,
		    sizeof *full);
		if (!sk || !full)
			goto out;
		hodge_star_apply(op, k, V, m, sk);
		for (j = 0; j < m; j++)
			for (i = 0; i < nk; i++)
				sk[(size_t)j * nk + i] *= op->bnd[k][i] ? 0 : 1;
		hodge_csr_tmul(&op->D[k - 1], sk, m, full);
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				(*rhs)[(size_t)j * n + i] =
				    full[(size_t)j * op->n[k - 1] +
				    r.idx[k - 1][i]];
	}
	if (n > 0 && (hodge_laplacian(c, op, &r, which ? k + 1 : k - 1,
	    L) < 0 || (sp && hodge_auxspace_make(c, op, &r, which ? k + 1 :
	    k - 1, sp) < 0)))
		goto out;
	rc = 0;
out:
	if (rc < 0) {
		free(*rhs);
		*rhs = NULL;
		hodge_csr_free(L);
		if (sp)
			hodge_auxspace_free(sp);
	}
	hodge_restrict_free(&r);
	free(sk);
	free(full);
	return rc;
}

/*
 * What the potentials cannot do with a sparse star: the tet potentials
 * divide by S3 (diagonal for the Galerkin star too).  The systems that
 * hold the inverse of a sparse star are solved without it: for 1-forms
 * the scalar route has only L_0 = D0^T S1 D0 and products with S1, the
 * paper route's beta the modified system of Sec. 5.5
 * (galerkin_beta_rhs); for 2-forms the tet-graph Laplacians go mixed
 * (galerkin_tet_potential).
 */
static int
sparse_guard(hodge_ctx *c, const hodge_ops *op, int k)
{
	if (k == 2)
		return hodge_star_diagonal(c, op, 3, "the potentials of a "
		    "2-form");
	return 0;
}

/*
 * The tet potentials of a 2-form with a sparse S2, in the mixed form
 * (solve/saddle.c), no S2^{-1}:
 *   beta:   L3t beta = S3 D2 V, i.e. K (S3 beta) = D2 V: f = 0, x = D2 V
 *           on all faces gives g = -S3 beta;
 *   beta_n: the S2-projection of V on the coexact fields of the interior
 *           faces, K_n (S3 beta_n) = D2_int S2_int^{-1} P2 S2 V (with a
 *           diagonal S2 the scalar route's S3 D2_int P2 V): f = P2 S2 V,
 *           x = 0 gives g = S3 beta_n.
 * which: 1 beta, 0 beta_n; out (n3 x m); resid the system's.
 */
static int
galerkin_tet_potential(hodge_ctx *c, const hodge_ops *op, int which,
    const double *V, int m, double *out, double *resid)
{
	hodge_restrict r;
	double *f = NULL, *x = NULL, *sv = NULL, res = 0;
	int nt = op->n[3], nf = op->n[2], j, i, rc = -1;

	if (hodge_restrict_make(c, op, which ? HODGE_BC_TANGENTIAL :
	    HODGE_BC_NORMAL, NULL, &r) < 0)
		return -1;
	if (which) {
		if (!(x = hodge_malloc(c, (size_t)nt * m + 1, sizeof *x)))
			goto out;
		hodge_csr_mul(&op->D[2], V, m, x);
	} else {
		sv = hodge_malloc(c, (size_t)nf * m + 1, sizeof *sv);
		f = hodge_malloc(c, (size_t)r.n[2] * m + 1, sizeof *f);
		if (!sv || !f)
			goto out;
		hodge_star_apply(op, 2, V, m, sv);
		for (j = 0; j < m; j++)
			for (i = 0; i < r.n[2]; i++)
				f[(size_t)j * r.n[2] + i] =
				    sv[(size_t)j * nf + r.idx[2][i]];
	}
	if (hodge_saddle_solve(c, op, &r, f, x, m, NULL, out, &res) < 0)
		goto out;
	for (j = 0; j < m; j++) {
		for (i = 0; i < nt; i++)
			out[(size_t)j * nt + i] *= (which ? -1 : 1) / op->S[3][i];
		resid[j] = res;
	}
	rc = 0;
out:
	hodge_restrict_free(&r);
	free(f);
	free(x);
	free(sv);
	return rc;
}

/*
 * The residual of given tet potentials with a sparse S2 (from a
 * stream), without K: the systems are D2_X c = x with c a sparse
 * solve, so |D2_X c - x| / |x|, for
 *   beta   (which 1): c = S2^{-1} D2^T S3 beta (delta beta), x = D2 V,
 *          all faces;
 *   beta_n (which 0): c = S2_X^{-1} (f - D2_X^T S3 beta_n), f = P2 S2 V,
 *          x = 0, interior faces, relative to |D2_X S2_X^{-1} f|.
 */
static int
galerkin_tet_resid(hodge_ctx *c, const hodge_ops *op, int which,
    const double *V, int m, const double *b, double *resid)
{
	hodge_restrict r;
	hodge_csr Mx, Dx;
	double *t = NULL, *u = NULL, *sv = NULL, *x = NULL, *dc = NULL;
	int nt = op->n[3], nf = op->n[2], n, j, i, rc = -1, w = which ? 1 : 2;

	memset(&Mx, 0, sizeof Mx);
	memset(&Dx, 0, sizeof Dx);
	if (hodge_restrict_make(c, op, which ? HODGE_BC_TANGENTIAL :
	    HODGE_BC_NORMAL, NULL, &r) < 0)
		return -1;
	n = r.n[2];
	t = hodge_malloc(c, (size_t)nt * m + 1, sizeof *t);
	sv = hodge_malloc(c, (size_t)nf * m + 1, sizeof *sv);
	u = hodge_calloc(c, (size_t)n * m * w + 1, sizeof *u);
	x = hodge_calloc(c, (size_t)nt * m + 1, sizeof *x);
	dc = hodge_malloc(c, (size_t)nt * m * w + 1, sizeof *dc);
	if (!t || !sv || !u || !x || !dc ||
	    hodge_csr_select(c, &op->M[2], r.map[2], n, r.map[2], n, &Mx) < 0 ||
	    hodge_csr_select(c, &op->D[2], NULL, 0, r.map[2], n, &Dx) < 0)
		goto out;
	/* u = D2_X^T S3 b (beta), f - D2_X^T S3 b and f alone (beta_n) */
	for (j = 0; j < m; j++)
		for (i = 0; i < nt; i++)
			t[(size_t)j * nt + i] = op->S[3][i] *
			    b[(size_t)j * nt + i];
	hodge_csr_tmul(&Dx, t, m, u);
	if (which)
		hodge_csr_mul(&op->D[2], V, m, x);
	else {
		hodge_star_apply(op, 2, V, m, sv);
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++) {
				double fi = sv[(size_t)j * nf + r.idx[2][i]];
				u[(size_t)j * n + i] = fi - u[(size_t)j * n + i];
				u[(size_t)(m + j) * n + i] = fi;
			}
	}
	if (hodge_mass_solve_once(c, &Mx, u, m * w) < 0)
		goto out;
	hodge_csr_mul(&Dx, u, m * w, dc);
	for (j = 0; j < m; j++) {
		double *d = dc + (size_t)j * nt, nr, nb;
		for (i = 0; i < nt; i++)
			d[i] -= x[(size_t)j * nt + i];
		nr = hodge_norm2(d, nt);
		nb = hodge_norm2(which ? x + (size_t)j * nt :
		    dc + (size_t)(m + j) * nt, nt);
		resid[j] = nb > 0 ? nr / nb : nr;
	}
	rc = 0;
out:
	hodge_restrict_free(&r);
	hodge_csr_free(&Mx);
	hodge_csr_free(&Dx);
	free(t);
	free(u);
	free(sv);
	free(x);
	free(dc);
	return rc;
}

/*
 * alpha^{k-1} on interior (k-1)-simplices and beta^{k+1} on all
 * (k+1)-simplices of the k-form V (n_k x m).  Hker is the S_{k+1}-
 * orthonormal basis of ker L_{k+1,t} for k = 1 (H2t) or of ker L_{k-1,n}
 * (H1n, on interior edges) for k = 2; the other system is definite.
 * Both go through hodge_solve_refined.
 */
int
hodge_potentials_solve(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, const double *Hker, int q, hodge_potentials *p)
{
	hodge_csr L;
	hodge_auxspace sp;
	double *rhs = NULL, *wk = NULL;
	int which, rows, rc = -1;

	memset(p, 0, sizeof *p);
	memset(&sp, 0, sizeof sp);
	if (sparse_guard(c, op, k) < 0)
		return -1;
	p->k = k;
	p->m = m;
	p->route = HODGE_ROUTE_PAPER;
	p->name[0] = "alpha";
	p->name[1] = "beta";
	if (!(p->resid = hodge_calloc(c, 2 * (size_t)m + 1, sizeof *p->resid)))
		goto out;
	for (which = 0; which < 2; which++) {
		/* the singular one: beta for k = 1, alpha for k = 2 */
		int sing = which == (k == 1), kq = sing ? q : 0;
		if (which && k == 2 && hodge_star_sparse(op, 2)) {
			rows = op->n[3];
			if (!(rhs = hodge_malloc(c, (size_t)rows * m + 1,
			    sizeof *rhs)))
				goto out;
			hodge_progress_step(c, p->name[which]);
			if (galerkin_tet_potential(c, op, 1, V, m, rhs,
			    p->resid + (size_t)m) < 0)
				goto out;
			hodge_progress_step(c, NULL);
			p->nb = rows;
			p->beta = rhs;
			rhs = NULL;
			continue;
		}
		if (potential_system(c, op, k, which, V, m, &L, &rhs, &rows,
		    &sp) < 0)
			goto out;
		if (sing && kq > 0) {
			hodge_restrict rn;
			free(wk);
			wk = NULL;
			/* the kernel's weight: any positive diagonal */
			if (hodge_restrict_make(c, op, k == 1 ?
			    HODGE_BC_TANGENTIAL : HODGE_BC_NORMAL, NULL,
			    &rn) < 0)
				goto fail;
			wk = hodge_star_subst(c, op, &rn, k == 1 ? 2 : 1, 0);
			hodge_restrict_free(&rn);
			if (!wk)
				goto fail;
		}
		hodge_progress_step(c, p->name[which]);
		if (rows > 0 && hodge_solve_refined_aux(c, &L, Hker, kq, wk,
		    &sp, rhs, m, p->resid + (size_t)which * m,
		    &p->steps[which]) < 0)
			goto fail;
		hodge_progress_step(c, NULL);
		hodge_csr_free(&L);
		hodge_auxspace_free(&sp);
		if (which) {
			p->nb = rows;
			p->beta = rhs;
		} else {
			p->na = rows;
			p->alpha = rhs;
		}
		rhs = NULL;
	}
	rc = 0;
	goto out;
fail:
	hodge_csr_free(&L);
	hodge_auxspace_free(&sp);
out:
	free(rhs);
	free(wk);
	if (rc < 0)
		hodge_potentials_free(p);
	return rc;
}

/*
 * p->resid of potentials that were not solved here (read from a
 * stream): |b - L x| / |b| of both systems, column by column.
 */
int
hodge_potentials_resid(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_potentials *p)
{
	hodge_csr L;
	double *rhs = NULL, *y = NULL;
	int which, rows, j;

	if (sparse_guard(c, op, k) < 0)
		return -1;
	free(p->resid);
	p->steps[0] = p->steps[1] = 0;
	if (!(p->resid = hodge_calloc(c, 2 * (size_t)m + 1, sizeof *p->resid)))
		return -1;
	for (which = 0; which < 2; which++) {
		/* scalar route: the gradient-side system first (k = 1: alpha,
		 * alpha_t; k = 2: beta_n, beta) */
		int aux = p->route == HODGE_ROUTE_SCALAR &&
		    which == (k == 1 ? 1 : 0), got;
		const double *x = aux ? p->scal : which ? p->beta : p->alpha;
		got = aux ? p->ns : which ? p->nb : p->na;
		if (k == 2 && hodge_star_sparse(op, 2) && (aux || which)) {
			if (got != op->n[3])
				return hodge_fail(c, HODGE_EDATA, "potentials "
				    "of %d rows, the system has %d", got,
				    op->n[3]);
			if (galerkin_tet_resid(c, op, which, V, m, x,
			    p->resid + (size_t)which * m) < 0)
				return -1;
			continue;
		}
		if ((aux ? aux_system(c, op, k, V, m, &L, &rhs, &rows) :
		    potential_system(c, op, k, which, V, m, &L, &rhs,
		    &rows, NULL)) < 0)
			return -1;
		if (rows != got) {
			hodge_csr_free(&L);
			free(rhs);
			return hodge_fail(c, HODGE_EDATA, "potentials of %d "
			    "rows, the system has %d", got, rows);
		}
		if (!(y = hodge_malloc(c, (size_t)rows * m + 1, sizeof *y))) {
			hodge_csr_free(&L);
			free(rhs);
			return -1;
		}
		if (rows > 0 && hodge_symv(c, &L, x, rhs, m, y) < 0) {
			hodge_csr_free(&L);
			free(rhs);
			free(y);
			return -1;
		}
		for (j = 0; j < m; j++) {
			double nb = hodge_norm2(rhs + (size_t)j * rows, rows), nr;
			nr = hodge_norm2(y + (size_t)j * rows, rows);
			p->resid[(size_t)which * m + j] = nb > 0 ? nr / nb : nr;
		}
		hodge_csr_free(&L);
		free(rhs);
		free(y);
		rhs = y = NULL;
	}
	return 0;
}

const char *const hodge_route_name[2] = {"scalar", "paper"};

/*
 * The scalar route's second system (hodge_potentials_scalar): for
 * k = 1 L_{0,t} (all vertices) and D0^T S1 V, for k = 2 L_{3,n} (all
 * tets) and S3 D2 P2^T P2 V; L (unless NULL: the solve builds its own,
 * hodge_scalar_solve) and *rhs (rows x m) allocated.
 */
static int
aux_system(hodge_ctx *c, const hodge_ops *op, int k, const double *V, int m,
    hodge_csr *L, double **rhs, int *nrows)
{
	hodge_restrict r;
	double *tmp;
	int nk = op->n[k], d = k == 1 ? 0 : 3, rows = op->n[d], i, j, rc = -1;
	size_t z;

	if (L)
		memset(L, 0, sizeof *L);
	*nrows = rows;
	*rhs = hodge_malloc(c, (size_t)rows * m + 1, sizeof **rhs);
	tmp = hodge_malloc(c, (size_t)nk * m + 1, sizeof *tmp);
	if (!*rhs || !tmp || hodge_restrict_make(c, op, k == 1 ?
	    HODGE_BC_TANGENTIAL : HODGE_BC_NORMAL, NULL, &r) < 0) {
		free(tmp);
		free(*rhs);
		*rhs = NULL;
		return -1;
	}
	if (k == 1) {
		/* D0^T S1 V */
		hodge_star_apply(op, 1, V, m, tmp);
		hodge_csr_tmul(&op->D[0], tmp, m, *rhs);
	} else {
		/* S3 D2 P2^T P2 V: the boundary faces left out */
		for (j = 0; j < m; j++)
			for (i = 0; i < nk; i++) {
				z = (size_t)j * nk + i;
				tmp[z] = op->bnd[2][i] ? 0 : V[z];
			}
		hodge_csr_mul(&op->D[2], tmp, m, *rhs);
		for (j = 0; j < m; j++)
			for (i = 0; i < rows; i++)
				(*rhs)[(size_t)j * rows + i] *= op->S[3][i];
	}
	if (!L || rows == 0 || hodge_laplacian(c, op, &r, d, L) == 0)
		rc = 0;
	hodge_restrict_free(&r);
	free(tmp);
	if (rc < 0) {
		free(*rhs);
		*rhs = NULL;
	}
	return rc;
}

/*
 * The scalar route (hodge.h, hodge_route).  Every system is a scalar
 * Laplacian: the vertex ones for a 1-form, those of the dual graph of
 * tets for a 2-form; each is set up (factored) once for all m columns.
 *   k = 1: alpha   L_{0,n} alpha = D_{0,int}^T P1 S1 V     (definite)
 *          alpha_t L_{0,t} alpha_t = D0^T S1 V             (constants)
 *   k = 2: beta_n  L_{3,n} beta_n = S3 D_{2,int} P2 V      (constants)
 *          beta    L_{3,t} beta = S3 D2 V                  (definite)
 * The order is that of p->resid: the gradient-side system first.  The
 * two share nothing: hodge_potentials_scalar_one solves one of them
 * into its own members of p, so that two threads may solve both.
 */
int
hodge_potentials_scalar_begin(hodge_ctx *c, const hodge_ops *op, int k,
    int m, hodge_potentials *p)
{
	memset(p, 0, sizeof *p);
	if (sparse_guard(c, op, k) < 0)
		return -1;
	p->k = k;
	p->m = m;
	p->route = HODGE_ROUTE_SCALAR;
	p->name[0] = k == 1 ? "alpha" : "beta_n";
	p->name[1] = k == 1 ? "alpha_t" : "beta";
	if (!(p->resid = hodge_calloc(c, 2 * (size_t)m + 1, sizeof *p->resid)))
		return -1;
	return 0;
}

int
hodge_potentials_scalar_one(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_potentials *p, int which)
{
	hodge_restrict r;
	hodge_csr L;
	double *rhs = NULL, **x;
	int rows, rc = -1;

	memset(&L, 0, sizeof L);
	memset(&r, 0, sizeof r);
	if (k == 2 && hodge_star_sparse(op, 2)) {
		/* both tet potentials in the mixed form: beta (which 1) on
		 * all faces, beta_n (0) on the interior ones */
		x = which ? &p->beta : &p->scal;
		if (!(*x = hodge_malloc(c, (size_t)op->n[3] * m + 1,
		    sizeof **x)))
			return -1;
		*(which ? &p->nb : &p->ns) = op->n[3];
		hodge_progress_step(c, p->name[which]);
		rc = galerkin_tet_potential(c, op, which, V, m, *x,
		    p->resid + (size_t)which * m);
		hodge_progress_step(c, NULL);
		return rc;
	}
	hodge_progress_step(c, p->name[which]);
	if (which == (k == 1 ? 0 : 1)) {
		/* the definite system of the paper's route, as it is */
		if (potential_system(c, op, k, which, V, m, &L, &rhs,
		    &rows, NULL) < 0)
			goto out;
		hodge_phase(c, "assemble", NULL);
		if (rows > 0 && hodge_solve_refined(c, &L, NULL, 0, NULL, rhs,
		    m, p->resid + (size_t)which * m, &p->steps[which]) < 0)
			goto out;
		if (k == 1) {
			p->alpha = rhs;
			p->na = rows;
		} else {
			p->beta = rhs;
			p->nb = rows;
		}
	} else {
		/* the other: L_{0,t} on all vertices or L_{3,n} on all
		 * tets, with the constants per component as kernel (the
		 * system the bases solve: hodge_scalar_solve) */
		if (aux_system(c, op, k, V, m, NULL, &rhs, &rows) < 0 ||
		    hodge_restrict_make(c, op, k == 1 ? HODGE_BC_TANGENTIAL :
		    HODGE_BC_NORMAL, NULL, &r) < 0)
			goto out;
		if (hodge_scalar_solve(c, op, &r, k == 1 ? 0 : 3, rhs, m,
		    p->resid + (size_t)which * m, &p->steps[which], 1) < 0)
			goto out;
		p->scal = rhs;
		p->ns = rows;
	}
	rhs = NULL;
	rc = 0;
out:
	hodge_progress_step(c, NULL);
	hodge_csr_free(&L);
	hodge_restrict_free(&r);
	free(rhs);
	return rc;
}

int
hodge_potentials_scalar(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_potentials *p)
{
	/* one thread: the definite system first, as the paper's route */
	int first = k == 1 ? 0 : 1;

	if (hodge_potentials_scalar_begin(c, op, k, m, p) < 0 ||
	    hodge_potentials_scalar_one(c, op, k, V, m, p, first) < 0 ||
	    hodge_potentials_scalar_one(c, op, k, V, m, p, !first) < 0) {
		hodge_potentials_free(p);
		return -1;
	}
	return 0;
}
