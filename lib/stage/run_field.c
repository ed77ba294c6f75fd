/*
 * run_field.c - the work of hodge-field, on its parsed arguments.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog;

/* The vertices object (V x 3, column-major) as 3 coordinates a point. */
static double *
coordinates(hodge_ctx *c, hodge_set *set, const char *from, long *nv)
{
	hodge_obj *o = hodge_set_need(c, set, "vertices", from);
	double *xyz;
	long i;
	int j;

	if (!o)
		return NULL;
	if (o->layout != HODGE_MM_ARRAY || o->ncols != 3) {
		hodge_fail(c, HODGE_EDATA, "%s: object 'vertices' (line %ld): "
		    "expected an array of n x 3 coordinates", from, o->line);
		return NULL;
	}
	if (!(xyz = hodge_malloc(c, 3 * (size_t)o->nrows + 1, sizeof *xyz)))
		return NULL;
	for (j = 0; j < 3; j++)
		for (i = 0; i < o->nrows; i++)
			xyz[3 * i + j] = o->v[j * o->nrows + i];
	*nv = o->nrows;
	return xyz;
}

/*
 * The samples of a .vtu (named file.vtu:NAME, or found to be XML by its
 * first byte): the array, of the stream's mesh, npt rows and 3 columns
 * (k = 1, 2) or 1 (k = 0, 3), one field.  The tets are read here if the
 * caller did not need them.
 */
static double *
read_vtu(hodge_ctx *c, const hodge_field_args *o, FILE *f, hodge_set *set,
    const char *from, const double *xyz, long nv, int **tet, int *nt,
    int *m)
{
	const char *name = strcmp(o->data, "-") ? o->data : "<stdin>";
	int per = o->co.k == 1 || o->co.k == 2 ? 3 : 1, nc;
	double *v;

	if (!*tet && !(*tet = hodge_stage_simplices(c, set, "tets", 4, nv,
	    from, nt)))
		return NULL;
	if (hodge_vtu_array(c, f, name, o->array, o->at, xyz, (int)nv,
	    *tet, *nt, &v, &nc) < 0)
		return NULL;
	if (nc != per) {
		hodge_fail(c, HODGE_EDATA, "%s: %s array '%s' has %d "
		    "component%s; a %d-form from samples wants %s", name,
		    o->at == HODGE_AT_VERTICES ? "point" : "cell", o->array, nc,
		    nc == 1 ? "" : "s", o->co.k, per == 3 ? "3 (a vector)" :
		    "1 (a scalar)");
		free(v);
		return NULL;
	}
	*m = 1;
	return v;
}

/*
 * The samples of -P or -C: one Matrix Market array of the stream's
 * mesh (or a .vtu, read_vtu), npt rows (vertices or tets), 3 columns a
 * field for k = 1, 2, one for k = 0, 3.  *m gets the number of fields.
 */
static double *
read_samples(hodge_ctx *c, const hodge_field_args *o, hodge_set *set,
    const char *from, const double *xyz, long nv, int **tet, int *nt,
    int *m)
{
	const char *where = o->at == HODGE_AT_VERTICES ? "vertices" : "tets";
	int per = o->co.k == 1 || o->co.k == 2 ? 3 : 1, got, first;
	FILE *f = strcmp(o->data, "-") ? fopen(o->data, "r") : stdin;
	const char *mesh = set->mesh;
	long npt;
	hodge_reader *r;
	hodge_obj s, extra;
	double *v = NULL;

	hodge_obj_init(&s);
	hodge_obj_init(&extra);
	if (!f) {
		hodge_fail(c, HODGE_EIO, "cannot open %s: %s", o->data,
		    strerror(errno));
		return NULL;
	}
	/* a Matrix Market file starts with '%', an XML one with '<' (or a
	 * byte order mark) */
	first = getc(f);
	if (first != EOF && ungetc(first, f) == EOF) {
		hodge_fail(c, HODGE_EIO, "%s: read error", o->data);
		goto out;
	}
	if (o->array || first == '<' || first == 0xef) {
		v = read_vtu(c, o, f, set, from, xyz, nv, tet, nt, m);
		goto out;
	}
	npt = o->at == HODGE_AT_VERTICES ? nv : *nt;
	if (!(r = hodge_reader_open(c, f, o->data)))
		goto out;
	if ((got = hodge_reader_next(r, &s)) == 0)
		hodge_fail(c, HODGE_EDATA, "%s: no object", o->data);
	else if (got > 0 && (got = hodge_reader_next(r, &extra)) != 0) {
		if (got > 0)
			hodge_fail(c, HODGE_EDATA, "%s: more than one object "
			    "(the second, '%s', at line %ld)", o->data,
			    extra.name, extra.line);
		got = -1;
	} else if (got == 0)
		got = 1;
	hodge_reader_close(r);
	if (got < 0 || c->status)
		goto out;
	if (s.mesh[0] && strcmp(s.mesh, mesh) != 0) {
		hodge_fail(c, HODGE_EDATA, "%s: the samples belong to mesh %s, "
		    "the stream to mesh %s", o->data, s.mesh, mesh);
		goto out;
	}
	if (s.layout != HODGE_MM_ARRAY || s.nrows != npt || s.ncols < per ||
	    s.ncols % per) {
		hodge_fail(c, HODGE_EDATA, "%s: the samples are %s %ld x %ld; "
		    "a %d-form from samples per %s wants a dense array of %ld "
		    "rows (one a %s, in the order of the stream's '%s') and %s",
		    o->data, s.layout == HODGE_MM_ARRAY ? "an array" :
		    "a coordinate matrix", s.nrows, s.ncols, o->co.k,
		    o->at == HODGE_AT_VERTICES ? "vertex" : "tet", npt,
		    o->at == HODGE_AT_VERTICES ? "vertex" : "tet", where,
		    per == 3 ? "3 columns (x y z) a field" : "1 column a field");
		goto out;
	}
	*m = (int)(s.ncols / per);
	if ((v = hodge_malloc(c, (size_t)s.nnz + 1, sizeof *v)))
		memcpy(v, s.v, (size_t)s.nnz * sizeof *v);
out:
	if (f != stdin)
		fclose(f);
	hodge_obj_free(&s);
	hodge_obj_free(&extra);
	return v;
}

int
hodge_run_field(const char *progname, const hodge_field_args *args)
{
	static const char *const setname[4] = {"vertices", "edges", "faces",
	    "tets"};
	hodge_field_args o = *args;
	hodge_ctx c;
	hodge_set set;
	hodge_expr **ex;
	hodge_obj obj, *old;
	const char *from;
	FILE *in = stdin;
	double *xyz = NULL, *data = NULL;
	int *simp = NULL, *tet = NULL, ns, nt = 0, i, nfield, nout = 0, rc = -1;
	long nv;

	prog = progname;
	hodge_ctx_init(&c, prog);
	hodge_set_init(&set);
	hodge_obj_init(&obj);
	c.quiet = o.quiet;
	c.verbose = o.verbose;
	c.solver = o.solver;
	c.binary = o.binary;
	nfield = o.nexpr / 3;
	/* every expression is checked before any input is read */
	if (!(ex = hodge_calloc(&c, (size_t)o.nexpr, sizeof *ex)))
		goto out;
	for (i = 0; i < o.nexpr; i++) {
		char label[32];

		snprintf(label, sizeof label, "expression %d", i + 1);
		if (hodge_expr_parse(&c, o.expr[i], label, &ex[i]) < 0)
			goto out;
	}
	from = o.co.input ? o.co.input : "<stdin>";
	if (o.co.input && !(in = fopen(o.co.input, "r"))) {
		hodge_fail(&c, HODGE_EIO, "cannot open %s: %s", o.co.input,
		    strerror(errno));
		goto out;
	}
	if (hodge_set_read(&c, &set, in, from, !o.co.only_new) < 0 ||
	    !(xyz = coordinates(&c, &set, from, &nv)))
		goto out;
	ns = (int)nv;
	if ((o.co.k > 0 && !(simp = hodge_stage_simplices(&c, &set,
	    setname[o.co.k], o.co.k + 1, nv, from, &ns))) ||
	    ((o.co.k == 3 || (o.data && o.at == HODGE_AT_TETS)) &&
	    !(tet = hodge_stage_simplices(&c, &set, "tets", 4, nv, from,
	    &nt))))
		goto out;
	if (o.data && !(data = read_samples(&c, &o, &set, from, xyz, nv, &tet,
	    &nt, &nfield)))
		goto out;
	hodge_phase(&c, "read", NULL);
	/* a field replaces an older field of its name, nothing else */
	old = hodge_set_find(&set, o.name);
	if (!o.co.only_new && old && (strlen(old->kind) != 6 ||
	    strcmp(old->kind + 1, "-form") != 0 || !strchr("0123",
	    old->kind[0]))) {
		hodge_fail(&c, HODGE_EDATA, "%s: the new object would replace "
		    "object '%s' (line %ld), which is not a field; choose "
		    "another name with -n", from, o.name, old->line);
		goto out;
	}

	snprintf(obj.name, sizeof obj.name, "%s", o.name);
	snprintf(obj.mesh, sizeof obj.mesh, "%s", set.mesh);
	snprintf(obj.rows, sizeof obj.rows, "%s", setname[o.co.k]);
	snprintf(obj.cols, sizeof obj.cols, "fields");
	snprintf(obj.kind, sizeof obj.kind, "%d-form", o.co.k);
	obj.layout = HODGE_MM_ARRAY;
	obj.field = HODGE_MM_REAL;
	obj.nrows = ns;
	obj.ncols = nfield;
	obj.nnz = (long)ns * nfield;
	if (hodge_obj_alloc(&c, &obj) < 0)
		goto out;
	for (i = 0; i < nfield; i++) {
		char what[32];
		long npt = o.at == HODGE_AT_VERTICES ? nv : nt;
		int per = o.co.k == 1 || o.co.k == 2 ? 3 : 1;

		snprintf(what, sizeof what, "field %d", i + 1);
		hodge_progress(&c, "sample: field %d of %d, %d %s", i + 1,
		    nfield, ns, setname[o.co.k]);
		if (data ? hodge_samples_form(&c, o.co.k, o.at, xyz, (int)nv,
		    nt, tet, ns, o.co.k == 3 ? tet : simp,
		    data + (size_t)npt * per * i, obj.v + (size_t)ns * i) < 0 :
		    hodge_field_sample(&c, o.co.k, xyz, ns, simp, ex + 3 * i,
		    what, obj.v + (size_t)ns * i) < 0)
			goto out;
	}

	hodge_phase(&c, "sample", NULL);
	if (hodge_obj_check(&c, &obj) < 0)
		goto out;
	for (i = 0; !o.co.only_new && i < set.n; i++)
		if (&set.obj[i] != old && (nout++,
		    hodge_obj_write(&c, stdout, &set.obj[i]) < 0))
			goto out;
	if (hodge_obj_write(&c, stdout, &obj) < 0 ||
	    hodge_stream_end(&c, stdout, nout + 1) < 0)
		goto out;
	if (hodge_close_stdout(&c) < 0)
		goto out;
	hodge_phase(&c, "write", NULL);
	rc = 0;
out:
	for (i = 0; ex && i < o.nexpr; i++)
		hodge_expr_free(ex[i]);
	free(ex);
	free(xyz);
	free(simp);
	free(tet);
	free(data);
	if (in && in != stdin)
		fclose(in);
	hodge_obj_free(&obj);
	hodge_set_free(&set);
	return rc < 0 ? hodge_report(&c) : 0;
}
