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
	dgesvd_("N", "N", &q, &q, a, &q, sv, &dummy, &one, &dummy, &one, work,
	    &lwork, &info, 1, 1);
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
	if (block_svd(K, n, q, idx, sv) != 0 || !(sv[q - 1] > 0))
		return hodge_fail(c, HODGE_ENUM, "no set of %d unknowns makes "
		    "the kernel block invertible", q);
	*cond = sv[0] / sv[q - 1];
	return 0;
}

/*
 * y = b - L x for m columns (b NULL: y = L x), L symmetric given by its
 * lower triangle (CSR), accumulated in long double: the residual of
 * refinement in extended precision makes the solution accurate to
 * about eps whatever the condition of L (below 1/eps), not to
 * cond(L) eps (Wilkinson's mixed-precision refinement).
 */
static int
symv(hodge_ctx *c, const hodge_csr *L, const double *x, const double *b,
    int m, double *y)
{
	int n = L->nrows, j, r;
	long t;
	long double *acc = hodge_malloc(c, (size_t)n + 1, sizeof *acc);

	if (!acc)
		return -1;
	for (j = 0; j < m; j++) {
		const double *xj = x + (size_t)j * n;
		for (r = 0; r < n; r++)
			acc[r] = b ? -(long double)b[(size_t)j * n + r] : 0;
		for (r = 0; r < n; r++)
			for (t = L->p[r]; t < L->p[r + 1]; t++) {
				int cc = L->j[t];
				acc[r] += (long double)L->x[t] * xj[cc];
				if (cc != r)
					acc[cc] += (long double)L->x[t] * xj[r];
			}
		for (r = 0; r < n; r++)
			y[(size_t)j * n + r] = (double)(b ? -acc[r] : acc[r]);
	}
	free(acc);
	return 0;
}

/* X <- X - W K K^T X (left = 1: Euclidean-orthogonal to K) or
 * X <- X - K K^T W X (left = 0: w-orthogonal to K), m columns. */
static void
kproject(const double *K, int n, int q, const double *w, double *X, int m,
    int left)
{
	int j, a, i;

	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++) {
			const double *k = K + (size_t)a * n;
			double *x = X + (size_t)j * n, s = 0;
			if (left) {
				for (i = 0; i < n; i++)
					s += k[i] * x[i];
				for (i = 0; i < n; i++)
					x[i] -= s * w[i] * k[i];
			} else {
				for (i = 0; i < n; i++)
					s += k[i] * w[i] * x[i];
				for (i = 0; i < n; i++)
					x[i] -= s * k[i];
			}
		}
}

static double
norm2(const double *x, int n)
{
	double s = 0;
	int i;

	for (i = 0; i < n; i++)
		s += x[i] * x[i];
	return sqrt(s);
}

/*
 * Solve L X = B for m columns, L (lower CSR, n x n) symmetric positive
 * semi-definite with the kernel spanned by the columns of K (n x q,
 * orthonormal in diag(w); q = 0, K and w NULL: L definite).
 *   1. B is made compatible, B - W K K^T B (Euclidean-orthogonal to K);
 *   2. q unknowns where the kernel is largest are pinned to 0 and the
 *      rest factored by Cholesky: a solver of L x = r for compatible r,
 *      up to a kernel component;
 *   3. iterative refinement on the true residual of the singular
 *      system: R = B - L X, projected like B, X += solve(R) made
 *      w-orthogonal to K, for as long as |R| keeps decreasing (by 2
 *      at least; at most 10 steps); each column keeps its best X.
 * X comes out w-orthogonal to K, the canonical solution.  resid (m,
 * may be NULL): |B - L X| / |B| per column, B the compatible one (0
 * when B is 0); *steps: the refinement solves done after the first.
 */
int
hodge_solve_refined(hodge_ctx *c, const hodge_csr *L, const double *K,
    int q, const double *w, double *B, int m, double *resid, int *steps)
{
	enum { MAXSTEPS = 10 };
	int n = L->nrows, *idx = NULL, *map = NULL, nr, i, j, a, rc = -1;
	int it, more;
	double *Br = NULL, *Kc = NULL, *B0 = NULL, *X = NULL, *R = NULL;
	double *nb = NULL, *best = NULL, *last = NULL, cond;
	unsigned char *done = NULL;
	int *ex = NULL;
	hodge_factor *F = NULL;
	hodge_csr Lr;
	size_t nm = (size_t)n * m, z;

	memset(&Lr, 0, sizeof Lr);
	if (steps)
		*steps = 0;
	if (n == 0 || m == 0)
		return 0;
	idx = hodge_malloc(c, q + 1, sizeof *idx);
	map = hodge_malloc(c, n + 1, sizeof *map);
	Kc = hodge_malloc(c, (size_t)n * q + 1, sizeof *Kc);
	B0 = hodge_malloc(c, nm, sizeof *B0);
	X = hodge_calloc(c, nm, sizeof *X);
	R = hodge_malloc(c, nm, sizeof *R);
	nb = hodge_malloc(c, m, sizeof *nb);
	best = hodge_malloc(c, m, sizeof *best);
	last = hodge_malloc(c, m, sizeof *last);
	done = hodge_calloc(c, m, 1);
	ex = hodge_calloc(c, m, sizeof *ex);
	if (!idx || !map || !Kc || !B0 || !X || !R || !nb || !best || !last ||
	    !done || !ex)
		goto out;
	/* the basis as given may have lost some orthonormality */
	if (q > 0) {
		memcpy(Kc, K, (size_t)n * q * sizeof *Kc);
		if (hodge_orthonormalize(c, Kc, n, q, w) < 0 ||
		    hodge_pick_pins(c, Kc, n, q, idx, &cond) < 0)
			goto out;
	}
	/* Power-of-2 scaling of each column to a largest entry in [1/2, 1):
	 * exact (the solution scales back bit for bit), and the squares of
	 * the residual norms never overflow or underflow.  A column that is
	 * not finite came from an overflow upstream: an error, not zeros. */
	for (j = 0; j < m; j++) {
		double amax = 0;

		for (i = 0; i < n; i++) {
			double v = fabs(B[(size_t)j * n + i]);
			if (!(v <= DBL_MAX)) {
				hodge_fail(c, HODGE_ENUM, "the right-hand side "
				    "(column %d, row %d) is not finite: an "
				    "overflow in its assembly", j + 1, i + 1);
				goto out;
			}
			if (v > amax)
				amax = v;
		}
		ex[j] = 0;
		if (amax > 0)
			frexp(amax, &ex[j]);
		for (i = 0; i < n; i++)
			B[(size_t)j * n + i] = ldexp(B[(size_t)j * n + i],
			    -ex[j]);
	}
	memcpy(B0, B, nm * sizeof *B0);
	kproject(Kc, n, q, w, B0, m, 1);
	for (i = 0; i < n; i++)
		map[i] = 0;
	for (a = 0; a < q; a++)
		map[idx[a]] = -1;
	for (nr = 0, i = 0; i < n; i++)
		if (map[i] == 0)
			map[i] = nr++;
	if (!(Br = hodge_malloc(c, (size_t)nr * m + 1, sizeof *Br)))
		goto out;
	if (nr > 0 && (hodge_csr_select(c, L, map, nr, map, nr, &Lr) < 0 ||
	    !(F = hodge_factor_chol(c, &Lr, 0, NULL))))
		goto out;
	memcpy(R, B0, nm * sizeof *R);
	for (j = 0; j < m; j++) {
		nb[j] = norm2(B0 + (size_t)j * n, n);
		last[j] = best[j] = nb[j];
		done[j] = !(nb[j] > 0);
	}
	for (it = 0, more = 1; more && it <= MAXSTEPS; it++) {
		/* the correction: R, pinned solve, scattered, w-orthogonal */
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				if (map[i] >= 0)
					Br[(size_t)j * nr + map[i]] =
					    R[(size_t)j * n + i];
		if (nr > 0 && hodge_factor_solve(c, F, Br, m) < 0)
			goto out;
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				R[(size_t)j * n + i] = map[i] >= 0 ?
				    Br[(size_t)j * nr + map[i]] : 0;
		kproject(Kc, n, q, w, R, m, 0);
		/* X + correction in B, its residual in R */
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++) {
				z = (size_t)j * n + i;
				B[z] = X[z] + R[z];
			}
		if (symv(c, L, B, B0, m, R) < 0)
			goto out;
		kproject(Kc, n, q, w, R, m, 1);
		for (more = 0, j = 0; j < m; j++) {
			double r = norm2(R + (size_t)j * n, n);
			if (done[j])
				continue;
			if (r < best[j]) {
				memcpy(X + (size_t)j * n, B + (size_t)j * n,
				    n * sizeof *X);
				best[j] = r;
			}
			if (r < 0.5 * last[j] && r > 0)
				more = 1;
			else
				done[j] = 1;
			last[j] = r;
		}
		if (steps && it > 0)
			*steps = it;
		/* a column still going took its X + correction: R is
		 * its residual for the next step */
	}
	memcpy(B, X, nm * sizeof *B);
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			B[(size_t)j * n + i] = ldexp(B[(size_t)j * n + i], ex[j]);
	if (resid)
		for (j = 0; j < m; j++)
			resid[j] = nb[j] > 0 ? best[j] / nb[j] : 0;
	rc = 0;
out:
	hodge_factor_free(F);
	hodge_csr_free(&Lr);
	free(idx);
	free(map);
	free(Br);
	free(Kc);
	free(B0);
	free(X);
	free(R);
	free(nb);
	free(best);
	free(last);
	free(done);
	free(ex);
	return rc;
}

/* hodge_solve_refined, the worst relative residual of the m columns in
 * *resid. */
int
hodge_solve_kernel(hodge_ctx *c, const hodge_csr *L, const double *K, int q,
    const double *w, double *B, int m, double *resid)
{
	double *r = hodge_malloc(c, m + 1, sizeof *r);
	int j, rc;

	*resid = 0;
	if (!r)
		return -1;
	rc = hodge_solve_refined(c, L, K, q, w, B, m, r, NULL);
	for (j = 0; rc == 0 && j < m; j++)
		if (r[j] > *resid)
			*resid = r[j];
	free(r);
	return rc;
}

void
hodge_potentials_free(hodge_potentials *p)
{
	free(p->alpha);
	free(p->beta);
	free(p->resid);
	memset(p, 0, sizeof *p);
}

/*
 * The two systems of a k-form V (n_k x m): which = 0 for alpha,
 *   L_{k-1,n} alpha = D_{k-1,int}^T P_k S_k V   (interior (k-1)-simplices),
 * which = 1 for beta,
 *   L_{k+1,t} beta = S_{k+1} D_k V              (all (k+1)-simplices);
 * L and the right-hand side (*rhs, rows x m, allocated) out.
 */
static int
potential_system(hodge_ctx *c, const hodge_ops *op, int k, int which,
    const double *V, int m, hodge_csr *L, double **rhs, int *rows)
{
	hodge_restrict r;
	double *sk = NULL, *full = NULL;
	int nk = op->n[k], i, j, n, rc = -1;

	memset(L, 0, sizeof *L);
	*rhs = NULL;
	if (hodge_restrict_make(c, op, which ? HODGE_BC_TANGENTIAL :
	    HODGE_BC_NORMAL, NULL, &r) < 0)
		return -1;
	n = *rows = which ? op->n[k + 1] : r.n[k - 1];
	if (!(*rhs = hodge_malloc(c, (size_t)n * m + 1, sizeof **rhs)))
		goto out;
	if (which) {
		hodge_csr_mul(&op->D[k], V, m, *rhs);
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				(*rhs)[(size_t)j * n + i] *= op->S[k + 1][i];
	} else {
		/* S_k V, then P_k: interior rows only; D_{k-1}^T of that,
		 * restricted to the interior (k-1)-simplices */
		sk = hodge_malloc(c, (size_t)nk * m + 1, sizeof *sk);
		full = hodge_malloc(c, (size_t)op->n[k - 1] * m + 1,
		    sizeof *full);
		if (!sk || !full)
			goto out;
		for (j = 0; j < m; j++)
			for (i = 0; i < nk; i++)
				sk[(size_t)j * nk + i] = op->S[k][i] *
				    V[(size_t)j * nk + i] *
				    (op->bnd[k][i] ? 0 : 1);
		hodge_csr_tmul(&op->D[k - 1], sk, m, full);
		for (j = 0; j < m; j++)
			for (i = 0; i < n; i++)
				(*rhs)[(size_t)j * n + i] =
				    full[(size_t)j * op->n[k - 1] +
				    r.idx[k - 1][i]];
	}
	if (n > 0 && hodge_laplacian(c, op, &r, which ? k + 1 : k - 1, L) < 0)
		goto out;
	rc = 0;
out:
	if (rc < 0) {
		free(*rhs);
		*rhs = NULL;
		hodge_csr_free(L);
	}
	hodge_restrict_free(&r);
	free(sk);
	free(full);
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
	double *rhs = NULL, *wk = NULL;
	int which, rows, i, rc = -1;

	memset(p, 0, sizeof *p);
	p->k = k;
	p->m = m;
	if (!(p->resid = hodge_calloc(c, 2 * (size_t)m + 1, sizeof *p->resid)))
		goto out;
	for (which = 0; which < 2; which++) {
		/* the singular one: beta for k = 1, alpha for k = 2 */
		int sing = which == (k == 1), kq = sing ? q : 0;
		if (potential_system(c, op, k, which, V, m, &L, &rhs, &rows) < 0)
			goto out;
		if (sing && kq > 0) {
			hodge_restrict rn;
			free(wk);
			if (!(wk = hodge_malloc(c, rows + 1, sizeof *wk)))
				goto fail;
			if (k == 1)
				memcpy(wk, op->S[2], rows * sizeof *wk);
			else {
				if (hodge_restrict_make(c, op, HODGE_BC_NORMAL,
				    NULL, &rn) < 0)
					goto fail;
				for (i = 0; i < rows; i++)
					wk[i] = op->S[1][rn.idx[1][i]];
				hodge_restrict_free(&rn);
			}
		}
		if (rows > 0 && hodge_solve_refined(c, &L, Hker, kq, wk, rhs, m,
		    p->resid + (size_t)which * m, &p->steps[which]) < 0)
			goto fail;
		hodge_csr_free(&L);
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

	free(p->resid);
	p->steps[0] = p->steps[1] = 0;
	if (!(p->resid = hodge_calloc(c, 2 * (size_t)m + 1, sizeof *p->resid)))
		return -1;
	for (which = 0; which < 2; which++) {
		const double *x = which ? p->beta : p->alpha;
		if (potential_system(c, op, k, which, V, m, &L, &rhs, &rows) < 0)
			return -1;
		if (rows != (which ? p->nb : p->na)) {
			hodge_csr_free(&L);
			free(rhs);
			return hodge_fail(c, HODGE_EDATA, "potentials of %d "
			    "rows, the system has %d", which ? p->nb : p->na,
			    rows);
		}
		if (!(y = hodge_malloc(c, (size_t)rows * m + 1, sizeof *y))) {
			hodge_csr_free(&L);
			free(rhs);
			return -1;
		}
		if (rows > 0 && symv(c, &L, x, rhs, m, y) < 0) {
			hodge_csr_free(&L);
			free(rhs);
			free(y);
			return -1;
		}
		for (j = 0; j < m; j++) {
			double nb = norm2(rhs + (size_t)j * rows, rows), nr;
			nr = norm2(y + (size_t)j * rows, rows);
			p->resid[(size_t)which * m + j] = nb > 0 ? nr / nb : nr;
		}
		hodge_csr_free(&L);
		free(rhs);
		free(y);
		rhs = y = NULL;
	}
	return 0;
}
