/* mesh_gmsh.c - Gmsh .msh files, ASCII versions 2.2 and 4.1. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "impl.h"

enum { ESKIP, ETET, ETRI, EBAD };

/* Element types from Gmsh's GmshDefines.h: dimension, nodes, what we do.
 * Higher-order elements list their corner nodes first. */
static const struct etype {
	int type, dim, nodes, kind;
	const char *name;
} etypes[] = {
	{ 1, 1, 2, ESKIP, "2-node line" },
	{ 2, 2, 3, ETRI, "3-node triangle" },
	{ 3, 2, 4, ESKIP, "4-node quadrangle" },
	{ 4, 3, 4, ETET, "4-node tetrahedron" },
	{ 5, 3, 8, EBAD, "hexahedron" },
	{ 6, 3, 6, EBAD, "prism" },
	{ 7, 3, 5, EBAD, "pyramid" },
	{ 8, 1, 3, ESKIP, "3-node line" },
	{ 9, 2, 6, ETRI, "6-node triangle" },
	{ 10, 2, 9, ESKIP, "9-node quadrangle" },
	{ 11, 3, 10, ETET, "10-node tetrahedron" },
	{ 12, 3, 27, EBAD, "27-node hexahedron" },
	{ 13, 3, 18, EBAD, "18-node prism" },
	{ 14, 3, 14, EBAD, "14-node pyramid" },
	{ 15, 0, 1, ESKIP, "point" },
	{ 16, 2, 8, ESKIP, "8-node quadrangle" },
	{ 17, 3, 20, EBAD, "20-node hexahedron" },
	{ 18, 3, 15, EBAD, "15-node prism" },
	{ 19, 3, 13, EBAD, "13-node pyramid" },
	{ 20, 2, 9, ETRI, "9-node triangle" },
	{ 21, 2, 10, ETRI, "10-node triangle" },
	{ 22, 2, 12, ETRI, "12-node triangle" },
	{ 23, 2, 15, ETRI, "15-node triangle" },
	{ 24, 2, 15, ETRI, "15-node triangle" },
	{ 25, 2, 21, ETRI, "21-node triangle" },
	{ 26, 1, 4, ESKIP, "4-node line" },
	{ 27, 1, 5, ESKIP, "5-node line" },
	{ 28, 1, 6, ESKIP, "6-node line" },
	{ 29, 3, 20, ETET, "20-node tetrahedron" },
	{ 30, 3, 35, ETET, "35-node tetrahedron" },
	{ 31, 3, 56, ETET, "56-node tetrahedron" },
	{ 92, 3, 64, EBAD, "64-node hexahedron" },
	{ 93, 3, 125, EBAD, "125-node hexahedron" },
};

struct surf {
	long tag, phys, line;
	int nphys;
};

typedef struct gmsh {
	hodge_scan s;
	hodge_mesh *m;
	int v4;            /* format 4.1, else 2.x */
	int nodes, ents, elems; /* sections seen */
	long *nline;       /* line of each node, for duplicate tags */
	/* node tag -> index: a table over [tmin, tmax], or sorted pairs */
	long tmin;
	size_t range;
	int *tab;
	struct tagidx { long tag; int i; } *sorted;
	struct surf *surf; /* surfaces of $Entities, sorted by tag */
	int nsurf;
	int capt, captri;  /* allocated tets and triangles */
} gmsh;

static const struct etype *
etype(long type)
{
	size_t i;

	for (i = 0; i < sizeof etypes / sizeof etypes[0]; i++)
		if (etypes[i].type == type)
			return &etypes[i];
	return NULL;
}

static int
tagcmp(const void *pa, const void *pb)
{
	const struct tagidx *a = pa, *b = pb;

	if (a->tag != b->tag)
		return a->tag < b->tag ? -1 : 1;
	return (a->i > b->i) - (a->i < b->i);
}

static int
surfcmp(const void *pa, const void *pb)
{
	const struct surf *a = pa, *b = pb;

	return (a->tag > b->tag) - (a->tag < b->tag);
}

static int
duptag(gmsh *g, int later, int earlier)
{
	g->s.tokline = g->nline[later];
	return hodge_scan_fail(&g->s, "node %ld already defined at line %ld",
	    g->m->vid[later], g->nline[earlier]);
}

/* Node tags may have gaps (4.1 says so): a table when they are dense
 * enough, else a sorted list searched by bisection. */
static int
mapnodes(gmsh *g)
{
	hodge_mesh *m = g->m;
	long tmax;
	int i;

	if (m->nv == 0)
		return 0;
	g->tmin = tmax = m->vid[0];
	for (i = 1; i < m->nv; i++) {
		if (m->vid[i] < g->tmin)
			g->tmin = m->vid[i];
		if (m->vid[i] > tmax)
			tmax = m->vid[i];
	}
	if ((unsigned long)(tmax - g->tmin) < 4UL * (unsigned long)m->nv +
	    4096) {
		g->range = (size_t)(tmax - g->tmin) + 1;
		if (!(g->tab = hodge_malloc(g->s.c, g->range, sizeof *g->tab)))
			return -1;
		memset(g->tab, 0xff, g->range * sizeof *g->tab); /* all -1 */
		for (i = 0; i < m->nv; i++) {
			if (g->tab[m->vid[i] - g->tmin] >= 0)
				return duptag(g, i, g->tab[m->vid[i] - g->tmin]);
			g->tab[m->vid[i] - g->tmin] = i;
		}
		return 0;
	}
	if (!(g->sorted = hodge_malloc(g->s.c, (size_t)m->nv,
	    sizeof *g->sorted)))
		return -1;
	for (i = 0; i < m->nv; i++)
		g->sorted[i] = (struct tagidx){ m->vid[i], i };
	qsort(g->sorted, (size_t)m->nv, sizeof *g->sorted, tagcmp);
	for (i = 1; i < m->nv; i++)
		if (g->sorted[i].tag == g->sorted[i - 1].tag)
			return duptag(g, g->sorted[i].i, g->sorted[i - 1].i);
	return 0;
}

static int
lookup(const gmsh *g, long tag)
{
	size_t lo = 0, hi = (size_t)g->m->nv, mid;

	if (g->tab) {
		if (tag < g->tmin || (size_t)(tag - g->tmin) >= g->range)
			return -1;
		return g->tab[tag - g->tmin];
	}
	while (lo < hi) {
		mid = lo + (hi - lo) / 2;
		if (g->sorted[mid].tag < tag)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo < (size_t)g->m->nv && g->sorted[lo].tag == tag ?
	    g->sorted[lo].i : -1;
}

static int
expect(hodge_scan *s, const char *word)
{
	if (hodge_scan_next(s) && hodge_scan_is(s, word))
		return 0;
	return hodge_scan_fail(s, "expected %s, got '%s'", word,
	    hodge_scan_show(s));
}

static int
allocnodes(gmsh *g, long n)
{
	hodge_mesh *m = g->m;

	m->nv = (int)n;
	m->xyz = hodge_malloc(g->s.c, (size_t)n, 3 * sizeof *m->xyz);
	m->vid = hodge_malloc(g->s.c, (size_t)n, sizeof *m->vid);
	g->nline = hodge_malloc(g->s.c, (size_t)n, sizeof *g->nline);
	return m->xyz && m->vid && g->nline ? 0 : -1;
}

/* $Nodes, or $ParametricNodes: "tag x y z dim entity [u [v]]". */
static int
nodes2(gmsh *g, int param)
{
	hodge_scan *s = &g->s;
	long n, dim, x;
	double u;
	int i, k;

	if (hodge_scan_count(s, "the number of nodes", 8, &n) < 0 ||
	    allocnodes(g, n) < 0)
		return -1;
	for (i = 0; i < n; i++) {
		if (hodge_scan_long(s, 1, LONG_MAX, "a node tag",
		    &g->m->vid[i]) < 0)
			return -1;
		g->nline[i] = s->tokline;
		if (hodge_scan_xyz(s, g->m->vid[i], g->m->xyz + 3 * i) < 0)
			return -1;
		if (!param)
			continue;
		if (hodge_scan_long(s, 0, 3, "an entity dimension", &dim) < 0 ||
		    hodge_scan_long(s, LONG_MIN, LONG_MAX, "an entity tag",
		    &x) < 0)
			return -1;
		for (k = 0; k < (dim == 3 ? 0 : dim); k++)
			if (hodge_scan_real(s, "a parametric coordinate",
			    &u) < 0)
				return -1;
	}
	return 0;
}

static int
nodes4(gmsh *g)
{
	hodge_scan *s = &g->s;
	long nb, n, x, dim, par, nin, b, i, k, done = 0;
	double u;

	if (hodge_scan_count(s, "the number of node blocks", 8, &nb) < 0 ||
	    hodge_scan_count(s, "the number of nodes", 8, &n) < 0 ||
	    hodge_scan_long(s, 0, LONG_MAX, "the smallest node tag", &x) < 0 ||
	    hodge_scan_long(s, 0, LONG_MAX, "the largest node tag", &x) < 0 ||
	    allocnodes(g, n) < 0)
		return -1;
	for (b = 0; b < nb; b++) {
		if (hodge_scan_long(s, 0, 3, "an entity dimension", &dim) < 0 ||
		    hodge_scan_long(s, LONG_MIN, LONG_MAX, "an entity tag",
		    &x) < 0 ||
		    hodge_scan_long(s, 0, 1, "the parametric flag", &par) < 0 ||
		    hodge_scan_count(s, "the number of nodes in the block", 8,
		    &nin) < 0)
			return -1;
		if (nin > n - done)
			return hodge_scan_fail(s, "node blocks hold more than "
			    "the %ld nodes declared", n);
		/* the tags of the block, then their coordinates */
		for (i = done; i < done + nin; i++) {
			if (hodge_scan_long(s, 1, LONG_MAX, "a node tag",
			    &g->m->vid[i]) < 0)
				return -1;
			g->nline[i] = s->tokline;
		}
		for (i = done; i < done + nin; i++) {
			if (hodge_scan_xyz(s, g->m->vid[i],
			    g->m->xyz + 3 * i) < 0)
				return -1;
			/* parametric coordinates u, u v or u v w */
			for (k = 0; k < par * dim; k++)
				if (hodge_scan_real(s, "a parametric "
				    "coordinate", &u) < 0)
					return -1;
		}
		done += nin;
	}
	if (done != n)
		return hodge_scan_fail(s, "node blocks hold %ld nodes, the "
		    "header declares %ld", done, n);
	return 0;
}

static int
entities(gmsh *g)
{
	hodge_scan *s = &g->s;
	long cnt[4], tag, np, nbnd, ph, x;
	double r;
	int d, i, k, nbox;

	for (d = 0; d < 4; d++)
		if (hodge_scan_count(s, "an entity count", 4, &cnt[d]) < 0)
			return -1;
	free(g->surf);
	g->surf = hodge_malloc(s->c, (size_t)cnt[2], sizeof *g->surf);
	if (!g->surf)
		return -1;
	g->nsurf = (int)cnt[2];
	for (d = 0; d < 4; d++)
		for (i = 0; i < cnt[d]; i++) {
			if (hodge_scan_long(s, LONG_MIN, LONG_MAX,
			    "an entity tag", &tag) < 0)
				return -1;
			if (d == 2)
				g->surf[i] = (struct surf){ tag, 0, s->tokline,
				    0 };
			/* a point has x y z, the others a bounding box */
			nbox = d == 0 ? 3 : 6;
			for (k = 0; k < nbox; k++)
				if (hodge_scan_real(s, "a coordinate", &r) < 0)
					return -1;
			if (hodge_scan_count(s, "the number of physical tags",
			    2, &np) < 0)
				return -1;
			for (k = 0; k < np; k++) {
				if (hodge_scan_long(s, LONG_MIN, LONG_MAX,
				    "a physical tag", &ph) < 0)
					return -1;
				if (d == 2 && k == 0)
					g->surf[i].phys = ph;
			}
			if (d == 2)
				g->surf[i].nphys = (int)np;
			if (d == 0)
				continue;
			if (hodge_scan_count(s, "the number of bounding "
			    "entities", 2, &nbnd) < 0)
				return -1;
			for (k = 0; k < nbnd; k++)
				if (hodge_scan_long(s, LONG_MIN, LONG_MAX,
				    "a bounding entity tag", &x) < 0)
					return -1;
		}
	qsort(g->surf, (size_t)g->nsurf, sizeof *g->surf, surfcmp);
	g->ents = 1;
	return 0;
}

static int
growtets(gmsh *g)
{
	hodge_mesh *m = g->m;
	hodge_ctx *c = g->s.c;
	int cap = g->capt ? g->capt * 2 : 4096;
	void *p;

	if (g->capt > INT_MAX / 2)
		return hodge_scan_fail(&g->s, "too many tetrahedra");
	if (!(p = hodge_realloc(c, m->tet, (size_t)cap, 4 * sizeof *m->tet)))
		return -1;
	m->tet = p;
	if (!(p = hodge_realloc(c, m->tid, (size_t)cap, sizeof *m->tid)))
		return -1;
	m->tid = p;
	if (!(p = hodge_realloc(c, m->tline, (size_t)cap, sizeof *m->tline)))
		return -1;
	m->tline = p;
	g->capt = cap;
	return 0;
}

static int
growtris(gmsh *g)
{
	hodge_mesh *m = g->m;
	hodge_ctx *c = g->s.c;
	int cap = g->captri ? g->captri * 2 : 1024;
	void *p;

	if (g->captri > INT_MAX / 2)
		return hodge_scan_fail(&g->s, "too many triangles");
	if (!(p = hodge_realloc(c, m->tri, (size_t)cap, 3 * sizeof *m->tri)))
		return -1;
	m->tri = p;
	if (!(p = hodge_realloc(c, m->tri_tag, (size_t)cap,
	    sizeof *m->tri_tag)))
		return -1;
	m->tri_tag = p;
	if (!(p = hodge_realloc(c, m->triline, (size_t)cap,
	    sizeof *m->triline)))
		return -1;
	m->triline = p;
	g->captri = cap;
	return 0;
}

/* The nodes of one element of a known type; tets and tagged triangles
 * are kept, with their corners mapped to node indices. */
static int
element(gmsh *g, const struct etype *e, long tag, long ln, long phys)
{
	hodge_scan *s = &g->s;
	hodge_mesh *m = g->m;
	int i, k, v[4], keep;
	long x;

	/* untagged triangles are of no use to later stages */
	keep = e->kind == ETET || (e->kind == ETRI && phys > 0);
	for (k = 0; k < e->nodes; k++) {
		if (hodge_scan_long(s, LONG_MIN, LONG_MAX, "a node tag",
		    &x) < 0)
			return -1;
		if (!keep)
			continue;
		if ((i = lookup(g, x)) < 0)
			return hodge_scan_fail(s, "element %ld: node %ld is "
			    "not defined", tag, x);
		if (k < 4)
			v[k] = i;
	}
	if (!keep)
		return 0;
	if (e->kind == ETET) {
		if (m->nt == g->capt && growtets(g) < 0)
			return -1;
		memcpy(m->tet + 4 * m->nt, v, sizeof v);
		m->tid[m->nt] = tag;
		m->tline[m->nt++] = ln;
	} else {
		if (phys > INT_MAX) {
			s->tokline = ln;
			return hodge_scan_fail(s, "element %ld: physical tag "
			    "%ld out of range", tag, phys);
		}
		if (m->ntri == g->captri && growtris(g) < 0)
			return -1;
		memcpy(m->tri + 3 * m->ntri, v, 3 * sizeof *v);
		m->tri_tag[m->ntri] = (int)phys;
		m->triline[m->ntri++] = ln;
	}
	return 0;
}

static const struct etype *
checktype(gmsh *g, long type, long ln)
{
	const struct etype *e = etype(type);

	if (e && e->kind != EBAD)
		return e;
	g->s.tokline = ln;
	if (!e)
		hodge_scan_fail(&g->s, "unknown element type %ld", type);
	else
		hodge_scan_fail(&g->s, "element type %ld (%s): only "
		    "tetrahedra are supported", type, e->name);
	return NULL;
}

static int
elements2(gmsh *g)
{
	hodge_scan *s = &g->s;
	const struct etype *e;
	long n, i, k, tag, type, ntags, phys, x, ln;

	if (hodge_scan_count(s, "the number of elements", 8, &n) < 0)
		return -1;
	for (i = 0; i < n; i++) {
		if (hodge_scan_long(s, LONG_MIN, LONG_MAX, "an element tag",
		    &tag) < 0)
			return -1;
		ln = s->tokline;
		if (hodge_scan_long(s, 0, INT_MAX, "an element type",
		    &type) < 0 || !(e = checktype(g, type, ln)) ||
		    hodge_scan_long(s, 0, 1000, "the number of tags",
		    &ntags) < 0)
			return -1;
		/* the first tag is the physical one, 0 if none */
		phys = 0;
		for (k = 0; k < ntags; k++) {
			if (hodge_scan_long(s, LONG_MIN, LONG_MAX, "a tag",
			    &x) < 0)
				return -1;
			if (k == 0)
				phys = x;
		}
		if (element(g, e, tag, ln, phys) < 0)
			return -1;
	}
	return 0;
}

/* The physical tag of a surface: its first one, 0 if none. */
static int
surfphys(gmsh *g, long etag, long ln, long *phys)
{
	struct surf key = { etag, 0, 0, 0 }, *f;

	*phys = 0;
	if (!g->ents)
		return 0;
	f = bsearch(&key, g->surf, (size_t)g->nsurf, sizeof *g->surf,
	    surfcmp);
	if (!f) {
		g->s.tokline = ln;
		return hodge_scan_fail(&g->s, "surface %ld is not in "
		    "$Entities", etag);
	}
	if (f->nphys > 1)
		hodge_warn(g->s.c, "%s:%ld: surface %ld has %d physical tags; "
		    "using the first (%ld)", g->s.name, f->line, etag,
		    f->nphys, f->phys);
	*phys = f->phys;
	return 0;
}

static int
elements4(gmsh *g)
{
	hodge_scan *s = &g->s;
	const struct etype *e;
	long nb, n, x, dim, etag, type, nin, b, i, tag, phys, done = 0, ln;

	if (hodge_scan_count(s, "the number of element blocks", 8, &nb) < 0 ||
	    hodge_scan_count(s, "the number of elements", 4, &n) < 0 ||
	    hodge_scan_long(s, 0, LONG_MAX, "the smallest element tag",
	    &x) < 0 ||
	    hodge_scan_long(s, 0, LONG_MAX, "the largest element tag", &x) < 0)
		return -1;
	for (b = 0; b < nb; b++) {
		if (hodge_scan_long(s, 0, 3, "an entity dimension", &dim) < 0)
			return -1;
		ln = s->tokline;
		if (hodge_scan_long(s, LONG_MIN, LONG_MAX, "an entity tag",
		    &etag) < 0 ||
		    hodge_scan_long(s, 0, INT_MAX, "an element type",
		    &type) < 0 || !(e = checktype(g, type, ln)) ||
		    hodge_scan_count(s, "the number of elements in the block",
		    4, &nin) < 0)
			return -1;
		if (e->dim != dim)
			return hodge_scan_fail(s, "element type %ld (%s) in a "
			    "block of dimension %ld", type, e->name, dim);
		if (nin > n - done)
			return hodge_scan_fail(s, "element blocks hold more "
			    "than the %ld elements declared", n);
		phys = 0;
		if (e->kind == ETRI && nin > 0 &&
		    surfphys(g, etag, ln, &phys) < 0)
			return -1;
		for (i = 0; i < nin; i++) {
			if (hodge_scan_long(s, LONG_MIN, LONG_MAX,
			    "an element tag", &tag) < 0 ||
			    element(g, e, tag, s->tokline, phys) < 0)
				return -1;
		}
		done += nin;
	}
	if (done != n)
		return hodge_scan_fail(s, "element blocks hold %ld elements, "
		    "the header declares %ld", done, n);
	return 0;
}

struct tkey {
	int a, b, c, i;
};

static int
tkeycmp(const void *pa, const void *pb)
{
	const struct tkey *x = pa, *y = pb;

	if (x->a != y->a)
		return x->a < y->a ? -1 : 1;
	if (x->b != y->b)
		return x->b < y->b ? -1 : 1;
	if (x->c != y->c)
		return x->c < y->c ? -1 : 1;
	return (x->i > y->i) - (x->i < y->i);
}

/*
 * Format 2.2 lists a triangle once per physical group it is in.  Keep
 * its first listing, as 4.1 keeps a surface's first physical tag, and
 * warn if the tags differ.
 */
static int
uniquetris(gmsh *g)
{
	hodge_mesh *m = g->m;
	struct tkey *key, *k, *f;
	unsigned char *drop;
	int i, j, n = 0, nconf = 0, x, *v;

	if (m->ntri < 2)
		return 0;
	key = hodge_malloc(g->s.c, (size_t)m->ntri, sizeof *key);
	drop = hodge_calloc(g->s.c, (size_t)m->ntri, 1);
	if (!key || !drop) {
		free(key);
		free(drop);
		return -1;
	}
	for (i = 0; i < m->ntri; i++) {
		v = m->tri + 3 * i;
		k = &key[i];
		*k = (struct tkey){ v[0], v[1], v[2], i };
		/* sort the three corners */
		if (k->a > k->b)
			x = k->a, k->a = k->b, k->b = x;
		if (k->b > k->c)
			x = k->b, k->b = k->c, k->c = x;
		if (k->a > k->b)
			x = k->a, k->a = k->b, k->b = x;
	}
	qsort(key, (size_t)m->ntri, sizeof *key, tkeycmp);
	for (i = 0, f = NULL; i < m->ntri; i++) {
		k = &key[i];
		if (!f || f->a != k->a || f->b != k->b || f->c != k->c) {
			f = k;
			continue;
		}
		drop[k->i] = 1;
		if (m->tri_tag[k->i] != m->tri_tag[f->i] && nconf++ == 0)
			hodge_warn(g->s.c, "%s:%ld: triangle has physical tags "
			    "%d and %d (line %ld); using the first", g->s.name,
			    m->triline[f->i], m->tri_tag[f->i],
			    m->tri_tag[k->i], m->triline[k->i]);
	}
	if (nconf > 1)
		hodge_warn(g->s.c, "%s: %d triangles have several physical "
		    "tags; using the first of each", g->s.name, nconf);
	for (i = 0; i < m->ntri; i++) {
		if (drop[i])
			continue;
		for (j = 0; j < 3; j++)
			m->tri[3 * n + j] = m->tri[3 * i + j];
		m->tri_tag[n] = m->tri_tag[i];
		m->triline[n++] = m->triline[i];
	}
	m->ntri = n;
	free(key);
	free(drop);
	return 0;
}

/* Sections we do not need ($PhysicalNames, $Periodic, $NodeData, ...). */
static int
skipsection(hodge_scan *s)
{
	char end[64];
	long ln = s->tokline;

	if (s->toklen > sizeof end - 5)
		return hodge_scan_fail(s, "section name too long");
	snprintf(end, sizeof end, "$End%.*s", (int)s->toklen - 1, s->tok + 1);
	while (hodge_scan_next(s))
		if (hodge_scan_is(s, end))
			return 0;
	s->tokline = ln;
	return hodge_scan_fail(s, "section %.*s has no %s", (int)s->toklen,
	    s->tok, end);
}

static int
format(gmsh *g)
{
	hodge_scan *s = &g->s;
	double v;
	long ft, ds;

	if (!hodge_scan_next(s) || !hodge_scan_is(s, "$MeshFormat"))
		return hodge_scan_fail(s, "expected $MeshFormat, got '%s' "
		    "(not a Gmsh file?)", hodge_scan_show(s));
	if (hodge_scan_real(s, "the format version", &v) < 0 ||
	    hodge_scan_long(s, 0, 1, "the file type (0 for ASCII)", &ft) < 0)
		return -1;
	if (ft != 0)
		return hodge_scan_fail(s, "binary .msh not supported; re-save "
		    "as ASCII (gmsh -save -format msh41 or msh22)");
	if (v == 4.1)
		g->v4 = 1;
	else if (!(v >= 2 && v < 3))
		return hodge_scan_fail(s, "Gmsh format version %g not "
		    "supported (only 2.2 and 4.1); re-save with -format msh41 "
		    "or msh22", v);
	if (hodge_scan_long(s, 1, 16, "the data size", &ds) < 0)
		return -1;
	return expect(s, "$EndMeshFormat");
}

static int
sections(gmsh *g)
{
	hodge_scan *s = &g->s;
	int param;

	if (format(g) < 0)
		return -1;
	while (hodge_scan_next(s)) {
		if (s->tok[0] != '$')
			return hodge_scan_fail(s, "expected a section, got "
			    "'%s'", hodge_scan_show(s));
		if (hodge_scan_is(s, "$Nodes") ||
		    (!g->v4 && hodge_scan_is(s, "$ParametricNodes"))) {
			param = hodge_scan_is(s, "$ParametricNodes");
			if (g->nodes)
				return hodge_scan_fail(s, "a second $Nodes "
				    "section");
			if ((g->v4 ? nodes4(g) : nodes2(g, param)) < 0 ||
			    expect(s, param ? "$EndParametricNodes" :
			    "$EndNodes") < 0 || mapnodes(g) < 0)
				return -1;
			g->nodes = 1;
		} else if (hodge_scan_is(s, "$Elements")) {
			if (!g->nodes)
				return hodge_scan_fail(s, "$Elements before "
				    "$Nodes");
			if (g->elems)
				return hodge_scan_fail(s, "a second $Elements "
				    "section");
			if ((g->v4 ? elements4(g) : elements2(g)) < 0 ||
			    expect(s, "$EndElements") < 0 || uniquetris(g) < 0)
				return -1;
			g->elems = 1;
		} else if (g->v4 && hodge_scan_is(s, "$Entities")) {
			if (entities(g) < 0 || expect(s, "$EndEntities") < 0)
				return -1;
		} else if (hodge_scan_is(s, "$PartitionedEntities")) {
			/* blocks would name partition entities, whose
			 * physical tags we do not read */
			return hodge_scan_fail(s, "partitioned meshes are not "
			    "supported; save the mesh unpartitioned");
		} else if (s->toklen > 4 && strncmp(s->tok, "$End", 4) == 0) {
			return hodge_scan_fail(s, "%s without its section",
			    hodge_scan_show(s));
		} else if (skipsection(s) < 0)
			return -1;
	}
	return 0;
}

int
hodge_read_gmsh(hodge_ctx *c, FILE *f, const char *name, hodge_mesh *m)
{
	gmsh g;
	int r = -1;

	memset(m, 0, sizeof *m);
	memset(&g, 0, sizeof g);
	g.m = m;
	if (hodge_scan_load(c, &g.s, f, name, 0) < 0)
		return -1;
	if (sections(&g) < 0)
		goto out;
	m->format = HODGE_FMT_GMSH;
	m->tfile = strdup(name);
	m->name = strdup(name);
	if (!m->tfile || !m->name) {
		hodge_fail(c, HODGE_ENOMEM, "out of memory");
		goto out;
	}
	r = 0;
out:
	hodge_scan_free(&g.s);
	free(g.nline);
	free(g.tab);
	free(g.sorted);
	free(g.surf);
	if (r < 0)
		hodge_mesh_free(m);
	return r;
}
