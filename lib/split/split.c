/*
 * split.c - the five parts of a k-form V (k = 1, 2; paper Sec. 3.7):
 *   d alpha    = D_{k-1} P_{k-1}^T alpha        (exact, alpha = 0 on the boundary)
 *   delta beta = S_k^{-1} D_k^T S_{k+1} beta    (coexact, beta tangential;
 *                S_k^{-1} a sparse solve when S_k is not diagonal)
 *   h_t        = H_{k,t} H_{k,t}^T S_k V
 *   h_n        = P_k^T H_{k,n} H_{k,n}^T P_k S_k V
 *   eta        = V - the other four             (exact and coexact)
 * with the checks of the report: energies, pairwise S_k-inner products,
 * and how closed and coclosed eta is.
 */
#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdlib.h>
#include <string.h>

#include "impl.h"

const char *const hodge_part_name[HODGE_NPARTS] = {
	"d_alpha", "delta_beta", "h_t", "h_n", "eta"
};

void
hodge_split_free(hodge_split *s)
{
	int i;

	for (i = 0; i < HODGE_NPARTS; i++)
		free(s->part[i]);
	free(s->energy);
	free(s->inner);
	free(s->eta_curl);
	free(s->eta_div);
	free(s->resid);
	memset(s, 0, sizeof *s);
}

/* H H^T S x for the m columns of x (n rows), into y (n x m); H has nh
 * rows, those idx names (idx NULL: nh = n, all of them), and W is S on
 * them.  The coefficient h^T S x is (S^T h) . x: one product with a
 * sparse S per basis vector, not one per column (16 fields at 1M tets:
 * 32 products with S1 before).  For a diagonal S the products are those
 * of h_i w_i x_i as before; with idx, x and y are read and written in
 * place (no copies of the interior rows: 0.27 GB for 16 fields at 1M). */
static int
project(hodge_ctx *c, const double *H, int nh, const int *idx, int n, int q,
    const hodge_wt *W, const double *x, int m, double *y)
{
	double *Sh;
	int j, a, i;

	memset(y, 0, (size_t)n * m * sizeof *y);
	if (q == 0)
		return 0;
	if (!(Sh = hodge_malloc(c, (size_t)nh * q, sizeof *Sh)))
		return -1;
	for (a = 0; a < q; a++) {
		const double *h = H + (size_t)a * nh;
		double *sh = Sh + (size_t)a * nh;

		if (W->M.p)
			hodge_csr_tmul(&W->M, h, 1, sh);
		else
			for (i = 0; i < nh; i++)
				sh[i] = h[i] * W->w[i];
	}
	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++) {
			const double *h = H + (size_t)a * nh, *sh = Sh +
			    (size_t)a * nh, *xj = x + (size_t)j * n;
			double *yj = y + (size_t)j * n, d = 0;

			if (!idx) {
				d = hodge_dot(sh, xj, nh);
				for (i = 0; i < nh; i++)
					yj[i] += d * h[i];
				continue;
			}
			for (i = 0; i < nh; i++)
				d += sh[i] * xj[idx[i]];
			for (i = 0; i < nh; i++)
				yj[idx[i]] += d * h[i];
		}
	free(Sh);
	return 0;
}

/* Sum of squares of x (entries with skip[i] set left out). */
static long double
sumsq(const double *x, int n, const unsigned char *skip)
{
	long double s = 0;
	int i;

	for (i = 0; i < n; i++)
		if (!skip || !skip[i])
			s += (long double)x[i] * x[i];
	return s;
}

/*
 * The parts the scalar route does not solve for, from the projections
 * it has (hodge.h, hodge_route; every projection S_k-orthogonal):
 *  k = 1: D0 alpha_t is the projection of V on im D0 = d alpha + h_n +
 *         eta (h_n = D0 phi, phi constant on each boundary component;
 *         eta exact), and V - D0 alpha_t is coclosed at every vertex,
 *         so it is delta beta + h_t:
 *           delta beta = V - D0 alpha_t - h_t,
 *           eta (left for the caller) = D0 alpha_t - d alpha - h_n;
 *  k = 2: the interior faces split as im D_{1,int} (+) im S2^{-1}
 *         D_{2,int}^T S3 (+) H_{2,n} (the relative complex), and d alpha
 *         lives on them, so with c_n = S2^{-1} D_{2,int}^T S3 beta_n:
 *           d alpha = P2^T (P2 V - c_n - h_n).
 * Called with d alpha (k = 1) or delta beta (k = 2), h_t, h_n in place.
 */
/*
 * d alpha of the scalar route for a sparse S2: the interior faces with
 * the inner product of S2_int = P2 S2 P2^T, onto which V projects (in
 * S2) as S2_int^{-1} P2 S2 V; less the coexact c_n = S2_int^{-1}
 * D2_int^T S3 beta_n and h_n:
 *   d alpha = P2^T (S2_int^{-1} (P2 S2 V - D2_int^T S3 beta_n) - h_n),
 * one sparse solve with S2_int (refined).  g: D2^T S3 beta_n (all
 * faces).
 */
static int
sparse_dalpha(hodge_ctx *c, const hodge_ops *op, const double *V, int m,
    const double *g, hodge_split *s)
{
	hodge_restrict rn;
	hodge_csr Mi;
	double *sv = NULL, *u = NULL;
	int nf = op->n[2], ni, j, i, rc = -1;

	memset(&Mi, 0, sizeof Mi);
	if (hodge_restrict_make(c, op, HODGE_BC_NORMAL, NULL, &rn) < 0)
		return -1;
	ni = rn.n[2];
	sv = hodge_malloc(c, (size_t)nf * m + 1, sizeof *sv);
	u = hodge_malloc(c, (size_t)ni * m + 1, sizeof *u);
	if (!sv || !u || hodge_csr_select(c, &op->M[2], rn.map[2], ni,
	    rn.map[2], ni, &Mi) < 0)
		goto out;
	hodge_star_apply(op, 2, V, m, sv);
	for (j = 0; j < m; j++)
		for (i = 0; i < ni; i++) {
			size_t x = (size_t)j * nf + rn.idx[2][i];
			u[(size_t)j * ni + i] = sv[x] - g[x];
		}
	hodge_progress_step(c, "d_alpha");
	if (hodge_mass_solve_once(c, &Mi, u, m) < 0)
		goto out;
	hodge_progress_step(c, NULL);
	for (j = 0; j < m; j++)
		for (i = 0; i < ni; i++) {
			size_t x = (size_t)j * nf + rn.idx[2][i];
			s->part[0][x] = u[(size_t)j * ni + i] - s->part[3][x];
		}
	rc = 0;
out:
	hodge_restrict_free(&rn);
	hodge_csr_free(&Mi);
	free(sv);
	free(u);
	return rc;
}

static int
scalar_parts(hodge_ctx *c, const hodge_ops *op, int k, const double *V,
    int m, const hodge_potentials *p, hodge_split *s)
{
	int n = op->n[k], j, i, nf = op->n[2];
	size_t x;
	double *g, *t;

	if (!p->scal || p->ns != op->n[k == 1 ? 0 : 3])
		return hodge_fail(c, HODGE_EDATA, "scalar potentials of %d "
		    "rows, expected %d", p->ns, op->n[k == 1 ? 0 : 3]);
	if (k == 1) {
		/* D0 alpha_t, in place */
		hodge_csr_mul(&op->D[0], p->scal, m, s->part[1]);
		for (x = 0; x < (size_t)n * m; x++)
			s->part[1][x] = V[x] - s->part[1][x] - s->part[2][x];
		/* eta = V - d alpha - delta beta - h_t - h_n, which is
		 * D0 alpha_t - d alpha - h_n: the caller's sum */
		return 0;
	}
	if (!(g = hodge_malloc(c, (size_t)n * m + 1, sizeof *g)))
		return -1;
	if (hodge_star_diagonal(c, op, 3, "the scalar route's d alpha of a "
	    "2-form") < 0) {
		free(g);
		return -1;
	}
	if (!(t = hodge_malloc(c, (size_t)op->n[3] * m + 1, sizeof *t))) {
		free(g);
		return -1;
	}
	for (j = 0; j < m; j++)
		for (i = 0; i < op->n[3]; i++) {
			x = (size_t)j * op->n[3] + i;
			t[x] = op->S[3][i] * p->scal[x];
		}
	hodge_csr_tmul(&op->D[2], t, m, g);
	if (hodge_star_sparse(op, 2)) {
		free(t);
		x = sparse_dalpha(c, op, V, m, g, s) < 0;
		free(g);
		return x ? -1 : 0;
	}
	for (j = 0; j < m; j++)
		for (i = 0; i < nf; i++) {
			x = (size_t)j * nf + i;
			s->part[0][x] = op->bnd[2][i] ? 0 : V[x] -
			    g[x] / op->S[2][i] - s->part[3][x];
		}
	free(t);
	free(g);
	return 0;
}

int
hodge_split_parts(hodge_ctx *c, const hodge_ops *op, int k, const double *V,
    int m, const hodge_potentials *p, const double *Ht, int qt,
    const double *Hn, int qn, hodge_split *s)
{
	int n = op->n[k], nkm = op->n[k - 1], j, i, rc = -1, bad = 0;
	int sparse = hodge_star_sparse(op, k);
	double *full = NULL;
	hodge_restrict rn;
	hodge_wt W, Wi;

	memset(s, 0, sizeof *s);
	memset(&W, 0, sizeof W);
	memset(&Wi, 0, sizeof Wi);
	if (hodge_restrict_make(c, op, HODGE_BC_NORMAL, NULL, &rn) < 0)
		return -1;
	/* S_k itself, and for h_n of a diagonal S_k its interior entries */
	if (hodge_wt_make(c, op, NULL, k, &W) < 0 ||
	    (!sparse && hodge_wt_make(c, op, &rn, k, &Wi) < 0))
		goto out;
	s->k = k;
	s->n = n;
	s->m = m;
	for (i = 0; i < HODGE_NPARTS; i++)
		if (!(s->part[i] = hodge_calloc(c, (size_t)n * m + 1,
		    sizeof *s->part[i])))
			goto out;
	full = hodge_calloc(c, (size_t)(nkm > op->n[k + 1] ? nkm :
	    op->n[k + 1]) * m + 1, sizeof *full);
	if (!full)
		goto out;

	/* d alpha: alpha scattered to all (k-1)-simplices, then D_{k-1} */
	for (j = 0; p->alpha && j < m; j++)
		for (i = 0; i < p->na; i++)
			full[(size_t)j * nkm + rn.idx[k - 1][i]] =
			    p->alpha[(size_t)j * p->na + i];
	if (p->alpha)
		hodge_csr_mul(&op->D[k - 1], full, m, s->part[0]);
	/* delta beta: S_k^{-1} D_k^T S_{k+1} beta */
	if (p->beta) {
		hodge_star_apply(op, k + 1, p->beta, m, full);
		hodge_csr_tmul(&op->D[k], full, m, s->part[1]);
	}
	if (p->beta && sparse) {
		/* S_k^{-1} of a sparse star: Jacobi-CG (solve/masscg.c) */
		int r;

		hodge_progress_step(c, "delta_beta");
		r = hodge_mass_solve_once(c, &op->M[k], s->part[1], m);
		hodge_progress_step(c, NULL);
		if (r < 0)
			goto out;
	} else
		for (j = 0; p->beta && j < m; j++)
			for (i = 0; i < n; i++)
				s->part[1][(size_t)j * n + i] /= op->S[k][i];
	/* h_t on all simplices, h_n on the interior ones, each the
	 * S_k-orthogonal projection (S_{k,int} = P_k S_k P_k^T for h_n) */
	if (project(c, Ht, n, NULL, n, qt, &W, V, m, s->part[2]) < 0)
		goto out;
	if (!sparse) {
		if (project(c, Hn, rn.n[k], rn.idx[k], n, qn, &Wi, V, m,
		    s->part[3]) < 0)
			goto out;
	} else if (qn > 0) {
		/* a sparse S_k couples interior and boundary simplices:
		 * the coefficients are <h, V>_{S_k} of h extended by 0 */
		double *he = hodge_calloc(c, (size_t)n * qn, sizeof *he);
		if (!he)
			goto out;
		for (j = 0; j < qn; j++)
			for (i = 0; i < rn.n[k]; i++)
				he[(size_t)j * n + rn.idx[k][i]] =
				    Hn[(size_t)j * rn.n[k] + i];
		j = project(c, he, n, NULL, n, qn, &W, V, m, s->part[3]);
		free(he);
		if (j < 0)
			goto out;
	}
	if (p->route == HODGE_ROUTE_SCALAR && scalar_parts(c, op, k, V, m, p,
	    s) < 0)
		goto out;
	/* eta; and a field near the top of the range can overflow in the
	 * sums: a finite value times 0 is 0, any other is NaN */
	for (size_t x = 0; x < (size_t)n * m; x++) {
		double e = V[x] - s->part[0][x] - s->part[1][x] -
		    s->part[2][x] - s->part[3][x];

		s->part[4][x] = e;
		bad |= !(0 * (e + s->part[0][x] + s->part[1][x] +
		    s->part[2][x] + s->part[3][x]) == 0);
	}
	for (i = 0; bad && i < HODGE_NPARTS; i++)
		for (size_t x = 0; x < (size_t)n * m; x++)
			if (!isfinite(s->part[i][x])) {
				hodge_fail(c, HODGE_ENUM, "the parts (column %d, "
				    "row %d) are not finite: an overflow of the "
				    "field's size", (int)(x / n) + 1,
				    (int)(x % n) + 1);
				goto out;
			}
	if (hodge_split_measure(c, op, k, V, m, s) < 0)
		goto out;
	/* the residual of the report: that of the potentials' systems */
	for (j = 0; p->resid && j < m; j++)
		s->resid[j] = p->resid[j] > p->resid[m + j] ? p->resid[j] :
		    p->resid[m + j];
	rc = 0;
out:
	hodge_restrict_free(&rn);
	hodge_wt_free(&W);
	hodge_wt_free(&Wi);
	free(full);
	if (rc < 0)
		hodge_split_free(s);
	return rc;
}

/*
 * The report of a column, a block of MEASURE_ROWS rows at a time: the
 * blocks are summed in parallel and then in order, so the report of
 * given parts does not depend on the number of threads.  Each row's
 * five parts and V go through S_k together (X holds them side by side:
 * one cache line fetched where six were), and the sums are taken as
 * the row's S_k X comes out, with no copy of S_k X but the two that
 * D_{k-1}^T needs.
 */
#define NV (HODGE_NPARTS + 1)
#define MEASURE_ROWS 8192	/* X and S_k X of a block stay in cache */
/* The sums of a block: the Gram matrix of the parts (upper triangle,
 * by rows: G[0][0], G[0][1], ..., G[4][4]), V's energy, its square and
 * that of S_k V.  In long double, whose range holds the square of any
 * double: the report of a field of 1e300 or 1e-300 neither overflows
 * nor vanishes. */
#define NSUM (HODGE_NPARTS * (HODGE_NPARTS + 1) / 2 + 3)
typedef struct msum {
	long double s[NSUM];
} msum;
typedef char nsum_by_threes[NSUM % 3 == 0 ? 1 : -1];	/* (sum3) */

/* Three of a block's sums, s[t] = sum of x_t[i NV] y_t[i NV]: three
 * chains at once keep the x87 adds busy, and none is stored between
 * rows (all 18 of a row at once went through memory, 80 bits each: most
 * of the report's time). */
static void
sum3(const double *const *x, const double *const *y, int n, long double *s)
{
	long double s0 = 0, s1 = 0, s2 = 0;
	size_t i;

	for (i = 0; i < (size_t)n * NV; i += NV) {
		s0 += (long double)x[0][i] * y[0][i];
		s1 += (long double)x[1][i] * y[1][i];
		s2 += (long double)x[2][i] * y[2][i];
	}
	s[0] = s0;
	s[1] = s1;
	s[2] = s2;
}

/* Rows [r0, r1) of a column: S_k X into Y (the block's rows), then the
 * sums of t. */
static void
measure_rows(const hodge_ops *op, int k, const double *X, int r0, int r1,
    double *Y, double *Sv, double *Sp4, msum *t)
{
	const hodge_csr *M = &op->M[k];
	const double *x = X + (size_t)r0 * NV, *xs[NSUM], *ys[NSUM];
	int sparse = hodge_star_sparse(op, k), i, a, b, u, z = 0;

	for (i = r0; i < r1; i++) {
		double *y = Y + (size_t)(i - r0) * NV, r[NV] = { 0 };

		if (sparse) {
			long q;

			/* in r, not y: y might alias X for the compiler */
			for (q = M->p[i]; q < M->p[i + 1]; q++) {
				const double *xq = X + (size_t)M->j[q] * NV;
				double w = M->x[q];

				for (u = 0; u < NV; u++)
					r[u] += w * xq[u];
			}
		} else
			for (u = 0; u < NV; u++)
				r[u] = op->S[k][i] * X[(size_t)i * NV + u];
		for (u = 0; u < NV; u++)
			y[u] = r[u];
		Sv[i] = r[HODGE_NPARTS];
		Sp4[i] = r[4];
	}
	for (a = 0; a < HODGE_NPARTS; a++)
		for (b = a; b < HODGE_NPARTS; b++, z++) {
			xs[z] = x + a;
			ys[z] = Y + b;
		}
	xs[z] = x + HODGE_NPARTS;	/* e */
	ys[z++] = Y + HODGE_NPARTS;
	xs[z] = x + HODGE_NPARTS;	/* vv */
	ys[z++] = x + HODGE_NPARTS;
	xs[z] = Y + HODGE_NPARTS;	/* svv */
	ys[z++] = Y + HODGE_NPARTS;
	for (z = 0; z < NSUM; z += 3)
		sum3(xs + z, ys + z, r1 - r0, t->s + z);
}

/* Sums of squares of D_k v and D_k eta over rows [r0, r1) of D_k. */
static void
closed_rows(const hodge_csr *D, const double *v, const double *eta, int r0,
    int r1, long double *sv, long double *se)
{
	int r;

	*sv = *se = 0;
	for (r = r0; r < r1; r++) {
		double a = 0, b = 0;
		long q;

		for (q = D->p[r]; q < D->p[r + 1]; q++) {
			a += D->x[q] * v[D->j[q]];
			b += D->x[q] * eta[D->j[q]];
		}
		*sv += (long double)a * a;
		*se += (long double)b * b;
	}
}

/* The buffers of the report, one column's worth (the columns go one
 * after the other, each in parallel by blocks of rows). */
typedef struct mbuf {
	double *X, *Sv, *Sp4, *gv, *ge;
	double *Y;		/* a block's S_k X, one a thread */
	msum *blk;
	long double *cl;
	int nb, nbd;
} mbuf;

static void
measure_column(const hodge_ops *op, int k, const double *V, int j,
    hodge_split *s, mbuf *B)
{
	int n = op->n[k], nkm = op->n[k - 1], nk1 = op->n[k + 1], a, b, i;
	const double *v = V + (size_t)j * n, *p[HODGE_NPARTS];
	long double e = 0, G[HODGE_NPARTS][HODGE_NPARTS], nrm[HODGE_NPARTS];
	long double nsq[HODGE_NPARTS];
	int indef = !hodge_star_sparse(op, k) && hodge_ops_nonpos(op, k,
	    NULL) >= 0;
	long double a1 = 0, a2 = 0, b1, b2, vv = 0, svv = 0, fl;
	const double *xs[2];
	double *ys[2];

	for (a = 0; a < HODGE_NPARTS; a++)
		p[a] = s->part[a] + (size_t)j * n;
#pragma omp parallel for schedule(static)
	for (i = 0; i < n; i++) {
		for (a = 0; a < HODGE_NPARTS; a++)
			B->X[(size_t)i * NV + a] = p[a][i];
		B->X[(size_t)i * NV + HODGE_NPARTS] = v[i];
	}
	/* S_k (diagonal or sparse) applied to each part and to V; the
	 * Gram matrix of the parts, its upper triangle.  A diagonal S_k
	 * with negative entries: hodge-split.1, "Indefinite stars" */
#pragma omp parallel for schedule(dynamic, 1)
	for (b = 0; b < B->nb; b++) {
		int r1 = (b + 1) * MEASURE_ROWS, t = 0;
#ifdef _OPENMP
		t = omp_get_thread_num();
#endif
		measure_rows(op, k, B->X, b * MEASURE_ROWS, r1 < n ? r1 : n,
		    B->Y + (size_t)t * MEASURE_ROWS * NV, B->Sv, B->Sp4,
		    &B->blk[b]);
	}
	for (a = 0; a < HODGE_NPARTS; a++)
		for (b = a; b < HODGE_NPARTS; b++)
			G[a][b] = 0;
	for (i = 0; i < B->nb; i++) {
		const long double *t = B->blk[i].s;

		for (a = 0; a < HODGE_NPARTS; a++)
			for (b = a; b < HODGE_NPARTS; b++)
				G[a][b] += *t++;
		e += t[0];
		vv += t[1];
		svv += t[2];
	}
	for (a = 0; a < HODGE_NPARTS; a++)
		for (b = a; b < HODGE_NPARTS; b++)
			G[b][a] = G[a][b];
	for (a = 0; a < HODGE_NPARTS; a++)
		nsq[a] = G[a][a];
	if (indef) {
		/* an indefinite S_k is no norm: sizes in |S_k|, the
		 * products (G) and energies (signed) stay in S_k */
		const double *w = op->S[k];

		for (e = 0, i = 0; i < n; i++)
			e += fabsl((long double)w[i]) * v[i] * v[i];
		for (a = 0; a < HODGE_NPARTS; a++)
			for (nsq[a] = 0, i = 0; i < n; i++)
				nsq[a] += fabsl((long double)w[i]) * p[a][i] *
				    p[a][i];
	}
	for (a = 0; a < HODGE_NPARTS; a++) {
		nrm[a] = sqrtl(nsq[a]);
		s->energy[j * HODGE_NPARTS + a] = e > 0 ?
		    (double)(G[a][a] / e) : 0;
		/* a part at round-off level has no direction */
		if (nrm[a] * nrm[a] <= 1e-20 * e)
			nrm[a] = 0;
	}
	for (a = 0; a < HODGE_NPARTS; a++)
		for (b = 0; b < HODGE_NPARTS; b++)
			s->inner[(j * HODGE_NPARTS + a) * HODGE_NPARTS + b] =
			    nrm[a] > 0 && nrm[b] > 0 ?
			    (double)(G[a][b] / (nrm[a] * nrm[b])) : 0;

	/* eta is closed (D_k eta = 0) and coclosed at the interior:
	 * sizes relative to the same operators applied to V */
#pragma omp parallel for schedule(dynamic, 1)
	for (b = 0; b < B->nbd; b++) {
		int r1 = (b + 1) * MEASURE_ROWS;

		closed_rows(&op->D[k], v, p[4], b * MEASURE_ROWS,
		    r1 < nk1 ? r1 : nk1, &B->cl[2 * b], &B->cl[2 * b + 1]);
	}
	for (b = 0; b < B->nbd; b++) {
		a1 += B->cl[2 * b];
		a2 += B->cl[2 * b + 1];
	}
	xs[0] = B->Sv;
	xs[1] = B->Sp4;
	ys[0] = B->gv;
	ys[1] = B->ge;
	hodge_csr_tmulv(&op->D[k - 1], 2, xs, ys);
	b1 = sumsq(B->gv, nkm, op->bnd[k - 1]);
	b2 = sumsq(B->ge, nkm, op->bnd[k - 1]);
	/* relative to D V, but no less than the round-off of V: a field
	 * without curl has D V at round-off, and the ratio of two
	 * round-offs means nothing */
	fl = 1e-28L * vv;
	s->eta_curl[j] = (double)sqrtl(a2 / (a1 > fl ? a1 : fl > 0 ? fl : 1));
	fl = 1e-28L * svv;
	s->eta_div[j] = (double)sqrtl(b2 / (b1 > fl ? b1 : fl > 0 ? fl : 1));
}

/*
 * The report of a split: energies, normalized inner products, and how
 * closed and coclosed (at the interior) eta is.  Separate from the
 * parts, so every variant reports alike.  s->resid is left 0: the sum of
 * the parts is V by construction (eta is the rest), the figure that
 * means something is the residual of the potentials' systems, which the
 * caller has.  Temporaries of one column, not of all m: 16 fields at
 * 954K tets took 11 s and 1.6 GB of temporaries with all m at once,
 * 1.35 s and 0.32 GB with a column a thread, 0.73 s and 0.08 GB so.
 */
int
hodge_split_measure(hodge_ctx *c, const hodge_ops *op, int k,
    const double *V, int m, hodge_split *s)
{
	int n = op->n[k], nkm = op->n[k - 1], nk1 = op->n[k + 1], j, rc = -1;
	int nth = 1;
	mbuf B;

	memset(&B, 0, sizeof B);
	B.nb = (n + MEASURE_ROWS - 1) / MEASURE_ROWS;
	B.nbd = (nk1 + MEASURE_ROWS - 1) / MEASURE_ROWS;
	s->energy = hodge_calloc(c, (size_t)m * HODGE_NPARTS, sizeof *s->energy);
	s->inner = hodge_calloc(c, (size_t)m * HODGE_NPARTS * HODGE_NPARTS,
	    sizeof *s->inner);
	s->eta_curl = hodge_calloc(c, m, sizeof *s->eta_curl);
	s->eta_div = hodge_calloc(c, m, sizeof *s->eta_div);
	s->resid = hodge_calloc(c, m, sizeof *s->resid);
#ifdef _OPENMP
	nth = omp_get_max_threads();
#endif
	B.X = hodge_malloc(c, (size_t)NV * n + 1, sizeof *B.X);
	B.Y = hodge_malloc(c, (size_t)nth * MEASURE_ROWS * NV, sizeof *B.Y);
	B.Sv = hodge_malloc(c, (size_t)n + 1, sizeof *B.Sv);
	B.Sp4 = hodge_malloc(c, (size_t)n + 1, sizeof *B.Sp4);
	B.gv = hodge_malloc(c, (size_t)nkm + 1, sizeof *B.gv);
	B.ge = hodge_malloc(c, (size_t)nkm + 1, sizeof *B.ge);
	B.blk = hodge_malloc(c, (size_t)B.nb + 1, sizeof *B.blk);
	B.cl = hodge_malloc(c, 2 * (size_t)B.nbd + 1, sizeof *B.cl);
	if (!B.X || !B.Y || !B.Sv || !B.Sp4 || !B.gv || !B.ge || !B.blk ||
	    !B.cl || !s->energy || !s->inner || !s->eta_curl ||
	    !s->eta_div || !s->resid)
		goto out;
	for (j = 0; j < m; j++)
		measure_column(op, k, V, j, s, &B);
	rc = 0;
out:
	free(B.X);
	free(B.Y);
	free(B.Sv);
	free(B.Sp4);
	free(B.gv);
	free(B.ge);
	free(B.blk);
	free(B.cl);
	return rc;
}

/*
 * The specialized inputs with sparse stars: the Newtonian system
 * L_{k,X} w = S_{k,X} (x - h), x = V on the kept rows, h its harmonic
 * part (in S_k), with the substitute S~ for S_{k-1}^{-1} of
 * hodge_laplacian.  Multiplied by S_{k,X}^{-1} it reads
 *   x - h = S_{k,X}^{-1} D_{k,X}^T S_{k+1,X} D_{k,X} w
 *         + D_{k-1,X} S~ D_{k-1,X}^T S_{k,X} w,
 * a curl and a gradient (for k = 1; the other way round for 2-forms),
 * S_k-orthogonal: the unique split of x - h, whatever S~ is.  So
 *   part[0] = D_{k-1,X} S~ D_{k-1,X}^T S_{k,X} w   (d delta w)
 *   part[1] = x - h - part[0]                      (delta d w)
 * with no inverse of a star; w itself is the substitute's (its D_k w
 * is the true one; solve/extra.c makes the true w for hodge-solve -w).
 */
static int
newton_sparse(hodge_ctx *c, const hodge_ops *op, int k, int normal,
    const double *V, int m, const double *H, int q, hodge_split *s)
{
	hodge_restrict r;
	hodge_csr Dm;
	hodge_wt W;
	double *own = NULL, *x = NULL, *h = NULL, *b = NULL, *sw = NULL;
	double *g = NULL, *ws = NULL;
	int n = op->n[k], nx, nm, i, j, rc = -1;

	memset(&Dm, 0, sizeof Dm);
	memset(&W, 0, sizeof W);
	s->k = k;
	s->n = n;
	s->m = m;
	if (hodge_restrict_make(c, op, normal ? HODGE_BC_NORMAL :
	    HODGE_BC_TANGENTIAL, NULL, &r) < 0)
		return -1;
	nx = r.n[k];
	nm = r.n[k - 1];
	if (!H) {
		hodge_harm_info info;

		if (hodge_harm_basis(c, op, k, r.bc, HODGE_HARM_FREE, &info,
		    &own) < 0)
			goto out;
		q = info.dim;
		hodge_harm_info_free(&info);
		H = own;
	}
	for (i = 0; i < HODGE_NPARTS; i++)
		if (!(s->part[i] = hodge_calloc(c, (size_t)n * m + 1,
		    sizeof *s->part[i])))
			goto out;
	x = hodge_malloc(c, (size_t)nx * m + 1, sizeof *x);
	h = hodge_calloc(c, (size_t)nx * m + 1, sizeof *h);
	b = hodge_malloc(c, (size_t)nx * m + 1, sizeof *b);
	sw = hodge_malloc(c, (size_t)nx * m + 1, sizeof *sw);
	g = hodge_malloc(c, (size_t)nm * m + 1, sizeof *g);
	if (!x || !h || !b || !sw || !g || hodge_wt_make(c, op, &r, k, &W) < 0)
		goto out;
	for (j = 0; j < m; j++)
		for (i = 0; i < nx; i++)
			x[(size_t)j * nx + i] = V[(size_t)j * n + r.idx[k][i]];
	/* h, and w (in b): L~_{k,X} w = S_X (x - h) */
	if (hodge_newton_subst(c, op, &r, k, x, m, H, q, h, b) < 0)
		goto out;
	/* d delta w = D_{k-1,X} S~ D_{k-1,X}^T S_{k,X} w */
	if (hodge_csr_select(c, &op->D[k - 1], r.map[k], nx, r.map[k - 1], nm,
	    &Dm) < 0 || !(ws = hodge_star_subst(c, op, &r, k - 1, 1)))
		goto out;
	hodge_wt_mul(&W, b, m, sw);
	hodge_csr_tmul(&Dm, sw, m, g);
	for (j = 0; j < m; j++)
		for (i = 0; i < nm; i++)
			g[(size_t)j * nm + i] *= ws[i];
	hodge_csr_mul(&Dm, g, m, sw);
	for (j = 0; j < m; j++)
		for (i = 0; i < nx; i++) {
			size_t z = (size_t)j * nx + i, y = (size_t)j * n +
			    r.idx[k][i];
			s->part[0][y] = sw[z];
			s->part[2][y] = h[z];
			s->part[1][y] = x[z] - h[z] - sw[z];
		}
	for (size_t z = 0; z < (size_t)n * m; z++)
		s->part[4][z] = V[z] - s->part[0][z] - s->part[1][z] -
		    s->part[2][z];
	rc = hodge_split_measure(c, op, k, V, m, s);
out:
	hodge_restrict_free(&r);
	hodge_csr_free(&Dm);
	hodge_wt_free(&W);
	free(own);
	free(x);
	free(h);
	free(b);
	free(sw);
	free(g);
	free(ws);
	if (rc < 0)
		hodge_split_free(s);
	return rc;
}

/*
 * Specialized inputs (paper Sec. 5.2): a k-form known to be tangential
 * (normal) is V = dd*w + d*d w + h, with the Newtonian potential w of
 * hodge_potential_extra, in three S_k-orthogonal parts
 *   part[0] = D_{k-1,r} S_{k-1,r}^{-1} D_{k-1,r}^T S_{k,r} w   (d delta w)
 *   part[1] = S_{k,r}^{-1} D_{k,r}^T S_{k+1,r} D_{k,r} w       (delta d w)
 *   part[2] = the harmonic part of that boundary condition,
 * on the k-simplices r keeps; part[3] is left 0 and part[4] holds what
 * the three do not reach (V on the dropped simplices: 0 for a truly
 * normal input).
 */
int
hodge_split_newton(hodge_ctx *c, const hodge_ops *op, int k, int normal,
    const double *V, int m, const double *H, int q, hodge_split *s)
{
	hodge_restrict r;
	hodge_csr Dm, Dk;
	double *w = NULL, *t1 = NULL, *t2 = NULL, *own = NULL;
	int d, i, j, a, n = op->n[k], rc = -1, nbig;
	hodge_bc bc;

	memset(s, 0, sizeof *s);
	memset(&Dm, 0, sizeof Dm);
	memset(&Dk, 0, sizeof Dk);
	if (hodge_star_sparse(op, k - 1) || hodge_star_sparse(op, k) ||
	    hodge_star_sparse(op, k + 1))
		return newton_sparse(c, op, k, normal, V, m, H, q, s);
	s->k = k;
	s->n = n;
	s->m = m;
	if (!H) {
		hodge_harm_info info;

		if (hodge_harm_basis(c, op, k, normal ? HODGE_BC_NORMAL :
		    HODGE_BC_TANGENTIAL, HODGE_HARM_FREE, &info, &own) < 0)
			return -1;
		q = info.dim;
		hodge_harm_info_free(&info);
		H = own;
	}
	/* the Newtonian system is L_{k,bc} itself: its kernel is H */
	if (hodge_potential_extra(c, op, k, normal ?
	    HODGE_EXTRA_NEWTON_N : HODGE_EXTRA_NEWTON_T, V, m, H, q, &w, &d,
	    &bc) < 0) {
		free(own);
		return -1;
	}
	if (hodge_restrict_make(c, op, bc, NULL, &r) < 0) {
		free(w);
		free(own);
		return -1;
	}
	for (i = 0; i < HODGE_NPARTS; i++)
		if (!(s->part[i] = hodge_calloc(c, (size_t)n * m + 1,
		    sizeof *s->part[i])))
			goto out;
	nbig = op->n[0];
	for (i = 1; i < 4; i++)
		if (op->n[i] > nbig)
			nbig = op->n[i];
	t1 = hodge_malloc(c, (size_t)nbig * m + 1, sizeof *t1);
	t2 = hodge_malloc(c, (size_t)nbig * m + 1, sizeof *t2);
	if (!t1 || !t2 ||
	    hodge_csr_select(c, &op->D[k - 1], r.map[k], r.n[k], r.map[k - 1],
	    r.n[k - 1], &Dm) < 0 ||
	    (k < 3 && hodge_csr_select(c, &op->D[k], r.map[k + 1],
	    r.n[k + 1], r.map[k], r.n[k], &Dk) < 0))
		goto out;
	/* d delta w: D S^{-1} D^T S w, restricted */
	for (j = 0; j < m; j++)
		for (i = 0; i < r.n[k]; i++)
			t1[(size_t)j * r.n[k] + i] = op->S[k][r.idx[k][i]] *
			    w[(size_t)j * r.n[k] + i];
	hodge_csr_tmul(&Dm, t1, m, t2);
	for (j = 0; j < m; j++)
		for (i = 0; i < r.n[k - 1]; i++)
			t2[(size_t)j * r.n[k - 1] + i] /=
			    op->S[k - 1][r.idx[k - 1][i]];
	hodge_csr_mul(&Dm, t2, m, t1);
	for (j = 0; j < m; j++)
		for (i = 0; i < r.n[k]; i++)
			s->part[0][(size_t)j * n + r.idx[k][i]] =
			    t1[(size_t)j * r.n[k] + i];
	/* delta d w: S^{-1} D^T S D w, restricted */
	hodge_csr_mul(&Dk, w, m, t1);
	for (j = 0; j < m; j++)
		for (i = 0; i < r.n[k + 1]; i++)
			t1[(size_t)j * r.n[k + 1] + i] *=
			    op->S[k + 1][r.idx[k + 1][i]];
	hodge_csr_tmul(&Dk, t1, m, t2);
	for (j = 0; j < m; j++)
		for (i = 0; i < r.n[k]; i++)
			s->part[1][(size_t)j * n + r.idx[k][i]] =
			    t2[(size_t)j * r.n[k] + i] / op->S[k][r.idx[k][i]];
	/* the harmonic part, projected on the kept rows */
	for (j = 0; j < m; j++)
		for (a = 0; a < q; a++) {
			const double *h = H + (size_t)a * r.n[k];
			double dd = 0;
			for (i = 0; i < r.n[k]; i++)
				dd += h[i] * op->S[k][r.idx[k][i]] *
				    V[(size_t)j * n + r.idx[k][i]];
			for (i = 0; i < r.n[k]; i++)
				s->part[2][(size_t)j * n + r.idx[k][i]] +=
				    dd * h[i];
		}
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++) {
			size_t z = (size_t)j * n + i;
			s->part[4][z] = V[z] - s->part[0][z] - s->part[1][z] -
			    s->part[2][z];
		}
	rc = hodge_split_measure(c, op, k, V, m, s);
out:
	hodge_restrict_free(&r);
	hodge_csr_free(&Dm);
	hodge_csr_free(&Dk);
	free(w);
	free(t1);
	free(t2);
	free(own);
	if (rc < 0)
		hodge_split_free(s);
	return rc;
}
