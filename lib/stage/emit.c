/*
 * emit.c - the objects of hodge-ops: geometry, simplex lists, boundary
 * data, Betti numbers, D0..D2 and S0..S3 (the list is in hodge.5).
 */
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"
#include "impl.h"

static const char *const setname[4] = {"vertices", "edges", "faces", "tets"};

static void
head(hodge_obj *o, const hodge_complex *k, const char *name,
    const char *rows, const char *cols)
{
	hodge_obj_init(o);
	snprintf(o->name, sizeof o->name, "%s", name);
	snprintf(o->mesh, sizeof o->mesh, "%s", k->id);
	snprintf(o->rows, sizeof o->rows, "%s", rows);
	snprintf(o->cols, sizeof o->cols, "%s", cols);
}

/* Objects written so far, for the end marker. */
static int nput;

/* Write o, then free it: one object in memory at a time. */
static int
put(hodge_ctx *c, FILE *f, hodge_obj *o)
{
	int rc;

	/* the 20-odd objects of hodge-ops: a line while each goes out */
	hodge_progress_update(c, "write: object %d, %s", nput + 1, o->name);
	rc = hodge_obj_write(c, f, o);
	nput++;
	hodge_obj_free(o);
	return rc;
}

static int
array(hodge_ctx *c, hodge_obj *o, hodge_mm_field field, long nrows,
    long ncols)
{
	o->layout = HODGE_MM_ARRAY;
	o->field = field;
	o->symmetry = HODGE_MM_GENERAL;
	o->nrows = nrows;
	o->ncols = ncols;
	o->nnz = nrows * ncols;
	return hodge_obj_alloc(c, o);
}

/* An n x m table of ints (row-major in src), plus 1 if base1. */
static int
table(hodge_ctx *c, FILE *f, const hodge_complex *k, const char *name,
    const char *rows, const char *cols, const int *src, long n, int m,
    int add)
{
	hodge_obj o;
	long i;
	int j;

	head(&o, k, name, rows, cols);
	if (array(c, &o, HODGE_MM_INTEGER, n, m) < 0)
		return -1;
	for (j = 0; j < m; j++)
		for (i = 0; i < n; i++)
			o.v[j * n + i] = src[i * m + j] + add;
	return put(c, f, &o);
}

static int
mask(hodge_ctx *c, FILE *f, const hodge_complex *k, int d)
{
	hodge_obj o;
	char name[16];
	long i;

	snprintf(name, sizeof name, "boundary%d", d);
	head(&o, k, name, setname[d], "mask");
	if (array(c, &o, HODGE_MM_INTEGER, k->n[d], 1) < 0)
		return -1;
	for (i = 0; i < k->n[d]; i++)
		o.v[i] = k->bnd[d][i];
	return put(c, f, &o);
}

/*
 * D_k: the (k+1)-simplex rows, each listing its faces with alternating
 * signs + - + (-), as the sorted-vertex orientation gives.
 */
static int
incidence(hodge_ctx *c, FILE *f, const hodge_complex *k, int d)
{
	static const char *const name[3] = {"D0", "D1", "D2"};
	int per = d + 2;
	long n = k->n[d + 1], r;
	hodge_obj o;

	head(&o, k, name[d], setname[d + 1], setname[d]);
	o.layout = HODGE_MM_COORD;
	o.field = HODGE_MM_INTEGER;
	o.symmetry = HODGE_MM_GENERAL;
	o.nrows = n;
	o.ncols = k->n[d];
	o.nnz = n * per;
	if (hodge_obj_alloc(c, &o) < 0)
		return -1;
	for (r = 0; r < n; r++) {
		const int *col = d == 0 ? k->edge + 2 * r :
		    d == 1 ? k->fe + 3 * r : k->tf + 4 * r;
		int s;
		for (s = 0; s < per; s++) {
			long x = r * per + s;
			o.i[x] = (int)r;
			o.j[x] = col[s];
			/* D0 lists (i, j) as -1, +1; D1, D2 alternate + - */
			o.v[x] = d == 0 ? (s ? 1 : -1) : (s & 1 ? -1 : 1);
		}
	}
	return put(c, f, &o);
}

static int
star(hodge_ctx *c, FILE *f, const hodge_complex *k, const hodge_star *s,
    int d)
{
	hodge_obj o;
	char name[4];
	long i;

	snprintf(name, sizeof name, "S%d", d);
	if (s->M[d]) {
		/* a Galerkin star: the whole (lower) matrix */
		if (hodge_obj_from_csr(c, s->M[d], HODGE_MM_SYMMETRIC, &o) < 0)
			return -1;
		snprintf(o.name, sizeof o.name, "%s", name);
		snprintf(o.mesh, sizeof o.mesh, "%s", k->id);
		snprintf(o.rows, sizeof o.rows, "%s", setname[d]);
		snprintf(o.cols, sizeof o.cols, "%s", setname[d]);
		snprintf(o.kind, sizeof o.kind, "%s",
		    hodge_star_name(s->kind[d]));
		return put(c, f, &o);
	}
	head(&o, k, name, setname[d], setname[d]);
	snprintf(o.kind, sizeof o.kind, "%s", hodge_star_name(s->kind[d]));
	o.layout = HODGE_MM_COORD;
	o.field = HODGE_MM_REAL;
	o.symmetry = HODGE_MM_SYMMETRIC;
	o.nrows = o.ncols = o.nnz = k->n[d];
	if (hodge_obj_alloc(c, &o) < 0)
		return -1;
	for (i = 0; i < k->n[d]; i++) {
		o.i[i] = o.j[i] = (int)i;
		o.v[i] = s->s[d][i];
	}
	return put(c, f, &o);
}

int
hodge_emit_complex(hodge_ctx *c, FILE *f, const hodge_complex *k,
    const hodge_mesh *m, const hodge_star *s)
{
	hodge_obj o;
	long i;
	int d;

	nput = 0;
	head(&o, k, "betti", "betti", "count");
	if (array(c, &o, HODGE_MM_INTEGER, 4, 1) < 0)
		return -1;
	for (d = 0; d < 4; d++)
		o.v[d] = k->betti[d];
	if (put(c, f, &o) < 0)
		return -1;

	head(&o, k, "vertices", "vertices", "xyz");
	if (array(c, &o, HODGE_MM_REAL, k->n[0], 3) < 0)
		return -1;
	for (d = 0; d < 3; d++)
		for (i = 0; i < k->n[0]; i++)
			o.v[d * k->n[0] + i] = k->xyz[3 * i + d];
	if (put(c, f, &o) < 0)
		return -1;

	head(&o, k, "vertex_id", "vertices", "input-number");
	if (array(c, &o, HODGE_MM_INTEGER, k->n[0], 1) < 0)
		return -1;
	for (i = 0; i < k->n[0]; i++)
		o.v[i] = (double)m->vid[i];
	if (put(c, f, &o) < 0)
		return -1;

	if (table(c, f, k, "edges", "edges", "vertices", k->edge, k->n[1],
	    2, 1) < 0 ||
	    table(c, f, k, "faces", "faces", "vertices", k->face, k->n[2],
	    3, 1) < 0 ||
	    table(c, f, k, "tets", "tets", "vertices", k->tet, k->n[3],
	    4, 1) < 0)
		return -1;

	head(&o, k, "tet_id", "tets", "input-number");
	if (array(c, &o, HODGE_MM_INTEGER, k->n[3], 1) < 0)
		return -1;
	for (i = 0; i < k->n[3]; i++)
		o.v[i] = (double)m->tid[i];
	if (put(c, f, &o) < 0)
		return -1;

	head(&o, k, "orientation", "tets", "sign");
	if (array(c, &o, HODGE_MM_INTEGER, k->n[3], 1) < 0)
		return -1;
	for (i = 0; i < k->n[3]; i++)
		o.v[i] = k->orient[i];
	if (put(c, f, &o) < 0)
		return -1;

	head(&o, k, "component", "vertices", "component");
	if (array(c, &o, HODGE_MM_INTEGER, k->n[0], 1) < 0)
		return -1;
	for (i = 0; i < k->n[0]; i++)
		o.v[i] = k->comp[i] + 1;
	if (put(c, f, &o) < 0)
		return -1;

	for (d = 0; d < 3; d++)
		if (mask(c, f, k, d) < 0)
			return -1;

	head(&o, k, "boundary_component", "faces", "component");
	if (array(c, &o, HODGE_MM_INTEGER, k->n[2], 1) < 0)
		return -1;
	for (i = 0; i < k->n[2]; i++)
		o.v[i] = k->bcomp[i] + 1;
	if (put(c, f, &o) < 0)
		return -1;

	head(&o, k, "face_tag", "faces", "tag");
	if (array(c, &o, HODGE_MM_INTEGER, k->n[2], 1) < 0)
		return -1;
	for (i = 0; i < k->n[2]; i++)
		o.v[i] = k->ftag[i];
	if (put(c, f, &o) < 0)
		return -1;

	for (d = 0; d < 3; d++)
		if (incidence(c, f, k, d) < 0)
			return -1;
	for (d = 0; d < 4; d++)
		if (star(c, f, k, s, d) < 0)
			return -1;
	return hodge_stream_end(c, f, nput);
}
