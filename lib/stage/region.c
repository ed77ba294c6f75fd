/*
 * region.c - the boundary regions of mixed conditions (paper Sec. 5.3)
 * as every stage takes them: -b t=TAGS / n=TAGS / u=TAGS by Gmsh
 * physical tag (the face_tag object), or -B OBJECT, one label a face.
 */
#include <stdlib.h>
#include <string.h>

#include "hodge_stage.h"

static const char regletter[3] = {'t', 'n', 'u'};

int
hodge_regions_add(const hodge_cli *cl, hodge_regions *r, const char *spec)
{
	static const char letters[] = "tnuTNU";
	const char *p = spec[0] ? strchr(letters, spec[0]) : NULL;
	int g;

	if (!p || spec[1] != '=' || spec[2] == '\0') {
		hodge_cli_usage(cl, "-b wants t=TAGS, n=TAGS or u=TAGS "
		    "(TAGS comma-separated, or 'rest'), not '%s'", spec);
		return -1;
	}
	g = (int)(p - letters) % 3;
	if (r->tags[g]) {
		hodge_cli_usage(cl, "-b %c= given twice", spec[0]);
		return -1;
	}
	r->tags[g] = spec + 2;
	return 0;
}

int
hodge_cli_regions(const hodge_cli *cl, int ch, const char *arg,
    hodge_regions *r)
{
	if (ch == 'b')
		return hodge_regions_add(cl, r, arg) < 0 ? -1 : 1;
	if (ch != 'B')
		return 0;
	r->object = arg;
	return 1;
}

int
hodge_cli_regions_end(const hodge_cli *cl, const hodge_regions *r)
{
	if (r->object && (r->tags[0] || r->tags[1] || r->tags[2])) {
		hodge_cli_usage(cl, "-B and -b exclude each other");
		return -1;
	}
	return 0;
}

int
hodge_regions_any(const hodge_regions *r)
{
	return r->tags[0] || r->tags[1] || r->tags[2] || r->object;
}

void
hodge_regions_describe(const hodge_regions *r, char *buf, size_t n)
{
	if (r->object)
		snprintf(buf, n, "from %s", r->object);
	else
		snprintf(buf, n, "T %s, N %s, U %s", r->tags[0] ? r->tags[0] :
		    "-", r->tags[1] ? r->tags[1] : "-", r->tags[2] ?
		    r->tags[2] : "-");
}

static int
from_object(hodge_ctx *c, const hodge_regions *r, hodge_set *s,
    const hodge_ops *op, unsigned char *reg)
{
	hodge_obj *lo = hodge_set_need(c, s, r->object, "the stream");
	int f;

	if (!lo)
		return -1;
	if (lo->layout != HODGE_MM_ARRAY || lo->nrows != op->n[2] ||
	    lo->ncols != 1)
		return hodge_fail(c, HODGE_EDATA, "object '%s' (line %ld) must "
		    "be an array of %d x 1, one region per face", r->object,
		    lo->line, op->n[2]);
	for (f = 0; f < op->n[2]; f++) {
		double v = lo->v[f];

		if (r->flags_object) {
			/* the old 0/1 flags of the N region */
			if (v != 0 && v != 1)
				return hodge_fail(c, HODGE_EDATA, "object '%s': "
				    "face %d is flagged %g, expected 0 or 1",
				    r->object, f + 1, v);
			if (v && !op->bnd[2][f])
				return hodge_fail(c, HODGE_EDATA, "object '%s' "
				    "flags face %d, which is not a boundary "
				    "face", r->object, f + 1);
			if (op->bnd[2][f])
				reg[f] = v ? HODGE_REGION_N : HODGE_REGION_T;
			continue;
		}
		if (op->bnd[2][f] ? !(v == 1 || v == 2 || v == 3) : v != 0)
			return hodge_fail(c, HODGE_EDATA, "object '%s': face %d "
			    "is %g; a boundary face wants 1 (T), 2 (N) or 3 (U), "
			    "an interior face 0", r->object, f + 1, v);
		if (op->bnd[2][f])
			reg[f] = (unsigned char)(v - 1);
	}
	return 0;
}

int
hodge_regions_faces(hodge_ctx *c, const hodge_regions *r, hodge_set *s,
    const hodge_ops *op, int dflt, unsigned char *reg)
{
	int g, f, rest = -1;

	for (f = 0; f < op->n[2]; f++)
		reg[f] = 255;
	if (r->object)
		return from_object(c, r, s, op, reg);
	for (g = 0; g < 3; g++) {
		const char *p = r->tags[g], *e;

		while (p && *p) {
			char tok[32];
			long t;
			int hit = 0;

			e = strchr(p, ',');
			if (!e)
				e = p + strlen(p);
			if ((size_t)(e - p) >= sizeof tok || e == p)
				return hodge_fail(c, HODGE_EUSAGE, "-b %c=%s: bad "
				    "tag list", regletter[g], r->tags[g]);
			memcpy(tok, p, (size_t)(e - p));
			tok[e - p] = '\0';
			p = *e ? e + 1 : e;
			if (strcmp(tok, "rest") == 0) {
				if (rest >= 0)
					return hodge_fail(c, HODGE_EUSAGE,
					    "'rest' is given to two regions");
				rest = g;
				continue;
			}
			if (hodge_parse_long(tok, 0, 1L << 30, &t) < 0)
				return hodge_fail(c, HODGE_EUSAGE, "-b %c=: bad "
				    "tag '%s'", regletter[g], tok);
			for (f = 0; f < op->n[2]; f++) {
				if (!op->bnd[2][f] || op->ftag[f] != t)
					continue;
				if (reg[f] != 255 && reg[f] != g)
					return hodge_fail(c, HODGE_EUSAGE, "tag "
					    "%ld is given to two regions", t);
				reg[f] = (unsigned char)g;
				hit = 1;
			}
			if (!hit)
				return hodge_fail(c, HODGE_EDATA, "-b %c=: no "
				    "boundary face has tag %ld (see the "
				    "face_tag object)", regletter[g], t);
		}
	}
	if (rest < 0)
		rest = dflt;
	for (f = 0; f < op->n[2]; f++)
		if (op->bnd[2][f] && reg[f] == 255) {
			if (rest < 0)
				return hodge_fail(c, HODGE_EDATA, "boundary face "
				    "%d (tag %d) is in no region: list its tag "
				    "or use 'rest'", f + 1, op->ftag[f]);
			reg[f] = (unsigned char)rest;
		}
	return 0;
}

void
hodge_regions_kind(const hodge_regions *r, char *buf, size_t n)
{
	char *p;

	if (r->object)
		snprintf(buf, n, "B=%s", r->object);
	else
		snprintf(buf, n, "T=%s;N=%s;U=%s", r->tags[0] ? r->tags[0] :
		    "-", r->tags[1] ? r->tags[1] : "-", r->tags[2] ?
		    r->tags[2] : "-");
	for (p = buf; *p; p++)
		if (*p == ' ' || *p == '\t')
			*p = '_';
}

/*
 * A kind= value: full when it fits the HODGE_NAMELEN - 1 characters of
 * a metadata value (hodge.5), else "#" and a 64-bit FNV-1a hash of it,
 * so that objects made under the same regions and field still match
 * (and others do not).
 */
static void
fit_kind(char *kind, const char *full)
{
	uint64_t h = 0xcbf29ce484222325ULL;
	const char *p;

	if (strlen(full) < HODGE_NAMELEN) {
		memcpy(kind, full, strlen(full) + 1);
		return;
	}
	for (p = full; *p; p++) {
		h ^= (unsigned char)*p;
		h *= 0x100000001b3ULL;
	}
	snprintf(kind, HODGE_NAMELEN, "#%016llx", (unsigned long long)h);
}

/*
 * The regions word of an object made for region A (faces): with -B the
 * object's name alone would match an object of the same name but other
 * labels, so a hash of A's faces follows it.
 */
static void
region_word(const hodge_regions *reg, const hodge_ops *op,
    const unsigned char *faces, char *buf, size_t n)
{
	uint64_t h = 0xcbf29ce484222325ULL;
	size_t len;
	int f;

	hodge_regions_kind(reg, buf, n);
	if (!reg->object)
		return;
	for (f = 0; f < op->n[2]; f++) {
		h ^= faces && faces[f] ? 1 : 0;
		h *= 0x100000001b3ULL;
	}
	len = strlen(buf);
	snprintf(buf + len, n - len, "#%016llx", (unsigned long long)h);
}

int
hodge_regions_masks(hodge_ctx *c, const hodge_regions *r, hodge_set *s,
    const hodge_ops *op, unsigned char **nf, unsigned char **nuf)
{
	unsigned char *reg = hodge_malloc(c, op->n[2] + 1, 1);
	int f;

	*nf = hodge_calloc(c, op->n[2] + 1, 1);
	*nuf = hodge_calloc(c, op->n[2] + 1, 1);
	if (!reg || !*nf || !*nuf || hodge_regions_faces(c, r, s, op, -1,
	    reg) < 0) {
		free(reg);
		free(*nf);
		free(*nuf);
		*nf = *nuf = NULL;
		return -1;
	}
	for (f = 0; f < op->n[2]; f++) {
		(*nf)[f] = op->bnd[2][f] && reg[f] == HODGE_REGION_N;
		(*nuf)[f] = op->bnd[2][f] && (reg[f] == HODGE_REGION_N ||
		    reg[f] == HODGE_REGION_U);
	}
	free(reg);
	return 0;
}

int
hodge_betti_mixed_add(hodge_ctx *c, const hodge_regions *r,
    const hodge_ops *op, const int bn[4], const int bnu[4], hodge_set *out)
{
	hodge_obj ob;
	int i;

	hodge_obj_init(&ob);
	snprintf(ob.name, sizeof ob.name, "betti_mixed");
	snprintf(ob.mesh, sizeof ob.mesh, "%s", op->mesh);
	snprintf(ob.rows, sizeof ob.rows, "betti");
	snprintf(ob.cols, sizeof ob.cols, "N,N+U");
	{
		char word[512];

		hodge_regions_kind(r, word, sizeof word);
		fit_kind(ob.kind, word);
	}
	ob.layout = HODGE_MM_ARRAY;
	ob.field = HODGE_MM_INTEGER;
	ob.nrows = 4;
	ob.ncols = 2;
	ob.nnz = 8;
	if (hodge_obj_alloc(c, &ob) < 0)
		return -1;
	for (i = 0; i < 4; i++) {
		ob.v[i] = bn[i];
		ob.v[4 + i] = bnu[i];
	}
	return hodge_set_add(c, out, &ob);
}

static const char *const setname[4] = {"vertices", "edges", "faces", "tets"};

int
hodge_mixed_basis_add(hodge_ctx *c, const hodge_regions *reg,
    const hodge_ops *op, int k, int normal, const unsigned char *faces,
    const char *route, const double *H, int dim, hodge_set *out)
{
	hodge_restrict r;
	hodge_obj o;
	char word[512], full[600];
	int i, rc = -1;

	if (hodge_region_restrict(c, op, faces, &r) < 0)
		return -1;
	region_word(reg, op, faces, word, sizeof word);
	snprintf(full, sizeof full, "%s:%s", route, word);
	hodge_obj_init(&o);
	snprintf(o.name, sizeof o.name, "H%d%c_mixed", k, normal ? 'n' : 't');
	snprintf(o.mesh, sizeof o.mesh, "%s", op->mesh);
	snprintf(o.rows, sizeof o.rows, "%s:off-%s", setname[k],
	    normal ? "N+U" : "N");
	snprintf(o.cols, sizeof o.cols, "harmonic");
	fit_kind(o.kind, full);
	o.layout = HODGE_MM_ARRAY;
	o.field = HODGE_MM_REAL;
	o.nrows = r.n[k];
	o.ncols = dim;
	o.nnz = (long)r.n[k] * dim;
	if (hodge_obj_alloc(c, &o) < 0)
		goto out;
	memcpy(o.v, H, (size_t)o.nnz * sizeof *H);
	if (hodge_set_add(c, out, &o) < 0)
		goto out;
	hodge_obj_init(&o);
	snprintf(o.name, sizeof o.name, "H%d%c_mixed_rows", k,
	    normal ? 'n' : 't');
	snprintf(o.mesh, sizeof o.mesh, "%s", op->mesh);
	snprintf(o.rows, sizeof o.rows, "%s:off-%s", setname[k],
	    normal ? "N+U" : "N");
	snprintf(o.cols, sizeof o.cols, "%s", setname[k]);
	o.layout = HODGE_MM_ARRAY;
	o.field = HODGE_MM_INTEGER;
	o.nrows = o.nnz = r.n[k];
	o.ncols = 1;
	if (hodge_obj_alloc(c, &o) < 0)
		goto out;
	for (i = 0; i < r.n[k]; i++)
		o.v[i] = r.idx[k][i] + 1;
	rc = hodge_set_add(c, out, &o);
out:
	hodge_restrict_free(&r);
	return rc;
}

const double *
hodge_mixed_basis_find(hodge_ctx *c, hodge_set *s, const hodge_regions *reg,
    const hodge_ops *op, int k, int normal, const unsigned char *faces,
    int dim)
{
	static const char *const routes[2] = {"eigen", "free"};
	hodge_restrict r;
	hodge_obj *o, *ro;
	char name[32], word[512], full[600], kind[HODGE_NAMELEN];
	int i, ok, match = 0;

	snprintf(name, sizeof name, "H%d%c_mixed", k, normal ? 'n' : 't');
	if (!(o = hodge_set_find(s, name)))
		return NULL;
	region_word(reg, op, faces, word, sizeof word);
	for (i = 0; i < 2; i++) {
		snprintf(full, sizeof full, "%s:%s", routes[i], word);
		fit_kind(kind, full);
		match |= strcmp(o->kind, kind) == 0;
	}
	/* another setting's basis is not this one's: computed instead */
	if (!match)
		return NULL;
	if (hodge_region_restrict(c, op, faces, &r) < 0)
		return NULL;
	snprintf(name, sizeof name, "H%d%c_mixed_rows", k, normal ? 'n' : 't');
	ro = hodge_set_find(s, name);
	ok = o->layout == HODGE_MM_ARRAY && o->nrows == r.n[k] &&
	    o->ncols == dim && ro && ro->layout == HODGE_MM_ARRAY &&
	    ro->nrows == r.n[k] && ro->ncols == 1;
	for (i = 0; ok && i < r.n[k]; i++)
		ok = ro->v[i] == r.idx[k][i] + 1;
	hodge_restrict_free(&r);
	if (!ok) {
		hodge_fail(c, HODGE_EDATA, "object '%s' (line %ld, kind=%s) is "
		    "%ld x %ld on other rows than ker L_{%d,%s} of these "
		    "regions (%d columns, beta_%d exact)", o->name, o->line,
		    o->kind, o->nrows, o->ncols, k, normal ? "N+U" : "N", dim,
		    k);
		return NULL;
	}
	return o->v;
}

/* kind= of the mixed potentials: the field's tag and the regions
 * (HODGE_NAMELEN characters). */
static void
pot_kind(const hodge_regions *reg, const hodge_ops *op,
    const unsigned char *nf, const unsigned char *nuf, const char *tag,
    char *kind)
{
	char w1[512], w2[512], full[1100];

	/* beta depends on N, alpha on N+U: -B hashes both */
	region_word(reg, op, nf, w1, sizeof w1);
	region_word(reg, op, nuf, w2, sizeof w2);
	snprintf(full, sizeof full, "%s;%s%s", tag, w1, reg->object &&
	    strrchr(w2, '#') ? strrchr(w2, '#') : "");
	fit_kind(kind, full);
}

/* One potential (name, on the d-simplices kept by r) and its rows. */
static int
pot_add(hodge_ctx *c, const hodge_ops *op, const char *name,
    const char *region, const hodge_restrict *r, int d, const char *kind,
    const double *x, int m, hodge_set *out)
{
	hodge_obj o;
	int i;

	hodge_obj_init(&o);
	snprintf(o.name, sizeof o.name, "%s", name);
	snprintf(o.mesh, sizeof o.mesh, "%s", op->mesh);
	snprintf(o.rows, sizeof o.rows, "%s:off-%s", setname[d], region);
	snprintf(o.cols, sizeof o.cols, "fields");
	snprintf(o.kind, sizeof o.kind, "%s", kind);
	o.layout = HODGE_MM_ARRAY;
	o.field = HODGE_MM_REAL;
	o.nrows = r->n[d];
	o.ncols = m;
	o.nnz = (long)r->n[d] * m;
	if (hodge_obj_alloc(c, &o) < 0)
		return -1;
	memcpy(o.v, x, (size_t)o.nnz * sizeof *x);
	if (hodge_set_add(c, out, &o) < 0)
		return -1;
	hodge_obj_init(&o);
	snprintf(o.name, sizeof o.name, "%s_rows", name);
	snprintf(o.mesh, sizeof o.mesh, "%s", op->mesh);
	snprintf(o.rows, sizeof o.rows, "%s:off-%s", setname[d], region);
	snprintf(o.cols, sizeof o.cols, "%s", setname[d]);
	o.layout = HODGE_MM_ARRAY;
	o.field = HODGE_MM_INTEGER;
	o.nrows = o.nnz = r->n[d];
	o.ncols = 1;
	if (hodge_obj_alloc(c, &o) < 0)
		return -1;
	for (i = 0; i < r->n[d]; i++)
		o.v[i] = r->idx[d][i] + 1;
	return hodge_set_add(c, out, &o);
}

int
hodge_mixed_pot_add(hodge_ctx *c, const hodge_regions *reg,
    const hodge_ops *op, int k, const char *tag, const unsigned char *nf,
    const unsigned char *nuf, const double *alpha, const double *beta,
    int m, hodge_set *out)
{
	hodge_restrict ra, rb;
	char kind[HODGE_NAMELEN];
	int rc = -1;

	memset(&rb, 0, sizeof rb);
	pot_kind(reg, op, nf, nuf, tag, kind);
	if (hodge_region_restrict(c, op, nuf, &ra) < 0)
		return -1;
	if (hodge_region_restrict(c, op, nf, &rb) == 0 &&
	    pot_add(c, op, "alpha_mixed", "N+U", &ra, k - 1, kind, alpha, m,
	    out) == 0 &&
	    pot_add(c, op, "beta_mixed", "N", &rb, k + 1, kind, beta, m,
	    out) == 0)
		rc = 0;
	hodge_restrict_free(&ra);
	hodge_restrict_free(&rb);
	return rc;
}

/* Object name of s when its kind is kind, n x m, its _rows those of r
 * in dimension d; NULL if not (an error recorded only when the kind
 * fits and the rest does not). */
static const double *
pot_find(hodge_ctx *c, hodge_set *s, const char *name, const char *kind,
    const hodge_restrict *r, int d, int m)
{
	hodge_obj *o = hodge_set_find(s, name), *ro;
	char rname[HODGE_NAMELEN];
	int i, ok;

	if (!o || strcmp(o->kind, kind) != 0)
		return NULL;
	snprintf(rname, sizeof rname, "%s_rows", name);
	ro = hodge_set_find(s, rname);
	ok = o->layout == HODGE_MM_ARRAY && o->nrows == r->n[d] &&
	    o->ncols == m && ro && ro->layout == HODGE_MM_ARRAY &&
	    ro->nrows == r->n[d] && ro->ncols == 1;
	for (i = 0; ok && i < r->n[d]; i++)
		ok = ro->v[i] == r->idx[d][i] + 1;
	if (!ok) {
		hodge_fail(c, HODGE_EDATA, "object '%s' (line %ld, kind=%s) is "
		    "%ld x %ld, not on the %d %s off the region with one "
		    "column a field (%d)", name, o->line, o->kind, o->nrows,
		    o->ncols, r->n[d], setname[d], m);
		return NULL;
	}
	return o->v;
}

int
hodge_mixed_pot_find(hodge_ctx *c, hodge_set *s, const hodge_regions *reg,
    const hodge_ops *op, int k, const char *tag, const unsigned char *nf,
    const unsigned char *nuf, int m, const double **alpha,
    const double **beta)
{
	hodge_restrict ra, rb;
	char kind[HODGE_NAMELEN];
	int rc = -1;

	*alpha = *beta = NULL;
	memset(&rb, 0, sizeof rb);
	pot_kind(reg, op, nf, nuf, tag, kind);
	if (hodge_region_restrict(c, op, nuf, &ra) < 0)
		return -1;
	if (hodge_region_restrict(c, op, nf, &rb) == 0) {
		*alpha = pot_find(c, s, "alpha_mixed", kind, &ra, k - 1, m);
		if (c->status == HODGE_OK)
			*beta = pot_find(c, s, "beta_mixed", kind, &rb, k + 1,
			    m);
		rc = c->status == HODGE_OK ? 0 : -1;
	}
	/* both or neither: one alone is of another run */
	if (!*alpha || !*beta)
		*alpha = *beta = NULL;
	hodge_restrict_free(&ra);
	hodge_restrict_free(&rb);
	return rc;
}
