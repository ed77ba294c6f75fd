/*
 * harm.c - S-orthonormal bases of the harmonic spaces H_{k,t} = ker L_{k,t}
 * and H_{k,n} = ker L_{k,n} (paper Sec. 3.4-3.6 and 3.8).
 *
 * Two routes.  eigen: the dim lowest eigenpairs of L h = lambda S h by
 * ARPACK (shift-invert), with the count of near-zero eigenvalues checked
 * against the Betti number.  free: no eigensolve, only scalar Poisson
 * problems, in the form convention of the paper:
 *   H_{1,n} (beta2): D0 phi, phi harmonic, 1 on one boundary component
 *                    and 0 on the others (Dirichlet problem on vertices);
 *   H_{2,t} (beta2): the mirror on the dual graph (tets, ghost values on
 *                    the boundary faces of one component);
 *   H_{1,t} (beta1): closed cochains vanishing on a spanning tree of
 *                    edges, minus their exact part (Neumann, vertices);
 *   H_{2,n} (beta1): the mirror: closed dual cochains vanishing on a
 *                    dual spanning tree, minus their dual exact part.
 * Both routes end with an S-orthonormalization.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* Modified Gram-Schmidt in the W-inner product, twice for stability. */
int
hodge_orthonormalize_wt(hodge_ctx *c, double *H, int m, const hodge_wt *W)
{
	int pass, a, b, n = W->n;
	long i;

	for (pass = 0; pass < 2; pass++)
		for (a = 0; a < m; a++) {
			double *x = H + (size_t)a * n, nrm;
			for (b = 0; b < a; b++) {
				const double *y = H + (size_t)b * n;
				double d = hodge_wt_dot(W, x, y);
				for (i = 0; i < n; i++)
					x[i] -= d * y[i];
			}
			nrm = hodge_wt_dot(W, x, x);
			/* an indefinite star can be negative on the harmonic
			 * space: no S-orthonormal basis, said as such */
			if (nrm < 0 && isfinite(nrm))
				return hodge_fail(c, HODGE_ENUM, "harmonic basis: "
				    "vector %d has <h, h>_S = %g < 0: the star "
				    "is indefinite on the harmonic space, which "
				    "has no S-orthonormal basis", a + 1, nrm);
			if (!(nrm > 0) || !isfinite(nrm))
				return hodge_fail(c, HODGE_ENUM, "harmonic basis: "
				    "vector %d is linearly dependent on the "
				    "others", a + 1);
			nrm = sqrt(nrm);
			for (i = 0; i < n; i++)
				x[i] /= nrm;
		}
	return 0;
}

int
hodge_orthonormalize(hodge_ctx *c, double *H, int n, int m, const double *w)
{
	hodge_wt W;

	hodge_wt_diag(&W, w, n);
	return hodge_orthonormalize_wt(c, H, m, &W);
}

/* Component of each tet: that of its first vertex (via D2, D1, D0). */
static int
tet_component(const hodge_ops *op, int t)
{
	int f = op->D[2].j[op->D[2].p[t]];
	int e = op->D[1].j[op->D[1].p[f]];
	return op->vcomp[op->D[0].j[op->D[0].p[e]]];
}

/* Boundary components that get a field: all but the last one of each
 * connected component (their fields add up to the constant).  */
static int
pick_components(hodge_ctx *c, const hodge_ops *op, int **list)
{
	int *last = hodge_malloc(c, op->ncomp, sizeof *last);
	int *bc2c = hodge_malloc(c, op->nbcomp, sizeof *bc2c);
	int f, b, n = 0;

	*list = hodge_malloc(c, op->nbcomp, sizeof **list);
	if (!last || !bc2c || !*list) {
		free(last);
		free(bc2c);
		free(*list);
		return -1;
	}
	for (b = 0; b < op->ncomp; b++)
		last[b] = -1;
	for (b = 0; b < op->nbcomp; b++)
		bc2c[b] = -1;
	for (f = 0; f < op->n[2]; f++)
		if (op->fbcomp[f] >= 0) {
			int e = op->D[1].j[op->D[1].p[f]];
			bc2c[op->fbcomp[f]] =
			    op->vcomp[op->D[0].j[op->D[0].p[e]]];
		}
	for (b = 0; b < op->nbcomp; b++)
		last[bc2c[b]] = b;
	for (b = 0; b < op->nbcomp; b++)
		if (last[bc2c[b]] != b)
			(*list)[n++] = b;
	free(last);
	free(bc2c);
	return n;
}

/* H_{1,n}: gradients of Dirichlet-harmonic potentials on vertices. */
static int
free_1n(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *rn,
    int dim, double *H)
{
	const hodge_csr *D0 = &op->D[0];
	int *pick = NULL, *vb = NULL, np, j, v, e, rc = -1;
	double *phi = NULL, *rhs = NULL, *g = NULL, *sg = NULL, *t = NULL;
	hodge_csr L;

	memset(&L, 0, sizeof L);
	if ((np = pick_components(c, op, &pick)) < 0)
		return -1;
	if (np != dim) {
		hodge_fail(c, HODGE_ENUM, "H1n: %d boundary components to "
		    "use, but beta2 = %d", np, dim);
		goto out;
	}
	/* boundary component of each boundary vertex */
	if (!(vb = hodge_malloc(c, op->n[0], sizeof *vb)))
		goto out;
	for (v = 0; v < op->n[0]; v++)
		vb[v] = -1;
	for (j = 0; j < op->n[2]; j++)
		if (op->fbcomp[j] >= 0) {
			long q, z;
			for (q = op->D[1].p[j]; q < op->D[1].p[j + 1]; q++)
				for (e = op->D[1].j[q], z = D0->p[e];
				    z < D0->p[e + 1]; z++)
					vb[D0->j[z]] = op->fbcomp[j];
		}
	phi = hodge_calloc(c, (size_t)op->n[0] * dim, sizeof *phi);
	rhs = hodge_calloc(c, (size_t)rn->n[0] * dim + 1, sizeof *rhs);
	if (!phi || !rhs)
		goto out;
	for (j = 0; j < dim; j++)
		for (v = 0; v < op->n[0]; v++)
			phi[(size_t)j * op->n[0] + v] = vb[v] == pick[j];
	/* rhs = -(D0^T S1 D0 phi_b) at the interior vertices */
	g = hodge_malloc(c, (size_t)op->n[1] * dim + 1, sizeof *g);
	sg = hodge_malloc(c, (size_t)op->n[1] * dim + 1, sizeof *sg);
	t = hodge_malloc(c, (size_t)op->n[0] * dim + 1, sizeof *t);
	if (!g || !sg || !t)
		goto out;
	hodge_csr_mul(D0, phi, dim, g);
	hodge_star_apply(op, 1, g, dim, sg);
	hodge_csr_tmul(D0, sg, dim, t);
	for (j = 0; j < dim; j++)
		for (v = 0; v < rn->n[0]; v++)
			rhs[(size_t)j * rn->n[0] + v] =
			    -t[(size_t)j * op->n[0] + rn->idx[0][v]];
	/* L0n, built as the potential alpha's (potentials.c): a stage
	 * that solves both factors it once (hodge_cache_begin) */
	if (rn->n[0] > 0) {
		if (hodge_laplacian(c, op, rn, 0, &L) < 0 ||
		    hodge_solve_refined(c, &L, NULL, 0, NULL, rhs, dim, NULL,
		    NULL) < 0)
			goto out;
		for (j = 0; j < dim; j++)
			for (v = 0; v < rn->n[0]; v++)
				phi[(size_t)j * op->n[0] + rn->idx[0][v]] =
				    rhs[(size_t)j * rn->n[0] + v];
	}
	/* h = P1 D0 phi */
	for (j = 0; j < dim; j++)
		for (e = 0; e < rn->n[1]; e++) {
			int ge = rn->idx[1][e];
			long q = D0->p[ge];
			const double *p = phi + (size_t)j * op->n[0];
			H[(size_t)j * rn->n[1] + e] = D0->x[q] * p[D0->j[q]] +
			    D0->x[q + 1] * p[D0->j[q + 1]];
		}
	rc = 0;
out:
	hodge_csr_free(&L);
	free(pick);
	free(vb);
	free(phi);
	free(rhs);
	free(g);
	free(sg);
	free(t);
	return rc;
}

/*
 * The scalar Laplacian on d-simplices under the restriction r (L_{0,X}
 * for d = 0, L_{3,X} for d = 3) with its kernel (the constants per
 * component, of L_{0,t} and L_{3,n}; none otherwise): B (r->n[d] x m)
 * is replaced by L^+ B.  The one construction of these systems: the
 * bases here and the scalar route's potentials both call it, so the
 * solver cache (hodge_cache_begin) finds the same system and a stage
 * factors each Laplacian once.  The kernel's weight is the star's
 * diagonal, or its substitute for a sparse S0 (the weight only decides
 * which constant the solution carries).  resid, steps as
 * hodge_solve_refined; mark: a phase "assemble" once L is built.
 */
int
hodge_scalar_solve(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    int d, double *B, int m, double *resid, int *steps, int mark)
{
	hodge_harm_info info;
	hodge_csr L;
	double *K = NULL, *w = NULL;
	int rc = -1, q = 0;
	hodge_bc bc = r->bc;

	memset(&L, 0, sizeof L);
	memset(&info, 0, sizeof info);
	if (steps)
		*steps = 0;
	if (r->n[d] == 0 || m == 0)
		return 0;
	if (hodge_laplacian(c, op, r, d, &L) < 0)
		goto out;
	if ((d == 0 && bc == HODGE_BC_TANGENTIAL) ||
	    (d == 3 && bc == HODGE_BC_NORMAL)) {
		/* the basis names its own step and clears it after: the
		 * caller's ("alpha_t") goes on naming the solve */
		char step[sizeof c->pstep];

		memcpy(step, c->pstep, sizeof step);
		if (hodge_harm_basis(c, op, d, bc, HODGE_HARM_FREE, &info,
		    &K) < 0 || !(w = hodge_star_subst(c, op, r, d, 0)))
			goto out;
		hodge_progress_step(c, step[0] ? step : NULL);
		q = info.dim;
	}
	if (mark)
		hodge_phase(c, "assemble", NULL);
	rc = hodge_solve_refined(c, &L, K, q, w, B, m, resid, steps);
out:
	hodge_harm_info_free(&info);
	hodge_csr_free(&L);
	free(K);
	free(w);
	return rc;
}

/*
 * g = K^{-1} x for the tet-graph Laplacian K = D2_X S2_X^{-1} D2_X^T
 * (X: all faces under the tangential restriction, the interior ones
 * under the normal one; then g up to the constants), through L_{3,X} =
 * S3 K S3: g = S3 L3^+ S3 x.  x (n3 x m) in place.
 */
static int
tet_graph_solve(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *r,
    double *x, int m)
{
	int nt = op->n[3], t, j;

	/* S3 K S3 is L3 only with the true S2^{-1} */
	if (hodge_star_diagonal(c, op, 2, "the tet-graph Laplacian "
	    "D2 S2^-1 D2^T") < 0 || hodge_star_diagonal(c, op, 3,
	    "the tet-graph Laplacian") < 0)
		return -1;
	for (j = 0; j < m; j++)
		for (t = 0; t < nt; t++)
			x[(size_t)j * nt + t] *= op->S[3][t];
	if (hodge_scalar_solve(c, op, r, 3, x, m, NULL, NULL, 0) < 0)
		return -1;
	for (j = 0; j < m; j++)
		for (t = 0; t < nt; t++)
			x[(size_t)j * nt + t] *= op->S[3][t];
	return 0;
}

/* H_{2,t}: the mirror of H_{1,n} on the dual graph. */
static int
free_2t(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *rt,
    int dim, double *H)
{
	const hodge_csr *D2 = &op->D[2];
	int *pick = NULL, np, j, t, f, rc = -1, nt = op->n[3], nf = op->n[2];
	double *g = NULL, *b = NULL, *u = NULL;

	if ((np = pick_components(c, op, &pick)) < 0)
		return -1;
	if (np != dim) {
		hodge_fail(c, HODGE_ENUM, "H2t: %d boundary components to "
		    "use, but beta2 = %d", np, dim);
		goto out;
	}
	g = hodge_calloc(c, (size_t)nt * dim + 1, sizeof *g);
	b = hodge_calloc(c, (size_t)nf * dim + 1, sizeof *b);
	u = hodge_malloc(c, (size_t)nf * dim + 1, sizeof *u);
	if (!g || !b || !u)
		goto out;
	/* b_f = eps_T D2[T_f, f] on the boundary faces of the chosen
	 * component: eps (the orientation object) makes the boundary a
	 * closed oriented surface, so D1^T b = 0 and h is curl-free */
	for (t = 0; t < nt; t++) {
		long q;
		for (q = D2->p[t]; q < D2->p[t + 1]; q++) {
			f = D2->j[q];
			for (j = 0; j < dim; j++)
				if (op->fbcomp[f] == pick[j])
					b[(size_t)j * nf + f] = op->orient[t] *
					    D2->x[q];
		}
	}
	if (hodge_star_sparse(op, 2)) {
		/* h = S2^{-1} (D2^T g - b), g = K^{-1} D2 S2^{-1} b: the
		 * mixed form with f = b, x = 0 has y = -h */
		if (hodge_saddle_solve(c, op, rt, b, NULL, dim, H, NULL,
		    NULL) < 0)
			goto out;
		for (size_t z = 0; z < (size_t)nf * dim; z++)
			H[z] = -H[z];
		rc = 0;
		goto out;
	}
	/* g = K^{-1} D2 S2^{-1} b */
	for (j = 0; j < dim; j++)
		for (f = 0; f < nf; f++)
			u[(size_t)j * nf + f] = b[(size_t)j * nf + f] /
			    op->S[2][f];
	hodge_csr_mul(D2, u, dim, g);
	if (tet_graph_solve(c, op, rt, g, dim) < 0)
		goto out;
	/* h = S2^{-1} (D2^T g - b) */
	hodge_csr_tmul(D2, g, dim, u);
	for (j = 0; j < dim; j++)
		for (f = 0; f < nf; f++)
			H[(size_t)j * nf + f] = (u[(size_t)j * nf + f] -
			    b[(size_t)j * nf + f]) / op->S[2][f];
	rc = 0;
out:
	free(pick);
	free(g);
	free(b);
	free(u);
	return rc;
}

/* H_{1,t}: closed cochains off a spanning tree, minus the exact part. */
static int
free_1t(hodge_ctx *c, const hodge_ops *op, int dim, double *H)
{
	const hodge_csr *D0 = &op->D[0];
	int ne = op->n[1], nv = op->n[0], *ends = NULL;
	int e, j, rc = -1;
	unsigned char *tree = NULL;
	double *phi = NULL, *u = NULL, *g = NULL;
	hodge_restrict rt;

	memset(&rt, 0, sizeof rt);
	ends = hodge_malloc(c, 2 * (size_t)ne + 1, sizeof *ends);
	tree = hodge_malloc(c, ne + 1, 1);
	phi = hodge_malloc(c, (size_t)nv * dim + 1, sizeof *phi);
	u = hodge_malloc(c, (size_t)ne * dim + 1, sizeof *u);
	g = hodge_malloc(c, (size_t)ne * dim + 1, sizeof *g);
	if (!ends || !tree || !phi || !u || !g)
		goto out;
	for (e = 0; e < ne; e++) {
		ends[2 * e] = D0->j[D0->p[e]];
		ends[2 * e + 1] = D0->j[D0->p[e] + 1];
	}
	if (hodge_spanning_forest(c, nv, ne, ends, tree) < 0 ||
	    hodge_null_basis(c, &op->D[1], tree, dim, H) < 0)
		goto out;
	/* L0t phi = D0^T S1 z (constants as kernel), h = z - D0 phi */
	hodge_star_apply(op, 1, H, dim, u);
	hodge_csr_tmul(D0, u, dim, phi);
	if (hodge_restrict_make(c, op, HODGE_BC_TANGENTIAL, NULL, &rt) < 0 ||
	    hodge_scalar_solve(c, op, &rt, 0, phi, dim, NULL, NULL,
	    0) < 0)
		goto out;
	hodge_csr_mul(D0, phi, dim, g);
	for (j = 0; j < dim; j++)
		for (e = 0; e < ne; e++)
			H[(size_t)j * ne + e] -= g[(size_t)j * ne + e];
	rc = 0;
out:
	hodge_restrict_free(&rt);
	free(ends);
	free(tree);
	free(phi);
	free(u);
	free(g);
	return rc;
}

/* H_{2,n}: closed dual cochains off a dual tree, minus the exact part. */
static int
free_2n(hodge_ctx *c, const hodge_ops *op, const hodge_restrict *rn,
    int dim, double *H)
{
	const hodge_csr *D2 = &op->D[2];
	int nt = op->n[3], nf = op->n[2], nfi = rn->n[2], *ends = NULL;
	int f, j, t, rc = -1;
	unsigned char *tree = NULL;
	double *u = NULL, *g = NULL;
	hodge_csr A, At;

	memset(&A, 0, sizeof A);
	memset(&At, 0, sizeof At);
	ends = hodge_malloc(c, 2 * (size_t)nfi + 2, sizeof *ends);
	tree = hodge_malloc(c, nfi + 1, 1);
	u = hodge_calloc(c, (size_t)nf * dim + 1, sizeof *u);
	g = hodge_malloc(c, (size_t)nt * dim + 1, sizeof *g);
	if (!ends || !tree || !u || !g)
		goto out;
	/* the dual graph: tets joined by interior faces */
	for (f = 0; f < nfi; f++)
		ends[2 * f] = ends[2 * f + 1] = -1;
	for (t = 0; t < nt; t++) {
		long q;
		for (q = D2->p[t]; q < D2->p[t + 1]; q++) {
			int fi = rn->map[2][D2->j[q]];
			if (fi < 0)
				continue;
			ends[2 * fi + (ends[2 * fi] >= 0)] = t;
		}
	}
	/* closedness: D1_int^T z = 0 (rows interior edges) */
	if (hodge_spanning_forest(c, nt, nfi, ends, tree) < 0 ||
	    hodge_csr_select(c, &op->D[1], rn->map[2], nfi, rn->map[1],
	    rn->n[1], &A) < 0 || hodge_csr_transpose(c, &A, &At) < 0 ||
	    hodge_null_basis(c, &At, tree, dim, H) < 0)
		goto out;
	if (hodge_star_sparse(op, 2)) {
		/* h = S2_int^{-1} (z - D2_int^T g): the mixed form with
		 * f = z, x = 0 has y = h */
		double *z = hodge_malloc(c, (size_t)nfi * dim + 1, sizeof *z);
		if (!z)
			goto out;
		memcpy(z, H, (size_t)nfi * dim * sizeof *z);
		rc = hodge_saddle_solve(c, op, rn, z, NULL, dim, H, NULL, NULL);
		free(z);
		goto out;
	}
	/* g = K^{-1} D2_int S2_int^{-1} z (up to constants), on all faces
	 * with zeros on the boundary ones */
	for (j = 0; j < dim; j++)
		for (f = 0; f < nfi; f++)
			u[(size_t)j * nf + rn->idx[2][f]] =
			    H[(size_t)j * nfi + f] / op->S[2][rn->idx[2][f]];
	hodge_csr_mul(D2, u, dim, g);
	if (tet_graph_solve(c, op, rn, g, dim) < 0)
		goto out;
	/* h = S2_int^{-1} (z - D2_int^T g) */
	hodge_csr_tmul(D2, g, dim, u);
	for (j = 0; j < dim; j++)
		for (f = 0; f < nfi; f++) {
			int gf = rn->idx[2][f];
			H[(size_t)j * nfi + f] = (H[(size_t)j * nfi + f] -
			    u[(size_t)j * nf + gf]) / op->S[2][gf];
		}
	rc = 0;
out:
	hodge_csr_free(&A);
	hodge_csr_free(&At);
	free(ends);
	free(tree);
	free(u);
	free(g);
	return rc;
}

/*
 * Trivial kernels, one field per component: ker L0t holds the constant
 * 0-forms; ker L3n the constant densities, whose 3-form is eps_T |T| =
 * eps_T / S3 (tets are oriented by sorted vertices, not by space).
 * L0n and L3t are non-singular.
 */
static void
constants(const hodge_ops *op, int k, int dim, double *H)
{
	int n = op->n[k], i;

	if (k != 0 && k != 3)
		return;
	for (i = 0; i < n; i++) {
		int comp = k == 0 ? op->vcomp[i] : tet_component(op, i);
		if (comp < dim)
			H[(size_t)comp * n + i] = k == 0 ? 1 :
			    op->orient[i] / op->S[3][i];
	}
}

int
hodge_harm_dim(const hodge_ops *op, int k, hodge_bc bc)
{
	if (bc == HODGE_BC_REGION)
		return -1;
	switch (k) {
	case 0:
		return bc == HODGE_BC_TANGENTIAL ? op->betti[0] : 0;
	case 1:
		return op->betti[bc == HODGE_BC_TANGENTIAL ? 1 : 2];
	case 2:
		return op->betti[bc == HODGE_BC_TANGENTIAL ? 2 : 1];
	default:
		return bc == HODGE_BC_NORMAL ? op->betti[0] : 0;
	}
}

/* Near-zero test of the eigen route, relative to the largest found. */
#define HODGE_ZERO_TOL 1e-8

hodge_harm_route
hodge_harm_pick(const hodge_ops *op, int k, hodge_harm_route route)
{
	if (route != HODGE_HARM_AUTO)
		return route;
	return k >= 0 && k <= 3 && op->n[k] > HODGE_HARM_EIGEN_MAX ?
	    HODGE_HARM_FREE : HODGE_HARM_EIGEN;
}

int
hodge_harm_basis(hodge_ctx *c, const hodge_ops *op, int k, hodge_bc bc,
    hodge_harm_route route, hodge_harm_info *info, double **Hout)
{
	hodge_restrict r;
	hodge_csr L;
	hodge_wt W;
	double *H = NULL;
	int dim = hodge_harm_dim(op, k, bc), n, rc = -1, i;

	memset(info, 0, sizeof *info);
	memset(&L, 0, sizeof L);
	memset(&W, 0, sizeof W);
	*Hout = NULL;
	route = hodge_harm_pick(op, k, route);
	if (dim < 0)
		return hodge_fail(c, HODGE_EUSAGE, "no harmonic basis for "
		    "mixed boundary conditions yet");
	if (hodge_restrict_make(c, op, bc, NULL, &r) < 0)
		return -1;
	/* the status line names the basis: "H2t: factor ..." */
	{
		char step[16];

		snprintf(step, sizeof step, "H%d%c", k, bc ==
		    HODGE_BC_TANGENTIAL ? 't' : 'n');
		hodge_progress_step(c, step);
	}
	n = r.n[k];
	info->n = n;
	info->dim = dim;
	/* the constants of ker L3n are eps_T / S3 */
	if ((k == 3 && hodge_star_diagonal(c, op, 3, "the constant "
	    "3-forms") < 0) || hodge_wt_make(c, op, &r, k, &W) < 0 ||
	    !(H = hodge_calloc(c, (size_t)n * dim + 1, sizeof *H)))
		goto out;
	if (k == 0 || k == 3 || (dim == 0 && (route == HODGE_HARM_FREE ||
	    n == 0))) {
		/* nothing to solve: constants, or an empty basis */
		constants(op, k, dim, H);
	} else if (route == HODGE_HARM_FREE) {
		if (k == 1 && bc == HODGE_BC_NORMAL)
			rc = free_1n(c, op, &r, dim, H);
		else if (k == 2 && bc == HODGE_BC_TANGENTIAL)
			rc = free_2t(c, op, &r, dim, H);
		else if (k == 1)
			rc = free_1t(c, op, dim, H);
		else
			rc = free_2n(c, op, &r, dim, H);
		if (rc < 0)
			goto out;
		rc = -1;
	} else {
		int nev = dim + HODGE_HARM_EXTRA, nz = 0;
		double sigma;

		if (nev > n)
			nev = n;
		/* with a sparse star L holds the substitute of Sec. 5.5 for
		 * S_{k-1}^{-1} (hodge_laplacian), which keeps the kernel */
		if (hodge_laplacian(c, op, &r, k, &L) < 0)
			goto out;
		sigma = hodge_eig_shift(hodge_csr_trace(&L),
		    hodge_wt_trace(&W));
		info->nev = nev;
		info->sigma = sigma;
		if (!(info->vals = hodge_malloc(c, nev ? nev : 1,
		    sizeof *info->vals)))
			goto out;
		{
			double *vecs = hodge_malloc(c, (size_t)n * nev + 1,
			    sizeof *vecs);
			if (!vecs || hodge_eig_near_wt(c, &L, &W, nev, sigma,
			    info->vals, vecs) < 0) {
				free(vecs);
				goto out;
			}
			for (i = 0; i < nev; i++)
				if (fabs(info->vals[i]) <= HODGE_ZERO_TOL *
				    fabs(info->vals[nev - 1]))
					nz++;
			info->nzero = nz;
			info->gap = nz > 0 && nz < nev ? info->vals[nz] /
			    fmax(fabs(info->vals[nz - 1]), 1e-300) : 0;
			if (nz != dim || nz == nev) {
				free(vecs);
				hodge_fail(c, HODGE_ENUM, "L%d%c: %d near-zero "
				    "eigenvalues (|lambda| <= %g * %g) among "
				    "the %d lowest, but the Betti number says "
				    "%d: no clean harmonic space (smallest "
				    "eigenvalues %g, %g)", k,
				    bc == HODGE_BC_TANGENTIAL ? 't' : 'n', nz,
				    HODGE_ZERO_TOL, fabs(info->vals[nev - 1]),
				    nev, dim, info->vals[0],
				    nev > 1 ? info->vals[1] : 0);
				goto out;
			}
			memcpy(H, vecs, (size_t)n * dim * sizeof *H);
			free(vecs);
		}
	}
	if (hodge_orthonormalize_wt(c, H, dim, &W) < 0)
		goto out;
	*Hout = H;
	H = NULL;
	rc = 0;
out:
	hodge_progress_step(c, NULL);
	hodge_restrict_free(&r);
	hodge_csr_free(&L);
	hodge_wt_free(&W);
	free(H);
	return rc;
}

void
hodge_harm_info_free(hodge_harm_info *info)
{
	free(info->vals);
	memset(info, 0, sizeof *info);
}
