/*
 * ops.c - the operators of a stream (D_k, S_k, boundary masks, tags)
 * taken from a set of objects and checked against each other, so that a
 * later stage never multiplies matrices of different sizes or meshes.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"
#include "hodge_stage.h"

/* An n x 1 integer array object with values in [lo, hi]. */
static int
column(hodge_ctx *c, hodge_set *s, const char *name, const char *from,
    long n, int lo, int hi, int **out, unsigned char **mask)
{
	hodge_obj *o = hodge_set_need(c, s, name, from);
	long i;

	if (!o)
		return -1;
	if (o->layout != HODGE_MM_ARRAY || o->nrows != n || o->ncols != 1)
		return hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld): "
		    "expected an array of %ld x 1, got %ld x %ld", from, name,
		    o->line, n, o->nrows, o->ncols);
	if (out && !(*out = hodge_malloc(c, n, sizeof **out)))
		return -1;
	if (mask && !(*mask = hodge_malloc(c, n, 1)))
		return -1;
	for (i = 0; i < n; i++) {
		double v = o->v[i];
		/* the range first: (int)1e300 is undefined */
		if (!(v >= lo && v <= hi) || v != (int)v)
			return hodge_fail(c, HODGE_EDATA, "%s: object '%s' "
			    "(line %ld): entry %ld is %g, expected an integer "
			    "in %d..%d", from, name, o->line, i + 1, v, lo, hi);
		if (out)
			(*out)[i] = (int)v;
		if (mask)
			(*mask)[i] = (unsigned char)v;
	}
	return 0;
}

/*
 * D_d is an incidence matrix: every row (a (d+1)-simplex) has d + 2
 * entries, each +1 or -1; a row of D0 (an edge) is -1 at its first
 * vertex and +1 at its second, so one of each.
 */
static int
incidence_ok(hodge_ctx *c, const hodge_csr *D, int d, const char *name,
    const hodge_obj *o, const char *from)
{
	int i;
	long q;

	for (i = 0; i < D->nrows; i++) {
		int neg = 0;

		if (D->p[i + 1] - D->p[i] != d + 2)
			return hodge_fail(c, HODGE_EDATA, "%s: object '%s' "
			    "(line %ld): row %d has %ld entries, an incidence "
			    "matrix %s has %d in every row", from, name,
			    o->line, i + 1, D->p[i + 1] - D->p[i], name, d + 2);
		for (q = D->p[i]; q < D->p[i + 1]; q++) {
			if (D->x[q] != 1 && D->x[q] != -1)
				return hodge_fail(c, HODGE_EDATA, "%s: object "
				    "'%s' (line %ld): row %d has the value %g, "
				    "an incidence matrix only +1 and -1", from,
				    name, o->line, i + 1, D->x[q]);
			neg += D->x[q] < 0;
		}
		if (d == 0 && neg != 1)
			return hodge_fail(c, HODGE_EDATA, "%s: object '%s' "
			    "(line %ld): row %d is not -1 and +1: an edge "
			    "leaves one vertex and enters another", from, name,
			    o->line, i + 1);
	}
	return 0;
}

/*
 * Both triangles of a symmetric object's lower triangle, straight into
 * M's rows (sorted), with no triplet copy: at 954K tets the triplets of
 * S1 and S2 were 0.5 GB of fresh memory.  seen[r]: row r has its
 * diagonal entry.  (r, j) and (j, r) are one entry of the object, so
 * equal: no symmetry check is needed.
 */
static int
sym_rows(hodge_ctx *c, const hodge_obj *o, int n, long off, hodge_csr *M,
    int *seen)
{
	long q, *next;
	int r;

	if (hodge_csr_alloc(c, M, n, n, o->nnz + off) < 0)
		return -1;
	if (!(next = hodge_malloc(c, (size_t)n + 1, sizeof *next)))
		return -1;
	for (q = 0; q < o->nnz; q++) {
		M->p[o->i[q] + 1]++;
		if (o->i[q] != o->j[q])
			M->p[o->j[q] + 1]++;
		else
			seen[o->i[q]] = 1;
	}
	for (r = 0; r < n; r++)
		M->p[r + 1] += M->p[r];
	memcpy(next, M->p, (size_t)n * sizeof *next);
	for (q = 0; q < o->nnz; q++) {
		long t = next[o->i[q]]++;

		M->j[t] = o->j[q];
		M->x[t] = o->v[q];
		if (o->i[q] != o->j[q]) {
			t = next[o->j[q]]++;
			M->j[t] = o->i[q];
			M->x[t] = o->v[q];
		}
	}
	free(next);
	hodge_csr_sort_rows(M);
	return 0;
}

/*
 * S_d: diagonal (op->S[d]) when it has no off-diagonal entry, else
 * sparse (op->M[d], both triangles), as the Galerkin star of Sec. 5.5.
 * A general object must be symmetric; a symmetric one holds its lower
 * triangle (the reader checks).  Every diagonal entry must be present:
 * a star has no zero on its diagonal (hodge_ops_nonpos checks signs).
 */
static int
star_load(hodge_ctx *c, const hodge_obj *o, const char *name,
    const char *from, hodge_ops *op, int d)
{
	int n = op->n[d], *ti = NULL, *tj = NULL, *seen = NULL, rc = -1, r;
	double *tx = NULL;
	long q, off = 0, nt = 0;
	const char *kind = o->kind[0] ? o->kind : "none";
	hodge_csr *M = &op->M[d];

	if (o->layout != HODGE_MM_COORD || o->nrows != n || o->ncols != n)
		return hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld): "
		    "expected a %d x %d coordinate matrix, got %ld x %ld",
		    from, name, o->line, n, n, o->nrows, o->ncols);
	for (q = 0; q < o->nnz; q++)
		off += o->i[q] != o->j[q];
	if (off == 0) {
		if (!(op->S[d] = hodge_calloc(c, n, sizeof *op->S[d])))
			return -1;
		for (q = 0; q < o->nnz; q++)
			op->S[d][o->i[q]] = o->v[q];
		if (o->nnz != n)
			return hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line "
			    "%ld, kind %s): %ld of its %d diagonal entries are "
			    "missing", from, name, o->line, kind, n - o->nnz,
			    n);
		return 0;
	}
	if (!(seen = hodge_calloc(c, (size_t)n + 1, sizeof *seen)))
		goto out;
	if (o->symmetry == HODGE_MM_SYMMETRIC) {
		if (sym_rows(c, o, n, off, M, seen) < 0)
			goto out;
	} else {
		/* a general object: its entries as they are, checked below */
		ti = hodge_malloc(c, o->nnz + 1, sizeof *ti);
		tj = hodge_malloc(c, o->nnz + 1, sizeof *tj);
		tx = hodge_malloc(c, o->nnz + 1, sizeof *tx);
		if (!ti || !tj || !tx)
			goto out;
		for (q = 0; q < o->nnz; q++) {
			ti[nt] = o->i[q];
			tj[nt] = o->j[q];
			tx[nt++] = o->v[q];
			if (o->i[q] == o->j[q])
				seen[o->i[q]] = 1;
		}
	}
	for (r = 0; r < n; r++)
		if (!seen[r]) {
			hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld, "
			    "kind %s): row %d has no diagonal entry", from,
			    name, o->line, kind, r + 1);
			goto out;
		}
	if (o->symmetry == HODGE_MM_SYMMETRIC) {
		rc = 0;
		goto out;
	}
	if (hodge_csr_from_triplets(c, M, n, n, nt, ti, tj, tx) < 0)
		goto out;
	/* rows are sorted: (r, j) and (j, r) found by bisection */
	for (r = 0; r < n; r++)
		for (q = M->p[r]; q < M->p[r + 1]; q++) {
			int j = M->j[q];
			long lo = M->p[j], hi = M->p[j + 1];
			while (lo < hi) {
				long mid = (lo + hi) / 2;
				if (M->j[mid] < r)
					lo = mid + 1;
				else
					hi = mid;
			}
			if (lo == M->p[j + 1] || M->j[lo] != r ||
			    M->x[lo] != M->x[q]) {
				hodge_fail(c, HODGE_EDATA, "%s: object '%s' "
				    "(line %ld, kind %s): entry (%d,%d) is %.17g "
				    "but (%d,%d) is %.17g: a star is symmetric",
				    from, name, o->line, kind, r + 1, j + 1,
				    M->x[q], j + 1, r + 1, lo < M->p[j + 1] &&
				    M->j[lo] == r ? M->x[lo] : 0.0);
				goto out;
			}
		}
	rc = 0;
out:
	free(ti);
	free(tj);
	free(tx);
	free(seen);
	return rc;
}

/* The coordinates, for AMS and ADS (hodge_aux): optional, since only
 * the vector Laplacians' AMG uses them; when there, an nv x 3 array of
 * finite numbers. */
static int
vertices(hodge_ctx *c, hodge_set *s, const char *from, hodge_ops *op)
{
	hodge_obj *o = hodge_set_find(s, "vertices");
	long i, n = op->n[0];
	int a;

	if (!o)
		return 0;
	if (o->layout != HODGE_MM_ARRAY || o->nrows != n || o->ncols != 3)
		return hodge_fail(c, HODGE_EDATA, "%s: object 'vertices' (line "
		    "%ld): expected an array of %ld x 3, got %ld x %ld", from,
		    o->line, n, o->nrows, o->ncols);
	if (!(op->xyz = hodge_malloc(c, 3 * (size_t)n + 1, sizeof *op->xyz)))
		return -1;
	/* arrays are stored by columns */
	for (a = 0; a < 3; a++)
		for (i = 0; i < n; i++) {
			double v = o->v[(size_t)a * n + i];
			if (!isfinite(v))
				return hodge_fail(c, HODGE_EDATA, "%s: object "
				    "'vertices' (line %ld): vertex %ld's "
				    "coordinate %d is %g", from, o->line,
				    i + 1, a + 1, v);
			op->xyz[3 * i + a] = v;
		}
	return 0;
}

int
hodge_ops_load(hodge_ctx *c, hodge_set *s, const char *from, hodge_ops *op)
{
	static const char *const dn[3] = {"D0", "D1", "D2"};
	int d, i, *bt = NULL;

	memset(op, 0, sizeof *op);
	for (d = 0; d < 3; d++) {
		hodge_obj *o = hodge_set_need(c, s, dn[d], from);
		if (!o)
			goto fail;
		if (d == 0) {
			op->n[0] = (int)o->ncols;
			op->n[1] = (int)o->nrows;
		} else if (o->ncols != op->n[d]) {
			hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld) "
			    "has %ld columns, but %s has %d rows", from, dn[d],
			    o->line, o->ncols, dn[d - 1], op->n[d]);
			goto fail;
		}
		op->n[d + 1] = (int)o->nrows;
		if (hodge_csr_from_obj(c, &op->D[d], o) < 0 ||
		    incidence_ok(c, &op->D[d], d, dn[d], o, from) < 0)
			goto fail;
	}
	for (d = 0; d < 4; d++) {
		char name[4];
		hodge_obj *o;

		snprintf(name, sizeof name, "S%d", d);
		if (!(o = hodge_set_need(c, s, name, from)) ||
		    star_load(c, o, name, from, op, d) < 0)
			goto fail;
		snprintf(op->kind[d], sizeof op->kind[d], "%s", o->kind);
	}
	for (d = 0; d < 3; d++) {
		char name[16];

		snprintf(name, sizeof name, "boundary%d", d);
		if (column(c, s, name, from, op->n[d], 0, 1, NULL,
		    &op->bnd[d]) < 0)
			goto fail;
		for (i = 0; i < op->n[d]; i++)
			op->nb[d] += op->bnd[d][i];
	}
	if (!(op->bnd[3] = hodge_calloc(c, op->n[3], 1)))
		goto fail;
	if (column(c, s, "face_tag", from, op->n[2], 0, 1 << 30, &op->ftag,
	    NULL) < 0)
		goto fail;
	if (column(c, s, "component", from, op->n[0], 1, op->n[0],
	    &op->vcomp, NULL) < 0 ||
	    column(c, s, "boundary_component", from, op->n[2], 0, op->n[2],
	    &op->fbcomp, NULL) < 0 ||
	    column(c, s, "orientation", from, op->n[3], -1, 1, &op->orient,
	    NULL) < 0 ||
	    column(c, s, "betti", from, 4, 0, 1 << 30, &bt, NULL) < 0)
		goto fail;
	for (i = 0; i < op->n[3]; i++)
		if (op->orient[i] == 0) {
			hodge_fail(c, HODGE_EDATA, "%s: object 'orientation': "
			    "tet %d has sign 0, expected +1 or -1", from, i + 1);
			goto fail;
		}
	for (d = 0; d < 4; d++)
		op->betti[d] = bt[d];
	free(bt);
	bt = NULL;
	for (i = 0; i < op->n[0]; i++)
		if (--op->vcomp[i] >= op->ncomp)
			op->ncomp = op->vcomp[i] + 1;
	for (i = 0; i < op->n[2]; i++) {
		if (--op->fbcomp[i] >= op->nbcomp)
			op->nbcomp = op->fbcomp[i] + 1;
		if ((op->fbcomp[i] >= 0) != op->bnd[2][i]) {
			hodge_fail(c, HODGE_EDATA, "%s: face %d: "
			    "boundary_component and boundary2 disagree", from,
			    i + 1);
			goto fail;
		}
	}
	if (op->betti[0] != op->ncomp ||
	    op->betti[2] != op->nbcomp - op->ncomp) {
		hodge_fail(c, HODGE_EDATA, "%s: the betti object (%d %d %d %d) "
		    "disagrees with the %d components and %d boundary "
		    "components of the stream", from, op->betti[0],
		    op->betti[1], op->betti[2], op->betti[3], op->ncomp,
		    op->nbcomp);
		goto fail;
	}
	if (vertices(c, s, from, op) < 0)
		goto fail;
	snprintf(op->mesh, sizeof op->mesh, "%s", s->mesh);
	return 0;
fail:
	free(bt);
	hodge_ops_free(op);
	return -1;
}
