/*
 * mass.c - the Galerkin Hodge stars of the paper's Sec. 5.5: the mass
 * matrices of the Whitney forms, M_k[s][s'] = sum over tets of the
 * integral of W_s . W_s', symmetric positive definite on every valid
 * mesh.  With lambda the barycentric coordinates of a tet and g = grad
 * lambda (constant on the tet):
 *   W_i   = lambda_i
 *   W_ij  = lambda_i g_j - lambda_j g_i
 *   W_ijk = 2 (lambda_i g_j x g_k + lambda_j g_k x g_i + lambda_k g_i x g_j)
 *   W_t   = 1 / |t|
 * so every integrand is a product of two lambdas times constants, and
 * the rule int lambda_a lambda_b = |t| (1 + [a = b]) / 20 makes the
 * quadrature exact.  Simplices are oriented by their ascending vertices
 * (a tet's vertices are sorted, so local order is global order), and a
 * constant field's cochain reconstructs to that field exactly.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* Local edges 01 02 03 12 13 23 and faces opposite vertex 0..3, as in
 * hodge_complex (te[], tf[]). */
static const int LE[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
static const int LF[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

static double
dot3(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void
cross3(const double *a, const double *b, double *r)
{
	r[0] = a[1] * b[2] - a[2] * b[1];
	r[1] = a[2] * b[0] - a[0] * b[2];
	r[2] = a[0] * b[1] - a[1] * b[0];
}

/* The gradients of the 4 barycentric coordinates, and |volume|. */
static double
gradients(const double *xyz, const int *tv, double g[4][3])
{
	hodge_tet_gradients(xyz, tv, g);
	return fabs(hodge_tet_volume(xyz + 3 * tv[0], xyz + 3 * tv[1],
	    xyz + 3 * tv[2], xyz + 3 * tv[3]));
}

/* int lambda_a lambda_b over the tet */
static double
ll(double vol, int a, int b)
{
	return vol * (a == b ? 2 : 1) / 20;
}

/* The local mass matrix of degree d (n x n, n = 4, 6, 4, 1). */
static int
local(int d, const double *xyz, const int *tv, double *m)
{
	double g[4][3], vol = gradients(xyz, tv, g);
	int n = d == 1 ? 6 : d == 3 ? 1 : 4, r, s, p, q;

	if (d == 3) {
		m[0] = 1 / vol;
		return 1;
	}
	for (r = 0; r < n; r++)
		for (s = 0; s < n; s++) {
			double v = 0;

			if (d == 0)
				v = ll(vol, r, s);
			else if (d == 1) {
				int a = LE[r][0], b = LE[r][1];
				int c = LE[s][0], e = LE[s][1];

				v = ll(vol, a, c) * dot3(g[b], g[e]) -
				    ll(vol, a, e) * dot3(g[b], g[c]) -
				    ll(vol, b, c) * dot3(g[a], g[e]) +
				    ll(vol, b, e) * dot3(g[a], g[c]);
			} else {
				/* W = 2 sum_p lambda_{x_p} u_p over the face's
				 * three cyclic terms */
				int x[2][3];
				double u[2][3][3];
				int h;

				for (h = 0; h < 2; h++) {
					const int *f = LF[h ? s : r];

					for (p = 0; p < 3; p++) {
						x[h][p] = f[p];
						cross3(g[f[(p + 1) % 3]],
						    g[f[(p + 2) % 3]], u[h][p]);
					}
				}
				for (p = 0; p < 3; p++)
					for (q = 0; q < 3; q++)
						v += 4 * ll(vol, x[0][p], x[1][q]) *
						    dot3(u[0][p], u[1][q]);
			}
			m[r * n + s] = v;
		}
	return n;
}

int
hodge_whitney_mass(hodge_ctx *c, const hodge_complex *k, int d,
    hodge_csr *M)
{
	int n = d == 1 ? 6 : d == 3 ? 1 : 4, nt = k->n[3], t, r, rc = -1;
	long per = (long)n * (n + 1) / 2, q, w;
	int *ti = NULL, *tj = NULL;
	double *tx = NULL;

	memset(M, 0, sizeof *M);
	if (d < 0 || d > 3)
		return hodge_fail(c, HODGE_EUSAGE, "no Whitney %d-forms", d);
	ti = hodge_malloc(c, (size_t)per * nt + 1, sizeof *ti);
	tj = hodge_malloc(c, (size_t)per * nt + 1, sizeof *tj);
	tx = hodge_malloc(c, (size_t)per * nt + 1, sizeof *tx);
	if (!ti || !tj || !tx)
		goto out;
#pragma omp parallel for schedule(static)
	for (t = 0; t < nt; t++) {
		const int *tv = k->tet + 4 * (size_t)t;
		double m[36];
		int gl[6], a, b;
		long o = per * t;

		local(d, k->xyz, tv, m);
		for (a = 0; a < n; a++)
			gl[a] = d == 0 ? tv[a] : d == 1 ? k->te[6 * (size_t)t + a] :
			    d == 2 ? k->tf[4 * (size_t)t + a] : t;
		/* the lower triangle, in global numbering */
		for (a = 0; a < n; a++)
			for (b = 0; b <= a; b++, o++) {
				int ga = gl[a], gb = gl[b];

				ti[o] = ga > gb ? ga : gb;
				tj[o] = ga > gb ? gb : ga;
				tx[o] = m[a * n + b];
			}
	}
	if (hodge_csr_from_triplets(c, M, k->n[d], k->n[d], per * nt, ti, tj,
	    tx) < 0)
		goto out;
	/* sum the duplicates of each (sorted) row in place */
	for (r = 0, w = 0; r < M->nrows; r++) {
		long lo = M->p[r], hi = M->p[r + 1];

		M->p[r] = w;
		for (q = lo; q < hi; q++) {
			if (w > M->p[r] && M->j[w - 1] == M->j[q])
				M->x[w - 1] += M->x[q];
			else {
				M->j[w] = M->j[q];
				M->x[w++] = M->x[q];
			}
		}
	}
	M->p[M->nrows] = w;
	rc = 0;
out:
	free(ti);
	free(tj);
	free(tx);
	if (rc < 0)
		hodge_csr_free(M);
	return rc;
}
