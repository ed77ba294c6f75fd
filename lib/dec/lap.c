/*
 * lap.c - the Laplacians of the paper, Sec. 3.4-3.6 and 5.3 (erratum of
 * Sec. 3.6: in L_{3,n} and the general L_{k,n} the middle factor is an
 * inverse star, S_{k-1,int}^{-1}, where the text prints a transpose):
 *
 *   L_{k,X} = D_{k,X}^T S_{k+1,X} D_{k,X}
 *           + S_{k,X} D_{k-1,X} S_{k-1,X}^{-1} D_{k-1,X}^T S_{k,X}
 *
 * with D_{k,X} = P_{k+1,X} D_k P_{k,X}^T and S_{k,X} = P_{k,X} S_k P_{k,X}^T,
 * where P_{k,X} drops the k-simplices in X: nothing for t, the boundary
 * for n, the closure of the boundary region A for L_{k,A}.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

void
hodge_restrict_free(hodge_restrict *r)
{
	int d;

	for (d = 0; d < 4; d++) {
		free(r->map[d]);
		free(r->idx[d]);
	}
	memset(r, 0, sizeof *r);
}

/* Number the simplices of dimension d that are not in drop[]. */
static int
number(hodge_ctx *c, hodge_restrict *r, int d, int n,
    const unsigned char *drop)
{
	int i, m = 0;

	r->map[d] = hodge_malloc(c, n, sizeof *r->map[d]);
	r->idx[d] = hodge_malloc(c, n, sizeof *r->idx[d]);
	if (!r->map[d] || !r->idx[d])
		return -1;
	for (i = 0; i < n; i++) {
		r->map[d][i] = drop && drop[i] ? -1 : m;
		if (r->map[d][i] >= 0)
			r->idx[d][m++] = i;
	}
	r->n[d] = m;
	return 0;
}

int
hodge_restrict_make(hodge_ctx *c, const hodge_ops *op, hodge_bc bc,
    const unsigned char *region, hodge_restrict *r)
{
	unsigned char *drop[4] = {0};
	int d, f, rc = -1;

	memset(r, 0, sizeof *r);
	r->bc = bc;
	if (bc == HODGE_BC_REGION) {
		/* the closure of the region's faces */
		for (d = 0; d < 3; d++)
			if (!(drop[d] = hodge_calloc(c, op->n[d], 1)))
				goto out;
		for (f = 0; f < op->n[2]; f++) {
			long q;
			if (!region[f])
				continue;
			if (!op->bnd[2][f]) {
				hodge_fail(c, HODGE_EDATA, "face %d is in the "
				    "boundary region but is not a boundary "
				    "face", f + 1);
				goto out;
			}
			drop[2][f] = 1;
			for (q = op->D[1].p[f]; q < op->D[1].p[f + 1]; q++) {
				int e = op->D[1].j[q];
				long z;
				drop[1][e] = 1;
				for (z = op->D[0].p[e]; z < op->D[0].p[e + 1]; z++)
					drop[0][op->D[0].j[z]] = 1;
			}
		}
	} else if (bc == HODGE_BC_NORMAL)
		for (d = 0; d < 3; d++)
			drop[d] = op->bnd[d];
	for (d = 0; d < 4; d++)
		if (number(c, r, d, op->n[d], d < 3 ? drop[d] : NULL) < 0)
			goto out;
	rc = 0;
out:
	if (bc == HODGE_BC_REGION)
		for (d = 0; d < 3; d++)
			free(drop[d]);
	if (rc < 0)
		hodge_restrict_free(r);
	return rc;
}

/* The entries of S_d kept by the restriction (inverted if inv). */
double *
hodge_star_kept(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int d, int inv)
{
	double *w;
	int i;

	if (hodge_star_diagonal(c, op, d, inv ? "its inverse" :
	    "a diagonal weight") < 0)
		return NULL;
	w = hodge_malloc(c, r->n[d] + 1, sizeof *w);
	if (w)
		for (i = 0; i < r->n[d]; i++) {
			double s = op->S[d][r->idx[d][i]];
			w[i] = inv ? 1 / s : s;
			/* a zero (or subnormal) entry cannot be inverted: say
			 * so here rather than write infinities later */
			if (inv && !isfinite(w[i])) {
				hodge_fail(c, HODGE_ENUM, "S%d entry %d is %g: "
				    "its inverse, in S%d^-1, is not finite",
				    d, r->idx[d][i] + 1, s, d);
				free(w);
				return NULL;
			}
		}
	return w;
}

double *
hodge_star_subst(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int d, int inv)
{
	const hodge_csr *M = &op->M[d];
	double *w;
	int i;
	long q;

	if (!hodge_star_sparse(op, d))
		return hodge_star_kept(c, op, r, d, inv);
	if (!(w = hodge_malloc(c, r->n[d] + 1, sizeof *w)))
		return NULL;
	for (i = 0; i < r->n[d]; i++) {
		int g = r->idx[d][i];
		double s = 0;
		for (q = M->p[g]; q < M->p[g + 1]; q++)
			s += fabs(M->x[q]);
		w[i] = inv ? 1 / s : s;
		if (!(s > 0) || !isfinite(w[i])) {
			hodge_fail(c, HODGE_ENUM, "S%d row %d sums to %g: no "
			    "diagonal substitute", d, g + 1, s);
			free(w);
			return NULL;
		}
	}
	return w;
}

/*
 * The Laplacian with sparse stars (Sec. 5.5), where one of S_{k-1},
 * S_k, S_{k+1} is not diagonal:
 *   D_{k,X}^T M_{k+1,X} D_{k,X} + (D_{k-1,X}^T M_{k,X})^T S~^{-1}
 *   (D_{k-1,X}^T M_{k,X})
 * with the true M_{k+1} and M_k and, for the inverse, the diagonal
 * substitute S~_{k-1} (hodge_star_subst).  Its kernel is that of the
 * true Laplacian for any SPD substitute (D_{k,X} h = 0 and
 * D_{k-1,X}^T M_{k,X} h = 0), and so are its eigenpairs with
 * D_{k-1,X}^T M_{k,X} h = 0; the others belong to the substitute.
 */
static int
laplacian_sparse(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int k, hodge_csr *L)
{
	hodge_csr b1, b1t, mb, t1, t2, b2;
	hodge_wt W;
	double *w2 = NULL;
	int rc = -1;

	memset(&b1, 0, sizeof b1);
	memset(&b1t, 0, sizeof b1t);
	memset(&mb, 0, sizeof mb);
	memset(&t1, 0, sizeof t1);
	memset(&t2, 0, sizeof t2);
	memset(&b2, 0, sizeof b2);
	memset(&W, 0, sizeof W);
	memset(L, 0, sizeof *L);
	if (k < 3) {
		/* D_{k,X}^T S_{k+1,X} D_{k,X}, S_{k+1} either kind */
		if (hodge_csr_select(c, &op->D[k], r->map[k + 1], r->n[k + 1],
		    r->map[k], r->n[k], &b1) < 0 ||
		    hodge_csr_transpose(c, &b1, &b1t) < 0 ||
		    hodge_wt_make(c, op, r, k + 1, &W) < 0)
			goto out;
		if (W.M.p) {
			if (hodge_csr_matmul(c, &W.M, &b1, 0, &mb) < 0)
				goto out;
		} else {
			if (hodge_csr_select(c, &b1, NULL, 0, NULL, 0, &mb) < 0)
				goto out;
			hodge_csr_scale_rows(&mb, W.w);
		}
		if (hodge_csr_matmul(c, &b1t, &mb, 1, &t1) < 0)
			goto out;
		hodge_wt_free(&W);
	}
	if (k > 0) {
		/* B = D_{k-1,X}^T S_{k,X}, weighted by S~_{k-1,X}^{-1} */
		const hodge_csr *const bb[1] = {&b2};
		const double *ww[1];
		hodge_csr dm, dmt;

		memset(&dm, 0, sizeof dm);
		memset(&dmt, 0, sizeof dmt);
		if (hodge_csr_select(c, &op->D[k - 1], r->map[k], r->n[k],
		    r->map[k - 1], r->n[k - 1], &dm) < 0 ||
		    hodge_csr_transpose(c, &dm, &dmt) < 0 ||
		    hodge_wt_make(c, op, r, k, &W) < 0) {
			hodge_csr_free(&dm);
			hodge_csr_free(&dmt);
			goto out;
		}
		if (W.M.p)
			rc = hodge_csr_matmul(c, &dmt, &W.M, 0, &b2);
		else {
			hodge_csr_scale_cols(&dmt, W.w);
			rc = hodge_csr_select(c, &dmt, NULL, 0, NULL, 0, &b2);
		}
		hodge_csr_free(&dm);
		hodge_csr_free(&dmt);
		if (rc < 0 || !(w2 = hodge_star_subst(c, op, r, k - 1, 1)))
			goto fail;
		ww[0] = w2;
		if (hodge_csr_btwb(c, 1, bb, ww, 1, &t2) < 0)
			goto fail;
	}
	if (k < 3 && k > 0)
		rc = hodge_csr_add(c, &t1, &t2, L);
	else {
		*L = k < 3 ? t1 : t2;
		memset(k < 3 ? &t1 : &t2, 0, sizeof t1);
		rc = 0;
	}
	goto out;
fail:
	rc = -1;
out:
	hodge_csr_free(&b1);
	hodge_csr_free(&b1t);
	hodge_csr_free(&mb);
	hodge_csr_free(&t1);
	hodge_csr_free(&t2);
	hodge_csr_free(&b2);
	hodge_wt_free(&W);
	free(w2);
	return rc;
}

static int
assemble(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r, int k,
    hodge_csr *L)
{
	hodge_csr b1, b2, t2;
	const hodge_csr *b[2];
	const double *w[2];
	double *w1 = NULL, *w2 = NULL, *sk = NULL;
	int nterm = 0, rc = -1;

	memset(&b1, 0, sizeof b1);
	memset(&b2, 0, sizeof b2);
	memset(&t2, 0, sizeof t2);
	if ((k < 3 && hodge_star_sparse(op, k + 1)) ||
	    (k > 0 && (hodge_star_sparse(op, k) ||
	    hodge_star_sparse(op, k - 1))))
		return laplacian_sparse(c, op, r, k, L);
	if (k < 3) {
		/* D_{k,X}^T S_{k+1,X} D_{k,X} */
		if (hodge_csr_select(c, &op->D[k], r->map[k + 1], r->n[k + 1],
		    r->map[k], r->n[k], &b1) < 0 ||
		    !(w1 = hodge_star_kept(c, op, r, k + 1, 0)))
			goto out;
		b[nterm] = &b1;
		w[nterm++] = w1;
	}
	if (k > 0) {
		/* B = D_{k-1,X}^T S_{k,X}, weighted by S_{k-1,X}^{-1} */
		if (hodge_csr_select(c, &op->D[k - 1], r->map[k], r->n[k],
		    r->map[k - 1], r->n[k - 1], &t2) < 0 ||
		    hodge_csr_transpose(c, &t2, &b2) < 0 ||
		    !(sk = hodge_star_kept(c, op, r, k, 0)) ||
		    !(w2 = hodge_star_kept(c, op, r, k - 1, 1)))
			goto out;
		hodge_csr_scale_cols(&b2, sk);
		b[nterm] = &b2;
		w[nterm++] = w2;
	}
	rc = hodge_csr_btwb(c, nterm, b, w, 1, L);
out:
	hodge_csr_free(&b1);
	hodge_csr_free(&b2);
	hodge_csr_free(&t2);
	free(w1);
	free(w2);
	free(sk);
	return rc;
}

/*
 * A scalar Laplacian kept while caching (hodge_cache_begin): a split
 * that computes its bases assembles each of them twice, for the
 * basis and for the potential, and D0^T S1 D0 took 0.7-1.3 s at 743K
 * tets (a Gmsh mesh, Galerkin star), as long as its AMG setup.  Its
 * key: the complex, the degree and the kept (k-1)-, k- and
 * (k+1)-simplices of the restriction, compared exactly (they, the
 * complex and its stars decide L).
 */
typedef struct hodge_lapkeep {
	const hodge_ops *op;
	int k;
	int n[4];		/* and map: those of k-1..k+1 kept */
	int *map[4];
	hodge_csr L;
	struct hodge_lapkeep *next;
} lapkeep;

static void
keep_free(lapkeep *e)
{
	int d;

	for (d = 0; d < 4; d++)
		free(e->map[d]);
	hodge_csr_free(&e->L);
	free(e);
}

void
hodge_laplacian_forget(hodge_ctx *c)
{
	while (c->laps) {
		lapkeep *e = c->laps;
		c->laps = e->next;
		keep_free(e);
	}
}

/* b a copy of a, by malloc: -1 (no error recorded) if there is no room. */
static int
csr_copy(const hodge_csr *a, hodge_csr *b)
{
	size_t n = (size_t)a->nrows, nnz = (size_t)a->p[a->nrows];

	memset(b, 0, sizeof *b);
	b->nrows = a->nrows;
	b->ncols = a->ncols;
	b->p = malloc((n + 1) * sizeof *b->p);
	b->j = malloc((nnz + 1) * sizeof *b->j);
	b->x = malloc((nnz + 1) * sizeof *b->x);
	if (!b->p || !b->j || !b->x) {
		hodge_csr_free(b);
		return -1;
	}
	memcpy(b->p, a->p, (n + 1) * sizeof *b->p);
	memcpy(b->j, a->j, nnz * sizeof *b->j);
	memcpy(b->x, a->x, nnz * sizeof *b->x);
	return 0;
}

int
hodge_laplacian(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int k, hodge_csr *L)
{
	int lo = k > 0 ? k - 1 : 0, hi = k < 3 ? k + 1 : 3, d;
	lapkeep *e;

	/* the scalar ones only: a vector Laplacian (the paper's route)
	 * is assembled once, and its copy would be memory for nothing */
	if (!c->caching || (k != 0 && k != 3))
		return assemble(c, op, r, k, L);
	for (e = c->laps; e; e = e->next) {
		if (e->op != op || e->k != k)
			continue;
		for (d = lo; d <= hi; d++)
			if (e->n[d] != r->n[d] || memcmp(e->map[d], r->map[d],
			    (size_t)op->n[d] * sizeof *r->map[d]))
				break;
		if (d <= hi)
			continue;
		if (csr_copy(&e->L, L) < 0)
			return hodge_fail(c, HODGE_ENOMEM, "out of memory (a "
			    "copy of L_%d)", k);
		return 0;
	}
	if (assemble(c, op, r, k, L) < 0)
		return -1;
	/* kept if there is room; if not, only the next call is slower */
	if (!(e = calloc(1, sizeof *e)))
		return 0;
	e->op = op;
	e->k = k;
	for (d = lo; d <= hi; d++) {
		e->n[d] = r->n[d];
		if (!(e->map[d] = malloc(((size_t)op->n[d] + 1) *
		    sizeof *e->map[d]))) {
			keep_free(e);
			return 0;
		}
		memcpy(e->map[d], r->map[d], (size_t)op->n[d] *
		    sizeof *e->map[d]);
	}
	if (csr_copy(L, &e->L) < 0) {
		keep_free(e);
		return 0;
	}
	e->next = c->laps;
	c->laps = e;
	return 0;
}

int
hodge_auxspace_make(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int k, hodge_auxspace *a)
{
	int i, b;

	memset(a, 0, sizeof *a);
	if (!op->xyz || k < 1 || k > 2)
		return 0;
	if (hodge_csr_select(c, &op->D[0], r->map[1], r->n[1], r->map[0],
	    r->n[0], &a->G) < 0 ||
	    (k == 2 && hodge_csr_select(c, &op->D[1], r->map[2], r->n[2],
	    r->map[1], r->n[1], &a->C) < 0) ||
	    !(a->xyz = hodge_malloc(c, 3 * (size_t)r->n[0] + 1,
	    sizeof *a->xyz))) {
		hodge_auxspace_free(a);
		return -1;
	}
	for (i = 0; i < r->n[0]; i++)
		for (b = 0; b < 3; b++)
			a->xyz[3 * (size_t)i + b] =
			    op->xyz[3 * (size_t)r->idx[0][i] + b];
	a->k = k;
	return 0;
}

void
hodge_auxspace_free(hodge_auxspace *a)
{
	hodge_csr_free(&a->G);
	hodge_csr_free(&a->C);
	free(a->xyz);
	memset(a, 0, sizeof *a);
}
