/*
 * input.c - what the solve and split stages take from their input: the
 * field, and the harmonic bases (from hodge-harm, or computed here).
 */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"
#include "hodge_stage.h"

int
hodge_field_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op,
    const char *name, const char *file, int *k, double **V, int *m)
{
	hodge_obj own, *o;
	const char *where = file ? file : "the stream";
	int rc = -1;

	hodge_obj_init(&own);
	*V = NULL;
	if (file) {
		FILE *f = strcmp(file, "-") ? fopen(file, "r") : stdin;
		hodge_reader *r;
		int got;

		if (!f)
			return hodge_fail(c, HODGE_EIO, "cannot open %s: %s",
			    file, strerror(errno));
		if (!(r = hodge_reader_open(c, f, file))) {
			if (f != stdin)
				fclose(f);
			return -1;
		}
		got = hodge_reader_next(r, &own);
		/* One object, then the end (or its end marker): anything
		 * more is not a field file. */
		if (got == 1) {
			hodge_obj more;
			int next = hodge_reader_next(r, &more);

			if (next != 0) {
				if (next == 1) {
					hodge_fail(c, HODGE_EDATA, "%s:%ld: a "
					    "second object after the field: a "
					    "field file holds one object",
					    file, more.line);
					hodge_obj_free(&more);
				}
				got = -1;
				hodge_obj_free(&own);
			}
		}
		hodge_reader_close(r);
		if (f != stdin)
			fclose(f);
		if (got < 0)
			return -1;
		if (got == 0)
			return hodge_fail(c, HODGE_EDATA, "%s: no object",
			    file);
		if (own.mesh[0] && strcmp(own.mesh, op->mesh) != 0) {
			hodge_fail(c, HODGE_EDATA, "%s: the field belongs to "
			    "mesh %s, the stream to mesh %s", file, own.mesh,
			    op->mesh);
			goto out;
		}
		o = &own;
	} else if (!(o = hodge_set_need(c, s, name, "the stream")))
		return -1;
	if (o->layout != HODGE_MM_ARRAY) {
		hodge_fail(c, HODGE_EDATA, "%s: the field '%s' (line %ld) must "
		    "be a dense array, one column per field", where, o->name,
		    o->line);
		goto out;
	}
	if (*k == 0) {
		if (o->nrows == op->n[1] && o->nrows == op->n[2]) {
			hodge_fail(c, HODGE_EDATA, "%s: the field has %ld rows, "
			    "as many as there are edges and faces: say -k 1 "
			    "or -k 2", where, o->nrows);
			goto out;
		}
		*k = o->nrows == op->n[1] ? 1 : o->nrows == op->n[2] ? 2 : 0;
	}
	if (*k != 1 && *k != 2) {
		hodge_fail(c, HODGE_EDATA, "%s: the field has %ld rows, but the "
		    "mesh has %d edges (1-form) and %d faces (2-form)", where,
		    o->nrows, op->n[1], op->n[2]);
		goto out;
	}
	if (o->nrows != op->n[*k] || o->ncols < 1) {
		hodge_fail(c, HODGE_EDATA, "%s: the field is %ld x %ld, a "
		    "%d-form wants %d rows and at least one column", where,
		    o->nrows, o->ncols, *k, op->n[*k]);
		goto out;
	}
	*m = (int)o->ncols;
	if (!(*V = hodge_malloc(c, (size_t)o->nnz, sizeof **V)))
		goto out;
	if (o->nnz)	/* no values: o->v may be NULL */
		memcpy(*V, o->v, (size_t)o->nnz * sizeof **V);
	rc = 0;
out:
	hodge_obj_free(&own);
	return rc;
}

int
hodge_harm_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    hodge_bc bc, double **H, int *dim, const char **from)
{
	char name[8];
	hodge_obj *o;
	hodge_harm_info info;
	int want = hodge_harm_dim(op, k, bc), rows;

	snprintf(name, sizeof name, "H%d%c", k,
	    bc == HODGE_BC_TANGENTIAL ? 't' : 'n');
	rows = bc == HODGE_BC_TANGENTIAL ? op->n[k] : op->n[k] - op->nb[k];
	if ((o = hodge_set_find(s, name))) {
		if (o->layout != HODGE_MM_ARRAY || o->nrows != rows ||
		    o->ncols != want)
			return hodge_fail(c, HODGE_EDATA, "object '%s' (line "
			    "%ld) is %ld x %ld, expected %d x %d (the Betti "
			    "number)", name, o->line, o->nrows, o->ncols, rows,
			    want);
		if (!(*H = hodge_malloc(c, (size_t)rows * want + 1,
		    sizeof **H)))
			return -1;
		if (rows && want)	/* a basis of 0 columns */
			memcpy(*H, o->v, (size_t)rows * want * sizeof **H);
		*dim = want;
		*from = "stream";
		return 0;
	}
	if (hodge_harm_basis(c, op, k, bc, HODGE_HARM_FREE, &info, H) < 0)
		return -1;
	*dim = info.dim;
	*from = "computed";
	hodge_harm_info_free(&info);
	return 0;
}

/* A short content hash of a field, recorded in the kind= of its
 * potentials so that a later stage never pairs them with another field. */
void
hodge_field_tag(const char *name, const double *V, size_t n, char *out,
    size_t len)
{
	uint64_t h = 0xcbf29ce484222325ULL, w;
	size_t i;

	for (i = 0; i < n; i++) {
		memcpy(&w, V + i, sizeof w);
		h ^= w;
		h *= 0x100000001b3ULL;
		h ^= h >> 29;
	}
	snprintf(out, len, "%.40s:%016llx", name, (unsigned long long)h);
}

/* An array object of the set with the given shape and kind, or NULL. */
static hodge_obj *
matching(hodge_set *s, const char *name, long rows, long cols,
    const char *kind)
{
	hodge_obj *o = hodge_set_find(s, name);

	if (!o || o->layout != HODGE_MM_ARRAY || o->nrows != rows ||
	    o->ncols != cols || strcmp(o->kind, kind) != 0)
		return NULL;
	return o;
}

/* A copy of an object's values (rows x m) into *x. */
static int
take(hodge_ctx *c, const hodge_obj *o, double **x)
{
	if (!(*x = hodge_malloc(c, (size_t)o->nnz + 1, sizeof **x)))
		return -1;
	if (o->nnz)	/* no values: o->v may be NULL */
		memcpy(*x, o->v, (size_t)o->nnz * sizeof **x);
	return 0;
}

/* The stream's objects that may be V's potentials (NULL: none such):
 * which pairs of them hodge_potentials_get takes. */
static int
stream_potentials(hodge_set *s, const hodge_ops *op, int k, int m,
    const char *tag, hodge_obj **a, hodge_obj **b, hodge_obj **x)
{
	int na = op->n[k - 1] - op->nb[k - 1], nd = op->n[k == 1 ? 0 : 3];

	*a = matching(s, "alpha", na, m, tag);
	*b = matching(s, "beta", op->n[k + 1], m, tag);
	*x = matching(s, k == 1 ? "alpha_t" : "beta_n", nd, m, tag);
	return (*a && *b) || (*x && (k == 1 ? *a : *b));
}

int
hodge_potentials_in_stream(hodge_set *s, const hodge_ops *op, int k, int m,
    const char *tag)
{
	hodge_obj *a, *b, *x;

	return stream_potentials(s, op, k, m, tag, &a, &b, &x);
}

int
hodge_potentials_get(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    const double *V, int m, const char *tag, hodge_route route,
    hodge_potentials *p, const char **from)
{
	hodge_obj *a, *b, *x;
	double *H = NULL;
	int q, na = op->n[k - 1] - op->nb[k - 1], nd = op->n[k == 1 ? 0 : 3];
	int rc;
	const char *hf;

	memset(p, 0, sizeof *p);
	stream_potentials(s, op, k, m, tag, &a, &b, &x);
	p->k = k;
	p->m = m;
	if (a && b) {
		p->route = HODGE_ROUTE_PAPER;
		p->name[0] = "alpha";
		p->name[1] = "beta";
		p->na = na;
		p->nb = op->n[k + 1];
		if (take(c, a, &p->alpha) < 0 || take(c, b, &p->beta) < 0)
			goto fail;
	} else if (x && (k == 1 ? a : b)) {
		p->route = HODGE_ROUTE_SCALAR;
		p->name[0] = k == 1 ? "alpha" : "beta_n";
		p->name[1] = k == 1 ? "alpha_t" : "beta";
		p->ns = nd;
		if (take(c, x, &p->scal) < 0)
			goto fail;
		if (k == 1) {
			p->na = na;
			if (take(c, a, &p->alpha) < 0)
				goto fail;
		} else {
			p->nb = op->n[3];
			if (take(c, b, &p->beta) < 0)
				goto fail;
		}
	} else if (route == HODGE_ROUTE_SCALAR) {
		*from = "computed, scalar route";
		return hodge_potentials_scalar(c, op, k, V, m, p);
	} else {
		/* the singular one of the two systems: L2t (k = 1), L1n
		 * (k = 2) */
		if (hodge_harm_get(c, s, op, k == 1 ? 2 : 1, k == 1 ?
		    HODGE_BC_TANGENTIAL : HODGE_BC_NORMAL, &H, &q, &hf) < 0)
			return -1;
		rc = hodge_potentials_solve(c, op, k, V, m, H, q, p);
		free(H);
		*from = "computed, paper route";
		return rc;
	}
	*from = p->route == HODGE_ROUTE_SCALAR ? "stream, scalar route" :
	    "stream, paper route";
	/* how well they solve their systems, for the report */
	if (hodge_potentials_resid(c, op, k, V, m, p) < 0)
		goto fail;
	return 0;
fail:
	hodge_potentials_free(p);
	return -1;
}

/* The basis a potential_extra system needs, from the stream if there,
 * for the vector Laplacians (the scalar kernels are constants). */
int
hodge_stage_extra(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    hodge_extra which, const double *x, int m, double **out, int *d,
    hodge_bc *bc)
{
	double *K = NULL;
	const char *from;
	int dd, q = 0, rc;
	hodge_bc b;

	hodge_extra_system(k, which, &dd, &b);
	if (dd != 0 && dd != 3 &&
	    hodge_harm_get(c, s, op, dd, b, &K, &q, &from) < 0)
		return -1;
	rc = hodge_potential_extra(c, op, k, which, x, m, K, q, out, d, bc);
	free(K);
	return rc;
}

int
hodge_stage_newton(hodge_ctx *c, hodge_set *s, const hodge_ops *op, int k,
    int normal, const double *V, int m, hodge_split *sp)
{
	double *H = NULL;
	const char *from;
	int q, rc;

	if (hodge_harm_get(c, s, op, k, normal ? HODGE_BC_NORMAL :
	    HODGE_BC_TANGENTIAL, &H, &q, &from) < 0)
		return -1;
	rc = hodge_split_newton(c, op, k, normal, V, m, H, q, sp);
	free(H);
	return rc;
}

int *
hodge_stage_simplices(hodge_ctx *c, hodge_set *set, const char *name, int nc,
    long nv, const char *from, int *ns)
{
	hodge_obj *o = hodge_set_need(c, set, name, from);
	long n, i;
	int j, *s;

	if (!o)
		return NULL;
	if (o->layout != HODGE_MM_ARRAY || o->ncols != nc ||
	    o->nrows > INT32_MAX) {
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

static const char *const simplex[4] = {"vertex", "edge", "face", "tet"};

int
hodge_stage_stars(hodge_ctx *c, const hodge_ops *op, int lo, int hi,
    const char *from, const char *needs, int allow)
{
	int d, any = 0;

	for (d = lo < 0 ? 0 : lo; d <= hi && d < 4; d++) {
		long n, first = hodge_ops_noinv(op, d, &n);
		const char *kind = op->kind[d][0] ? op->kind[d] : "no kind";

		if (first >= 0)
			return hodge_fail(c, HODGE_ENUM, "S%d has non-positive "
			    "entries: %s %ld is %g, with no finite inverse: %s "
			    "stars of finite non-zero entries (make the stream "
			    "with hodge-ops -s auto)", d, simplex[d], first + 1,
			    hodge_star_entry(op, d, first), needs);
		if ((first = hodge_ops_nonpos(op, d, &n)) < 0)
			continue;
		if (!allow || hodge_star_sparse(op, d))
			return hodge_fail(c, HODGE_ENUM, "%s: S%d (%s) has %ld "
			    "negative entries (first: %s %ld, %g): %s", from, d,
			    kind, n, simplex[d], first + 1,
			    hodge_star_entry(op, d, first), allow ? "a sparse "
			    "star with negative entries is not supported" :
			    needs);
		hodge_warn(c, "%s: S%d (%s) has %ld negative entries of %d "
		    "(first: %s %ld, %g): the Laplacians are indefinite, "
		    "solved by LU (umfpack); inner products are in an "
		    "indefinite form, not an energy", from, d, kind, n,
		    op->n[d], simplex[d], first + 1,
		    hodge_star_entry(op, d, first));
		c->indefinite = any = 1;
	}
	return any;
}

int
hodge_stage_field(hodge_ctx *c, const hodge_common *co, const char *needs,
    hodge_set *in, hodge_ops *op, int *k, double **V, int *m, char *tag,
    size_t taglen)
{
	if (hodge_stage_read(c, co->input, in, !co->only_new) < 0 ||
	    hodge_ops_load(c, in, co->input ? co->input : "<stdin>", op) < 0 ||
	    hodge_field_get(c, in, op, co->field, co->file, k, V, m) < 0)
		return -1;
	/* all four: a 2-form's L1n holds S0^-1, a 1-form's L2t S3 */
	if (hodge_stage_stars(c, op, 0, 3, co->input ? co->input : "<stdin>",
	    needs, 1) < 0)
		return -1;
	hodge_field_tag(co->file ? co->file : co->field, *V,
	    (size_t)op->n[*k] * *m, tag, taglen);
	return 0;
}
