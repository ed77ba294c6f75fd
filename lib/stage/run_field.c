/*
 * run_field.c - the work of hodge-field, on its parsed arguments.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char *prog;

/*
 * The k-simplices of the stream (object edges or faces) as 0-based
 * vertex indices, ascending in each row as hodge-ops writes them: the
 * orientation the field is sampled with.
 */
static int *
simplices(hodge_ctx *c, hodge_set *set, const char *name, int nc, long nv,
    const char *from, int *ns)
{
	hodge_obj *o = hodge_set_need(c, set, name, from);
	long n, i;
	int j, *s;

	if (!o)
		return NULL;
	if (o->layout != HODGE_MM_ARRAY || o->ncols != nc) {
		hodge_fail(c, HODGE_EDATA, "%s: object '%s' (line %ld): "
		    "expected an array of n x %d vertex numbers, got %s %ld x "
		    "%ld", from, name, o->line, nc, o->layout ==
		    HODGE_MM_ARRAY ? "an array" : "a coordinate matrix",
		    o->nrows, o->ncols);
		return NULL;
	}
	n = o->nrows;
	if (!(s = hodge_malloc(c, (size_t)n * nc + 1, sizeof *s)))
		return NULL;
	for (i = 0; i < n; i++)
		for (j = 0; j < nc; j++) {
			double v = o->v[j * n + i];
			/* the range first: (long)1e300 is undefined */
			if (!(v >= 1 && v <= nv) || v != (long)v) {
				hodge_fail(c, HODGE_EDATA, "%s: object '%s' "
				    "(line %ld): row %ld has vertex %g, "
				    "expected 1..%ld", from, name, o->line,
				    i + 1, v, nv);
				free(s);
				return NULL;
			}
			s[nc * i + j] = (int)v - 1;
			if (j > 0 && s[nc * i + j] <= s[nc * i + j - 1]) {
				hodge_fail(c, HODGE_EDATA, "%s: object '%s' "
				    "(line %ld): row %ld: vertices %d %d are "
				    "not ascending", from, name, o->line, i + 1,
				    s[nc * i + j - 1] + 1, s[nc * i + j] + 1);
				free(s);
				return NULL;
			}
		}
	*ns = (int)n;
	return s;
}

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

int
hodge_run_field(const char *progname, const hodge_field_args *args)
{
	static const char *const setname[3] = {"", "edges", "faces"};
	hodge_field_args o = *args;
	hodge_ctx c;
	hodge_set set;
	hodge_expr **ex;
	hodge_obj obj, *old;
	const char *from;
	FILE *in = stdin;
	double *xyz = NULL;
	int *simp = NULL, ns, i, nfield, nout = 0, rc = -1;
	long nv;

	prog = progname;
	hodge_ctx_init(&c, prog);
	hodge_set_init(&set);
	hodge_obj_init(&obj);
	c.quiet = o.quiet;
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
	if (hodge_set_read(&c, &set, in, from) < 0 ||
	    !(xyz = coordinates(&c, &set, from, &nv)) ||
	    !(simp = simplices(&c, &set, setname[o.co.k], o.co.k + 1, nv, from,
	    &ns)))
		goto out;
	/* a field replaces an older field of its name, nothing else */
	old = hodge_set_find(&set, o.name);
	if (!o.co.only_new && old && strcmp(old->kind, "1-form") != 0 &&
	    strcmp(old->kind, "2-form") != 0) {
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

		snprintf(what, sizeof what, "field %d", i + 1);
		if (hodge_field_sample(&c, o.co.k, xyz, ns, simp, ex + 3 * i, what,
		    obj.v + (size_t)ns * i) < 0)
			goto out;
	}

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
	rc = 0;
out:
	for (i = 0; ex && i < o.nexpr; i++)
		hodge_expr_free(ex[i]);
	free(ex);
	free(xyz);
	free(simp);
	if (in && in != stdin)
		fclose(in);
	hodge_obj_free(&obj);
	hodge_set_free(&set);
	return rc < 0 ? hodge_report(&c) : 0;
}
