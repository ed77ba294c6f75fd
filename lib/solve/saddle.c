/*
 * saddle.c - the tet-graph problems of 2-forms with a sparse S2 (the
 * Galerkin star), in mixed form, with no inverse of S2:
 *
 *   [ S2_X  D2_X^T ] [y]   [f]
 *   [ D2_X    0    ] [g] = [x]
 *
 * y on the faces r keeps (all: tangential; the interior ones: normal),
 * g on the tets, D2_X = D2 P2_X^T.  Eliminating y gives
 *   K g = D2_X S2_X^{-1} f - x,   y = S2_X^{-1} (f - D2_X^T g),
 * with K = D2_X S2_X^{-1} D2_X^T the tet-graph Laplacian that the
 * diagonal stars build as S3^{-1} L3 S3^{-1}: so every S2^{-1} of the
 * 2-form routes (H2t, H2n, beta, beta_n) is one such solve.  The matrix
 * is symmetric indefinite: sparse LU with pivoting (UMFPACK), refined on
 * the residual of the whole system in long double.  Under the normal
 * restriction ker D2_X^T holds the oriented constants of each
 * component: x is projected off them and g is pinned to 0 at one tet
 * of each (g is then defined up to them, as K's solutions are).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* Component of each tet: that of its first vertex. */
static int
tet_comp(const hodge_ops *op, int t)
{
	int f = op->D[2].j[op->D[2].p[t]];
	int e = op->D[1].j[op->D[1].p[f]];
	return op->vcomp[op->D[0].j[op->D[0].p[e]]];
}

/* The saddle matrix (all entries, rows sorted); pin[t] set: row and
 * column of g_t replaced by the identity. */
static int
assemble(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    const unsigned char *pin, hodge_csr *A)
{
	hodge_csr M, Dx, Dt;
	int nf = r->n[2], nt = op->n[3], i, rc = -1;
	long q, n = 0;

	memset(&M, 0, sizeof M);
	memset(&Dx, 0, sizeof Dx);
	memset(&Dt, 0, sizeof Dt);
	if (hodge_csr_select(c, &op->M[2], r->map[2], nf, r->map[2], nf,
	    &M) < 0 ||
	    hodge_csr_select(c, &op->D[2], NULL, 0, r->map[2], nf, &Dx) < 0 ||
	    hodge_csr_transpose(c, &Dx, &Dt) < 0 ||
	    hodge_csr_alloc(c, A, nf + nt, nf + nt, M.p[nf] + 2 * Dx.p[nt] +
	    nt + 1) < 0)
		goto out;
	for (i = 0; i < nf; i++) {
		for (q = M.p[i]; q < M.p[i + 1]; q++) {
			A->j[n] = M.j[q];
			A->x[n++] = M.x[q];
		}
		for (q = Dt.p[i]; q < Dt.p[i + 1]; q++)
			if (!pin[Dt.j[q]]) {
				A->j[n] = nf + Dt.j[q];
				A->x[n++] = Dt.x[q];
			}
		A->p[i + 1] = n;
	}
	for (i = 0; i < nt; i++) {
		if (pin[i]) {
			A->j[n] = nf + i;
			A->x[n++] = 1;
		} else
			for (q = Dx.p[i]; q < Dx.p[i + 1]; q++) {
				A->j[n] = Dx.j[q];
				A->x[n++] = Dx.x[q];
			}
		A->p[nf + i + 1] = n;
	}
	rc = 0;
out:
	hodge_csr_free(&M);
	hodge_csr_free(&Dx);
	hodge_csr_free(&Dt);
	return rc;
}

/* y = b - A z in long double, one column. */
static void
residual(const hodge_csr *A, const double *z, const double *b, double *y)
{
	int i;
	long q;

	for (i = 0; i < A->nrows; i++) {
		long double s = b[i];
		for (q = A->p[i]; q < A->p[i + 1]; q++)
			s -= (long double)A->x[q] * z[A->j[q]];
		y[i] = (double)s;
	}
}

int
hodge_saddle_solve(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    const double *f, const double *x, int m, double *y, double *g,
    double *resid)
{
	hodge_csr A;
	hodge_lu *lu = NULL;
	unsigned char *pin = NULL;
	double *b = NULL, *z = NULL, *d = NULL, worst = 0;
	int nf = r->n[2], nt = op->n[3], n = nf + nt, j, i, t, rc = -1;
	int normal = r->bc != HODGE_BC_TANGENTIAL;

	memset(&A, 0, sizeof A);
	if (!hodge_star_sparse(op, 2))
		return hodge_fail(c, HODGE_EDATA, "the mixed tet-graph solve "
		    "is for a sparse S2");
	if (r->bc == HODGE_BC_REGION)
		return hodge_star_diagonal(c, op, 2, "mixed boundary "
		    "conditions");
	pin = hodge_calloc(c, nt + 1, 1);
	b = hodge_malloc(c, (size_t)n + 1, sizeof *b);
	z = hodge_malloc(c, (size_t)n + 1, sizeof *z);
	d = hodge_malloc(c, (size_t)n + 1, sizeof *d);
	if (!pin || !b || !z || !d)
		goto out;
	if (normal) {
		int *seen = hodge_calloc(c, op->ncomp + 1, sizeof *seen);
		if (!seen)
			goto out;
		for (t = 0; t < nt; t++)
			if (!seen[tet_comp(op, t)]++)
				pin[t] = 1;
		free(seen);
	}
	if (assemble(c, op, r, pin, &A) < 0 || !(lu = hodge_lu_factor(c, &A)))
		goto out;
	hodge_phase(c, "factor", NULL);
	for (j = 0; j < m; j++) {
		double nb, best = INFINITY;
		int step;

		for (i = 0; i < nf; i++)
			b[i] = f ? f[(size_t)j * nf + i] : 0;
		for (t = 0; t < nt; t++)
			b[nf + t] = x ? x[(size_t)j * nt + t] : 0;
		if (normal) {
			/* off the oriented constants of each component */
			for (int cc = 0; cc < op->ncomp; cc++) {
				long double s = 0;
				long cnt = 0;
				for (t = 0; t < nt; t++)
					if (tet_comp(op, t) == cc) {
						s += (long double)op->orient[t] *
						    b[nf + t];
						cnt++;
					}
				for (t = 0; cnt && t < nt; t++)
					if (tet_comp(op, t) == cc)
						b[nf + t] -= (double)(s / cnt) *
						    op->orient[t];
			}
			for (t = 0; t < nt; t++)
				if (pin[t])
					b[nf + t] = 0;
		}
		nb = hodge_norm2(b, n);
		memcpy(z, b, n * sizeof *z);
		if (hodge_lu_solve(c, lu, z, 1) < 0)
			goto out;
		/* refinement while it helps */
		for (step = 0; step < 5; step++) {
			double nr;
			residual(&A, z, b, d);
			nr = hodge_norm2(d, n);
			if (!(nr < 0.5 * best) || nr == 0) {
				if (nr < best)
					best = nr;
				break;
			}
			best = nr;
			if (hodge_lu_solve(c, lu, d, 1) < 0)
				goto out;
			for (i = 0; i < n; i++)
				z[i] += d[i];
		}
		if (nb > 0 && best / nb > worst)
			worst = best / nb;
		for (i = 0; i < n; i++)
			if (!isfinite(z[i])) {
				hodge_fail(c, HODGE_ENUM, "the mixed tet-graph "
				    "solve is not finite (column %d)", j + 1);
				goto out;
			}
		if (y)
			memcpy(y + (size_t)j * nf, z, nf * sizeof *y);
		if (g)
			memcpy(g + (size_t)j * nt, z + nf, nt * sizeof *g);
	}
	if (resid)
		*resid = worst;
	hodge_phase(c, "solve", NULL);
	rc = 0;
out:
	hodge_lu_free(lu);
	hodge_csr_free(&A);
	free(pin);
	free(b);
	free(z);
	free(d);
	return rc;
}
