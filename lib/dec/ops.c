/*
 * ops.c - the operators of a mesh as the stages hold them (D_k, S_k
 * diagonal or sparse, boundary masks, components): their clean-up, the
 * check of the stars that every stage dividing by a star entry makes
 * first, and the products with a star that serve both kinds.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

void
hodge_ops_free(hodge_ops *op)
{
	int d;

	for (d = 0; d < 3; d++)
		hodge_csr_free(&op->D[d]);
	for (d = 0; d < 4; d++) {
		free(op->S[d]);
		hodge_csr_free(&op->M[d]);
		free(op->bnd[d]);
	}
	free(op->ftag);
	free(op->vcomp);
	free(op->fbcomp);
	free(op->orient);
	free(op->xyz);
	memset(op, 0, sizeof *op);
}

/* The first entry of S_d that is not positive with a finite inverse
 * (the stages divide by star entries), or -1 if there is none. */
long
hodge_ops_nonpos(const hodge_ops *op, int d, long *count)
{
	long i, first = -1, n = 0;

	for (i = 0; i < op->n[d]; i++)
		if (!(hodge_star_entry(op, d, i) > 0) ||
		    !isfinite(1 / hodge_star_entry(op, d, i))) {
			if (first < 0)
				first = i;
			n++;
		}
	if (count)
		*count = n;
	return first;
}

/* The first entry of S_d that is 0, not finite, or of an inverse that
 * is not finite (-1 if none): what no solver can divide by, whatever
 * its sign; count if non-NULL. */
long
hodge_ops_noinv(const hodge_ops *op, int d, long *count)
{
	long i, first = -1, n = 0;

	for (i = 0; i < op->n[d]; i++) {
		double v = hodge_star_entry(op, d, i);
		if (v == 0 || !isfinite(v) || !isfinite(1 / v)) {
			if (first < 0)
				first = i;
			n++;
		}
	}
	if (count)
		*count = n;
	return first;
}

/* The diagonal entry (i,i) of S_d. */
double
hodge_star_entry(const hodge_ops *op, int d, long i)
{
	const hodge_csr *M = &op->M[d];
	long q;

	if (!M->p)
		return op->S[d][i];
	for (q = M->p[i]; q < M->p[i + 1]; q++)
		if (M->j[q] == i)
			return M->x[q];
	return 0;
}

int
hodge_star_sparse(const hodge_ops *op, int d)
{
	return op->M[d].p != NULL;
}

int
hodge_star_diagonal(hodge_ctx *c, const hodge_ops *op, int d,
    const char *what)
{
	if (!hodge_star_sparse(op, d))
		return 0;
	return hodge_fail(c, HODGE_EDATA, "S%d is not diagonal (kind %s): "
	    "%s: not supported with a non-diagonal star yet", d,
	    op->kind[d][0] ? op->kind[d] : "none", what);
}

void
hodge_star_apply(const hodge_ops *op, int d, const double *x, int m,
    double *y)
{
	hodge_wt W;

	memset(&W, 0, sizeof W);
	W.n = op->n[d];
	W.w = op->S[d];
	W.M = op->M[d];
	W.view = 1;
	hodge_wt_mul(&W, x, m, y);
}

int
hodge_wt_make(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int d, hodge_wt *W)
{
	int i;

	memset(W, 0, sizeof *W);
	W->n = r ? r->n[d] : op->n[d];
	if (hodge_star_sparse(op, d) && !r) {
		/* a copy of S_k would be 0.2 GB at 1M tets */
		W->M = op->M[d];
		W->view = 1;
		return 0;
	}
	if (hodge_star_sparse(op, d))
		return hodge_csr_select(c, &op->M[d], r->map[d], W->n,
		    r->map[d], W->n, &W->M);
	if (!r) {
		W->w = op->S[d];
		return 0;
	}
	if (!(W->own = hodge_malloc(c, W->n + 1, sizeof *W->own)))
		return -1;
	for (i = 0; i < W->n; i++)
		W->own[i] = op->S[d][r->idx[d][i]];
	W->w = W->own;
	return 0;
}

void
hodge_wt_diag(hodge_wt *W, const double *w, int n)
{
	memset(W, 0, sizeof *W);
	W->n = n;
	W->w = w;
}

void
hodge_wt_free(hodge_wt *W)
{
	if (!W->view)
		hodge_csr_free(&W->M);
	free(W->own);
	memset(W, 0, sizeof *W);
}

double
hodge_wt_trace(const hodge_wt *W)
{
	double s = 0;
	int i;

	if (W->M.p)
		return hodge_csr_trace(&W->M);
	for (i = 0; i < W->n; i++)
		s += W->w[i];
	return s;
}

void
hodge_wt_mul(const hodge_wt *W, const double *x, int m, double *y)
{
	int j, i;

	if (W->M.p) {
		hodge_csr_mul(&W->M, x, m, y);
		return;
	}
	for (j = 0; j < m; j++)
		for (i = 0; i < W->n; i++) {
			size_t z = (size_t)j * W->n + i;
			y[z] = W->w[i] * x[z];
		}
}

double
hodge_wt_dot(const hodge_wt *W, const double *a, const double *b)
{
	double s = 0;
	int i;
	long q;

	if (!W->M.p) {
		for (i = 0; i < W->n; i++)
			s += a[i] * W->w[i] * b[i];
		return s;
	}
	for (i = 0; i < W->n; i++) {
		double t = 0;
		for (q = W->M.p[i]; q < W->M.p[i + 1]; q++)
			t += W->M.x[q] * b[W->M.j[q]];
		s += a[i] * t;
	}
	return s;
}

long double
hodge_wt_ldot(const hodge_wt *W, const double *a, const double *b)
{
	long double s = 0;
	int i;
	long q;

	if (!W->M.p) {
		for (i = 0; i < W->n; i++)
			s += (long double)a[i] * W->w[i] * b[i];
		return s;
	}
	for (i = 0; i < W->n; i++) {
		long double t = 0;
		for (q = W->M.p[i]; q < W->M.p[i + 1]; q++)
			t += (long double)W->M.x[q] * b[W->M.j[q]];
		s += a[i] * t;
	}
	return s;
}
