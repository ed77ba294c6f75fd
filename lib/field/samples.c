/*
 * samples.c - fields given as data (a vector or a scalar per vertex or
 * per tet, as simulations write them) turned into k-forms.
 *
 *  per vertex, interpolated linearly (exact for linear fields):
 *   k = 0: the value;  k = 1: ((v_i + v_j) / 2) . (x_j - x_i);
 *   k = 2: ((v_i + v_j + v_k) / 3) . ((x_j - x_i) x (x_k - x_i)) / 2;
 *   k = 3: the mean of the 4 values times the tet's signed volume.
 *  per tet, constant on each tet (exact for constant fields):
 *   k = 1: the |volume|-weighted mean of the tets around the edge,
 *          dotted with x_j - x_i;
 *   k = 2: the same over the one or two tets of the face, dotted with
 *          the face's area vector;
 *   k = 3: the value times the signed volume (a density in, its
 *          integral out);  k = 0 is not defined from tets.
 * Simplices are oriented by their (ascending) vertex order, as in the
 * rest of the suite; a signed volume is that of the sorted tet.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

static void
sub(const double *a, const double *b, double *d)
{
	d[0] = a[0] - b[0];
	d[1] = a[1] - b[1];
	d[2] = a[2] - b[2];
}

/* The area vector of the triangle (a, b, c): (b - a) x (c - a) / 2. */
static void
area(const double *a, const double *b, const double *c, double *n)
{
	double u[3], v[3];

	sub(b, a, u);
	sub(c, a, v);
	n[0] = (u[1] * v[2] - u[2] * v[1]) / 2;
	n[1] = (u[2] * v[0] - u[0] * v[2]) / 2;
	n[2] = (u[0] * v[1] - u[1] * v[0]) / 2;
}

static int
from_vertices(hodge_ctx *c, int k, const double *xyz, int nv, int ns,
    const int *simp, const double *v, double *out)
{
	long s;

#pragma omp parallel for schedule(static)
	for (s = 0; s < ns; s++) {
		const int *q = simp + (size_t)(k + 1) * s;
		double d[3], n[3], m[3];
		int a, j;

		switch (k) {
		case 0:
			out[s] = v[s];
			break;
		case 1:
			sub(xyz + 3 * q[1], xyz + 3 * q[0], d);
			for (j = 0, out[s] = 0; j < 3; j++)
				out[s] += (v[q[0] + (size_t)j * nv] +
				    v[q[1] + (size_t)j * nv]) / 2 * d[j];
			break;
		case 2:
			area(xyz + 3 * q[0], xyz + 3 * q[1], xyz + 3 * q[2], n);
			for (j = 0, out[s] = 0; j < 3; j++) {
				for (a = 0, m[j] = 0; a < 3; a++)
					m[j] += v[q[a] + (size_t)j * nv];
				out[s] += m[j] / 3 * n[j];
			}
			break;
		default:
			out[s] = (v[q[0]] + v[q[1]] + v[q[2]] + v[q[3]]) / 4 *
			    hodge_tet_volume(xyz + 3 * q[0], xyz + 3 * q[1],
			    xyz + 3 * q[2], xyz + 3 * q[3]);
			break;
		}
	}
	(void)c;
	return 0;
}

static int
from_tets(hodge_ctx *c, int k, const double *xyz, int nt, const int *tet,
    int ns, const int *simp, const double *v, double *out)
{
	int per = k == 1 ? 6 : 4, *ts = NULL, t, l, j, rc = -1;
	double *acc = NULL, *wsum = NULL, *vol = NULL;
	long s;

	if (k == 3) {
		for (t = 0; t < nt; t++) {
			const int *q = tet + 4 * (size_t)t;
			out[t] = v[t] * hodge_tet_volume(xyz + 3 * q[0],
			    xyz + 3 * q[1], xyz + 3 * q[2], xyz + 3 * q[3]);
		}
		return 0;
	}
	ts = hodge_malloc(c, (size_t)per * nt + 1, sizeof *ts);
	acc = hodge_calloc(c, 3 * (size_t)ns + 1, sizeof *acc);
	wsum = hodge_calloc(c, (size_t)ns + 1, sizeof *wsum);
	vol = hodge_malloc(c, (size_t)nt + 1, sizeof *vol);
	if (!ts || !acc || !wsum || !vol ||
	    hodge_whitney_index(c, k, nt, tet, ns, simp, ts) < 0 ||
	    hodge_whitney_volumes(c, xyz, nt, tet, vol) < 0)
		goto out;
	/* serial: simplices are shared between tets */
	for (t = 0; t < nt; t++)
		for (l = 0; l < per; l++) {
			int e = ts[(size_t)per * t + l];
			double w = fabs(vol[t]);

			wsum[e] += w;
			for (j = 0; j < 3; j++)
				acc[3 * (size_t)e + j] += w *
				    v[t + (size_t)j * nt];
		}
	for (s = 0; s < ns; s++) {
		const int *q = simp + (size_t)(k + 1) * s;
		double d[3];

		if (k == 1)
			sub(xyz + 3 * q[1], xyz + 3 * q[0], d);
		else
			area(xyz + 3 * q[0], xyz + 3 * q[1], xyz + 3 * q[2], d);
		for (j = 0, out[s] = 0; j < 3; j++)
			out[s] += acc[3 * s + j] / wsum[s] * d[j];
	}
	rc = 0;
out:
	free(ts);
	free(acc);
	free(wsum);
	free(vol);
	return rc;
}

int
hodge_samples_form(hodge_ctx *c, int k, hodge_site at, const double *xyz,
    int nv, int nt, const int *tet, int ns, const int *simp,
    const double *v, double *out)
{
	long i, n = (at == HODGE_AT_VERTICES ? nv : nt) *
	    (long)(k == 1 || k == 2 ? 3 : 1);

	if (k < 0 || k > 3)
		return hodge_fail(c, HODGE_EUSAGE, "a %d-form cannot be made "
		    "from samples", k);
	if (at == HODGE_AT_TETS && k == 0)
		return hodge_fail(c, HODGE_EUSAGE, "a 0-form lives on vertices: "
		    "give point data, not cell data");
	for (i = 0; i < n; i++)
		if (!isfinite(v[i]))
			return hodge_fail(c, HODGE_EDATA, "sample %ld (%s %ld, "
			    "component %ld) is not finite", i + 1,
			    at == HODGE_AT_VERTICES ? "vertex" : "tet",
			    i % (at == HODGE_AT_VERTICES ? nv : nt) + 1,
			    i / (at == HODGE_AT_VERTICES ? nv : nt) + 1);
	if (at == HODGE_AT_VERTICES)
		return from_vertices(c, k, xyz, nv, k == 3 ? nt : ns,
		    k == 3 ? tet : simp, v, out);
	return from_tets(c, k, xyz, nt, tet, ns, simp, v, out);
}
