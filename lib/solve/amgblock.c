/*
 * amgblock.c - CG with BoomerAMG's V-cycle on several columns at once:
 * the solves of a split of many fields (solve/amg.c gives it its
 * hierarchy).  hypre applies a V-cycle to one vector at a time, so
 * each column reads every level's matrices again; memory traffic is
 * what a V-cycle costs, so here HODGE_AMG_BLOCK columns, interleaved
 * row by row, share each pass over a matrix.  The cycle is hypre's as
 * amg.c sets it up, on the same matrices: V(1,1) with one Gauss-Seidel
 * sweep forward down and one backward up, one of each on the coarsest
 * level (relaxations 13, 14 and 8, which on one rank have the plain
 * diagonal as their l1 norm).  On the Neumann vertex Laplacian at 954K
 * tets (170K unknowns) CG took the same 221 iterations for 16 columns as
 * hypre's, in 1.2 s against 3.5 s (with symmetric sweeps both ways, as
 * hypre's cycle then was).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

#ifndef HODGE_HYPRE

hodge_amgblock *
hodge_amgblock_make(hodge_ctx *c, void *boomeramg)
{
	return NULL;
}

int
hodge_amgblock_pcg(hodge_ctx *c, hodge_amgblock *h, double *B, int n,
    const int *col, int k, double tol, int maxit, long *iters)
{
	return hodge_fail(c, HODGE_EUSAGE, "the AMG solver is not built in");
}

void
hodge_amgblock_free(hodge_amgblock *h)
{
}

#else

/* hypre's private header calls ffs(), which -D_POSIX_C_SOURCE hides */
int ffs(int);
#include <_hypre_parcsr_ls.h>

#define NB HODGE_AMG_BLOCK

typedef struct level {
	int n;
	const HYPRE_Int *ap, *aj;     /* A_l, CSR */
	const double *ax;
	const HYPRE_Int *pp, *pj;     /* P_l: n x n_{l+1}, CSR (not on the
	                               * coarsest level) */
	const double *px;
	double *x, *b, *r;            /* n x NB each, row by row */
} level;

struct hodge_amgblock {
	int nlv;
	level *lv;
	double *X, *R, *Z, *P, *Q;    /* CG's, n x NB, row by row */
};

void
hodge_amgblock_free(hodge_amgblock *h)
{
	int l;

	if (!h)
		return;
	for (l = 0; l < h->nlv; l++) {
		free(h->lv[l].x);
		free(h->lv[l].b);
		free(h->lv[l].r);
	}
	free(h->lv);
	free(h->X);
	free(h->R);
	free(h->Z);
	free(h->P);
	free(h->Q);
	free(h);
}

/* Every level's matrices, as BoomerAMG's set-up left them (not
 * copied), and the work arrays.  NULL without an error when a level
 * has entries off this rank's block (never on one rank). */
hodge_amgblock *
hodge_amgblock_make(hodge_ctx *c, void *boomeramg)
{
	hypre_ParAMGData *ad = boomeramg;
	hypre_ParCSRMatrix **A = hypre_ParAMGDataAArray(ad);
	hypre_ParCSRMatrix **P = hypre_ParAMGDataPArray(ad);
	hodge_amgblock *h;
	int l, nlv = hypre_ParAMGDataNumLevels(ad);
	size_t n0;

	for (l = 0; l < nlv; l++)
		if (hypre_CSRMatrixNumNonzeros(hypre_ParCSRMatrixOffd(A[l])) ||
		    (l + 1 < nlv && hypre_CSRMatrixNumNonzeros(
		    hypre_ParCSRMatrixOffd(P[l]))))
			return NULL;
	if (nlv < 1 || !(h = hodge_calloc(c, 1, sizeof *h)))
		return NULL;
	if (!(h->lv = hodge_calloc(c, nlv, sizeof *h->lv)))
		goto fail;
	h->nlv = nlv;
	for (l = 0; l < nlv; l++) {
		hypre_CSRMatrix *a = hypre_ParCSRMatrixDiag(A[l]);
		level *v = &h->lv[l];
		size_t nn;

		v->n = hypre_CSRMatrixNumRows(a);
		v->ap = hypre_CSRMatrixI(a);
		v->aj = hypre_CSRMatrixJ(a);
		v->ax = hypre_CSRMatrixData(a);
		if (l + 1 < nlv) {
			hypre_CSRMatrix *p = hypre_ParCSRMatrixDiag(P[l]);
			v->pp = hypre_CSRMatrixI(p);
			v->pj = hypre_CSRMatrixJ(p);
			v->px = hypre_CSRMatrixData(p);
		}
		nn = (size_t)v->n * NB + 1;
		v->x = hodge_malloc(c, nn, sizeof *v->x);
		v->b = hodge_malloc(c, nn, sizeof *v->b);
		v->r = hodge_malloc(c, nn, sizeof *v->r);
		if (!v->x || !v->b || !v->r)
			goto fail;
	}
	n0 = (size_t)h->lv[0].n * NB + 1;
	h->X = hodge_malloc(c, n0, sizeof *h->X);
	h->R = hodge_malloc(c, n0, sizeof *h->R);
	h->Z = hodge_malloc(c, n0, sizeof *h->Z);
	h->P = hodge_malloc(c, n0, sizeof *h->P);
	h->Q = hodge_malloc(c, n0, sizeof *h->Q);
	if (!h->X || !h->R || !h->Z || !h->P || !h->Q)
		goto fail;
	return h;
fail:
	hodge_amgblock_free(h);
	return NULL;
}

/* Y = A X, NB columns row by row. */
static void
spmm(const level *v, const double *X, double *Y)
{
	int i, c;
	HYPRE_Int t;

	for (i = 0; i < v->n; i++) {
		double s[NB] = {0};
		for (t = v->ap[i]; t < v->ap[i + 1]; t++) {
			const double a = v->ax[t], *xj = X + (size_t)v->aj[t] * NB;
			for (c = 0; c < NB; c++)
				s[c] += a * xj[c];
		}
		memcpy(Y + (size_t)i * NB, s, sizeof s);
	}
}

/* One Gauss-Seidel sweep on A X = B, forward (dir 1) or backward. */
static void
sweep(const level *v, const double *B, double *X, int dir)
{
	int k, i, c;
	HYPRE_Int t;

	for (k = 0; k < v->n; k++) {
		double s[NB], d = 0;
		i = dir > 0 ? k : v->n - 1 - k;
		memcpy(s, B + (size_t)i * NB, sizeof s);
		for (t = v->ap[i]; t < v->ap[i + 1]; t++) {
			const double a = v->ax[t], *xj = X + (size_t)v->aj[t] * NB;
			if (v->aj[t] == i) {
				d = a;
				continue;
			}
			for (c = 0; c < NB; c++)
				s[c] -= a * xj[c];
		}
		/* hypre leaves a row with a zero diagonal as it is */
		if (d != 0)
			for (c = 0; c < NB; c++)
				X[(size_t)i * NB + c] = s[c] / d;
	}
}

/* x_l = V-cycle(b_l) from x_l = 0. */
static void
vcycle(hodge_amgblock *h, int l)
{
	level *v = &h->lv[l], *w;
	size_t i, nn = (size_t)v->n * NB;
	int c;
	HYPRE_Int t;

	memset(v->x, 0, nn * sizeof *v->x);
	sweep(v, v->b, v->x, 1);
	if (l + 1 == h->nlv) {
		sweep(v, v->b, v->x, -1);
		return;
	}
	w = &h->lv[l + 1];
	spmm(v, v->x, v->r);
	for (i = 0; i < nn; i++)
		v->r[i] = v->b[i] - v->r[i];
	/* b_{l+1} = P^T r, x += P x_{l+1} */
	memset(w->b, 0, (size_t)w->n * NB * sizeof *w->b);
	for (i = 0; i < (size_t)v->n; i++) {
		const double *ri = v->r + i * NB;
		for (t = v->pp[i]; t < v->pp[i + 1]; t++) {
			double a = v->px[t], *bj = w->b + (size_t)v->pj[t] * NB;
			for (c = 0; c < NB; c++)
				bj[c] += a * ri[c];
		}
	}
	vcycle(h, l + 1);
	for (i = 0; i < (size_t)v->n; i++) {
		double *xi = v->x + i * NB;
		for (t = v->pp[i]; t < v->pp[i + 1]; t++) {
			const double a = v->px[t];
			const double *xj = w->x + (size_t)v->pj[t] * NB;
			for (c = 0; c < NB; c++)
				xi[c] += a * xj[c];
		}
	}
	sweep(v, v->b, v->x, -1);
}

/* d[c] = the dot products of the NB columns of X and Y. */
static void
dots(int n, const double *X, const double *Y, double *d)
{
	int i, c;

	for (c = 0; c < NB; c++)
		d[c] = 0;
	for (i = 0; i < n; i++)
		for (c = 0; c < NB; c++)
			d[c] += X[(size_t)i * NB + c] * Y[(size_t)i * NB + c];
}

/*
 * The k <= NB columns col[] of B (n x m, by columns) in place: CG
 * preconditioned by the block V-cycle from 0, each column until its
 * residual is tol of its right-hand side in the 2-norm (as hypre's PCG
 * with two-norm) or after maxit steps; a column whose step breaks down
 * stops there (refinement decides, as with hypre).  *iters: the steps
 * of the k columns.
 */
int
hodge_amgblock_pcg(hodge_ctx *c, hodge_amgblock *h, double *B, int n,
    const int *col, int k, double tol, int maxit, long *iters)
{
	level *v0 = &h->lv[0];
	size_t i, nn = (size_t)n * NB;
	double rz[NB], rz2[NB], pq[NB], al[NB], be[NB], nb[NB], rr[NB];
	int done[NB], its[NB], q, it, all;

	if (n != v0->n || k < 1 || k > NB)
		return hodge_fail(c, HODGE_ENUM, "block AMG: %d columns of %d "
		    "rows for a hierarchy of %d", k, n, v0->n);
	for (i = 0; i < (size_t)n; i++)
		for (q = 0; q < NB; q++)
			h->R[i * NB + q] = q < k ? B[(size_t)col[q] * n + i] : 0;
	memset(h->X, 0, nn * sizeof *h->X);
	dots(n, h->R, h->R, nb);
	for (q = 0; q < NB; q++) {
		its[q] = 0;
		done[q] = q >= k || !(nb[q] > 0);
		nb[q] = sqrt(nb[q]);
	}
	memcpy(v0->b, h->R, nn * sizeof *h->R);
	vcycle(h, 0);
	memcpy(h->Z, v0->x, nn * sizeof *h->Z);
	memcpy(h->P, h->Z, nn * sizeof *h->P);
	dots(n, h->R, h->Z, rz);
	for (it = 1; it <= maxit; it++) {
		spmm(v0, h->P, h->Q);
		dots(n, h->P, h->Q, pq);
		for (q = 0; q < NB; q++) {
			if (!done[q] && !(pq[q] > 0 && isfinite(rz[q] / pq[q])))
				done[q] = 1;
			al[q] = done[q] ? 0 : rz[q] / pq[q];
		}
		for (i = 0; i < nn; i += NB)
			for (q = 0; q < NB; q++) {
				h->X[i + q] += al[q] * h->P[i + q];
				h->R[i + q] -= al[q] * h->Q[i + q];
			}
		dots(n, h->R, h->R, rr);
		for (all = 1, q = 0; q < NB; q++) {
			if (!done[q]) {
				its[q] = it;
				if (sqrt(rr[q]) <= tol * nb[q])
					done[q] = 1;
			}
			all &= done[q];
		}
		if (all)
			break;
		memcpy(v0->b, h->R, nn * sizeof *h->R);
		vcycle(h, 0);
		memcpy(h->Z, v0->x, nn * sizeof *h->Z);
		dots(n, h->R, h->Z, rz2);
		for (q = 0; q < NB; q++) {
			/* the beta of a finished column: 0, it stays put */
			be[q] = done[q] || !(rz[q] != 0) ? 0 : rz2[q] / rz[q];
			rz[q] = rz2[q];
		}
		for (i = 0; i < nn; i += NB)
			for (q = 0; q < NB; q++)
				h->P[i + q] = h->Z[i + q] + be[q] * h->P[i + q];
	}
	for (q = 0; q < k; q++) {
		*iters += its[q];
		for (i = 0; i < (size_t)n; i++)
			B[(size_t)col[q] * n + i] = h->X[i * NB + q];
	}
	return 0;
}

#endif
