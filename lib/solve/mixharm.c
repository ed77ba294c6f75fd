/*
 * mixharm.c - bases of ker L_{k,A} for a boundary region A (paper Sec.
 * 5.3; form convention: normal on A, tangential on the rest), k = 1, 2,
 * of the exact dimension beta_k(M, A) (relbetti.c).  In the mixed split
 * A = N gives the h_t space and A = N+U the h_n space.
 *
 * Eigen route: the lowest eigenpairs of L_{k,A} against S_k, whose count
 * of near-zero eigenvalues must be beta_k(M, A).
 *
 * Eigen-free route, one scalar solve per space:
 *  k = 1: closed relative cocycles z (vanishing on the closure of A and
 *         on a spanning forest of the vertex graph whose closure
 *         vertices are one ground node: one cocycle per class of
 *         H^1(M, A)), made coclosed by the Dirichlet (on A) / Neumann
 *         (elsewhere) vertex problem
 *           L_{0,A} f = D_{0,A}^T S_1 z,   h = z - D_{0,A} f;
 *         for a tube whose openings are A this is the harmonic
 *         potential with unit data on one opening (gradient type);
 *  k = 2: the dual construction: relative cycles y of faces
 *         (D_{1,A}^T y = 0, vanishing on a spanning forest of the tet
 *         graph with the ground behind the kept boundary faces), then
 *           L_{3,A} b = S_3 D_{2,A} S_2^{-1} y,
 *           h = S_2^{-1} (y - D_{2,A}^T S_3 b),
 *         so that D_{1,A}^T S_2 h = 0 (D_{2,A} D_{1,A} = 0) and
 *         D_{2,A} h = 0 (the solve).
 * Then S_k-orthonormalized.  Both routes span the same space.
 *
 * With a sparse (Galerkin) star nothing is inverted: the eigen route's
 * mass is the sparse S_{k,A} and L_{k,A} holds the substitute of Sec.
 * 5.5 for S_{k-1}^{-1} (same kernel); k = 1 needs only S1 z, z zero on
 * the dropped edges; k = 2's S_2^{-1} pair is the mixed tet-graph solve
 * of saddle.c under the region (f = y, x = 0 gives h).  The scalar
 * kernels' weight is the substitute (it only picks the constant).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

int
hodge_region_restrict(hodge_ctx *c, const hodge_ops *op,
    const unsigned char *faces, hodge_restrict *r)
{
	int f, any = 0;

	for (f = 0; faces && f < op->n[2]; f++)
		any |= faces[f] != 0;
	return hodge_restrict_make(c, op, any ? HODGE_BC_REGION :
	    HODGE_BC_TANGENTIAL, faces, r);
}

/* A vertex of tet t (through its first face and that face's first
 * edge): the tet's component is that vertex's. */
static int
tet_vertex(const hodge_ops *op, int t)
{
	int f = op->D[2].j[op->D[2].p[t]], e = op->D[1].j[op->D[1].p[f]];

	return op->D[0].j[op->D[0].p[e]];
}

/*
 * The S_d-orthonormal kernel of the scalar L_{d,A}, K (n_d(A) x *q,
 * kept rows): d = 0, constants on the components that do not touch the
 * closure of A; d = 3, orientation-signed 1/S3 (D_{2,A}^T S3 x = 0 across
 * interior faces) on the components none of whose boundary faces is
 * kept.
 */
static int
scalar_kernel(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int d, double **K, int *q)
{
	unsigned char *touch = NULL;
	double *w = NULL;
	int *col = NULL, i, nc = op->ncomp, n = r->n[d], rc = -1;

	*K = NULL;
	*q = 0;
	/* the constants of ker L_{3,A} are eps_T / S3 */
	if (d == 3 && hodge_star_diagonal(c, op, 3, "the constant 3-forms") < 0)
		return -1;
	touch = hodge_calloc(c, nc + 1, 1);
	col = hodge_malloc(c, nc + 1, sizeof *col);
	if (!touch || !col)
		goto out;
	if (d == 0) {
		for (i = 0; i < op->n[0]; i++)
			if (r->map[0][i] < 0)
				touch[op->vcomp[i]] = 1;
	} else
		for (i = 0; i < op->n[3]; i++) {
			long z;

			for (z = op->D[2].p[i]; z < op->D[2].p[i + 1]; z++)
				if (op->bnd[2][op->D[2].j[z]] &&
				    r->map[2][op->D[2].j[z]] >= 0)
					touch[op->vcomp[tet_vertex(op, i)]] = 1;
		}
	for (i = 0; i < nc; i++)
		col[i] = touch[i] ? -1 : (*q)++;
	if (!(*K = hodge_calloc(c, (size_t)n * *q + 1, sizeof **K)))
		goto out;
	for (i = 0; i < n; i++) {
		int s = r->idx[d][i];
		int comp = op->vcomp[d == 0 ? s : tet_vertex(op, s)];

		if (col[comp] >= 0)
			(*K)[(size_t)col[comp] * n + i] = d == 0 ? 1 :
			    op->orient[s] / op->S[3][s];
	}
	/* the solver's kernel weight: any positive diagonal (the
	 * substitute for a sparse star) */
	if ((w = hodge_star_subst(c, op, r, d, 0)))
		rc = hodge_orthonormalize(c, *K, n, *q, w);
out:
	if (rc < 0) {
		free(*K);
		*K = NULL;
	}
	free(w);
	free(touch);
	free(col);
	return rc;
}

/* Solve the scalar L_{d,A} X = B in place (m columns, kept rows). */
static int
scalar_solve(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int d, double *B, int m)
{
	hodge_csr L;
	double *K = NULL, *w = NULL;
	int q, rc = -1;

	memset(&L, 0, sizeof L);
	if (scalar_kernel(c, op, r, d, &K, &q) < 0 ||
	    !(w = hodge_star_subst(c, op, r, d, 0)) ||
	    hodge_laplacian(c, op, r, d, &L) < 0 ||
	    hodge_solve_refined(c, &L, K, q, w, B, m, NULL, NULL) < 0)
		goto out;
	rc = 0;
out:
	hodge_csr_free(&L);
	free(K);
	free(w);
	return rc;
}

/* k = 1: cocycles off the ground forest, then coclosed. */
static int
free1(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r, int q,
    double *H)
{
	int ne = op->n[1], nv = op->n[0], n = r->n[1], e, j, i, rc = -1;
	int *ends = NULL;
	unsigned char *tree = NULL, *fixed = NULL;
	double *Z = NULL, *b = NULL, *sz = NULL;

	ends = hodge_malloc(c, 2 * (size_t)ne + 1, sizeof *ends);
	tree = hodge_malloc(c, ne + 1, 1);
	fixed = hodge_malloc(c, ne + 1, 1);
	Z = hodge_malloc(c, (size_t)ne * q + 1, sizeof *Z);
	sz = hodge_malloc(c, (size_t)ne * q + 1, sizeof *sz);
	b = hodge_calloc(c, (size_t)r->n[0] * q + 1, sizeof *b);
	if (!ends || !tree || !fixed || !Z || !sz || !b)
		goto out;
	for (e = 0; e < ne; e++) {
		long p = op->D[0].p[e];
		int a = op->D[0].j[p], bb = op->D[0].j[p + 1];

		if (r->map[1][e] < 0) {
			ends[2 * e] = ends[2 * e + 1] = -1;
			continue;
		}
		ends[2 * e] = r->map[0][a] < 0 ? nv : a;
		ends[2 * e + 1] = r->map[0][bb] < 0 ? nv : bb;
	}
	if (hodge_spanning_forest(c, nv + 1, ne, ends, tree) < 0)
		goto out;
	for (e = 0; e < ne; e++)
		fixed[e] = r->map[1][e] < 0 || tree[e];
	if (hodge_null_basis(c, &op->D[1], fixed, q, Z) < 0)
		goto out;
	/* b = D_{0,A}^T S_{1,A} z on the kept vertices: z vanishes on
	 * the dropped edges, so S_{1,A} z is S_1 z on the kept ones, and
	 * a kept vertex has only kept edges */
	hodge_star_apply(op, 1, Z, q, sz);
	for (j = 0; j < q; j++)
		for (e = 0; e < ne; e++) {
			double x = sz[(size_t)j * ne + e];
			long p;

			if (r->map[1][e] < 0 || x == 0)
				continue;
			for (p = op->D[0].p[e]; p < op->D[0].p[e + 1]; p++) {
				int v = r->map[0][op->D[0].j[p]];

				if (v >= 0)
					b[(size_t)j * r->n[0] + v] +=
					    op->D[0].x[p] * x;
			}
		}
	if (scalar_solve(c, op, r, 0, b, q) < 0)
		goto out;
	/* h = z - D_{0,A} f, on the kept edges */
	for (j = 0; j < q; j++)
		for (i = 0; i < n; i++) {
			int ed = r->idx[1][i];
			double x = Z[(size_t)j * ne + ed];
			long p;

			for (p = op->D[0].p[ed]; p < op->D[0].p[ed + 1]; p++) {
				int v = r->map[0][op->D[0].j[p]];

				if (v >= 0)
					x -= op->D[0].x[p] *
					    b[(size_t)j * r->n[0] + v];
			}
			H[(size_t)j * n + i] = x;
		}
	rc = 0;
out:
	free(ends);
	free(tree);
	free(fixed);
	free(Z);
	free(sz);
	free(b);
	return rc;
}

/* k = 2: relative cycles of faces off the dual ground forest, then
 * closed. */
static int
free2(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r, int q,
    double *H)
{
	hodge_csr Dt, A;
	int nf = op->n[2], nt = op->n[3], n = r->n[2], f, j, i, t, rc = -1;
	int *ends = NULL;
	unsigned char *tree = NULL, *fixed = NULL;
	double *Y = NULL, *b = NULL;

	memset(&Dt, 0, sizeof Dt);
	memset(&A, 0, sizeof A);
	ends = hodge_malloc(c, 2 * (size_t)nf + 1, sizeof *ends);
	tree = hodge_malloc(c, nf + 1, 1);
	fixed = hodge_malloc(c, nf + 1, 1);
	Y = hodge_malloc(c, (size_t)nf * q + 1, sizeof *Y);
	b = hodge_calloc(c, (size_t)nt * q + 1, sizeof *b);
	if (!ends || !tree || !fixed || !Y || !b ||
	    hodge_csr_transpose(c, &op->D[2], &Dt) < 0)
		goto out;
	for (f = 0; f < nf; f++) {
		long p = Dt.p[f];

		if (r->map[2][f] < 0) {
			ends[2 * f] = ends[2 * f + 1] = -1;
			continue;
		}
		ends[2 * f] = Dt.j[p];
		ends[2 * f + 1] = Dt.p[f + 1] - p == 2 ? Dt.j[p + 1] : nt;
	}
	if (hodge_spanning_forest(c, nt + 1, nf, ends, tree) < 0)
		goto out;
	for (f = 0; f < nf; f++)
		fixed[f] = r->map[2][f] < 0 || tree[f];
	/* D_{1,A}^T: the rows of the kept edges of D1^T */
	{
		hodge_csr D1t;

		if (hodge_csr_transpose(c, &op->D[1], &D1t) < 0)
			goto out;
		rc = hodge_csr_select(c, &D1t, r->map[1], r->n[1], NULL, nf,
		    &A);
		hodge_csr_free(&D1t);
		if (rc < 0)
			goto out;
		rc = -1;
	}
	if (hodge_null_basis(c, &A, fixed, q, Y) < 0)
		goto out;
	if (hodge_star_sparse(op, 2)) {
		/* h = S2_A^{-1} (y - D2_A^T g), g = K^{-1} D2_A S2_A^{-1} y
		 * (K = D2_A S2_A^{-1} D2_A^T): the mixed form of saddle.c
		 * with f = y (kept rows), x = 0 has y_out = h */
		double *yk = hodge_malloc(c, (size_t)n * q + 1, sizeof *yk);

		if (!yk)
			goto out;
		for (j = 0; j < q; j++)
			for (i = 0; i < n; i++)
				yk[(size_t)j * n + i] =
				    Y[(size_t)j * nf + r->idx[2][i]];
		rc = hodge_saddle_solve(c, op, r, yk, NULL, q, H, NULL, NULL);
		free(yk);
		goto out;
	}
	/* b = S_3 D_{2,A} S_2^{-1} y (every tet is kept) */
	for (j = 0; j < q; j++)
		for (t = 0; t < nt; t++) {
			double x = 0;
			long p;

			for (p = op->D[2].p[t]; p < op->D[2].p[t + 1]; p++) {
				int fc = op->D[2].j[p];

				if (r->map[2][fc] >= 0)
					x += op->D[2].x[p] *
					    Y[(size_t)j * nf + fc] / op->S[2][fc];
			}
			b[(size_t)j * nt + t] = op->S[3][t] * x;
		}
	if (scalar_solve(c, op, r, 3, b, q) < 0)
		goto out;
	/* h = S_2^{-1} (y - D_{2,A}^T S_3 b) on the kept faces */
	for (j = 0; j < q; j++)
		for (i = 0; i < n; i++) {
			int fc = r->idx[2][i];
			double x = Y[(size_t)j * nf + fc];
			long p;

			for (p = Dt.p[fc]; p < Dt.p[fc + 1]; p++)
				x -= Dt.x[p] * op->S[3][Dt.j[p]] *
				    b[(size_t)j * nt + Dt.j[p]];
			H[(size_t)j * n + i] = x / op->S[2][fc];
		}
	rc = 0;
out:
	hodge_csr_free(&Dt);
	hodge_csr_free(&A);
	free(ends);
	free(tree);
	free(fixed);
	free(Y);
	free(b);
	return rc;
}

int
hodge_harm_mixed(hodge_ctx *c, const hodge_ops *op, int k,
    const unsigned char *faces, const char *what, hodge_harm_route route,
    double **H, int *dim, int betti[4])
{
	hodge_restrict r;
	hodge_wt W;
	int q, rc = -1;

	*H = NULL;
	memset(&W, 0, sizeof W);
	*dim = 0;
	if (k != 1 && k != 2)
		return hodge_fail(c, HODGE_EDATA, "mixed harmonic bases are "
		    "of 1- and 2-forms, not %d-forms", k);
	if (hodge_betti_relative(c, op, faces, betti) < 0 ||
	    hodge_region_restrict(c, op, faces, &r) < 0)
		return -1;
	q = betti[k];
	if (hodge_harm_pick(op, k, route) == HODGE_HARM_EIGEN) {
		rc = hodge_kernel_basis_exact(c, op, &r, k, q, what, H);
	} else if ((*H = hodge_calloc(c, (size_t)r.n[k] * q + 1,
	    sizeof **H))) {
		if ((k == 1 ? free1(c, op, &r, q, *H) :
		    free2(c, op, &r, q, *H)) == 0 &&
		    hodge_wt_make(c, op, &r, k, &W) == 0)
			rc = hodge_orthonormalize_wt(c, *H, q, &W);
	}
	if (rc == 0)
		*dim = q;
	else {
		free(*H);
		*H = NULL;
	}
	hodge_wt_free(&W);
	hodge_restrict_free(&r);
	return rc;
}
