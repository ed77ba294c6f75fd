/*
 * whitney.c - discrete forms back to fields: the Whitney forms of a
 * cochain evaluated at the tets' barycenters, and averaged at the
 * vertices.  Arrays in, arrays out: no stream, no file format (the
 * command hodge-vtk reads the stream and writes VTK around this).
 *
 * In a tet with vertices p_0..p_3 and barycentric coordinates lambda_i,
 * the Whitney forms of its simplices (Whitney 1957; Bossavit 1988; the
 * interpolation the paper's DEC is consistent with, Sec. 3.1) are
 *   edge (i,j):    W = lambda_i grad lambda_j - lambda_j grad lambda_i
 *   face (i,j,k):  W = 2 (lambda_i grad lambda_j x grad lambda_k
 *                       + lambda_j grad lambda_k x grad lambda_i
 *                       + lambda_k grad lambda_i x grad lambda_j)
 *   tet:           W = 1 / vol (a density; vol signed, of the tet as
 *                  given)
 * as vector proxies (a 2-form's proxy is the vector whose flux it is).
 * The field of a k-cochain w is sum_s w_s W_s over the tet's k-simplices.
 * At the barycenter every lambda is 1/4, so
 *   1-form: (1/4) sum_{i<j} w_ij (grad lambda_j - grad lambda_i)
 *   2-form: (1/2) sum_{i<j<k} w_ijk (grad lambda_j x grad lambda_k
 *           + grad lambda_k x grad lambda_i + grad lambda_i x grad lambda_j).
 * W_s integrates to 1 over s with s's orientation (i<j<k: the edge from i
 * to j, the face with normal (p_j-p_i) x (p_k-p_i)) and to 0 over the
 * other k-simplices, so the Whitney field of the cochain of a constant
 * vector field (its line integrals or fluxes) is that constant: the
 * Whitney forms span the constant fields in every tet.
 *
 * The gradients: with e_m = p_m - p_0 and det = e_1 . (e_2 x e_3),
 *   grad lambda_1 = (e_2 x e_3) / det, grad lambda_2 = (e_3 x e_1) / det,
 *   grad lambda_3 = (e_1 x e_2) / det, grad lambda_0 = -(the three).
 * They do not depend on the orientation of the tet: only the 3-form's
 * density does, through the sign of vol.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

/* Local k-simplices of a tet, in the order of the ts[] tables. */
static const int ledge[6][2] = {
	{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}
};
static const int lface[4][3] = {	/* opposite local vertex 0..3 */
	{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}
};

static int
tuple_cmp(const int *a, const int *b, int nc)
{
	int i;

	for (i = 0; i < nc; i++)
		if (a[i] != b[i])
			return a[i] < b[i] ? -1 : 1;
	return 0;
}

/* qsort_r is not C11: a small merge sort of indices by their tuple. */
static void
msort(int *idx, int *tmp, int n, const int *simp, int nc)
{
	int h, i, j, k;

	if (n < 2)
		return;
	h = n / 2;
	msort(idx, tmp, h, simp, nc);
	msort(idx + h, tmp, n - h, simp, nc);
	for (i = 0, j = h, k = 0; i < h && j < n; )
		tmp[k++] = tuple_cmp(simp + (size_t)nc * idx[i],
		    simp + (size_t)nc * idx[j], nc) <= 0 ? idx[i++] : idx[j++];
	while (i < h)
		tmp[k++] = idx[i++];
	while (j < n)
		tmp[k++] = idx[j++];
	memcpy(idx, tmp, (size_t)n * sizeof *idx);
}

static int
find(const int *idx, int n, const int *simp, int nc, const int *key)
{
	int lo = 0, hi = n - 1;

	while (lo <= hi) {
		int mid = lo + (hi - lo) / 2;
		int c = tuple_cmp(simp + (size_t)nc * idx[mid], key, nc);

		if (c == 0)
			return idx[mid];
		if (c < 0)
			lo = mid + 1;
		else
			hi = mid - 1;
	}
	return -1;
}

int
hodge_whitney_index(hodge_ctx *c, int k, int nt, const int *tet, int ns,
    const int *simp, int *ts)
{
	int *idx, *tmp, t, s, nl = k == 1 ? 6 : 4, nc = k + 1;

	if (k != 1 && k != 2)
		return hodge_fail(c, HODGE_EDATA, "whitney: degree %d has no "
		    "simplex table (1 or 2)", k);
	idx = hodge_malloc(c, (size_t)ns + 1, sizeof *idx);
	tmp = hodge_malloc(c, (size_t)ns + 1, sizeof *tmp);
	if (!idx || !tmp) {
		free(idx);
		free(tmp);
		return -1;
	}
	for (s = 0; s < ns; s++)
		idx[s] = s;
	msort(idx, tmp, ns, simp, nc);
	for (s = 1; s < ns; s++)
		if (tuple_cmp(simp + (size_t)nc * idx[s - 1],
		    simp + (size_t)nc * idx[s], nc) == 0) {
			hodge_fail(c, HODGE_EDATA, "%s %d and %d have the same "
			    "vertices", k == 1 ? "edges" : "faces",
			    idx[s - 1] + 1, idx[s] + 1);
			free(idx);
			free(tmp);
			return -1;
		}
	for (t = 0; t < nt; t++) {
		const int *v = tet + 4 * (size_t)t;
		int l, key[3];

		for (l = 0; l < nl; l++) {
			int m;

			for (m = 0; m < nc; m++)
				key[m] = v[k == 1 ? ledge[l][m] : lface[l][m]];
			if ((s = find(idx, ns, simp, nc, key)) < 0) {
				free(idx);
				free(tmp);
				if (k == 1)
					return hodge_fail(c, HODGE_EDATA, "tet "
					    "%d: edge %d %d is not among the %d "
					    "edges", t + 1, key[0] + 1,
					    key[1] + 1, ns);
				return hodge_fail(c, HODGE_EDATA, "tet %d: face "
				    "%d %d %d is not among the %d faces", t + 1,
				    key[0] + 1, key[1] + 1, key[2] + 1, ns);
			}
			ts[(size_t)nl * t + l] = s;
		}
	}
	free(idx);
	free(tmp);
	return 0;
}

int
hodge_whitney_volumes(hodge_ctx *c, const double *xyz, int nt,
    const int *tet, double *vol)
{
	int t;

	for (t = 0; t < nt; t++) {
		const int *v = tet + 4 * (size_t)t;

		vol[t] = hodge_tet_volume(xyz + 3 * (size_t)v[0],
		    xyz + 3 * (size_t)v[1], xyz + 3 * (size_t)v[2],
		    xyz + 3 * (size_t)v[3]);
		if (!(vol[t] != 0) || !isfinite(vol[t]))
			return hodge_fail(c, HODGE_EDATA, "tet %d (vertices "
			    "%d %d %d %d) has volume %g: no Whitney forms on "
			    "it", t + 1, v[0] + 1, v[1] + 1, v[2] + 1,
			    v[3] + 1, vol[t]);
	}
	return 0;
}

static void
cross(const double *a, const double *b, double *out)
{
	out[0] = a[1] * b[2] - a[2] * b[1];
	out[1] = a[2] * b[0] - a[0] * b[2];
	out[2] = a[0] * b[1] - a[1] * b[0];
}

void
hodge_tet_gradients(const double *xyz, const int *v, double g[4][3])
{
	double e[3][3], det;
	int m, i;

	for (m = 0; m < 3; m++)
		for (i = 0; i < 3; i++)
			e[m][i] = xyz[3 * (size_t)v[m + 1] + i] -
			    xyz[3 * (size_t)v[0] + i];
	cross(e[1], e[2], g[1]);
	cross(e[2], e[0], g[2]);
	cross(e[0], e[1], g[3]);
	det = e[0][0] * g[1][0] + e[0][1] * g[1][1] + e[0][2] * g[1][2];
	for (i = 0; i < 3; i++) {
		g[1][i] /= det;
		g[2][i] /= det;
		g[3][i] /= det;
		g[0][i] = -(g[1][i] + g[2][i] + g[3][i]);
	}
}

void
hodge_whitney_bary(int k, const double *xyz, int nt, const int *tet,
    const int *ts, const double *vol, const double *w, double *out)
{
	int t;

	if (k == 0) {
		for (t = 0; t < nt; t++) {
			const int *v = tet + 4 * (size_t)t;

			out[t] = 0.25 * (w[v[0]] + w[v[1]] + w[v[2]] +
			    w[v[3]]);
		}
		return;
	}
	if (k == 3) {
		for (t = 0; t < nt; t++)
			out[t] = w[t] / vol[t];
		return;
	}
#pragma omp parallel for schedule(static) if (nt > 20000)
	for (t = 0; t < nt; t++) {
		double g[4][3], x[3] = {0, 0, 0}, a[3], b[3], d[3];
		int l, i;

		hodge_tet_gradients(xyz, tet + 4 * (size_t)t, g);
		if (k == 1) {
			/* (1/4) sum w_ij (grad l_j - grad l_i) */
			for (l = 0; l < 6; l++) {
				double we = w[ts[6 * (size_t)t + l]];
				const double *gi = g[ledge[l][0]];
				const double *gj = g[ledge[l][1]];

				for (i = 0; i < 3; i++)
					x[i] += we * (gj[i] - gi[i]);
			}
			for (i = 0; i < 3; i++)
				x[i] *= 0.25;
		} else {
			/* (1/2) sum w_ijk (gj x gk + gk x gi + gi x gj) */
			for (l = 0; l < 4; l++) {
				double wf = w[ts[4 * (size_t)t + l]];
				const double *gi = g[lface[l][0]];
				const double *gj = g[lface[l][1]];
				const double *gk = g[lface[l][2]];

				cross(gj, gk, a);
				cross(gk, gi, b);
				cross(gi, gj, d);
				for (i = 0; i < 3; i++)
					x[i] += wf * (a[i] + b[i] + d[i]);
			}
			for (i = 0; i < 3; i++)
				x[i] *= 0.5;
		}
		for (i = 0; i < 3; i++)
			out[3 * (size_t)t + i] = x[i];
	}
}

int
hodge_whitney_vertex_avg(hodge_ctx *c, int nv, int nt, const int *tet,
    const double *vol, int ncomp, const double *cell, double *out)
{
	double *wsum;
	int t, v, m, i;

	if (!(wsum = hodge_calloc(c, (size_t)nv + 1, sizeof *wsum)))
		return -1;
	memset(out, 0, (size_t)nv * ncomp * sizeof *out);
	for (t = 0; t < nt; t++) {
		double a = fabs(vol[t]);

		for (m = 0; m < 4; m++) {
			v = tet[4 * (size_t)t + m];
			wsum[v] += a;
			for (i = 0; i < ncomp; i++)
				out[(size_t)ncomp * v + i] += a *
				    cell[(size_t)ncomp * t + i];
		}
	}
	for (v = 0; v < nv; v++)
		if (wsum[v] > 0)
			for (i = 0; i < ncomp; i++)
				out[(size_t)ncomp * v + i] /= wsum[v];
	free(wsum);
	return 0;
}
