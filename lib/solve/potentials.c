/*
 * solve.c - the potentials of the decomposition (paper Sec. 3.7):
 *   1-form V:  L_{0,n} alpha^0 = D_{0,int}^T P1 S1 V,  L_{2,t} beta^2 = S2 D1 V
 *   2-form V:  L_{1,n} alpha^1 = D_{1,int}^T P2 S2 V,  L_{3,t} beta^3 = S3 D2 V
 * and the singular solves they need: a Laplacian whose kernel is known
 * (a harmonic basis, or constants per component) is made definite by
 * dropping as many well-chosen unknowns as the kernel has dimensions.
 */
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

static uint64_t
rng(uint64_t *s)
{
	*s ^= *s << 13;
	*s ^= *s >> 7;
	*s ^= *s << 17;
	return *s;
}

/*
 * The paper's heuristic: 10q random index sets; among those whose
 * determinant is above the lowest 10%, the one of lowest condition
 * number, stopping early below 5.  Random sets can miss (a component
 * without an index, a field that is tiny there): then greedy pivoting,
 * the row of largest norm after projecting out the rows taken.
 */
int
hodge_pick_pins(hodge_ctx *c, const double *K, int n, int q, int *idx,
    double *cond)
{
	enum { MAXQ = 64 };
	int trials = 10 * q, t, i, j, best = -1;
	int (*sets)[MAXQ] = NULL;
	double *conds = NULL, *dets = NULL, sv[MAXQ], lowdet;

	uint64_t seed = 0x9e3779b97f4a7c15ULL;

	*cond = 1;
	if (q == 0)
		return 0;
	if (q > MAXQ)
		return hodge_fail(c, HODGE_ENUM, "kernel of dimension %d: at "
		    "most %d supported", q, MAXQ);
	if (n < q)
		return hodge_fail(c, HODGE_ENUM, "kernel of dimension %d in a "
		    "space of dimension %d", q, n);
	sets = hodge_malloc(c, trials, sizeof *sets);
	conds = hodge_malloc(c, trials, sizeof *conds);
	dets = hodge_malloc(c, trials, sizeof *dets);
	if (!sets || !conds || !dets)
		goto fail;
	for (t = 0; t < trials; t++) {
		for (i = 0; i < q; i++) {
			int x, dup;
			do {
				x = (int)(rng(&seed) % (uint64_t)n);
				for (dup = 0, j = 0; j < i; j++)
					dup |= sets[t][j] == x;
			} while (dup);
			sets[t][i] = x;
		}
		if (block_svd(K, n, q, sets[t], sv) != 0 || !(sv[q - 1] > 0)) {
			conds[t] = INFINITY;
			dets[t] = 0;
		} else {
			conds[t] = sv[0] / sv[q - 1];
			for (dets[t] = 1, i = 0; i < q; i++)
				dets[t] *= sv[i];
		}
		if (conds[t] < 5) {
			best = t;
			break;
		}
	}
	if (best < 0) {
		/* the 10% quantile of |det| */
		int below;
		lowdet = 0;
		for (t = 0; t < trials; t++) {
			for (below = 0, i = 0; i < trials; i++)
				below += dets[i] < dets[t];
			if (below <= trials / 10 && dets[t] > lowdet)
				lowdet = dets[t];
		}
		for (t = 0; t < trials; t++)
			if (dets[t] >= lowdet && (best < 0 ||
			    conds[t] < conds[best]))
				best = t;
	}
	if (best >= 0 && conds[best] < 1e6) {
		memcpy(idx, sets[best], q * sizeof *idx);
		*cond = conds[best];
	} else {
		/* greedy pivoting: column operations keep the rows'
		 * independence; take the largest entry of each column */
		double *R = hodge_malloc(c, (size_t)n * q, sizeof *R);
		if (!R)
			goto fail;
		memcpy(R, K, (size_t)n * q * sizeof *R);
		for (j = 0; j < q; j++) {
			double *rj = R + (size_t)j * n, big = -1;
			int bi = 0, a;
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
		if (block_svd(K, n, q, idx, sv) != 0 || !(sv[q - 1] > 0)) {
			hodge_fail(c, HODGE_ENUM, "no set of %d unknowns makes "
			    "the kernel block invertible", q);
			goto fail;
		}
		*cond = sv[0] / sv[q - 1];
	}
	free(sets);
	free(conds);
	free(dets);
	return 0;
fail:
	free(sets);
	free(conds);
	free(dets);
	return -1;
}

/*
 * Solve L X = B for m columns, L (lower CSR, n x n) singular with the
 * kernel spanned by the columns of K (n x q), orthonormal in diag(w):
 * B is made compatible (B - W K K^T B, Euclidean-orthogonal to K), q
 * pinned unknowns are set to 0 and the rest solved by Cholesky; then X
 * is made w-orthogonal to K (X - K K^T W X), the canonical solution.
 */
int
hodge_solve_kernel(hodge_ctx *c, const hodge_csr *L, const double *K, int q,
    const double *w, double *B, int m, double *cond)
{
	int n = L->nrows, *idx = NULL, *map = NULL, nr, i, j, a, rc = -1;
	double *Br = NULL, *coef = NULL;
	hodge_factor *F = NULL;
	hodge_csr Lr;

	memset(&Lr, 0, sizeof Lr);
	*cond = 1;
	idx = hodge_malloc(c, q + 1, sizeof *idx);
	map = hodge_malloc(c, n + 1, sizeof *map);
	coef = hodge_malloc(c, (size_t)q * m + 1, sizeof *coef);
	if (!idx || !map || !coef)
		goto out;
	if (hodge_pick_pins(c, K, n, q, idx, cond) < 0)
		goto out;
	/* B <- B - W K (K^T B) */
	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++) {
			double s = 0;
			for (i = 0; i < n; i++)
				s += K[(size_t)a * n + i] * B[(size_t)j * n + i];
			coef[(size_t)j * q + a] = s;
		}
	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++)
			for (i = 0; i < n; i++)
				B[(size_t)j * n + i] -= w[i] *
				    K[(size_t)a * n + i] * coef[(size_t)j * q + a];
	for (i = 0; i < n; i++)
		map[i] = 0;
	for (a = 0; a < q; a++)
		map[idx[a]] = -1;
	for (nr = 0, i = 0; i < n; i++)
		if (map[i] == 0)
			map[i] = nr++;
	if (!(Br = hodge_malloc(c, (size_t)nr * m + 1, sizeof *Br)))
		goto out;
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			if (map[i] >= 0)
				Br[(size_t)j * nr + map[i]] = B[(size_t)j * n + i];
	if (nr > 0 && (hodge_csr_select(c, L, map, nr, map, nr, &Lr) < 0 ||
	    !(F = hodge_factor_chol(c, &Lr, 0, NULL)) ||
	    hodge_factor_solve(c, F, Br, m) < 0))
		goto out;
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			B[(size_t)j * n + i] = map[i] >= 0 ?
			    Br[(size_t)j * nr + map[i]] : 0;
	/* X <- X - K (K^T W X) */
	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++) {
			double s = 0;
			for (i = 0; i < n; i++)
				s += K[(size_t)a * n + i] * w[i] *
				    B[(size_t)j * n + i];
			for (i = 0; i < n; i++)
				B[(size_t)j * n + i] -= s * K[(size_t)a * n + i];
		}
	rc = 0;
out:
	hodge_factor_free(F);
	hodge_csr_free(&Lr);
	free(idx);
	free(map);
	free(Br);
	free(coef);
	return rc;
}

void
hodge_potentials_free(hodge_potentials *p)
{
	free(p->alpha);
	free(p->beta);
	memset(p, 0, sizeof *p);
}

/*
 * alpha^{k-1} on interior (k-1)-simplices and beta^{k+1} on all
 * (k+1)-simplices of the k-form V (n_k x m).  Hker is the S_{k+1}-
 * orthonormal basis of ker L_{k+1,t} for k = 1 (H2t) or of ker L_{k-1,n}
 * (H1n, on interior edges) for k = 2; the other system is definite.
 */
int
hodge_potentials_solve(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, const double *Hker, int q, hodge_potentials *p)
{
	hodge_restrict rn, rt;
	hodge_csr La, Lb;
	hodge_factor *F = NULL;
	double *sk = NULL, *wk = NULL, *rhs = NULL;
	int na, nb, nk = op->n[k], i, j, rc = -1;
	const hodge_csr *Dm = &op->D[k - 1], *Dk = &op->D[k];

	memset(p, 0, sizeof *p);
	memset(&La, 0, sizeof La);
	memset(&Lb, 0, sizeof Lb);
	memset(&rt, 0, sizeof rt);
	if (hodge_restrict_make(c, op, HODGE_BC_NORMAL, NULL, &rn) < 0 ||
	    hodge_restrict_make(c, op, HODGE_BC_TANGENTIAL, NULL, &rt) < 0)
		goto out;
	p->k = k;
	p->m = m;
	na = p->na = rn.n[k - 1];
	nb = p->nb = op->n[k + 1];
	p->alpha = hodge_calloc(c, (size_t)na * m + 1, sizeof *p->alpha);
	p->beta = hodge_calloc(c, (size_t)nb * m + 1, sizeof *p->beta);
	sk = hodge_malloc(c, (size_t)nk * m + 1, sizeof *sk);
	if (!p->alpha || !p->beta || !sk)
		goto out;
	/* S_k V, then P_k: interior rows only */
	for (j = 0; j < m; j++)
		for (i = 0; i < nk; i++)
			sk[(size_t)j * nk + i] = op->S[k][i] *
			    V[(size_t)j * nk + i] * (op->bnd[k][i] ? 0 : 1);
	/* alpha: rhs = D_{k-1,int}^T P_k S_k V, i.e. D_{k-1}^T (P^T P S V)
	 * restricted to the interior (k-1)-simplices */
	if (!(rhs = hodge_malloc(c, (size_t)op->n[k - 1] * m + 1,
	    sizeof *rhs)))
		goto out;
	hodge_csr_tmul(Dm, sk, m, rhs);
	for (j = 0; j < m; j++)
		for (i = 0; i < na; i++)
			p->alpha[(size_t)j * na + i] =
			    rhs[(size_t)j * op->n[k - 1] + rn.idx[k - 1][i]];
	if (na > 0 && hodge_laplacian(c, op, &rn, k - 1, &La) < 0)
		goto out;
	if (na > 0 && k == 1) {
		/* L_{0,n} is definite */
		if (!(F = hodge_factor_chol(c, &La, 0, NULL)) ||
		    hodge_factor_solve(c, F, p->alpha, m) < 0)
			goto out;
	} else if (na > 0) {
		/* L_{1,n}: kernel H1n */
		if (!(wk = hodge_malloc(c, na, sizeof *wk)))
			goto out;
		for (i = 0; i < na; i++)
			wk[i] = op->S[1][rn.idx[1][i]];
		if (hodge_solve_kernel(c, &La, Hker, q, wk, p->alpha, m,
		    &p->cond) < 0)
			goto out;
	}
	/* beta: rhs = S_{k+1} D_k V */
	hodge_csr_mul(Dk, V, m, p->beta);
	for (j = 0; j < m; j++)
		for (i = 0; i < nb; i++)
			p->beta[(size_t)j * nb + i] *= op->S[k + 1][i];
	if (hodge_laplacian(c, op, &rt, k + 1, &Lb) < 0)
		goto out;
	if (k == 2) {
		/* L_{3,t} is definite */
		hodge_factor_free(F);
		if (!(F = hodge_factor_chol(c, &Lb, 0, NULL)) ||
		    hodge_factor_solve(c, F, p->beta, m) < 0)
			goto out;
	} else if (hodge_solve_kernel(c, &Lb, Hker, q, op->S[2], p->beta, m,
	    &p->cond) < 0)
		goto out;
	rc = 0;
out:
	hodge_factor_free(F);
	hodge_csr_free(&La);
	hodge_csr_free(&Lb);
	hodge_restrict_free(&rn);
	hodge_restrict_free(&rt);
	free(sk);
	free(wk);
	free(rhs);
	if (rc < 0)
		hodge_potentials_free(p);
	return rc;
}
